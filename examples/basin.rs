use evopath::map::Map;
use evopath::optimum;
use evopath::solver::{Algorithm, NoObserver, PlanOptions, plan};
fn main() {
    for name in ["initial", "modified", "ztype"] {
        let mut map = Map::builtin(name).unwrap();
        map.planner.ps.restarts = 0;
        map.planner.ps.complete_poll = std::env::args().nth(1).is_some();
        let opt = optimum::exact(&map).unwrap().unwrap();
        let (mut back, mut total) = (0, 0);
        for d in [-3.0, -2.0, -1.0, 1.0, 2.0, 3.0] {
            for i in 0..opt.z.len() {
                let mut z = opt.z.clone();
                z[i] += d;
                if z[i] < 0.0 || z[i] > 10.0 {
                    continue;
                }
                total += 1;
                let r = plan(
                    &map,
                    Algorithm::Ps,
                    &PlanOptions {
                        seed: 1,
                        warm_start: Some(z),
                        ..Default::default()
                    },
                    &mut NoObserver,
                );
                if (r.breakdown.objective - opt.breakdown.objective).abs() < 1e-9 {
                    back += 1
                } else if d.abs() == 1.0 {
                    print!("[{i} {d} -> {:.3}] ", r.breakdown.objective)
                }
            }
        }
        println!("\n{name}: {back}/{total} single-coordinate perturbations return");
    }
}
