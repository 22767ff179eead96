//! The exact optimum in cell mode (docs/model.md, exact optimum): the ground truth that
//! every solver is measured against.
//!
//! With the heading smoothness every term but safety is a sum over segments,
//! and safety (eq. 2) only asks whether *some* segment comes closer than k.
//! So a layered shortest-path search over states (cell, "some segment so far
//! is closer than k") finds the exact minimum over all m-tuples of free cells
//! in O(m * cells^2). The turn smoothness (an extension) needs the previous
//! point too: states (previous cell, cell, flag), O(m * cells^3), small maps.

use std::sync::Arc;
use std::time::Instant;

use crate::geometry::Point;
use crate::map::{Cell, Map, Mode, Smoothness};
use crate::objective::{Breakdown, Evaluator, Segments};

/// Largest map (in cells) the exact search takes: it visits cells^2 segments.
pub const MAX_CELLS: usize = 1024;
/// Largest map for the turn smoothness, whose search visits cells^3 steps.
pub const MAX_CELLS_TURN: usize = 256;

/// The best feasible path in cell mode.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimum {
    /// The m waypoint cells.
    pub waypoints: Vec<Cell>,
    /// A decision vector that decodes to them (the cell centres).
    pub z: Vec<f64>,
    pub breakdown: Breakdown,
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OptimumError {
    #[error("the exact optimum is defined in cell mode only (the map's mode is {0})")]
    NotCellMode(Mode),
    #[error("the exact optimum takes maps of at most {MAX_CELLS} cells; this one has {0}")]
    TooLarge(usize),
    #[error(
        "with the turn smoothness the exact optimum takes maps of at most {MAX_CELLS_TURN} cells; this one has {0}"
    )]
    TooLargeForTurn(usize),
    #[error("the exact optimum did not finish before its deadline")]
    TimeLimit,
}

/// True if `a` and `b` pose the same exact-optimum problem: the same grid,
/// obstacles, start, target, weights, waypoint count and mode. Solver
/// settings, the ranking, names and events do not change the optimum.
pub fn same_problem(a: &Map, b: &Map) -> bool {
    a.width() == b.width()
        && a.height() == b.height()
        && a.start == b.start
        && a.target == b.target
        && a.objective == b.objective
        && a.planner.waypoints == b.planner.waypoints
        && a.planner.mode == b.planner.mode
        && a.obstacles().eq(b.obstacles())
}

/// True once `deadline` has passed (checked every few thousand steps).
fn late(deadline: Option<Instant>) -> bool {
    deadline.is_some_and(|d| Instant::now() >= d)
}

/// What both searches start from: an evaluator, the weights, the cell count,
/// m, the free cells and the indices (row * width + col) of start and target.
struct Setup {
    ev: Evaluator,
    w: crate::map::Weights,
    n: usize,
    m: usize,
    free: Vec<usize>,
    start: usize,
    target: usize,
}

impl Setup {
    fn new(map: &Map, segments: Arc<Segments>, from: Point) -> Self {
        let n = map.cells();
        let index = |c: Cell| c.row * map.width() + c.col;
        let mut ev = Evaluator::with_segments(map, segments);
        ev.set_start(from);
        Setup {
            ev,
            w: map.objective,
            n,
            m: map.planner.waypoints,
            free: (0..n).filter(|&i| map.is_free(map.cell_at(i))).collect(),
            start: index(map.cell_of_point(&from)),
            target: index(map.target),
        }
    }
}

impl Optimum {
    /// The optimum through these waypoint cells, with its breakdown.
    fn of(ev: &mut Evaluator, waypoints: Vec<Cell>) -> Self {
        let z: Vec<f64> = waypoints
            .iter()
            .flat_map(|c| [c.col as f64 + 0.5, c.row as f64 + 0.5])
            .collect();
        let breakdown = ev.breakdown(&z);
        Optimum {
            waypoints,
            z,
            breakdown,
        }
    }
}

