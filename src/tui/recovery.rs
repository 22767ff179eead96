//! Recovery files: where the edits of a map go when a signal ends the TUI
//! with unsaved changes, as editors do. A file map `maps/a.toml` recovers to
//! `maps/a.toml.recover`; a built-in map `initial` to `initial.toml.recover`
//! in the working folder. An older recovery file is kept: the new one is
//! `a.toml.recover-2` (then `-3`, ...). A recovery file is always a new
//! file, never written over anything nor through a link. Where the map's
//! folder cannot take it (read-only, gone), it goes to the state folder,
//! `$XDG_STATE_HOME/evopath/` (or `~/.local/state/evopath/`), named for
//! the map's whole path (`%home%me%maps%a.toml.recover`). The next time
//! that map is opened, the TUI offers each of its recovery files, newest
//! first; saving the recovered edits removes the one they came from.

use std::path::{Path, PathBuf};

use evopath_engine::map::{Map, Source};

/// The most recovery files one map keeps in one folder.
const MOST: usize = 100;

/// The first recovery file of a map from `source` in the map's own folder.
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

/// The state folder: `$XDG_STATE_HOME/evopath`, or
/// `~/.local/state/evopath`.
pub fn state_folder() -> Option<PathBuf> {
    let state = std::env::var_os("XDG_STATE_HOME")
        .filter(|s| !s.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/state")))?;
    Some(state.join("evopath"))
}

/// The first recovery file of a map from `source` in the state folder:
/// the recovery file's whole path, its `/` written `%`.
pub fn state_path_for(source: &Source) -> Option<PathBuf> {
    let own = path_for(source);
    let whole = std::path::absolute(&own).unwrap_or(own);
    let name = whole.to_string_lossy().replace('/', "%");
    Some(state_folder()?.join(name))
}

/// The `n`th recovery file beside `first` (1: `first` itself).
fn numbered(first: &Path, n: usize) -> PathBuf {
    if n == 1 {
        return first.to_path_buf();
    }
    let mut name = first.as_os_str().to_owned();
    name.push(format!("-{n}"));
    PathBuf::from(name)
}

/// The recovery files of a map from `source` that are there (regular
/// files; a link is never offered), newest first.
pub fn existing(source: &Source) -> Vec<PathBuf> {
    let firsts = [Some(path_for(source)), state_path_for(source)];
    let mut found: Vec<(std::time::SystemTime, PathBuf)> = firsts
        .iter()
        .flatten()
        .flat_map(|first| (1..=MOST).map(|n| numbered(first, n)))
        .filter_map(|p| {
            let m = std::fs::symlink_metadata(&p).ok()?;
            m.is_file()
                .then(|| (m.modified().unwrap_or(std::time::UNIX_EPOCH), p))
        })
        .collect();
    found.sort_by(|a, b| b.0.cmp(&a.0).then_with(|| a.1.cmp(&b.1)));
    found.into_iter().map(|(_, p)| p).collect()
}

/// Write `text` to the first free recovery file from `first` on, as a new
/// file (never over anything, never through a link).
fn write_new(first: &Path, text: &str) -> std::io::Result<PathBuf> {
    for n in 1..=MOST {
        let path = numbered(first, n);
        match evopath_engine::save::save_new(&path, text) {
            Ok(()) => return Ok(path),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(e),
        }
    }
    Err(std::io::Error::other(format!(
        "{MOST} recovery files of this map are there already"
    )))
}

/// Write `map` to a new recovery file of `source` (keeping the comments of
/// the source file where it has them): in the map's folder, else in the
/// state folder; its path, or why neither could take it.
pub fn write(map: &Map, source: &Source) -> Result<PathBuf, String> {
    // A Moving AI `.map` file's text is not a map file's to keep.
    let text = (!crate::benchmark::is_benchmark_source(source))
        .then(|| source.text())
        .flatten();
    let text = match text {
        Some(text) => map.to_toml_over(&text),
        None => map.to_toml(),
    };
    let beside = path_for(source);
    let why = match write_new(&beside, &text) {
        Ok(path) => return Ok(path),
        Err(e) => e,
    };
    let Some(state) = state_path_for(source) else {
        return Err(format!(
            "{}: {why} (and no state folder: HOME is not set)",
            beside.display()
        ));
    };
    if let Some(dir) = state.parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    write_new(&state, &text)
        .map_err(|e| format!("{}: {why}; {}: {e}", beside.display(), state.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbered_names_follow_the_first() {
        let first = Path::new("maps/a.toml.recover");
        assert_eq!(numbered(first, 1), first);
        assert_eq!(numbered(first, 3), Path::new("maps/a.toml.recover-3"));
    }
}
