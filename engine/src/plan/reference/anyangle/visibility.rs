//! The optimal any-angle path over cell centres: the shortest path whose
//! points are centres of free cells and whose segments are all allowed
//! ([`Sight`]). A* over the visibility graph of every free centre, where an
//! edge is tested only when it would improve its end.
//!
//! Every free centre is a candidate turning point, not only those beside
//! obstacle corners: with points confined to centres the shortest path
//! may turn at a centre some cells from any obstacle (the one closest to
//! the tangent past a corner), so a visibility graph of corner centres
//! alone is not exact. The candidates are cut to the ellipse of centres v
//! with |S v| + |v T| at most a known path's length U (no point of a
//! shorter path lies outside it), and so is every step; the search is
//! O(candidates^2) distance computations plus a line-of-sight test per
//! improving edge, so it is meant for maps of a few thousand cells.

use std::collections::BinaryHeap;

use super::sight::Sight;
use super::theta::distance;
use crate::reference::Grid;

/// Relative slack on the bound U, far above rounding, far below any
/// difference between two path lengths that matter.
const BOUND_SLACK: f64 = 1e-9;

/// The optimal search needs more candidates than it was allowed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{candidates} candidate centres, more than the {limit} allowed")]
pub struct TooLarge {
    pub candidates: usize,
    pub limit: usize,
}

/// An open entry, least f first (see `theta::Open`; this one has no tie
/// rule beyond the cell).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Open {
    f: f64,
    cell: usize,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Open) -> std::cmp::Ordering {
        other.f.total_cmp(&self.f).then(other.cell.cmp(&self.cell))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Open) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

/// The shortest centre path from `start` to `target` (free cells) no
/// longer than `bound` (infinite when no path is known), its length and the
/// nodes expanded; Ok(None) when there is none. Fails before searching
/// when the ellipse holds more than `limit` free centres.
pub(crate) fn optimal(
    grid: &Grid,
    sight: &Sight,
    start: usize,
    target: usize,
    bound: f64,
    limit: usize,
) -> Result<Option<(Vec<usize>, f64, usize)>, TooLarge> {
    let cutoff = bound * (1.0 + BOUND_SLACK) + BOUND_SLACK;
    let candidates: Vec<usize> = (0..grid.width * grid.height)
        .filter(|&v| {
            grid.is_free(v) && distance(grid, start, v) + distance(grid, v, target) <= cutoff
        })
        .collect();
    if candidates.len() > limit {
        return Err(TooLarge {
            candidates: candidates.len(),
            limit,
        });
    }
    let n = candidates.len();
    let slot_of = |cell: usize| candidates.binary_search(&cell).ok();
    let (Some(s), Some(t)) = (slot_of(start), slot_of(target)) else {
        return Ok(None);
    };
    let h: Vec<f64> = candidates
        .iter()
        .map(|&v| distance(grid, v, target))
        .collect();
    let mut g = vec![f64::INFINITY; n];
    let mut parent = vec![usize::MAX; n];
    let mut closed = vec![false; n];
    let mut open = BinaryHeap::new();
    g[s] = 0.0;
    open.push(Open { f: h[s], cell: s });
    let mut expanded = 0;
    while let Some(Open { f, cell: u }) = open.pop() {
        if closed[u] || f > g[u] + h[u] {
            continue;
        }
        closed[u] = true;
        expanded += 1;
        if u == t {
            let mut path = vec![candidates[t]];
            let mut c = t;
            while c != s {
                c = parent[c];
                path.push(candidates[c]);
            }
            path.reverse();
            return Ok(Some((path, g[t], expanded)));
        }
        let cu = candidates[u];
        for v in 0..n {
            if closed[v] {
                continue;
            }
            let c = g[u] + distance(grid, cu, candidates[v]);
            if c < g[v] && c + h[v] <= cutoff && sight.allowed(cu, candidates[v]) {
                g[v] = c;
                parent[v] = u;
                open.push(Open {
                    f: c + h[v],
                    cell: v,
                });
            }
        }
    }
    Ok(None)
}
