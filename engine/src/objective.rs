//! The paper's objective (section II.B, eq. 1-5) as docs/model.md states
//! it: decoding of decision vectors, the path's length, smoothness
//! and safety, the penalty for infeasible paths, and the breakdown that every
//! report prints.

use std::sync::atomic::{AtomicU64, Ordering as AtomicOrdering};
use std::sync::{Arc, OnceLock};

use serde::{Serialize, Serializer};

use crate::geometry::{self, Contact, Point, Square};
use crate::map::{Map, Mode, Smoothness, Weights};
use crate::solver::{Cost, Problem, Ranking, WaypointMoves};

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

/// What one segment contributes, before weighting.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SegmentInfo {
    pub length: f64,
    /// |theta| of eq. 5.
    pub heading: f64,
    /// Some obstacle cell is closer than k (eq. 2).
    pub close: bool,
    /// The segment meets the open interior of an obstacle cell.
    pub crosses: bool,
    /// Length of the segment inside the obstacle cells it crosses.
    pub inside_length: f64,
}

/// Of the two segments between two cell centres, a to b and b to a: whether
/// they cross an obstacle (both do or neither), and whether each comes
/// closer than k (see [`Evaluator::centre_pair_flags`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PairFlags {
    pub crosses: bool,
    pub close_ab: bool,
    pub close_ba: bool,
}

/// Evaluates paths on one map. Owns a copy of what it needs, so it can move
/// to another thread, and reuses its buffers so that [`Evaluator::cost`]
/// does not allocate.
#[derive(Clone, Debug)]
pub struct Evaluator {
    width: usize,
    height: usize,
    obstacle: Vec<bool>,
    any_obstacle: bool,
    weights: Weights,
    mode: Mode,
    ranking: Ranking,
    waypoints: usize,
    /// P_1: the start cell's centre, or any point a drive replans from.
    start: Point,
    /// Segment info from an off-centre `start` to every cell centre,
    /// computed when the start is set (empty when the start is a cell
    /// centre, whose segments are in the shared table, or without a table).
    from_start: Vec<SegmentInfo>,
    target: Point,
    lower: Vec<f64>,
    upper: Vec<f64>,
    points: Vec<Point>,
    /// The map's segment geometry between cell centres, shared with every
    /// evaluator on the same geometry.
    segments: Arc<Segments>,
    /// Cell mode with a segment table: segments are looked up in it.
    cached: bool,
    /// The current point of [`WaypointMoves`].
    moves: MoveState,
}

/// The point that single-waypoint moves start from: its waypoint cells, the
/// info of its m + 1 segments, and the move last probed.
#[derive(Clone, Debug, Default)]
struct MoveState {
    /// Cell indices of start and target.
    ends: (usize, usize),
    cells: Vec<usize>,
    segments: Vec<SegmentInfo>,
    /// (waypoint, its new cell, the segments into and out of it).
    probed: Option<(usize, usize, SegmentInfo, SegmentInfo)>,
}

/// What the segment geometry between cell centres depends on: the grid,
/// its obstacles and the safety margin k. Two maps share their geometry
/// exactly when their keys agree.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GeometryKey {
    width: usize,
    height: usize,
    k: u64,
    obstacle: Vec<bool>,
}

impl GeometryKey {
    pub fn of(map: &Map) -> GeometryKey {
        GeometryKey {
            width: map.width(),
            height: map.height(),
            k: map.objective.k.to_bits(),
            obstacle: (0..map.cells())
                .map(|i| map.is_obstacle(map.cell_at(i)))
                .collect(),
        }
    }

    /// The same as `GeometryKey::of(map) == *self`, without building a key.
    fn matches(&self, map: &Map) -> bool {
        self.width == map.width()
            && self.height == map.height()
            && self.k == map.objective.k.to_bits()
            && (0..self.obstacle.len()).all(|i| self.obstacle[i] == map.is_obstacle(map.cell_at(i)))
    }
}

