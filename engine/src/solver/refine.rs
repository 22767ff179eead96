//! A continuous refinement: pattern search on a shrinking mesh over the 2m
//! coordinates, from the best of a few given points. It runs after the cell
//! phase of a continuous-mode plan (`cells_first`), and on the exact cell
//! optimum for the refined reference. An extension, not in the paper.
//!
//! The search moves only to points ranked strictly better than where it
//! stands, so it never returns a point ranked worse than the best it was
//! given; with the guided ranking a feasible start stays feasible.

use rand_chacha::ChaCha8Rng;

use super::counted::Counted;
use super::executor::Solver;
use super::pattern_search::{PatternSearch, PollOrder, PsSettings};
use super::{Candidates, Problem, Stop};

/// Mesh size of the refinement's first poll, in cells: half a cell, since
/// it starts at a point that no one-cell move improves.
pub const REFINE_INITIAL_MESH: f64 = 0.5;

/// One local pattern search (no restarts, no polish) with the diagonal
/// moves of each waypoint, in a random order, from the best of `from`.
pub struct Refine {
    from: Vec<Vec<f64>>,
    search: PatternSearch,
}

impl Refine {
    /// The settings of the search: the defaults of pattern search as one
    /// local search, starting at half a cell.
    pub fn settings() -> PsSettings {
        PsSettings {
            restarts: 0,
            complete_poll: false,
            diagonals: true,
            poll_radius: 1,
            poll_order: PollOrder::Random,
            initial_mesh: REFINE_INITIAL_MESH,
            ext: PsSettings::default().ext.plain(),
            ..PsSettings::default()
        }
    }

    /// A refinement from the best of `from` (points of another length are
    /// left out).
    pub fn new(from: Vec<Vec<f64>>) -> Self {
        let first = from.first().cloned().unwrap_or_default();
        Refine {
            search: PatternSearch::new(&Refine::settings(), first),
            from,
        }
    }
}

impl Solver for Refine {
    fn start(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng) {
        let dim = problem.dim();
        for z in self.from.iter().filter(|z| z.len() == dim) {
            problem.cost(z);
        }
        let best = problem.best().0.to_vec();
        self.search = PatternSearch::new(&Refine::settings(), best);
        self.search.start(problem, rng);
    }

    fn step(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng) -> Option<Stop> {
        self.search.step(problem, rng)
    }

    fn candidates(&self) -> Candidates<'_> {
        self.search.candidates()
    }

    fn default_limits(&self, dim: usize) -> (usize, usize) {
        self.search.default_limits(dim)
    }
}
