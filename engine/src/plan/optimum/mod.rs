//! The exact optimum in cell mode (docs/model.md, exact optimum): the ground truth that
//! every solver is measured against.
//!
//! With the heading smoothness every term but safety is a sum over segments,
//! and safety (eq. 2) only asks whether *some* segment comes closer than k.
//! So a layered shortest-path search over states (cell, "some segment so far
//! is closer than k") finds the exact minimum over all m-tuples of free cells
//! in O(m * cells^2). The turn smoothness (an extension) needs the previous
//! point too: states (previous cell, cell, flag), O(m * cells^3), small maps.

use std::sync::Arc;

use crate::geometry::Point;
use crate::map::{Cell, Map, Mode, Smoothness, Weights};
use crate::objective::{Breakdown, Evaluator, Segments};
use crate::solver::RunConfig;

mod heading;
mod turn;

/// Largest map (in cells) the exact search takes: it visits cells^2 segments.
pub const MAX_CELLS: usize = 1024;
/// Largest map for the turn smoothness, whose search visits cells^3 steps.
pub const MAX_CELLS_TURN: usize = 256;

/// The best feasible path in cell mode.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimum {
    /// The m waypoint cells.
    pub waypoints: Vec<Cell>,
    /// A decision vector that decodes to them (the cell centres).
    pub z: Vec<f64>,
    pub breakdown: Breakdown,
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OptimumError {
    #[error("the exact optimum is defined in cell mode only (the map's mode is {0})")]
    NotCellMode(Mode),
    #[error("the exact optimum takes maps of at most {MAX_CELLS} cells; this one has {0}")]
    TooLarge(usize),
    #[error(
        "with the turn smoothness the exact optimum takes maps of at most {MAX_CELLS_TURN} cells; this one has {0}"
    )]
    TooLargeForTurn(usize),
    #[error("the exact optimum did not finish before its deadline")]
    TimeLimit,
    #[error("the exact optimum was cancelled")]
    Cancelled,
}

/// True if `a` and `b` pose the same exact-optimum problem: the same grid,
/// obstacles, start, target, weights, waypoint count and mode. Solver
/// settings, the ranking, names and events do not change the optimum.
pub fn same_problem(a: &Map, b: &Map) -> bool {
    a.width() == b.width()
        && a.height() == b.height()
        && a.start == b.start
        && a.target == b.target
        && a.objective == b.objective
        && a.planner.waypoints == b.planner.waypoints
        && a.planner.mode == b.planner.mode
        && a.obstacles().eq(b.obstacles())
}

/// Why the search must stop now, if it must: its configuration's
/// deadline passed or its cancel flag is set (checked every 64 cells of a
/// layer).
fn halted(config: &RunConfig) -> Result<(), OptimumError> {
    if config.cancelled() {
        Err(OptimumError::Cancelled)
    } else if config.ended() {
        Err(OptimumError::TimeLimit)
    } else {
        Ok(())
    }
}

/// What both searches start from: an evaluator, the weights, the cell count,
/// m, the free cells and the indices (row * width + col) of start and target.
struct Setup {
    ev: Evaluator,
    w: Weights,
    n: usize,
    m: usize,
    free: Vec<usize>,
    start: usize,
    target: usize,
}

impl Setup {
    fn new(map: &Map, segments: Arc<Segments>, from: Point) -> Self {
        let n = map.cells();
        let index = |c: Cell| c.row * map.width() + c.col;
        let mut ev = Evaluator::with_segments(map, segments);
        ev.set_start(from);
        Setup {
            ev,
            w: map.objective,
            n,
            m: map.planner.waypoints,
            free: (0..n).filter(|&i| map.is_free(map.cell_at(i))).collect(),
            start: index(map.cell_of_point(&from)),
            target: index(map.target),
        }
    }
}

impl Optimum {
    /// The optimum through these waypoint cells, with its breakdown.
    fn of(ev: &mut Evaluator, waypoints: Vec<Cell>) -> Self {
        let z: Vec<f64> = waypoints
            .iter()
            .flat_map(|c| [c.col as f64 + 0.5, c.row as f64 + 0.5])
            .collect();
        let breakdown = ev.breakdown(&z);
        Optimum {
            waypoints,
            z,
            breakdown,
        }
    }
}

/// The minimum of the objective over every m-tuple of free cells, among the
/// feasible paths; `Ok(None)` when no feasible path exists.
pub fn exact(map: &Map) -> Result<Option<Optimum>, OptimumError> {
    exact_with(map, Segments::of(map), &RunConfig::default())
}

/// [`exact`] on the segment geometry `segments` of `map` (shared with the
/// solvers that plan on it), held by `config`: it gives up with
/// [`OptimumError::TimeLimit`] once the deadline has passed, and with
/// [`OptimumError::Cancelled`] once the cancel flag is set.
pub fn exact_with(
    map: &Map,
    segments: Arc<Segments>,
    config: &RunConfig,
) -> Result<Option<Optimum>, OptimumError> {
    exact_from(map, segments, map.center(map.start), config)
}

/// Whether the exact search takes `map`: cell mode, at most [`MAX_CELLS`]
/// cells, and at most [`MAX_CELLS_TURN`] with the turn smoothness; the
/// error says why not.
pub fn defined_for(map: &Map) -> Result<(), OptimumError> {
    if map.planner.mode != Mode::Cell {
        return Err(OptimumError::NotCellMode(map.planner.mode));
    }
    if map.cells() > MAX_CELLS {
        return Err(OptimumError::TooLarge(map.cells()));
    }
    if map.objective.smoothness == Smoothness::Turn && map.cells() > MAX_CELLS_TURN {
        return Err(OptimumError::TooLargeForTurn(map.cells()));
    }
    Ok(())
}

/// [`exact_with`] with the paths starting at the point `from` (any point of
/// the map, not necessarily a cell centre): a drive's reference replanning
/// from wherever the robot is (docs/model.md, drives).
pub fn exact_from(
    map: &Map,
    segments: Arc<Segments>,
    from: Point,
    config: &RunConfig,
) -> Result<Option<Optimum>, OptimumError> {
    defined_for(map)?;
    let setup = Setup::new(map, segments, from);
    match map.objective.smoothness {
        Smoothness::Heading => heading::exact(map, setup, config),
        Smoothness::Turn => turn::exact(map, setup, from, config),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_feasible_path_is_reported() {
        // A wall across the whole map.
        let mut map = Map::new(5, 5).unwrap();
        for col in 0..5 {
            map.set_obstacle(Cell::new(col, 2), true);
        }
        assert_eq!(exact(&map).unwrap(), None);
    }

    #[test]
    fn refuses_continuous_mode_and_large_maps() {
        let mut map = Map::new(4, 4).unwrap();
        map.planner.mode = Mode::Continuous;
        assert_eq!(
            exact(&map),
            Err(OptimumError::NotCellMode(Mode::Continuous))
        );
        let mut big = Map::new(20, 20).unwrap();
        big.objective.smoothness = Smoothness::Turn;
        assert_eq!(exact(&big), Err(OptimumError::TooLargeForTurn(400)));
        let big = Map::new(40, 30).unwrap();
        assert_eq!(exact(&big), Err(OptimumError::TooLarge(1200)));
    }
}
