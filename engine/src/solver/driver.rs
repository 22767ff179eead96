//! The loop that runs any solver one iteration at a time (as argmin's
//! executor does): the budget, the cancel flag, the observer, the stop
//! reason, the trace and the best point so far live here, so that a solver
//! only knows how to take one step.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use rand_chacha::ChaCha8Rng;

use super::memo::CellMemo;
use super::{Budget, Candidates, Iteration, Observer, Problem, Stop, TracePoint};
use super::{Cost, Ranking};

/// One of the paper's solvers, as the driver sees it.
///
/// `start` evaluates the initial point(s) (iteration 0); each `step` is one
/// iteration (a poll, a generation, a swarm move) and returns the solver's
/// own reason to stop, if it has one. The best point so far is not the
/// solver's to keep: the [`Counted`] problem sees every evaluation and
/// holds it ([`Counted::best`]).
pub trait Solver {
    fn start(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng);
    fn step(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng) -> Option<Stop>;
    /// What the solver looks at now, for observers.
    fn candidates(&self) -> Candidates<'_>;
    /// Iteration and evaluation limits when the budget leaves them open.
    fn default_limits(&self, dim: usize) -> (usize, usize);
}

/// The problem as a solver sees it during a run: it counts evaluations,
/// refuses any beyond a limit, and keeps the best point evaluated so far.
///
/// A refused evaluation costs infinitely much (it never becomes a best) and
/// marks the problem exhausted, so the driver stops after that iteration:
/// a run never evaluates more than `max_evaluations` vectors.
///
/// When the cost is constant on unit cells (cell mode), a vector in a tuple
/// of cells already evaluated is answered from a [`CellMemo`] and is not
/// counted as an evaluation. Single-waypoint moves go through [`Moves`].
pub struct Counted<'a> {
    inner: &'a mut dyn Problem,
    evaluations: usize,
    limit: usize,
    exhausted: bool,
    memo: Option<CellMemo>,
    best: Incumbent,
    /// The current point of the waypoint moves, and the last probe.
    moves_at: Vec<f64>,
    probed: (usize, f64, f64),
}

