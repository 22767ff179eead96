//! The loop that runs any solver one iteration at a time (as argmin's
//! executor does): the limits, the cancel flag and the deadline, the
//! observer, the stop reason, the trace and the clock live here, so that a
//! solver only knows how to take one step. A run may have phases (a global
//! search, then a pattern search; a search of the cell centres, then a
//! continuous refinement): they share one executor, so the evaluation
//! count, the trace, the clock and the iteration numbers the observer sees
//! run on from one phase to the next.

use std::time::{Duration, Instant};

use rand_chacha::ChaCha8Rng;

use super::counted::Counted;
use super::{Candidates, Cost, Iteration, Observer, Problem, RunConfig, Stop, TracePoint};

/// One of the paper's solvers, as the executor sees it.
///
/// `start` evaluates the initial point(s) (iteration 0); each `step` is one
/// iteration (a poll, a generation, a swarm move) and returns the solver's
/// own reason to stop, if it has one. The best point so far is not the
/// solver's to keep: the [`Counted`] problem sees every evaluation and
/// holds it ([`Counted::best`]); the ranking is the problem's
/// ([`Problem::ranking`]).
pub trait Solver {
    fn start(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng);
    fn step(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng) -> Option<Stop>;
    /// What the solver looks at now, for observers.
    fn candidates(&self) -> Candidates<'_>;
    /// Iteration and evaluation limits when the configuration leaves them
    /// open.
    fn default_limits(&self, dim: usize) -> (usize, usize);
}

/// What a run ends with.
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

/// Run `solver` on `problem` until it stops, a limit is reached, the
/// deadline passes or the cancel flag is set. The observer sees iteration 0
/// (the initial candidates) and every iteration after it.
pub fn execute(
    solver: &mut dyn Solver,
    problem: &mut dyn Problem,
    config: &RunConfig,
    observer: &mut dyn Observer,
    rng: &mut ChaCha8Rng,
) -> Outcome {
    let mut executor = Executor::new(problem, config, observer);
    let until = executor.limits_for(solver);
    let stop = executor.phase(solver, until, rng);
    executor.finish(stop)
}

/// One run of one or more solvers in a row (phases) over counted problems.
pub struct Executor<'p, 'o> {
    counted: Counted<'p>,
    /// The run's own limits, where its configuration sets them.
    max_iterations: Option<usize>,
    max_evaluations: Option<usize>,
    observer: &'o mut dyn Observer,
    clock: Instant,
    trace: Vec<TracePoint>,
    iteration: usize,
}

impl<'p, 'o> Executor<'p, 'o> {
    /// A run on `problem` held by `config`; its clock starts now.
    pub fn new(
        problem: &'p mut dyn Problem,
        config: &RunConfig,
        observer: &'o mut dyn Observer,
    ) -> Self {
        let mut counted = Counted::new(problem, config.max_evaluations.unwrap_or(usize::MAX));
        counted.watch(config.cancel.clone(), config.deadline);
        Executor {
            counted,
            max_iterations: config.max_iterations,
            max_evaluations: config.max_evaluations,
            observer,
            clock: Instant::now(),
            trace: Vec::new(),
            iteration: 0,
        }
    }

    /// This run, its clock started at `began` (work done for the run before
    /// the executor was made counts in its time).
    pub fn since(mut self, began: Instant) -> Self {
        self.clock = began;
        self
    }

    /// The best point of the current phase's problem and its cost.
    pub fn best(&self) -> (&[f64], Cost) {
        self.counted.best()
    }

    pub fn iterations(&self) -> usize {
        self.iteration
    }

    pub fn evaluations(&self) -> usize {
        self.counted.evaluations()
    }

    /// The totals (iterations, evaluations) that a phase of `solver`
    /// beginning now may reach: the run's limits where its configuration
    /// sets them, else what has been spent plus the solver's own limits.
    pub fn limits_for(&self, solver: &dyn Solver) -> (usize, usize) {
        self.limits_with(solver.default_limits(self.counted.dim()))
    }

    /// [`Executor::limits_for`] a phase whose own limits are
    /// (`iterations`, `evaluations`).
    pub fn limits_with(&self, (iterations, evaluations): (usize, usize)) -> (usize, usize) {
        (
            self.max_iterations
                .unwrap_or(self.iteration.saturating_add(iterations)),
            self.max_evaluations
                .unwrap_or(self.evaluations().saturating_add(evaluations)),
        )
    }

    /// Why the run must end now, if it must: the cancel flag, the
    /// deadline, or a limit of the run's configuration. A phase that ended
    /// at its own limits leaves the run open for the next one.
    pub fn spent(&mut self) -> Option<Stop> {
        if let Some(stop) = self.counted.look() {
            return Some(stop);
        }
        if self
            .max_evaluations
            .is_some_and(|n| self.evaluations() >= n)
        {
            return Some(Stop::MaxEvaluations);
        }
        if self.max_iterations.is_some_and(|n| self.iteration >= n) {
            return Some(Stop::MaxIterations);
        }
        None
    }

    /// Go on with `problem` (over the same variables) for the next phase:
    /// the count of evaluations, the trace, the clock and the iterations
    /// run on; the best point starts anew (see [`Counted`]).
    pub fn switch_to(&mut self, problem: &'p mut dyn Problem) {
        self.counted.switch_to(problem);
    }

    /// [`Executor::switch_to`] the same problem: the next phase starts
    /// with a best point of its own.
    pub fn renew(&mut self) {
        self.counted.renew();
    }

    /// One phase: `solver`'s start (reported as an iteration), then its
    /// iterations until it stops by itself, the run's totals reach `until`
    /// (iterations, evaluations), or the run must end. The reason.
    pub fn phase(
        &mut self,
        solver: &mut dyn Solver,
        until: (usize, usize),
        rng: &mut ChaCha8Rng,
    ) -> Stop {
        self.counted.set_limit(until.1);
        solver.start(&mut self.counted, rng);
        self.report(solver);
        loop {
            if let Some(stop) = self.counted.look() {
                return stop;
            }
            if self.counted.exhausted() {
                return Stop::MaxEvaluations;
            }
            if self.iteration >= until.0 {
                return Stop::MaxIterations;
            }
            let own = solver.step(&mut self.counted, rng);
            self.iteration += 1;
            self.report(solver);
            if let Some(stop) = own {
                return stop;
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
