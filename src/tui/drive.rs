//! The drive control (docs/model.md, drives): `g` plays and pauses the
//! robots of the panes, `.` runs one tick, `+` and `-` change the speed and
//! `G` goes back to tick 0. Each tick is computed by the worker's drive
//! lane, so keys and redraws never wait for its replans; the tick carries a
//! generation, and a tick computed for robots that have changed since (an
//! edit, a reset, Esc) is dropped.

use std::sync::Arc;
use std::time::{Duration, Instant};

use evopath_engine::drive::Drive;
use evopath_engine::map::Map;

mod robots;

pub use robots::{Follow, Robots, overviews, short_state, state, step_all};

use super::action::Action;
use super::clock::{Clock, period};
use super::component::{EventState, Part, Queue, Request};
use super::keys::{self, Binding};
use super::occupancy::Occupancy;
use super::worker::{Job, LanePanic, Work, Worker};

/// The speeds `+` and `-` choose from, in ticks per second.
pub const SPEEDS: [u32; 7] = [1, 2, 4, 8, 16, 32, 64];

/// The speed a drive starts at (an index into [`SPEEDS`]): 4 ticks a second.
pub const DEFAULT_SPEED: usize = 2;

/// The robots, once `g`, `.` or `G` started them, and their clock.
pub struct DriveControl {
    robots: Option<Robots>,
    /// The speed the next drive starts at (an index into [`SPEEDS`]).
    speed: usize,
    /// When the robots last ran a tick.
    at: Instant,
    /// Bumped whenever the robots change under a tick being computed, so
    /// that its answer is dropped.
    generation: u64,
}

impl Default for DriveControl {
    fn default() -> Self {
        DriveControl {
            robots: None,
            speed: DEFAULT_SPEED,
            at: Instant::now(),
            generation: 0,
        }
    }
}

impl DriveControl {
    pub fn robots(&self) -> Option<&Robots> {
        self.robots.as_ref()
    }

