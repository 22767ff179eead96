//! Recovery files: where the edits of a map go when a signal ends the TUI
//! with unsaved changes, as editors do. A file map `maps/a.toml` recovers to
//! `maps/a.toml.recover`; a built-in map `initial` to `initial.toml.recover`
//! in the working folder. The next time that map is opened, the TUI offers
//! the recovery file; saving the recovered edits removes it.

use std::path::PathBuf;

use evopath_engine::map::{Map, Source};

/// The recovery file of a map from `source`.
pub fn path_for(source: &Source) -> PathBuf {
    match source {
        Source::File(path) => {
            let mut name = path.as_os_str().to_owned();
            name.push(".recover");
            PathBuf::from(name)
        }
        Source::Builtin(name) => PathBuf::from(format!("{name}.toml.recover")),
    }
}

/// Write `map` to the recovery file of `source` (atomically, keeping the
/// comments of the source file where it has them); its path, or why not.
pub fn write(map: &Map, source: &Source) -> Result<PathBuf, String> {
    let path = path_for(source);
    // A Moving AI `.map` file's text is not a map file's to keep.
    let text = (!crate::benchmark::is_benchmark_source(source))
        .then(|| source.text())
        .flatten();
    match text {
        Some(text) => map.save_over(&path, &text),
        None => map.save(&path),
    }
    .map_err(|e| e.to_string())?;
    Ok(path)
}
