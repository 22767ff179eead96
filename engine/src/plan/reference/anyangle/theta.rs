//! Lazy Theta* (Nash, Koenig and Tovey, "Lazy Theta*: Any-Angle Path
//! Planning and Path Length Analysis in 3D", AAAI 2010) over cell centres.
//!
//! A* on the grid of moves, where a cell reached from s takes s's parent
//! as its own whenever the segment from that parent is allowed, so paths
//! are not bound to the eight directions. The lazy variant assumes the
//! segment is allowed when it reaches a cell and checks it once, when the
//! cell is expanded (falling back to the best expanded neighbour if not):
//! one line-of-sight test per expansion instead of one per neighbour, which
//! matters when a test walks hundreds of cells. The heuristic is the
//! Euclidean distance to the target, consistent for any-angle paths.
//! Theta* is not optimal; see the module above for what the planner
//! guarantees.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::sight::Sight;
use crate::reference::Grid;

/// No parent yet. Cells are stored as u32 (a map has at most 2^20), which
/// keeps the search's arrays small.
const NONE: u32 = u32::MAX;

/// An open entry: f = g + h, with g to prefer the deeper of equal f.
#[derive(Clone, Copy, Debug)]
struct Open {
    f: f64,
    g: f64,
    cell: usize,
}

impl PartialEq for Open {
    fn eq(&self, other: &Open) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Open {}

impl Ord for Open {
    /// Reversed for the max-heap: the least f first, then the largest g.
    fn cmp(&self, other: &Open) -> Ordering {
        other
            .f
            .total_cmp(&self.f)
            .then(self.g.total_cmp(&other.g))
            .then(other.cell.cmp(&self.cell))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Open) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Euclidean distance between the centres of cells `a` and `b`.
pub(crate) fn distance(grid: &Grid, a: usize, b: usize) -> f64 {
    let w = grid.width;
    let dx = (a % w).abs_diff(b % w) as u64;
    let dy = (a / w).abs_diff(b / w) as u64;
    // Exact in integers up to 2^53, then one correctly rounded root: the
    // length the objective computes for the segment between the centres.
    ((dx * dx + dy * dy) as f64).sqrt()
}

/// The vertices of a Lazy Theta* path from `start` to `target` (cell
/// indices, both free) and the nodes expanded. The grid's moves, and when
/// `check_moves` only those that `sight` allows, are the neighbours; every
/// segment of the path is allowed by `sight` provided those moves are.
pub(crate) fn lazy_theta(
    grid: &Grid,
    sight: &Sight,
    check_moves: bool,
    start: usize,
    target: usize,
) -> Option<(Vec<usize>, usize)> {
    let cells = grid.width * grid.height;
    let mut g = vec![f64::INFINITY; cells];
    let mut parent = vec![NONE; cells];
    // The expanded cell whose parent a cell took last.
    let mut via = vec![NONE; cells];
    let id = |i: usize| i as u32;
    let mut closed = vec![false; cells];
    let mut open = BinaryHeap::new();
    let h = |i: usize| distance(grid, i, target);
    g[start] = 0.0;
    parent[start] = id(start);
    open.push(Open {
        f: h(start),
        g: 0.0,
        cell: start,
    });
    let mut expanded = 0;
    let mut moves = [(0, false); 8];
    while let Some(Open { g: gs, cell: s, .. }) = open.pop() {
        if closed[s] || gs > g[s] {
            continue;
        }
        // The lazy check: was the parent's segment really allowed? Not
        // needed when the parent is the cell that reached s (a move of the
        // grid), nor when s continues that cell's own segment in a straight
        // line: then the segment is that segment and one move, and allowed
        // if both are (in exact arithmetic; the planner checks the final
        // path with the exact rule). So a straight corridor is not walked
        // again from its start at every cell.
        let (p, v) = (parent[s] as usize, via[s]);
        if p != s
            && v != id(p)
            && !(v != NONE && grid.continues(p, v as usize, s))
            && !sight.allowed(p, s)
        {
            // No: the best expanded neighbour from which a move reaches s.
            let (mut best, mut from) = (f64::INFINITY, None);
            let n = grid.moves(s, &mut moves);
            for &(q, _) in &moves[..n] {
                if closed[q] && (!check_moves || sight.allowed(q, s)) {
                    let c = g[q] + distance(grid, q, s);
                    if c < best {
                        (best, from) = (c, Some(q));
                    }
                }
            }
            let Some(from) = from else {
                // Cannot happen: s was reached by a move from an expanded
                // cell. Drop it rather than keep a segment not allowed.
                continue;
            };
            g[s] = best;
            parent[s] = id(from);
            via[s] = id(from);
        }
        expanded += 1;
        if s == target {
            let mut path = vec![target];
            let mut c = target;
            while c != start {
                c = parent[c] as usize;
                path.push(c);
            }
            path.reverse();
            return Some((path, expanded));
        }
        closed[s] = true;
        let ps = parent[s] as usize;
        let n = grid.moves(s, &mut moves);
        for &(t, _) in &moves[..n] {
            if closed[t] || (check_moves && !sight.allowed(s, t)) {
                continue;
            }
            // Path 2, assumed: straight from s's parent.
            let c = g[ps] + distance(grid, ps, t);
            if c < g[t] {
                g[t] = c;
                parent[t] = id(ps);
                via[t] = id(s);
                open.push(Open {
                    f: c + h(t),
                    g: c,
                    cell: t,
                });
            }
        }
    }
    None
}
