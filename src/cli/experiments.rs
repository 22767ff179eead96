//! `run`, `compare` and `scenario`: plan with the solvers and reproduce the
//! paper's tables.

use clap::{Args, ValueEnum};
use serde::Serialize;

use evopath_engine::experiment;
use evopath_engine::map::{Map, MapErrorKind};
use evopath_engine::method::Method;
use evopath_engine::objective::{Breakdown, Evaluator};
use evopath_engine::planning;
use evopath_engine::reference::{self, ReferencePlanner};
use evopath_engine::scenario;
use evopath_engine::solver::{self, Algorithm};

use super::output::{escape_display, out, outln};
use super::progress::StatusBar;
use super::{CliResult, Failure, Limit, MapArg, Overrides, load_map_with, map_label, print_json};

/// The most seeds `compare` takes.
pub const MAX_SEEDS: u64 = 100_000;

/// A planner of `run`, `compare` and `suite`: a solver, a reference, or
/// `all` (the three solvers). Given as a comma-separated list
/// (`--algo all,astar,anyangle`).
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum AlgoArg {
    Ps,
    Ga,
    Pso,
    /// The benchmark's A* (a reference: deterministic, runs once).
    Astar,
    /// Any-angle paths between cell centres (a reference, runs once).
    Anyangle,
    /// The three solvers.
    All,
}

impl AlgoArg {
    fn methods(self) -> Vec<Method> {
        match self {
            AlgoArg::Ps => vec![Method::Solver(Algorithm::Ps)],
            AlgoArg::Ga => vec![Method::Solver(Algorithm::Ga)],
            AlgoArg::Pso => vec![Method::Solver(Algorithm::Pso)],
            AlgoArg::Astar => vec![Method::Reference(ReferencePlanner::Astar)],
            AlgoArg::Anyangle => vec![Method::Reference(ReferencePlanner::AnyAngle)],
            AlgoArg::All => Algorithm::ALL.map(Method::Solver).to_vec(),
        }
    }
}

/// The solvers of a solver-only command (`scenario`), or `all`.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverArg {
    Ps,
    Ga,
    Pso,
    All,
}

impl SolverArg {
    pub fn algorithms(self) -> Vec<Algorithm> {
        match self {
            SolverArg::Ps => vec![Algorithm::Ps],
            SolverArg::Ga => vec![Algorithm::Ga],
            SolverArg::Pso => vec![Algorithm::Pso],
            SolverArg::All => Algorithm::ALL.to_vec(),
        }
    }
}

/// The planners an `--algo` list names, each once, in table order: the
/// solvers, then the references.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Planners {
    pub algorithms: Vec<Algorithm>,
    pub references: Vec<ReferencePlanner>,
}

impl Planners {
    pub fn of(list: &[AlgoArg]) -> Planners {
        let methods: Vec<Method> = list.iter().flat_map(|a| a.methods()).collect();
        Planners {
            algorithms: Algorithm::ALL
                .into_iter()
                .filter(|&a| methods.contains(&Method::Solver(a)))
                .collect(),
            references: ReferencePlanner::ALL
                .into_iter()
                .filter(|&r| methods.contains(&Method::Reference(r)))
                .collect(),
        }
    }
}

/// Settings that override the map's own, through the same keys, types and
/// checks as a map file.
#[derive(Args, Debug, Clone, Default)]
pub struct SolverArgs {
    /// The three methods without our extensions (no restarts, local search
    /// or polish; MATLAB's 2N poll): the paper's algorithms. `--set` applies
    /// on top.
    #[arg(long)]
    pub plain: bool,
    /// Change one setting of the map, KEY=VALUE with a map-file key:
    /// an objective or planner key (alpha, gamma, waypoints, mode, ...) or a
    /// solver's (ps.restarts, ga.population, ga.encoding, pso.swarm, ...),
    /// or a `[drive]` key (drive.speed, drive.margin, ...).
    /// Repeatable; later ones win.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl SolverArgs {
    /// Apply to the map and check it as a map file is checked.
    pub fn apply(&self, map: &mut Map) -> CliResult {
        if self.plain {
            let p = &mut map.planner;
            p.ps = solver::PsSettings::plain();
            p.ga = solver::GaSettings::plain();
            p.pso = solver::PsoSettings::plain();
        }
        for item in &self.set {
            // What the message quotes of the item: escaped, and cut when
            // long, so that the explanation after it is always there.
            let shown = evopath_engine::text::echo(item);
            let Some((key, value)) = item.split_once('=') else {
                return Err(Failure::input(format!(
                    "--set {shown}: give KEY=VALUE, for example --set ga.population=100"
                )));
            };
            *map = map.with_setting(key.trim(), value).map_err(|e| match e {
                // It names the key already.
                MapErrorKind::UnknownSetting(_) => Failure::input(format!("--set: {e}")),
                e => Failure::input(format!("--set {shown}: {e}")),
            })?;
        }
        Ok(())
    }
}

