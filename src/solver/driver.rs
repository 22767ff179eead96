//! The loop that runs any solver one iteration at a time (as argmin's executor does):
//! the budget, the cancel flag, the observer, the stop reason and the trace
//! live here, so that a solver only knows how to take one step.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use rand_chacha::ChaCha8Rng;
use rustc_hash::FxHashMap;

use super::{Candidates, Iteration, Observer, Problem, Stop, TracePoint};
use super::{Cost, Ranking};

/// One of the paper's solvers, as the driver sees it.
///
/// `start` evaluates the initial point(s) (iteration 0); each `step` is one
/// iteration (a poll, a generation, a swarm move) and returns the solver's
/// own reason to stop, if it has one.
pub trait Solver {
    fn start(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng);
    fn step(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng) -> Option<Stop>;
    /// Best decision vector so far and its cost.
    fn best(&self) -> (&[f64], Cost);
    /// What the solver looks at now, for observers.
    fn candidates(&self) -> Candidates<'_>;
    /// Iteration and evaluation limits when the budget leaves them open.
    fn default_limits(&self, dim: usize) -> (usize, usize);
}

/// A problem that counts its evaluations and refuses any beyond a limit.
///
/// A refused evaluation costs infinitely much (it never becomes a best) and
/// marks the problem exhausted, so the driver stops after that iteration:
/// a run never evaluates more than `max_evaluations` vectors.
///
/// When the cost is constant on unit cells (cell mode) it remembers the cost
/// of every cell tuple it has seen: a vector in an already evaluated tuple
/// of cells is answered from memory and is not counted as an evaluation.
pub struct Counted<'a> {
    inner: &'a mut dyn Problem,
    evaluations: usize,
    limit: usize,
    exhausted: bool,
    memo: Option<Memo>,
}

/// Costs by cell tuple, the tuple packed into one integer in mixed radix.
struct Memo {
    seen: FxHashMap<u128, Cost>,
    /// Per coordinate: the first cell, the last cell and the number of cells.
    axes: Vec<(f64, f64, u128)>,
    key: u128,
    /// Every key fits in 64 bits.
    narrow: bool,
    /// Every axis starts at 0 (its first cell is [0, 1)).
    zero_based: bool,
}

impl Memo {
    /// A memo for a cell-constant problem whose tuples fit in 128 bits.
    fn new(lower: &[f64], upper: &[f64]) -> Option<Memo> {
        let mut axes = Vec::with_capacity(lower.len());
        let mut product: u128 = 1;
        for (l, h) in lower.iter().zip(upper) {
            let (first, last) = (floor(*l), floor((h - 1.0).max(*l)));
            let cells = last - first + 1.0;
            if !(1.0..=1e9).contains(&cells) {
                return None;
            }
            product = product.checked_mul(cells as u128)?;
            axes.push((first, last, cells as u128));
        }
        let mut seen = FxHashMap::default();
        seen.reserve(4096);
        Some(Memo {
            seen,
            key: 0,
            narrow: product <= u64::MAX as u128,
            zero_based: axes.iter().all(|a| a.0 == 0.0),
            axes,
        })
    }
}

impl<'a> Counted<'a> {
    pub fn new(inner: &'a mut dyn Problem, limit: usize) -> Self {
        let memo = if inner.cell_constant() {
            Memo::new(inner.lower(), inner.upper())
        } else {
            None
        };
        Counted {
            inner,
            evaluations: 0,
            limit,
            exhausted: false,
            memo,
        }
    }

    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// True once an evaluation was refused or the limit is reached.
    pub fn exhausted(&self) -> bool {
        self.exhausted || self.evaluations >= self.limit
    }

    /// Evaluations still allowed.
    pub fn remaining(&self) -> usize {
        self.limit.saturating_sub(self.evaluations)
    }
}

/// The cost given to an evaluation beyond the budget.
pub const REFUSED: Cost = Cost {
    objective: f64::INFINITY,
    violation: f64::INFINITY,
};

