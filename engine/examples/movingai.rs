//! The solvers against the exact optimum on Moving AI benchmark maps of at
//! most 1024 cells, as a markdown table:
//!
//! `cargo run --release --example movingai -- DIR [SEEDS] [EVERY] [key=value ...]`
//!
//! For each `NAME.map` in DIR of at most 32 x 32 cells with a scenario file
//! (`NAME-even-1.scen` or `NAME.map.scen`), problems 1, 1 + EVERY, 1 + 2
//! EVERY, ... (default every 10th) are imported as `evopath import` does,
//! with the fewest waypoints m that admit a feasible path (one fewer than
//! the fewest segments of a feasible path through cell centres). Each row
//! gives the exact optimum and its time, and each solver's share of seeds
//! 1..=SEEDS (default 30) that reach it and its median time per run.
//! `key=value` changes a setting, as `evopath --set` does.

use std::path::Path;
use std::time::Instant;

use evopath_engine::experiment::{SUCCESS_TOLERANCE, quantile};
use evopath_engine::map::movingai;
use evopath_engine::objective::{Evaluator, Segments};
use evopath_engine::optimum;
use evopath_engine::planning::{fewest_links, plan_with};
use evopath_engine::solver::{Algorithm, NoObserver, RunConfig};

fn scenario_of(dir: &Path, name: &str) -> Option<std::path::PathBuf> {
    [format!("{name}-even-1.scen"), format!("{name}.map.scen")]
        .into_iter()
        .map(|f| dir.join(f))
        .find(|p| p.exists())
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let dir = Path::new(args.get(1).ok_or("give the folder of the .map files")?);
    let seeds: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(30);
    let every: usize = args
        .get(3)
        .and_then(|s| s.parse().ok())
        .unwrap_or(10)
        .max(1);
    let settings: Vec<&String> = args.iter().skip(4).collect();
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .flatten()
        .filter_map(|e| {
            let f = e.file_name().to_string_lossy().to_string();
            f.strip_suffix(".map").map(str::to_string)
        })
        .collect();
    names.sort();
    println!(
        "| map | problem | m | exact optimum | exact ms | PS | GA | PSO | PS ms | GA ms | PSO ms |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let mut totals = [(0usize, 0usize); 3];
    for name in names {
        let map_path = dir.join(format!("{name}.map"));
        let text = std::fs::read_to_string(&map_path).map_err(|e| e.to_string())?;
        let base = movingai::parse_map(&text, &name).map_err(|e| format!("{name}: {e}"))?;
        if base.cells() > optimum::MAX_CELLS {
            continue;
        }
        let Some(scen) = scenario_of(dir, &name) else {
            continue;
        };
        let scen_text = std::fs::read_to_string(&scen).map_err(|e| e.to_string())?;
        let problems = movingai::parse_scen(&scen_text).map_err(|e| format!("{name}: {e}"))?;
        for (i, p) in problems.iter().enumerate().step_by(every) {
            let mut map = base.clone();
            movingai::apply_problem(&mut map, &format!("{name}.map"), p)
                .map_err(|e| format!("{name} problem {}: {e}", i + 1))?;
            for kv in &settings {
                let (k, v) = kv.split_once('=').ok_or(format!("{kv}: not key=value"))?;
                map = map.with_setting(k, v).map_err(|e| format!("{kv}: {e}"))?;
            }
            let segments = Segments::of(&map);
            let Some(links) = fewest_links(&map, &segments) else {
                continue;
            };
            map.planner.waypoints = links.saturating_sub(1).clamp(1, 16);
            let clock = Instant::now();
            let found = optimum::exact_with(
                &map,
                segments.clone(),
                &evopath_engine::solver::RunConfig::default(),
            )
            .map_err(|e| format!("{name} problem {}: {e}", i + 1))?;
            let exact_ms = clock.elapsed().as_secs_f64() * 1e3;
            let Some(best) = found else { continue };
            let target = best.breakdown.objective;
            let mut ev = Evaluator::with_segments(&map, segments);
            let mut shares = Vec::new();
            let mut times = Vec::new();
            for (k, a) in Algorithm::ALL.into_iter().enumerate() {
                let mut ms = Vec::new();
                let mut hits = 0;
                for seed in 1..=seeds {
                    let options = RunConfig {
                        seed,
                        ..RunConfig::default()
                    };
                    let run = plan_with(&mut ev, &map, a, &options, &mut NoObserver);
                    ms.push(run.elapsed.as_secs_f64() * 1e3);
                    if (run.breakdown.objective - target).abs() <= SUCCESS_TOLERANCE {
                        hits += 1;
                    }
                }
                ms.sort_by(f64::total_cmp);
                totals[k].0 += hits;
                totals[k].1 += seeds as usize;
                shares.push(format!("{hits}/{seeds}"));
                times.push(format!("{:.1}", quantile(&ms, 0.5)));
            }
            println!(
                "| {name} | {} | {} | {target:.4} | {exact_ms:.0} | {} | {} |",
                i + 1,
                map.planner.waypoints,
                shares.join(" | "),
                times.join(" | ")
            );
        }
    }
    let share = |(h, n): (usize, usize)| 100.0 * h as f64 / n.max(1) as f64;
    println!(
        "\nAll rows: PS {:.1}%, GA {:.1}%, PSO {:.1}% of runs at the exact optimum.",
        share(totals[0]),
        share(totals[1]),
        share(totals[2])
    );
    Ok(())
}
