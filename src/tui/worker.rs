//! All background work, off the UI thread: one lane per solver, one for
//! the exact optimum (or in continuous mode the refined reference; on maps
//! too large for the exact search, the A* and any-angle references), one for
//! the ticks of the robots' drive and one for reading map files. Each lane
//! is a single-slot job (gitui's `AsyncSingleJob`): a new request replaces
//! the waiting one and cancels the running one through the engine's cancel
//! flag where the work has one, so during a drag the newest map wins.
//! Answers carry the generation of their request; the app drops stale
//! ones. A panic in a job is caught with its message and place
//! ([`guard`]) and comes back as the lane's answer.
//!
//! Each solver lane keeps its [`Evaluator`] while the map stays the same
//! (obstacles, weights and planner settings alike), so reruns with another
//! seed, or a warm start, reuse the segment geometry it has cached.
//!
//! This file is the only one of the TUI that calls the engine's planners;
//! the rest asks for [`Work`] and reads [`Answer`]s.
//!
//! `Threading::Sync` runs each job inside `request` instead, for
//! reproducible tests; its answer still arrives through the loop's channel.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::thread;

use evopath_engine::drive::Drive;
use evopath_engine::experiment;
use evopath_engine::map::{self, Map};
use evopath_engine::objective::{Breakdown, Evaluator, Segments};
use evopath_engine::optimum;
use evopath_engine::planning::{self, Run};
use evopath_engine::reference::{self, ReferencePlanner, ReferenceRun};
use evopath_engine::solver::{Algorithm, Iteration, RunConfig};

use super::document::Opening;
use super::occupancy::Occupancy;
use super::planning::Geometry;

pub mod guard;
mod record;

pub use guard::LanePanic;
use record::Recorder;
pub use record::{AnimationFrame, Best};

/// Lanes in threads, or each job run in the caller (tests).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Threading {
    Threads,
    Sync,
}

/// Which lane a job runs in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lane {
    Solver(Algorithm),
    Optimum,
    Drive,
    Load,
}

impl Lane {
    pub const ALL: [Lane; 6] = [
        Lane::Solver(Algorithm::Ps),
        Lane::Solver(Algorithm::Ga),
        Lane::Solver(Algorithm::Pso),
        Lane::Optimum,
        Lane::Drive,
        Lane::Load,
    ];

    fn index(self) -> usize {
        match self {
            Lane::Solver(Algorithm::Ps) => 0,
            Lane::Solver(Algorithm::Ga) => 1,
            Lane::Solver(Algorithm::Pso) => 2,
            Lane::Optimum => 3,
            Lane::Drive => 4,
            Lane::Load => 5,
        }
    }

    fn thread_name(self) -> String {
        match self {
            Lane::Solver(a) => format!("lane-{}", a.name()),
            Lane::Optimum => "lane-optimum".into(),
            Lane::Drive => "lane-drive".into(),
            Lane::Load => "lane-load".into(),
        }
    }
}

/// One solver's run on a map, recorded for the animation and the chart.
#[derive(Clone, Debug)]
pub struct SolveJob {
    pub algorithm: Algorithm,
    pub map: Arc<Map>,
    /// The segment geometry of `map`, made once for all lanes (by the
    /// first that needs it).
    pub geometry: Arc<Geometry>,
    /// The run's seed, warm start and limits (its deadline and cancel flag
    /// are set when the lane starts it).
    pub config: RunConfig,
    /// The most time the run may take.
    pub time_limit: Option<std::time::Duration>,
    /// Test hook: the run's observer panics at its first iteration, so that
    /// a planner's panic can be tested through the real lanes.
    #[doc(hidden)]
    pub panic_in_run: bool,
}

/// What a job computes.
#[derive(Clone, Debug)]
pub enum Work {
    Solve(SolveJob),
    /// The exact optimum, or in continuous mode the refined reference.
    Optimum {
        map: Arc<Map>,
        geometry: Arc<Geometry>,
        time_limit: Option<std::time::Duration>,
    },
    /// The references (A* and any-angle) where the exact search cannot
    /// run; in the optimum's lane.
    References {
        map: Arc<Map>,
        geometry: Arc<Geometry>,
    },
    /// One tick of the robots' drives.
    Drive(Vec<Drive>),
    /// Read a map file.
    Load(Opening),
}

impl Work {
    pub fn lane(&self) -> Lane {
        match self {
            Work::Solve(job) => Lane::Solver(job.algorithm),
            Work::Optimum { .. } | Work::References { .. } => Lane::Optimum,
            Work::Drive(_) => Lane::Drive,
            Work::Load(_) => Lane::Load,
        }
    }
}

/// One request for one lane.
#[derive(Clone, Debug)]
pub struct Job {
    pub generation: u64,
    pub work: Work,
}

