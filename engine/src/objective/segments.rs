//! The segment geometry of one map, shared by every evaluator on it: what
//! a segment contributes (length, heading, whether it crosses an obstacle
//! or comes closer than k, the length inside obstacles) by the conventions
//! of docs/model.md, geometry, and the table of segments between cell
//! centres that cell mode looks them up in. Between cell centres a segment
//! is measured from the cells it passes through (a grid walk) and the
//! obstacles near them; any other segment by scanning the band of width k
//! around it. Both give the same values to the bit.

use std::sync::atomic::{AtomicU64, Ordering as AtomicOrdering};
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

use super::field::Field;
use crate::geometry::{self, Contact, Point, Square};
use crate::map::Map;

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
/// closer than k (see [`Segments::pair_flags`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PairFlags {
    pub crosses: bool,
    pub close_ab: bool,
    pub close_ba: bool,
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
    pub(super) fn matches(&self, map: &Map) -> bool {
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
    /// Some cell of the grid is an obstacle.
    any_obstacle: bool,
    /// Index a * cells + b; allocated when the first entry is stored.
    entries: OnceLock<Box<[[AtomicU64; 4]]>>,
    /// Set once every pair of free cells is filled.
    prepared: OnceLock<()>,
    /// Which cells have an obstacle within k, for the segments between
    /// cell centres; built on first use, None when k is too large for it.
    near: OnceLock<Option<Near>>,
    /// The distance field, built on first use (for clearances).
    field: OnceLock<Field>,
    /// Paths a planner found on this geometry, by their start and target
    /// cells (see [`Segments::remembered`]).
    paths: Mutex<Vec<PathMemo>>,
}

/// A remembered path: its start and target cells and its points (None:
/// there is none).
type PathMemo = ((usize, usize), Option<Vec<Point>>);

/// How many paths a geometry remembers (the newest ones).
const PATHS_KEPT: usize = 4;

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

/// Largest map whose free-cell pairs [`Segments::prepare`] fills.
pub const PREPARE_MAX_CELLS: usize = 256;

/// Above this many cells the segment table (cells^2 entries) is not used.
pub const CACHE_MAX_CELLS: usize = 1024;

