//! The exact search with the heading smoothness (docs/model.md, exact
//! optimum): a layered shortest-path search over the states (cell, "some
//! segment so far is closer than k"), one layer a waypoint, with a bound
//! that skips the steps no optimal path takes.

use super::{Optimum, OptimumError, Setup, halted};
use crate::geometry::Point;
use crate::map::{Cell, Map, Weights};
use crate::objective::Evaluator;
use crate::solver::RunConfig;

/// No parent: the start of a path.
const NONE: usize = usize::MAX;

/// cost[flag][cell] of the best partial path ending at `cell` after a
/// layer.
type Costs = [Vec<f64>; 2];
/// parent[flag][cell] = (previous cell, its flag), per layer.
type Parents = [Vec<(usize, usize)>; 2];

/// The exact optimum of `map` with the heading smoothness.
///
/// The first layer leaves the start point, which may lie off the cell
/// centres: its segments come from the evaluator. Every later step is
/// between cell centres: its length and heading depend only on the offset
/// between the cells ([`Steps`]), and whether it crosses or comes close is
/// looked up in [`Pairs`], filled as the search needs it.
pub(super) fn exact(
    map: &Map,
    setup: Setup,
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
    halted(config)?;
    let mut parents: Vec<Parents> = Vec::with_capacity(m);
    let mut cost = unreached(n);
    if m == 0 {
        cost[0][start] = 0.0;
    } else {
        let (first, parent) = first_layer(&ev, &w, &free, start, n);
        cost = first;
        parents.push(parent);
    }
    let steps = Steps::new(map, &w);
    let search = Search {
        n,
        safety: w.gamma * w.c,
        to_target: (0..n).map(|b| steps.of(b, target).0).collect(),
        steps,
        free: &free,
        target,
    };
    let mut pairs = Pairs::new(n);
    // Branch and bound. A path with j < m waypoints, completed to the
    // target, is an m-tuple too (its last waypoint repeated: zero-length
    // steps add exactly 0, and the repeated point's own closeness is taken
    // in), so after each layer `bound` is the cost of a path the search
    // would find, at least the optimum. A partial path that costs c at
    // cell b still needs alpha * |b - target| (the triangle inequality),
    // and gamma * C if it is already close; where that exceeds the bound
    // (by more than rounding), no path through it is optimal or ties the
    // optimum, and the step is not taken. That leaves the optimal paths,
    // their costs and the choice among equal ones as they are.
    let mut bound = f64::INFINITY;
    for _ in 1..m {
        bound = bound.min(completed(
            &ev,
            &mut pairs,
            &search.steps,
            &free,
            &cost,
            target,
            search.safety,
        ));
        let (next, parent) = search.layer(&ev, &mut pairs, &cost, bound, config)?;
        cost = next;
        parents.push(parent);
    }
    let ends = if m == 0 { vec![start] } else { free.clone() };
    let Some((_, cell, flag)) = search.best_end(&ev, &mut pairs, &cost, &ends) else {
        return Ok(None);
    };
    let waypoints = backtrack(map, &parents, cell, flag);
    Ok(Some(Optimum::of(&mut ev, waypoints)))
}

/// Every state unreached.
fn unreached(n: usize) -> Costs {
    [vec![f64::INFINITY; n], vec![f64::INFINITY; n]]
}

/// The first layer: every free cell reached from the start point by one
/// segment that crosses no obstacle.
fn first_layer(
    ev: &Evaluator,
    w: &Weights,
    free: &[usize],
    start: usize,
    n: usize,
) -> (Costs, Parents) {
    let mut cost = unreached(n);
    let mut parent = [vec![(NONE, 0); n], vec![(NONE, 0); n]];
    for &b in free {
        let seg = ev.start_segment_once(b);
        if seg.crosses {
            continue;
        }
        let f = usize::from(seg.close);
        // From cost 0 at the start (0 + x is x: the terms are not -0).
        let c = w.alpha * seg.length + w.beta * seg.heading;
        if c < cost[f][b] {
            cost[f][b] = c;
            parent[f][b] = (start, 0);
        }
    }
    (cost, parent)
}