/// Single-waypoint moves ([`super::WaypointMoves`]) through the counter:
/// every probe is one evaluation (probes skip the tuple memory) and none is
/// made beyond the limit.
impl Counted<'_> {
    /// Makes `z` the current point of the inner problem's moves; None if it
    /// has none. Not counted: the caller already knows the cost of `z`.
    pub fn load_moves(&mut self, z: &[f64]) -> Option<Cost> {
        self.inner.waypoint_moves().map(|m| m.load(z))
    }

    /// The cost of the current point with `waypoint` at (x, y); with
    /// `free_only`, None (not counted) when (x, y) is inside an obstacle.
    pub fn probe(&mut self, waypoint: usize, x: f64, y: f64, free_only: bool) -> Option<Cost> {
        if self.evaluations >= self.limit {
            self.exhausted = true;
            return Some(REFUSED);
        }
        let c = self
            .inner
            .waypoint_moves()?
            .probe(waypoint, x, y, free_only)?;
        self.evaluations += 1;
        Some(c)
    }

    /// Whether the inner problem offers single-waypoint moves (where the
    /// local descents run).
    pub fn has_moves(&mut self) -> bool {
        self.inner.waypoint_moves().is_some()
    }

    /// The packed cells of the current point of the moves.
    pub fn moves_key(&mut self) -> Option<u64> {
        self.inner.waypoint_moves()?.key()
    }

    /// Makes the last probe the current point.
    pub fn commit(&mut self) {
        if let Some(m) = self.inner.waypoint_moves() {
            m.commit();
        }
    }
}

impl Problem for Counted<'_> {
    fn lower(&self) -> &[f64] {
        self.inner.lower()
    }
    fn upper(&self) -> &[f64] {
        self.inner.upper()
    }
    fn cost(&mut self, z: &[f64]) -> Cost {
        if let Some(memo) = &mut self.memo {
            let cell = |x: &f64, first: f64, last: f64| {
                let v = if x.is_nan() { first } else { floor(*x) };
                (v.clamp(first, last) - first) as u64
            };
            let key = if memo.narrow && memo.zero_based {
                // Every axis starts at cell 0: `as u64` truncates (floor for
                // x >= 0) and saturates negatives and NaN to 0, as above.
                let mut key: u64 = 0;
                for (x, &(_, _, cells)) in z.iter().zip(&memo.axes) {
                    let cells = cells as u64;
                    key = key * cells + (*x as u64).min(cells - 1);
                }
                key as u128
            } else if memo.narrow {
                // The same number in 64-bit arithmetic (cheaper).
                let mut key: u64 = 0;
                for (x, &(first, last, cells)) in z.iter().zip(&memo.axes) {
                    key = key * cells as u64 + cell(x, first, last);
                }
                key as u128
            } else {
                let mut key: u128 = 0;
                for (x, &(first, last, cells)) in z.iter().zip(&memo.axes) {
                    key = key * cells + cell(x, first, last) as u128;
                }
                key
            };
            memo.key = key;
            if let Some(c) = memo.seen.get(&key) {
                return *c;
            }
        }
        if self.evaluations >= self.limit {
            self.exhausted = true;
            return REFUSED;
        }
        self.evaluations += 1;
        let c = self.inner.cost(z);
        if let Some(memo) = &mut self.memo {
            memo.seen.insert(memo.key, c);
        }
        c
    }
    fn cell_constant(&self) -> bool {
        self.inner.cell_constant()
    }
}

/// Limits of one run, after the solver's defaults are filled in.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    pub max_iterations: usize,
    pub max_evaluations: usize,
    pub time_limit: Option<Duration>,
}

/// What the driver returns.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub best: Vec<f64>,
    pub cost: Cost,
    pub iterations: usize,
    pub evaluations: usize,
    pub elapsed: Duration,
    pub stop: Stop,
    pub trace: Vec<TracePoint>,
}

