//! Planning off the UI thread: one lane per solver plus one for the exact
//! optimum. Each lane is a single-slot job (gitui's `AsyncSingleJob`): a new
//! request replaces the waiting one and cancels the running one through the
//! engine's cancel flag, so during a drag the newest map wins. Results carry
//! the generation of their request; the app drops stale ones.
//!
//! Each solver lane keeps its [`Evaluator`] while the map stays the same
//! (obstacles, weights and planner settings alike), so reruns with another
//! seed, or a warm start, reuse the segment geometry it has cached.
//!
//! `Mode::Sync` plans inside `request` instead, for reproducible tests.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::thread;

use evopath_engine::experiment;
use evopath_engine::map::{self, Map};
use evopath_engine::objective::{Breakdown, Evaluator, Segments};
use evopath_engine::optimum;
use evopath_engine::planning::{self, Run};
use evopath_engine::solver::{Algorithm, Candidates, Iteration, RunConfig};

/// Threads, or plan synchronously in the caller (tests).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Threads,
    Sync,
}

/// Which computation a lane runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lane {
    Solver(Algorithm),
    Optimum,
}

impl Lane {
    pub const ALL: [Lane; 4] = [
        Lane::Solver(Algorithm::Ps),
        Lane::Solver(Algorithm::Ga),
        Lane::Solver(Algorithm::Pso),
        Lane::Optimum,
    ];

    fn index(self) -> usize {
        match self {
            Lane::Solver(Algorithm::Ps) => 0,
            Lane::Solver(Algorithm::Ga) => 1,
            Lane::Solver(Algorithm::Pso) => 2,
            Lane::Optimum => 3,
        }
    }
}

/// One request for one lane.
#[derive(Clone, Debug)]
pub struct Job {
    pub generation: u64,
    pub lane: Lane,
    pub map: Arc<Map>,
    /// The segment geometry of `map`, computed once for all lanes.
    pub segments: Arc<Segments>,
    pub seed: u64,
    pub warm_start: Option<Vec<f64>>,
    /// The limits of the run (its seed and warm start are the fields
    /// above; the deadline is set when the lane starts it).
    pub limits: RunConfig,
    pub time_limit: Option<std::time::Duration>,
}

/// One iteration of a recorded run, for the animation.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub iteration: usize,
    pub evaluations: usize,
    /// The best decision vector so far.
    pub best: Vec<f64>,
    /// The coordinates of the candidates the solver looked at (poll points
    /// with their centre, the population, or the swarm's positions), one
    /// candidate after another: x, y pairs, as in a decision vector. Flat,
    /// so that recording a frame is one allocation, not one a candidate.
    pub candidates: Vec<f64>,
}

/// What a lane computed.
#[derive(Clone, Debug)]
pub enum Outcome {
    Run {
        run: Box<Run>,
        frames: Vec<Frame>,
        /// The best so far each time it changed, for the chart.
        curve: Vec<Best>,
    },
    /// The exact optimum: `Ok(None)` when no path is feasible, `Err` with the
    /// reason it is not defined (continuous mode, turn smoothness, size).
    Optimum(Result<Option<Box<Breakdown>>, String>),
    /// The computation panicked; the message says so.
    Failed(String),
}

/// A finished job.
#[derive(Clone, Debug)]
pub struct Planned {
    pub generation: u64,
    pub lane: Lane,
    pub outcome: Outcome,
}

/// The best so far after an iteration: the convergence chart's data,
/// with feasibility, so that the chart keeps the infeasible phase (ranked
/// by violation first, its objective may rise) off the objective scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Best {
    pub evaluations: usize,
    pub objective: f64,
    pub feasible: bool,
}

/// Frames kept per run (at 80 ms a frame, 16 s of animation at most);
/// longer runs keep every second frame, then every fourth, and so on. Every
/// rerun records, so this also bounds what recording costs a live replan.
const MAX_FRAMES: usize = 200;

struct Recorder {
    frames: Vec<Frame>,
    curve: Vec<Best>,
    stride: usize,
    seen: usize,
}

impl Recorder {
    fn new() -> Self {
        Recorder {
            frames: Vec::with_capacity(MAX_FRAMES),
            curve: Vec::new(),
            stride: 1,
            seen: 0,
        }
    }

