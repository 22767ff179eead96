//! What the map picker offers: the built-in maps, the map files (TOML maps
//! and Moving AI `.map` files) of the current folder, of the maps folder
//! and of the folders in it, and the recently opened files; the entries a
//! typed text matches, and completion of a typed path.

use std::path::{Path, PathBuf};

use evopath_engine::map::{BUILTIN, Source};

use crate::benchmark;

/// How many recent files are kept.
pub const RECENT: usize = 10;

/// How a map source reads in the picker.
pub fn label(s: &Source) -> String {
    match s {
        Source::Builtin(name) => format!("{name} (built-in)"),
        Source::File(p) => p.display().to_string(),
    }
}

/// Whether a file looks like a map: a Moving AI `.map` file whose first
/// line is `type ...`, or a TOML file with a `width` and a `grid` or
/// `height` key at the start of a line (so that `Cargo.toml` is not one).
fn is_map(path: &Path) -> bool {
    if benchmark::is_benchmark(path) {
        return first_line(path).is_some_and(|l| l.starts_with("type"));
    }
    if path.extension().is_none_or(|e| e != "toml") {
        return false;
    }
    let Some(text) = head(path, 1024 * 1024) else {
        return false;
    };
    let key = |k: &str| {
        text.lines().any(|l| {
            l.trim_start()
                .strip_prefix(k)
                .is_some_and(|r| r.trim_start().starts_with('='))
        })
    };
    key("width") && (key("height") || key("grid"))
}

/// The first `n` bytes of a regular file, as text; `None` for anything
/// else (a FIFO or a device is never waited on).
fn head(path: &Path, n: u64) -> Option<String> {
    use std::io::Read;
    let (file, _) = evopath_engine::save::open_regular(path).ok()?;
    let mut bytes = Vec::new();
    file.take(n).read_to_end(&mut bytes).ok()?;
    Some(String::from_utf8_lossy(&bytes).into_owned())
}

/// The first line of a file (of at most 256 bytes), read no further.
fn first_line(path: &Path) -> Option<String> {
    head(path, 256).and_then(|t| t.lines().next().map(str::to_string))
}

/// The map files (`*.toml`, `*.map`) in `dir`, sorted by name.
fn files_in(dir: &Path) -> Vec<PathBuf> {
    let Ok(read) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = read
        .filter_map(|e| e.ok().map(|e| e.path()))
        // Only regular files (or links to one): a FIFO or a device is
        // never opened.
        .filter(|p| std::fs::metadata(p).is_ok_and(|m| m.is_file()) && is_map(p))
        .map(|p| p.strip_prefix("./").map(Path::to_path_buf).unwrap_or(p))
        .collect();
    files.sort();
    files
}

/// The folders in `dir`, sorted by name.
fn folders_in(dir: &Path) -> Vec<PathBuf> {
    let Ok(read) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut folders: Vec<PathBuf> = read
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .collect();
    folders.sort();
    folders
}

fn same_file(a: &Path, b: &Path) -> bool {
    a == b
        || matches!(
            (std::fs::canonicalize(a), std::fs::canonicalize(b)),
            (Ok(a), Ok(b)) if a == b
        )
}

/// The built-in maps, the map files of `.`, of `maps_dir` and of the
/// folders in it, then the recent files not listed yet.
pub fn entries(maps_dir: &Path, recent: &[PathBuf]) -> Vec<Source> {
    let mut out: Vec<Source> = BUILTIN
        .iter()
        .map(|(n, _)| Source::Builtin((*n).to_string()))
        .collect();
    let mut files = files_in(Path::new("."));
    if !same_file(maps_dir, Path::new(".")) {
        files.extend(files_in(maps_dir));
        for folder in folders_in(maps_dir) {
            files.extend(files_in(&folder));
        }
    }
    files.extend(recent.iter().filter(|p| p.is_file()).cloned());
    for f in files {
        let listed = out
            .iter()
            .any(|s| matches!(s, Source::File(p) if same_file(p, &f)));
        if !listed {
            out.push(Source::File(f));
        }
    }
    out
}

/// The indices of the entries whose label contains `text` (any case).
pub fn matching(entries: &[Source], text: &str) -> Vec<usize> {
    let needle = text.trim().to_lowercase();
    entries
        .iter()
        .enumerate()
        .filter(|(_, s)| label(s).to_lowercase().contains(&needle))
        .map(|(i, _)| i)
        .collect()
}

