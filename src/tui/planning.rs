//! Planning: each solver lane's latest answer, the exact optimum the
//! solvers are measured against (on maps too large for it, the A* and
//! any-angle references instead), the generations that drop stale answers,
//! the seed, and the segment geometry every lane of one map version shares
//! (made by the first lane that needs it, never on the UI thread: on a
//! large map it looks at every cell). `r`, `[` and `]` change the seed.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, OnceLock};

use evopath_engine::map::{Map, Mode};
use evopath_engine::objective::{Breakdown, Segments};
use evopath_engine::optimum;
use evopath_engine::planning::Run;
use evopath_engine::reference::ReferenceRun;
use evopath_engine::solver::{Algorithm, RunConfig};

use super::action::Action;
use super::component::{EventState, Part, Queue, Request};
use super::keys::{self, Binding};
use super::worker::{AnimationFrame, Best, Computed, Job, LanePanic, SolveJob, Work, Worker};

/// One solver's latest answer.
#[derive(Clone, Debug, Default)]
pub struct SolverAnswer {
    pub run: Option<Run>,
    pub frames: Vec<AnimationFrame>,
    /// The best so far each time it changed (the chart's curve).
    pub curve: Vec<Best>,
    pub planning: bool,
    /// Why the newest run failed: "PS failed: <message> at <file:line>".
    pub error: Option<String>,
}

/// What the solvers are measured against on the current map: the exact
/// optimum, or in continuous mode the exact cell-mode optimum refined over
/// the continuous coordinates (the refined reference, docs/model.md).
#[derive(Clone, Debug, PartialEq)]
pub enum OptimumState {
    Pending,
    /// `None`: no feasible path.
    Ready(Option<Box<Breakdown>>),
    /// Why it is not defined (turn smoothness, size, a failure).
    NotDefined(String),
}

impl OptimumState {
    /// The optimum's objective, once there is one.
    pub fn objective(&self) -> Option<f64> {
        match self {
            OptimumState::Ready(Some(b)) => Some(b.objective),
            _ => None,
        }
    }
}

/// The references on a map too large for the exact search: each planner's
/// path scored by the objective, once the lane has them.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum References {
    /// The map is small enough for the exact search: none.
    #[default]
    Off,
    Pending,
    Ready(Vec<ReferenceRun>),
}