    fn observe(&mut self, it: &Iteration<'_>) {
        let best = Best {
            evaluations: it.evaluations,
            objective: it.best_cost.objective,
            feasible: it.best_cost.feasible(),
        };
        let changed = self
            .curve
            .last()
            .is_none_or(|b| (b.objective, b.feasible) != (best.objective, best.feasible));
        if changed {
            self.curve.push(best);
        }
        self.seen += 1;
        if !(self.seen - 1).is_multiple_of(self.stride) {
            return;
        }
        let candidates = match it.candidates {
            Candidates::Poll { center, points, .. } => {
                let mut all = Vec::with_capacity(center.len() * (points.len() + 1));
                all.extend_from_slice(center);
                points.iter().for_each(|p| all.extend_from_slice(p));
                all
            }
            Candidates::Population(p) | Candidates::Swarm { positions: p, .. } => p.concat(),
        };
        self.frames.push(Frame {
            iteration: it.iteration,
            evaluations: it.evaluations,
            best: it.best.to_vec(),
            candidates,
        });
        if self.frames.len() >= MAX_FRAMES {
            let mut i = 0;
            self.frames.retain(|_| {
                i += 1;
                i % 2 == 1
            });
            self.stride *= 2;
        }
    }
}

/// A lane's evaluator, kept while the maps it plans on have its geometry,
/// weights, mode and waypoint count (a change of solver settings keeps it).
#[derive(Default)]
pub struct Kept(Option<Evaluator>);

impl Kept {
    /// The kept evaluator if it was made for `map`, else a new one on the
    /// job's shared geometry.
    fn evaluator(&mut self, map: &Map, segments: &Arc<Segments>) -> &mut Evaluator {
        let kept = self.0.take().filter(|ev| ev.made_for(map));
        self.0.insert(kept.unwrap_or_else(|| {
            // The segments are filled here, before the timed run and once
            // per geometry (the lanes share it), so that the time shown is
            // the solver's own search.
            let mut ev = Evaluator::with_segments(map, segments.clone());
            ev.prepare_cell_pairs();
            ev
        }))
    }
}

/// Run one job to its outcome, with the lane's kept evaluator.
pub fn compute(job: &Job, cancel: Option<Arc<AtomicBool>>, kept: &mut Kept) -> Outcome {
    let work = || match job.lane {
        Lane::Solver(algorithm) => {
            let mut rec = Recorder::new();
            let options = RunConfig {
                seed: job.seed,
                warm_start: job.warm_start.clone(),
                cancel: cancel.clone(),
                ..job.limits.clone()
            }
            .within(job.time_limit);
            let mut observer = |it: &Iteration<'_>| rec.observe(it);
            let ev = kept.evaluator(&job.map, &job.segments);
            let run = planning::plan_with(ev, &job.map, algorithm, &options, &mut observer);
            Outcome::Run {
                run: Box::new(run),
                frames: rec.frames,
                curve: rec.curve,
            }
        }
        Lane::Optimum => Outcome::Optimum({
            let config = RunConfig {
                cancel: cancel.clone(),
                ..RunConfig::default()
            }
            .within(job.time_limit);
            // In continuous mode, the reference: the cell optimum refined.
            if job.map.planner.mode == map::Mode::Continuous {
                experiment::refined_optimum(&job.map, job.segments.clone(), &config)
                    .map(|o| o.map(|(_, refined)| Box::new(refined)))
            } else {
                optimum::exact_with(&job.map, job.segments.clone(), &config)
                    .map(|o| o.map(|o| Box::new(o.breakdown)))
            }
            .map_err(|e| match e {
                optimum::OptimumError::TimeLimit => "not found within the time limit".to_string(),
                e => e.to_string(),
            })
        }),
    };
    catch_unwind(AssertUnwindSafe(work)).unwrap_or_else(|_| {
        // An evaluator caught in a panic may hold half-written state.
        kept.0 = None;
        let what = match job.lane {
            Lane::Solver(a) => a.name(),
            Lane::Optimum => "the optimum",
        };
        Outcome::Failed(format!("{what} failed (panicked)"))
    })
}

#[derive(Default)]
struct Slot {
    next: Option<Job>,
    running: Option<Arc<AtomicBool>>,
    shutdown: bool,
}

type Shared = Arc<(Mutex<Slot>, Condvar)>;

/// Where the worker sends its answers; false once nobody listens (the
/// loop has ended).
pub type Notify = Arc<dyn Fn(Planned) -> bool + Send + Sync>;

/// The planner: four single-slot lanes.
pub struct Worker {
    mode: Mode,
    notify: Notify,
    lanes: Vec<Shared>,
    /// The evaluators of synchronous planning, one a lane.
    kept: [Kept; 4],
}

impl Worker {
    pub fn new(mode: Mode, notify: Notify) -> Self {
        let mut lanes = Vec::new();
        if mode == Mode::Threads {
            for lane in Lane::ALL {
                let shared: Shared = Arc::default();
                let (s, lane_notify) = (shared.clone(), notify.clone());
                let spawned = thread::Builder::new()
                    .name(format!("plan-{}", lane.index()))
                    .spawn(move || lane_loop(&s, &*lane_notify));
                if spawned.is_err() {
                    // No threads: fall back to planning in the caller.
                    return Worker {
                        mode: Mode::Sync,
                        notify,
                        lanes: Vec::new(),
                        kept: Default::default(),
                    };
                }
                lanes.push(shared);
            }
        }
        Worker {
            mode,
            notify,
            lanes,
            kept: Default::default(),
        }
    }

