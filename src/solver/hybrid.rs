//! MATLAB's `HybridFcn` for `ga` and `particleswarm`: when the global search
//! ends, a pattern search starts from its best point (an option; see
//! docs/solvers.md for what it is worth on the built-in maps).

use rand_chacha::ChaCha8Rng;

use super::driver::{Counted, Solver};
use super::pattern_search::{PatternSearch, PsSettings};
use super::{Candidates, Problem, Stop};
use super::{Cost, Ranking};

/// A global solver followed by one local pattern search from its best point.
///
/// The global phase ends when the global solver stops by itself (stall) or
/// uses up its own default iterations or evaluations; the pattern search then
/// runs with its own per-search limits (`iterations_per_variable`,
/// `evaluations_per_variable`) and no restarts. The result is never worse
/// than the global phase's best: the search starts there.
pub struct Hybrid {
    global: Box<dyn Solver>,
    settings: PsSettings,
    ranking: Ranking,
    /// The global solver's own iteration and evaluation limits.
    global_limits: (usize, usize),
    global_iterations: usize,
    local: Option<PatternSearch>,
}

impl Hybrid {
    /// `global`, then pattern search with `settings` (restarts are ignored).
    pub fn new(global: Box<dyn Solver>, settings: &PsSettings, ranking: Ranking) -> Self {
        Hybrid {
            global,
            settings: PsSettings {
                restarts: 0,
                ..settings.clone()
            },
            ranking,
            global_limits: (0, 0),
            global_iterations: 0,
            local: None,
        }
    }

    fn begin_local(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng) {
        let mut ps =
            PatternSearch::new(&self.settings, self.ranking, self.global.best().0.to_vec());
        ps.start(problem, rng);
        self.local = Some(ps);
    }
}

impl Solver for Hybrid {
    fn start(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng) {
        self.global_limits = self.global.default_limits(problem.dim());
        self.global.start(problem, rng);
    }

    fn step(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng) -> Option<Stop> {
        if let Some(ps) = &mut self.local {
            return ps.step(problem, rng);
        }
        let own = self.global.step(problem, rng);
        self.global_iterations += 1;
        let (iterations, evaluations) = self.global_limits;
        if own.is_some()
            || self.global_iterations >= iterations
            || problem.evaluations() >= evaluations
        {
            self.begin_local(problem, rng);
        }
        None
    }

    fn best(&self) -> (&[f64], Cost) {
        match &self.local {
            Some(ps) => ps.best(),
            None => self.global.best(),
        }
    }

    fn candidates(&self) -> Candidates<'_> {
        match &self.local {
            Some(ps) => ps.candidates(),
            None => self.global.candidates(),
        }
    }

    fn default_limits(&self, dim: usize) -> (usize, usize) {
        let (gi, ge) = self.global.default_limits(dim);
        let s = &self.settings;
        (
            gi.saturating_add(s.iterations_per_variable.saturating_mul(dim)),
            ge.saturating_add(s.evaluations_per_variable.saturating_mul(dim)),
        )
    }
}
