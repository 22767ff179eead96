//! The exact search with the turn smoothness (an extension): the turn at a
//! point depends on the previous distinct point too.

use super::{Optimum, OptimumError, Setup, halted};
use crate::geometry::{self, Point};
use crate::map::{Cell, Map};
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
        mut ev,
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
    let start_prev = if off_centre { n + 1 } else { start };
    let center = |i: usize| {
        if i == n + 1 {
            from
        } else {
            map.center(map.cell_at(i))
        }
    };
    // State index: (prev * n + cur) * 2 + flag, with prev == n for "none".
    let states = (n + 2) * n * 2;
    let key = |prev: usize, cur: usize, flag: usize| (prev * n + cur) * 2 + flag;
    const NONE: usize = usize::MAX;
    let mut cost = vec![f64::INFINITY; states];
    cost[key(n, start, 0)] = 0.0;
    let mut live = vec![key(n, start, 0)];
    let mut parents: Vec<Vec<usize>> = Vec::with_capacity(m);
    // The cost of stepping from state (prev, cur) to cell `next`: the new
    // state and the added length and turn, or None if the segment crosses.
    let step = |prev: usize, cur: usize, next: usize, flag: usize, first: bool| {
        let seg = if first {
            ev.start_segment(next)
        } else {
            ev.cell_segment(cur, next)
        };
        if seg.crosses {
            return None;
        }
        let f = flag | usize::from(seg.close);
        if first && off_centre {
            return Some((key(start_prev, next, f), w.alpha * seg.length));
        }
        if next == cur {
            return Some((key(prev, cur, f), 0.0));
        }
        let turn = if prev == n {
            0.0
        } else {
            let u = center(cur) - center(prev);
            let v = center(next) - center(cur);
            geometry::turn_angle(&u, &v)
        };
        Some((key(cur, next, f), w.alpha * seg.length + w.beta * turn))
    };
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
                if let Some((t, add)) = step(prev, cur, b, flag, layer == 0) {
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
    let mut best: Option<(f64, usize)> = None;
    for &s in &live {
        let (flag, pc) = (s % 2, s / 2);
        let (prev, cur) = (pc / n, pc % n);
        if let Some((t, add)) = step(prev, cur, target, flag, false) {
            let total = cost[s] + add + if t % 2 == 1 { w.gamma * w.c } else { 0.0 };
            if best.is_none_or(|(b, _)| total < b) {
                best = Some((total, s));
            }
        }
    }
    let Some((_, mut s)) = best else {
        return Ok(None);
    };
    let mut waypoints = vec![Cell::new(0, 0); m];
    for layer in (0..m).rev() {
        waypoints[layer] = map.cell_at((s / 2) % n);
        s = parents[layer][s];
    }
    Ok(Some(Optimum::of(&mut ev, waypoints)))
}
