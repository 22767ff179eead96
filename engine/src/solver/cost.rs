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

    /// Total order of candidates under `ranking`; a NaN sorts after every
    /// number, whatever its sign bit (a NaN's sign is arbitrary).
    pub fn compare(&self, other: &Cost, ranking: Ranking) -> Ordering {
        match ranking {
            Ranking::Literal => worst_nan(self.objective, other.objective),
            Ranking::Guided => worst_nan(self.violation, other.violation)
                .then(worst_nan(self.objective, other.objective)),
        }
    }

    /// True if `self` ranks strictly before `other`.
    pub fn better(&self, other: &Cost, ranking: Ranking) -> bool {
        self.compare(other, ranking) == Ordering::Less
    }
}

/// `a` against `b` in the total order of floats, but with every NaN after
/// every number (`f64::total_cmp` puts a NaN with the sign bit set first).
fn worst_nan(a: f64, b: f64) -> Ordering {
    match (a.is_nan(), b.is_nan()) {
        (true, true) => Ordering::Equal,
        (true, false) => Ordering::Greater,
        (false, true) => Ordering::Less,
        (false, false) => a.total_cmp(&b),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nan_ranks_worst_whatever_its_sign() {
        let negative_nan = -f64::NAN;
        assert!(negative_nan.is_sign_negative());
        for nan in [f64::NAN, negative_nan] {
            for ranking in [Ranking::Guided, Ranking::Literal] {
                let bad = Cost {
                    objective: nan,
                    violation: 0.0,
                };
                for x in [f64::NEG_INFINITY, -1.0, 0.0, 1e300, f64::INFINITY] {
                    let good = Cost {
                        objective: x,
                        violation: 0.0,
                    };
                    assert!(good.better(&bad, ranking), "{x} before {nan}");
                    assert!(!bad.better(&good, ranking), "{nan} not before {x}");
                }
            }
            let bad = Cost {
                objective: 1.0,
                violation: nan,
            };
            assert!(Cost::unconstrained(5.0).better(&bad, Ranking::Guided));
        }
    }
}
