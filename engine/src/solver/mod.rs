//! The three solvers of the paper (section III) and the executor that runs
//! them.
//!
//! A solver only knows how to take one step over a [`Problem`]; the
//! executor owns the loop, the limits, the cancel flag, the deadline and the
//! observer (as argmin's executor does). Inside this layer the files use
//! each other in one direction: `bounds` and `cost` at the bottom, then
//! `memo`, `counted` (the problem as a run sees it), `executor`, `local`
//! (the descent), `operators`, and the solvers on top.

use std::fmt;
use std::str::FromStr;

use serde::Serialize;

pub mod bounds;
mod config;
mod cost;
mod counted;
pub mod executor;
pub mod extensions;
pub mod genetic;
pub mod hybrid;
mod local;
mod memo;
mod operators;
pub mod pattern_search;
pub mod refine;
pub mod swarm;

pub use config::{Progress, RunConfig};
pub use cost::{Cost, Ranking};
pub use counted::{Counted, REFUSED, WATCH_EVERY};
pub use executor::{Executor, Outcome, Solver, execute};
pub use extensions::{EXTENSIONS, Extensions, GlobalExtensions, HasExtensions};

pub use genetic::{GaSettings, Genetic, Selection};
pub use operators::Encoding;
pub use pattern_search::{PatternSearch, PollOrder, PsSettings};
pub use refine::Refine;
pub use swarm::{PsoSettings, Swarm};

/// What a solver minimizes: a box-bounded decision vector and its [`Cost`].
///
/// `cost` takes `&mut self` so that an implementation may reuse buffers and
/// caches between calls (the objective is the hot path of every solver).
pub trait Problem {
    /// Lower bounds, one per decision variable.
    fn lower(&self) -> &[f64];
    /// Upper bounds, one per decision variable.
    fn upper(&self) -> &[f64];
    /// The cost of a decision vector of length `lower().len()`.
    fn cost(&mut self, z: &[f64]) -> Cost;
    /// Number of decision variables.
    fn dim(&self) -> usize {
        self.lower().len()
    }
    /// True if the cost is constant on every unit cell [k, k+1) of each
    /// coordinate, the last one closed (cell mode, docs/model.md, paths and the decision vector).
    /// Solvers may then search cell centres only.
    fn cell_constant(&self) -> bool {
        false
    }
    /// How the candidates of this problem are ranked (docs/model.md,
    /// rankings): the solvers compare by it.
    fn ranking(&self) -> Ranking {
        Ranking::Guided
    }
    /// Fast single-waypoint moves, where the problem offers them (cell
    /// mode on maps of at most 1024 cells).
    fn waypoint_moves(&mut self) -> Option<&mut dyn WaypointMoves> {
        None
    }
}

/// Moves of one waypoint (the coordinate pair 2j, 2j + 1) from a current
/// point, for local descents: a probe recomputes only what the move
/// changes, and its cost equals [`Problem::cost`] of the moved vector
/// exactly.
pub trait WaypointMoves {
    /// Makes `z` the current point and returns its cost.
    fn load(&mut self, z: &[f64]) -> Cost;
    /// The cost of the current point with waypoint `waypoint` (< m) at
    /// (x, y); with `free_only`, None (nothing evaluated, nothing to commit)
    /// when (x, y) is inside an obstacle, where every path is infeasible.
    /// Only after [`WaypointMoves::load`].
    fn probe(&mut self, waypoint: usize, x: f64, y: f64, free_only: bool) -> Option<Cost>;
    /// Makes the last probed point the current one.
    fn commit(&mut self);
    /// The current point's tuple of cells as one number: packed where it
    /// fits in 64 bits (equal keys, equal cells), else hashed (equal cells,
    /// equal keys; two tuples share a key only by chance). The local
    /// descents use it to skip a pass they know cannot improve, so a
    /// chance collision costs an improvement, never a wrong cost.
    fn key(&self) -> Option<u64>;
    /// A window move: the point whose every waypoint lies in a free cell
    /// within `radius` cells (in x and in y) of the current point's that
    /// minimizes the objective among the feasible ones, found by dynamic
    /// programming over the waypoints where every term but safety is a sum
    /// over segments (None inside when the window holds no feasible
    /// point), with the number of segment terms it looked up. None when the
    /// problem has no such decomposition or when it would take more than
    /// `max_lookups` lookups (nothing is computed then). The current point
    /// stays; the result's cost is not given (evaluate it to compare, as
    /// sums in another order can differ in the last bit).
    fn best_within(
        &mut self,
        _radius: usize,
        _max_lookups: usize,
    ) -> Option<(Option<Vec<f64>>, usize)> {
        None
    }
}

