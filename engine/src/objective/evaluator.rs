//! The evaluator of one map: decision vectors decoded into paths and
//! scored by the paper's objective (eq. 1-5), from the map's shared segment
//! geometry; in cell mode from the table of segments between cell centres,
//! with no allocation per evaluation.

use std::sync::{Arc, Mutex, PoisonError};

use rustc_hash::FxHashMap;

use super::segments::{PairFlags, SegmentInfo, Segments};
use super::{Breakdown, Totals, decode_waypoint, fill_path, turn_smoothness_of};
use crate::geometry::{self, Point, Square};
use crate::map::{Map, Mode, Smoothness, Weights};
use crate::solver::{Cost, Problem, Ranking, WaypointMoves};

/// The most segments an evaluator keeps on a map without a table: about
/// 40 MB.
const SEEN_MAX: usize = 1 << 20;

/// The segments an evaluator has seen, behind a lock (see
/// [`Evaluator`]'s `seen`); a clone copies them.
#[derive(Debug, Default)]
pub(super) struct Seen(Mutex<FxHashMap<u64, SegmentInfo>>);

impl Clone for Seen {
    fn clone(&self) -> Self {
        Seen(Mutex::new(
            self.0
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .clone(),
        ))
    }
}

/// Evaluates paths on one map. Owns what it needs (the segment geometry
/// shared), so it can move to another thread, and reuses its buffers so that [`Evaluator::cost`]
/// does not allocate.
#[derive(Clone, Debug)]
pub struct Evaluator {
    pub(super) width: usize,
    pub(super) height: usize,
    pub(super) weights: Weights,
    pub(super) mode: Mode,
    pub(super) ranking: Ranking,
    pub(super) waypoints: usize,
    /// P_1: the start cell's centre, or any point a drive replans from.
    pub(super) start: Point,
    /// Segment info from an off-centre `start` to every cell centre,
    /// computed when the start is set (empty when the start is a cell
    /// centre, whose segments are in the shared table, or without a table).
    pub(super) from_start: Vec<SegmentInfo>,
    /// The start is the centre of its cell.
    pub(super) start_centred: bool,
    pub(super) target: Point,
    pub(super) lower: Vec<f64>,
    pub(super) upper: Vec<f64>,
    pub(super) points: Vec<Point>,
    /// The map's segment geometry between cell centres, shared with every
    /// evaluator on the same geometry.
    pub(super) segments: Arc<Segments>,
    /// Cell mode: costs are summed from cell indices, each segment looked
    /// up in the table (or in `seen` on maps without one).
    pub(super) cached: bool,
    /// On maps without a segment table: the segments between cell centres
    /// this evaluator has computed, by pair (at most [`SEEN_MAX`]; then it
    /// starts again), since a search looks at the same segments again and
    /// again. A lock keeps the evaluator shareable between threads; one
    /// thread uses it at a time.
    pub(super) seen: Seen,
    /// The current point of [`WaypointMoves`].
    pub(super) moves: MoveState,
}

/// The point that single-waypoint moves start from: its waypoint cells, the
/// info of its m + 1 segments, and the move last probed.
#[derive(Clone, Debug, Default)]
pub(super) struct MoveState {
    /// Cell indices of start and target.
    pub(super) ends: (usize, usize),
    pub(super) cells: Vec<usize>,
    pub(super) segments: Vec<SegmentInfo>,
    /// (waypoint, its new cell, the segments into and out of it).
    pub(super) probed: Option<(usize, usize, SegmentInfo, SegmentInfo)>,
}

impl Evaluator {
    /// An evaluator for `map` with its own weights, mode and waypoint count,
    /// and a segment geometry of its own.
    pub fn new(map: &Map) -> Self {
        Evaluator::with_segments(map, Segments::of(map))
    }

    /// An evaluator for `map` that shares `segments`, the geometry of its
    /// map (a geometry that does not fit `map` is replaced by its own).
    pub fn with_segments(map: &Map, segments: Arc<Segments>) -> Self {
        let segments = if segments.fits(map) {
            segments
        } else {
            Segments::of(map)
        };
        let (w, h) = (map.width(), map.height());
        let m = map.planner.waypoints;
        let mut lower = Vec::with_capacity(2 * m);
        let mut upper = Vec::with_capacity(2 * m);
        for _ in 0..m {
            lower.extend([0.0, 0.0]);
            upper.extend([w as f64, h as f64]);
        }
        Evaluator {
            width: w,
            height: h,
            weights: map.objective,
            mode: map.planner.mode,
            ranking: map.planner.ranking,
            waypoints: m,
            start: map.center(map.start),
            from_start: Vec::new(),
            start_centred: true,
            target: map.center(map.target),
            lower,
            upper,
            points: Vec::with_capacity(m + 2),
            cached: map.planner.mode == Mode::Cell,
            segments,
            moves: MoveState::default(),
            seen: Seen::default(),
        }
    }

