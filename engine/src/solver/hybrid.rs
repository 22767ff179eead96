//! MATLAB's `HybridFcn` for `ga` and `particleswarm`: when the global search
//! ends, a pattern search starts from its best point (an option; see
//! docs/solvers.md for what it is worth on the built-in maps).

use rand_chacha::ChaCha8Rng;

use super::Stop;
use super::executor::{Executor, Solver};
use super::pattern_search::{PatternSearch, PsSettings};

/// `global`, then one pattern search with `settings` (restarts ignored)
/// from the best point: two phases of one run on `executor`. The reason
/// the run stopped.
///
/// The global phase ends when the global solver stops by itself (stall) or
/// uses up its own default iterations or evaluations; the pattern search
/// then runs with its own per-search limits (`iterations_per_variable`,
/// `evaluations_per_variable`). A configuration that leaves a limit open
/// allows the sum of the two. The result is never worse than the global
/// phase's best: the search starts there.
pub fn execute_hybrid(
    global: &mut dyn Solver,
    settings: &PsSettings,
    executor: &mut Executor<'_, '_>,
    dim: usize,
    rng: &mut ChaCha8Rng,
) -> Stop {
    let settings = PsSettings {
        restarts: 0,
        ..settings.clone()
    };
    let (gi, ge) = global.default_limits(dim);
    let local_limits = (
        settings.iterations_per_variable.saturating_mul(dim),
        settings.evaluations_per_variable.saturating_mul(dim),
    );
    // Both phases count from the start of the run.
    let (ri, re) = executor.limits_with((
        gi.saturating_add(local_limits.0),
        ge.saturating_add(local_limits.1),
    ));
    executor.phase(global, (gi.min(ri), ge.min(re)), rng);
    if let Some(stop) = executor.spent() {
        return stop;
    }
    let mut local = PatternSearch::new(&settings, executor.best().0.to_vec());
    executor.phase(&mut local, (ri, re), rng)
}
