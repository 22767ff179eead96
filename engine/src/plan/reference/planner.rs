//! The two references as planners beside the solvers (model contract,
//! section 10): which one, and one run of it scored by the paper's
//! objective (section 5), so that its numbers compare with a solver's.
//!
//! A reference draws no random numbers: the same map gives the same path,
//! whatever the seed. Its time is its whole search, the grid and the
//! line-of-sight tables it builds included; the any-angle planner runs its
//! own A* search (`anyangle::plan`), so its time never borrows A*'s.

use std::fmt;
use std::str::FromStr;
use std::time::{Duration, Instant};

use crate::map::Map;
use crate::objective::{Breakdown, Evaluator};
use crate::reference::{ReferencePath, anyangle, astar};

/// One of the two reference planners.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ReferencePlanner {
    /// The benchmark's 8-connected A* without corner cutting ([`astar`]).
    Astar,
    /// Any-angle paths between cell centres ([`anyangle`]).
    AnyAngle,
}

impl ReferencePlanner {
    pub const ALL: [ReferencePlanner; 2] = [ReferencePlanner::Astar, ReferencePlanner::AnyAngle];

    /// Short name, as on the command line: `astar`, `anyangle`.
    pub fn name(self) -> &'static str {
        match self {
            ReferencePlanner::Astar => "astar",
            ReferencePlanner::AnyAngle => "anyangle",
        }
    }

    /// Name in tables.
    pub fn label(self) -> &'static str {
        match self {
            ReferencePlanner::Astar => "A* (reference)",
            ReferencePlanner::AnyAngle => "Any-angle (reference)",
        }
    }

    /// The planner's path on `map` from its start to its target, or None
    /// when it finds none.
    pub fn plan(self, map: &Map) -> Option<ReferencePath> {
        match self {
            ReferencePlanner::Astar => astar::plan(map),
            ReferencePlanner::AnyAngle => anyangle::plan(map),
        }
    }
}

impl fmt::Display for ReferencePlanner {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ReferencePlanner {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        ReferencePlanner::ALL
            .into_iter()
            .find(|r| r.name() == s)
            .ok_or_else(|| format!("unknown reference {s:?} (use astar or anyangle)"))
    }
}

/// One run of a reference planner on a map.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceRun {
    pub planner: ReferencePlanner,
    /// The planner's path, None when it found none.
    pub path: Option<ReferencePath>,
    /// The path scored by the paper's objective; without a path, an
    /// infeasible breakdown with every term infinite and no points
    /// ([`no_path`]).
    pub breakdown: Breakdown,
    /// The planner's search, from the map to its path (the scoring is not
    /// in it).
    pub elapsed: Duration,
}

impl ReferenceRun {
    /// Nodes the planner's searches expanded (0 without a path).
    pub fn expanded(&self) -> usize {
        self.path.as_ref().map_or(0, |p| p.expanded)
    }
}

/// `planner` on `map`, its path scored by `ev`, an evaluator of `map`'s
/// objective (`Evaluator::new(map)`, or one that shares its segment
/// geometry: the start, target and waypoint count of the evaluator do not
/// matter, since the path's points are scored as they are).
pub fn run(planner: ReferencePlanner, map: &Map, ev: &mut Evaluator) -> ReferenceRun {
    let began = Instant::now();
    let path = planner.plan(map);
    let elapsed = began.elapsed();
    let breakdown = match &path {
        Some(p) => ev.breakdown_of_points(p.points.clone()),
        None => no_path(),
    };
    ReferenceRun {
        planner,
        path,
        breakdown,
        elapsed,
    }
}

/// The breakdown of a planner that found no path: infeasible, every term
/// infinite (null in JSON), no points.
pub fn no_path() -> Breakdown {
    Breakdown {
        objective: f64::INFINITY,
        length: f64::INFINITY,
        smoothness: f64::INFINITY,
        safety: f64::INFINITY,
        clearance: f64::INFINITY,
        feasible: false,
        points: Vec::new(),
        cells: None,
    }
}

/// The lower objective of the runs that found a path, and its planner:
/// what gaps are measured against where the exact optimum cannot run
/// (docs/model.md, references). A tie goes to the earlier run.
pub fn best_of(runs: &[ReferenceRun]) -> Option<(ReferencePlanner, f64)> {
    runs.iter()
        .filter(|r| r.path.is_some() && r.breakdown.objective.is_finite())
        .map(|r| (r.planner, r.breakdown.objective))
        .fold(None, |best, (p, f)| match best {
            Some((_, g)) if g <= f => best,
            _ => Some((p, f)),
        })
}
