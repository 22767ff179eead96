//! `report`: the paper's experiments as a README with its figures.

use std::path::PathBuf;

use clap::Args;

use evopath_engine::report::{self, ReportSpec};
use evopath_engine::save::{save_atomic, save_bytes};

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
    if !args.force && std::fs::symlink_metadata(&readme).is_ok() {
        return Err(Failure::input(format!(
            "{} exists: pass --force to replace the report, or choose another --out",
            readme.display()
        )));
    }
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
    std::fs::create_dir_all(&args.out).map_err(|e| {
        Failure::input(format!(
            "{}: cannot make the folder: {e}",
            args.out.display()
        ))
    })?;
    // The animations and figures first and the README last, so that a
    // README never links a file that is not there.
    for g in &gifs {
        let path = args.out.join(&g.name);
        save_bytes(&path, &g.bytes)
            .map_err(|e| Failure::input(format!("{}: cannot write: {e}", path.display())))?;
    }
    for f in files.iter().skip(1).chain(files.first()) {
        let path = args.out.join(&f.name);
        save_atomic(&path, &f.contents)
            .map_err(|e| Failure::input(format!("{}: cannot write: {e}", path.display())))?;
    }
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
