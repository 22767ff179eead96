//! Measure every solver with default settings on the built-in maps.
use evopath::experiment::compare;
use evopath::map::Map;
use evopath::solver::Algorithm;

fn main() {
    let seeds: u64 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(30);
    for name in ["initial", "modified", "ztype"] {
        let Some(map) = Map::builtin(name) else { continue };
        let e = compare(&map, &Algorithm::ALL, seeds);
        println!("## {name} (optimum {:?})", e.optimum);
        for s in &e.summaries {
            println!(
                "{:4} success {:>2}/{} feasible {:>2} median {:.6} worst {:.4} time {:>8.1}us p90 {:>8.1} evals {:>6.0} iters {:>5.0}",
                s.algorithm.name(), s.successes.unwrap_or(0), s.runs, s.feasible, s.objective.median, s.objective.worst,
                s.time_median_us, s.time_p90_us, s.evaluations_median, s.iterations_median
            );
        }
    }
}
