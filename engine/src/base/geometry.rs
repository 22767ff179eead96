//! Geometry of segments and grid cells, with the exact conventions of
//! docs/model.md, geometry: closed cells, an open interior 1e-9 away from every
//! edge, Liang-Barsky clipping, and clearance as the least Euclidean distance
//! between a segment and a closed square.

use nalgebra::{Point2, Vector2};

/// A point in world coordinates (origin bottom-left, x right, y up).
pub type Point = Point2<f64>;

/// How far from every edge a point must be to lie in a cell's open interior.
pub const INTERIOR_EPS: f64 = 1e-9;

/// The closed square of a cell: [col, col+1] x [row, row+1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Square {
    pub min: Point,
    pub max: Point,
}

impl Square {
    /// The closed square of cell (col, row).
    pub fn cell(col: usize, row: usize) -> Self {
        let (x, y) = (col as f64, row as f64);
        Square {
            min: Point::new(x, y),
            max: Point::new(x + 1.0, y + 1.0),
        }
    }

    /// True if `p` is in the open interior, farther than [`INTERIOR_EPS`] from
    /// every edge.
    pub fn interior_contains(&self, p: &Point) -> bool {
        p.x > self.min.x + INTERIOR_EPS
            && p.x < self.max.x - INTERIOR_EPS
            && p.y > self.min.y + INTERIOR_EPS
            && p.y < self.max.y - INTERIOR_EPS
    }

    /// Euclidean distance from `p` to the closed square (0 inside or on it).
    pub fn distance_to_point(&self, p: &Point) -> f64 {
        let dx = (self.min.x - p.x).max(0.0).max(p.x - self.max.x);
        let dy = (self.min.y - p.y).max(0.0).max(p.y - self.max.y);
        dx.hypot(dy)
    }

    /// The four corners, counter-clockwise from the bottom-left.
    pub fn corners(&self) -> [Point; 4] {
        [
            self.min,
            Point::new(self.max.x, self.min.y),
            self.max,
            Point::new(self.min.x, self.max.y),
        ]
    }
}

/// Liang-Barsky clipping of the segment a-b to the closed square: the
/// parameter interval [t0, t1] within [0, 1] that lies in the square, or None
/// if the segment misses it. A segment that only touches the square gives
/// t0 == t1.
pub fn clip(a: &Point, b: &Point, sq: &Square) -> Option<(f64, f64)> {
    let d: Vector2<f64> = b - a;
    let mut t0 = 0.0_f64;
    let mut t1 = 1.0_f64;
    // Each pair is (p, q) of the inequality p * t <= q.
    let checks = [
        (-d.x, a.x - sq.min.x),
        (d.x, sq.max.x - a.x),
        (-d.y, a.y - sq.min.y),
        (d.y, sq.max.y - a.y),
    ];
    for (p, q) in checks {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                if r > t1 {
                    return None;
                }
                if r > t0 {
                    t0 = r;
                }
            } else {
                if r < t0 {
                    return None;
                }
                if r < t1 {
                    t1 = r;
                }
            }
        }
    }
    Some((t0, t1))
}

/// How a segment meets a closed square.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Contact {
    /// They share no point.
    Apart,
    /// They share points, but not of the open interior: the segment runs
    /// along an edge or touches a corner.
    Touches,
    /// The segment meets the open interior; the length of the piece inside
    /// the closed square.
    Crosses(f64),
}

/// How the segment a-b meets the square `sq`.
pub fn contact(a: &Point, b: &Point, sq: &Square) -> Contact {
    let Some((t0, t1)) = clip(a, b, sq) else {
        return Contact::Apart;
    };
    let d = b - a;
    let mid = a + d * (0.5 * (t0 + t1));
    if sq.interior_contains(&mid) {
        Contact::Crosses((t1 - t0) * d.norm())
    } else {
        Contact::Touches
    }
}

/// The cell (column, row) of a `width` x `height` grid that holds the point
/// (x, y): floor of each coordinate, clamped onto the grid, NaN as 0. The
/// one rule for which cell holds a point (cell mode decodes to its centre).
#[inline]
pub fn cell_of(x: f64, y: f64, width: usize, height: usize) -> (usize, usize) {
    // `as usize` truncates (floor for v >= 0) and saturates negatives and
    // NaN to 0: floor().clamp(0, n - 1) without a libm call.
    ((x as usize).min(width - 1), (y as usize).min(height - 1))
}

/// Distance from point `p` to the segment a-b.
pub fn point_segment_distance(p: &Point, a: &Point, b: &Point) -> f64 {
    let d = b - a;
    let len2 = d.norm_squared();
    if len2 == 0.0 {
        return (p - a).norm();
    }
    let t = ((p - a).dot(&d) / len2).clamp(0.0, 1.0);
    (p - (a + d * t)).norm()
}