/// A map's segment geometry between cell centres (length, heading, whether
/// the segment crosses an obstacle or comes closer than k): computed once
/// per map version and shared (an `Arc`) by every evaluator that plans on
/// it, from any thread. Entries are filled on first use; an entry is four
/// words (length, heading, inside length, flags) so that a lookup touches
/// one cache line.
#[derive(Debug)]
pub struct Segments {
    key: GeometryKey,
    /// Index a * cells + b; allocated when the first entry is stored.
    entries: OnceLock<Box<[[AtomicU64; 4]]>>,
    /// Set once every pair of free cells is filled.
    prepared: OnceLock<()>,
    /// Which cells have an obstacle within k, for the segments between
    /// cell centres; built on first use, None when k is too large for it.
    near: OnceLock<Option<Near>>,
}

/// For the segments between cell centres: which obstacle cells can be
/// closer than k to a segment through a cell. A point of cell C is at least
/// `gap(C, Q)` from the square Q, the distance between the two squares
/// (sqrt(max(|dcol| - 1, 0)^2 + max(|drow| - 1, 0)^2)), so only the
/// obstacles at the offsets whose gap is at most k (with a little slack)
/// need a clearance test.
#[derive(Debug)]
struct Near {
    /// The offsets (dcol, drow) whose gap is at most k + [`NEAR_SLACK`].
    offsets: Vec<(isize, isize)>,
    /// Per cell: some obstacle cell lies at one of the offsets.
    near: Vec<bool>,
}

/// How much farther than k an obstacle cell may be and still be tested:
/// far more than any rounding of the distances tested, so that no obstacle
/// whose computed clearance is below k is skipped.
const NEAR_SLACK: f64 = 1e-7;

/// The largest offset [`Near`] takes (k below about 15 cells); with a
/// larger k the segments are measured by scanning the band of width k.
const NEAR_MAX_REACH: isize = 16;

impl Near {
    fn of(key: &GeometryKey) -> Option<Near> {
        let k = f64::from_bits(key.k);
        if k.is_nan() || k <= 0.0 {
            return None;
        }
        let reach = (k + NEAR_SLACK).floor() + 1.0;
        if reach > NEAR_MAX_REACH as f64 {
            return None;
        }
        let reach = reach as isize;
        let limit = (k + NEAR_SLACK) * (k + NEAR_SLACK);
        let mut offsets = Vec::new();
        for dr in -reach..=reach {
            for dc in -reach..=reach {
                let gx = (dc.abs() - 1).max(0) as f64;
                let gy = (dr.abs() - 1).max(0) as f64;
                if gx * gx + gy * gy <= limit {
                    offsets.push((dc, dr));
                }
            }
        }
        let (w, h) = (key.width as isize, key.height as isize);
        let near = (0..key.width * key.height)
            .map(|i| {
                let (c, r) = ((i % key.width) as isize, (i / key.width) as isize);
                offsets.iter().any(|&(dc, dr)| {
                    let (qc, qr) = (c + dc, r + dr);
                    (0..w).contains(&qc)
                        && (0..h).contains(&qr)
                        && key.obstacle[(qr * w + qc) as usize]
                })
            })
            .collect();
        Some(Near { offsets, near })
    }
}

/// Flags in the fourth word of an entry: bit 0 filled, bit 1 close, bit 2
/// crosses (all zero: not filled yet).
const FILLED: u64 = 1;

impl Segments {
    /// The segment geometry of `map`: a table of every pair of cells on maps
    /// of at most [`CACHE_MAX_CELLS`] cells.
    pub fn of(map: &Map) -> Arc<Segments> {
        Arc::new(Segments {
            key: GeometryKey::of(map),
            entries: OnceLock::new(),
            prepared: OnceLock::new(),
            near: OnceLock::new(),
        })
    }

    /// True if this is the geometry of `map`: the one test of whether a
    /// geometry can be reused.
    pub fn fits(&self, map: &Map) -> bool {
        self.key.matches(map)
    }

    fn near(&self) -> Option<&Near> {
        self.near.get_or_init(|| Near::of(&self.key)).as_ref()
    }

