//! `import`: a Moving AI benchmark map (and optionally one scenario problem)
//! to an evopath TOML map.

use std::path::PathBuf;

use clap::Args;

use evopath_engine::map::movingai;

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
    let at = |path: &PathBuf, e: movingai::ImportError| match e.line {
        Some(l) => Failure::input(format!("{}:{l}: {}", path.display(), e.message)),
        None => Failure::input(format!("{}: {}", path.display(), e.message)),
    };
    let read = |path: &PathBuf| {
        std::fs::read_to_string(path)
            .map_err(|e| Failure::input(format!("{}: cannot read: {e}", path.display())))
    };
    let name = args
        .file
        .file_stem()
        .map_or("imported".into(), |s| s.to_string_lossy().into_owned());
    let mut map = movingai::parse_map(&read(&args.file)?, &name).map_err(|e| at(&args.file, e))?;
    if let Some(scen) = &args.scen {
        let problems = movingai::parse_scen(&read(scen)?).map_err(|e| at(scen, e))?;
        let p = args
            .problem
            .checked_sub(1)
            .and_then(|i| problems.get(i))
            .ok_or_else(|| {
                Failure::input(format!(
                    "{}: --problem {} is not one of its {} problems",
                    scen.display(),
                    args.problem,
                    problems.len()
                ))
            })?;
        movingai::apply_problem(&mut map, &args.file.to_string_lossy(), p)
            .map_err(|e| at(scen, e))?;
    }
    match &args.out {
        Some(out) => {
            if !args.force && std::fs::symlink_metadata(out).is_ok() {
                return Err(Failure::input(format!(
                    "{} exists: pass --force to replace it, or choose another --out",
                    out.display()
                )));
            }
            map.save(out).map_err(|e| Failure::input(e.to_string()))?;
            super::output::note(&format!(
                "saved {} ({} x {}, {} obstacle cells, penalty {}) to {}",
                map.name,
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
