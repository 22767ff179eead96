//! `plot`: one map with its paths as an SVG figure.

use std::path::PathBuf;

use clap::Args;

use evopath_engine::figure::{self, Drawn, PathFigure};
use evopath_engine::objective::Segments;
use evopath_engine::optimum;
use evopath_engine::planning;
use evopath_engine::save::save_atomic;
use evopath_engine::solver::NoObserver;

use super::experiments::{SolverArg, SolverArgs};
use super::output::note;
use super::{CliResult, Failure, Limit, MapArg, Overrides, load_map_with};

#[derive(Args, Debug)]
pub struct PlotArgs {
    #[command(flatten)]
    pub map: MapArg,
    /// Which solvers' paths to draw.
    #[arg(long, value_enum, default_value = "all")]
    pub algo: SolverArg,
    /// Random seed of the runs (same seed, same figure).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Write the paper's cell numbers in the cells.
    #[arg(long)]
    pub numbers: bool,
    /// Leave out the exact optimum (drawn dashed where it is defined).
    #[arg(long)]
    pub no_optimum: bool,
    /// The SVG file to write (atomically).
    #[arg(long, value_name = "FILE.svg")]
    pub out: PathBuf,
    /// Replace the --out file if it exists.
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    pub overrides: Overrides,
    #[command(flatten)]
    pub solvers: SolverArgs,
}

pub fn plot(args: &PlotArgs, limit: &Limit) -> CliResult {
    if args.out.is_dir() {
        return Err(Failure::input(format!(
            "{} is a folder: give --out a file name, such as figure.svg",
            args.out.display()
        )));
    }
    // A FIFO, a device or a socket is refused with or without --force.
    evopath_engine::save::check_replaceable(&args.out)
        .map_err(|e| Failure::input(format!("{}: cannot write: {e}", args.out.display())))?;
    if !args.force && std::fs::symlink_metadata(&args.out).is_ok() {
        return Err(Failure::input(format!(
            "{} exists: pass --force to replace it, or choose another --out",
            args.out.display()
        )));
    }
    let mut m = load_map_with(args.map.spec(), &args.overrides)?;
    args.solvers.apply(&mut m)?;
    let m = evopath_engine::planning::resolved(&m).into_owned();
    let config = limit.config(None);
    let runs: Vec<planning::Run> = args
        .algo
        .algorithms()
        .into_iter()
        .map(|a| planning::plan(&m, a, &config.for_run(args.seed, None), &mut NoObserver))
        .collect();
    if runs.iter().any(planning::Run::out_of_time) {
        return Err(Failure {
            message: limit.reached("plot"),
            code: 1,
        });
    }
    let optimum = if args.no_optimum {
        None
    } else {
        match optimum::exact_with(&m, Segments::of(&m), &limit.config(None)) {
            Ok(found) => found,
            Err(optimum::OptimumError::TimeLimit) => {
                return Err(Failure {
                    message: limit.reached("the exact optimum"),
                    code: 1,
                });
            }
            // Not defined here (continuous mode, a large map): no dashed path.
            Err(_) => None,
        }
    };
    let fig = PathFigure {
        map: &m,
        title: format!("{} (seed {})", m.name, args.seed),
        paths: runs
            .iter()
            .map(|r| Drawn {
                algorithm: r.algorithm,
                breakdown: &r.breakdown,
            })
            .collect(),
        optimum: optimum.as_ref().map(|o| &o.breakdown),
        numbers: args.numbers,
        trails: Vec::new(),
    };
    let svg = figure::path_svg(&fig).map_err(|e| Failure {
        message: e.to_string(),
        code: 1,
    })?;
    save_atomic(&args.out, &svg)
        .map_err(|e| Failure::input(format!("{}: cannot write: {e}", args.out.display())))?;
    note(&format!("wrote {}", args.out.display()));
    Ok(())
}
