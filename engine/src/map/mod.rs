//! Grid maps with the paper's numbered cells (docs/model.md: grid and cell
//! numbers, map files, built-in maps):
//! obstacles, start, target, objective weights, planner settings and the
//! events of a dynamic environment; loaded from and saved to TOML.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::geometry::Point;
use crate::solver::{Algorithm, GaSettings, HasExtensions, PsSettings, PsoSettings, Ranking};

mod drive;
mod events;
mod file;
pub mod movingai;
mod source;

pub use drive::{DriveSettings, MAX_REPLAN, MAX_SPEED, MAX_TICKS, Mover, Repeat, Replan};
pub use file::{
    BadValue, MAX_MAP_FILE_BYTES, MAX_WEIGHT, MapError, MapErrorKind, OLD_KEYS, UnknownKey,
};
pub use source::{BUILTIN, Source, builtin_text, read_map_text};

/// Smallest and largest width or height of a map.
pub const MIN_SIDE: usize = 2;
pub const MAX_SIDE: usize = 1024;
/// Largest number of intermediate waypoints m.
pub const MAX_WAYPOINTS: usize = 2048;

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
    /// `waypoints = "auto"`: m is chosen for the map before the solvers
    /// start, from the turning points of its any-angle path
    /// (`planning::resolved`); `waypoints` is then the m of the last
    /// choice.
    #[serde(skip)]
    pub waypoints_auto: bool,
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
            waypoints_auto: false,
            mode: Mode::Cell,
            ranking: Ranking::Guided,
            ps: PsSettings::default(),
            ga: GaSettings::default(),
            pso: PsoSettings::default(),
        }
    }
}

/// Maps over this many cells are large: the exact search does not take
/// them, they have no segment table, and they plan with
/// [`Planner::for_large_maps`] when imported or generated.
pub const LARGE_MAP_CELLS: usize = 1024;

impl Planner {
    /// The planner of a large map (over [`LARGE_MAP_CELLS`] cells) as the
    /// importer and the generators give it (docs/solvers.md, large maps):
    /// `waypoints = "auto"`, and solver settings that spend their budget on
    /// refining the reference path every solver starts from (one short
    /// search for PS, small populations without the memetic step for the
    /// GA and PSO, descents of one cell, PS's window move of one cell).
    pub fn for_large_maps() -> Planner {
        let mut p = Planner {
            waypoints_auto: true,
            ..Planner::default()
        };
        p.ps.restarts = 0;
        // A poll costs 4m evaluations of O(m) segments: with the hundreds
        // of waypoints a maze of doors needs, PS's usual budget takes
        // seconds. It starts from the reference path, so a short search
        // only improves on it.
        p.ps.evaluations_per_variable = 20;
        p.ga.population = 10;
        p.ga.generations = 20;
        p.ga.stall = 3;
        p.ga.restarts = 0;
        p.ga.bits = 16;
        p.pso.swarm = 10;
        p.pso.iterations = 20;
        p.pso.stall = 3;
        p.pso.restarts = 0;
        for a in Algorithm::ALL {
            let s = p.solver_mut(a);
            s.extensions_mut().local_radius = 1;
            s.extensions_mut().window = if a == Algorithm::Ps { 1 } else { 0 };
            if let Some(g) = s.global_mut() {
                g.local_search = 0;
            }
        }
        p
    }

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
