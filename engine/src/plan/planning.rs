//! Planning on a map: binds a map, its objective and one of the solvers
//! into one run (`plan`, `Run`), with the fewest-links start, the cell
//! phase and the refinement of continuous mode.

use std::borrow::Cow;
use std::sync::Arc;
use std::time::{Duration, Instant};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::geometry::Point;
use crate::map::{Cell, LARGE_MAP_CELLS, MAX_WAYPOINTS, Map, Mode};
use crate::objective::{Breakdown, Evaluator, Segments};
use crate::reference::anyangle;
use crate::solver::{
    Algorithm, Executor, Genetic, NoObserver, Observer, Outcome, PatternSearch, Problem, Refine,
    RunConfig, Solver, Stop, Swarm, TracePoint, hybrid,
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

impl Run {
    /// True when the configuration's deadline cut the run short. A run that
    /// ended by itself counts, even if the deadline passed as it finished;
    /// one started after the deadline has no time left and stops at once.
    pub fn out_of_time(&self) -> bool {
        self.stop == Stop::TimeLimit
    }
}

/// Run `algorithm` on `map` with the map's planner settings
/// (`planner.ps`, `planner.ga`, `planner.pso`, `planner.ranking`).
///
/// Randomness comes only from a `ChaCha8Rng` seeded with `config.seed`: the
/// same map, settings and seed give the same `Run` except `elapsed`. A warm
/// start of the wrong length (another waypoint count) is ignored; a right
/// one becomes PS's initial point, GA's first individual or PSO's first
/// particle, and the run never returns anything ranked worse than it.
pub fn plan(
    map: &Map,
    algorithm: Algorithm,
    config: &RunConfig,
    observer: &mut dyn Observer,
) -> Run {
    plan_with(&mut Evaluator::new(map), map, algorithm, config, observer)
}

/// [`plan`] with an evaluator made by `Evaluator::new(map)` and kept between
/// runs: in cell mode it caches the geometry of every segment between cell
/// centres it has seen, so later runs on the same map skip that work (the
/// results are the same as with a fresh evaluator). An evaluator made for
/// another map (or other weights, mode, ranking or waypoint count) is
/// replaced by a new one for `map` first.
pub fn plan_with(
    ev: &mut Evaluator,
    map: &Map,
    algorithm: Algorithm,
    config: &RunConfig,
    observer: &mut dyn Observer,
) -> Run {
    plan_from(ev, map, map.center(map.start), algorithm, config, observer)
}

/// [`plan_with`] from the point `start` instead of the start cell's centre:
/// a drive's replanning from wherever the robot is (docs/model.md, drives).
/// The paths are `start`, the map's m waypoints, the target.
///
/// One run on one executor, in up to three phases: in continuous mode with
/// `cells_first` the solver first searches the cell centres (a cell-mode
/// evaluator on the same geometry); with `hybrid` a pattern search follows
/// the global solver; in continuous mode the refinement ([`Refine`]) ends
/// the run (docs/solvers.md, continuous mode). The run's time covers all of
/// it, the fewest-links start included.
pub fn plan_from(
    ev: &mut Evaluator,
    map: &Map,
    start: Point,
    algorithm: Algorithm,
    config: &RunConfig,
    observer: &mut dyn Observer,
) -> Run {
    // The run's time covers all it does: the reference path for `auto`
    // and the start too.
    let began = Instant::now();
    let map = &*resolved_with(map, ev.segments());
    if !ev.made_for_any_start(map) {
        *ev = Evaluator::with_segments(map, ev.segments().clone());
    }
    ev.set_start(start);
    let switches = Switches::of(map, algorithm);
    let continuous = map.planner.mode == Mode::Continuous;
    let segments = ev.segments();
    let mut cell_phase = (continuous && switches.cells_first).then(|| {
        let mut cells = map.clone();
        cells.planner.mode = Mode::Cell;
        let mut cell_ev = Evaluator::with_segments(&cells, segments.clone());
        cell_ev.set_start(start);
        cell_ev
    });
    let refine = continuous && (switches.cells_first || switches.polish);
    let warm = config
        .warm_start
        .clone()
        .filter(|z| z.len() == ev.dim() && z.iter().all(|v| v.is_finite()));
    let phases = Phases {
        began,
        map,
        start,
        algorithm,
        switches,
        warm,
        refine,
        config,
    };
    let outcome = match &mut cell_phase {
        Some(cell_ev) => phases.run(cell_ev, Some(&mut *ev), observer),
        None => phases.run(ev, None, observer),
    };
    let breakdown = ev.breakdown(&outcome.best);
    Run {
        algorithm,
        best: outcome.best,
        breakdown,
        iterations: outcome.iterations,
        evaluations: outcome.evaluations,
        elapsed: outcome.elapsed,
        stop: outcome.stop,
        trace: outcome.trace,
    }
}

/// The phases of one run (see [`plan_from`]).
struct Phases<'a> {
    /// When the run began.
    began: Instant,
    map: &'a Map,
    start: Point,
    algorithm: Algorithm,
    switches: Switches,
    /// The configuration's warm start, where it fits.
    warm: Option<Vec<f64>>,
    /// A continuous refinement ends the run.
    refine: bool,
    config: &'a RunConfig,
}

