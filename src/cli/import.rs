//! `import`: a Moving AI benchmark map (and optionally one scenario problem)
//! to an evopath TOML map.

use std::path::PathBuf;

use clap::Args;

use super::output::out;
use super::{CliResult, Failure};

#[derive(Args, Debug)]
pub struct ImportArgs {
    /// The `.map` file.
    pub file: PathBuf,
    /// A `.scen` file whose problem sets start and target.
    #[arg(long)]
    pub scen: Option<PathBuf>,
    /// Which problem of the `.scen` file (1-based).
    #[arg(long, default_value_t = 1, requires = "scen")]
    pub problem: usize,
    /// Where to save the TOML map (atomically); without it, print it.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace the --out file if it exists.
    #[arg(long, requires = "out")]
    pub force: bool,
}

pub fn import(args: &ImportArgs) -> CliResult {
    let map = evopath::benchmark::import(&args.file, args.scen.as_deref(), args.problem)
        .map_err(Failure::input)?;
    match &args.out {
        Some(out) => {
            // A FIFO, a device or a socket is refused with or without --force.
            evopath_engine::save::check_replaceable(out)
                .map_err(|e| Failure::input(format!("{}: cannot write: {e}", out.display())))?;
            if !args.force && std::fs::symlink_metadata(out).is_ok() {
                return Err(Failure::input(format!(
                    "{} exists: pass --force to replace it, or choose another --out",
                    out.display()
                )));
            }
            map.save(out).map_err(|e| Failure::input(e.to_string()))?;
            super::output::note(&format!(
                "saved {} ({} x {}, {} obstacle cells, penalty {}) to {}",
                super::output::escape_display(&map.name),
                map.width(),
                map.height(),
                map.obstacles().count(),
                map.objective.penalty,
                out.display()
            ));
            Ok(())
        }
        None => {
            out!("{}", map.to_toml());
            Ok(())
        }
    }
}
