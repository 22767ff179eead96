//! `drive`: a robot follows each planner's plan in ticks while obstacles
//! move, replanning from where it is (docs/model.md, drives).

use clap::{Args, ValueEnum};

use evopath_engine::drive::{self, Drives, End, Method};
use evopath_engine::map::Replan;
use evopath_engine::reference::ReferencePlanner;
use evopath_engine::solver::Algorithm;

use super::experiments::{SolverArgs, load};
use super::output::{out, outln};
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
    let methods = methods(&args.algo);
    let progress = StatusBar::start("driving", None);
    progress.message(format!("{} planners on {}", methods.len(), map.name));
    let drives = drive::run_all(&map, &methods, &limit.config(None).for_run(args.seed, None))
        .map_err(|e| Failure::input(e.to_string()))?;
    drop(progress);
    if drives.reports.iter().any(|r| r.end == Some(End::TimeLimit)) {
        return Err(Failure {
            message: limit.reached("the drive"),
            code: 1,
        });
    }
    if args.json {
        return print_json(&drives);
    }
    if args.markdown {
        out!("{}", drives.markdown());
        return Ok(());
    }
    print_plain(&drives)
}

fn print_plain(d: &Drives) -> CliResult {
    outln!(
        "{} (seed {}, speed {} cells per tick, replan {}, margin {})",
        d.map,
        d.seed,
        d.speed,
        d.replan,
        d.margin
    );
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