/// The source a typed text names: a built-in map's name, else a file.
pub fn typed(text: &str) -> Option<Source> {
    let text = text.trim();
    if text.is_empty() {
        return None;
    }
    if BUILTIN.iter().any(|(n, _)| *n == text) {
        return Some(Source::Builtin(text.to_string()));
    }
    Some(Source::File(PathBuf::from(text)))
}

/// A typed path completed as far as the files allow: to the longest name
/// that every match shares, with a `/` after a single folder; and the
/// names that match when there are several (folders with a `/`).
pub fn complete(text: &str) -> (String, Vec<String>) {
    let (dir, stem) = match text.rfind('/') {
        Some(i) => (&text[..=i], &text[i + 1..]),
        None => ("", text),
    };
    let look = if dir.is_empty() { "." } else { dir };
    let Ok(read) = std::fs::read_dir(look) else {
        return (text.to_string(), Vec::new());
    };
    let mut names: Vec<(String, bool)> = read
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let folder = e.path().is_dir();
            let regular = std::fs::metadata(e.path()).is_ok_and(|m| m.is_file());
            let fits = name.starts_with(stem)
                && (folder || (regular && (name.ends_with(".toml") || name.ends_with(".map"))))
                && !(stem.is_empty() && name.starts_with('.'));
            fits.then_some((name, folder))
        })
        .collect();
    names.sort();
    let listed = || -> Vec<String> {
        (names.iter())
            .map(|(n, folder)| format!("{n}{}", if *folder { "/" } else { "" }))
            .collect()
    };
    let completed = match names.as_slice() {
        [] => text.to_string(),
        [(name, folder)] => format!("{dir}{name}{}", if *folder { "/" } else { "" }),
        [(first, _), rest @ ..] => {
            let mut common = first.clone();
            for (n, _) in rest {
                while !n.starts_with(common.as_str()) {
                    common.pop();
                }
            }
            format!(
                "{dir}{}",
                if common.len() > stem.len() {
                    &common
                } else {
                    stem
                }
            )
        }
    };
    let candidates = if names.len() > 1 {
        listed()
    } else {
        Vec::new()
    };
    (completed, candidates)
}

/// The map files of a folder, as the picker lists them.
pub fn maps_in(dir: &Path) -> Vec<PathBuf> {
    files_in(dir)
}

/// The recent files, newest first, from `file` (one path a line).
pub fn load_recent(file: &Path) -> Vec<PathBuf> {
    std::fs::read_to_string(file)
        .map(|t| {
            t.lines()
                .filter(|l| !l.is_empty())
                .map(PathBuf::from)
                .take(RECENT)
                .collect()
        })
        .unwrap_or_default()
}

/// Put `path` first in the recent files kept in `file` (best effort: a
/// list that cannot be written is only not remembered).
pub fn remember(file: &Path, path: &Path) {
    let path = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    let mut list = load_recent(file);
    list.retain(|p| p != &path);
    list.insert(0, path);
    list.truncate(RECENT);
    let text: String = list.iter().map(|p| format!("{}\n", p.display())).collect();
    if let Some(dir) = file.parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    let _ = std::fs::write(file, text);
}

/// Where the recent files are kept: `$XDG_STATE_HOME/evopath/recent`, or
/// `~/.local/state/evopath/recent`.
pub fn recent_file() -> Option<PathBuf> {
    let state = std::env::var_os("XDG_STATE_HOME")
        .filter(|s| !s.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/state")))?;
    Some(state.join("evopath").join("recent"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cargo_toml_is_not_a_map_and_the_maps_are() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        assert!(!is_map(&root.join("Cargo.toml")));
        assert!(is_map(&root.join("maps/initial.toml")));
        assert!(is_map(&root.join("maps/movingai/small.map")));
        assert!(!is_map(&root.join("maps/movingai/small.map.scen")));
    }

    #[test]
    fn matching_ignores_case() {
        let e = vec![
            Source::Builtin("initial".into()),
            Source::File(PathBuf::from("maps/ZType.toml")),
        ];
        assert_eq!(matching(&e, "ztype"), vec![1]);
        assert_eq!(matching(&e, ""), vec![0, 1]);
    }

    #[test]
    fn typed_names_a_builtin_or_a_file() {
        assert_eq!(typed("ztype"), Some(Source::Builtin("ztype".into())));
        assert_eq!(typed(" a.toml "), Some(Source::File("a.toml".into())));
        assert_eq!(typed("  "), None);
    }
}
