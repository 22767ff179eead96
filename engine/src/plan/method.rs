//! What plans a path, by one name everywhere: one of the paper's solvers,
//! the exact optimum (cell mode), or one of the two references of model
//! section 10 (A* and any-angle). Experiments, drives and suites report
//! one entry per method under these names.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::reference::ReferencePlanner;
use crate::solver::Algorithm;

/// A planner: a solver, the exact optimum, or a reference planner.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Method {
    Solver(Algorithm),
    /// The exact optimum (cell mode).
    Exact,
    /// A* or any-angle: deterministic, whatever the seed.
    Reference(ReferencePlanner),
}

impl Method {
    /// The three solvers and the exact optimum, in table order (what a
    /// drive runs unless told).
    pub const ALL: [Method; 4] = [
        Method::Solver(Algorithm::Ps),
        Method::Solver(Algorithm::Ga),
        Method::Solver(Algorithm::Pso),
        Method::Exact,
    ];

    /// The two references, A* first.
    pub const REFERENCES: [Method; 2] = [
        Method::Reference(ReferencePlanner::Astar),
        Method::Reference(ReferencePlanner::AnyAngle),
    ];

    /// Every method, in table order: solvers, the exact optimum, the
    /// references.
    pub const EVERY: [Method; 6] = [
        Method::Solver(Algorithm::Ps),
        Method::Solver(Algorithm::Ga),
        Method::Solver(Algorithm::Pso),
        Method::Exact,
        Method::Reference(ReferencePlanner::Astar),
        Method::Reference(ReferencePlanner::AnyAngle),
    ];

    /// Short name, as on the command line: `ps`, `ga`, `pso`, `exact`,
    /// `astar`, `anyangle`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Solver(a) => a.name(),
            Method::Exact => "exact",
            Method::Reference(r) => r.name(),
        }
    }

    /// Name in tables.
    pub fn label(self) -> &'static str {
        match self {
            Method::Solver(a) => a.label(),
            Method::Exact => "Exact optimum (reference)",
            Method::Reference(r) => r.label(),
        }
    }

    /// The solver, for a solver.
    pub fn solver(self) -> Option<Algorithm> {
        match self {
            Method::Solver(a) => Some(a),
            _ => None,
        }
    }

    /// The reference planner, for a reference.
    pub fn reference(self) -> Option<ReferencePlanner> {
        match self {
            Method::Reference(r) => Some(r),
            _ => None,
        }
    }

    /// True if the method draws no random numbers: the same map gives the
    /// same path whatever the seed, so a study runs it once.
    pub fn is_deterministic(self) -> bool {
        !matches!(self, Method::Solver(_))
    }
}

impl From<Algorithm> for Method {
    fn from(a: Algorithm) -> Method {
        Method::Solver(a)
    }
}

impl From<ReferencePlanner> for Method {
    fn from(r: ReferencePlanner) -> Method {
        Method::Reference(r)
    }
}

/// A solver's method equals the solver: `summary.algorithm == Algorithm::Ps`.
impl PartialEq<Algorithm> for Method {
    fn eq(&self, other: &Algorithm) -> bool {
        *self == Method::Solver(*other)
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Method::EVERY
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                format!("unknown planner {s:?} (use ps, ga, pso, exact, astar or anyangle)")
            })
    }
}

impl Serialize for Method {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for Method {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        name.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back() {
        for m in Method::EVERY {
            assert_eq!(m.name().parse::<Method>(), Ok(m));
        }
        assert!("dijkstra".parse::<Method>().is_err());
        assert_eq!(Method::Solver(Algorithm::Ga), Algorithm::Ga);
        assert!(Method::REFERENCES.iter().all(|m| m.is_deterministic()));
    }
}
