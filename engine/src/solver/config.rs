//! How a run is held: the one configuration type of every run in the
//! engine, from one solver run to an experiment over many seeds.

use std::fmt;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Where a run starts, its limits, when it must end and who may end it
/// early. A study made of many runs (an experiment, a suite, a drive) takes
/// one too: each run gets the study's deadline, cancel flag and progress,
/// with its own seed and warm start.
#[derive(Clone, Debug, Default)]
pub struct RunConfig {
    /// The seed of the run's random stream (a study varies it per run).
    pub seed: u64,
    /// A decision vector to start from (replanning after a change of the
    /// map); one of another length is ignored.
    pub warm_start: Option<Vec<f64>>,
    /// Iterations at most; None leaves the solver's own limit.
    pub max_iterations: Option<usize>,
    /// Evaluations at most; None leaves the solver's own limit.
    pub max_evaluations: Option<usize>,
    /// The run ends here with its best so far (stop `time-limit`); a study
    /// fails once it passes.
    pub deadline: Option<Instant>,
    /// Set to true from another thread to end the run within a few hundred
    /// evaluations (stop `cancelled`).
    pub cancel: Option<Arc<AtomicBool>>,
    /// Called once after every run of a study and after every exact
    /// optimum it computes (a progress bar).
    pub progress: Option<Progress>,
}

impl RunConfig {
    /// A run with `seed` and no limits of its own.
    pub fn seeded(seed: u64) -> Self {
        RunConfig {
            seed,
            ..RunConfig::default()
        }
    }

    /// This configuration, ending at `deadline`.
    pub fn until(mut self, deadline: Option<Instant>) -> Self {
        self.deadline = deadline;
        self
    }

    /// This configuration, ending `limit` from now (None: no deadline).
    pub fn within(self, limit: Option<Duration>) -> Self {
        self.until(limit.map(|l| Instant::now() + l))
    }

    /// The same limits, deadline, cancel flag and progress for another run
    /// of a study: its own seed and warm start.
    pub fn for_run(&self, seed: u64, warm_start: Option<Vec<f64>>) -> Self {
        RunConfig {
            seed,
            warm_start,
            ..self.clone()
        }
    }

    /// True once the deadline has passed or the cancel flag is set.
    pub fn ended(&self) -> bool {
        self.cancelled() || self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// True once the cancel flag is set.
    pub fn cancelled(&self) -> bool {
        self.cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// Report one finished run (or exact optimum) to the progress bar.
    pub fn ticked(&self) {
        if let Some(p) = &self.progress {
            (p.0)();
        }
    }
}

/// What a study calls after each run: shared between the threads that run
/// it.
#[derive(Clone)]
pub struct Progress(pub Arc<dyn Fn() + Send + Sync>);

impl fmt::Debug for Progress {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("Progress(..)")
    }
}
