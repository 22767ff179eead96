//! `drive`: a robot follows each planner's plan in ticks while obstacles
//! move, replanning from where it is (docs/model.md, drives).

use clap::{Args, ValueEnum};

use evopath_engine::drive::{self, Drives, End, Method};
use evopath_engine::map::Replan;
use evopath_engine::reference::ReferencePlanner;
use evopath_engine::solver::Algorithm;

use super::experiments::{SolverArgs, load};
use super::output::{escape_display, out, outln};
use super::progress::StatusBar;
use super::{CliResult, Failure, Limit, MapArg, Overrides, print_json};

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum DriveAlgoArg {
    Ps,
    Ga,
    Pso,
    /// The exact optimum (cell mode): the reference.
    Exact,
    /// The benchmark's A*, replanning from the cell holding the robot.
    Astar,
    /// Any-angle paths, replanning from the cell holding the robot.
    Anyangle,
    /// The three solvers and the exact optimum.
    All,
}

impl DriveAlgoArg {
    fn methods(self) -> Vec<Method> {
        match self {
            DriveAlgoArg::Ps => vec![Method::Solver(Algorithm::Ps)],
            DriveAlgoArg::Ga => vec![Method::Solver(Algorithm::Ga)],
            DriveAlgoArg::Pso => vec![Method::Solver(Algorithm::Pso)],
            DriveAlgoArg::Exact => vec![Method::Exact],
            DriveAlgoArg::Astar => vec![Method::Reference(ReferencePlanner::Astar)],
            DriveAlgoArg::Anyangle => vec![Method::Reference(ReferencePlanner::AnyAngle)],
            DriveAlgoArg::All => Method::ALL.to_vec(),
        }
    }
}

/// The methods an `--algo` list names, each once, in table order.
fn methods(list: &[DriveAlgoArg]) -> Vec<Method> {
    let named: Vec<Method> = list.iter().flat_map(|a| a.methods()).collect();
    Method::EVERY
        .into_iter()
        .filter(|m| named.contains(m))
        .collect()
}

#[derive(Args, Debug)]
pub struct DriveArgs {
    #[command(flatten)]
    pub map: MapArg,
    /// Which planners drive: ps, ga, pso, exact, astar, anyangle, or all
    /// (the three solvers and the exact optimum), comma-separated.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "all")]
    pub algo: Vec<DriveAlgoArg>,
    /// Random seed (the replan at tick t draws from the seed and t).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// When to replan: blocked (the rest of the plan is infeasible), every
    /// (every tick), or N (every N ticks and whenever blocked) [default:
    /// the map's `[drive]` replan].
    #[arg(long, value_name = "blocked|every|N")]
    pub replan: Option<String>,
    #[command(flatten)]
    pub overrides: Overrides,
    #[command(flatten)]
    pub solvers: SolverArgs,
    /// Print JSON, with the path travelled.
    #[arg(long, conflicts_with = "markdown")]
    pub json: bool,
    /// Print a markdown table in the layout of the paper's Table 1,
    /// extended with the drive figures.
    #[arg(long)]
    pub markdown: bool,
}

pub fn drive(args: &DriveArgs, limit: &Limit) -> CliResult {
    let mut map = load(&args.map, &args.overrides, &args.solvers)?;
    if let Some(r) = &args.replan {
        map.drive.replan = r
            .parse::<Replan>()
            .map_err(|e| Failure::input(format!("--replan: {e}")))?;
    }
    let mut methods = methods(&args.algo);
    // `all` drives the exact reference where it is defined; elsewhere the
    // others drive and the output says why it is not there (as `compare`
    // does). Asked for by name, it is refused with the reason.
    let exact_absent = match evopath_engine::optimum::defined_for(&map) {
        Err(e) if args.algo.contains(&DriveAlgoArg::All) => {
            methods.retain(|m| *m != Method::Exact);
            Some(e.to_string())
        }
        _ => None,
    };
    let progress = StatusBar::start("driving", None);
    progress.message(format!(
        "{} planners on {}",
        methods.len(),
        escape_display(&map.name)
    ));
    let mut drives = drive::run_all(&map, &methods, &limit.config(None).for_run(args.seed, None))
        .map_err(|e| Failure::input(e.to_string()))?;
    drop(progress);
    drives.exact_absent = exact_absent;
    if args.json {
        print_json(&drives)?;
    } else if args.markdown {
        out!("{}", drives.markdown());
    } else {
        print_plain(&drives)?;
    }
    warn_time_limit(&drives, &methods, limit);
    Ok(())
}

/// A drive the time limit stopped keeps the ticks it ran (its end is
/// `time-limit`); the warning says which, and which planners did not drive.
fn warn_time_limit(drives: &Drives, methods: &[Method], limit: &Limit) {
    let Some(cut) = drives
        .reports
        .iter()
        .find(|r| r.end == Some(End::TimeLimit))
    else {
        return;
    };
    let left: Vec<&str> = methods
        .iter()
        .skip(drives.reports.len())
        .map(|m| m.name())
        .collect();
    let not_driven = if left.is_empty() {
        String::new()
    } else {
        format!("; not driven: {}", left.join(", "))
    };
    super::output::note(&format!(
        "warning: the time limit of {} s stopped the {} drive after {} ticks{not_driven} (raise it with --time-limit)",
        limit.seconds,
        cut.method.name(),
        cut.ticks
    ));
}

fn print_plain(d: &Drives) -> CliResult {
    outln!(
        "{} (seed {}, speed {} cells per tick, replan {}, margin {})",
        escape_display(&d.map),
        d.seed,
        d.speed,
        d.replan,
        d.margin
    );
    if let Some(why) = &d.exact_absent {
        outln!("exact reference not driven: {why}");
    }
    for r in &d.reports {
        let arrived = match r.arrived {
            Some(t) => format!("arrived at tick {t}"),
            None => format!("not arrived ({})", r.end.map_or("unfinished", End::name)),
        };
        let first_blocked = match r.first_blocked {
            Some(t) => format!("first blocked at tick {t}"),
            None => "never blocked".into(),
        };
        outln!(
            "{:<8} {arrived}; {} ticks, travelled {:.4}, {} replans ({} taken), plan time median {:.3} ms worst {:.3} ms, {} blocked ticks, least clearance {}, {first_blocked}",
            r.method.name(),
            r.ticks,
            r.length,
            r.replans,
            r.adopted,
            r.plan_time_median_ms,
            r.plan_time_worst_ms,
            r.blocked_ticks,
            if r.clearance.is_finite() {
                format!("{:.4}", r.clearance)
            } else {
                "none (no obstacles)".into()
            },
        );
    }
    Ok(())
}