impl Phases<'_> {
    /// The solver on `first` (and the pattern search after it with
    /// `hybrid`), then the refinement on `then` (or on `first` again).
    fn run<'p>(
        self,
        first: &'p mut Evaluator,
        then: Option<&'p mut Evaluator>,
        observer: &mut dyn Observer,
    ) -> Outcome {
        let (map, config) = (self.map, self.config);
        let dim = first.dim();
        let segments = first.segments().clone();
        let mut executor = Executor::new(first, config, observer).since(self.began);
        let warm = self.warm.or_else(|| {
            self.switches
                .links_start
                .then(|| links_start(map, &segments, self.start))?
        });
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        let mut solver = solver_for(map, self.start, self.algorithm, warm.clone());
        let mut stop = if self.switches.hybrid {
            let ps = &map.planner.ps;
            hybrid::execute_hybrid(solver.as_mut(), ps, &mut executor, dim, &mut rng)
        } else {
            let until = executor.limits_for(solver.as_ref());
            executor.phase(solver.as_mut(), until, &mut rng)
        };
        if self.refine && executor.spent().is_none() {
            let from = std::iter::once(executor.best().0.to_vec())
                .chain(warm)
                .collect();
            match then {
                Some(next) => executor.switch_to(next),
                None => executor.renew(),
            }
            stop = refine_phase(&mut executor, from, config.seed);
        }
        executor.finish(stop)
    }
}

/// The solver of `algorithm` with `map`'s settings, from `warm` (PS from
/// the straight line without one).
fn solver_for(
    map: &Map,
    start: Point,
    algorithm: Algorithm,
    warm: Option<Vec<f64>>,
) -> Box<dyn Solver> {
    let dim = 2 * map.planner.waypoints;
    match algorithm {
        Algorithm::Ps => Box::new(PatternSearch::new(
            &map.planner.ps,
            warm.unwrap_or_else(|| straight_line_from(map, start)),
        )),
        Algorithm::Ga => Box::new(Genetic::new(&map.planner.ga, dim, warm)),
        Algorithm::Pso => Box::new(Swarm::new(&map.planner.pso, dim, warm)),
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
        let s = map.planner.solver(algorithm);
        let ext = s.extensions();
        Switches {
            links_start: ext.links_start,
            cells_first: ext.cells_first,
            polish: ext.polish,
            hybrid: s.global().is_some_and(|g| g.hybrid),
        }
    }
}

/// The refinement as the last phase of a run on `executor`: [`Refine`]
/// from the best of `from` with its own random stream of `seed` (the run's
/// first phases use stream 0), within its own limits.
fn refine_phase(executor: &mut Executor<'_, '_>, from: Vec<Vec<f64>>, seed: u64) -> Stop {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1);
    let mut search = Refine::new(from);
    let until = executor.limits_for(&search);
    executor.phase(&mut search, until, &mut rng)
}