    /// Ask for a job; it replaces whatever its lane was waiting to do and
    /// cancels what the lane is running.
    pub fn request(&mut self, job: Job) {
        match (self.mode, self.lanes.get(job.lane.index())) {
            (Mode::Threads, Some(shared)) => {
                let (lock, cv) = &**shared;
                let mut slot = lock.lock().unwrap_or_else(PoisonError::into_inner);
                if let Some(c) = &slot.running {
                    c.store(true, Ordering::Relaxed);
                }
                slot.next = Some(job);
                cv.notify_one();
            }
            _ => {
                let outcome = compute(&job, None, &mut self.kept[job.lane.index()]);
                // The receiver is gone only when the loop has ended.
                let _ = (self.notify)(Planned {
                    generation: job.generation,
                    lane: job.lane,
                    outcome,
                });
            }
        }
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        for shared in &self.lanes {
            let (lock, cv) = &**shared;
            let mut slot = lock.lock().unwrap_or_else(PoisonError::into_inner);
            slot.shutdown = true;
            slot.next = None;
            if let Some(c) = &slot.running {
                c.store(true, Ordering::Relaxed);
            }
            cv.notify_one();
        }
    }
}

fn lane_loop(shared: &Shared, notify: &(dyn Fn(Planned) -> bool + Send + Sync)) {
    let (lock, cv) = &**shared;
    let mut kept = Kept::default();
    loop {
        let (job, cancel) = {
            let mut slot = lock.lock().unwrap_or_else(PoisonError::into_inner);
            loop {
                if slot.shutdown {
                    return;
                }
                if let Some(job) = slot.next.take() {
                    let cancel = Arc::new(AtomicBool::new(false));
                    slot.running = Some(cancel.clone());
                    break (job, cancel);
                }
                slot = cv.wait(slot).unwrap_or_else(PoisonError::into_inner);
            }
        };
        let outcome = compute(&job, Some(cancel), &mut kept);
        lock.lock().unwrap_or_else(PoisonError::into_inner).running = None;
        let planned = Planned {
            generation: job.generation,
            lane: job.lane,
            outcome,
        };
        if !notify(planned) {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::mpsc;
    use std::time::Duration;

    #[test]
    fn a_kept_evaluator_gives_fresh_results_and_follows_the_map() {
        let initial = Arc::new(Map::initial());
        let Some(modified) = Map::builtin("modified") else {
            panic!("no built-in map modified");
        };
        let mut heavier = Map::initial();
        heavier.objective.alpha += 1.0;
        let mut kept = Kept::default();
        let maps = [
            initial.clone(),
            Arc::new(Map::initial()),
            Arc::new(modified),
            Arc::new(heavier),
            initial,
        ];
        for (i, map) in maps.into_iter().enumerate() {
            let job = Job {
                generation: 1,
                lane: Lane::Solver(Algorithm::Ps),
                map: map.clone(),
                segments: Segments::of(&map),
                seed: 7,
                warm_start: None,
                limits: RunConfig::default(),
                time_limit: None,
            };
            let Outcome::Run { run, .. } = compute(&job, None, &mut kept) else {
                panic!("no run");
            };
            let options = RunConfig::seeded(7);
            let fresh = planning::plan(
                &map,
                Algorithm::Ps,
                &options,
                &mut evopath_engine::solver::NoObserver,
            );
            assert_eq!(
                (&run.best, &run.breakdown, run.evaluations),
                (&fresh.best, &fresh.breakdown, fresh.evaluations),
                "map {i}"
            );
        }
    }

    #[test]
    fn threads_answer_every_lane_with_the_newest_generation() {
        let (tx, rx) = mpsc::channel();
        let mut w = Worker::new(Mode::Threads, Arc::new(move |p| tx.send(p).is_ok()));
        let map = Arc::new(Map::initial());
        for generation in 1..=5 {
            for lane in Lane::ALL {
                w.request(Job {
                    generation,
                    lane,
                    map: map.clone(),
                    segments: Segments::of(&map),
                    seed: 1,
                    warm_start: None,
                    limits: RunConfig::default(),
                    time_limit: None,
                });
            }
        }
        let mut newest = [0u64; 4];
        while newest.iter().any(|g| *g < 5) {
            match rx.recv_timeout(Duration::from_secs(60)) {
                Ok(p) => newest[p.lane.index()] = p.generation,
                Err(e) => panic!("no answer: {e}"),
            }
        }
    }
}
