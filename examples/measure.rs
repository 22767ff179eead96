//! Measure solvers on the built-in maps, for choosing defaults:
//!
//! `cargo run --release --example measure -- SEEDS [ps|ga|pso|all] [key=value ...]`
//!
//! Keys override settings, e.g. `ps.restarts=20`, `ps.complete=1`,
//! `ps.alternate=2`, `ps.diagonals=0`, `ps.order=consecutive|success|random`,
//! `ps.expansion=2`, `ps.evals=2000`, `ga.population=80`, `ga.encoding=gray`,
//! `ga.hybrid=1`, `pso.swarm=40`, `pso.hybrid=1`.
//! Each seed runs `REPS` times (environment, default 3) and keeps the least
//! elapsed time, which filters out preemption on a shared machine. Runs on
//! a map share one evaluator (as `evopath compare` does); `COLD=1` gives
//! every run a fresh one (as `plan` does).

use evopath::experiment::{exact_objective, summarize};
use evopath::map::Map;
use evopath::objective::Evaluator;
use evopath::planning::{plan, plan_with};
use evopath::solver::pattern_search::RestartFrom;
use evopath::solver::{Algorithm, Encoding, NoObserver, PlanOptions, Selection};

fn set(map: &mut Map, kv: &str) -> Result<(), String> {
    let (k, v) = kv.split_once('=').ok_or(format!("{kv}: not key=value"))?;
    let f: f64 = v.parse().unwrap_or(0.0);
    let n = f as usize;
    let (ps, ga, pso) = (
        &mut map.planner.ps,
        &mut map.planner.ga,
        &mut map.planner.pso,
    );
    match k {
        "ps.restarts" => ps.restarts = n,
        "ps.complete" => ps.complete_poll = n != 0,
        "ps.best" => (ps.restart_from, ps.perturb) = (RestartFrom::Best, n),
        "ps.radius" => ps.poll_radius = n,
        "ps.polish" => ps.polish_radius = n,
        "ga.polish" => ga.polish = n != 0,
        "pso.polish" => pso.polish = n != 0,
        "ps.relink" => ps.restart_from = RestartFrom::Relink,
        "ps.alternate" => (ps.restart_from, ps.perturb) = (RestartFrom::Alternate, n),
        "ga.population" => ga.population = n,
        "ga.generations" => ga.generations = n,
        "ga.stall" => ga.stall = n,
        "ga.bits" => ga.bits = n as u32,
        "ga.mutation" => ga.mutation_rate = f,
        "ga.crossover" => ga.crossover_fraction = f,
        "ga.elite" => ga.elite_fraction = f,
        "ga.tournament" => (ga.selection, ga.tournament) = (Selection::Tournament, n),
        "ga.encoding" => {
            ga.encoding = match v {
                "gray" => Encoding::Gray,
                "real" => Encoding::Real,
                _ => Encoding::Binary,
            }
        }
        "ga.hybrid" => ga.hybrid = n != 0,
        "ga.waypoint" => ga.waypoint_mutation = f,
        "ga.restarts" => ga.restarts = n,
        "ga.perturb" => ga.restart_perturb = n,
        "ga.crossmut" => ga.mutate_crossover_children = n != 0,
        "pso.perturb" => pso.restart_perturb = n,
        "pso.local" => pso.local_search = n,
        "pso.radius" => pso.local_radius = n,
        "ga.local" => ga.local_search = n,
        "ga.radius" => ga.local_radius = n,
        "pso.hybrid" => pso.hybrid = n != 0,
        "ps.diagonals" => ps.diagonals = n != 0,
        "ps.expansion" => ps.expansion = f,
        "ps.order" => {
            ps.poll_order = match v {
                "success" => evopath::solver::PollOrder::Success,
                "random" => evopath::solver::PollOrder::Random,
                _ => evopath::solver::PollOrder::Consecutive,
            }
        }
        "ps.evals" => ps.evaluations_per_variable = n,
        "pso.swarm" => pso.swarm = n,
        "pso.iterations" => pso.iterations = n,
        "pso.stall" => pso.stall = n,
        "pso.restarts" => pso.restarts = n,
        "pso.w" => pso.inertia = f,
        "pso.c1" => pso.c1 = f,
        "pso.c2" => pso.c2 = f,
        "pso.vclamp" => pso.velocity_clamp = f,
        _ => return Err(format!("unknown key {k}")),
    }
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
                    let o = PlanOptions {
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
            let s = summarize(a, &runs, opt);
            println!(
                "{name:8} {:4} success {:>2}/{} feasible {:>2} median {:.4} worst {:.4} time {:>7.1}us p10 {:>7.1} p90 {:>7.1} evals {:>6.0} iters {:>5.0}",
                s.algorithm.name(),
                s.successes.unwrap_or(0),
                s.runs,
                s.feasible,
                s.objective.median,
                s.objective.worst,
                s.time_median_us,
                s.time_p10_us,
                s.time_p90_us,
                s.evaluations_median,
                s.iterations_median
            );
        }
    }
    Ok(())
}
