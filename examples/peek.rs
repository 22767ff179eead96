use evopath::map::Map;
use evopath::solver::{Algorithm, NoObserver, PlanOptions, plan};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut map = Map::builtin(&args[1]).unwrap();
    let a: Algorithm = args[2].parse().unwrap();
    map.planner.ps.restarts = 200;
    for seed in 1..=8 {
        let r = plan(
            &map,
            a,
            &PlanOptions {
                seed,
                ..Default::default()
            },
            &mut NoObserver,
        );
        println!(
            "{:.4} {:?} safety {} smooth {:.3} len {:.3}",
            r.breakdown.objective,
            r.breakdown.cells,
            r.breakdown.safety,
            r.breakdown.smoothness,
            r.breakdown.length
        );
    }
}
