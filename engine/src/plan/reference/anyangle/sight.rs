//! Line of sight between cell centres under the model's own rule
//! (docs/model.md, "Geometry: inside, crosses, clearance"; model section
//! 10, "References where the exact search cannot run"): the segment from
//! the centre of cell a to the centre of cell b is *allowed* when it
//! crosses no obstacle cell and no obstacle cell is closer than k. That
//! is exactly `!info.crosses && !info.close` for
//! `info = Evaluator::new(map).cell_segment_once(a, b)`, so a path of
//! allowed segments is feasible and its safety term is 0.
//!
//! Why not ask the evaluator: it answers the same in O(cells crossed)
//! too, but it always measures the whole segment (its length, heading
//! and the length inside every obstacle it crosses) and walks the grid
//! twice. A planner asks mostly about segments that are not allowed, and
//! only needs yes or no: this test walks once and stops at the first
//! obstacle that decides. The answer is the evaluator's, to the bit
//! (tests compare the two on random segments of random maps):
//!
//! - It walks the same cells ([`geometry::centre_segment_cells`]), and the
//!   segment crosses an obstacle exactly when one of them is one.
//! - A point of the segment lies in one of the walked cells' squares, and is
//!   at least the gap between that square and an obstacle's square from the
//!   obstacle. So only the obstacles at an offset whose gap is at most
//!   k + 1e-7 from a walked cell can be closer than k; the others are more
//!   than k + 1e-7 away, far beyond any rounding of the distances measured.
//!   Of those, an obstacle whose square is farther than k + 1e-7 from the
//!   segment's line (an exact integer test) is skipped too. The rest are
//!   decided as the evaluator decides them: with the same function, from a
//!   to b ([`geometry::segment_square_distance`]), compared with k the same
//!   way. Where the exact distance is more than 1e-9 from k that function
//!   (accurate to about 1e-12 on these coordinates) cannot disagree with it,
//!   so there the exact distance decides, computed in integers from
//!   doubled coordinates (one division); only the rest, such as the walls
//!   of a corridor exactly 0.5 from its centre line, are measured in
//!   floating point.
//! - With k large enough that the offsets reach more than 16 cells, the
//!   evaluator scans a band around the segment instead; so does this test,
//!   by asking the evaluator.

use crate::geometry::{self, Square};
use crate::map::Map;
use crate::objective::Evaluator;

/// How much farther than k an obstacle may be and still be measured.
const SLACK: f64 = 1e-7;

/// How far from k an exact distance must be for the floating-point
/// measurement to agree with it.
const BAND: f64 = 1e-9;

/// The largest reach of the offsets; beyond it the evaluator decides.
const MAX_REACH: isize = 16;

/// Which segments between cell centres a map allows (see the module doc).
#[derive(Clone, Debug)]
pub struct Sight {
    width: usize,
    height: usize,
    obstacle: Vec<bool>,
    k: f64,
    /// k > 0: segments must keep a clearance (k NaN or <= 0 never
    /// trigger the safety term).
    keeps_clear: bool,
    /// The offsets (dcol, drow) at which an obstacle square can be within
    /// k + SLACK of a point of a cell's square.
    offsets: Vec<(isize, isize)>,
    /// Per free cell: some obstacle lies at one of the offsets.
    near: Vec<bool>,
    /// Four times the squared distances below which an obstacle is surely
    /// closer than k, and above which it surely is not (see [`BAND`]).
    surely_close: f64,
    surely_clear: f64,
    /// With a very large k: the evaluator answers.
    scan: Option<Box<Evaluator>>,
}

