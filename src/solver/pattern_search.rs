//! Pattern search (paper section III.A).

use serde::{Deserialize, Serialize};

/// Settings (the `[planner.ps]` table). Placeholder until the solver lands.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PsSettings {}

impl PsSettings {
    /// Checks every value; the error names the bad one.
    pub fn validate(&self) -> Result<(), String> {
        Ok(())
    }
}
