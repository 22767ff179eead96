//! `animate`: a drive or a search as an animated GIF, for slides.

use std::io::Write as _;
use std::path::PathBuf;

use clap::Args;

use evopath_engine::animation::{self, AnimationError, GifOptions, MAX_FPS, MAX_SIDE, MIN_SIZE};
use evopath_engine::save::Saving;
use evopath_engine::solver::Algorithm;
use evopath_engine::text::one_line;

use super::output::note;
use super::{CliResult, Failure, Limit, MapArg, load_map};

/// Frames a second of a drive and of a search, when `--fps` is not given.
const DRIVE_FPS: u32 = 4;
const SEARCH_FPS: u32 = 10;

#[derive(Args, Debug)]
pub struct AnimateArgs {
    #[command(flatten)]
    pub map: MapArg,
    /// Which solvers: ps, ga, pso, or all (three panels side by side).
    #[arg(long, value_name = "ps|ga|pso|all", default_value = "all")]
    pub algo: String,
    /// Random seed (the same seed, the same GIF).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// A drive: the robot, the path travelled, the current and previous
    /// plan, the obstacles moving, one frame per tick.
    #[arg(long)]
    pub drive: bool,
    /// A search: the candidates of each iteration, the best path so far
    /// and its convergence against the exact optimum.
    #[arg(long)]
    pub search: bool,
    /// The GIF file to write (atomically).
    #[arg(long, value_name = "FILE.gif")]
    pub out: PathBuf,
    /// Frames a second, 1..=50 [default: 4 for a drive, 10 for a search].
    #[arg(long, value_name = "N")]
    pub fps: Option<String>,
    /// Width and height in pixels [default: 800x600, 1200x500 for all].
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// Replace the --out file if it exists.
    #[arg(long)]
    pub force: bool,
}

fn algorithms(algo: &str) -> Result<Vec<Algorithm>, Failure> {
    match algo {
        "all" => Ok(Algorithm::ALL.to_vec()),
        _ => algo.parse::<Algorithm>().map(|a| vec![a]).map_err(|_| {
            Failure::input(format!(
                "--algo must be ps, ga, pso or all, got {:?}",
                one_line(algo)
            ))
        }),
    }
}

/// `WxH` in pixels, within the sizes a GIF may have here.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || {
        format!(
            "--size must be WIDTHxHEIGHT in pixels, from {}x{} to {MAX_SIDE}x{MAX_SIDE}, got {:?}",
            MIN_SIZE.0,
            MIN_SIZE.1,
            one_line(s)
        )
    };
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h) = (
        w.trim().parse::<u32>().map_err(|_| bad())?,
        h.trim().parse::<u32>().map_err(|_| bad())?,
    );
    if w < MIN_SIZE.0 || h < MIN_SIZE.1 || w > MAX_SIDE || h > MAX_SIDE {
        return Err(bad());
    }
    Ok((w, h))
}

fn parse_fps(s: &str) -> Result<u32, Failure> {
    match s.trim().parse::<u32>() {
        Ok(n) if (1..=MAX_FPS).contains(&n) => Ok(n),
        _ => Err(Failure::input(format!(
            "--fps must be a whole number in 1..={MAX_FPS}, got {:?}",
            one_line(s)
        ))),
    }
}

/// Everything `animate` checks before it runs anything: the solvers, what
/// to animate and how.
fn options(args: &AnimateArgs) -> Result<(Vec<Algorithm>, GifOptions), Failure> {
    let algorithms = algorithms(&args.algo)?;
    match (args.drive, args.search) {
        (true, true) => {
            return Err(Failure::input("give one of --drive and --search, not both"));
        }
        (false, false) => {
            return Err(Failure::input("give --drive or --search: what to animate"));
        }
        _ => {}
    }
    let size = match &args.size {
        Some(s) => parse_size(s).map_err(Failure::input)?,
        None => animation::default_size(algorithms.len()),
    };
    let fps = match &args.fps {
        Some(s) => parse_fps(s)?,
        None if args.drive => DRIVE_FPS,
        None => SEARCH_FPS,
    };
    Ok((algorithms, GifOptions { size, fps }))
}

pub fn animate(args: &AnimateArgs, limit: &Limit) -> CliResult {
    let (algorithms, options) = options(args)?;
    let out = &args.out;
    if out.is_dir() {
        return Err(Failure::input(format!(
            "{} is a folder: give --out a file name, such as drive.gif",
            out.display()
        )));
    }
    if !args.force && std::fs::symlink_metadata(out).is_ok() {
        return Err(Failure::input(format!(
            "{} exists: pass --force to replace it, or choose another --out",
            out.display()
        )));
    }
    let map = load_map(args.map.spec())?;
    let cannot =
        |e: std::io::Error| Failure::input(format!("{}: cannot write: {e}", out.display()));
    // Refuse a place that cannot take the file before the work: the GIF
    // is written beside it, and put there whole at the end.
    let mut file = Saving::begin(out).map_err(cannot)?;
    let config = limit.config(None).for_run(args.seed, None);
    let made = if args.drive {
        animation::drive_gif(&map, &algorithms, &config, &options)
    } else {
        animation::search_gif(&map, &algorithms, &config, &options)
    };
    let gif = made.map_err(|e| match e {
        AnimationError::OutOfTime(what) => Failure {
            message: limit.reached(what),
            code: 1,
        },
        AnimationError::Drive(e) => Failure::input(e.to_string()),
        e => Failure {
            message: e.to_string(),
            code: 1,
        },
    })?;
    file.write_all(&gif.bytes).map_err(cannot)?;
    file.finish().map_err(cannot)?;
    note(&format!(
        "wrote {} ({} frames, {}x{}, {} kB)",
        out.display(),
        gif.frames,
        options.size.0,
        options.size.1,
        gif.bytes.len().div_ceil(1000)
    ));
    Ok(())
}
