//! Planning on a map: binds a map, its objective and one of the solvers
//! (`plan`, `Run`), and runs plans under a deadline (`Watch`).

use std::time::Instant;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use std::sync::Arc;

use crate::geometry::Point;
use crate::map::{Cell, Map, Mode};
use crate::objective::{Breakdown, Evaluator, Segments};
use std::time::Duration;

use crate::solver::{
    Algorithm, Budget, Controls, Genetic, Iteration, Observer, Outcome, PatternSearch, PlanOptions,
    Problem, Refine, Solver, Stop, Swarm, TracePoint, drive, hybrid,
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
    let warm = options
        .warm_start
        .clone()
        .filter(|z| z.len() == dim && z.iter().all(|v| v.is_finite()));
    let switches = Switches::of(map, algorithm);
    let warm = warm.or_else(|| {
        (switches.links_start && map.cells() <= LINKS_START_MAX_CELLS)
            .then(|| links_start(map, ev.segments(), start))?
    });
    let continuous = map.planner.mode == Mode::Continuous;
    if continuous && switches.cells_first {
        let mut cells = map.clone();
        cells.planner.mode = Mode::Cell;
        let mut cell_ev = Evaluator::with_segments(&cells, ev.segments().clone());
        let first = plan_from(&mut cell_ev, &cells, start, algorithm, options, observer);
        return refine_after(ev, map, first, warm, options, observer);
    }
    let first = run_solver(ev, map, start, algorithm, warm.clone(), options, observer);
    if continuous && switches.polish {
        return refine_after(ev, map, first, warm, options, observer);
    }
    first
}

/// One run of `algorithm` on `ev` as it is (no second phase).
fn run_solver(
    ev: &mut Evaluator,
    map: &Map,
    start: Point,
    algorithm: Algorithm,
    warm: Option<Vec<f64>>,
    options: &PlanOptions,
    observer: &mut dyn Observer,
) -> Run {
    let dim = ev.dim();
    let ranking = map.planner.ranking;
    let mut solver: Box<dyn Solver> = match algorithm {
        Algorithm::Ps => Box::new(PatternSearch::new(
            &map.planner.ps,
            ranking,
            warm.unwrap_or_else(|| straight_line_from(map, start)),
        )),
        Algorithm::Ga => Box::new(Genetic::new(&map.planner.ga, ranking, dim, warm)),
        Algorithm::Pso => Box::new(Swarm::new(&map.planner.pso, ranking, dim, warm)),
    };
    let hybrid = Switches::of(map, algorithm).hybrid;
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

/// The extensions that planning (not the solver) carries out, as
/// `algorithm`'s settings on `map` switch them: the fewest-links start, the
/// cell phase and the refinement of continuous mode (the refinement is the
/// solver's polish: PS's `polish_radius > 0`, the GA's and PSO's `polish`),
/// and MATLAB's hybrid (GA and PSO only).
struct Switches {
    links_start: bool,
    cells_first: bool,
    polish: bool,
    hybrid: bool,
}

impl Switches {
    fn of(map: &Map, algorithm: Algorithm) -> Switches {
        let p = &map.planner;
        match algorithm {
            Algorithm::Ps => Switches {
                links_start: p.ps.links_start,
                cells_first: p.ps.cells_first,
                polish: p.ps.polish_radius > 0,
                hybrid: false,
            },
            Algorithm::Ga => Switches {
                links_start: p.ga.links_start,
                cells_first: p.ga.cells_first,
                polish: p.ga.polish,
                hybrid: p.ga.hybrid,
            },
            Algorithm::Pso => Switches {
                links_start: p.pso.links_start,
                cells_first: p.pso.cells_first,
                polish: p.pso.polish,
                hybrid: p.pso.hybrid,
            },
        }
    }
}

/// The second phase of a continuous-mode run (docs/solvers.md, continuous
/// mode): [`Refine`] over the continuous coordinates of `ev` from the better
/// of the first phase's result and the warm start. The first phase is the
/// solver on the cell centres (`cells_first`) or on the continuous
/// coordinates. One run: the evaluations, iterations, time and trace add
/// up, the observer sees the second phase's iterations after the first's,
/// and the budget covers both. A first phase cut by the time limit, the
/// cancel flag or the budget is the result.
fn refine_after(
    ev: &mut Evaluator,
    map: &Map,
    first: Run,
    warm: Option<Vec<f64>>,
    options: &PlanOptions,
    observer: &mut dyn Observer,
) -> Run {
    let algorithm = first.algorithm;
    let budget = options.budget;
    let left = Budget {
        max_iterations: budget
            .max_iterations
            .map(|n| n.saturating_sub(first.iterations)),
        max_evaluations: budget
            .max_evaluations
            .map(|n| n.saturating_sub(first.evaluations)),
        time_limit: budget.time_limit.map(|t| t.saturating_sub(first.elapsed)),
    };
    let cut = matches!(first.stop, Stop::Cancelled | Stop::TimeLimit)
        || left.max_iterations == Some(0)
        || left.max_evaluations == Some(0)
        || left.time_limit == Some(Duration::ZERO);
    if cut {
        let breakdown = ev.breakdown(&first.best);
        return Run { breakdown, ..first };
    }
    let from = std::iter::once(first.best.clone()).chain(warm).collect();
    let mut shifted = Shifted {
        inner: observer,
        iterations: first.iterations,
        evaluations: first.evaluations,
    };
    let controls = Controls {
        budget: left,
        ranking: map.planner.ranking,
        cancel: options.cancel.as_deref(),
    };
    let out = refine(ev, from, &controls, options.seed, &mut shifted);
    let mut trace = first.trace;
    trace.extend(out.trace.iter().map(|p| TracePoint {
        iteration: p.iteration + first.iterations,
        evaluations: p.evaluations + first.evaluations,
        best: p.best,
    }));
    Run {
        algorithm,
        breakdown: ev.breakdown(&out.best),
        best: out.best,
        iterations: first.iterations + out.iterations,
        evaluations: first.evaluations + out.evaluations,
        elapsed: first.elapsed + out.elapsed,
        stop: out.stop,
        trace,
    }
}

/// [`Refine`] on `ev` from the best of `from`, with its own random stream
/// of `seed` (the first phase of a run uses stream 0).
fn refine(
    ev: &mut Evaluator,
    from: Vec<Vec<f64>>,
    controls: &Controls<'_>,
    seed: u64,
    observer: &mut dyn Observer,
) -> Outcome {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1);
    let mut search = Refine::new(controls.ranking, from);
    drive(&mut search, ev, controls, observer, &mut rng)
}

