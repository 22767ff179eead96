//! The paper's objective (section II.B, eq. 1-5) as docs/model.md states
//! it: decoding of decision vectors, the path's length, smoothness and
//! safety, the penalty for infeasible paths, and the breakdown that every
//! report prints. Its rooms: the shared segment geometry of a map
//! (`segments`), the evaluator that scores paths (`evaluator`), and the
//! moves of one waypoint and the window move of the local descents
//! (`moves`).

use serde::{Serialize, Serializer};

use crate::geometry::{self, Point};
use crate::map::{Map, Mode, Weights};

mod evaluator;
mod field;
mod moves;
mod segments;

pub use evaluator::Evaluator;
pub use segments::{
    CACHE_MAX_CELLS, GeometryKey, PREPARE_MAX_CELLS, PairFlags, SegmentInfo, Segments,
};

/// A path and every term of its objective (docs/model.md, objective).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Breakdown {
    pub objective: f64,
    pub length: f64,
    pub smoothness: f64,
    pub safety: f64,
    /// Least distance from any segment to any obstacle cell; infinite with no
    /// obstacles (printed as null in JSON).
    #[serde(serialize_with = "finite_or_null")]
    pub clearance: f64,
    pub feasible: bool,
    /// Every point from start to target.
    #[serde(serialize_with = "points_as_pairs")]
    pub points: Vec<Point>,
    /// Their cell numbers, in cell mode.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cells: Option<Vec<usize>>,
}

/// A float as JSON, null when not finite (an infinite clearance).
pub(crate) fn finite_or_null<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    if v.is_finite() {
        s.serialize_f64(*v)
    } else {
        s.serialize_none()
    }
}

/// Points as JSON `[x, y]` pairs.
pub(crate) fn points_as_pairs<S: Serializer>(pts: &[Point], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(pts.iter().map(|p| [p.x, p.y]))
}

/// The "turn" smoothness: sum of absolute turning angles between consecutive
/// non-zero-length segments.
pub fn turn_smoothness(pts: &[Point]) -> f64 {
    turn_smoothness_of(pts.iter().copied())
}

/// [`turn_smoothness`] of the path through `points`, in their order (every
/// evaluation of the turn smoothness sums here, so all agree to the bit).
fn turn_smoothness_of(points: impl Iterator<Item = Point>) -> f64 {
    let mut total = 0.0;
    let mut prev: Option<nalgebra::Vector2<f64>> = None;
    let mut last: Option<Point> = None;
    for p in points {
        if let Some(a) = last {
            let d = p - a;
            if !(d.x == 0.0 && d.y == 0.0) {
                if let Some(u) = prev {
                    total += geometry::turn_angle(&u, &d);
                }
                prev = Some(d);
            }
        }
        last = Some(p);
    }
    total
}

#[derive(Default)]
struct Totals {
    length: f64,
    heading: f64,
    smoothness: f64,
    close: bool,
    crosses: bool,
    inside_points: usize,
    inside_length: f64,
    violation: f64,
}

impl Totals {
    /// Adds one segment's terms (in path order, so that every way of
    /// evaluating a path sums in the same order).
    #[inline]
    fn add(&mut self, info: &SegmentInfo) {
        self.length += info.length;
        self.heading += info.heading;
        self.close |= info.close;
        self.crosses |= info.crosses;
        self.inside_length += info.inside_length;
    }

    /// Sets the smoothness and the violation once every segment is in. An
    /// infeasible path always has a positive violation.
    fn finish(&mut self, smoothness: f64) {
        self.smoothness = smoothness;
        self.violation = self.inside_length + self.inside_points as f64;
        if !self.feasible() && self.violation == 0.0 {
            self.violation = f64::MIN_POSITIVE;
        }
    }

    fn feasible(&self) -> bool {
        !self.crosses && self.inside_points == 0
    }

    fn safety(&self, w: &Weights) -> f64 {
        if self.close { w.gamma * w.c } else { 0.0 }
    }
}

/// Decode one coordinate pair into a waypoint on a `width` x `height` map
/// (docs/model.md, paths and the decision vector): clamped in continuous mode, the centre of the cell
/// in cell mode. NaN decodes to 0 so that a broken candidate is still a path.
pub fn decode_waypoint(mode: Mode, width: usize, height: usize, x: f64, y: f64) -> Point {
    match mode {
        Mode::Continuous => {
            let (x, y) = (
                if x.is_nan() { 0.0 } else { x },
                if y.is_nan() { 0.0 } else { y },
            );
            Point::new(x.clamp(0.0, width as f64), y.clamp(0.0, height as f64))
        }
        Mode::Cell => {
            let (col, row) = geometry::cell_of(x, y, width, height);
            Point::new(col as f64 + 0.5, row as f64 + 0.5)
        }
    }
}

/// The path of a decision vector on `map`, decoded by the map's mode: start,
/// the waypoints, target (for drawing; no evaluator needed).
pub fn decode_path(map: &Map, z: &[f64]) -> Vec<Point> {
    let (mode, w, h) = (map.planner.mode, map.width(), map.height());
    let mut pts = Vec::with_capacity(z.len() / 2 + 2);
    fill_path(
        &mut pts,
        map.center(map.start),
        map.center(map.target),
        z.chunks_exact(2)
            .map(|xy| decode_waypoint(mode, w, h, xy[0], xy[1])),
    );
    pts
}

/// `pts` := start, the waypoints, target: the one way a path is put
/// together (evaluators and drawing).
fn fill_path(
    pts: &mut Vec<Point>,
    start: Point,
    target: Point,
    waypoints: impl Iterator<Item = Point>,
) {
    pts.clear();
    pts.push(start);
    pts.extend(waypoints);
    pts.push(target);
}