/// Load the map with the planner and solver overrides applied.
pub(super) fn load(
    map: &MapArg,
    overrides: &Overrides,
    solvers: &SolverArgs,
) -> Result<Map, Failure> {
    let mut m = load_map_with(map.spec(), overrides)?;
    solvers.apply(&mut m)?;
    // `waypoints = "auto"` is chosen once, before anything plans.
    Ok(evopath_engine::planning::resolved(&m).into_owned())
}

#[derive(Args, Debug)]
pub struct RunArgs {
    #[command(flatten)]
    pub map: MapArg,
    /// Which planners to run: ps, ga, pso, astar, anyangle or all (the
    /// three solvers), comma-separated.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "all")]
    pub algo: Vec<AlgoArg>,
    /// Random seed (same seed, same result; the references draw none).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub overrides: Overrides,
    #[command(flatten)]
    pub solvers: SolverArgs,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct CompareArgs {
    #[command(flatten)]
    pub map: MapArg,
    /// Which planners to compare: ps, ga, pso, astar, anyangle or all (the
    /// three solvers), comma-separated. A reference runs once.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "all")]
    pub algo: Vec<AlgoArg>,
    /// Run seeds 1..=N.
    #[arg(long, default_value_t = 30)]
    pub seeds: u64,
    #[command(flatten)]
    pub overrides: Overrides,
    #[command(flatten)]
    pub solvers: SolverArgs,
    /// Print JSON.
    #[arg(long, conflicts_with = "markdown")]
    pub json: bool,
    /// Print a markdown table in the layout of the paper's Table 2.
    #[arg(long)]
    pub markdown: bool,
}

#[derive(Args, Debug)]
pub struct ScenarioArgs {
    #[command(flatten)]
    pub map: MapArg,
    /// Which solvers to run.
    #[arg(long, value_enum, default_value = "all")]
    pub algo: SolverArg,
    /// Random seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Replan every step from scratch instead of from the previous best.
    #[arg(long)]
    pub cold: bool,
    #[command(flatten)]
    pub overrides: Overrides,
    #[command(flatten)]
    pub solvers: SolverArgs,
    /// Print JSON.
    #[arg(long, conflicts_with = "markdown")]
    pub json: bool,
    /// Print a markdown table in the layout of the paper's Table 1.
    #[arg(long)]
    pub markdown: bool,
}

#[derive(Serialize)]
struct RunJson {
    map: String,
    seed: u64,
    /// The waypoints m of every run (the choice of `waypoints = "auto"`).
    waypoints: usize,
    results: Vec<RunRecord>,
}

/// One planner's result. A reference searches without evaluating the
/// objective (its path is scored once): its iterations and evaluations are
/// 0, `expanded` counts the nodes its searches expanded, and its stop is
/// `found` or `no-path`.
#[derive(Serialize)]
struct RunRecord {
    algorithm: Method,
    #[serde(flatten)]
    breakdown: Breakdown,
    iterations: usize,
    evaluations: usize,
    time_ms: f64,
    stop: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    expanded: Option<usize>,
}

pub fn run(args: &RunArgs, limit: &Limit) -> CliResult {
    let map = load(&args.map, &args.overrides, &args.solvers)?;
    let planners = Planners::of(&args.algo);
    let config = limit.config(None);
    let progress = StatusBar::start("planning", None);
    let mut records: Vec<RunRecord> = planners
        .algorithms
        .iter()
        .map(|&a| {
            let options = config.for_run(args.seed, None);
            let mut observer = |it: &solver::Iteration<'_>| {
                if it.iteration.is_multiple_of(16) {
                    progress.message(format!(
                        "{a}: iteration {}, best {:.4}",
                        it.iteration, it.best_cost.objective
                    ));
                }
            };
            let r = planning::plan(&map, a, &options, &mut observer);
            RunRecord {
                algorithm: a.into(),
                iterations: r.iterations,
                evaluations: r.evaluations,
                time_ms: r.elapsed.as_secs_f64() * 1e3,
                stop: r.stop.name(),
                breakdown: r.breakdown,
                expanded: None,
            }
        })
        .collect();
    let mut ev = Evaluator::new(&map);
    for &p in &planners.references {
        progress.message(format!("{p}: searching"));
        let r = reference::run(p, &map, &mut ev);
        records.push(RunRecord {
            algorithm: p.into(),
            iterations: 0,
            evaluations: 0,
            time_ms: r.elapsed.as_secs_f64() * 1e3,
            stop: if r.path.is_some() { "found" } else { "no-path" },
            expanded: Some(r.expanded()),
            breakdown: r.breakdown,
        });
    }
    drop(progress);
    let cut: Vec<&str> = records
        .iter()
        .filter(|r| r.stop == solver::Stop::TimeLimit.name())
        .map(|r| r.algorithm.name())
        .collect();
    if !cut.is_empty() {
        super::output::note(&format!(
            "warning: the time limit of {} s stopped {} early, with the best found so far (raise it with --time-limit)",
            limit.seconds,
            cut.join(", ")
        ));
    }
    if args.json {
        return print_json(&RunJson {
            map: map_label(args.map.spec()),
            seed: args.seed,
            waypoints: map.planner.waypoints,
            results: records,
        });
    }
    outln!("{} (seed {})", escape_display(&map.name), args.seed);
    print_run(&records)
}

