//! Layer 4: one run on a map. The exact optimum (cell mode), and planning
//! (a map, its objective and a solver bound into a run).

pub mod optimum;
pub mod planning;
