//! What a solver compares: a candidate's cost (objective and violation)
//! and the ranking that orders costs.

use std::cmp::Ordering;

use serde::{Deserialize, Serialize};

/// How solvers rank candidates (docs/model.md, rankings).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Ranking {
    /// Feasible before infeasible; infeasible ones by how badly they violate,
    /// then by objective. Never changes which feasible path is best.
    #[default]
    Guided,
    /// The plain objective, as the paper prints it.
    Literal,
}

/// What a solver sees of a candidate: the section 5 objective and a measure
/// of violation, 0 exactly when the path is feasible.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cost {
    pub objective: f64,
    /// Length of path inside obstacle cells plus the number of waypoints
    /// inside obstacles; 0 if and only if the path is feasible.
    pub violation: f64,
}

impl Cost {
    /// A cost with no violation (for problems without constraints).
    pub fn unconstrained(objective: f64) -> Self {
        Cost {
            objective,
            violation: 0.0,
        }
    }

    pub fn feasible(&self) -> bool {
        self.violation == 0.0
    }

    /// Total order of candidates under `ranking`; NaN sorts last.
    pub fn compare(&self, other: &Cost, ranking: Ranking) -> Ordering {
        match ranking {
            Ranking::Literal => self.objective.total_cmp(&other.objective),
            Ranking::Guided => self
                .violation
                .total_cmp(&other.violation)
                .then(self.objective.total_cmp(&other.objective)),
        }
    }

    /// True if `self` ranks strictly before `other`.
    pub fn better(&self, other: &Cost, ranking: Ranking) -> bool {
        self.compare(other, ranking) == Ordering::Less
    }
}
