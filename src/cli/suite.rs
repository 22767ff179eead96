//! `suite`: generated maps with their exact optima (or, on big maps, the
//! references), every solver over seeds; with `--movingai DIR` the Moving
//! AI benchmark's problems instead (`movingai.rs`), and `--merge` to join
//! the shards of such a run.

use std::path::PathBuf;

use clap::Args;

use evopath_engine::suite::{self, Family, Generated, SuiteRun};

use super::experiments::{AlgoArg, Planners, SolverArgs};
use super::output::{note, out, outln};
use super::progress::StatusBar;
use super::{CliResult, Failure, Limit, print_json};

/// The most maps and seeds a suite takes.
const MAX_MAPS: usize = 100_000;
const MAX_SEEDS: u64 = 10_000;

/// `--family`: one of the engine's family names ([`Family::name`]), listed
/// by clap in the help and in its refusal.
fn family_parser() -> impl clap::builder::TypedValueParser<Value = Family> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(Family::ALL.map(Family::name))
        .try_map(|name| name.parse::<Family>())
}

/// The options that make maps, which the Moving AI runner and the merge
/// do not take.
const GENERATING: [&str; 6] = ["family", "maps", "suite_seed", "size", "save", "force"];

/// What a merge does not take: it runs nothing.
const RUNNING: [&str; 6] = ["movingai", "sample", "shard", "seeds", "algo", "set"];

#[derive(Args, Debug)]
pub struct SuiteArgs {
    /// Which family of maps: like the paper's (6-12 cells a side), mazes or
    /// rooms (16-32 cells a side); for big maps (256x256 unless --size)
    /// caves, city (street blocks), doors (rooms joined by doors) or blocks
    /// (scattered rectangles).
    #[arg(long, value_parser = family_parser(), default_value = "paper")]
    pub family: Family,
    /// How many maps [default: 200 for paper, 20 for mazes and rooms, 10
    /// for the big families].
    #[arg(long)]
    pub maps: Option<usize>,
    /// Every map WxH cells (e.g. 512x512) [default: drawn for paper, mazes
    /// and rooms, 256x256 for the others].
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// Run seeds 1..=N of each solver on each map (or problem).
    #[arg(long, default_value_t = 5)]
    pub seeds: u64,
    /// The seed the maps are drawn from (same seed, same maps).
    #[arg(long, default_value_t = 1)]
    pub suite_seed: u64,
    /// Which planners to run: ps, ga, pso, astar, anyangle or all (the
    /// three solvers), comma-separated; a reference runs once a map. The
    /// Moving AI runner always runs both references.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "all")]
    pub algo: Vec<AlgoArg>,
    #[command(flatten)]
    pub solvers: SolverArgs,
    /// Write the maps as TOML files into this folder (made if missing).
    #[arg(long, value_name = "DIR")]
    pub save: Option<PathBuf>,
    /// Replace map files that already exist in the --save folder.
    #[arg(long, requires = "save")]
    pub force: bool,
    /// Run the Moving AI benchmark: the problems of every `.scen` file in
    /// DIR on the `.map` file of DIR its problems name.
    #[arg(long, value_name = "DIR", conflicts_with_all = GENERATING)]
    pub movingai: Option<PathBuf>,
    /// With --movingai: N problems a map, spread evenly over its buckets
    /// [default: every problem].
    #[arg(long, value_name = "N", requires = "movingai")]
    pub sample: Option<usize>,
    /// With --movingai: run the K-th of N disjoint parts (the run's problems
    /// numbered from 0, those whose number is K-1 modulo N); join the parts'
    /// --json files with --merge.
    #[arg(long, value_name = "K/N", requires = "movingai")]
    pub shard: Option<String>,
    /// Join the --json files of the shards of one --movingai run into its
    /// report (refused for files of different runs).
    #[arg(long, value_name = "FILES", num_args = 1.., conflicts_with_all = GENERATING.iter().chain(&RUNNING).chain(&["plain"]))]
    pub merge: Vec<PathBuf>,
    /// Print JSON: the summary and every map and run.
    #[arg(long, conflicts_with = "markdown")]
    pub json: bool,
    /// Print the summary as a markdown table.
    #[arg(long)]
    pub markdown: bool,
}