/// Least Euclidean distance between the segment a-b and the closed square:
/// 0 if they touch, otherwise the least of each segment end to the square and
/// each square corner to the segment (docs/model.md, geometry).
pub fn segment_square_distance(a: &Point, b: &Point, sq: &Square) -> f64 {
    if clip(a, b, sq).is_some() {
        return 0.0;
    }
    let mut best = sq.distance_to_point(a).min(sq.distance_to_point(b));
    for c in sq.corners() {
        best = best.min(point_segment_distance(&c, a, b));
    }
    best
}

/// The paper's heading term |theta| of eq. 5 for one segment:
/// |atan(dy / dx)|, pi/2 when dx = 0 and dy != 0, 0 for a zero-length
/// segment. Written as atan2(|dy|, |dx|), which is the same angle.
pub fn heading(a: &Point, b: &Point) -> f64 {
    let dx = (b.x - a.x).abs();
    let dy = (b.y - a.y).abs();
    if dx == 0.0 && dy == 0.0 {
        0.0
    } else {
        dy.atan2(dx)
    }
}

/// The absolute turning angle in [0, pi] between direction u and then v.
pub fn turn_angle(u: &Vector2<f64>, v: &Vector2<f64>) -> f64 {
    let cross = u.x * v.y - u.y * v.x;
    let dot = u.dot(v);
    cross.atan2(dot).abs()
}

/// The cells (col, row) whose closed squares may lie within `margin` of the
/// segment a-b, clamped to a `width` x `height` grid: every cell within
/// distance `margin` is visited, and a few more may be. Calls `visit` for each
/// until it returns false.
pub fn cells_near_segment(
    a: &Point,
    b: &Point,
    margin: f64,
    width: usize,
    height: usize,
    mut visit: impl FnMut(usize, usize) -> bool,
) {
    // A little slack so that cells touching the band exactly are included.
    let r = margin.max(0.0) + 1e-7;
    let ylo = a.y.min(b.y) - r;
    let yhi = a.y.max(b.y) + r;
    let row_lo = clamp_index(ylo.ceil() - 1.0, height);
    let row_hi = clamp_index(yhi.floor(), height);
    let (Some(row_lo), Some(row_hi)) = (row_lo, row_hi) else {
        return;
    };
    let dy = b.y - a.y;
    for row in row_lo..=row_hi {
        // The part of the segment whose y is within r of this row's band.
        let band_lo = row as f64 - r;
        let band_hi = row as f64 + 1.0 + r;
        let (t0, t1) = if dy == 0.0 {
            if a.y < band_lo || a.y > band_hi {
                continue;
            }
            (0.0, 1.0)
        } else {
            let ta = (band_lo - a.y) / dy;
            let tb = (band_hi - a.y) / dy;
            let (lo, hi) = if ta < tb { (ta, tb) } else { (tb, ta) };
            let (lo, hi) = (lo.max(0.0), hi.min(1.0));
            if lo > hi {
                continue;
            }
            (lo, hi)
        };
        let xa = a.x + (b.x - a.x) * t0;
        let xb = a.x + (b.x - a.x) * t1;
        let xlo = xa.min(xb) - r;
        let xhi = xa.max(xb) + r;
        let (Some(col_lo), Some(col_hi)) = (
            clamp_index(xlo.ceil() - 1.0, width),
            clamp_index(xhi.floor(), width),
        ) else {
            continue;
        };
        for col in col_lo..=col_hi {
            if !visit(col, row) {
                return;
            }
        }
    }
}

/// The cells (col, row) whose open interior the segment between the centres
/// of cells `a` and `b` meets, found by walking the grid in exact integer
/// arithmetic: for each column between the two, the rows that the segment's
/// piece in that column passes through. A segment through a grid corner
/// meets only the two cells it enters and leaves there, not the two it
/// touches; `a == b` gives the one cell. Every point of the segment lies in
/// the closed square of a visited cell. Calls `visit` for each cell, in no
/// particular order, until it returns false; returns false if it stopped.
pub fn centre_segment_cells(
    a: (usize, usize),
    b: (usize, usize),
    mut visit: impl FnMut(usize, usize) -> bool,
) -> bool {
    // The walk goes left to right; the set of cells does not depend on it.
    let (a, b) = if b.0 < a.0 { (b, a) } else { (a, b) };
    let (ac, ar) = (a.0 as i64, a.1 as i64);
    let (bc, br) = (b.0 as i64, b.1 as i64);
    let (dx, dy) = (bc - ac, br - ar);
    if dx == 0 {
        return (ar.min(br)..=ar.max(br)).all(|r| visit(ac as usize, r as usize));
    }
    if dy == 0 {
        return (ac..=bc).all(|c| visit(c as usize, ar as usize));
    }
    // Heights are measured in units of 1 / (4 dx) of a cell, in which the
    // segment rises 4 |dy| per column (2 |dy| in the half columns of its
    // two ends) and starts half-way up its row: every height on a column
    // line is an integer. The walk keeps the row and the height within it
    // at the start of each column's piece, and visits the rows that the
    // piece's open interval of heights meets (rows mirrored when dy < 0).
    let unit = 4 * dx;
    let (rise, step) = (4 * dy.abs(), dy.signum());
    let mut row = ar;
    let mut pos = 2 * dx;
    for c in ac..=bc {
        let mut top = pos + if c == ac || c == bc { rise / 2 } else { rise };
        if !visit(c as usize, row as usize) {
            return false;
        }
        while top > unit {
            row += step;
            top -= unit;
            if !visit(c as usize, row as usize) {
                return false;
            }
        }
        // A piece that ends on a row line starts the next column's piece
        // at the bottom of the row above it.
        if top == unit {
            row += step;
            pos = 0;
        } else {
            pos = top;
        }
    }
    true
}

