//! Particle swarm optimization (paper section III.C, eq. 6-7).

use serde::{Deserialize, Serialize};

/// Settings (the `[planner.pso]` table). Placeholder until the solver lands.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PsoSettings {}

impl PsoSettings {
    /// Checks every value; the error names the bad one.
    pub fn validate(&self) -> Result<(), String> {
        Ok(())
    }
}
