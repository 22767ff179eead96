//! How soon a run notices its cancel flag: the time from setting the flag
//! to the run's return, for each solver on the paper's maps and on a
//! 32 x 32 maze of the suite, the flag set a few milliseconds into the run
//! (when a replan after an edit would cancel it).
//!
//! cargo run --release --example cancel -- [REPEATS]

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use evopath_engine::map::Map;
use evopath_engine::objective::Evaluator;
use evopath_engine::planning;
use evopath_engine::solver::{Algorithm, NoObserver, RunConfig, Stop};
use evopath_engine::suite::{self, Family};

fn main() {
    let repeats: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(40);
    let mut maps: Vec<Map> = ["initial", "modified", "ztype"]
        .iter()
        .filter_map(|n| Map::builtin(n))
        .collect();
    maps.push(suite::generate(Family::Mazes, 1, 0).map);
    println!(
        "| map | solver | cancelled after | latency median | latency worst | runs cancelled |"
    );
    println!("|---|---|---|---|---|---|");
    for map in &maps {
        for a in Algorithm::ALL {
            let mut ev = Evaluator::new(map);
            // A first run fills the segment table, as the TUI's lanes do.
            planning::plan_with(&mut ev, map, a, &RunConfig::seeded(1), &mut NoObserver);
            let after = Duration::from_millis(2);
            let mut latencies = Vec::new();
            for seed in 0..repeats as u64 {
                let flag = Arc::new(AtomicBool::new(false));
                let config = RunConfig {
                    cancel: Some(flag.clone()),
                    ..RunConfig::seeded(seed + 1)
                };
                let setter = {
                    let flag = flag.clone();
                    std::thread::spawn(move || {
                        std::thread::sleep(after);
                        let set = Instant::now();
                        flag.store(true, Ordering::Relaxed);
                        set
                    })
                };
                let run = planning::plan_with(&mut ev, map, a, &config, &mut NoObserver);
                let returned = Instant::now();
                let set = setter.join().expect("the setter thread ends");
                if run.stop == Stop::Cancelled {
                    latencies.push(returned.saturating_duration_since(set));
                }
            }
            latencies.sort();
            let ms = |d: Duration| d.as_secs_f64() * 1e3;
            let (median, worst) = match (latencies.get(latencies.len() / 2), latencies.last()) {
                (Some(m), Some(w)) => (format!("{:.3} ms", ms(*m)), format!("{:.3} ms", ms(*w))),
                _ => ("-".into(), "-".into()),
            };
            println!(
                "| {} | {a} | {:.0} ms | {median} | {worst} | {} of {repeats} |",
                map.name,
                ms(after),
                latencies.len()
            );
        }
    }
}