/// `--size WxH`, checked for `family`.
fn size_of(text: &str, family: Family) -> Result<(usize, usize), Failure> {
    let bad = || Failure::input(format!("--size takes WxH, such as 256x256, not {text:?}"));
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h) = (
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    );
    family
        .check_size(w, h)
        .map_err(|e| Failure::input(format!("--size {text}: {e}")))?;
    Ok((w, h))
}

pub fn suite(args: &SuiteArgs, limit: &Limit) -> CliResult {
    if !args.merge.is_empty() {
        return super::movingai::merge(args);
    }
    if !(1..=MAX_SEEDS).contains(&args.seeds) {
        return Err(Failure::input(format!(
            "--seeds must be in 1..={MAX_SEEDS}, got {}",
            args.seeds
        )));
    }
    if let Some(dir) = &args.movingai {
        return super::movingai::run(dir, args, limit);
    }
    let family = args.family;
    let count = args.maps.unwrap_or(family.default_maps());
    if !(1..=MAX_MAPS).contains(&count) {
        return Err(Failure::input(format!(
            "--maps must be in 1..={MAX_MAPS}, got {count}"
        )));
    }
    let size = args
        .size
        .as_deref()
        .map(|s| size_of(s, family))
        .transpose()?;
    let mut maps: Vec<Generated> = {
        let _progress = StatusBar::start("generating maps", None);
        suite::generate_all_sized(family, args.suite_seed, count, size)
    };
    for g in &mut maps {
        args.solvers.apply(&mut g.map)?;
    }
    if let Some(dir) = &args.save {
        save(dir, &maps, args.force)?;
    }
    let planners = Planners::of(&args.algo);
    let progress = StatusBar::start("suite", Some(count as u64));
    let spec = SuiteRun {
        family,
        suite_seed: args.suite_seed,
        algorithms: &planners.algorithms,
        references: &planners.references,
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
    print_suite(&result)
}

/// `suite` without `--json` or `--markdown`.
fn print_suite(result: &suite::Suite) -> CliResult {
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
    let references = result.reference_maps > 0;
    if references {
        outln!(
            "{} maps are out of the exact search's reach: their runs are measured against the better of A* and any-angle (ref gap), with no success",
            result.reference_maps
        );
    }
    let extra = if references {
        format!(" {:>10} {:>10}", "ref med", "ref worst")
    } else {
        String::new()
    };
    outln!(
        "{:<8} {:>6} {:>16} {:>9} {:>10} {:>10}{extra} {:>22} {:>15}",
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
        let success = if s.success_rate.is_finite() {
            format!(
                "{:>7.1}% {:>7}",
                100.0 * s.success_rate,
                format!("({})", s.successes)
            )
        } else {
            format!("{:>16}", "n/a")
        };
        let extra = if references {
            format!(
                " {:>10} {:>10}",
                suite::percent(s.gap_to_reference_median),
                suite::percent(s.gap_to_reference_worst)
            )
        } else {
            String::new()
        };
        outln!(
            "{:<8} {:>6} {success} {:>8.1}% {:>10} {:>10}{extra} {:>8.0} ({:.0}-{:.0}) {:>7.2} ({:.2})",
            s.algorithm.name(),
            s.runs,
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

/// Every map as `DIR/<name>.toml`, all or nothing; refuses to replace a
/// file without `force` (checked before any write and again at write
/// time), and a link or anything but a regular file even with it.
fn save(dir: &std::path::Path, maps: &[Generated], force: bool) -> CliResult {
    let texts: Vec<(String, String)> = maps
        .iter()
        .map(|g| (format!("{}.toml", g.map.name), g.map.to_toml()))
        .collect();
    let set: Vec<(&str, &[u8])> = texts
        .iter()
        .map(|(n, t)| (n.as_str(), t.as_bytes()))
        .collect();
    evopath_engine::save::save_set(dir, &set, force).map_err(super::report::set_failure)?;
    note(&format!("saved {} maps to {}", maps.len(), dir.display()));
    Ok(())
}