impl<'a> Counted<'a> {
    /// `inner` with at most `limit` evaluations; the best is the first
    /// evaluated point that no later one ranks strictly before.
    pub fn new(inner: &'a mut dyn Problem, limit: usize, ranking: Ranking) -> Self {
        let memo = if inner.cell_constant() {
            CellMemo::new(inner.lower(), inner.upper())
        } else {
            None
        };
        let dim = inner.dim();
        Counted {
            inner,
            evaluations: 0,
            limit,
            exhausted: false,
            memo,
            best: Incumbent::new(dim, ranking),
            moves_at: Vec::new(),
            probed: (0, 0.0, 0.0),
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

    /// The best point evaluated so far and its cost ([`REFUSED`] before the
    /// first evaluation).
    pub fn best(&self) -> (&[f64], Cost) {
        (&self.best.z, self.best.cost)
    }

    /// The ranking the best is kept under.
    pub fn ranking(&self) -> Ranking {
        self.best.ranking
    }

    /// Counts one evaluation; false (and exhausted) at the limit.
    fn admit(&mut self) -> bool {
        if self.evaluations >= self.limit {
            self.exhausted = true;
            false
        } else {
            self.evaluations += 1;
            true
        }
    }

    /// Single-waypoint moves from `z`, if the inner problem offers them;
    /// `z`'s cost is not counted (the caller already knows it).
    pub(crate) fn moves(&mut self, z: &[f64]) -> Option<Moves<'_, 'a>> {
        self.inner.waypoint_moves()?.load(z);
        self.moves_at.clear();
        self.moves_at.extend_from_slice(z);
        Some(Moves { counted: self })
    }

    /// Whether the inner problem offers single-waypoint moves (where the
    /// local descents run).
    pub fn has_moves(&mut self) -> bool {
        self.inner.waypoint_moves().is_some()
    }
}

/// The cost given to an evaluation beyond the budget.
pub const REFUSED: Cost = Cost {
    objective: f64::INFINITY,
    violation: f64::INFINITY,
};

/// Single-waypoint moves ([`super::WaypointMoves`]) from a current point,
/// through the counter: every probe is one evaluation (probes skip the
/// tuple memory), none is made beyond the limit, and a probe better than
/// the best becomes the best.
pub(crate) struct Moves<'c, 'a> {
    counted: &'c mut Counted<'a>,
}

impl Moves<'_, '_> {
    /// The cost of the current point with `waypoint` at (x, y); with
    /// `free_only`, None (not counted) when (x, y) is inside an obstacle.
    pub(crate) fn probe(
        &mut self,
        waypoint: usize,
        x: f64,
        y: f64,
        free_only: bool,
    ) -> Option<Cost> {
        let c = &mut *self.counted;
        if c.evaluations >= c.limit {
            c.exhausted = true;
            return Some(REFUSED);
        }
        let cost = c.inner.waypoint_moves()?.probe(waypoint, x, y, free_only)?;
        c.evaluations += 1;
        c.probed = (waypoint, x, y);
        if cost.better(&c.best.cost, c.best.ranking) {
            c.best.z.copy_from_slice(&c.moves_at);
            place(&mut c.best.z, waypoint, x, y);
            c.best.cost = cost;
        }
        Some(cost)
    }

    /// Makes the last probe the current point.
    pub(crate) fn commit(&mut self) {
        let c = &mut *self.counted;
        if let Some(m) = c.inner.waypoint_moves() {
            m.commit();
            let (w, x, y) = c.probed;
            place(&mut c.moves_at, w, x, y);
        }
    }

    /// A window move ([`super::WaypointMoves::best_within`]) from the
    /// current point `z` (cost `fz`): the best point with every waypoint
    /// within `radius` cells of `z`'s. It counts one evaluation per two
    /// segment lookups (as a probe looks up two) and one for the point it
    /// proposes, and runs only if the budget allows all of them. When that
    /// point ranks before `fz` it becomes the current point and `z` and
    /// `fz` are updated.
    pub(crate) fn window(&mut self, radius: usize, z: &mut [f64], fz: &mut Cost) -> Window {
        let c = &mut *self.counted;
        let left = c.limit.saturating_sub(c.evaluations);
        // Two lookups an evaluation, and one evaluation for the result.
        let max_lookups = left.saturating_sub(1).saturating_mul(2);
        let Some(m) = c.inner.waypoint_moves() else {
            return Window::NotTried;
        };
        let Some((found, lookups)) = m.best_within(radius, max_lookups) else {
            return Window::NotTried;
        };
        let Some(w) = found else {
            c.evaluations += lookups.div_ceil(2);
            return Window::Stays;
        };
        c.evaluations += lookups.div_ceil(2) + 1;
        let cost = m.load(&w);
        c.best.offer(&w, cost);
        if cost.better(fz, c.best.ranking) {
            z.copy_from_slice(&w);
            *fz = cost;
            c.moves_at.copy_from_slice(&w);
            Window::Moved
        } else {
            // Back to the current point (its cost is known: not counted).
            m.load(&c.moves_at);
            Window::Stays
        }
    }

    /// The packed cells of the current point.
    pub(crate) fn key(&mut self) -> Option<u64> {
        self.counted.inner.waypoint_moves()?.key()
    }

    /// True once a probe was refused or the limit is reached.
    pub(crate) fn exhausted(&self) -> bool {
        self.counted.exhausted()
    }
}

/// What a window move did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Window {
    /// A better point of the window is now the current point.
    Moved,
    /// The current point is the best of its window.
    Stays,
    /// Not offered, or over the budget.
    NotTried,
}

/// Puts waypoint `w` of `z` at (x, y) (a lone last coordinate takes x).
fn place(z: &mut [f64], w: usize, x: f64, y: f64) {
    z[2 * w] = x;
    if let Some(v) = z.get_mut(2 * w + 1) {
        *v = y;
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
        let key = self.memo.as_ref().map(|m| m.key(z));
        if let (Some(memo), Some(key)) = (&self.memo, key)
            && let Some(c) = memo.get(key)
        {
            return c;
        }
        if !self.admit() {
            return REFUSED;
        }
        let c = self.inner.cost(z);
        if let (Some(memo), Some(key)) = (&mut self.memo, key) {
            memo.insert(key, c);
        }
        self.best.offer(z, c);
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

impl Limits {
    /// `budget`, with `defaults` (iterations, evaluations) where it is open.
    pub fn new(budget: &Budget, (iterations, evaluations): (usize, usize)) -> Limits {
        Limits {
            max_iterations: budget.max_iterations.unwrap_or(iterations),
            max_evaluations: budget.max_evaluations.unwrap_or(evaluations),
            time_limit: budget.time_limit,
        }
    }
}

/// What a run is held to: its budget, its ranking and a cancel flag
/// (checked before every iteration).
#[derive(Clone, Copy, Debug)]
pub struct Controls<'c> {
    pub budget: Budget,
    pub ranking: Ranking,
    pub cancel: Option<&'c AtomicBool>,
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

/// Run `solver` on `problem` until it stops, a limit is reached or the
/// cancel flag is set. The observer sees iteration 0 (the initial
/// candidates) and every iteration after it.
pub fn drive(
    solver: &mut dyn Solver,
    problem: &mut dyn Problem,
    controls: &Controls<'_>,
    observer: &mut dyn Observer,
    rng: &mut ChaCha8Rng,
) -> Outcome {
    let limits = Limits::new(&controls.budget, solver.default_limits(problem.dim()));
    let mut driver = Driver::new(problem, limits, controls, observer);
    driver.start(solver, rng);
    let stop = driver.run(solver, rng);
    driver.finish(stop)
}

/// How [`Driver::iterate`] ended.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Ended {
    /// A limit of the whole run, or the cancel flag.
    Limit(Stop),
    /// The solver's own reason.
    Solver(Stop),
    /// The phase's own iteration or evaluation limit.
    Phase,
}

/// One run of one or more solvers in a row over one counted problem (the
/// same evaluation count, memory of cells and best): the loop of [`drive`],
/// open so that a run can have phases (a global search, then a local one).
pub struct Driver<'p, 'o> {
    counted: Counted<'p>,
    limits: Limits,
    cancel: Option<&'o AtomicBool>,
    observer: &'o mut dyn Observer,
    clock: Instant,
    trace: Vec<TracePoint>,
    iteration: usize,
}

impl<'p, 'o> Driver<'p, 'o> {
    pub fn new(
        problem: &'p mut dyn Problem,
        limits: Limits,
        controls: &Controls<'o>,
        observer: &'o mut dyn Observer,
    ) -> Self {
        Driver {
            counted: Counted::new(problem, limits.max_evaluations, controls.ranking),
            limits,
            cancel: controls.cancel,
            observer,
            clock: Instant::now(),
            trace: Vec::new(),
            iteration: 0,
        }
    }

    /// The best point so far and its cost.
    pub fn best(&self) -> (&[f64], Cost) {
        self.counted.best()
    }

    /// `solver`'s start (its initial points, not an iteration), reported.
    pub fn start(&mut self, solver: &mut dyn Solver, rng: &mut ChaCha8Rng) {
        solver.start(&mut self.counted, rng);
        self.report(solver);
    }

    /// Iterations of `solver` until it stops or a limit of the run is
    /// reached; the reason.
    pub fn run(&mut self, solver: &mut dyn Solver, rng: &mut ChaCha8Rng) -> Stop {
        match self.iterate(solver, None, rng) {
            Ended::Limit(stop) | Ended::Solver(stop) => stop,
            // Only a phase ends by its own limits.
            Ended::Phase => Stop::MaxIterations,
        }
    }

    /// Iterations of `solver` as one phase of the run: until the solver
    /// stops, this phase has taken `iterations` iterations, or the run
    /// `evaluations` evaluations (None: the phase is over), or a limit of
    /// the whole run ends it (Some, the reason).
    pub fn run_phase(
        &mut self,
        solver: &mut dyn Solver,
        (iterations, evaluations): (usize, usize),
        rng: &mut ChaCha8Rng,
    ) -> Option<Stop> {
        match self.iterate(solver, Some((iterations, evaluations)), rng) {
            Ended::Limit(stop) => Some(stop),
            Ended::Solver(_) | Ended::Phase => None,
        }
    }

    fn iterate(
        &mut self,
        solver: &mut dyn Solver,
        phase: Option<(usize, usize)>,
        rng: &mut ChaCha8Rng,
    ) -> Ended {
        let first = self.iteration;
        loop {
            if self.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                return Ended::Limit(Stop::Cancelled);
            }
            if self.counted.exhausted() {
                return Ended::Limit(Stop::MaxEvaluations);
            }
            if self.iteration >= self.limits.max_iterations {
                return Ended::Limit(Stop::MaxIterations);
            }
            if self
                .limits
                .time_limit
                .is_some_and(|t| self.clock.elapsed() >= t)
            {
                return Ended::Limit(Stop::TimeLimit);
            }
            let own = solver.step(&mut self.counted, rng);
            self.iteration += 1;
            self.report(solver);
            if let Some(stop) = own {
                return Ended::Solver(stop);
            }
            if let Some((iterations, evaluations)) = phase
                && (self.iteration - first >= iterations
                    || self.counted.evaluations() >= evaluations)
            {
                return Ended::Phase;
            }
        }
    }

    /// The run's outcome, stopped for `stop`.
    pub fn finish(self, stop: Stop) -> Outcome {
        let (best, cost) = self.counted.best();
        Outcome {
            best: best.to_vec(),
            cost,
            iterations: self.iteration,
            evaluations: self.counted.evaluations(),
            elapsed: self.clock.elapsed(),
            stop,
            trace: self.trace,
        }
    }

    fn report(&mut self, solver: &dyn Solver) {
        let (best, best_cost) = self.counted.best();
        self.trace.push(TracePoint {
            iteration: self.iteration,
            evaluations: self.counted.evaluations(),
            best: best_cost.objective,
        });
        self.observer.observe(&Iteration {
            iteration: self.iteration,
            evaluations: self.counted.evaluations(),
            best,
            best_cost,
            candidates: solver.candidates(),
        });
    }
}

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

/// The best of what has been evaluated, under a ranking.
#[derive(Clone, Debug)]
struct Incumbent {
    z: Vec<f64>,
    cost: Cost,
    ranking: Ranking,
}

impl Incumbent {
    fn new(dim: usize, ranking: Ranking) -> Self {
        Incumbent {
            z: vec![0.0; dim],
            cost: REFUSED,
            ranking,
        }
    }

    /// Keep `z` if it ranks strictly before the incumbent.
    fn offer(&mut self, z: &[f64], cost: Cost) {
        if cost.better(&self.cost, self.ranking) {
            self.z.copy_from_slice(z);
            self.cost = cost;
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