impl Segments {
    /// The segment geometry of `map`: a table of every pair of cells on maps
    /// of at most [`CACHE_MAX_CELLS`] cells.
    pub fn of(map: &Map) -> Arc<Segments> {
        let key = GeometryKey::of(map);
        Arc::new(Segments {
            any_obstacle: key.obstacle.iter().any(|&o| o),
            key,
            entries: OnceLock::new(),
            prepared: OnceLock::new(),
            near: OnceLock::new(),
            field: OnceLock::new(),
            paths: Mutex::new(Vec::new()),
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
    pub(super) fn has_table(&self) -> bool {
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

    /// The safety margin k of this geometry.
    fn k(&self) -> f64 {
        f64::from_bits(self.key.k)
    }

    /// Whether the cell with index `i` (row * width + col) is an obstacle.
    #[inline]
    pub fn blocked(&self, i: usize) -> bool {
        self.key.obstacle[i]
    }

    /// The clearance of the segment a-b (docs/model.md, geometry): the
    /// least distance from it to any obstacle cell (a closed square), 0
    /// where it touches one, infinite without obstacles. The distance
    /// field bounds it from above ([`Field`]: a point of the segment in
    /// cell C is at most its distance to C's centre plus the field at C
    /// from an obstacle), and only the obstacles within that bound are
    /// measured, so it costs what the segment's band holds, not what the
    /// map holds.
    pub fn clearance(&self, a: &Point, b: &Point) -> f64 {
        if !self.any_obstacle {
            return f64::INFINITY;
        }
        let (w, h) = (self.key.width, self.key.height);
        let field = self
            .field
            .get_or_init(|| Field::of(w, h, &self.key.obstacle));
        let through = |p: &Point| {
            let (c, r) = geometry::cell_of(p.x, p.y, w, h);
            (p - self.index_center(r * w + c)).norm() + field.at(c, r)
        };
        let mut bound = through(a).min(through(b));
        // Every point of the segment is within half a diagonal of the
        // centre of a cell it passes through.
        const HALF_DIAGONAL: f64 = 0.707_106_782;
        geometry::cells_near_segment(a, b, 0.0, w, h, |c, r| {
            bound = bound.min(field.at(c, r) + HALF_DIAGONAL);
            true
        });
        let mut least = f64::INFINITY;
        geometry::cells_near_segment(a, b, bound + NEAR_SLACK, w, h, |c, r| {
            if self.key.obstacle[r * w + c] {
                let d = geometry::segment_square_distance(a, b, &Square::cell(c, r));
                least = least.min(d);
            }
            true
        });
        least
    }

    /// The path between the cells `ends` (indices) that `find` gives,
    /// remembered for this geometry: runs on one map find it once (the
    /// reference path the solvers start from on large maps). A path is
    /// kept as points, whatever found it.
    pub fn remembered(
        &self,
        ends: (usize, usize),
        find: impl FnOnce() -> Option<Vec<Point>>,
    ) -> Option<Vec<Point>> {
        let known = {
            let paths = self.paths.lock().unwrap_or_else(PoisonError::into_inner);
            paths
                .iter()
                .find(|(e, _)| *e == ends)
                .map(|(_, p)| p.clone())
        };
        if let Some(path) = known {
            return path;
        }
        let path = find();
        let mut paths = self.paths.lock().unwrap_or_else(PoisonError::into_inner);
        if paths.len() >= PATHS_KEPT {
            paths.remove(0);
        }
        paths.push((ends, path.clone()));
        path
    }

    /// True if the grid has an obstacle at all.
    pub fn any_obstacle(&self) -> bool {
        self.any_obstacle
    }

    /// The segment a-b's geometry by scanning every cell within k of the
    /// segment (with a little slack) and testing the obstacle cells among
    /// them: crossing, touching, or the least distance against k. Works for
    /// any two points.
    pub fn scanned_info(&self, a: &Point, b: &Point) -> SegmentInfo {
        let mut info = SegmentInfo {
            length: (b - a).norm(),
            heading: geometry::heading(a, b),
            ..SegmentInfo::default()
        };
        if !self.any_obstacle {
            return info;
        }
        let k = self.k();
        geometry::cells_near_segment(a, b, k, self.key.width, self.key.height, |col, row| {
            if !self.key.obstacle[row * self.key.width + col] {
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
    /// row * width + col), as [`Segments::scanned_info`] gives it,
    /// from the cells the segment passes through
    /// ([`geometry::centre_segment_cells`]): it crosses an obstacle exactly
    /// when one of them is an obstacle (the lengths inside are added in
    /// the order of the cell numbers, as the scan adds them), and
    /// otherwise it is close exactly when an obstacle cell near one of them
    /// ([`Near`]) is closer than k. None when that does not apply (a
    /// segment through very many obstacle cells, or a very large k), and
    /// the band is scanned instead.
    pub(super) fn centre_info(&self, a: usize, b: usize) -> Option<SegmentInfo> {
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
            let i = r * self.key.width + c;
            if self.key.obstacle[i] {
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
        let k = self.k();
        if hits > 0 {
            let hit = &mut hit[..hits];
            hit.sort_unstable();
            info.crosses = true;
            // Meeting an obstacle is distance 0.
            info.close = k > 0.0;
            for &i in hit.iter() {
                let sq = Square::cell(i % self.key.width, i / self.key.width);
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
        (i % self.key.width, i / self.key.width)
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
        let near = self.near()?;
        let k = self.k();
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
        let (w, h) = (self.key.width as isize, self.key.height as isize);
        let (mut ab, mut ba) = (false, !both);
        // The obstacles measured last: neighbouring cells of the walk share
        // most of theirs, and a second measurement gives the same answer.
        let mut measured = [usize::MAX; 16];
        let mut slot = 0;
        geometry::centre_segment_cells(self.cell_pos(a), self.cell_pos(b), |c, r| {
            if !near.near[r * self.key.width + c] {
                return true;
            }
            for &(dc, dr) in &near.offsets {
                let (qc, qr) = (c as isize + dc, r as isize + dr);
                if !((0..w).contains(&qc) && (0..h).contains(&qr)) {
                    continue;
                }
                let q = (qr * w + qc) as usize;
                if !self.key.obstacle[q] || measured.contains(&q) {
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
    pub fn pair_flags(&self, a: usize, b: usize) -> PairFlags {
        let k = self.k();
        let none = PairFlags::default();
        if !self.any_obstacle {
            return none;
        }
        let crosses =
            !geometry::centre_segment_cells(self.cell_pos(a), self.cell_pos(b), |c, r| {
                !self.key.obstacle[r * self.key.width + c]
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
                self.scanned_info(&pa, &pb).close,
                self.scanned_info(&pb, &pa).close,
            )
        });
        PairFlags {
            crosses,
            close_ab,
            close_ba,
        }
    }

    /// Fill the table for every pair of free cells, so that the solvers'
    /// timed runs do not include the map's one-off segment geometry. Does
    /// nothing without a table or on maps of more than
    /// [`PREPARE_MAX_CELLS`] cells, where it would take too long. Done once
    /// per geometry: evaluators that share it find it filled.
    pub fn prepare(&self) {
        let cells = self.key.width * self.key.height;
        if !self.has_table() || cells > PREPARE_MAX_CELLS {
            return;
        }
        self.prepared.get_or_init(|| {
            let free: Vec<usize> = (0..cells).filter(|&i| !self.key.obstacle[i]).collect();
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
        let cells = self.key.width * self.key.height;
        if let Some(info) = self.get(a * cells + b) {
            return info;
        }
        let info = self.computed_cell_segment(a, b);
        self.set(a * cells + b, &info);
        info
    }

    /// [`Segments::cell_segment`] that stores nothing in the segment
    /// table: for a caller that needs the segment once.
    pub fn cell_segment_once(&self, a: usize, b: usize) -> SegmentInfo {
        let cells = self.key.width * self.key.height;
        self.get(a * cells + b)
            .unwrap_or_else(|| self.computed_cell_segment(a, b))
    }

    fn computed_cell_segment(&self, a: usize, b: usize) -> SegmentInfo {
        self.centre_info(a, b)
            .unwrap_or_else(|| self.scanned_info(&self.index_center(a), &self.index_center(b)))
    }

    /// The centre of the cell with index `i`.
    pub(super) fn index_center(&self, i: usize) -> Point {
        let w = self.key.width;
        Point::new((i % w) as f64 + 0.5, (i / w) as f64 + 0.5)
    }
}