/// The minimum of the objective over every m-tuple of free cells, among the
/// feasible paths; `Ok(None)` when no feasible path exists.
pub fn exact(map: &Map) -> Result<Option<Optimum>, OptimumError> {
    exact_until(map, None)
}

/// [`exact`] that gives up with [`OptimumError::TimeLimit`] once `deadline`
/// has passed.
pub fn exact_until(map: &Map, deadline: Option<Instant>) -> Result<Option<Optimum>, OptimumError> {
    exact_with(map, Segments::of(map), deadline)
}

/// [`exact_until`] on the segment geometry `segments` of `map`, shared with
/// the solvers that plan on it.
pub fn exact_with(
    map: &Map,
    segments: Arc<Segments>,
    deadline: Option<Instant>,
) -> Result<Option<Optimum>, OptimumError> {
    exact_from(map, segments, map.center(map.start), deadline)
}

/// Whether the exact search takes `map`: cell mode, at most [`MAX_CELLS`]
/// cells, and at most [`MAX_CELLS_TURN`] with the turn smoothness; the
/// error says why not.
pub fn defined_for(map: &Map) -> Result<(), OptimumError> {
    if map.planner.mode != Mode::Cell {
        return Err(OptimumError::NotCellMode(map.planner.mode));
    }
    if map.cells() > MAX_CELLS {
        return Err(OptimumError::TooLarge(map.cells()));
    }
    if map.objective.smoothness == Smoothness::Turn && map.cells() > MAX_CELLS_TURN {
        return Err(OptimumError::TooLargeForTurn(map.cells()));
    }
    Ok(())
}

