//! Genetic algorithm (paper section III.B).

use serde::{Deserialize, Serialize};

/// Settings (the `[planner.ga]` table). Placeholder until the solver lands.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GaSettings {}

impl GaSettings {
    /// Checks every value; the error names the bad one.
    pub fn validate(&self) -> Result<(), String> {
        Ok(())
    }
}