/// What a job computed.
#[derive(Clone, Debug)]
pub enum Computed {
    Run {
        run: Box<Run>,
        frames: Vec<AnimationFrame>,
        /// The best so far each time it changed, for the chart.
        curve: Vec<Best>,
    },
    /// The exact optimum: `Ok(None)` when no path is feasible, `Err` with the
    /// reason it is not defined (turn smoothness, size, time limit).
    Optimum(Result<Option<Box<Breakdown>>, String>),
    /// Each reference planner's path, scored by the objective.
    References(Vec<ReferenceRun>),
    /// The drives one tick on, and the obstacles of each one's world at
    /// every zoom (made here, off the UI thread).
    Drove(Vec<Drive>, Vec<Arc<Occupancy>>),
    /// The map read for an opening.
    Loaded(Opening, Box<Result<Map, String>>),
}

/// A finished job; `Err` when it panicked.
#[derive(Clone, Debug)]
pub struct Answer {
    pub generation: u64,
    pub lane: Lane,
    pub result: Result<Computed, LanePanic>,
}

/// A lane's evaluator, kept while the maps it plans on have its geometry,
/// weights, mode and waypoint count (a change of solver settings keeps it).
#[derive(Default)]
pub struct Kept(Option<Evaluator>);

impl Kept {
    /// The kept evaluator if it was made for `map`, else a new one on the
    /// job's shared geometry.
    fn evaluator(&mut self, map: &Map, geometry: &Geometry) -> &mut Evaluator {
        let kept = self.0.take().filter(|ev| ev.made_for(map));
        self.0.insert(kept.unwrap_or_else(|| {
            // The segments are filled here, before the timed run and once
            // per geometry (the lanes share it), so that the time shown is
            // the solver's own search.
            let mut ev = Evaluator::with_segments(map, geometry.get());
            ev.prepare_cell_pairs();
            ev
        }))
    }
}

/// A solver's run, recorded.
fn solve(job: &SolveJob, cancel: Option<Arc<AtomicBool>>, kept: &mut Kept) -> Computed {
    let mut rec = Recorder::new();
    let options = RunConfig {
        cancel,
        ..job.config.clone()
    }
    .within(job.time_limit);
    let mut observer = |it: &Iteration<'_>| {
        if job.panic_in_run {
            panic!("injected panic in the observer (test hook)");
        }
        rec.observe(it);
    };
    let ev = kept.evaluator(&job.map, &job.geometry);
    let run = planning::plan_with(ev, &job.map, job.algorithm, &options, &mut observer);
    Computed::Run {
        run: Box::new(run),
        frames: rec.frames,
        curve: rec.curve,
    }
}

/// The exact optimum, or in continuous mode the cell optimum refined.
fn optimum_of(map: &Map, segments: &Arc<Segments>, config: &RunConfig) -> Computed {
    let found = if map.planner.mode == map::Mode::Continuous {
        experiment::refined_optimum(map, segments.clone(), config)
            .map(|o| o.map(|(_, refined)| Box::new(refined)))
    } else {
        optimum::exact_with(map, segments.clone(), config).map(|o| o.map(|o| Box::new(o.breakdown)))
    };
    Computed::Optimum(found.map_err(|e| match e {
        optimum::OptimumError::TimeLimit => "not found within the time limit".to_string(),
        e => e.to_string(),
    }))
}

/// Run one job to its answer, with the lane's kept evaluator; a panic
/// comes back as the answer's error.
pub fn compute(job: Job, cancel: Option<Arc<AtomicBool>>, kept: &mut Kept) -> Answer {
    let lane = job.work.lane();
    let result = guard::catching(|| match job.work {
        Work::Solve(solve_job) => solve(&solve_job, cancel.clone(), kept),
        Work::Optimum {
            map,
            geometry,
            time_limit,
        } => {
            let config = RunConfig {
                cancel: cancel.clone(),
                ..RunConfig::default()
            }
            .within(time_limit);
            optimum_of(&map, &geometry.get(), &config)
        }
        Work::References { map, geometry } => {
            let mut ev = Evaluator::with_segments(&map, geometry.get());
            let runs = ReferencePlanner::ALL
                .into_iter()
                .map(|p| reference::run(p, &map, &mut ev))
                .collect();
            Computed::References(runs)
        }
        Work::Drive(mut drives) => {
            super::drive::step_all(&mut drives);
            let overviews = super::drive::overviews(&drives);
            Computed::Drove(drives, overviews)
        }
        Work::Load(opening) => {
            let loaded = opening.load();
            Computed::Loaded(opening, Box::new(loaded))
        }
    });
    if result.is_err() {
        // An evaluator caught in a panic may hold half-written state.
        kept.0 = None;
    }
    Answer {
        generation: job.generation,
        lane,
        result,
    }
}

/// A lane's single slot: the job waiting, the cancel flag of the one
/// running, and whether the worker is gone.
#[derive(Default)]
struct LaneSlot {
    next: Option<Job>,
    running: Option<Arc<AtomicBool>>,
    shutdown: bool,
}

type Shared = Arc<(Mutex<LaneSlot>, Condvar)>;

/// Where the worker sends its answers; false once nobody listens (the
/// loop has ended).
pub type Notify = Arc<dyn Fn(Answer) -> bool + Send + Sync>;

/// The worker: six single-slot lanes.
pub struct Worker {
    threading: Threading,
    notify: Notify,
    lanes: Vec<Shared>,
    /// The evaluators of synchronous planning, one a lane.
    kept: [Kept; 6],
}