/// Run `solver` on `problem` until it stops, a limit is reached or `cancel`
/// is set (checked before every iteration). The observer sees iteration 0
/// (the initial candidates) and every iteration after it.
pub fn drive(
    solver: &mut dyn Solver,
    problem: &mut dyn Problem,
    budget: &super::Budget,
    cancel: Option<&AtomicBool>,
    observer: &mut dyn Observer,
    rng: &mut ChaCha8Rng,
) -> Outcome {
    let clock = Instant::now();
    let (def_iter, def_eval) = solver.default_limits(problem.dim());
    let limits = Limits {
        max_iterations: budget.max_iterations.unwrap_or(def_iter),
        max_evaluations: budget.max_evaluations.unwrap_or(def_eval),
        time_limit: budget.time_limit,
    };
    let mut counted = Counted::new(problem, limits.max_evaluations);
    let mut trace = Vec::new();
    let mut iteration = 0;
    solver.start(&mut counted, rng);
    report(solver, &counted, iteration, observer, &mut trace);
    let stop = loop {
        if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            break Stop::Cancelled;
        }
        if counted.exhausted() {
            break Stop::MaxEvaluations;
        }
        if iteration >= limits.max_iterations {
            break Stop::MaxIterations;
        }
        if limits.time_limit.is_some_and(|t| clock.elapsed() >= t) {
            break Stop::TimeLimit;
        }
        let own = solver.step(&mut counted, rng);
        iteration += 1;
        report(solver, &counted, iteration, observer, &mut trace);
        if let Some(stop) = own {
            break stop;
        }
    };
    let (best, cost) = solver.best();
    Outcome {
        best: best.to_vec(),
        cost,
        iterations: iteration,
        evaluations: counted.evaluations(),
        elapsed: clock.elapsed(),
        stop,
        trace,
    }
}

fn report(
    solver: &dyn Solver,
    counted: &Counted<'_>,
    iteration: usize,
    observer: &mut dyn Observer,
    trace: &mut Vec<TracePoint>,
) {
    let (best, best_cost) = solver.best();
    trace.push(TracePoint {
        iteration,
        evaluations: counted.evaluations(),
        best: best_cost.objective,
    });
    observer.observe(&Iteration {
        iteration,
        evaluations: counted.evaluations(),
        best,
        best_cost,
        candidates: solver.candidates(),
    });
}

/// The best of what a solver has evaluated, under a ranking.
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_floor_matches_floor() {
        for x in [
            -2.5, -1.0, -0.5, -0.0, 0.0, 0.3, 1.0, 9.999, 10.0, 1e17, -1e17,
        ] {
            assert_eq!(floor(x), x.floor(), "{x}");
        }
    }
}

#[derive(Clone, Debug)]
pub struct Incumbent {
    pub z: Vec<f64>,
    pub cost: Cost,
    ranking: Ranking,
}

impl Incumbent {
    pub fn new(dim: usize, ranking: Ranking) -> Self {
        Incumbent {
            z: vec![0.0; dim],
            cost: super::driver::REFUSED,
            ranking,
        }
    }

    /// Keep `z` if it ranks strictly before the incumbent; true if kept.
    pub fn offer(&mut self, z: &[f64], cost: Cost) -> bool {
        if cost.better(&self.cost, self.ranking) {
            self.z.copy_from_slice(z);
            self.cost = cost;
            true
        } else {
            false
        }
    }
}

/// floor() without a libm call (exact for |x| < 2^52, and on the bounds
/// the solvers use).
#[inline]
pub(crate) fn floor(x: f64) -> f64 {
    if x.abs() >= 4_503_599_627_370_496.0 {
        return x.floor();
    }
    let t = x as i64 as f64;
    if t > x { t - 1.0 } else { t }
}

/// Snap a vector to the centres of the unit cells of its coordinates (for
/// problems whose cost is constant on each cell, docs/model.md, paths and the decision vector).
pub fn snap_to_cells(z: &mut [f64], lower: &[f64], upper: &[f64]) {
    for ((x, lo), hi) in z.iter_mut().zip(lower).zip(upper) {
        let top = (hi - 1.0).max(*lo);
        let v = if x.is_finite() { *x } else { *lo };
        *x = v.floor().clamp(lo.floor(), top.floor()) + 0.5;
    }
}

/// Clamp a vector into the box, mapping NaN to the lower bound.
pub fn clamp_into(z: &mut [f64], lower: &[f64], upper: &[f64]) {
    for ((x, lo), hi) in z.iter_mut().zip(lower).zip(upper) {
        *x = if x.is_nan() { *lo } else { x.clamp(*lo, *hi) };
    }
}
