//! Moving AI benchmark maps read as they are: a `.map` file with one
//! problem of a `.scen` file (by default the one beside it,
//! `X.map.scen`) for start and target. `evopath import` writes the result
//! as TOML; the TUI opens a `.map` the same way (`--map X.map --problem N`
//! and its map picker), so that a benchmark map needs no step before.
//! Errors are one line naming the file and, where it is at fault, its line.

use std::path::{Path, PathBuf};

use evopath_engine::map::{Map, Source, movingai};

/// Whether `path` names a Moving AI map (`.map`).
pub fn is_benchmark(path: &Path) -> bool {
    path.extension().is_some_and(|e| e == "map")
}

/// Whether the map of `source` is read from a Moving AI `.map` file.
pub fn is_benchmark_source(source: &Source) -> bool {
    matches!(source, Source::File(p) if is_benchmark(p))
}

/// The scenario file beside a map file: `X.map.scen`, or else the first
/// by name of the benchmark's `X-*.scen` (`room-32-32-4-even-1.scen`);
/// `X.map.scen` (which may not exist) when there is neither.
pub fn scenarios_beside(file: &Path) -> PathBuf {
    let mut name = file.as_os_str().to_owned();
    name.push(".scen");
    let own = PathBuf::from(name);
    if own.is_file() {
        return own;
    }
    let (Some(dir), Some(stem)) = (file.parent(), file.file_stem()) else {
        return own;
    };
    let prefix = format!("{}-", stem.to_string_lossy());
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|read| {
            read.filter_map(|e| e.ok())
                .filter(|e| {
                    let n = e.file_name().to_string_lossy().into_owned();
                    n.starts_with(&prefix) && n.ends_with(".scen")
                })
                .map(|e| dir.join(e.file_name()))
                .collect()
        })
        .unwrap_or_default();
    found.sort();
    found.into_iter().next().unwrap_or(own)
}

fn read(path: &Path) -> Result<String, String> {
    evopath_engine::map::read_capped(path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))
}

fn at(path: &Path, e: movingai::ImportError) -> String {
    match e.line {
        Some(l) => format!("{}:{l}: {}", path.display(), e.message),
        None => format!("{}: {}", path.display(), e.message),
    }
}

/// A `.map` file read as `import` reads it ([`movingai::parse_map`], named
/// for the file's stem).
pub fn read_map(file: &Path) -> Result<Map, String> {
    let name = file
        .file_stem()
        .map_or("imported".into(), |s| s.to_string_lossy().into_owned());
    movingai::parse_map(&read(file)?, &name).map_err(|e| at(file, e))
}

/// The problems of a `.scen` file.
pub fn read_scen(scen: &Path) -> Result<Vec<movingai::BenchmarkProblem>, String> {
    movingai::parse_scen(&read(scen)?).map_err(|e| at(scen, e))
}

/// Problem `p` of the scenario file `scen` put on `map`, read from `file`
/// ([`movingai::apply_problem`]); errors name the scenario's line.
pub fn apply(
    map: &mut Map,
    file: &Path,
    scen: &Path,
    p: &movingai::BenchmarkProblem,
) -> Result<(), String> {
    movingai::apply_problem(map, &file.to_string_lossy(), p).map_err(|e| at(scen, e))
}

/// The `.map` file, with problem `problem` (1-based) of `scen` when given.
pub fn import(file: &Path, scen: Option<&Path>, problem: usize) -> Result<Map, String> {
    let mut map = read_map(file)?;
    if let Some(scen) = scen {
        let problems = read_scen(scen)?;
        let p = problem
            .checked_sub(1)
            .and_then(|i| problems.get(i))
            .ok_or_else(|| {
                format!(
                    "{}: --problem {problem} is not one of its {} problems",
                    scen.display(),
                    problems.len()
                )
            })?;
        apply(&mut map, file, scen, p)?;
    }
    Ok(map)
}

/// A `.map` file with problem `problem` (1 by default) of the scenario
/// file beside it; without one, start and target are the importer's
/// corners, and a problem asked for is an error.
pub fn open(file: &Path, problem: Option<usize>) -> Result<Map, String> {
    let scen = scenarios_beside(file);
    if scen.is_file() {
        return import(file, Some(&scen), problem.unwrap_or(1));
    }
    match problem {
        Some(n) => Err(format!(
            "{}: no scenario file beside it ({}) to take problem {n} from",
            file.display(),
            scen.display()
        )),
        None => import(file, None, 1),
    }
}

/// The map of `source`: a TOML file or a built-in map as the engine reads
/// them, a `.map` file with a problem of the scenarios beside it.
pub fn load(source: &Source, problem: Option<usize>) -> Result<Map, String> {
    match (source, problem) {
        (Source::File(p), _) if is_benchmark(p) => open(p, problem),
        (_, None) => source.load().map_err(|e| e.to_string()),
        (Source::File(p), Some(n)) => Err(format!(
            "--problem {n} applies to a Moving AI .map file, not to {}",
            p.display()
        )),
        (Source::Builtin(name), Some(n)) => Err(format!(
            "--problem {n} applies to a Moving AI .map file, not to the built-in map {name}"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/movingai/small.map")
    }

    #[test]
    fn a_map_file_opens_with_the_problem_beside_it() {
        let Ok(map) = open(&small(), None) else {
            panic!("small.map opens");
        };
        let Ok(first) = import(&small(), Some(&scenarios_beside(&small())), 1) else {
            panic!("small.map imports");
        };
        assert_eq!(map, first);
        let Err(e) = open(&small(), Some(99)) else {
            panic!("there is no problem 99");
        };
        assert!(e.contains("--problem 99 is not one of its"), "{e}");
        let source = Source::Builtin("initial".into());
        assert!(load(&source, Some(2)).is_err_and(|e| e.contains("applies to a Moving AI")));
        assert!(load(&source, None).is_ok());
    }

    #[test]
    fn the_benchmarks_own_scenario_names_are_found() {
        let room = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/movingai/room-32-32-4.map");
        let scen = scenarios_beside(&room);
        assert!(
            scen.ends_with("room-32-32-4-even-1.scen"),
            "{}",
            scen.display()
        );
        assert!(open(&room, Some(3)).is_ok());
    }
}
