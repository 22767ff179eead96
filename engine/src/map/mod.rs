//! Grid maps with the paper's numbered cells (docs/model.md: grid and cell
//! numbers, map files, built-in maps):
//! obstacles, start, target, objective weights, planner settings and the
//! events of a dynamic environment; loaded from and saved to TOML.

use std::fmt;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::geometry::Point;
use crate::solver::{Algorithm, GaSettings, HasExtensions, PsSettings, PsoSettings, Ranking};

mod drive;
mod file;
pub mod movingai;

pub use drive::{DriveSettings, MAX_SPEED, MAX_TICKS, Mover, Repeat, Replan};
pub use file::{MAX_WEIGHT, MapError, MapErrorKind, OLD_KEYS};

/// Smallest and largest width or height of a map.
pub const MIN_SIDE: usize = 2;
pub const MAX_SIDE: usize = 1024;
/// Largest number of intermediate waypoints m.
pub const MAX_WAYPOINTS: usize = 16;

/// A grid square: column from the left, row from the bottom. Its paper
/// number is `row * width + col + 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Cell {
    pub col: usize,
    pub row: usize,
}

impl Cell {
    pub fn new(col: usize, row: usize) -> Self {
        Cell { col, row }
    }
}

/// Which smoothness term the objective uses (docs/model.md, objective).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Smoothness {
    /// Sum of |atan(dy/dx)| per segment: what eq. 5 says.
    #[default]
    Heading,
    /// Sum of absolute turning angles: the usual meaning.
    Turn,
}

/// How a decision vector decodes into waypoints (docs/model.md, paths and the decision vector).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Waypoints snap to cell centres.
    #[default]
    Cell,
    /// Waypoints are the coordinates themselves.
    Continuous,
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Mode::Cell => "cell",
            Mode::Continuous => "continuous",
        })
    }
}

impl fmt::Display for Smoothness {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Smoothness::Heading => "heading",
            Smoothness::Turn => "turn",
        })
    }
}

/// The weights and constants of eq. 1-3 (the `[objective]` table).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Weights {
    /// Weight of path length.
    pub alpha: f64,
    /// Weight of smoothness.
    pub beta: f64,
    /// Weight of the safety term.
    pub gamma: f64,
    /// The constant C of eq. 2.
    pub c: f64,
    /// Safety margin: a clearance below k triggers C.
    pub k: f64,
    /// Added to infeasible paths (eq. 3).
    pub penalty: f64,
    pub smoothness: Smoothness,
}

impl Default for Weights {
    fn default() -> Self {
        Weights {
            alpha: 1.0,
            beta: 1.0,
            gamma: 10.0,
            c: 1.0,
            k: 0.5,
            penalty: 1000.0,
            smoothness: Smoothness::Heading,
        }
    }
}

/// The planner settings (the `[planner]` table).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Planner {
    /// Intermediate waypoints m (the paper's n = m + 2).
    pub waypoints: usize,
    pub mode: Mode,
    /// How solvers rank candidates (docs/model.md, rankings).
    pub ranking: Ranking,
    /// Pattern search settings (`[planner.ps]`).
    pub ps: PsSettings,
    /// Genetic algorithm settings (`[planner.ga]`).
    pub ga: GaSettings,
    /// Particle swarm settings (`[planner.pso]`).
    pub pso: PsoSettings,
}

impl Default for Planner {
    fn default() -> Self {
        Planner {
            waypoints: 3,
            mode: Mode::Cell,
            ranking: Ranking::Guided,
            ps: PsSettings::default(),
            ga: GaSettings::default(),
            pso: PsoSettings::default(),
        }
    }
}

impl Planner {
    /// The settings of `algorithm`, as the extensions they share see them.
    pub fn solver(&self, algorithm: Algorithm) -> &dyn HasExtensions {
        match algorithm {
            Algorithm::Ps => &self.ps,
            Algorithm::Ga => &self.ga,
            Algorithm::Pso => &self.pso,
        }
    }

