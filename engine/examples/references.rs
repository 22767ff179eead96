//! The reference planners (A*, any-angle) on the shipped Moving AI maps:
//! time per plan, A*'s length against the scenario file's, how the
//! any-angle length compares with A*'s (shorter, equal to 1e-9, longer;
//! the worst ratio), and, where the optimal any-angle search over cell
//! centres runs, the planner's gap to it (mean and worst, in percent, and
//! on how many problems it is optimal).
//!
//! `cargo run --release -p evopath-engine --example references -- [EVERY] [OPTIMAL_LIMIT] [MAP]`
//!
//! EVERY (default 1) takes every EVERY-th problem of each scenario file;
//! OPTIMAL_LIMIT (default 3000) is the most candidate centres the optimal
//! search may take (0: do not run it); MAP, if given, runs only the maps
//! whose file name contains it.

use std::time::{Duration, Instant};

use evopath_engine::map::movingai::{apply_problem, parse_map, parse_scen};
use evopath_engine::reference::anyangle;
use evopath_engine::reference::astar;

const FILES: [(&str, &str); 7] = [
    ("maze-32-32-2.map", "maze-32-32-2-even-1.scen"),
    ("random-32-32-10.map", "random-32-32-10-even-1.scen"),
    ("room-32-32-4.map", "room-32-32-4-even-1.scen"),
    ("arena.map", "arena.map.scen"),
    ("den312d.map", "den312d.map.scen"),
    ("Berlin_0_256.map", "Berlin_0_256.map.scen"),
    ("maze512-1-0.map", "maze512-1-0-every-100th.map.scen"),
];

fn median(v: &mut [Duration]) -> Duration {
    v.sort();
    v.get(v.len() / 2).copied().unwrap_or_default()
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let every: usize = args
        .first()
        .map_or(Ok(1), |a| a.parse())
        .map_err(|e| format!("EVERY: {e}"))?;
    let limit: usize = args
        .get(1)
        .map_or(Ok(3000), |a| a.parse())
        .map_err(|e| format!("OPTIMAL_LIMIT: {e}"))?;
    let only = args.get(2).cloned().unwrap_or_default();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../maps/movingai");
    println!(
        "{:<20} {:>5} {:>9} {:>9} {:>9} {:>9} {:>5} {:>5} {:>5} {:>9} {:>7} {:>12}",
        "map",
        "probs",
        "A* med",
        "A* max",
        "any med",
        "any max",
        "<",
        "=",
        ">",
        "worst",
        "opt n",
        "gap mean/max n"
    );
    for (map_file, scen_file) in FILES.into_iter().filter(|(m, _)| m.contains(&only)) {
        let read = |f: &str| {
            std::fs::read_to_string(format!("{dir}/{f}")).map_err(|e| format!("{f}: {e}"))
        };
        let base = parse_map(&read(map_file)?, map_file).map_err(|e| format!("{map_file}: {e}"))?;
        let scen_text = read(scen_file)?;
        let problems = parse_scen(&scen_text).map_err(|e| format!("{scen_file}: {e}"))?;
        let lines: Vec<&str> = scen_text.lines().collect();
        let (mut ta, mut tb) = (Vec::new(), Vec::new());
        let (mut less, mut equal, mut more, mut worst) = (0, 0, 0, 0.0f64);
        let (mut optimal_runs, mut gap_sum, mut gap_max, mut theta_optimal) = (0, 0.0, 0.0f64, 0);
        for p in problems.iter().step_by(every.max(1)) {
            let mut map = base.clone();
            apply_problem(&mut map, map_file, p).map_err(|e| format!("{scen_file}: {e}"))?;
            let t = Instant::now();
            let a = astar::plan(&map);
            ta.push(t.elapsed());
            let t = Instant::now();
            let b = anyangle::plan(&map);
            tb.push(t.elapsed());
            let (Some(a), Some(b)) = (a, b) else {
                return Err(format!("{scen_file} line {}: no path", p.line));
            };
            // 1e-6, or a unit of the file's last printed digit where it prints
            // fewer decimals (the older files print six significant digits).
            let printed = lines
                .get(p.line - 1)
                .and_then(|l| l.split('\t').nth(8))
                .unwrap_or("");
            let decimals = printed.trim().split('.').nth(1).map_or(0, str::len);
            let precision = 10f64.powi(-(decimals as i32)).max(1e-6);
            if (a.length - p.optimal_length).abs() > precision {
                return Err(format!(
                    "{scen_file} line {}: A* {} against {}",
                    p.line, a.length, p.optimal_length
                ));
            }
            let tolerance = 1e-9 * a.length;
            if b.length < a.length - tolerance {
                less += 1;
            } else if b.length <= a.length + tolerance {
                equal += 1;
            } else {
                more += 1;
            }
            worst = worst.max(b.length / a.length);
            if limit > 0
                && let Ok(Some(o)) = anyangle::optimal(&map, limit)
            {
                optimal_runs += 1;
                let gap = b.length / o.length - 1.0;
                gap_sum += gap;
                gap_max = gap_max.max(gap);
                if gap <= 1e-9 {
                    theta_optimal += 1;
                }
            }
        }
        let n = ta.len();
        let max = |v: &[Duration]| v.iter().max().copied().unwrap_or_default();
        let (ma, mb) = (max(&ta), max(&tb));
        let gap = if optimal_runs > 0 {
            format!(
                "{:.4}%/{:.3}% {}",
                100.0 * gap_sum / optimal_runs as f64,
                100.0 * gap_max,
                theta_optimal
            )
        } else {
            "-".into()
        };
        println!(
            "{:<20} {:>5} {:>9.2?} {:>9.2?} {:>9.2?} {:>9.2?} {:>5} {:>5} {:>5} {:>9.6} {:>7} {:>12}",
            map_file,
            n,
            median(&mut ta),
            ma,
            median(&mut tb),
            mb,
            less,
            equal,
            more,
            worst,
            optimal_runs,
            gap
        );
    }
    Ok(())
}