    /// Maps of at most [`CACHE_MAX_CELLS`] cells have a table, in either
    /// mode: a continuous-mode run searches the cell centres first
    /// (`cells_first`), and only cell-mode evaluators read the table.
    fn has_table(&self) -> bool {
        self.key.width * self.key.height <= CACHE_MAX_CELLS
    }

    #[inline]
    fn get(&self, i: usize) -> Option<SegmentInfo> {
        let e = self.entries.get()?.get(i)?;
        let f = e[3].load(AtomicOrdering::Acquire);
        (f & FILLED != 0).then(|| SegmentInfo {
            length: f64::from_bits(e[0].load(AtomicOrdering::Relaxed)),
            heading: f64::from_bits(e[1].load(AtomicOrdering::Relaxed)),
            close: f & 2 != 0,
            crosses: f & 4 != 0,
            inside_length: f64::from_bits(e[2].load(AtomicOrdering::Relaxed)),
        })
    }

    /// Store an entry. Two threads may store the same entry at once: both
    /// store the same values, and the flags go last, so a reader sees a
    /// whole entry or none.
    fn set(&self, i: usize, info: &SegmentInfo) {
        if !self.has_table() {
            return;
        }
        let entries = self.entries.get_or_init(|| {
            let cells = self.key.width * self.key.height;
            std::iter::repeat_with(Default::default)
                .take(cells * cells)
                .collect()
        });
        let Some(e) = entries.get(i) else {
            return;
        };
        let f = FILLED | (u64::from(info.close) << 1) | (u64::from(info.crosses) << 2);
        e[0].store(info.length.to_bits(), AtomicOrdering::Relaxed);
        e[1].store(info.heading.to_bits(), AtomicOrdering::Relaxed);
        e[2].store(info.inside_length.to_bits(), AtomicOrdering::Relaxed);
        e[3].store(f, AtomicOrdering::Release);
    }
}

/// Largest map whose free-cell pairs [`Evaluator::prepare_cell_pairs`] fills.
pub const PREPARE_MAX_CELLS: usize = 256;

