//! What the two reference planners of the model contract's section 10,
//! "References where the exact search cannot run", have in common: the
//! path they return and the grid of moves they search on; and the two as
//! planners beside the solvers (`planner`: which one, one run of it scored
//! by the paper's objective, the better of two).
//!
//! Both references are paths in the sense of docs/model.md, "Paths and the
//! decision vector": the start's centre, turning points at cell centres,
//! the target's centre. Evaluating one with the paper's objective is
//! `Evaluator::new(&map).breakdown_of_points(path.points.clone())`.

use crate::geometry::Point;
use crate::map::{Cell, Map};

pub mod anyangle;
pub mod astar;
mod planner;

pub use planner::{ReferencePlanner, ReferenceRun, best_of, no_path, run};

/// A path from a reference planner (`astar`, `anyangle`).
#[derive(Clone, Debug, PartialEq)]
pub struct ReferencePath {
    /// The path in the model's sense: the start's centre, the centres of the
    /// cells where it turns, the target's centre. What the objective
    /// evaluates.
    pub points: Vec<Point>,
    /// The cells of the path, start to target: for A* every cell it moves
    /// through (one move apart), for any-angle the cells of `points`.
    pub cells: Vec<Cell>,
    /// The planner's length: for A* exactly `straight + diagonal * sqrt 2`
    /// (the benchmark's optimal length), for any-angle the sum of the
    /// Euclidean lengths of its segments, as the objective sums them.
    pub length: f64,
    /// Nodes the planner's searches expanded.
    pub expanded: usize,
}

/// The free cells of a map and its 8-connected moves under the benchmark's
/// convention (model section 10): a straight move to a free cell,
/// a diagonal move to a free cell when both cells beside it are free too
/// (no corner cutting). Cells are indices `row * width + col`.
#[derive(Clone, Debug)]
pub(crate) struct Grid {
    pub width: usize,
    pub height: usize,
    pub free: Vec<bool>,
}

impl Grid {
    pub fn of(map: &Map) -> Grid {
        let mut free = vec![true; map.cells()];
        for c in map.obstacles() {
            free[c.row * map.width() + c.col] = false;
        }
        Grid {
            width: map.width(),
            height: map.height(),
            free,
        }
    }

    pub fn index(&self, cell: Cell) -> usize {
        cell.row * self.width + cell.col
    }

    pub fn cell(&self, i: usize) -> Cell {
        Cell::new(i % self.width, i / self.width)
    }

    /// The centre of cell `i`.
    pub fn centre(&self, i: usize) -> Point {
        Point::new((i % self.width) as f64 + 0.5, (i / self.width) as f64 + 0.5)
    }

    /// True if cell `i` is on the map and free.
    pub fn is_free(&self, i: usize) -> bool {
        self.free.get(i).copied().unwrap_or(false)
    }

    /// True if cell `c` lies on the ray from cell `a` through cell `b`,
    /// beyond `b`: the segment from a to c is the one from a to b and the
    /// one from b to c.
    pub fn continues(&self, a: usize, b: usize, c: usize) -> bool {
        let w = self.width as i64;
        let xy = |i: usize| ((i as i64) % w, (i as i64) / w);
        let ((ax, ay), (bx, by), (cx, cy)) = (xy(a), xy(b), xy(c));
        let (ux, uy, vx, vy) = (bx - ax, by - ay, cx - bx, cy - by);
        ux * vy - uy * vx == 0 && ux * vx + uy * vy > 0
    }

    /// The benchmark's moves from free cell `i`: (cell, diagonal), written
    /// into `out`, straight moves first; returns how many.
    pub fn moves(&self, i: usize, out: &mut [(usize, bool); 8]) -> usize {
        let (w, h) = (self.width, self.height);
        let (c, r) = (i % w, i / w);
        let free = |j: usize| self.free[j];
        let east = c + 1 < w && free(i + 1);
        let north = r + 1 < h && free(i + w);
        let west = c > 0 && free(i - 1);
        let south = r > 0 && free(i - w);
        let mut n = 0;
        let mut push = |ok: bool, j: usize, diagonal: bool| {
            if ok {
                out[n] = (j, diagonal);
                n += 1;
            }
        };
        push(east, i + 1, false);
        push(north, i + w, false);
        push(west, i.wrapping_sub(1), false);
        push(south, i.wrapping_sub(w), false);
        // A diagonal move needs both cells beside it free: no corner cutting.
        push(east && north && free(i + w + 1), i + w + 1, true);
        push(west && north && free(i + w - 1), i + w - 1, true);
        push(
            west && south && free(i - w - 1),
            i.wrapping_sub(w + 1),
            true,
        );
        push(
            east && south && free(i + 1 - w),
            (i + 1).wrapping_sub(w),
            true,
        );
        n
    }
}

/// The cells of a grid path where it turns, with its first and last cell:
/// the path reduced to the points the model's path needs (consecutive
/// cells that continue in the same direction add no point).
pub(crate) fn turning_cells(grid: &Grid, cells: &[usize]) -> Vec<usize> {
    let step = |a: usize, b: usize| {
        let (ca, cb) = (grid.cell(a), grid.cell(b));
        (
            cb.col as isize - ca.col as isize,
            cb.row as isize - ca.row as isize,
        )
    };
    let mut out = Vec::new();
    for (i, &c) in cells.iter().enumerate() {
        let turns =
            i == 0 || i + 1 == cells.len() || step(cells[i - 1], c) != step(c, cells[i + 1]);
        if turns {
            out.push(c);
        }
    }
    out
}

/// The centres of `cells`, with a lone cell doubled so that a path always
/// has a start and a target point.
pub(crate) fn centres(grid: &Grid, cells: &[usize]) -> Vec<Point> {
    let mut points: Vec<Point> = cells.iter().map(|&c| grid.centre(c)).collect();
    if points.len() == 1 {
        points.push(points[0]);
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(picture: &str) -> Grid {
        let rows: Vec<&str> = picture.lines().rev().collect();
        Grid {
            width: rows[0].len(),
            height: rows.len(),
            free: rows
                .iter()
                .flat_map(|r| r.chars().map(|c| c == '.'))
                .collect(),
        }
    }

    #[test]
    fn diagonal_moves_need_both_cells_beside_them_free() {
        let g = grid("...\n.#.\n...");
        let mut out = [(0, false); 8];
        // From the bottom-left corner: right and up; the diagonal would
        // cut the obstacle's corner.
        let n = g.moves(0, &mut out);
        assert_eq!(&out[..n], &[(1, false), (3, false)]);
        let g = grid("...\n...\n...");
        let n = g.moves(4, &mut out);
        assert_eq!(n, 8);
        assert_eq!(out[..n].iter().filter(|m| m.1).count(), 4);
    }

    #[test]
    fn a_path_keeps_its_ends_and_turns() {
        let g = grid("....\n....\n....");
        // (0,0) (1,0) (2,0) (3,1) (3,2): turns at (2,0) and at (3,1).
        let cells = [0, 1, 2, 7, 11];
        assert_eq!(turning_cells(&g, &cells), vec![0, 2, 7, 11]);
        assert_eq!(turning_cells(&g, &[0, 1, 2, 3]), vec![0, 3]);
        assert_eq!(centres(&g, &[5]).len(), 2);
    }
}
