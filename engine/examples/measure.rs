//! Measure solvers on the built-in maps, for choosing defaults:
//!
//! `cargo run --release --example measure -- SEEDS [ps|ga|pso|all] [key=value ...]`
//!
//! Each `key=value` changes a setting through the map-file keys, the same
//! as `evopath --set`: e.g. `ps.restarts=20`, `ps.complete_poll=true`,
//! `ps.poll_order=consecutive`, `ga.population=80`, `ga.encoding=gray`,
//! `pso.swarm=40`, `gamma=20`.
//! Each seed runs `REPS` times (environment, default 3) and keeps the least
//! elapsed time, which filters out preemption on a shared machine. Runs on
//! a map share one evaluator (as `evopath compare` does); `COLD=1` gives
//! every run a fresh one (as `plan` does). `BUDGETS=1000,10000` also prints
//! how many runs hold the exact optimum after each number of evaluations.

use evopath_engine::experiment::{exact_objective, summarize};
use evopath_engine::map::Map;
use evopath_engine::objective::Evaluator;
use evopath_engine::planning::{plan, plan_with};
use evopath_engine::solver::{Algorithm, NoObserver, RunConfig};

/// Apply `key=value` through the map-file keys (`evopath --set` uses the same).
fn set(map: &mut Map, kv: &str) -> Result<(), String> {
    let (k, v) = kv.split_once('=').ok_or(format!("{kv}: not key=value"))?;
    *map = map.with_setting(k, v).map_err(|e| format!("{kv}: {e}"))?;
    Ok(())
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let seeds: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(30);
    let algos: Vec<Algorithm> = match args.get(2).map(String::as_str) {
        Some("all") | None => Algorithm::ALL.to_vec(),
        Some(a) => vec![a.parse()?],
    };
    let cold = std::env::var("COLD").is_ok();
    let reps: usize = std::env::var("REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    for name in ["initial", "modified", "ztype"] {
        let Some(mut map) = Map::builtin(name) else {
            continue;
        };
        for kv in args.iter().skip(3) {
            set(&mut map, kv)?;
        }
        let opt = exact_objective(&map);
        let mut ev = Evaluator::new(&map);
        for &a in &algos {
            let first: u64 = std::env::var("SEED0")
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(1);
            let runs: Vec<_> = (first..first + seeds)
                .map(|seed| {
                    let o = RunConfig {
                        seed,
                        ..Default::default()
                    };
                    let mut once = || {
                        if cold {
                            plan(&map, a, &o, &mut NoObserver)
                        } else {
                            plan_with(&mut ev, &map, a, &o, &mut NoObserver)
                        }
                    };
                    let mut r = once();
                    for _ in 1..reps {
                        r.elapsed = r.elapsed.min(once().elapsed);
                    }
                    r
                })
                .collect();
            if std::env::var("WHEN").is_ok() {
                // Iteration and evaluations at which each run first held its
                // final best.
                let mut at: Vec<(usize, usize)> = runs
                    .iter()
                    .map(|r| {
                        let last = r.trace.last().map_or(f64::NAN, |t| t.best);
                        r.trace
                            .iter()
                            .find(|t| t.best == last)
                            .map_or((0, 0), |t| (t.iteration, t.evaluations))
                    })
                    .collect();
                at.sort();
                let evals: Vec<usize> = at.iter().map(|a| a.1).collect();
                println!(
                    "{name:8} {} final best first held at iteration p50 {} p90 {} max {}; evaluations p50 {} max {}",
                    a.name(),
                    at[at.len() / 2].0,
                    at[at.len() * 9 / 10].0,
                    at[at.len() - 1].0,
                    {
                        let mut e = evals.clone();
                        e.sort();
                        e[e.len() / 2]
                    },
                    evals.iter().max().unwrap()
                );
            }
            if let (Ok(list), Some(o)) = (std::env::var("BUDGETS"), opt) {
                // Success at each budget: the runs whose best so far is the
                // exact optimum after that many evaluations (a run cut at a
                // budget is the same run up to it).
                let shares: Vec<String> = list
                    .split(',')
                    .filter_map(|b| b.trim().parse::<usize>().ok())
                    .map(|budget| {
                        let hits = runs
                            .iter()
                            .filter(|r| {
                                r.trace
                                    .iter()
                                    .take_while(|t| t.evaluations <= budget)
                                    .any(|t| t.best <= o + 1e-9)
                            })
                            .count();
                        format!("{budget}:{hits}")
                    })
                    .collect();
                println!(
                    "{name:8} {:4} success at budgets {}",
                    a.name(),
                    shares.join(" ")
                );
            }
            let s = summarize(a, &runs, opt);
            println!(
                "{name:8} {:4} success {:>2}/{} feasible {:>2} median {:.4} worst {:.4} time {:>7.1}us p10 {:>7.1} p90 {:>7.1} evals {:>6.0} iters {:>5.0}",
                s.algorithm.name(),
                s.successes.unwrap_or(0),
                s.runs,
                s.feasible,
                s.objective.median,
                s.objective.worst,
                s.time_median_ms,
                s.time_p10_ms,
                s.time_p90_ms,
                s.evaluations_median,
                s.iterations_median
            );
        }
    }
    Ok(())
}