/// The path of `z` refined over the continuous coordinates of `map` (the
/// map as given, in continuous mode): [`Refine`] from `z` with the default
/// limits and seed 0. Never ranked worse than `z`; the refined reference
/// beside the exact cell optimum.
pub fn refined(map: &Map, z: &[f64]) -> Breakdown {
    let mut continuous = map.clone();
    continuous.planner.mode = Mode::Continuous;
    let mut ev = Evaluator::new(&continuous);
    let controls = Controls {
        budget: Budget::default(),
        ranking: map.planner.ranking,
        cancel: None,
    };
    let out = refine(
        &mut ev,
        vec![z.to_vec()],
        &controls,
        0,
        &mut crate::solver::NoObserver,
    );
    ev.breakdown(&out.best)
}

/// An observer that sees a later phase's iterations after `iterations`
/// iterations and `evaluations` evaluations of an earlier one.
struct Shifted<'a> {
    inner: &'a mut dyn Observer,
    iterations: usize,
    evaluations: usize,
}

impl Observer for Shifted<'_> {
    fn observe(&mut self, it: &Iteration<'_>) {
        self.inner.observe(&Iteration {
            iteration: it.iteration + self.iterations,
            evaluations: it.evaluations + self.evaluations,
            ..*it
        });
    }
}

/// The fewest segments of a feasible path from start to target through
/// free cell centres (a breadth-first search over segments that cross no
/// obstacle); None if there is none. Fills `segments` on the way.
pub fn fewest_links(map: &Map, segments: &Arc<Segments>) -> Option<usize> {
    fewest_links_path(map, segments).map(|p| p.len() - 1)
}

/// A path with the fewest segments from start to target through free cell
/// centres, whose segments cross no obstacle (it may come closer than k):
/// the cells from start to target, both included; None if there is none.
/// Of the paths with the fewest segments, the one the breadth-first search
/// meets first (cells in number order).
pub fn fewest_links_path(map: &Map, segments: &Arc<Segments>) -> Option<Vec<Cell>> {
    let ev = Evaluator::with_segments(map, segments.clone());
    let index = |c: Cell| c.row * map.width() + c.col;
    let (s, t) = (index(map.start), index(map.target));
    let mut parent = vec![usize::MAX; map.cells()];
    let mut unseen: Vec<usize> = (0..map.cells())
        .filter(|&i| i != s && !map.is_obstacle(map.cell_at(i)))
        .collect();
    let mut frontier = vec![s];
    while !frontier.is_empty() && parent[t] == usize::MAX {
        let mut next = Vec::new();
        unseen.retain(
            |&b| match frontier.iter().find(|&&a| !ev.cell_segment(a, b).crosses) {
                Some(&a) => {
                    parent[b] = a;
                    next.push(b);
                    false
                }
                None => true,
            },
        );
        frontier = next;
    }
    if parent[t] == usize::MAX {
        return None;
    }
    let mut path = vec![t];
    while let Some(&last) = path.last()
        && last != s
    {
        path.push(parent[last]);
    }
    path.reverse();
    Some(path.into_iter().map(|i| map.cell_at(i)).collect())
}

/// The largest map on which a run without a warm start searches for a
/// fewest-links path to start from (`links_start`): the search looks up
/// up to cells^2 segments.
pub const LINKS_START_MAX_CELLS: usize = 1024;

/// A decision vector through the cells of a fewest-links path (see
/// [`fewest_links_path`]) with the map's m waypoints: its inner cells, the
/// last one repeated where m is larger; None when that path needs more than
/// m waypoints, or when the paths do not start at the start cell's centre.
pub fn links_start(map: &Map, segments: &Arc<Segments>, start: Point) -> Option<Vec<f64>> {
    if start != map.center(map.start) {
        return None;
    }
    let path = fewest_links_path(map, segments)?;
    let inner = &path[1..path.len() - 1];
    let m = map.planner.waypoints;
    if inner.len() > m {
        return None;
    }
    let last = inner.last().copied().unwrap_or(map.start);
    Some(
        inner
            .iter()
            .copied()
            .chain(std::iter::repeat(last))
            .take(m)
            .flat_map(|c| {
                let p = map.center(c);
                [p.x, p.y]
            })
            .collect(),
    )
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