/// Above this many cells the segment table (cells^2 entries) is not used.
pub const CACHE_MAX_CELLS: usize = 1024;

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
        let cells = w * h;
        let obstacle: Vec<bool> = (0..cells)
            .map(|i| map.is_obstacle(map.cell_at(i)))
            .collect();
        Evaluator {
            width: w,
            height: h,
            any_obstacle: obstacle.iter().any(|&o| o),
            obstacle,
            weights: map.objective,
            mode: map.planner.mode,
            ranking: map.planner.ranking,
            waypoints: m,
            start: map.center(map.start),
            from_start: Vec::new(),
            target: map.center(map.target),
            lower,
            upper,
            points: Vec::with_capacity(m + 2),
            cached: map.planner.mode == Mode::Cell && segments.has_table(),
            segments,
            moves: MoveState::default(),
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
        self.moves = MoveState::default();
        self.from_start.clear();
        if self.cached && !self.is_centre(&p) {
            let cells = self.width * self.height;
            let infos: Vec<SegmentInfo> = (0..cells)
                .map(|i| self.segment_info(&p, &self.index_center(i)))
                .collect();
            self.from_start = infos;
        }
    }

    /// True if `p` is the centre of the cell that holds it.
    fn is_centre(&self, p: &Point) -> bool {
        self.index_center(self.index_of(p)) == *p
    }

    /// The first segment of a cell-mode path: from the start to the centre
    /// of cell `b`.
    #[inline]
    pub fn start_segment(&self, b: usize) -> SegmentInfo {
        match self.from_start.get(b) {
            Some(info) => *info,
            None => self.cell_segment(self.index_of(&self.start), b),
        }
    }

    /// [`Evaluator::start_segment`] that stores nothing in the segment
    /// table ([`Evaluator::cell_segment_once`]).
    pub fn start_segment_once(&self, b: usize) -> SegmentInfo {
        match self.from_start.get(b) {
            Some(info) => *info,
            None => self.cell_segment_once(self.index_of(&self.start), b),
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
    fn index_of(&self, p: &Point) -> usize {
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
        self.obstacle[row * self.width + col] && Square::cell(col, row).interior_contains(p)
    }

    /// Length, heading, safety and crossing of one segment, from the obstacle
    /// cells near it: between two cell centres by walking the grid
    /// ([`Evaluator::centre_segment_info`]), otherwise by scanning the band
    /// of width k around it. Both give the same values to the bit.
    pub fn segment_info(&self, a: &Point, b: &Point) -> SegmentInfo {
        if self.is_centre(a)
            && self.is_centre(b)
            && let Some(info) = self.centre_segment_info(self.index_of(a), self.index_of(b))
        {
            return info;
        }
        self.scanned_segment_info(a, b)
    }

    /// [`Evaluator::segment_info`] by scanning every cell within k of the
    /// segment (with a little slack) and testing the obstacle cells among
    /// them: crossing, touching, or the least distance against k. Works for
    /// any two points.
    pub fn scanned_segment_info(&self, a: &Point, b: &Point) -> SegmentInfo {
        let mut info = SegmentInfo {
            length: (b - a).norm(),
            heading: geometry::heading(a, b),
            ..SegmentInfo::default()
        };
        if !self.any_obstacle {
            return info;
        }
        let k = self.weights.k;
        geometry::cells_near_segment(a, b, k, self.width, self.height, |col, row| {
            if !self.obstacle[row * self.width + col] {
                return true;
            }
            let sq = Square::cell(col, row);
            match geometry::contact(a, b, &sq) {
                Contact::Crosses(inside) => {
                    // Meeting the square is distance 0.
                    info.close |= k > 0.0;
                    info.crosses = true;
                    info.inside_length += inside;
                }
                Contact::Touches => info.close |= k > 0.0,
                Contact::Apart => {
                    if !info.close && geometry::segment_square_distance(a, b, &sq) < k {
                        info.close = true;
                    }
                }
            }
            true
        });
        info
    }

    /// The segment between the centres of cells `a` and `b` (indices
    /// row * width + col), as [`Evaluator::scanned_segment_info`] gives it,
    /// from the cells the segment passes through
    /// ([`geometry::centre_segment_cells`]): it crosses an obstacle exactly
    /// when one of them is an obstacle (the lengths inside are added in
    /// the order of the cell numbers, as the scan adds them), and
    /// otherwise it is close exactly when an obstacle cell near one of them
    /// ([`Near`]) is closer than k. None when that does not apply (a
    /// segment through very many obstacle cells, or a very large k), and
    /// the band is scanned instead.
    fn centre_segment_info(&self, a: usize, b: usize) -> Option<SegmentInfo> {
        let (pa, pb) = (self.index_center(a), self.index_center(b));
        let mut info = SegmentInfo {
            length: (pb - pa).norm(),
            heading: geometry::heading(&pa, &pb),
            ..SegmentInfo::default()
        };
        if !self.any_obstacle {
            return Some(info);
        }
        let mut hit = [0usize; 64];
        let mut hits = 0;
        let walked = geometry::centre_segment_cells(self.cell_pos(a), self.cell_pos(b), |c, r| {
            let i = r * self.width + c;
            if self.obstacle[i] {
                if hits == hit.len() {
                    return false;
                }
                hit[hits] = i;
                hits += 1;
            }
            true
        });
        if !walked {
            return None;
        }
        let k = self.weights.k;
        if hits > 0 {
            let hit = &mut hit[..hits];
            hit.sort_unstable();
            info.crosses = true;
            // Meeting an obstacle is distance 0.
            info.close = k > 0.0;
            for &i in hit.iter() {
                let sq = Square::cell(i % self.width, i / self.width);
                match geometry::contact(&pa, &pb, &sq) {
                    Contact::Crosses(inside) => info.inside_length += inside,
                    Contact::Apart | Contact::Touches => {
                        debug_assert!(false, "{pa:?}-{pb:?} walks through {sq:?}");
                        return None;
                    }
                }
            }
            return Some(info);
        }
        if k > 0.0 {
            info.close = self.close_between_centres(a, b, false)?.0;
        }
        Some(info)
    }

    /// (col, row) of the cell with index `i`.
    fn cell_pos(&self, i: usize) -> (usize, usize) {
        (i % self.width, i / self.width)
    }

    /// For a segment between the centres of cells `a` and `b` that crosses
    /// no obstacle, with k > 0: whether some obstacle cell is closer than k
    /// to it, measured from a to b and (when `both`) from b to a, each as
    /// the scan measures it ([`geometry::segment_square_distance`]). Only
    /// the obstacles near the cells the segment passes through are
    /// measured, and of those only the ones whose square comes within
    /// k of the segment's line (an exact integer test). None without a
    /// [`Near`] table.
    fn close_between_centres(&self, a: usize, b: usize, both: bool) -> Option<(bool, bool)> {
        let near = self.segments.near()?;
        let k = self.weights.k;
        let (pa, pb) = (self.index_center(a), self.index_center(b));
        let ((ac, ar), (bc, br)) = (self.cell_pos(a), self.cell_pos(b));
        let (ac, ar) = (ac as i64, ar as i64);
        let (dx, dy) = (bc as i64 - ac, br as i64 - ar);
        // The square Q at offset (qc - ac, qr - ar) is at least
        // (|s| - (|dx| + |dy|) / 2) / |d| from the line, s the cross
        // product of d = (dx, dy) with the offset. Doubled, to stay integer.
        let line = dx != 0 || dy != 0;
        let bound = 2.0 * (k + NEAR_SLACK) * ((dx * dx + dy * dy) as f64).sqrt();
        let spread = dx.abs() + dy.abs();
        let (w, h) = (self.width as isize, self.height as isize);
        let (mut ab, mut ba) = (false, !both);
        // The obstacles measured last: neighbouring cells of the walk share
        // most of theirs, and a second measurement gives the same answer.
        let mut measured = [usize::MAX; 16];
        let mut slot = 0;
        geometry::centre_segment_cells(self.cell_pos(a), self.cell_pos(b), |c, r| {
            if !near.near[r * self.width + c] {
                return true;
            }
            for &(dc, dr) in &near.offsets {
                let (qc, qr) = (c as isize + dc, r as isize + dr);
                if !((0..w).contains(&qc) && (0..h).contains(&qr)) {
                    continue;
                }
                let q = (qr * w + qc) as usize;
                if !self.obstacle[q] || measured.contains(&q) {
                    continue;
                }
                measured[slot] = q;
                slot = (slot + 1) % measured.len();
                if line {
                    let s = dx * (qr as i64 - ar) - dy * (qc as i64 - ac);
                    if (2 * s.abs() - spread) as f64 > bound {
                        continue;
                    }
                }
                let sq = Square::cell(qc as usize, qr as usize);
                ab = ab || geometry::segment_square_distance(&pa, &pb, &sq) < k;
                ba = ba || geometry::segment_square_distance(&pb, &pa, &sq) < k;
                if ab && ba {
                    return false;
                }
            }
            true
        });
        Some((ab, both && ba))
    }

    /// What the exact search needs of the segments between the centres of
    /// cells `a` and `b`, both ways, without the rest of their geometry:
    /// the same values as `cell_segment(a, b).crosses`,
    /// `cell_segment(a, b).close` and `cell_segment(b, a).close`.
    pub fn centre_pair_flags(&self, a: usize, b: usize) -> PairFlags {
        let k = self.weights.k;
        let none = PairFlags::default();
        if !self.any_obstacle {
            return none;
        }
        let crosses =
            !geometry::centre_segment_cells(self.cell_pos(a), self.cell_pos(b), |c, r| {
                !self.obstacle[r * self.width + c]
            });
        if crosses {
            return PairFlags {
                crosses,
                close_ab: k > 0.0,
                close_ba: k > 0.0,
            };
        }
        if k.is_nan() || k <= 0.0 {
            return none;
        }
        let (close_ab, close_ba) = self.close_between_centres(a, b, true).unwrap_or_else(|| {
            let (pa, pb) = (self.index_center(a), self.index_center(b));
            (
                self.scanned_segment_info(&pa, &pb).close,
                self.scanned_segment_info(&pb, &pa).close,
            )
        });
        PairFlags {
            crosses,
            close_ab,
            close_ba,
        }
    }

    /// Fill the pair cache for every pair of free cells, so that the
    /// solvers' timed runs do not include the map's one-off segment geometry.
    /// Does nothing without a cache or on maps of more than
    /// [`PREPARE_MAX_CELLS`] cells, where it would take too long.
    /// Done once per geometry: evaluators that share it find it filled.
    pub fn prepare_cell_pairs(&mut self) {
        let cells = self.width * self.height;
        if !self.segments.has_table() || cells > PREPARE_MAX_CELLS {
            return;
        }
        let segments = self.segments.clone();
        segments.prepared.get_or_init(|| {
            let free: Vec<usize> = (0..cells).filter(|&i| !self.obstacle[i]).collect();
            for &a in &free {
                for &b in &free {
                    self.cell_segment(a, b);
                }
            }
        });
    }

    /// Segment info between the centres of cells with indices `a` and `b`
    /// (row * width + col), cached in cell mode on small maps.
    #[inline]
    pub fn cell_segment(&self, a: usize, b: usize) -> SegmentInfo {
        let cells = self.width * self.height;
        if let Some(info) = self.segments.get(a * cells + b) {
            return info;
        }
        let info = self.computed_cell_segment(a, b);
        self.segments.set(a * cells + b, &info);
        info
    }

    /// [`Evaluator::cell_segment`] that stores nothing in the segment
    /// table: for a caller that needs the segment once.
    pub fn cell_segment_once(&self, a: usize, b: usize) -> SegmentInfo {
        let cells = self.width * self.height;
        self.segments
            .get(a * cells + b)
            .unwrap_or_else(|| self.computed_cell_segment(a, b))
    }

    fn computed_cell_segment(&self, a: usize, b: usize) -> SegmentInfo {
        self.centre_segment_info(a, b).unwrap_or_else(|| {
            self.scanned_segment_info(&self.index_center(a), &self.index_center(b))
        })
    }

    fn index_center(&self, i: usize) -> Point {
        Point::new((i % self.width) as f64 + 0.5, (i / self.width) as f64 + 0.5)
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

    /// True when [`WaypointMoves`] is available: cell mode with the pair
    /// cache, where a move changes two segment terms (and, with the turn
    /// smoothness, the turning angles at the moved waypoint and its two
    /// neighbours).
    fn moves_available(&self) -> bool {
        self.cached
    }

    /// The smoothness of finished segment sums: the heading sum, or the
    /// turning angles of the path through `points` (start, waypoints,
    /// target), taken in path order as [`turn_smoothness`] takes them.
    fn smoothness_of(&self, t: &Totals, points: impl Iterator<Item = Point>) -> f64 {
        match self.weights.smoothness {
            Smoothness::Heading => t.heading,
            Smoothness::Turn => turn_smoothness_of(points),
        }
    }

    /// The cell index (row * width + col) that holds (x, y).
    #[inline]
    fn cell_index(&self, x: f64, y: f64) -> usize {
        let (col, row) = geometry::cell_of(x, y, self.width, self.height);
        row * self.width + col
    }

    /// Totals of the current move point with segments `j` and `j + 1`
    /// replaced (when `replaced` is given) and waypoint `j` at cell `new`,
    /// summed in the same order as `cost_cached`, so that the cost is
    /// bit-identical to evaluating the moved vector.
    fn move_cost(&self, replaced: Option<(usize, usize, &SegmentInfo, &SegmentInfo)>) -> Cost {
        let mut t = Totals::default();
        let st = &self.moves;
        for (i, &c) in st.cells.iter().enumerate() {
            let c = match replaced {
                Some((j, new, _, _)) if j == i => new,
                _ => c,
            };
            if self.obstacle[c] {
                t.inside_points += 1;
            }
        }
        for (i, seg) in st.segments.iter().enumerate() {
            let info = match replaced {
                Some((j, _, into, _)) if i == j => into,
                Some((j, _, _, out)) if i == j + 1 => out,
                _ => seg,
            };
            t.add(info);
        }
        let cells = st.cells.iter().enumerate().map(|(i, &c)| match replaced {
            Some((j, new, _, _)) if j == i => new,
            _ => c,
        });
        let smoothness = self.smoothness_of(&t, self.path_through(cells));
        t.finish(smoothness);
        self.cost_of(&t)
    }

    /// Start, the centres of `cells`, target.
    fn path_through(&self, cells: impl Iterator<Item = usize>) -> impl Iterator<Item = Point> {
        std::iter::once(self.start)
            .chain(cells.map(|c| self.index_center(c)))
            .chain(std::iter::once(self.target))
    }

    /// Cell mode with the pair cache: the same sums
    /// as [`Evaluator::totals`], in the same order, from cell indices alone.
    fn cost_cached(&mut self, z: &[f64]) -> Cost {
        let mut t = Totals::default();
        let mut prev = None;
        let target = self.index_of(&self.target);
        for pair in z.chunks_exact(2).take(self.waypoints) {
            let idx = self.cell_index(pair[0], pair[1]);
            if self.obstacle[idx] {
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
        let mut clearance = f64::INFINITY;
        for seg in pts.windows(2) {
            for (i, _) in self.obstacle.iter().enumerate().filter(|(_, o)| **o) {
                let sq = Square::cell(i % self.width, i / self.width);
                clearance = clearance.min(geometry::segment_square_distance(&seg[0], &seg[1], &sq));
            }
        }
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
    fn cost_of(&self, t: &Totals) -> Cost {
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

/// Single-waypoint moves in cell mode: each probe looks up the two segments
/// that meet at the moved waypoint (and sums the turning angles again with
/// the turn smoothness).
impl WaypointMoves for Evaluator {
    fn load(&mut self, z: &[f64]) -> Cost {
        let m = self.waypoints;
        let mut st = std::mem::take(&mut self.moves);
        st.cells.clear();
        st.segments.clear();
        st.probed = None;
        st.ends = (self.index_of(&self.start), self.index_of(&self.target));
        let mut prev = None;
        for pair in z.chunks_exact(2).take(m) {
            let idx = self.cell_index(pair[0], pair[1]);
            st.cells.push(idx);
            st.segments.push(match prev {
                None => self.start_segment(idx),
                Some(p) => self.cell_segment(p, idx),
            });
            prev = Some(idx);
        }
        let prev = prev.unwrap_or(st.ends.0);
        st.segments.push(self.cell_segment(prev, st.ends.1));
        self.moves = st;
        self.move_cost(None)
    }

    fn probe(&mut self, waypoint: usize, x: f64, y: f64, free_only: bool) -> Option<Cost> {
        debug_assert!(
            waypoint < self.moves.cells.len(),
            "probe of waypoint {waypoint} before load or beyond m"
        );
        let new = self.cell_index(x, y);
        if free_only && self.obstacle[new] {
            self.moves.probed = None;
            return None;
        }
        let st = &self.moves;
        let after = st.cells.get(waypoint + 1).copied().unwrap_or(st.ends.1);
        let into = match waypoint {
            0 => self.start_segment(new),
            j => self.cell_segment(st.cells[j - 1], new),
        };
        let out = self.cell_segment(new, after);
        self.moves.probed = Some((waypoint, new, into, out));
        Some(self.move_cost(Some((waypoint, new, &into, &out))))
    }

    fn best_within(
        &mut self,
        radius: usize,
        max_lookups: usize,
    ) -> Option<(Option<Vec<f64>>, usize)> {
        if self.weights.smoothness != Smoothness::Heading || self.moves.cells.is_empty() {
            return None;
        }
        let (w, h, r) = (self.width, self.height, radius);
        // The free cells of each waypoint's window.
        let layers: Vec<Vec<usize>> = self
            .moves
            .cells
            .iter()
            .map(|&c| {
                let (col, row) = (c % w, c / w);
                let rows = row.saturating_sub(r)..=(row + r).min(h - 1);
                rows.flat_map(|y| {
                    (col.saturating_sub(r)..=(col + r).min(w - 1)).map(move |x| y * w + x)
                })
                .filter(|&i| !self.obstacle[i])
                .collect()
            })
            .collect();
        if layers.iter().any(Vec::is_empty) {
            return Some((None, 0));
        }
        let lookups = layers[0].len()
            + layers
                .windows(2)
                .map(|p| p[0].len() * p[1].len())
                .sum::<usize>()
            + layers[layers.len() - 1].len();
        if lookups > max_lookups {
            return None;
        }
        let wt = self.weights;
        // Each segment's share of the objective, or None when it makes the
        // path infeasible; `close` decides the safety term.
        let term = |s: &SegmentInfo| {
            (!s.crosses).then_some((wt.alpha * s.length + wt.beta * s.heading, s.close))
        };
        // Two programmes at once: over paths that keep clearance k on every
        // segment (no safety term), and over all feasible paths (which pay
        // gamma C at most once). The best is the smaller of the two.
        const NONE: f64 = f64::INFINITY;
        let mut best: Vec<[f64; 2]> = layers[0]
            .iter()
            .map(|&c| match term(&self.start_segment(c)) {
                Some((t, close)) => [if close { NONE } else { t }, t],
                None => [NONE; 2],
            })
            .collect();
        let mut back: Vec<Vec<[usize; 2]>> = Vec::with_capacity(layers.len());
        back.push(vec![[0; 2]; layers[0].len()]);
        for j in 1..layers.len() {
            let mut next = vec![[NONE; 2]; layers[j].len()];
            let mut from = vec![[0usize; 2]; layers[j].len()];
            for (i, &b) in layers[j].iter().enumerate() {
                for (k, &a) in layers[j - 1].iter().enumerate() {
                    let Some((t, close)) = term(&self.cell_segment(a, b)) else {
                        continue;
                    };
                    if !close && best[k][0] + t < next[i][0] {
                        next[i][0] = best[k][0] + t;
                        from[i][0] = k;
                    }
                    if best[k][1] + t < next[i][1] {
                        next[i][1] = best[k][1] + t;
                        from[i][1] = k;
                    }
                }
            }
            best = next;
            back.push(from);
        }
        let target = self.moves.ends.1;
        let safety = wt.gamma * wt.c;
        let mut end: Option<(f64, usize, usize)> = None;
        for (i, &a) in layers[layers.len() - 1].iter().enumerate() {
            let Some((t, close)) = term(&self.cell_segment(a, target)) else {
                continue;
            };
            for (which, extra) in [(0, 0.0), (1, safety)] {
                if which == 0 && close {
                    continue;
                }
                let total = best[i][which] + t + extra;
                if total.is_finite() && end.is_none_or(|e| total < e.0) {
                    end = Some((total, i, which));
                }
            }
        }
        let Some((_, mut i, which)) = end else {
            return Some((None, lookups));
        };
        let mut cells = vec![0; layers.len()];
        for j in (0..layers.len()).rev() {
            cells[j] = layers[j][i];
            i = back[j][i][which];
        }
        let z = cells
            .iter()
            .flat_map(|&c| {
                let p = self.index_center(c);
                [p.x, p.y]
            })
            .collect();
        Some((Some(z), lookups))
    }

    fn key(&self) -> Option<u64> {
        let cells = (self.width * self.height) as u64;
        let mut key: u64 = 0;
        for &c in &self.moves.cells {
            key = key.checked_mul(cells)?.checked_add(c as u64)?;
        }
        // Distinct tuples may share a key only if it overflowed (refused
        // above) or if the tuple is shorter: the waypoint count is fixed.
        Some(key)
    }

    fn commit(&mut self) {
        if let Some((j, new, into, out)) = self.moves.probed.take() {
            self.moves.cells[j] = new;
            self.moves.segments[j] = into;
            self.moves.segments[j + 1] = out;
        }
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
