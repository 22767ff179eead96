//! The exact search with the turn smoothness (an extension): the turn at a
//! point depends on the previous distinct point too.

use super::{Optimum, OptimumError, Setup, halted};
use crate::geometry::{self, Point};
use crate::map::{Cell, Map, Weights};
use crate::objective::Evaluator;
use crate::solver::RunConfig;

/// The exact optimum with the turn smoothness: the turn at a point depends
/// on the previous distinct point too, so the states are (previous distinct
/// cell, cell, close flag) and the search is O(m * cells^3). A zero-length
/// segment keeps the state (it turns nothing) but may still be close.
pub(super) fn exact(
    map: &Map,
    setup: Setup,
    from: Point,
    config: &RunConfig,
) -> Result<Option<Optimum>, OptimumError> {
    let Setup {
        ev,
        w,
        n,
        m,
        free,
        start,
        target,
    } = setup;
    // An off-centre start point is the previous point n + 1 of the first
    // waypoint's state; a centred one is its cell, as any waypoint's.
    let off_centre = from != map.center(map.cell_at(start));
    let search = TurnSearch {
        map,
        ev,
        w,
        n,
        from,
        off_centre,
        start_prev: if off_centre { n + 1 } else { start },
    };
    let states = (n + 2) * n * 2;
    let mut cost = vec![f64::INFINITY; states];
    cost[search.key(n, start, 0)] = 0.0;
    let mut live = vec![search.key(n, start, 0)];
    let mut parents: Vec<Vec<usize>> = Vec::with_capacity(m);
    for layer in 0..m {
        let mut next_cost = vec![f64::INFINITY; states];
        let mut parent = vec![NONE; states];
        for (i, &s) in live.iter().enumerate() {
            if i % 64 == 0 {
                halted(config)?;
            }
            let (flag, pc) = (s % 2, s / 2);
            let (prev, cur) = (pc / n, pc % n);
            for &b in &free {
                if let Some((t, add)) = search.step(prev, cur, b, flag, layer == 0) {
                    let c = cost[s] + add;
                    if c < next_cost[t] {
                        next_cost[t] = c;
                        parent[t] = s;
                    }
                }
            }
        }
        live = (0..states).filter(|&t| next_cost[t].is_finite()).collect();
        cost = next_cost;
        parents.push(parent);
    }
    let Some(s) = search.best_end(&live, &cost, target) else {
        return Ok(None);
    };
    let waypoints = search.backtrack(&parents, s);
    let mut ev = search.ev;
    Ok(Some(Optimum::of(&mut ev, waypoints)))
}

/// No parent: the start of a path.
const NONE: usize = usize::MAX;

/// What every step of the turn search reads. A state is (previous distinct
/// cell, cell, close flag), its index (prev * n + cur) * 2 + flag, with
/// prev == n for "none" and n + 1 for an off-centre start point.
struct TurnSearch<'a> {
    map: &'a Map,
    ev: Evaluator,
    w: Weights,
    n: usize,
    from: Point,
    off_centre: bool,
    start_prev: usize,
}

impl TurnSearch<'_> {
    fn key(&self, prev: usize, cur: usize, flag: usize) -> usize {
        (prev * self.n + cur) * 2 + flag
    }

    /// The point of cell index `i`, or the start point for n + 1.
    fn center(&self, i: usize) -> Point {
        if i == self.n + 1 {
            self.from
        } else {
            self.map.center(self.map.cell_at(i))
        }
    }

    /// The cost of stepping from state (prev, cur) to cell `next`: the new
    /// state and the added length and turn, or None if the segment crosses.
    fn step(
        &self,
        prev: usize,
        cur: usize,
        next: usize,
        flag: usize,
        first: bool,
    ) -> Option<(usize, f64)> {
        let (w, n) = (&self.w, self.n);
        let seg = if first {
            self.ev.start_segment(next)
        } else {
            self.ev.cell_segment(cur, next)
        };
        if seg.crosses {
            return None;
        }
        let f = flag | usize::from(seg.close);
        if first && self.off_centre {
            return Some((self.key(self.start_prev, next, f), w.alpha * seg.length));
        }
        if next == cur {
            return Some((self.key(prev, cur, f), 0.0));
        }
        let turn = if prev == n {
            0.0
        } else {
            let u = self.center(cur) - self.center(prev);
            let v = self.center(next) - self.center(cur);
            geometry::turn_angle(&u, &v)
        };
        Some((self.key(cur, next, f), w.alpha * seg.length + w.beta * turn))
    }

    /// The best complete path: each live state of the last layer with its
    /// segment to the target and the safety term; its state.
    fn best_end(&self, live: &[usize], cost: &[f64], target: usize) -> Option<usize> {
        let (w, n) = (&self.w, self.n);
        let mut best: Option<(f64, usize)> = None;
        for &s in live {
            let (flag, pc) = (s % 2, s / 2);
            let (prev, cur) = (pc / n, pc % n);
            if let Some((t, add)) = self.step(prev, cur, target, flag, false) {
                let total = cost[s] + add + if t % 2 == 1 { w.gamma * w.c } else { 0.0 };
                if best.is_none_or(|(b, _)| total < b) {
                    best = Some((total, s));
                }
            }
        }
        best.map(|(_, s)| s)
    }

    /// The waypoint cells of the path ending in state `s`.
    fn backtrack(&self, parents: &[Vec<usize>], mut s: usize) -> Vec<Cell> {
        let m = parents.len();
        let mut waypoints = vec![Cell::new(0, 0); m];
        for layer in (0..m).rev() {
            waypoints[layer] = self.map.cell_at((s / 2) % self.n);
            s = parents[layer][s];
        }
        waypoints
    }
}