impl References {
    /// The better reference (lower objective, feasible first), once there
    /// is one with a path.
    pub fn best(&self) -> Option<&ReferenceRun> {
        let References::Ready(runs) = self else {
            return None;
        };
        runs.iter().filter(|r| r.path.is_some()).min_by(|a, b| {
            (!a.breakdown.feasible, a.breakdown.objective)
                .partial_cmp(&(!b.breakdown.feasible, b.breakdown.objective))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
    }

    /// Whether the readout shows reference rows (the map is too large for
    /// the exact search).
    pub fn shown(&self) -> bool {
        *self != References::Off
    }
}

/// True when the solvers on `map` are measured against the refined
/// reference (continuous mode), false against the exact optimum.
pub fn refined_reference(map: &Map) -> bool {
    map.planner.mode == Mode::Continuous
}

/// The segment geometry of one map version, shared by its lanes: the
/// first to ask makes it (or keeps the one of the version before, if that
/// still fits), the others wait for it and share it.
#[derive(Debug)]
pub struct Geometry {
    map: Arc<Map>,
    /// The geometry of the version before, which may still fit.
    before: Option<Arc<Segments>>,
    made: OnceLock<Arc<Segments>>,
    /// Geometries made so far by this planning (one a map version).
    count: Arc<AtomicU64>,
}

impl Geometry {
    /// The geometry of `map`, to be made when first asked for.
    pub fn new(map: Arc<Map>, before: Option<Arc<Segments>>, count: Arc<AtomicU64>) -> Self {
        Geometry {
            map,
            before,
            made: OnceLock::new(),
            count,
        }
    }

    /// The geometry, made now if no lane has made it yet.
    pub fn get(&self) -> Arc<Segments> {
        let made = self.made.get_or_init(|| match &self.before {
            Some(b) if b.fits(&self.map) => b.clone(),
            _ => {
                self.count.fetch_add(1, Ordering::Relaxed);
                Segments::of(&self.map)
            }
        });
        made.clone()
    }

    /// The geometry if it was made, else the one before (for the next
    /// version to try).
    fn latest(&self) -> Option<Arc<Segments>> {
        self.made.get().cloned().or_else(|| self.before.clone())
    }
}

pub struct Planning {
    answers: [SolverAnswer; 3],
    optimum: OptimumState,
    references: References,
    seed: u64,
    /// The generation of the newest solver requests.
    generation: u64,
    /// The generation of the newest optimum request.
    optimum_generation: u64,
    /// The map the optimum was asked for.
    optimum_map: Option<Arc<Map>>,
    /// The segment geometry of the current map, shared by every lane.
    geometry: Arc<Geometry>,
    /// How many times a segment geometry was made (once per map version).
    geometries: Arc<AtomicU64>,
}

impl Planning {
    pub fn new(map: &Map, seed: u64) -> Self {
        let count = Arc::new(AtomicU64::new(0));
        Planning {
            answers: Default::default(),
            optimum: OptimumState::Pending,
            references: References::Off,
            seed,
            generation: 0,
            optimum_generation: 0,
            optimum_map: None,
            geometry: Arc::new(Geometry::new(Arc::new(map.clone()), None, count.clone())),
            geometries: count,
        }
    }

    pub fn answer(&self, a: Algorithm) -> &SolverAnswer {
        &self.answers[a as usize]
    }

    pub fn answers(&self) -> &[SolverAnswer; 3] {
        &self.answers
    }

    pub fn optimum(&self) -> &OptimumState {
        &self.optimum
    }

    /// The waypoints of the solvers' latest runs (what `waypoints =
    /// "auto"` chose), once one has answered.
    pub fn planned_m(&self) -> Option<usize> {
        self.answers
            .iter()
            .find_map(|a| a.run.as_ref())
            .map(|r| r.best.len() / 2)
    }

    /// The references, on a map too large for the exact search.
    pub fn references(&self) -> &References {
        &self.references
    }

    /// What the solvers' gaps are measured against: the exact optimum's
    /// objective, or the better reference's where there is no exact search.
    pub fn measure(&self) -> Option<f64> {
        self.optimum
            .objective()
            .or_else(|| self.references.best().map(|r| r.breakdown.objective))
    }

    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The generation of the newest planning request (answers with another
    /// one are dropped).
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// How many times the exact optimum was asked for.
    pub fn optimum_requests(&self) -> u64 {
        self.optimum_generation
    }

    /// How many times a segment geometry was made (once per map version).
    pub fn geometries(&self) -> u64 {
        self.geometries.load(Ordering::Relaxed)
    }

    /// The segment geometry of the current map (made here if no lane has
    /// made it yet).
    pub fn segments(&self) -> Arc<Segments> {
        self.geometry.get()
    }

    /// Longest recording among the solvers.
    pub fn frames(&self) -> usize {
        self.answers
            .iter()
            .map(|s| s.frames.len())
            .max()
            .unwrap_or(0)
    }

    /// Whether any solver's result crosses an obstacle.
    pub fn any_infeasible(&self) -> bool {
        self.answers
            .iter()
            .filter_map(|s| s.run.as_ref())
            .any(|r| !r.breakdown.feasible)
    }

    /// The keys of planning, from the key table.
    pub fn commands() -> impl Iterator<Item = &'static Binding> {
        keys::commands_of(Part::Planning)
    }

    /// `r`, `[` and `]`: another seed, and a rerun.
    pub fn event(&mut self, action: Action, q: &mut Queue) -> EventState {
        self.seed = match action {
            Action::Rerun => splitmix(self.seed) % 100_000,
            Action::SeedDown => self.seed.saturating_sub(1),
            Action::SeedUp => self.seed.saturating_add(1),
            _ => return EventState::NotConsumed,
        };
        q.push(Request::Replan { warm: false });
        EventState::Consumed
    }

    /// Another map is open: the answers of the last one go.
    pub fn clear(&mut self) {
        self.answers = Default::default();
    }

    /// Rerun all solvers on `map` within `limits` and `time_limit` (and the optimum if the
    /// problem changed); `warm` starts each from its previous best.
    /// `panic_in` is a test hook: that solver's run panics.
    pub fn replan(
        &mut self,
        map: &Map,
        warm: bool,
        limits: &RunConfig,
        time_limit: Option<std::time::Duration>,
        panic_in: Option<Algorithm>,
        worker: &mut Worker,
    ) {
        self.generation += 1;
        let map = Arc::new(map.clone());
        let before = self.geometry.latest();
        self.geometry = Arc::new(Geometry::new(map.clone(), before, self.geometries.clone()));
        let dim = 2 * map.planner.waypoints;
        for (answer, algorithm) in self.answers.iter_mut().zip(Algorithm::ALL) {
            let warm_start = warm
                .then(|| answer.run.as_ref().map(|r| r.best.clone()))
                .flatten()
                .filter(|b| map.planner.waypoints_auto || b.len() == dim);
            answer.planning = true;
            worker.request(Job {
                generation: self.generation,
                work: Work::Solve(SolveJob {
                    algorithm,
                    map: map.clone(),
                    geometry: self.geometry.clone(),
                    config: limits.for_run(self.seed, warm_start),
                    time_limit,
                    panic_in_run: panic_in == Some(algorithm),
                }),
            });
        }
        // Above the exact search's size the references are asked for
        // instead, once a problem.
        let too_large = map.cells() > optimum::MAX_CELLS;
        if too_large {
            let why = optimum::OptimumError::TooLarge(map.cells()).to_string();
            self.optimum = OptimumState::NotDefined(why);
        } else {
            self.references = References::Off;
        }
        let same = self
            .optimum_map
            .as_deref()
            .is_some_and(|m| optimum::same_problem(m, &map));
        if !same {
            self.optimum_generation += 1;
            self.optimum_map = Some(map.clone());
            let geometry = self.geometry.clone();
            let work = if too_large {
                self.references = References::Pending;
                Work::References { map, geometry }
            } else {
                self.optimum = OptimumState::Pending;
                Work::Optimum {
                    map,
                    geometry,
                    time_limit,
                }
            };
            worker.request(Job {
                generation: self.optimum_generation,
                work,
            });
        }
    }

    /// A solver lane's answer; false (and dropped) if it is stale. A
    /// panic keeps the last run and says what failed where.
    pub fn solved(
        &mut self,
        a: Algorithm,
        generation: u64,
        result: Result<Computed, LanePanic>,
    ) -> bool {
        if generation != self.generation {
            return false;
        }
        let answer = &mut self.answers[a as usize];
        answer.planning = false;
        match result {
            Ok(Computed::Run { run, frames, curve }) => {
                answer.run = Some(*run);
                answer.frames = frames;
                answer.curve = curve;
                answer.error = None;
            }
            Ok(_) => {}
            Err(p) => answer.error = Some(format!("{} failed: {p}", a.name().to_uppercase())),
        }
        true
    }

    /// Every solver has answered the newest request.
    pub fn all_answered(&self) -> bool {
        self.answers.iter().all(|s| !s.planning)
    }

    /// The optimum lane's answer; stale ones are dropped.
    pub fn optimum_found(&mut self, generation: u64, result: Result<Computed, LanePanic>) {
        if generation != self.optimum_generation {
            return;
        }
        if let Ok(Computed::References(runs)) = result {
            self.references = References::Ready(runs);
            return;
        }
        self.optimum = match result {
            Ok(Computed::Optimum(Ok(o))) => OptimumState::Ready(o),
            Ok(Computed::Optimum(Err(e))) => OptimumState::NotDefined(e),
            Err(p) => OptimumState::NotDefined(format!("the optimum failed: {p}")),
            Ok(_) => OptimumState::Pending,
        };
    }
}

/// A well-mixed next seed (SplitMix64), so `r` jumps far.
fn splitmix(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
