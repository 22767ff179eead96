//! A*, the first reference of the model contract's section 10,
//! "References where the exact search cannot run": the grid benchmark's own
//! convention (Sturtevant, "Benchmarks for Grid-Based Pathfinding", 2012).
//! Moves go between the centres of free cells, 8-connected, a straight move
//! costs 1 and a diagonal one sqrt 2, and a diagonal move needs both cells
//! beside it free (no corner cutting).
//!
//! Lengths are counted exactly, as a number of straight and of diagonal
//! moves ([`Octile`]), so that the search compares path lengths without
//! rounding and the length it reports is the optimal length a Moving AI
//! `.scen` file stores for the problem (to 1e-6 where the file prints eight
//! decimals; the older files print six significant digits).
//!
//! The path reduced to the cells where it turns is a path in the model's
//! sense. With the safety margin k <= 0.5 every segment of it is allowed:
//! a straight move between free cells stays 0.5 from every obstacle, a
//! diagonal one without corner cutting at least sqrt 0.5, so it crosses
//! nothing and its safety term is 0.

use std::cmp::Ordering;
use std::ops::Add;

use pathfinding::directed::astar::astar;
use pathfinding::num_traits::Zero;

use crate::map::Map;
use crate::reference::{Grid, ReferencePath, centres, turning_cells};

/// A length of `straight` moves of 1 and `diagonal` moves of sqrt 2,
/// compared exactly: a + b sqrt 2 = c + d sqrt 2 only when a = c and
/// b = d, since sqrt 2 is irrational, so the order is total and agrees
/// with equality of the pairs. The value as a number is kept beside the
/// counts: the search compares lengths far more often than it adds them.
#[derive(Clone, Copy, Debug, Default)]
pub struct Octile {
    straight: u32,
    diagonal: u32,
    length: f64,
}

impl Octile {
    /// One straight move.
    pub const STRAIGHT: Octile = Octile {
        straight: 1,
        diagonal: 0,
        length: 1.0,
    };

    /// One diagonal move.
    pub const DIAGONAL: Octile = Octile {
        straight: 0,
        diagonal: 1,
        length: std::f64::consts::SQRT_2,
    };

    pub fn new(straight: u32, diagonal: u32) -> Octile {
        Octile {
            straight,
            diagonal,
            length: f64::from(straight) + f64::from(diagonal) * std::f64::consts::SQRT_2,
        }
    }

    /// The octile distance between two cells `dcol` columns and `drow`
    /// rows apart: the length of the shortest 8-connected path on an empty
    /// grid, the A* heuristic (admissible and consistent).
    pub fn between(dcol: u32, drow: u32) -> Octile {
        let (lo, hi) = (dcol.min(drow), dcol.max(drow));
        Octile::new(hi - lo, lo)
    }

    pub fn straight(&self) -> u32 {
        self.straight
    }

    pub fn diagonal(&self) -> u32 {
        self.diagonal
    }

    /// The length as a number: `straight + diagonal * sqrt 2`.
    pub fn length(&self) -> f64 {
        self.length
    }
}

impl PartialEq for Octile {
    fn eq(&self, other: &Octile) -> bool {
        (self.straight, self.diagonal) == (other.straight, other.diagonal)
    }
}

impl Eq for Octile {}

impl Add for Octile {
    type Output = Octile;

    fn add(self, other: Octile) -> Octile {
        Octile::new(
            self.straight + other.straight,
            self.diagonal + other.diagonal,
        )
    }
}

impl Zero for Octile {
    fn zero() -> Octile {
        Octile::default()
    }

    fn is_zero(&self) -> bool {
        *self == Octile::default()
    }
}

impl Ord for Octile {
    /// a + b sqrt 2 against c + d sqrt 2. Two lengths that differ by more
    /// than the rounding of their floating-point values compare as those
    /// values; closer ones exactly: (a - c) against (d - b) sqrt 2, decided
    /// by the signs, and where both sides have the same sign by comparing
    /// squares, in integers.
    fn cmp(&self, other: &Octile) -> Ordering {
        // Ties are common in A* on a grid: many cells share one f.
        if self == other {
            return Ordering::Equal;
        }
        let (l, r) = (self.length, other.length);
        // Each value is within a few units in the last place of the exact
        // one.
        if (l - r).abs() > 1e-12 * (l + r) + 1e-12 {
            return l.total_cmp(&r);
        }
        let x = i128::from(self.straight) - i128::from(other.straight);
        let y = i128::from(other.diagonal) - i128::from(self.diagonal);
        // Compare x with y * sqrt 2.
        match (x.signum(), y.signum()) {
            (0, 0) => Ordering::Equal,
            (sx, sy) if sx >= 0 && sy <= 0 => Ordering::Greater,
            (sx, sy) if sx <= 0 && sy >= 0 => Ordering::Less,
            // Both positive: x > y sqrt 2 when x^2 > 2 y^2.
            (1, _) => (x * x).cmp(&(2 * y * y)),
            // Both negative: x > y sqrt 2 when |x| < |y| sqrt 2.
            _ => (2 * y * y).cmp(&(x * x)),
        }
    }
}