/// The paper's three methods.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Algorithm {
    /// Pattern search (section III.A).
    Ps,
    /// Genetic algorithm (section III.B).
    Ga,
    /// Particle swarm optimization (section III.C).
    Pso,
}

impl Algorithm {
    pub const ALL: [Algorithm; 3] = [Algorithm::Ps, Algorithm::Ga, Algorithm::Pso];

    /// Short name, as on the command line: `ps`, `ga`, `pso`.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Ps => "ps",
            Algorithm::Ga => "ga",
            Algorithm::Pso => "pso",
        }
    }

    /// Name as in the paper's tables.
    pub fn label(self) -> &'static str {
        match self {
            Algorithm::Ps => "Pattern Search",
            Algorithm::Ga => "Genetic Algorithm",
            Algorithm::Pso => "Particle Swarm Optimization",
        }
    }
}

impl fmt::Display for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Algorithm::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| format!("unknown algorithm {s:?} (use ps, ga or pso)"))
    }
}

/// Why a run stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stop {
    MaxIterations,
    MaxEvaluations,
    MeshTolerance,
    StepTolerance,
    FunctionTolerance,
    Stall,
    TimeLimit,
    Cancelled,
}

impl Stop {
    pub fn name(self) -> &'static str {
        match self {
            Stop::MaxIterations => "max-iterations",
            Stop::MaxEvaluations => "max-evaluations",
            Stop::MeshTolerance => "mesh-tolerance",
            Stop::StepTolerance => "step-tolerance",
            Stop::FunctionTolerance => "function-tolerance",
            Stop::Stall => "stall",
            Stop::TimeLimit => "time-limit",
            Stop::Cancelled => "cancelled",
        }
    }
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The best objective after one iteration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TracePoint {
    pub iteration: usize,
    pub evaluations: usize,
    pub best: f64,
}

/// What a solver is looking at in the current iteration, for animation.
#[derive(Clone, Copy, Debug)]
pub enum Candidates<'a> {
    /// Pattern search: the current point, its poll points and the mesh size.
    Poll {
        center: &'a [f64],
        points: &'a [Vec<f64>],
        mesh: f64,
    },
    /// Genetic algorithm: the decoded population.
    Population(&'a [Vec<f64>]),
    /// Particle swarm: positions and velocities.
    Swarm {
        positions: &'a [Vec<f64>],
        velocities: &'a [Vec<f64>],
    },
}

/// One iteration as an observer sees it.
#[derive(Clone, Copy, Debug)]
pub struct Iteration<'a> {
    pub iteration: usize,
    pub evaluations: usize,
    pub best: &'a [f64],
    pub best_cost: Cost,
    pub candidates: Candidates<'a>,
}

/// Sees every iteration of a run, without the solver knowing who watches.
pub trait Observer {
    fn observe(&mut self, iteration: &Iteration<'_>);
}

impl<F: FnMut(&Iteration<'_>)> Observer for F {
    fn observe(&mut self, iteration: &Iteration<'_>) {
        self(iteration)
    }
}

/// An observer that ignores everything.
pub struct NoObserver;

impl Observer for NoObserver {
    fn observe(&mut self, _: &Iteration<'_>) {}
}
