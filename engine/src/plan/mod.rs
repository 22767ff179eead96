//! Layer 4: one run on a map. The exact optimum (cell mode), and planning
//! (a map, its objective and a solver bound into a run). The references
//! where the exact search cannot run: A* and any-angle, with the path shape
//! they share. The names of every planner (`method`: a solver, the exact
//! optimum, a reference).

pub mod method;
pub mod optimum;
pub mod planning;
pub mod reference;