/// What every layer of the search reads.
struct Search<'a> {
    n: usize,
    safety: f64,
    /// alpha * |b - target| for every cell b: the least a partial path
    /// ending at b still pays.
    to_target: Vec<f64>,
    steps: Steps,
    free: &'a [usize],
    target: usize,
}

impl Search<'_> {
    /// The next layer from `cost`: each later layer relaxes from every
    /// reached state (a, fa). A state (f, b) keeps the cheapest step into
    /// it, and among equal ones the one from the first source in the order
    /// (flag, cell): flag 0 before flag 1, each in cell order. Steps that
    /// cannot beat `bound` are skipped.
    fn layer(
        &self,
        ev: &Evaluator,
        pairs: &mut Pairs,
        cost: &Costs,
        bound: f64,
        config: &RunConfig,
    ) -> Result<(Costs, Parents), OptimumError> {
        let n = self.n;
        let order = |a: usize, fa: usize| fa * n + a;
        let limit = bound + 1e-9 * bound.abs().max(1.0);
        let needs = |c: f64, b: usize, fa: usize| {
            c + self.to_target[b] + if fa == 1 { self.safety } else { 0.0 } <= limit
        };
        let mut next = unreached(n);
        let mut parent = [vec![(NONE, 0); n], vec![(NONE, 0); n]];
        for (i, &a) in self.free.iter().enumerate() {
            if i % 64 == 0 {
                halted(config)?;
            }
            let base = [cost[0][a], cost[1][a]];
            let live = [0, 1].map(|fa| base[fa].is_finite() && needs(base[fa], a, fa));
            if !live[0] && !live[1] {
                continue;
            }
            for &b in self.free {
                let (al, bh) = self.steps.of(a, b);
                let c = [base[0] + al + bh, base[1] + al + bh];
                let take = [0, 1].map(|fa| live[fa] && needs(c[fa], b, fa));
                if !take[0] && !take[1] {
                    continue;
                }
                let flags = pairs.get(ev, a, b);
                if flags & CROSSES != 0 {
                    continue;
                }
                let close = usize::from(flags & CLOSE != 0);
                for fa in 0..2 {
                    if !take[fa] {
                        continue;
                    }
                    let f = fa | close;
                    let c = c[fa];
                    let cur = next[f][b];
                    if c < cur || (c == cur && order(a, fa) < order(parent[f][b].0, parent[f][b].1))
                    {
                        next[f][b] = c;
                        parent[f][b] = (a, fa);
                    }
                }
            }
        }
        Ok((next, parent))
    }

    /// The best complete path: each reached state of the last layer (or
    /// the start when m = 0, among `ends`) with its segment to the target
    /// and the safety term; (total, cell, flag).
    fn best_end(
        &self,
        ev: &Evaluator,
        pairs: &mut Pairs,
        cost: &Costs,
        ends: &[usize],
    ) -> Option<(f64, usize, usize)> {
        let mut best: Option<(f64, usize, usize)> = None;
        for (fa, cost) in cost.iter().enumerate() {
            for &a in ends {
                if !cost[a].is_finite() {
                    continue;
                }
                let flags = pairs.get(ev, a, self.target);
                if flags & CROSSES != 0 {
                    continue;
                }
                let f = fa | usize::from(flags & CLOSE != 0);
                let (al, bh) = self.steps.of(a, self.target);
                let total = cost[a] + al + bh + if f == 1 { self.safety } else { 0.0 };
                if best.is_none_or(|(b, _, _)| total < b) {
                    best = Some((total, a, fa));
                }
            }
        }
        best
    }
}