/// `run` without `--json`: a row per planner.
fn print_run(records: &[RunRecord]) -> CliResult {
    outln!(
        "{:<8} {:>11} {:>8} {:>10} {:>11} {:>9}  {:<18} cells",
        "algo",
        "objective",
        "feasible",
        "iterations",
        "evaluations",
        "time ms",
        "stop"
    );
    for r in records {
        let cells = r.breakdown.cells.as_ref().map_or_else(String::new, |c| {
            c.iter().map(usize::to_string).collect::<Vec<_>>().join(" ")
        });
        outln!(
            "{:<8} {:>11.6} {:>8} {:>10} {:>11} {:>9.3}  {:<18} {}",
            r.algorithm.name(),
            r.breakdown.objective,
            if r.breakdown.feasible { "yes" } else { "no" },
            r.iterations,
            r.evaluations,
            r.time_ms,
            r.stop,
            cells
        );
    }
    if records.iter().any(|r| r.algorithm.is_deterministic()) {
        outln!(
            "References draw no random numbers (the seed does not apply) and search without evaluating the objective; their path is scored once."
        );
    }
    Ok(())
}

pub fn compare(args: &CompareArgs, limit: &Limit) -> CliResult {
    if !(1..=MAX_SEEDS).contains(&args.seeds) {
        return Err(Failure::input(format!(
            "--seeds must be in 1..={MAX_SEEDS}, got {}",
            args.seeds
        )));
    }
    let map = load(&args.map, &args.overrides, &args.solvers)?;
    let planners = Planners::of(&args.algo);
    let references = if experiment::exact_out_of_reach(&map) {
        ReferencePlanner::ALL.len()
    } else {
        planners.references.len()
    };
    let steps = 1 + args.seeds * planners.algorithms.len() as u64 + references as u64;
    let progress = StatusBar::start("compare", Some(steps));
    let config = limit.config(Some(&progress));
    let e = experiment::compare_with_references(
        &map,
        &planners.algorithms,
        &planners.references,
        args.seeds,
        &config,
    )
    .map_err(|e| Failure {
        message: format!("{}: {e}", limit.reached("compare")),
        code: 1,
    })?;
    drop(progress);
    if args.json {
        return print_json(&e);
    }
    if args.markdown {
        out!("{}", e.markdown());
        return Ok(());
    }
    print_compare(&e, &escape_display(&map.name))
}

