//! The TOML map format (docs/model.md, map files) in its rooms: reading
//! with a position for every error (`read`), writing in the picture form
//! with every setting (`write`), writing over the file a map came from so
//! that its comments and layout stay (`merge`), and one setting by its key
//! (`settings`, for `--set` and the TUI). The errors are here.

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

use super::{MAX_SIDE, MAX_TICKS, MAX_WAYPOINTS, MIN_SIDE};
use crate::number::SettingError;

mod merge;
mod movers;
mod read;
mod settings;
mod solvers;
mod write;

pub(super) use merge::update;
pub use read::MAX_MAP_FILE_BYTES;
pub(super) use read::parse;
pub(super) use settings::{setting, with_setting};
pub use solvers::OLD_KEYS;
pub(super) use write::write;

/// The largest weight a map may give. Paths have at most 17 segments of at
/// most 1449 cells each, so every objective stays below 1e29: finite, with
/// room to compare.
pub const MAX_WEIGHT: f64 = 1e12;

/// What is wrong with a map, without where.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MapErrorKind {
    #[error("cannot {action}: {message}")]
    Io {
        action: &'static str,
        message: String,
    },
    #[error("{0}")]
    Syntax(String),
    #[error("no built-in map {0:?} (the built-in maps: initial, modified, ztype, patrol, gates)")]
    NoBuiltin(String),
    #[error("width and height must be {MIN_SIDE}..={MAX_SIDE}, got {width} x {height}")]
    Size { width: usize, height: usize },
    #[error("cell {number} is off the map (cells are 1..={cells})")]
    CellOutOfRange { number: i64, cells: usize },
    #[error("start cell {0} is an obstacle")]
    StartOnObstacle(usize),
    #[error("target cell {0} is an obstacle")]
    TargetOnObstacle(usize),
    #[error("start and target are the same cell {0}")]
    StartIsTarget(usize),
    #[error(
        "both obstacle forms given: use either `obstacles` (with `start` and `target`) or `grid`"
    )]
    BothObstacleForms,
    #[error(
        "no obstacles given: add `obstacles = [...]` with `start` and `target`, or a `grid` picture"
    )]
    NoObstacleForm,
    #[error("`{0}` is missing (the `obstacles` form needs `start` and `target`)")]
    Missing(&'static str),
    #[error("`{0}` cannot be given with `grid`: mark it in the picture with S or T")]
    StartTargetWithGrid(&'static str),
    #[error("grid has {found} rows, expected height {expected}")]
    GridRows { found: usize, expected: usize },
    #[error("grid row {row} has {found} cells, expected width {expected} (ragged picture)")]
    RaggedGrid {
        row: usize,
        found: usize,
        expected: usize,
    },
    #[error("grid row {row}: unknown character {ch:?} (use . # S T)")]
    GridChar { row: usize, ch: char },
    #[error("grid must mark exactly one {ch}, found {count}")]
    GridMarker { ch: char, count: usize },
    #[error(
        "weight {name} must be a number in 0..=1e12 (a larger one could make the objective overflow), got {value:?}"
    )]
    Weight { name: &'static str, value: f64 },
    #[error("waypoints must be a whole number in 1..={MAX_WAYPOINTS} or \"auto\", got {0}")]
    Waypoints(String),
    #[error("event step must be 1 or more, and steps must not decrease: got {0}")]
    EventStep(i64),
    #[error("an event needs exactly one of `move`, `add`, `remove`")]
    EventChange,
    #[error("move lists differ in length: {from} from, {to} to")]
    MoveLengths { from: usize, to: usize },
    #[error("event cell {} {what}", cell.map_or("?".to_string(), |c| c.to_string()))]
    EventCell {
        cell: Option<usize>,
        what: &'static str,
    },
    #[error("{solver}.{error}")]
    Setting {
        solver: &'static str,
        error: SettingError,
    },
    #[error("{0}")]
    UnknownKey(Box<UnknownKey>),
    #[error("{0}")]
    Value(Box<BadValue>),
    #[error("[drive]: {0}")]
    Drive(String),
    #[error("[[movers]]: {0}")]
    Mover(String),
    #[error("event tick must be 1..={MAX_TICKS}, got {0}")]
    EventTick(i64),
    #[error(
        "unknown setting `{0}`: use an objective or planner key (alpha, waypoints, ...), ps.KEY, ga.KEY, pso.KEY or a drive key (speed, replan, ...)"
    )]
    UnknownSetting(String),
}

/// What is wrong, and where in the text (a byte span), when a reader
/// fails.
pub(super) type Refusal = (MapErrorKind, Option<Range<usize>>);

/// A key that a table of the map file does not have.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("unknown key `{key}` in [{table}]{}", hint.as_ref().map_or(String::new(), |h| format!(": did you mean `{h}`?")))]
pub struct UnknownKey {
    pub table: String,
    pub key: String,
    /// The known key nearest to it, if one is near.
    pub hint: Option<String>,
}

/// A value that its key does not take.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{key} must be {expected}, got {got}")]
pub struct BadValue {
    pub key: String,
    pub expected: String,
    pub got: String,
}

/// A map error with the file and, where TOML gives one, line and column.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct MapError {
    pub file: Option<PathBuf>,
    /// 1-based line and column.
    pub position: Option<(usize, usize)>,
    pub kind: MapErrorKind,
}

impl fmt::Display for MapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{}:", file.display())?;
            if let Some((line, col)) = self.position {
                write!(f, "{line}:{col}:")?;
            }
            f.write_str(" ")?;
        } else if let Some((line, col)) = self.position {
            write!(f, "line {line}, column {col}: ")?;
        }
        write!(f, "{}", self.kind)
    }
}

impl MapError {
    pub(in crate::map) fn new(
        file: Option<&Path>,
        text: &str,
        span: Option<Range<usize>>,
        kind: MapErrorKind,
    ) -> Self {
        MapError {
            file: file.map(Path::to_path_buf),
            position: span.map(|s| line_col(text, s.start)),
            kind,
        }
    }
}

/// 1-based line and column (in characters) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    let col = before[start..].chars().count() + 1;
    (line, col)
}