/// The waypoint cells of the path ending at (`cell`, `flag`) after the
/// last layer.
fn backtrack(map: &Map, parents: &[Parents], mut cell: usize, mut flag: usize) -> Vec<Cell> {
    let mut waypoints = vec![Cell::new(0, 0); parents.len()];
    for layer in (0..parents.len()).rev() {
        waypoints[layer] = map.cell_at(cell);
        (cell, flag) = parents[layer][flag][cell];
    }
    waypoints
}

/// The least cost of the partial paths `cost` (per flag and cell) completed
/// straight to the target, each with its last waypoint repeated up to m:
/// the cost the search gives that m-tuple (a repeated point adds exactly 0
/// but is close when its cell centre is), or infinity if none completes.
fn completed(
    ev: &Evaluator,
    pairs: &mut Pairs,
    steps: &Steps,
    free: &[usize],
    cost: &[Vec<f64>; 2],
    target: usize,
    safety: f64,
) -> f64 {
    let mut best = f64::INFINITY;
    for (fa, cost) in cost.iter().enumerate() {
        for &a in free {
            if !cost[a].is_finite() {
                continue;
            }
            let last = pairs.get(ev, a, target);
            if last & CROSSES != 0 {
                continue;
            }
            let f = fa | usize::from((last | pairs.get(ev, a, a)) & CLOSE != 0);
            let (al, bh) = steps.of(a, target);
            best = best.min(cost[a] + al + bh + if f == 1 { safety } else { 0.0 });
        }
    }
    best
}

/// Flags of a pair of cells in [`Pairs`]: bit 0 filled, bit 1 crosses,
/// bit 2 close.
const FILLED: u8 = 1;
const CROSSES: u8 = 2;
const CLOSE: u8 = 4;

/// Whether the segment between the centres of two free cells crosses an
/// obstacle and whether it comes closer than k, for every ordered pair the
/// search has needed: one byte per pair, both directions of a pair filled
/// at once ([`Evaluator::centre_pair_flags`]).
struct Pairs {
    n: usize,
    flags: Vec<u8>,
}

impl Pairs {
    fn new(n: usize) -> Self {
        Pairs {
            n,
            flags: vec![0; n * n],
        }
    }

    fn fill(&mut self, ev: &Evaluator, a: usize, b: usize) {
        let p = ev.centre_pair_flags(a, b);
        let bits = |close: bool| {
            FILLED | if p.crosses { CROSSES } else { 0 } | if close { CLOSE } else { 0 }
        };
        self.flags[a * self.n + b] = bits(p.close_ab);
        self.flags[b * self.n + a] = bits(p.close_ba);
    }

    fn get(&mut self, ev: &Evaluator, a: usize, b: usize) -> u8 {
        if self.flags[a * self.n + b] & FILLED == 0 {
            self.fill(ev, a, b);
        }
        self.flags[a * self.n + b]
    }
}

/// The weighted length and heading of a step between two cell centres,
/// alpha * length and beta * |theta|, by the offset between the cells: the
/// same numbers as from the step's segment info (the difference of two
/// centres is exact, and neither term depends on its sign).
struct Steps {
    width: usize,
    terms: Vec<(f64, f64)>,
}

impl Steps {
    fn new(map: &Map, w: &Weights) -> Self {
        let (cols, rows) = (map.width(), map.height());
        let origin = Point::new(0.5, 0.5);
        let terms = (0..rows)
            .flat_map(|dy| (0..cols).map(move |dx| (dx, dy)))
            .map(|(dx, dy)| {
                let p = Point::new(dx as f64 + 0.5, dy as f64 + 0.5);
                let length = (p - origin).norm();
                let heading = crate::geometry::heading(&origin, &p);
                (w.alpha * length, w.beta * heading)
            })
            .collect();
        Steps { width: cols, terms }
    }

    #[inline]
    fn of(&self, a: usize, b: usize) -> (f64, f64) {
        let dx = (a % self.width).abs_diff(b % self.width);
        let dy = (a / self.width).abs_diff(b / self.width);
        self.terms[dy * self.width + dx]
    }
}
