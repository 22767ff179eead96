//! What moves the TUI's simulated time on: the drive's ticks and the
//! animation's frames.

use std::time::{Duration, Instant};

/// What moves the TUI's simulated time on. The loop sends a tick when the
/// next one is due; with `Wall` a tick that comes early (for a status
/// message) waits for its time, with `Ticks` every tick of the loop is one
/// tick of the drive or one frame of the animation (tests render fixed ticks
/// that way, never the wall clock).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Clock {
    Wall,
    Ticks,
}

impl Clock {
    /// Whether a tick of the loop is the time for the next step of what
    /// plays, last moved at `at`, every `every` (always, with
    /// [`Clock::Ticks`]).
    pub fn due(self, at: Instant, every: Duration) -> bool {
        self == Clock::Ticks || at.elapsed() + Duration::from_millis(1) >= every
    }
}

/// The pause between two ticks at `per_second`.
pub fn period(per_second: u32) -> Duration {
    Duration::from_secs(1) / per_second.max(1)
}
