//! `suite`: generated maps with their exact optima, every solver over seeds.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use evopath_engine::suite::{self, Family, Generated, SuiteRun};

use super::experiments::{AlgoArg, SolverArgs};
use super::output::{note, out, outln};
use super::progress::StatusBar;
use super::{CliResult, Failure, Limit, print_json};

/// The most maps and seeds a suite takes.
const MAX_MAPS: usize = 100_000;
const MAX_SEEDS: u64 = 10_000;

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum FamilyArg {
    Paper,
    Mazes,
    Rooms,
}

impl From<FamilyArg> for Family {
    fn from(f: FamilyArg) -> Family {
        match f {
            FamilyArg::Paper => Family::Paper,
            FamilyArg::Mazes => Family::Mazes,
            FamilyArg::Rooms => Family::Rooms,
        }
    }
}

#[derive(Args, Debug)]
pub struct SuiteArgs {
    /// Which family of maps: like the paper's (6-12 cells a side), mazes or
    /// rooms (16-32 cells a side).
    #[arg(long, value_enum, default_value = "paper")]
    pub family: FamilyArg,
    /// How many maps [default: 200 for paper, 20 for mazes and rooms].
    #[arg(long)]
    pub maps: Option<usize>,
    /// Run seeds 1..=N of each solver on each map.
    #[arg(long, default_value_t = 5)]
    pub seeds: u64,
    /// The seed the maps are drawn from (same seed, same maps).
    #[arg(long, default_value_t = 1)]
    pub suite_seed: u64,
    /// Which solvers to run.
    #[arg(long, value_enum, default_value = "all")]
    pub algo: AlgoArg,
    #[command(flatten)]
    pub solvers: SolverArgs,
    /// Write the maps as TOML files into this folder (made if missing).
    #[arg(long, value_name = "DIR")]
    pub save: Option<PathBuf>,
    /// Replace map files that already exist in the --save folder.
    #[arg(long, requires = "save")]
    pub force: bool,
    /// Print JSON: the summary and every map and run.
    #[arg(long, conflicts_with = "markdown")]
    pub json: bool,
    /// Print the summary as a markdown table.
    #[arg(long)]
    pub markdown: bool,
}

pub fn suite(args: &SuiteArgs, limit: &Limit) -> CliResult {
    let family = Family::from(args.family);
    let count = args.maps.unwrap_or(family.default_maps());
    if !(1..=MAX_MAPS).contains(&count) {
        return Err(Failure::input(format!(
            "--maps must be in 1..={MAX_MAPS}, got {count}"
        )));
    }
    if !(1..=MAX_SEEDS).contains(&args.seeds) {
        return Err(Failure::input(format!(
            "--seeds must be in 1..={MAX_SEEDS}, got {}",
            args.seeds
        )));
    }
    let mut maps: Vec<Generated> = {
        let _progress = StatusBar::start("generating maps", None);
        suite::generate_all(family, args.suite_seed, count)
    };
    for g in &mut maps {
        args.solvers.apply(&mut g.map)?;
    }
    if let Some(dir) = &args.save {
        save(dir, &maps, args.force)?;
    }
    let algorithms = args.algo.algorithms();
    let progress = StatusBar::start("suite", Some(count as u64));
    let spec = SuiteRun {
        family,
        suite_seed: args.suite_seed,
        algorithms: &algorithms,
        seeds: args.seeds,
        config: limit.config(Some(&progress)),
    };
    let result = suite::run(&maps, &spec).map_err(|e| Failure {
        message: format!("{}: {e}", limit.reached("suite")),
        code: 1,
    })?;
    drop(progress);
    if args.json {
        return print_json(&result);
    }
    if args.markdown {
        out!("{}", result.markdown());
        return Ok(());
    }
    outln!(
        "suite {} (seed {}): {} maps, {} with a feasible path, seeds 1..={}; exact optimum median {:.1} ms, worst {:.1} ms",
        result.family,
        result.suite_seed,
        result.maps,
        result.solvable,
        result.seeds,
        result.exact_median_ms,
        result.exact_worst_ms
    );
    outln!(
        "{:<5} {:>6} {:>16} {:>9} {:>10} {:>10} {:>22} {:>15}",
        "algo",
        "runs",
        "success",
        "feasible",
        "gap med",
        "gap worst",
        "evals med (p10-p90)",
        "ms med (p90)"
    );
    for s in &result.summaries {
        outln!(
            "{:<5} {:>6} {:>7.1}% {:>7} {:>8.1}% {:>10} {:>10} {:>8.0} ({:.0}-{:.0}) {:>7.2} ({:.2})",
            s.algorithm.name(),
            s.runs,
            100.0 * s.success_rate,
            format!("({})", s.successes),
            100.0 * s.feasible_rate,
            suite::percent(s.gap_median),
            suite::percent(s.gap_worst),
            s.evaluations_median,
            s.evaluations_p10,
            s.evaluations_p90,
            s.time_median_ms,
            s.time_p90_ms
        );
    }
    Ok(())
}

/// Every map as `DIR/<name>.toml`; refuses to replace a file without
/// `force`, before writing any.
fn save(dir: &std::path::Path, maps: &[Generated], force: bool) -> CliResult {
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::input(format!("{}: cannot make the folder: {e}", dir.display())))?;
    let path = |g: &Generated| dir.join(format!("{}.toml", g.map.name));
    if !force
        && let Some(g) = maps
            .iter()
            .find(|g| std::fs::symlink_metadata(path(g)).is_ok())
    {
        return Err(Failure::input(format!(
            "{} exists: pass --force to replace the suite's files, or choose another --save folder",
            path(g).display()
        )));
    }
    for g in maps {
        g.map
            .save(&path(g))
            .map_err(|e| Failure::input(e.to_string()))?;
    }
    note(&format!("saved {} maps to {}", maps.len(), dir.display()));
    Ok(())
}
