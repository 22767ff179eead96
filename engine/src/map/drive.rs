//! The settings of a drive (docs/model.md, drives): the `[drive]` table and
//! the obstacle blocks of `[[movers]]` that move on their own.

use std::fmt;

use super::Cell;

/// Most ticks a drive may be given (`max_ticks`).
pub const MAX_TICKS: u32 = 1_000_000;
/// Fastest robot, in cells per tick.
pub const MAX_SPEED: f64 = 1e6;

/// When a drive replans after tick 0.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Replan {
    /// When the rest of the plan is blocked.
    #[default]
    Blocked,
    /// Every tick.
    Every,
    /// Every N ticks (N >= 1), and whenever blocked.
    Ticks(u32),
}

impl fmt::Display for Replan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Replan::Blocked => f.write_str("blocked"),
            Replan::Every => f.write_str("every"),
            Replan::Ticks(n) => write!(f, "{n}"),
        }
    }
}

/// The most ticks between replans (`replan = N`, `--replan N`, `--set
/// replan=N`): one range everywhere, 1..=this.
pub const MAX_REPLAN: u32 = MAX_TICKS;

impl Replan {
    /// `replan = n`: every `n` ticks, if `n` is in 1..=[`MAX_REPLAN`].
    pub fn every_ticks(n: i64) -> Option<Replan> {
        (1..=i64::from(MAX_REPLAN))
            .contains(&n)
            .then_some(Replan::Ticks(n as u32))
    }

    /// What is wrong with a replan value that is none of the three; `got`
    /// as the user wrote it (escaped and cut here).
    pub fn refusal(got: &str) -> String {
        format!(
            "replan must be \"blocked\", \"every\" or a number of ticks 1..={MAX_REPLAN}, got {}",
            crate::text::echo(got)
        )
    }
}

impl std::str::FromStr for Replan {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "blocked" => Ok(Replan::Blocked),
            "every" => Ok(Replan::Every),
            n => n
                .parse::<i64>()
                .ok()
                .and_then(Replan::every_ticks)
                .ok_or_else(|| {
                    // A number as written, a word in quotes, as a map
                    // file's message shows them.
                    let shown = if s.parse::<f64>().is_ok() {
                        s.to_string()
                    } else {
                        format!("{s:?}")
                    };
                    Replan::refusal(&shown)
                }),
        }
    }
}

/// The `[drive]` table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveSettings {
    /// Cells the robot travels per tick, > 0.
    pub speed: f64,
    pub replan: Replan,
    /// Hysteresis: a new plan replaces a still-feasible one only if its
    /// objective is lower by more than this fraction.
    pub margin: f64,
    /// The drive stops after this many ticks if the target is not reached.
    pub max_ticks: u32,
    /// An event without `tick` happens at tick `step * event_ticks`.
    pub event_ticks: u32,
}

impl Default for DriveSettings {
    fn default() -> Self {
        DriveSettings {
            speed: 0.5,
            replan: Replan::Blocked,
            margin: 0.0,
            max_ticks: 1000,
            event_ticks: 10,
        }
    }
}

/// What a mover does when its list of offsets is used up.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Repeat {
    /// Stops.
    #[default]
    Once,
    /// Starts the list again.
    Loop,
    /// Goes through the list backwards with the offsets negated, then
    /// forwards again, and so on.
    Bounce,
}

impl Repeat {
    pub fn name(self) -> &'static str {
        match self {
            Repeat::Once => "once",
            Repeat::Loop => "loop",
            Repeat::Bounce => "bounce",
        }
    }
}

/// An obstacle block that moves on its own (`[[movers]]`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mover {
    /// The obstacle cells that move together, as the map file has them.
    pub cells: Vec<Cell>,
    /// Offsets (dx, dy) in cells, one per move.
    pub steps: Vec<(i32, i32)>,
    /// Ticks between moves, >= 1.
    pub every: u32,
    /// Tick of the first move, >= 1.
    pub first: u32,
    pub repeat: Repeat,
}

impl Mover {
    /// True if the mover is due to move at tick `t`.
    pub fn due(&self, t: u32) -> bool {
        t >= self.first && (t - self.first).is_multiple_of(self.every)
    }

    /// The offset of the `n`-th move that happens (0, 1, ...), or None once
    /// a `once` mover has used its list.
    pub fn offset(&self, n: usize) -> Option<(i32, i32)> {
        let k = self.steps.len();
        match self.repeat {
            Repeat::Once => self.steps.get(n).copied(),
            Repeat::Loop => Some(self.steps[n % k]),
            Repeat::Bounce => {
                let lap = n / k;
                let i = n % k;
                if lap.is_multiple_of(2) {
                    Some(self.steps[i])
                } else {
                    let (dx, dy) = self.steps[k - 1 - i];
                    Some((-dx, -dy))
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mover(repeat: Repeat) -> Mover {
        Mover {
            cells: vec![Cell::new(1, 1)],
            steps: vec![(1, 0), (0, 1)],
            every: 2,
            first: 3,
            repeat,
        }
    }

    #[test]
    fn offsets_follow_the_repeat_rule() {
        let once: Vec<_> = (0..3).map(|n| mover(Repeat::Once).offset(n)).collect();
        assert_eq!(once, vec![Some((1, 0)), Some((0, 1)), None]);
        let looped: Vec<_> = (0..4).map(|n| mover(Repeat::Loop).offset(n)).collect();
        assert_eq!(
            looped,
            vec![Some((1, 0)), Some((0, 1)), Some((1, 0)), Some((0, 1))]
        );
        let bounce: Vec<_> = (0..6).map(|n| mover(Repeat::Bounce).offset(n)).collect();
        assert_eq!(
            bounce,
            vec![
                Some((1, 0)),
                Some((0, 1)),
                Some((0, -1)),
                Some((-1, 0)),
                Some((1, 0)),
                Some((0, 1))
            ]
        );
    }

    #[test]
    fn due_ticks_start_at_first_and_repeat_every() {
        let m = mover(Repeat::Once);
        let due: Vec<u32> = (0..10).filter(|&t| m.due(t)).collect();
        assert_eq!(due, vec![3, 5, 7, 9]);
    }
}