impl Worker {
    pub fn new(threading: Threading, notify: Notify) -> Self {
        guard::install();
        let sync = |notify| Worker {
            threading: Threading::Sync,
            notify,
            lanes: Vec::new(),
            kept: Default::default(),
        };
        if threading == Threading::Sync {
            return sync(notify);
        }
        let mut lanes = Vec::new();
        for lane in Lane::ALL {
            let shared: Shared = Arc::default();
            let (s, lane_notify) = (shared.clone(), notify.clone());
            let spawned = thread::Builder::new()
                .name(lane.thread_name())
                .spawn(move || lane_loop(&s, &*lane_notify));
            if spawned.is_err() {
                // No threads: fall back to working in the caller (the
                // lanes spawned so far end with the dropped slots).
                for s in &lanes {
                    shut(s);
                }
                return sync(notify);
            }
            lanes.push(shared);
        }
        Worker {
            threading,
            notify,
            lanes,
            kept: Default::default(),
        }
    }

    /// Ask for a job; it replaces whatever its lane was waiting to do and
    /// cancels what the lane is running.
    pub fn request(&mut self, job: Job) {
        let lane = job.work.lane().index();
        match (self.threading, self.lanes.get(lane)) {
            (Threading::Threads, Some(shared)) => {
                let (lock, cv) = &**shared;
                let mut slot = lock.lock().unwrap_or_else(PoisonError::into_inner);
                if let Some(c) = &slot.running {
                    c.store(true, Ordering::Relaxed);
                }
                slot.next = Some(job);
                cv.notify_one();
            }
            _ => {
                let answer = compute(job, None, &mut self.kept[lane]);
                // The receiver is gone only when the loop has ended.
                let _ = (self.notify)(answer);
            }
        }
    }
}

/// Tell a lane's thread to end, cancelling what it runs.
fn shut(shared: &Shared) {
    let (lock, cv) = &**shared;
    let mut slot = lock.lock().unwrap_or_else(PoisonError::into_inner);
    slot.shutdown = true;
    slot.next = None;
    if let Some(c) = &slot.running {
        c.store(true, Ordering::Relaxed);
    }
    cv.notify_one();
}

impl Drop for Worker {
    fn drop(&mut self) {
        self.lanes.iter().for_each(shut);
    }
}

fn lane_loop(shared: &Shared, notify: &(dyn Fn(Answer) -> bool + Send + Sync)) {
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
        let answer = compute(job, Some(cancel), &mut kept);
        lock.lock().unwrap_or_else(PoisonError::into_inner).running = None;
        if !notify(answer) {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use evopath_engine::map::Source;
    use std::sync::mpsc;
    use std::time::Duration;

    fn solve_job(map: &Arc<Map>, seed: u64) -> SolveJob {
        SolveJob {
            algorithm: Algorithm::Ps,
            map: map.clone(),
            geometry: Arc::new(Geometry::new(map.clone(), None, Arc::default())),
            config: RunConfig::seeded(seed),
            time_limit: None,
            panic_in_run: false,
        }
    }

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
                work: Work::Solve(solve_job(&map, 7)),
            };
            let Ok(Computed::Run { run, .. }) = compute(job, None, &mut kept).result else {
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
        let mut w = Worker::new(Threading::Threads, Arc::new(move |p| tx.send(p).is_ok()));
        let map = Arc::new(Map::initial());
        let drives = super::super::drive::Robots::new(&map, 1, 0).detach();
        for generation in 1..=5 {
            for lane in Lane::ALL {
                let work = match lane {
                    Lane::Solver(algorithm) => Work::Solve(SolveJob {
                        algorithm,
                        ..solve_job(&map, 1)
                    }),
                    Lane::Optimum => Work::Optimum {
                        map: map.clone(),
                        geometry: Arc::new(Geometry::new(map.clone(), None, Arc::default())),
                        time_limit: None,
                    },
                    Lane::Drive => Work::Drive(drives.clone()),
                    Lane::Load => Work::Load(Source::Builtin("initial".into()).into()),
                };
                w.request(Job { generation, work });
            }
        }
        let mut newest = [0u64; 6];
        while newest.iter().any(|g| *g < 5) {
            match rx.recv_timeout(Duration::from_secs(60)) {
                Ok(a) => {
                    assert!(a.result.is_ok(), "{:?}", a.result.err());
                    newest[a.lane.index()] = a.generation;
                }
                Err(e) => panic!("no answer: {e}"),
            }
        }
    }

    #[test]
    fn a_panicking_run_answers_with_its_message_and_place() {
        let map = Arc::new(Map::initial());
        let work = Work::Solve(SolveJob {
            panic_in_run: true,
            ..solve_job(&map, 1)
        });
        let answer = compute(
            Job {
                generation: 3,
                work,
            },
            None,
            &mut Kept::default(),
        );
        let Err(p) = answer.result else {
            panic!("the run panicked")
        };
        assert_eq!(p.message, "injected panic in the observer (test hook)");
        let at = p.location.unwrap_or_default();
        assert!(at.starts_with("src/tui/worker.rs:"), "{at}");
    }
}