impl PartialOrd for Octile {
    fn partial_cmp(&self, other: &Octile) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// A path found on the grid: its cells (indices, start to target), its
/// length, and the nodes expanded.
#[derive(Clone, Debug)]
pub(crate) struct GridPath {
    pub cells: Vec<usize>,
    pub length: Octile,
    pub expanded: usize,
}

/// The benchmark's A* on `map` from its start to its target: the shortest
/// 8-connected path without corner cutting, or None when there is none
/// (or the start or target is not a free cell).
pub fn plan(map: &Map) -> Option<ReferencePath> {
    let grid = Grid::of(map);
    let path = search(
        &grid,
        grid.index(map.start),
        grid.index(map.target),
        |_, _| true,
    )?;
    Some(reference_path(&grid, &path))
}

/// The reference path of a grid path: every cell, and the points where it
/// turns.
pub(crate) fn reference_path(grid: &Grid, path: &GridPath) -> ReferencePath {
    ReferencePath {
        points: centres(grid, &turning_cells(grid, &path.cells)),
        cells: path.cells.iter().map(|&c| grid.cell(c)).collect(),
        length: path.length.length(),
        expanded: path.expanded,
    }
}

/// A* over the benchmark's moves from `start` to `target` (cell indices)
/// that `allowed(from, to)` also accepts, with the octile heuristic.
pub(crate) fn search(
    grid: &Grid,
    start: usize,
    target: usize,
    mut allowed: impl FnMut(usize, usize) -> bool,
) -> Option<GridPath> {
    if !grid.is_free(start) || !grid.is_free(target) {
        return None;
    }
    let target_cell = grid.cell(target);
    let mut expanded = 0;
    let (cells, length) = astar(
        &start,
        |&i| {
            expanded += 1;
            let mut moves = [(0, false); 8];
            let n = grid.moves(i, &mut moves);
            let mut out = [None; 8];
            for (slot, &(j, diagonal)) in out.iter_mut().zip(&moves[..n]) {
                if allowed(i, j) {
                    let step = if diagonal {
                        Octile::DIAGONAL
                    } else {
                        Octile::STRAIGHT
                    };
                    *slot = Some((j, step));
                }
            }
            out.into_iter().flatten()
        },
        |&i| {
            let c = grid.cell(i);
            // Sides are at most 1024: the differences fit.
            Octile::between(
                c.col.abs_diff(target_cell.col) as u32,
                c.row.abs_diff(target_cell.row) as u32,
            )
        },
        |&i| i == target,
    )?;
    Some(GridPath {
        cells,
        length,
        expanded,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn o(straight: u32, diagonal: u32) -> Octile {
        Octile::new(straight, diagonal)
    }

    #[test]
    fn octile_lengths_compare_exactly() {
        // 1.414.. < 2 > 1.414..; 3 + 0 = 3 < 0 + 3 sqrt 2 = 4.24..
        assert!(o(0, 1) < o(2, 0));
        assert!(o(1, 0) < o(0, 1));
        assert!(o(3, 0) < o(0, 3));
        // 7 against 5 sqrt 2 = 7.0711: close, and still exact.
        assert!(o(7, 0) < o(0, 5));
        assert!(o(0, 5) < o(8, 0));
        // 99 sqrt 2 = 140.007..: above 140, below 141.
        assert!(o(140, 0) < o(0, 99));
        assert!(o(0, 99) < o(141, 0));
        assert!(o(1, 98) > o(0, 98));
        assert_eq!(o(4, 2).cmp(&o(4, 2)), Ordering::Equal);
        // Closer than the values' tolerance: 470832 sqrt 2 =
        // 665856.99999925, which the exact comparison decides.
        assert!(o(0, 470_832) < o(665_857, 0));
        assert!(o(665_856, 0) < o(0, 470_832));
        assert_eq!(o(1, 2) + o(3, 4), o(4, 6));
        let mut v = [o(0, 5), o(7, 0), o(2, 3), o(5, 1), o(3, 3)];
        v.sort();
        let lengths: Vec<f64> = v.iter().map(Octile::length).collect();
        assert!(lengths.windows(2).all(|w| w[0] < w[1]), "{lengths:?}");
    }

    #[test]
    fn the_heuristic_is_the_octile_distance() {
        assert_eq!(Octile::between(5, 2), o(3, 2));
        assert_eq!(Octile::between(2, 5), o(3, 2));
        assert_eq!(Octile::between(0, 0), o(0, 0));
    }

    #[test]
    fn a_wall_makes_the_path_go_round() {
        let mut map = Map::new(5, 3).unwrap();
        for row in 0..2 {
            map.set_obstacle(crate::map::Cell::new(2, row), true);
        }
        map.start = crate::map::Cell::new(0, 0);
        map.target = crate::map::Cell::new(4, 0);
        let path = plan(&map).unwrap();
        // Up a diagonal is not possible next to the wall: (0,0) (1,1)
        // needs (1,0) and (0,1) free, which they are; (1,1) to (2,2) needs
        // (2,1) free, which it is not. So: diagonal, up, over, down, diagonal.
        assert!((path.length - (2.0 + 2.0 * std::f64::consts::SQRT_2 + 2.0)).abs() < 1e-12);
        assert_eq!(path.cells.first(), Some(&map.start));
        assert_eq!(path.cells.last(), Some(&map.target));
        assert_eq!(path.points.len(), 6);
        map.set_obstacle(crate::map::Cell::new(2, 2), true);
        assert_eq!(plan(&map), None);
    }
}