    /// True if this evaluator is what `Evaluator::new(map)` would make:
    /// the same geometry, start, target, weights, mode, ranking and
    /// waypoint count (its buffers aside).
    pub fn made_for(&self, map: &Map) -> bool {
        self.start == map.center(map.start) && self.made_for_any_start(map)
    }

    /// True if this evaluator is what `Evaluator::new(map)` would make, but
    /// for its start point (which a drive sets with [`Evaluator::set_start`]).
    pub fn made_for_any_start(&self, map: &Map) -> bool {
        self.waypoints == map.planner.waypoints
            && self.mode == map.planner.mode
            && self.ranking == map.planner.ranking
            && self.weights == map.objective
            && self.target == map.center(map.target)
            && self.segments.fits(map)
    }

    /// P_1 of every path this evaluator scores.
    pub fn start(&self) -> Point {
        self.start
    }

    /// Plan from `p` (any point of the map, not necessarily a cell centre):
    /// the paths start there. The segments from `p` to every cell centre
    /// are computed here, once; the cell-to-cell table is kept.
    pub fn set_start(&mut self, p: Point) {
        if p == self.start {
            return;
        }
        self.start = p;
        self.start_centred = self.is_centre(&p);
        self.moves = MoveState::default();
        self.from_start.clear();
        if self.cached && self.segments.has_table() && !self.is_centre(&p) {
            let cells = self.width * self.height;
            let infos: Vec<SegmentInfo> = (0..cells)
                .map(|i| self.segment_info(&p, &self.index_center(i)))
                .collect();
            self.from_start = infos;
        }
    }

    /// True if `p` is the centre of the cell that holds it.
    pub(super) fn is_centre(&self, p: &Point) -> bool {
        self.index_center(self.index_of(p)) == *p
    }

    /// The first segment of a cell-mode path: from the start to the centre
    /// of cell `b`.
    #[inline]
    pub fn start_segment(&self, b: usize) -> SegmentInfo {
        match self.from_start.get(b) {
            Some(info) => *info,
            None if self.start_centred => self.cell_segment(self.index_of(&self.start), b),
            // An off-centre start on a map without a table: computed.
            None => self.segment_info(&self.start, &self.index_center(b)),
        }
    }

    /// [`Evaluator::start_segment`] that stores nothing in the segment
    /// table ([`Evaluator::cell_segment_once`]).
    pub fn start_segment_once(&self, b: usize) -> SegmentInfo {
        match self.from_start.get(b) {
            Some(info) => *info,
            None if self.start_centred => self.cell_segment_once(self.index_of(&self.start), b),
            None => self.segment_info(&self.start, &self.index_center(b)),
        }
    }

    /// The segment geometry this evaluator uses (to share with others on
    /// the same map).
    pub fn segments(&self) -> &Arc<Segments> {
        &self.segments
    }

