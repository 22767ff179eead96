//! `import`: a Moving AI benchmark map (and optionally one scenario problem)
//! to an evopath TOML map.

use std::path::{Path, PathBuf};

use clap::Args;

use evopath_engine::map::{Map, movingai};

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
    let mut map = read_map(&args.file)?;
    if let Some(scen) = &args.scen {
        let problems = read_scen(scen)?;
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
        apply(&mut map, &args.file, scen, p)?;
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

/// A `.map` file imported as `import` imports it (`movingai::parse_map`,
/// named for the file's stem); errors name the file and line.
pub fn read_map(path: &Path) -> Result<Map, Failure> {
    let name = path
        .file_stem()
        .map_or("imported".into(), |s| s.to_string_lossy().into_owned());
    movingai::parse_map(&read(path)?, &name).map_err(|e| at(path, e))
}

/// The problems of a `.scen` file; errors name the file and line.
pub fn read_scen(path: &Path) -> Result<Vec<movingai::BenchmarkProblem>, Failure> {
    movingai::parse_scen(&read(path)?).map_err(|e| at(path, e))
}

/// Problem `p` of the scenario file `scen` put on `map`, imported from
/// `file` (`movingai::apply_problem`); errors name the scenario's line.
pub fn apply(
    map: &mut Map,
    file: &Path,
    scen: &Path,
    p: &movingai::BenchmarkProblem,
) -> Result<(), Failure> {
    movingai::apply_problem(map, &file.to_string_lossy(), p).map_err(|e| at(scen, e))
}

fn read(path: &Path) -> Result<String, Failure> {
    std::fs::read_to_string(path)
        .map_err(|e| Failure::input(format!("{}: cannot read: {e}", path.display())))
}

fn at(path: &Path, e: movingai::ImportError) -> Failure {
    match e.line {
        Some(l) => Failure::input(format!("{}:{l}: {}", path.display(), e.message)),
        None => Failure::input(format!("{}: {}", path.display(), e.message)),
    }
}