/// [`exact_with`] with the paths starting at the point `from` (any point of
/// the map, not necessarily a cell centre): a drive's reference replanning
/// from wherever the robot is (docs/model.md, drives).
pub fn exact_from(
    map: &Map,
    segments: Arc<Segments>,
    from: Point,
    deadline: Option<Instant>,
) -> Result<Option<Optimum>, OptimumError> {
    defined_for(map)?;
    if map.objective.smoothness == Smoothness::Turn {
        return exact_turn(map, segments, from, deadline);
    }
    let Setup {
        mut ev,
        w,
        n,
        m,
        free,
        start,
        target,
    } = Setup::new(map, segments, from);

    // cost[flag][cell] of the best partial path ending at `cell` after the
    // current layer; parent[layer][flag][cell] = (previous cell, its flag).
    // The first layer leaves the start point, which may lie off the cell
    // centres: its segments come from the evaluator. Every later step is
    // between cell centres: its length and heading depend only on the
    // offset between the cells, and whether it crosses or comes close is
    // looked up in `pairs`, filled as the search needs it.
    const NONE: usize = usize::MAX;
    let mut cost = [vec![f64::INFINITY; n], vec![f64::INFINITY; n]];
    let mut parents: Vec<[Vec<(usize, usize)>; 2]> = Vec::with_capacity(m);
    if late(deadline) {
        return Err(OptimumError::TimeLimit);
    }
    if m == 0 {
        cost[0][start] = 0.0;
    } else {
        let mut parent = [vec![(NONE, 0); n], vec![(NONE, 0); n]];
        for &b in &free {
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
        parents.push(parent);
    }
    let steps = Steps::new(map, &w);
    let mut pairs = Pairs::new(n);
    let safety = w.gamma * w.c;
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
    let to_target: Vec<f64> = (0..n).map(|b| steps.of(b, target).0).collect();
    let mut bound = f64::INFINITY;
    // Each later layer relaxes from every reached state (a, fa). A state
    // (f, b) keeps the cheapest step into it, and among equal ones the one
    // from the first source in the order (flag, cell): flag 0 before
    // flag 1, each in cell order.
    let order = |a: usize, fa: usize| fa * n + a;
    for _ in 1..m {
        bound = bound.min(completed(
            &ev, &mut pairs, &steps, &free, &cost, target, safety,
        ));
        let limit = bound + 1e-9 * bound.abs().max(1.0);
        let needs = |c: f64, b: usize, fa: usize| {
            c + to_target[b] + if fa == 1 { safety } else { 0.0 } <= limit
        };
        let mut next = [vec![f64::INFINITY; n], vec![f64::INFINITY; n]];
        let mut parent = [vec![(NONE, 0); n], vec![(NONE, 0); n]];
        for (i, &a) in free.iter().enumerate() {
            if i % 64 == 0 && late(deadline) {
                return Err(OptimumError::TimeLimit);
            }
            let base = [cost[0][a], cost[1][a]];
            let live = [0, 1].map(|fa| base[fa].is_finite() && needs(base[fa], a, fa));
            if !live[0] && !live[1] {
                continue;
            }
            for &b in &free {
                let (al, bh) = steps.of(a, b);
                let c = [base[0] + al + bh, base[1] + al + bh];
                let take = [0, 1].map(|fa| live[fa] && needs(c[fa], b, fa));
                if !take[0] && !take[1] {
                    continue;
                }
                let flags = pairs.get(&ev, a, b);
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
        cost = next;
        parents.push(parent);
    }
    let mut best: Option<(f64, usize, usize)> = None;
    let ends = if m == 0 { vec![start] } else { free.clone() };
    for (fa, cost) in cost.iter().enumerate() {
        for &a in &ends {
            if !cost[a].is_finite() {
                continue;
            }
            let flags = pairs.get(&ev, a, target);
            if flags & CROSSES != 0 {
                continue;
            }
            let f = fa | usize::from(flags & CLOSE != 0);
            let (al, bh) = steps.of(a, target);
            let total = cost[a] + al + bh + if f == 1 { safety } else { 0.0 };
            if best.is_none_or(|(b, _, _)| total < b) {
                best = Some((total, a, fa));
            }
        }
    }
    let Some((_, mut cell, mut flag)) = best else {
        return Ok(None);
    };
    let mut waypoints = vec![Cell::new(0, 0); m];
    for layer in (0..m).rev() {
        waypoints[layer] = map.cell_at(cell);
        (cell, flag) = parents[layer][flag][cell];
    }
    Ok(Some(Optimum::of(&mut ev, waypoints)))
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
    fn new(map: &Map, w: &crate::map::Weights) -> Self {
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

/// The exact optimum with the turn smoothness: the turn at a point depends
/// on the previous distinct point too, so the states are (previous distinct
/// cell, cell, close flag) and the search is O(m * cells^3). A zero-length
/// segment keeps the state (it turns nothing) but may still be close.
fn exact_turn(
    map: &Map,
    segments: Arc<Segments>,
    from: Point,
    deadline: Option<Instant>,
) -> Result<Option<Optimum>, OptimumError> {
    let Setup {
        mut ev,
        w,
        n,
        m,
        free,
        start,
        target,
    } = Setup::new(map, segments, from);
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
            crate::geometry::turn_angle(&u, &v)
        };
        Some((key(cur, next, f), w.alpha * seg.length + w.beta * turn))
    };
    for layer in 0..m {
        let mut next_cost = vec![f64::INFINITY; states];
        let mut parent = vec![NONE; states];
        for (i, &s) in live.iter().enumerate() {
            if i % 64 == 0 && late(deadline) {
                return Err(OptimumError::TimeLimit);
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A random small map with about `density` of its cells blocked.
    fn random_map(seed: u64, w: usize, h: usize, density: f64) -> Map {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut map = Map::new(w, h).unwrap();
        for i in 0..map.cells() {
            let c = map.cell_at(i);
            if rng.random::<f64>() < density {
                map.set_obstacle(c, true);
            }
        }
        map
    }

    /// Minimum objective over all m-tuples of free cells, and whether the
    /// minimizer is feasible.
    fn brute_force(map: &Map) -> (f64, bool) {
        let mut ev = Evaluator::new(map);
        let free: Vec<Cell> = (0..map.cells())
            .map(|i| map.cell_at(i))
            .filter(|c| map.is_free(*c))
            .collect();
        let m = map.planner.waypoints;
        let mut idx = vec![0usize; m];
        let mut best = (f64::INFINITY, false);
        loop {
            let z: Vec<f64> = idx
                .iter()
                .flat_map(|&i| [free[i].col as f64 + 0.5, free[i].row as f64 + 0.5])
                .collect();
            let b = ev.breakdown(&z);
            if b.objective < best.0 {
                best = (b.objective, b.feasible);
            }
            // Next tuple.
            let mut k = 0;
            while k < m {
                idx[k] += 1;
                if idx[k] < free.len() {
                    break;
                }
                idx[k] = 0;
                k += 1;
            }
            if k == m {
                return best;
            }
        }
    }

    #[test]
    fn layered_search_agrees_with_brute_force() {
        let mut compared = 0;
        for seed in 1..=12 {
            for m in [1, 2] {
                let mut map = random_map(seed, 5 + (seed as usize % 2), 5, 0.25);
                map.planner.waypoints = m;
                // Vary the safety margin so both flag states matter.
                map.objective.k = [0.0, 0.5, 1.2][seed as usize % 3];
                let (bf, bf_feasible) = brute_force(&map);
                match exact(&map).unwrap() {
                    Some(opt) => {
                        assert!(
                            bf_feasible,
                            "seed {seed} m {m}: brute force found no feasible path"
                        );
                        assert!(
                            (opt.breakdown.objective - bf).abs() < 1e-9,
                            "seed {seed} m {m}: layered {} vs brute {bf}",
                            opt.breakdown.objective
                        );
                        assert!(opt.breakdown.feasible);
                        compared += 1;
                    }
                    None => assert!(!bf_feasible, "seed {seed} m {m}: layered found nothing"),
                }
            }
        }
        assert!(compared >= 12, "only {compared} maps had a feasible path");
    }

    #[test]
    fn no_feasible_path_is_reported() {
        // A wall across the whole map.
        let mut map = Map::new(5, 5).unwrap();
        for col in 0..5 {
            map.set_obstacle(Cell::new(col, 2), true);
        }
        assert_eq!(exact(&map).unwrap(), None);
    }

    #[test]
    fn turn_search_agrees_with_brute_force() {
        let mut compared = 0;
        for seed in 1..=10 {
            for m in [1, 2] {
                let mut map = random_map(100 + seed, 4 + (seed as usize % 2), 4, 0.25);
                map.planner.waypoints = m;
                map.objective.smoothness = Smoothness::Turn;
                map.objective.k = [0.0, 0.5, 0.8][seed as usize % 3];
                let (bf, bf_feasible) = brute_force(&map);
                match exact(&map).unwrap() {
                    Some(opt) => {
                        assert!(bf_feasible);
                        assert!(
                            (opt.breakdown.objective - bf).abs() < 1e-9,
                            "seed {seed} m {m}: turn search {} vs brute {bf}",
                            opt.breakdown.objective
                        );
                        compared += 1;
                    }
                    None => assert!(!bf_feasible),
                }
            }
        }
        assert!(compared >= 10, "only {compared} maps had a feasible path");
    }

    #[test]
    fn refuses_continuous_mode_and_large_maps() {
        let mut map = Map::new(4, 4).unwrap();
        map.planner.mode = Mode::Continuous;
        assert_eq!(
            exact(&map),
            Err(OptimumError::NotCellMode(Mode::Continuous))
        );
        let mut big = Map::new(20, 20).unwrap();
        big.objective.smoothness = Smoothness::Turn;
        assert_eq!(exact(&big), Err(OptimumError::TooLargeForTurn(400)));
        let big = Map::new(40, 30).unwrap();
        assert_eq!(exact(&big), Err(OptimumError::TooLarge(1200)));
    }
}