    pub fn waypoints(&self) -> usize {
        self.waypoints
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    pub fn weights(&self) -> &Weights {
        &self.weights
    }

    /// Lower bounds of the decision vector (0 for every coordinate).
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper bounds: width for x, height for y.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// Decode one coordinate pair into a waypoint (docs/model.md, paths and the decision vector).
    pub fn decode(&self, x: f64, y: f64) -> Point {
        decode_waypoint(self.mode, self.width, self.height, x, y)
    }

    /// The cell index (row * width + col) of a cell-mode point.
    pub(super) fn index_of(&self, p: &Point) -> usize {
        self.cell_index(p.x, p.y)
    }

    /// Fill the point buffer with start, decoded waypoints, target.
    fn decode_into_buffer(&mut self, z: &[f64]) {
        let mut pts = std::mem::take(&mut self.points);
        self.path_into(z, &mut pts);
        self.points = pts;
    }

    /// The path of a decision vector: start, m decoded waypoints, target.
    pub fn path(&self, z: &[f64]) -> Vec<Point> {
        let mut pts = Vec::with_capacity(self.waypoints + 2);
        self.path_into(z, &mut pts);
        pts
    }

    fn path_into(&self, z: &[f64], pts: &mut Vec<Point>) {
        let waypoints = z
            .chunks_exact(2)
            .take(self.waypoints)
            .map(|xy| self.decode(xy[0], xy[1]));
        fill_path(pts, self.start, self.target, waypoints);
    }

    /// True if `p` lies in the open interior of an obstacle cell.
    pub fn inside_obstacle(&self, p: &Point) -> bool {
        let (w, h) = (self.width as f64, self.height as f64);
        if !(p.x > 0.0 && p.x < w && p.y > 0.0 && p.y < h) {
            return false;
        }
        let (col, row) = geometry::cell_of(p.x, p.y, self.width, self.height);
        self.segments.blocked(row * self.width + col) && Square::cell(col, row).interior_contains(p)
    }

    /// Length, heading, safety and crossing of one segment, from the obstacle
    /// cells near it: between two cell centres by walking the grid
    /// ([`Evaluator::centre_segment_info`]), otherwise by scanning the band
    /// of width k around it. Both give the same values to the bit.
    pub fn segment_info(&self, a: &Point, b: &Point) -> SegmentInfo {
        if self.is_centre(a)
            && self.is_centre(b)
            && let Some(info) = self
                .segments
                .centre_info(self.index_of(a), self.index_of(b))
        {
            return info;
        }
        self.segments.scanned_info(a, b)
    }

    /// The cost of a decision vector: the section 5 objective and the
    /// violation used for guided ranking. Does not allocate.
    pub fn cost(&mut self, z: &[f64]) -> Cost {
        if self.cached {
            return self.cost_cached(z);
        }
        self.decode_into_buffer(z);
        let pts = std::mem::take(&mut self.points);
        let totals = self.totals(&pts);
        self.points = pts;
        self.cost_of(&totals)
    }

    /// True when [`WaypointMoves`] is available: cell mode, where a move
    /// changes two segment terms (and, with the turn smoothness, the
    /// turning angles at the moved waypoint and its two neighbours),
    /// looked up in the table on maps that have one and computed from the
    /// cells they cross on larger maps.
    pub(super) fn moves_available(&self) -> bool {
        self.mode == Mode::Cell
    }

    /// The smoothness of finished segment sums: the heading sum, or the
    /// turning angles of the path through `points` (start, waypoints,
    /// target), taken in path order as [`turn_smoothness`] takes them.
    pub(super) fn smoothness_of(&self, t: &Totals, points: impl Iterator<Item = Point>) -> f64 {
        match self.weights.smoothness {
            Smoothness::Heading => t.heading,
            Smoothness::Turn => turn_smoothness_of(points),
        }
    }

    /// The cell index (row * width + col) that holds (x, y).
    #[inline]
    pub(super) fn cell_index(&self, x: f64, y: f64) -> usize {
        let (col, row) = geometry::cell_of(x, y, self.width, self.height);
        row * self.width + col
    }

    /// Cell mode with the pair cache: the same sums
    /// as [`Evaluator::totals`], in the same order, from cell indices alone.
    fn cost_cached(&mut self, z: &[f64]) -> Cost {
        let mut t = Totals::default();
        let mut prev = None;
        let target = self.index_of(&self.target);
        for pair in z.chunks_exact(2).take(self.waypoints) {
            let idx = self.cell_index(pair[0], pair[1]);
            if self.segments.blocked(idx) {
                // A cell centre is always in its cell's open interior.
                t.inside_points += 1;
            }
            t.add(&match prev {
                None => self.start_segment(idx),
                Some(p) => self.cell_segment(p, idx),
            });
            prev = Some(idx);
        }
        let prev = prev.unwrap_or_else(|| self.index_of(&self.start));
        t.add(&self.cell_segment(prev, target));
        // The heading smoothness is already in `t`; the iterator of cells is
        // read only for the turn smoothness.
        let cells = z
            .chunks_exact(2)
            .take(self.waypoints)
            .map(|pair| self.cell_index(pair[0], pair[1]));
        let smoothness = self.smoothness_of(&t, self.path_through(cells));
        t.finish(smoothness);
        self.cost_of(&t)
    }

    /// The full breakdown of a decision vector.
    pub fn breakdown(&mut self, z: &[f64]) -> Breakdown {
        let pts = self.path(z);
        self.breakdown_of_points(pts)
    }

    /// The full breakdown of a path given by all its points, start and target
    /// included (they are taken as given, not decoded).
    pub fn breakdown_of_points(&mut self, pts: Vec<Point>) -> Breakdown {
        let totals = self.totals(&pts);
        let objective = self.combine(&totals);
        let clearance = pts
            .windows(2)
            .map(|seg| self.segments.clearance(&seg[0], &seg[1]))
            .fold(f64::INFINITY, f64::min);
        let cells = (self.mode == Mode::Cell)
            .then(|| pts.iter().map(|p| self.index_of(p) + 1).collect::<Vec<_>>());
        Breakdown {
            objective,
            length: totals.length,
            smoothness: totals.smoothness,
            safety: totals.safety(&self.weights),
            clearance,
            feasible: totals.feasible(),
            points: pts,
            cells,
        }
    }

    fn totals(&mut self, pts: &[Point]) -> Totals {
        let mut t = Totals::default();
        for p in &pts[1..pts.len() - 1] {
            if self.inside_obstacle(p) {
                t.inside_points += 1;
            }
        }
        let cached = self.cached;
        for seg in pts.windows(2) {
            // A point off the cell centres (a drive's robot) has no entry in
            // the table: its segments are computed. A breakdown is a one-off:
            // it reads the table but does not fill it.
            let info = if cached && self.is_centre(&seg[0]) && self.is_centre(&seg[1]) {
                let (a, b) = (self.index_of(&seg[0]), self.index_of(&seg[1]));
                self.cell_segment_once(a, b)
            } else {
                self.segment_info(&seg[0], &seg[1])
            };
            t.add(&info);
        }
        let smoothness = self.smoothness_of(&t, pts.iter().copied());
        t.finish(smoothness);
        t
    }

    /// The cost of finished totals: the section 5 objective and the
    /// violation that guided ranking uses.
    pub(super) fn cost_of(&self, t: &Totals) -> Cost {
        Cost {
            objective: self.combine(t),
            violation: t.violation,
        }
    }

    fn combine(&self, t: &Totals) -> f64 {
        let w = &self.weights;
        let mut f = w.alpha * t.length + w.beta * t.smoothness + t.safety(w);
        if !t.feasible() {
            f += w.penalty;
        }
        f
    }

    /// Start, the centres of `cells`, target.
    pub(super) fn path_through(
        &self,
        cells: impl Iterator<Item = usize>,
    ) -> impl Iterator<Item = Point> {
        std::iter::once(self.start)
            .chain(cells.map(|c| self.index_center(c)))
            .chain(std::iter::once(self.target))
    }

    /// [`Evaluator::segment_info`] by scanning the band of width k around
    /// the segment ([`Segments::scanned_info`]): works for any two points.
    pub fn scanned_segment_info(&self, a: &Point, b: &Point) -> SegmentInfo {
        self.segments.scanned_info(a, b)
    }

    /// What the exact search needs of the segments between the centres of
    /// cells `a` and `b`, both ways ([`Segments::pair_flags`]).
    pub fn centre_pair_flags(&self, a: usize, b: usize) -> PairFlags {
        self.segments.pair_flags(a, b)
    }

    /// Fill the segment table for every pair of free cells
    /// ([`Segments::prepare`]).
    pub fn prepare_cell_pairs(&mut self) {
        self.segments.prepare();
    }

    /// Segment info between the centres of cells with indices `a` and `b`
    /// (row * width + col), kept in the table on small maps.
    #[inline]
    pub fn cell_segment(&self, a: usize, b: usize) -> SegmentInfo {
        if self.segments.has_table() {
            return self.segments.cell_segment(a, b);
        }
        // Maps without a table keep the segments this evaluator has seen.
        let key = (a * self.width * self.height + b) as u64;
        let mut seen = self.seen.0.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(info) = seen.get(&key) {
            return *info;
        }
        let info = self.segments.cell_segment(a, b);
        if seen.len() >= SEEN_MAX {
            seen.clear();
        }
        seen.insert(key, info);
        info
    }

    /// [`Evaluator::cell_segment`] that stores nothing in the segment
    /// table: for a caller that needs the segment once.
    pub fn cell_segment_once(&self, a: usize, b: usize) -> SegmentInfo {
        self.segments.cell_segment_once(a, b)
    }

    /// The centre of the cell with index `i`.
    pub(super) fn index_center(&self, i: usize) -> Point {
        self.segments.index_center(i)
    }
}

/// A [`crate::solver::Problem`] over a map: the 2m waypoint coordinates.
impl Problem for Evaluator {
    fn lower(&self) -> &[f64] {
        Evaluator::lower(self)
    }
    fn upper(&self) -> &[f64] {
        Evaluator::upper(self)
    }
    fn cost(&mut self, z: &[f64]) -> Cost {
        Evaluator::cost(self, z)
    }
    fn cell_constant(&self) -> bool {
        self.mode == Mode::Cell
    }
    fn ranking(&self) -> Ranking {
        self.ranking
    }
    fn waypoint_moves(&mut self) -> Option<&mut dyn WaypointMoves> {
        if self.moves_available() {
            Some(self)
        } else {
            None
        }
    }
}