impl Sight {
    /// The rule of `map`, with its obstacles and its safety margin k.
    pub fn new(map: &Map) -> Sight {
        let (width, height) = (map.width(), map.height());
        let mut obstacle = vec![false; map.cells()];
        for c in map.obstacles() {
            obstacle[c.row * width + c.col] = true;
        }
        let k = map.objective.k;
        let keeps_clear = k > 0.0;
        let mut sight = Sight {
            width,
            height,
            obstacle,
            k,
            keeps_clear,
            offsets: Vec::new(),
            near: Vec::new(),
            surely_close: 4.0 * (k - BAND).max(0.0).powi(2),
            surely_clear: 4.0 * (k + BAND).powi(2),
            scan: None,
        };
        if !keeps_clear {
            return sight;
        }
        let reach = (k + SLACK).floor() + 1.0;
        if reach > MAX_REACH as f64 {
            sight.scan = Some(Box::new(Evaluator::new(map)));
            return sight;
        }
        let reach = reach as isize;
        let limit = (k + SLACK) * (k + SLACK);
        for dr in -reach..=reach {
            for dc in -reach..=reach {
                // The gap between two squares dc, dr cells apart.
                let gx = (dc.abs() - 1).max(0) as f64;
                let gy = (dr.abs() - 1).max(0) as f64;
                if (dc, dr) != (0, 0) && gx * gx + gy * gy <= limit {
                    sight.offsets.push((dc, dr));
                }
            }
        }
        sight.near = if reach == 1 {
            // The offsets are the 8 neighbours: near is the obstacles grown
            // by a 3 x 3 block, in a pass along the rows and one along the
            // columns (an obstacle is near itself, which the walk never
            // asks: it stops at obstacles).
            let o = &sight.obstacle;
            let rows: Vec<bool> = (0..width * height)
                .map(|i| {
                    let c = i % width;
                    o[i] || (c > 0 && o[i - 1]) || (c + 1 < width && o[i + 1])
                })
                .collect();
            (0..width * height)
                .map(|i| {
                    rows[i]
                        || (i >= width && rows[i - width])
                        || (i + width < rows.len() && rows[i + width])
                })
                .collect()
        } else {
            // Mark the cells at the offsets back from each obstacle.
            let mut near = vec![false; width * height];
            for (q, _) in sight.obstacle.iter().enumerate().filter(|(_, o)| **o) {
                let (qc, qr) = ((q % width) as isize, (q / width) as isize);
                for &(dc, dr) in &sight.offsets {
                    let (c, r) = (qc - dc, qr - dr);
                    if c >= 0 && r >= 0 && c < width as isize && r < height as isize {
                        near[r as usize * width + c as usize] = true;
                    }
                }
            }
            near
        };
        sight
    }

    /// The index of the obstacle cell at (col, row), if there is one.
    fn obstacle_at(&self, col: isize, row: isize) -> Option<usize> {
        if col < 0 || row < 0 || col >= self.width as isize || row >= self.height as isize {
            return None;
        }
        let i = row as usize * self.width + col as usize;
        self.obstacle[i].then_some(i)
    }

    /// True if the segment from the centre of cell `a` to the centre of cell
    /// `b` (indices row * width + col) crosses no obstacle and keeps a
    /// clearance of at least k from every obstacle, measured from a to b as
    /// the objective measures a path's segments. False if a cell is off the
    /// map.
    pub fn allowed(&self, a: usize, b: usize) -> bool {
        if a >= self.obstacle.len() || b >= self.obstacle.len() {
            return false;
        }
        if let Some(ev) = &self.scan {
            let info = ev.cell_segment_once(a, b);
            return !info.crosses && !info.close;
        }
        let w = self.width;
        let ((ac, ar), (bc, br)) = ((a % w, a / w), (b % w, b / w));
        if !self.keeps_clear {
            return geometry::centre_segment_cells((ac, ar), (bc, br), |c, r| {
                !self.obstacle[r * w + c]
            });
        }
        let pa = geometry::Point::new(ac as f64 + 0.5, ar as f64 + 0.5);
        let pb = geometry::Point::new(bc as f64 + 0.5, br as f64 + 0.5);
        let (ac, ar) = (ac as i64, ar as i64);
        let (dx, dy) = (bc as i64 - ac, br as i64 - ar);
        // The square at offset (qc - ac, qr - ar) from a's cell is at least
        // (|s| - (|dx| + |dy|) / 2) / |d| from the segment's line, s the
        // cross product of d = (dx, dy) with the offset; doubled to stay in
        // integers.
        let line = dx != 0 || dy != 0;
        let bound = 2.0 * (self.k + SLACK) * ((dx * dx + dy * dy) as f64).sqrt();
        let spread = dx.abs() + dy.abs();
        // The ends in doubled coordinates, where centres are odd integers.
        let ends = (
            (2 * ac + 1, 2 * ar + 1),
            (2 * bc as i64 + 1, 2 * br as i64 + 1),
        );
        geometry::centre_segment_cells((ac as usize, ar as usize), (bc, br), |c, r| {
            let i = r * w + c;
            if self.obstacle[i] {
                return false;
            }
            if !self.near[i] {
                return true;
            }
            for &(dc, dr) in &self.offsets {
                let (qc, qr) = (c as isize + dc, r as isize + dr);
                if self.obstacle_at(qc, qr).is_none() {
                    continue;
                }
                if line {
                    let s = dx * (qr as i64 - ar) - dy * (qc as i64 - ac);
                    if (2 * s.abs() - spread) as f64 > bound {
                        continue;
                    }
                }
                let d = distance_squared_x4(ends, (qc as i64, qr as i64));
                if d < self.surely_close {
                    return false;
                }
                if d <= self.surely_clear {
                    let sq = Square::cell(qc as usize, qr as usize);
                    if geometry::segment_square_distance(&pa, &pb, &sq) < self.k {
                        return false;
                    }
                }
            }
            true
        })
    }
}