    /// The keys of the drive, from the key table.
    pub fn commands() -> impl Iterator<Item = &'static Binding> {
        keys::commands_of(Part::Drive)
    }

    /// `g`, `.`, `+`, `-` and `G` on `map` with the solvers' `seed`.
    pub fn event(
        &mut self,
        action: Action,
        (map, seed): (&Map, u64),
        worker: &mut Worker,
        q: &mut Queue,
    ) -> EventState {
        match action {
            Action::Play => self.play(map, seed, q),
            Action::Step => self.step_once(map, seed, worker, q),
            Action::Faster => self.change_speed(true, q),
            Action::Slower => self.change_speed(false, q),
            Action::ResetDrive => {
                self.start(map, seed);
                q.push(Request::Say(
                    "drive at the start: g plays, . runs tick 0".into(),
                ));
            }
            _ => return EventState::NotConsumed,
        }
        EventState::Consumed
    }

    /// New robots at tick 0, paused.
    fn start(&mut self, map: &Map, seed: u64) -> &mut Robots {
        self.generation += 1;
        self.robots.insert(Robots::new(map, seed, self.speed))
    }

    /// Esc: the robots go; what was stopped, if anything.
    pub fn cancel(&mut self) -> Option<&'static str> {
        self.generation += 1;
        self.robots.take().map(|_| "drive stopped")
    }

    /// Stop the clock (the animation takes the screen).
    pub fn pause(&mut self) {
        if let Some(d) = &mut self.robots {
            d.playing = false;
        }
    }

    /// How long until the next tick is due, while the drive plays.
    pub fn wait(&self) -> Option<Duration> {
        self.robots
            .as_ref()
            .filter(|d| d.playing && !d.stepping)
            .map(|d| period(d.ticks_per_second()).saturating_sub(self.at.elapsed()))
    }

    /// A tick of the loop: ask for the robots' next tick when it is due;
    /// true if one was asked for.
    pub fn on_tick(&mut self, clock: Clock, worker: &mut Worker) -> bool {
        let due = self.robots.as_ref().is_some_and(|d| {
            d.playing && !d.stepping && clock.due(self.at, period(d.ticks_per_second()))
        });
        if due {
            self.tick(worker);
        }
        due
    }

    /// `g`: start or pause the drive.
    fn play(&mut self, map: &Map, seed: u64, q: &mut Queue) {
        if self.robots.as_ref().is_none_or(Robots::ended) {
            self.start(map, seed);
        }
        let Some(d) = &mut self.robots else { return };
        d.playing = !d.playing;
        // The first tick comes at once; then one at the chosen speed.
        self.at = Instant::now() - period(d.ticks_per_second());
        q.push(Request::Say(if d.playing {
            format!(
                "drive: {} ticks a second (g pauses, . one tick, + - speed, G restart, Esc stops)",
                d.ticks_per_second()
            )
        } else {
            format!("drive paused at {}: g resumes, . one tick", d.clock())
        }));
    }

    /// `.`: one tick of the drive, paused.
    fn step_once(&mut self, map: &Map, seed: u64, worker: &mut Worker, q: &mut Queue) {
        if self.robots.is_none() {
            self.start(map, seed);
        }
        let Some(d) = &mut self.robots else { return };
        d.playing = false;
        if d.ended() {
            q.push(Request::Say(format!(
                "drive done: {} (G: back to the start)",
                d.summary()
            )));
        } else if d.stepping {
            q.push(Request::Say("the tick is still being planned".into()));
        } else {
            self.tick(worker);
        }
    }

    /// Ask the worker for one tick of the robots.
    fn tick(&mut self, worker: &mut Worker) {
        self.at = Instant::now();
        let Some(d) = &mut self.robots else { return };
        if d.ended() || d.stepping {
            return;
        }
        worker.request(Job {
            generation: self.generation,
            work: Work::Drive(d.detach()),
        });
    }

    /// A tick from the worker; true if the screen changed. A tick for
    /// robots that changed since it was asked for is dropped.
    pub fn drove(
        &mut self,
        generation: u64,
        result: Result<(Vec<Drive>, Vec<Arc<Occupancy>>), LanePanic>,
        q: &mut Queue,
    ) -> bool {
        let Some(d) = &mut self.robots else {
            return false;
        };
        if generation != self.generation || !d.stepping {
            return false;
        }
        match result {
            Ok((drives, overviews)) => {
                if let Some(news) = d.stepped(drives, overviews) {
                    q.push(Request::Say(news));
                }
                // Once every robot has arrived (or stopped), say how.
                if d.ended() && d.playing {
                    d.playing = false;
                    q.push(Request::Say(format!("drive done: {}", d.summary())));
                }
            }
            Err(p) => {
                self.cancel();
                q.push(Request::Say(format!(
                    "the drive stopped: a planner failed during the tick: {p}"
                )));
            }
        }
        true
    }

    /// `+` / `-`: the speed of the drive.
    fn change_speed(&mut self, up: bool, q: &mut Queue) {
        let n = SPEEDS.len() - 1;
        self.speed = if up {
            (self.speed + 1).min(n)
        } else {
            self.speed.saturating_sub(1)
        };
        if let Some(d) = &mut self.robots {
            d.speed = self.speed;
        }
        q.push(Request::Say(format!(
            "drive: {} ticks a second",
            SPEEDS[self.speed]
        )));
    }

    /// The robots follow a change of the map or the seed: an obstacle edit
    /// is a world change at their next tick, anything else starts them
    /// again at tick 0.
    pub fn follow(&mut self, map: &Map, seed: u64, q: &mut Queue) {
        let Some(d) = &mut self.robots else { return };
        let ticks = d.ticks;
        let followed = d.follow(map, seed);
        if followed != Follow::Same {
            self.generation += 1;
        }
        match followed {
            Follow::Edited(false) => q.push(Request::Say(
                "edited during the drive; an obstacle on a robot or a target was left out".into(),
            )),
            Follow::Restarted if ticks > 0 => q.push(Request::Say(
                "the map or the seed changed: the drive starts again".into(),
            )),
            _ => {}
        }
    }

    /// Another map is open: the robots go.
    pub fn stop(&mut self) {
        self.cancel();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::worker::{Answer, Computed, Threading};
    use std::sync::mpsc;

    #[test]
    fn a_stale_tick_is_dropped() {
        let (tx, rx) = mpsc::channel::<Answer>();
        let mut worker = Worker::new(Threading::Sync, Arc::new(move |a| tx.send(a).is_ok()));
        let map = Map::initial();
        let mut control = DriveControl::default();
        let mut q = Queue::new();
        control.event(Action::Step, (&map, 1), &mut worker, &mut q);
        let Ok(answer) = rx.try_recv() else {
            panic!("the tick was computed")
        };
        let mut edited = map.clone();
        edited.clear_obstacles();
        control.follow(&edited, 1, &mut q);
        let Ok(Computed::Drove(drives, overviews)) = answer.result else {
            panic!("a tick")
        };
        assert!(!control.drove(answer.generation, Ok((drives, overviews)), &mut q));
        assert_eq!(control.robots().map(|d| d.ticks), Some(0));
        assert_eq!(control.robots().map(Robots::clock), Some("start".into()));
    }

    #[test]
    fn a_tick_that_panicked_stops_the_drive_and_says_what_and_where() {
        let (tx, rx) = mpsc::channel::<Answer>();
        let mut worker = Worker::new(Threading::Sync, Arc::new(move |a| tx.send(a).is_ok()));
        let map = Map::initial();
        let mut control = DriveControl::default();
        let mut q = Queue::new();
        control.event(Action::Step, (&map, 1), &mut worker, &mut q);
        let Ok(answer) = rx.try_recv() else {
            panic!("the tick was computed")
        };
        let failed = LanePanic {
            message: "boom".into(),
            location: Some("engine/src/x.rs:7".into()),
        };
        assert!(control.drove(answer.generation, Err(failed), &mut q));
        assert!(control.robots().is_none());
        let said = "the drive stopped: a planner failed during the tick: boom at engine/src/x.rs:7";
        assert_eq!(q.last(), Some(&Request::Say(said.into())));
    }
}
