//! Planning on a map: binds a map, its objective and one of the solvers
//! (`plan`, `Run`), and runs plans under a deadline (`Watch`).

use std::time::Instant;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::geometry::Point;
use crate::map::Map;
use crate::objective::{Breakdown, Evaluator};
use std::time::Duration;

use crate::solver::{
    Algorithm, Budget, Controls, Genetic, Observer, PatternSearch, PlanOptions, Problem, Solver,
    Stop, Swarm, TracePoint, drive, hybrid,
};

/// The result of one run on a map.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub algorithm: Algorithm,
    /// Best decision vector found.
    pub best: Vec<f64>,
    /// Its section 5 breakdown.
    pub breakdown: Breakdown,
    pub iterations: usize,
    pub evaluations: usize,
    /// The solver's own run time, measured by the engine.
    pub elapsed: Duration,
    pub stop: Stop,
    /// Best objective after each iteration.
    pub trace: Vec<TracePoint>,
}

/// Run `algorithm` on `map` with the map's planner settings
/// (`planner.ps`, `planner.ga`, `planner.pso`, `planner.ranking`).
///
/// Randomness comes only from a `ChaCha8Rng` seeded with `options.seed`: the
/// same map, settings and seed give the same `Run` except `elapsed`. A warm
/// start of the wrong length (another waypoint count) is ignored; a right
/// one becomes PS's initial point, GA's first individual or PSO's first
/// particle, and the run never returns anything ranked worse than it.
pub fn plan(
    map: &Map,
    algorithm: Algorithm,
    options: &PlanOptions,
    observer: &mut dyn Observer,
) -> Run {
    plan_with(&mut Evaluator::new(map), map, algorithm, options, observer)
}

/// [`plan`] with an evaluator made by `Evaluator::new(map)` and kept between
/// runs: in cell mode it caches the geometry of every segment between cell
/// centres it has seen, so later runs on the same map skip that work (the
/// results are the same as with a fresh evaluator). An evaluator made for
/// another map (or other weights, mode or waypoint count) is replaced by a
/// new one for `map` first.
pub fn plan_with(
    ev: &mut Evaluator,
    map: &Map,
    algorithm: Algorithm,
    options: &PlanOptions,
    observer: &mut dyn Observer,
) -> Run {
    plan_from(ev, map, map.center(map.start), algorithm, options, observer)
}

/// [`plan_with`] from the point `start` instead of the start cell's centre:
/// a drive's replanning from wherever the robot is (docs/model.md, drives).
/// The paths are `start`, the map's m waypoints, the target.
pub fn plan_from(
    ev: &mut Evaluator,
    map: &Map,
    start: Point,
    algorithm: Algorithm,
    options: &PlanOptions,
    observer: &mut dyn Observer,
) -> Run {
    if !ev.made_for_any_start(map) {
        *ev = Evaluator::with_segments(map, ev.segments().clone());
    }
    ev.set_start(start);
    let dim = ev.dim();
    let ranking = map.planner.ranking;
    let warm = options
        .warm_start
        .clone()
        .filter(|z| z.len() == dim && z.iter().all(|v| v.is_finite()));
    let mut solver: Box<dyn Solver> = match algorithm {
        Algorithm::Ps => Box::new(PatternSearch::new(
            &map.planner.ps,
            ranking,
            warm.unwrap_or_else(|| straight_line_from(map, start)),
        )),
        Algorithm::Ga => Box::new(Genetic::new(&map.planner.ga, ranking, dim, warm)),
        Algorithm::Pso => Box::new(Swarm::new(&map.planner.pso, ranking, dim, warm)),
    };
    let hybrid = match algorithm {
        Algorithm::Ps => false,
        Algorithm::Ga => map.planner.ga.hybrid,
        Algorithm::Pso => map.planner.pso.hybrid,
    };
    let controls = Controls {
        budget: options.budget,
        ranking,
        cancel: options.cancel.as_deref(),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let out = if hybrid {
        let ps = &map.planner.ps;
        hybrid::drive_hybrid(solver.as_mut(), ps, ev, &controls, observer, &mut rng)
    } else {
        drive(solver.as_mut(), ev, &controls, observer, &mut rng)
    };
    let breakdown = ev.breakdown(&out.best);
    Run {
        algorithm,
        best: out.best,
        breakdown,
        iterations: out.iterations,
        evaluations: out.evaluations,
        elapsed: out.elapsed,
        stop: out.stop,
        trace: out.trace,
    }
}

/// The m waypoints evenly spaced on the segment from start to target centre.
pub fn straight_line(map: &Map) -> Vec<f64> {
    straight_line_from(map, map.center(map.start))
}

/// The m waypoints evenly spaced on the segment from `a` to the target centre.
pub fn straight_line_from(map: &Map, a: Point) -> Vec<f64> {
    let b = map.center(map.target);
    let m = map.planner.waypoints;
    (1..=m)
        .flat_map(|i| {
            let t = i as f64 / (m + 1) as f64;
            [a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t]
        })
        .collect()
}

/// What a long experiment takes from its caller: a deadline, and a call
/// after each run (for a progress bar).
#[derive(Default)]
pub struct Watch<'a> {
    /// Runs stop here; the experiment then fails with [`OutOfTime`].
    pub deadline: Option<Instant>,
    /// Called once after every solver run and after the exact optimum.
    pub tick: Option<&'a mut dyn FnMut()>,
}

impl Watch<'_> {
    /// Options for one run: its seed and warm start, limited to the time left.
    pub fn options(&self, seed: u64, warm_start: Option<Vec<f64>>) -> PlanOptions {
        PlanOptions {
            seed,
            warm_start,
            budget: Budget {
                time_limit: self
                    .deadline
                    .map(|d| d.saturating_duration_since(Instant::now())),
                ..Budget::default()
            },
            ..PlanOptions::default()
        }
    }

    /// True when the deadline cut `run` short. A run that ended by itself
    /// counts, even if the deadline passed as it finished; one started
    /// after the deadline has no time left and stops at once.
    pub fn late(&self, run: &Run) -> bool {
        run.stop == Stop::TimeLimit
    }

    pub fn ticked(&mut self) {
        if let Some(t) = self.tick.as_mut() {
            t();
        }
    }
}

/// An experiment that reached its deadline: `done` of `total` runs had
/// finished. Its numbers would not be those of the configured solvers, so
/// none are given.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the time limit was reached after {done} of {total} runs")]
pub struct OutOfTime {
    pub done: usize,
    pub total: usize,
}