/// Four times the squared distance between the segment from `a` to `b`
/// (doubled coordinates) and the square of cell (col, row), for a square
/// whose interior the segment does not cross: the least of each end to the
/// square and each corner to the segment, as docs/model.md defines the
/// clearance (0 where the segment touches a corner). Exact but for the one
/// division of a corner's distance to the segment's line.
fn distance_squared_x4((a, b): ((i64, i64), (i64, i64)), (col, row): (i64, i64)) -> f64 {
    let (x0, x1, y0, y1) = (2 * col, 2 * col + 2, 2 * row, 2 * row + 2);
    let to_square = |(px, py): (i64, i64)| {
        let dx = (x0 - px).max(0).max(px - x1);
        let dy = (y0 - py).max(0).max(py - y1);
        dx * dx + dy * dy
    };
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let mut best = to_square(a).min(to_square(b)) as f64;
    for (cx, cy) in [(x0, y0), (x1, y0), (x1, y1), (x0, y1)] {
        let (wx, wy) = (cx - a.0, cy - a.1);
        let t = wx * dx + wy * dy;
        let d = if len2 == 0 || t <= 0 {
            (wx * wx + wy * wy) as f64
        } else if t >= len2 {
            let (vx, vy) = (cx - b.0, cy - b.1);
            (vx * vx + vy * vy) as f64
        } else {
            let cross = wx * dy - wy * dx;
            (cross * cross) as f64 / len2 as f64
        };
        best = best.min(d);
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Cell;

    #[test]
    fn the_exact_distance_is_the_measured_one() {
        // Every segment between the centres of a 9 x 7 grid against every
        // square whose interior it does not cross.
        let (w, h) = (9usize, 7usize);
        let mut worst = 0.0f64;
        for a in 0..w * h {
            for b in 0..w * h {
                let ((ac, ar), (bc, br)) = ((a % w, a / w), (b % w, b / w));
                let mut walked = Vec::new();
                geometry::centre_segment_cells((ac, ar), (bc, br), |c, r| {
                    walked.push((c, r));
                    true
                });
                let pa = geometry::Point::new(ac as f64 + 0.5, ar as f64 + 0.5);
                let pb = geometry::Point::new(bc as f64 + 0.5, br as f64 + 0.5);
                let ends = (
                    (2 * ac as i64 + 1, 2 * ar as i64 + 1),
                    (2 * bc as i64 + 1, 2 * br as i64 + 1),
                );
                for q in 0..w * h {
                    let (qc, qr) = (q % w, q / w);
                    if walked.contains(&(qc, qr)) {
                        continue;
                    }
                    let measured =
                        geometry::segment_square_distance(&pa, &pb, &Square::cell(qc, qr));
                    let exact = (distance_squared_x4(ends, (qc as i64, qr as i64)) / 4.0).sqrt();
                    worst = worst.max((measured - exact).abs());
                }
            }
        }
        assert!(worst < 1e-12, "{worst}");
    }

    #[test]
    fn a_wall_blocks_and_its_margin_keeps_away() {
        let mut map = Map::new(7, 5).unwrap();
        map.set_obstacle(Cell::new(3, 2), true);
        let sight = Sight::new(&map);
        let at = |c: usize, r: usize| r * 7 + c;
        // Through the obstacle.
        assert!(!sight.allowed(at(0, 2), at(6, 2)));
        // Along the row below it: exactly 0.5 away, not closer than k.
        assert!(sight.allowed(at(0, 1), at(6, 1)));
        // Slanting past its corner: closer than 0.5.
        assert!(!sight.allowed(at(0, 1), at(6, 2)));
        assert!(!sight.allowed(0, 35));
        // Through its corner: touching, closer than any k > 0.
        assert!(!sight.allowed(at(2, 2), at(3, 1)));
        // With k = 0 touching is allowed, crossing is not.
        map.objective.k = 0.0;
        let sight = Sight::new(&map);
        assert!(sight.allowed(at(2, 2), at(3, 1)));
        assert!(!sight.allowed(at(0, 2), at(6, 2)));
        // A margin of 1 keeps the row below away too.
        map.objective.k = 1.0;
        let sight = Sight::new(&map);
        assert!(!sight.allowed(at(0, 1), at(6, 1)));
        assert!(sight.allowed(at(0, 0), at(6, 0)));
    }
}