    /// [`Planner::solver`], to change them.
    pub fn solver_mut(&mut self, algorithm: Algorithm) -> &mut dyn HasExtensions {
        match algorithm {
            Algorithm::Ps => &mut self.ps,
            Algorithm::Ga => &mut self.ga,
            Algorithm::Pso => &mut self.pso,
        }
    }
}

/// One change of a dynamic environment.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Change {
    /// Obstacle cells `from[i]` move to `to[i]`.
    Move {
        from: Vec<Cell>,
        to: Vec<Cell>,
    },
    Add(Vec<Cell>),
    Remove(Vec<Cell>),
}

/// A change that happens at a replanning step (1, 2, ...) of a scenario,
/// and at a tick of a drive.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Event {
    pub step: u32,
    /// The drive tick (>= 1) when given; otherwise `step * event_ticks`.
    pub tick: Option<u32>,
    pub change: Change,
}

impl Event {
    /// The tick at which a drive applies this event.
    pub fn drive_tick(&self, drive: &DriveSettings) -> u64 {
        self.tick.map_or(
            u64::from(self.step) * u64::from(drive.event_ticks),
            u64::from,
        )
    }
}

/// A grid map: cells, obstacles, start, target, and the settings to plan on it.
#[derive(Clone, Debug, PartialEq)]
pub struct Map {
    pub name: String,
    pub description: String,
    width: usize,
    height: usize,
    obstacles: Vec<bool>,
    pub start: Cell,
    pub target: Cell,
    pub objective: Weights,
    pub planner: Planner,
    pub events: Vec<Event>,
    /// How a drive runs on this map (the `[drive]` table).
    pub drive: DriveSettings,
    /// Obstacle blocks that move on their own during a drive.
    pub movers: Vec<Mover>,
}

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
    /// An empty map with default settings, start bottom-left and target
    /// top-right. Fails if a side is outside 2..=1024.
    pub fn new(width: usize, height: usize) -> Result<Self, MapErrorKind> {
        for side in [width, height] {
            if !(MIN_SIDE..=MAX_SIDE).contains(&side) {
                return Err(MapErrorKind::Size { width, height });
            }
        }
        Ok(Map {
            name: format!("{width} x {height}"),
            description: String::new(),
            width,
            height,
            obstacles: vec![false; width * height],
            start: Cell::new(0, 0),
            target: Cell::new(width - 1, height - 1),
            objective: Weights::default(),
            planner: Planner::default(),
            events: Vec::new(),
            drive: DriveSettings::default(),
            movers: Vec::new(),
        })
    }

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

    /// Load a map from a TOML file.
    pub fn load(path: &Path) -> Result<Map, MapError> {
        let text = std::fs::read_to_string(path).map_err(|e| MapError {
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

    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        self.height
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.width * self.height
    }

    /// The paper's cell number: `row * width + col + 1`.
    pub fn number(&self, cell: Cell) -> usize {
        cell.row * self.width + cell.col + 1
    }

    /// The cell with that number, if it is on the map.
    pub fn cell(&self, number: usize) -> Option<Cell> {
        (1..=self.cells())
            .contains(&number)
            .then(|| self.cell_at(number - 1))
    }

    /// The cell of index `row * width + col`.
    pub fn cell_at(&self, index: usize) -> Cell {
        Cell::new(index % self.width, index / self.width)
    }

    pub fn contains(&self, cell: Cell) -> bool {
        cell.col < self.width && cell.row < self.height
    }

    /// Centre of a cell in world coordinates.
    pub fn center(&self, cell: Cell) -> Point {
        Point::new(cell.col as f64 + 0.5, cell.row as f64 + 0.5)
    }

    /// The cell that contains world point `p` (clamped to the map).
    pub fn cell_of_point(&self, p: &Point) -> Cell {
        let (col, row) = crate::geometry::cell_of(p.x, p.y, self.width, self.height);
        Cell::new(col, row)
    }

    pub fn is_obstacle(&self, cell: Cell) -> bool {
        self.contains(cell) && self.obstacles[cell.row * self.width + cell.col]
    }

    /// Free: on the map and not an obstacle.
    pub fn is_free(&self, cell: Cell) -> bool {
        self.contains(cell) && !self.obstacles[cell.row * self.width + cell.col]
    }

    /// Make `cell` an obstacle or free it. Refuses (returns false) to put an
    /// obstacle on start or target, or off the map.
    pub fn set_obstacle(&mut self, cell: Cell, obstacle: bool) -> bool {
        if !self.contains(cell) || (obstacle && (cell == self.start || cell == self.target)) {
            return false;
        }
        self.obstacles[cell.row * self.width + cell.col] = obstacle;
        true
    }

    /// Free every cell.
    pub fn clear_obstacles(&mut self) {
        self.obstacles.iter_mut().for_each(|o| *o = false);
    }

    /// The obstacle cells, in cell-number order.
    pub fn obstacles(&self) -> impl Iterator<Item = Cell> + '_ {
        self.obstacles
            .iter()
            .enumerate()
            .filter(|(_, o)| **o)
            .map(|(i, _)| self.cell_at(i))
    }

    /// The obstacle cell numbers, ascending.
    pub fn obstacle_numbers(&self) -> Vec<usize> {
        self.obstacles().map(|c| self.number(c)).collect()
    }

    /// Move the start to a free cell other than the target.
    pub fn set_start(&mut self, cell: Cell) -> bool {
        if !self.is_free(cell) || cell == self.target {
            return false;
        }
        self.start = cell;
        true
    }

    /// Move the target to a free cell other than the start.
    pub fn set_target(&mut self, cell: Cell) -> bool {
        if !self.is_free(cell) || cell == self.start {
            return false;
        }
        self.target = cell;
        true
    }

    /// Apply one change. Fails, leaving the map as it was, if a moved or
    /// removed cell is not an obstacle, or an obstacle would land off the map
    /// or on start or target.
    ///
    /// The whole change is checked against the current state first (for a
    /// move: the lengths, then every `from`, then every `to`), then the map
    /// is changed in place: the cost is proportional to the change, not to
    /// the map. A `to` cell may be one of the `from` cells.
    pub fn apply(&mut self, change: &Change) -> Result<(), MapErrorKind> {
        let check_free_target = |c: &Cell| -> Result<(), MapErrorKind> {
            if !self.contains(*c) {
                return Err(MapErrorKind::EventCell {
                    cell: None,
                    what: "lies off the map",
                });
            }
            if *c == self.start || *c == self.target {
                return Err(MapErrorKind::EventCell {
                    cell: Some(self.number(*c)),
                    what: "is the start or the target",
                });
            }
            Ok(())
        };
        let check_obstacle = |c: &Cell| -> Result<(), MapErrorKind> {
            if !self.is_obstacle(*c) {
                return Err(MapErrorKind::EventCell {
                    cell: self.contains(*c).then(|| self.number(*c)),
                    what: "is not an obstacle",
                });
            }
            Ok(())
        };
        let (free, occupy): (&[Cell], &[Cell]) = match change {
            Change::Move { from, to } => {
                if from.len() != to.len() {
                    return Err(MapErrorKind::MoveLengths {
                        from: from.len(),
                        to: to.len(),
                    });
                }
                from.iter().try_for_each(check_obstacle)?;
                to.iter().try_for_each(check_free_target)?;
                (from, to)
            }
            Change::Add(cells) => {
                cells.iter().try_for_each(check_free_target)?;
                (&[], cells)
            }
            Change::Remove(cells) => {
                cells.iter().try_for_each(check_obstacle)?;
                (cells, &[])
            }
        };
        // Every cell is on the map now. Free first, then occupy, so a cell
        // that is both a `from` and a `to` ends up an obstacle.
        let width = self.width;
        for c in free {
            self.obstacles[c.row * width + c.col] = false;
        }
        for c in occupy {
            self.obstacles[c.row * width + c.col] = true;
        }
        Ok(())
    }

    /// Whether every event still applies, in order, to this map (what a
    /// map file needs to load): an edit can take away an obstacle an event
    /// moves, or put the start where an event adds one.
    pub fn events_apply(&self) -> bool {
        let mut sim = self.clone();
        sim.events.clear();
        self.events.iter().all(|e| sim.apply(&e.change).is_ok())
    }

    /// The last event step (0 when the map is static).
    pub fn last_step(&self) -> u32 {
        self.events.iter().map(|e| e.step).max().unwrap_or(0)
    }

    /// Apply every event of `step`, in order. Fails, leaving the map as it
    /// was, at the first change that does not apply: the changes before it
    /// are undone through a log of the cells they touched.
    pub fn apply_step(&mut self, step: u32) -> Result<(), MapErrorKind> {
        // The events are set aside while their changes alter the obstacles
        // (`apply` does not read them), so none is cloned.
        let events = std::mem::take(&mut self.events);
        let mut undo: Vec<(usize, bool)> = Vec::new();
        let mut result = Ok(());
        for e in events.iter().filter(|e| e.step == step) {
            let touched: &[&[Cell]] = match &e.change {
                Change::Move { from, to } => &[from, to],
                Change::Add(cells) | Change::Remove(cells) => &[cells],
            };
            // Old values of the cells this change may write; a failed
            // `apply` writes nothing, so logging before it is safe.
            for c in touched.iter().flat_map(|cells| cells.iter()) {
                if self.contains(*c) {
                    let i = c.row * self.width + c.col;
                    undo.push((i, self.obstacles[i]));
                }
            }
            if let Err(err) = self.apply(&e.change) {
                // Newest first, so a cell touched twice gets its oldest value.
                for &(i, old) in undo.iter().rev() {
                    self.obstacles[i] = old;
                }
                result = Err(err);
                break;
            }
        }
        self.events = events;
        result
    }

    /// The map as a picture, top row first: `.` free, `#` obstacle, `S`, `T`,
    /// one space between cells.
    pub fn picture(&self) -> String {
        let mut out = String::with_capacity(self.cells() * 2 + self.height);
        for row in (0..self.height).rev() {
            for col in 0..self.width {
                if col > 0 {
                    out.push(' ');
                }
                out.push(self.glyph(Cell::new(col, row)));
            }
            out.push('\n');
        }
        out
    }

    /// The picture with each cell's number instead of `.`, right-aligned.
    pub fn numbered_picture(&self) -> String {
        let w = self.cells().to_string().len();
        let mut out = String::new();
        for row in (0..self.height).rev() {
            for col in 0..self.width {
                if col > 0 {
                    out.push(' ');
                }
                let cell = Cell::new(col, row);
                match self.glyph(cell) {
                    '.' => out.push_str(&format!("{:>w$}", self.number(cell))),
                    '#' => out.push_str(&"#".repeat(w)),
                    g => out.push_str(&format!("{g:>w$}")),
                }
            }
            out.push('\n');
        }
        out
    }

    fn glyph(&self, cell: Cell) -> char {
        if cell == self.start {
            'S'
        } else if cell == self.target {
            'T'
        } else if self.is_obstacle(cell) {
            '#'
        } else {
            '.'
        }
    }

    /// A file name stem for this map: its name in lower case, letters and
    /// digits only, words joined by '-'.
    pub fn file_stem(&self) -> String {
        let mut s = String::new();
        for ch in self.name.chars() {
            if ch.is_ascii_alphanumeric() {
                s.push(ch.to_ascii_lowercase());
            } else if !s.ends_with('-') && !s.is_empty() {
                s.push('-');
            }
        }
        let s = s.trim_end_matches('-').to_string();
        if s.is_empty() { "map".into() } else { s }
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
    pub fn load(&self) -> Result<Map, String> {
        match self {
            Source::Builtin(name) => {
                Map::builtin(name).ok_or_else(|| format!("no built-in map {name:?}"))
            }
            Source::File(path) => Map::load(path).map_err(|e| e.to_string()),
        }
    }

    /// The text the map was read from (None for a file that cannot be
    /// read): what a save keeps the comments and layout of.
    pub fn text(&self) -> Option<String> {
        match self {
            Source::Builtin(name) => builtin_text(name).map(str::to_string),
            Source::File(path) => std::fs::read_to_string(path).ok(),
        }
    }
}
