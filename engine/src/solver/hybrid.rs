//! MATLAB's `HybridFcn` for `ga` and `particleswarm`: when the global search
//! ends, a pattern search starts from its best point (an option; see
//! docs/solvers.md for what it is worth on the built-in maps).

use rand_chacha::ChaCha8Rng;

use super::driver::{Controls, Driver, Limits, Outcome, Solver};
use super::pattern_search::{PatternSearch, PsSettings};
use super::{Observer, Problem};

/// `global`, then one pattern search with `settings` (restarts ignored)
/// from the best point: two drives in a row over one counted problem.
///
/// The global phase ends when the global solver stops by itself (stall) or
/// uses up its own default iterations or evaluations; the pattern search
/// then runs with its own per-search limits (`iterations_per_variable`,
/// `evaluations_per_variable`). The budget, when it leaves a limit open,
/// allows the sum of the two. The result is never worse than the global
/// phase's best: the search starts there.
pub fn drive_hybrid(
    global: &mut dyn Solver,
    settings: &PsSettings,
    problem: &mut dyn Problem,
    controls: &Controls<'_>,
    observer: &mut dyn Observer,
    rng: &mut ChaCha8Rng,
) -> Outcome {
    let settings = PsSettings {
        restarts: 0,
        ..settings.clone()
    };
    let dim = problem.dim();
    let (gi, ge) = global.default_limits(dim);
    let defaults = (
        gi.saturating_add(settings.iterations_per_variable.saturating_mul(dim)),
        ge.saturating_add(settings.evaluations_per_variable.saturating_mul(dim)),
    );
    let limits = Limits::new(&controls.budget, defaults);
    let mut driver = Driver::new(problem, limits, controls, observer);
    driver.start(global, rng);
    if let Some(stop) = driver.run_phase(global, (gi, ge), rng) {
        return driver.finish(stop);
    }
    let mut local = PatternSearch::new(&settings, controls.ranking, driver.best().0.to_vec());
    driver.start(&mut local, rng);
    let stop = driver.run(&mut local, rng);
    driver.finish(stop)
}
