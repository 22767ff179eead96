//! The three solvers of the paper (section III) and the driver that runs them.
//!
//! A solver only knows how to take one step over a [`Problem`]; the driver owns
//! the loop, the budget, the cancel flag and the observer.

use crate::objective::Cost;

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
}

pub mod genetic;
pub mod pattern_search;
pub mod swarm;

pub use genetic::GaSettings;
pub use pattern_search::PsSettings;
pub use swarm::PsoSettings;
