//! Where maps come from: the built-in maps, map files (read, written, saved
//! over the file a map came from), and a setting changed by its key.

use std::path::{Path, PathBuf};

use super::file;
use super::{Map, MapError, MapErrorKind};

/// The built-in maps, by name: the paper's environments and two maps made
/// for drives (docs/model.md, built-in maps).
pub const BUILTIN: [(&str, &str); 5] = [
    (
        "initial",
        include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../maps/initial.toml")),
    ),
    (
        "modified",
        include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../maps/modified.toml"
        )),
    ),
    (
        "ztype",
        include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../maps/ztype.toml")),
    ),
    (
        "patrol",
        include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../maps/patrol.toml")),
    ),
    (
        "gates",
        include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../maps/gates.toml")),
    ),
];

impl Map {
    /// The built-in map of that name (`initial`, `modified`, `ztype`).
    pub fn builtin(name: &str) -> Option<Map> {
        let text = builtin_text(name)?;
        // The built-in files are tested to parse.
        Map::from_toml(text, Some(Path::new(&format!("{name}.toml")))).ok()
    }

    /// The paper's initial environment, the default map.
    pub fn initial() -> Map {
        Map::builtin("initial").expect("the built-in initial map parses")
    }

    /// A built-in name or a path to a TOML file.
    pub fn load_or_builtin(spec: &str) -> Result<Map, MapError> {
        if let Some(map) = Map::builtin(spec) {
            return Ok(map);
        }
        Map::load(Path::new(spec))
    }

    /// Parse a map from TOML text; `path` only names the file in errors.
    pub fn from_toml(text: &str, path: Option<&Path>) -> Result<Map, MapError> {
        file::parse(text).map_err(|(kind, span)| MapError::new(path, text, span, kind))
    }

    /// Load a map from a TOML file of at most [`super::MAX_MAP_FILE_BYTES`].
    pub fn load(path: &Path) -> Result<Map, MapError> {
        let text = file::read_capped(path).map_err(|e| MapError {
            file: Some(path.to_path_buf()),
            position: None,
            kind: MapErrorKind::Io {
                action: "read",
                message: e.to_string(),
            },
        })?;
        Map::from_toml(&text, Some(path))
    }

    /// The map as TOML in the picture form, with all its settings.
    pub fn to_toml(&self) -> String {
        file::write(self)
    }

    /// Save atomically: a reader sees the old file or the new one, never a
    /// part. A link is written through, an existing file keeps its
    /// permissions, a read-only file or a folder is refused; on failure
    /// nothing at `path` changes.
    pub fn save(&self, path: &Path) -> Result<(), MapError> {
        self.save_text(path, &self.to_toml())
    }

    /// This map with one setting changed, checked as a map file is: `key`
    /// is a file key (`alpha`, `waypoints`, `ps.restarts`, `ga.encoding`,
    /// `planner.pso.swarm`, ...), `value` a TOML value. The one way to
    /// change a setting from the command line, the TUI panel or a script.
    pub fn with_setting(&self, key: &str, value: &str) -> Result<Map, MapErrorKind> {
        file::with_setting(self, key, value)
    }

    /// A setting's value as a map file writes it (see [`Map::with_setting`]).
    pub fn setting(&self, key: &str) -> Option<String> {
        file::setting(self, key)
    }

    /// The map as TOML written over `original` (the text it was loaded
    /// from): comments and layout stay where nothing changed. The whole
    /// picture-form file when `original` is not a map file.
    pub fn to_toml_over(&self, original: &str) -> String {
        file::update(original, self).unwrap_or_else(|| self.to_toml())
    }

    /// [`Map::save`] keeping the comments and layout of `original`.
    pub fn save_over(&self, path: &Path, original: &str) -> Result<(), MapError> {
        self.save_text(path, &self.to_toml_over(original))
    }

    fn save_text(&self, path: &Path, text: &str) -> Result<(), MapError> {
        crate::save::save_atomic(path, text).map_err(|e| MapError {
            file: Some(path.to_path_buf()),
            position: None,
            kind: MapErrorKind::Io {
                action: "save",
                message: e.to_string(),
            },
        })
    }
}

/// Where a map came from, for titles and saving.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Source {
    Builtin(String),
    File(PathBuf),
}

/// The TOML text of the built-in map of that name.
pub fn builtin_text(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

impl Source {
    /// Load the map from where it came from; the error as one line.
    pub fn load(&self) -> Result<Map, MapError> {
        match self {
            Source::Builtin(name) => Map::builtin(name).ok_or_else(|| MapError {
                file: None,
                position: None,
                kind: MapErrorKind::NoBuiltin(crate::text::one_line(name)),
            }),
            Source::File(path) => Map::load(path),
        }
    }

    /// The text the map was read from (None for a file that cannot be
    /// read): what a save keeps the comments and layout of.
    pub fn text(&self) -> Option<String> {
        match self {
            Source::Builtin(name) => builtin_text(name).map(str::to_string),
            Source::File(path) => file::read_capped(path).ok(),
        }
    }
}
