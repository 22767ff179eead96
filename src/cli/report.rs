//! `report`: the paper's experiments as a README with its figures.

use std::path::PathBuf;

use clap::Args;

use evopath_engine::report::{self, ReportSpec};
use evopath_engine::save::{self as save_set, SetError};

use super::output::note;
use super::progress::StatusBar;
use super::{CliResult, Failure, Limit};

/// The most seeds a report takes.
const MAX_SEEDS: u64 = 10_000;

#[derive(Args, Debug)]
pub struct ReportArgs {
    /// The folder to write README.md and the figures into (made if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Run seeds 1..=N of each solver on each map.
    #[arg(long, default_value_t = 30)]
    pub seeds: u64,
    /// Replace the report's files if they exist.
    #[arg(long)]
    pub force: bool,
    /// Add animated GIFs beside the figures, linked from the README: the
    /// initial environment's drive and each solver's search on it.
    #[arg(long)]
    pub animations: bool,
}

/// This machine in a few words: CPU model, cores, system.
fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| "an unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!(
        "{cpu}, {cores} cores, {} {}",
        std::env::consts::OS,
        std::env::consts::ARCH
    )
}

pub fn report(args: &ReportArgs, limit: &Limit) -> CliResult {
    if !(1..=MAX_SEEDS).contains(&args.seeds) {
        return Err(Failure::input(format!(
            "--seeds must be in 1..={MAX_SEEDS}, got {}",
            args.seeds
        )));
    }
    let readme = args.out.join("README.md");
    // Every file the report may write, before the experiments run; again
    // when they are written.
    let mut names = report::file_names();
    if args.animations {
        names.extend(report::animation_names());
    }
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    save_set::check_set(&args.out, &names, args.force).map_err(set_failure)?;
    let progress = StatusBar::start("report", Some(3 * (1 + 3 * args.seeds) + 3));
    let spec = ReportSpec {
        seeds: args.seeds,
        command: format!("evopath report --out DIR --seeds {}", args.seeds),
        version: env!("CARGO_PKG_VERSION").into(),
        machine: machine(),
        config: limit.config(Some(&progress)),
        animations: args.animations,
    };
    let failed = |e: report::ReportError| match e {
        report::ReportError::OutOfTime(t) => Failure {
            message: format!("{}: {t}", limit.reached("report")),
            code: 1,
        },
        e => Failure {
            message: e.to_string(),
            code: 1,
        },
    };
    let files = report::build(&spec).map_err(failed)?;
    let gifs = if args.animations {
        progress.message("animations".into());
        report::animations(&spec).map_err(failed)?
    } else {
        Vec::new()
    };
    drop(spec);
    drop(progress);
    // The animations, the figures and the README last, so that a README
    // never links a file that is not there.
    let set: Vec<(&str, &[u8])> = gifs
        .iter()
        .map(|g| (g.name.as_str(), g.bytes.as_slice()))
        .chain(
            (files.iter().skip(1).chain(files.first()))
                .map(|f| (f.name.as_str(), f.contents.as_bytes())),
        )
        .collect();
    save_set::save_set(&args.out, &set, args.force).map_err(set_failure)?;
    let animations = match gifs.len() {
        0 => String::new(),
        n => format!(" and {n} animations"),
    };
    note(&format!(
        "wrote {}, {} figures{animations} to {}",
        readme.display(),
        files.len() - 1,
        args.out.display()
    ));
    Ok(())
}

/// A set of files not written: something in the way is the user's to
/// resolve (exit 2), a failed write an I/O failure (exit 1).
pub fn set_failure(e: SetError) -> Failure {
    match e {
        SetError::Refused(message) => Failure::input(message),
        SetError::Io(message) => Failure { message, code: 1 },
    }
}