/// The path of `z` refined over the continuous coordinates of `map` (the
/// map as given, in continuous mode): [`Refine`] from `z` with the default
/// limits and seed 0. Never ranked worse than `z`; the refined reference
/// beside the exact cell optimum.
pub fn refined(map: &Map, z: &[f64]) -> Breakdown {
    let mut continuous = map.clone();
    continuous.planner.mode = Mode::Continuous;
    let mut ev = Evaluator::new(&continuous);
    let outcome = {
        let mut observer = NoObserver;
        let mut executor = Executor::new(&mut ev, &RunConfig::default(), &mut observer);
        let stop = refine_phase(&mut executor, vec![z.to_vec()], 0);
        executor.finish(stop)
    };
    ev.breakdown(&outcome.best)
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

/// A decision vector through the cells of a path to start from with the
/// map's m waypoints: its inner cells, the last one repeated where m is
/// larger (a repeated point adds nothing, so the path is the same); None
/// when that path needs more than m waypoints, or when the paths do not
/// start at the start cell's centre. The path is a fewest-links path (see
/// [`fewest_links_path`]) on maps of at most [`LARGE_MAP_CELLS`] cells
/// (the search looks up to cells^2 segments), and the any-angle reference path on larger ones (feasible, and
/// with no safety term: docs/model.md, references).
pub fn links_start(map: &Map, segments: &Arc<Segments>, start: Point) -> Option<Vec<f64>> {
    if start != map.center(map.start) {
        return None;
    }
    let path = if map.cells() <= LARGE_MAP_CELLS {
        fewest_links_path(map, segments)?
    } else {
        reference_path(map, segments)?
            .iter()
            .map(|p| map.cell_of_point(p))
            .collect()
    };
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

/// How many waypoints more than the turning points of the any-angle path
/// `waypoints = "auto"` gives (docs/model.md, references): room for the
/// solvers to cut a corner in two or to move a turn.
pub const AUTO_SLACK: usize = 2;

/// The any-angle reference path from the map's start to its target
/// (`reference::anyangle`), remembered by the map's segment geometry so that
/// the runs on one map search for it once; None without a path.
pub fn reference_path(map: &Map, segments: &Arc<Segments>) -> Option<Vec<Point>> {
    let index = |c: Cell| c.row * map.width() + c.col;
    segments.remembered((index(map.start), index(map.target)), || {
        anyangle::plan(map).map(|p| p.points)
    })
}

/// `map` with a definite number of waypoints: itself, or with
/// `waypoints = "auto"` a copy whose m is the number of turning points of
/// its any-angle path plus [`AUTO_SLACK`] (within 1..=MAX_WAYPOINTS), with
/// `waypoints_auto` off (so a run reports the m it had). Without a path
/// from start to target, m stays as it was.
pub fn resolved(map: &Map) -> Cow<'_, Map> {
    resolved_with(map, &Segments::of(map))
}

/// [`resolved`] on the segment geometry `segments` of `map` (which
/// remembers the reference path).
pub fn resolved_with<'m>(map: &'m Map, segments: &Arc<Segments>) -> Cow<'m, Map> {
    if !map.planner.waypoints_auto {
        return Cow::Borrowed(map);
    }
    let segments = if segments.fits(map) {
        segments.clone()
    } else {
        Segments::of(map)
    };
    let mut out = map.clone();
    out.planner.waypoints_auto = false;
    if let Some(path) = reference_path(map, &segments) {
        let turns = path.len().saturating_sub(2);
        out.planner.waypoints = (turns + AUTO_SLACK).clamp(1, MAX_WAYPOINTS);
    }
    Cow::Owned(out)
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

/// An experiment that reached its deadline: `done` of `total` runs had
/// finished. Its numbers would not be those of the configured solvers, so
/// none are given.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the time limit was reached after {done} of {total} runs")]
pub struct OutOfTime {
    pub done: usize,
    pub total: usize,
}