/// `compare` without `--json` or `--markdown`.
fn print_compare(e: &experiment::Experiment, name: &str) -> CliResult {
    let opt = match (
        e.optimum,
        e.reference,
        e.reference_method,
        e.reference_objective,
    ) {
        (Some(o), _, _, _) => format!("exact optimum {o:.6}"),
        (None, Some(r), _, _) => format!(
            "continuous mode: cell-mode optimum {:.6}, refined {:.6}; success = at or below the cell-mode optimum",
            r.cell_optimum, r.refined
        ),
        (None, None, Some(m), Some(f)) => format!(
            "exact optimum out of reach on this map; best reference {} {f:.6} (gap to reference = objective over it)",
            m.name()
        ),
        _ => format!(
            "exact optimum n/a ({})",
            e.exact_absent.as_deref().unwrap_or("no feasible path")
        ),
    };
    outln!("{name}: seeds 1..={}, {opt}", e.seeds);
    let gap_header = if e.reference.is_some() {
        format!(" {:>13}", "gap refined")
    } else if e.reference_objective.is_some() {
        format!(" {:>13} {:>13}", "gap ref med", "gap ref worst")
    } else {
        String::new()
    };
    outln!(
        "{:<8} {:>10} {:>10} {:>10} {:>8} {:>10} {:>9} {:>10} {:>19} {:>7}{gap_header}",
        "algo",
        "best",
        "median",
        "mean",
        "std",
        "worst",
        "success",
        "time ms",
        "p10-p90 ms",
        "evals"
    );
    for s in &e.summaries {
        let success = s
            .successes
            .or(s.at_or_below_cell)
            .map_or("n/a".to_string(), |k| format!("{k}/{}", s.runs));
        let pct = |g: f64| format!(" {:>12.3}%", experiment::percentage(g, 3));
        let gap = match (
            s.gap_to_refined_median,
            s.gap_to_reference_median,
            s.gap_to_reference_worst,
        ) {
            (Some(g), _, _) => pct(g),
            (None, Some(g), Some(w)) => format!("{}{}", pct(g), pct(w)),
            _ => String::new(),
        };
        outln!(
            "{:<8} {:>10.4} {:>10.4} {:>10.4} {:>8.4} {:>10.4} {:>9} {:>10.3} {:>9.3}-{:<9.3} {:>7.0}{gap}",
            s.algorithm.name(),
            s.objective.best,
            s.objective.median,
            s.objective.mean,
            s.objective.std,
            s.objective.worst,
            success,
            s.time_median_ms,
            s.time_p10_ms,
            s.time_p90_ms,
            s.evaluations_median
        );
    }
    if e.summaries.iter().any(|s| s.algorithm.is_deterministic()) {
        outln!(
            "References run once: they draw no random numbers, so every seed gives the same path."
        );
    }
    Ok(())
}

/// How a scenario differs from a drive, printed with its results.
const SCENARIO_NOT_A_DRIVE: &str = "A scenario plans from the start at each event step (Table 1); the robot does not move. `evopath drive` moves it along its plan in ticks while obstacles move and replans from where it is.";

pub fn scenario(args: &ScenarioArgs, limit: &Limit) -> CliResult {
    let map = load(&args.map, &args.overrides, &args.solvers)?;
    let algorithms = args.algo.algorithms();
    let progress = StatusBar::start(
        "scenario",
        Some(algorithms.len() as u64 * (u64::from(map.last_step()) + 1)),
    );
    let config = limit.config(Some(&progress)).for_run(args.seed, None);
    let sc = scenario::run_with(&map, &algorithms, args.cold, &config).map_err(|e| match e {
        scenario::ScenarioError::Event(_) => Failure::input(e.to_string()),
        scenario::ScenarioError::OutOfTime(t) => Failure {
            message: format!("{}: {t}", limit.reached("scenario")),
            code: 1,
        },
    })?;
    drop(progress);
    if args.json {
        return print_json(&sc);
    }
    if args.markdown {
        out!("{}", sc.markdown());
        outln!("\n{SCENARIO_NOT_A_DRIVE}");
        return Ok(());
    }
    outln!(
        "{} (seed {}{})",
        escape_display(&map.name),
        args.seed,
        if args.cold { ", cold" } else { "" }
    );
    outln!("{SCENARIO_NOT_A_DRIVE}");
    for r in &sc.results {
        outln!(
            "step {:<2} {:<4} objective {:>11.6} feasible {:<3} time {:>9.3} ms  evaluations {}",
            r.step,
            r.algorithm.name(),
            r.objective,
            if r.breakdown.feasible { "yes" } else { "no" },
            r.time_ms,
            r.evaluations
        );
    }
    Ok(())
}