/// Clamp a (possibly negative or huge) index to 0..n, or None if n == 0.
fn clamp_index(v: f64, n: usize) -> Option<usize> {
    if n == 0 || v.is_nan() {
        return None;
    }
    Some(v.clamp(0.0, (n - 1) as f64) as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_is_in_the_cell_below_and_left_of_it_clamped_onto_the_grid() {
        assert_eq!(cell_of(2.5, 0.5, 10, 10), (2, 0));
        assert_eq!(
            cell_of(3.0, 7.0, 10, 10),
            (3, 7),
            "an edge belongs to the cell above/right"
        );
        assert_eq!(
            cell_of(10.0, 10.0, 10, 10),
            (9, 9),
            "the far edge: the last cell"
        );
        assert_eq!(cell_of(-0.5, 1e300, 10, 4), (0, 3));
        assert_eq!(cell_of(f64::NAN, f64::INFINITY, 10, 4), (0, 3));
        assert_eq!(cell_of(-0.0, 9.999, 10, 10), (0, 9));
    }

    #[test]
    fn touching_and_apart_are_told_apart() {
        let sq = Square::cell(1, 1);
        assert_eq!(contact(&p(0.0, 0.0), &p(0.5, 0.5), &sq), Contact::Apart);
        assert_eq!(contact(&p(0.0, 0.0), &p(1.0, 1.0), &sq), Contact::Touches);
        assert_eq!(contact(&p(1.0, 0.0), &p(1.0, 3.0), &sq), Contact::Touches);
    }

    /// The crossing length, None when the segment does not cross.
    fn crossing(a: &Point, b: &Point, sq: &Square) -> Option<f64> {
        match contact(a, b, sq) {
            Contact::Crosses(len) => Some(len),
            Contact::Apart | Contact::Touches => None,
        }
    }

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    #[test]
    fn segment_along_an_edge_does_not_cross_but_touches() {
        let sq = Square::cell(1, 1);
        assert_eq!(crossing(&p(1.0, 0.0), &p(1.0, 3.0), &sq), None);
        assert_eq!(
            segment_square_distance(&p(1.0, 0.0), &p(1.0, 3.0), &sq),
            0.0
        );
        assert_eq!(crossing(&p(0.0, 2.0), &p(3.0, 2.0), &sq), None);
    }

    #[test]
    fn segment_through_a_shared_corner_of_diagonal_cells_does_not_cross() {
        // Obstacles (1,0) and (0,1) meet at (1,1); the diagonal passes there.
        for sq in [Square::cell(1, 0), Square::cell(0, 1)] {
            assert_eq!(crossing(&p(0.5, 0.5), &p(1.5, 1.5), &sq), None);
            assert_eq!(
                segment_square_distance(&p(0.5, 0.5), &p(1.5, 1.5), &sq),
                0.0
            );
        }
        // The same diagonal does cross the cell it enters.
        let len = crossing(&p(0.5, 0.5), &p(1.5, 1.5), &Square::cell(1, 1)).unwrap();
        assert!((len - 0.5 * 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn vertical_and_horizontal_segments_cross_and_measure() {
        let sq = Square::cell(2, 2);
        let len = crossing(&p(2.5, 0.5), &p(2.5, 5.5), &sq).unwrap();
        assert!((len - 1.0).abs() < 1e-12);
        let len = crossing(&p(0.5, 2.25), &p(9.5, 2.25), &sq).unwrap();
        assert!((len - 1.0).abs() < 1e-12);
        // Missing by a little: distance is the gap.
        let d = segment_square_distance(&p(0.5, 3.25), &p(9.5, 3.25), &sq);
        assert!((d - 0.25).abs() < 1e-12);
    }

    #[test]
    fn zero_length_segments() {
        let sq = Square::cell(0, 0);
        // Inside: crosses with zero length.
        assert_eq!(crossing(&p(0.5, 0.5), &p(0.5, 0.5), &sq), Some(0.0));
        // On an edge: not inside, distance 0.
        assert_eq!(crossing(&p(1.0, 0.5), &p(1.0, 0.5), &sq), None);
        assert_eq!(
            segment_square_distance(&p(1.0, 0.5), &p(1.0, 0.5), &sq),
            0.0
        );
        // Outside: distance to the square.
        let d = segment_square_distance(&p(2.0, 2.0), &p(2.0, 2.0), &sq);
        assert!((d - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(heading(&p(3.0, 3.0), &p(3.0, 3.0)), 0.0);
    }

    #[test]
    fn point_on_an_edge_or_near_it_is_not_inside() {
        let sq = Square::cell(3, 4);
        assert!(!sq.interior_contains(&p(3.0, 4.5)));
        assert!(!sq.interior_contains(&p(3.5, 5.0)));
        assert!(!sq.interior_contains(&p(3.0 + 1e-10, 4.5)));
        assert!(sq.interior_contains(&p(3.0 + 1e-8, 4.5)));
        assert!(sq.interior_contains(&p(3.5, 4.5)));
    }

    #[test]
    fn clearance_from_a_corner() {
        // Segment passing diagonally near the corner (2,2) of cell (2,2).
        let sq = Square::cell(2, 2);
        let d = segment_square_distance(&p(0.0, 3.0), &p(3.0, 0.0), &sq);
        // The line x + y = 3 is at distance 1/sqrt(2) from (2,2).
        assert!((d - 0.5f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn heading_follows_eq_5() {
        assert!((heading(&p(0.0, 0.0), &p(0.0, 2.0)) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(heading(&p(0.0, 0.0), &p(2.0, 0.0)), 0.0);
        assert!((heading(&p(1.0, 1.0), &p(0.0, 2.0)) - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
        assert!((heading(&p(0.0, 0.0), &p(2.0, 1.0)) - 0.5f64.atan()).abs() < 1e-15);
    }

    #[test]
    fn the_walk_between_centres_visits_exactly_the_cells_the_segment_crosses() {
        // Every pair of centres of a 9 x 7 grid, against clipping each cell.
        let (w, h) = (9, 7);
        let centre = |c: usize, r: usize| p(c as f64 + 0.5, r as f64 + 0.5);
        for a in 0..w * h {
            for b in 0..w * h {
                let (ca, cb) = ((a % w, a / w), (b % w, b / w));
                let mut walked = vec![0; w * h];
                assert!(centre_segment_cells(ca, cb, |c, r| {
                    walked[r * w + c] += 1;
                    true
                }));
                let (pa, pb) = (centre(ca.0, ca.1), centre(cb.0, cb.1));
                for (i, &visits) in walked.iter().enumerate() {
                    let crosses = matches!(
                        contact(&pa, &pb, &Square::cell(i % w, i / w)),
                        Contact::Crosses(_)
                    );
                    assert_eq!(
                        visits,
                        usize::from(crosses),
                        "{ca:?}-{cb:?} at ({}, {})",
                        i % w,
                        i / w
                    );
                }
            }
        }
        // A walk stops when asked to.
        let mut seen = 0;
        assert!(!centre_segment_cells((0, 0), (8, 6), |_, _| {
            seen += 1;
            seen < 3
        }));
        assert_eq!(seen, 3);
    }

    #[test]
    fn near_cells_include_every_cell_within_margin() {
        let (w, h) = (10, 10);
        let segs = [
            (p(0.5, 0.5), p(9.5, 9.5)),
            (p(0.5, 9.5), p(9.5, 0.5)),
            (p(3.5, 0.5), p(3.5, 8.5)),
            (p(0.5, 4.5), p(8.5, 4.5)),
            (p(2.5, 2.5), p(2.5, 2.5)),
            (p(1.0, 1.0), p(7.3, 2.2)),
        ];
        for (a, b) in segs {
            for margin in [0.0, 0.5, 1.3] {
                let mut seen = vec![false; w * h];
                cells_near_segment(&a, &b, margin, w, h, |c, r| {
                    seen[r * w + c] = true;
                    true
                });
                for row in 0..h {
                    for col in 0..w {
                        let d = segment_square_distance(&a, &b, &Square::cell(col, row));
                        if d <= margin {
                            assert!(
                                seen[row * w + col],
                                "{a:?}-{b:?} m={margin}: missed ({col},{row}) at {d}"
                            );
                        }
                    }
                }
            }
        }
    }
}
