//! The search animation: a replay of the solvers' recorded runs on one
//! clock of iterations, the same for every solver (each shows its newest
//! recorded iteration up to the clock's, and stays on its last once its
//! run is over). While it is on it takes the drive's keys: `g` pauses and
//! resumes it, `.` advances every solver one iteration, `+` and `-` step
//! its speed; the panes, the results table and the chart follow it.

use std::time::{Duration, Instant};

use evopath_engine::map::Map;
use evopath_engine::objective::{Breakdown, Evaluator};
use evopath_engine::solver::Algorithm;

use super::action::Action;
use super::clock::{Clock, period};
use super::component::{EventState, Part, Queue, Request};
use super::keys::{self, Binding};
use super::planning::Planning;
use super::worker::AnimationFrame;

/// The animation's speeds, in frames (recorded iterations) per second.
pub const ANIMATION_SPEEDS: [u32; 7] = [1, 2, 4, 8, 12, 25, 50];

/// The speed the animation starts at: 12 frames a second.
pub const ANIMATION_SPEED: usize = 4;

/// Frames a replay takes at most while it plays: a longer run moves on
/// more than one iteration a frame (`.` always moves on one).
const PLAYED_FRAMES: usize = 200;

pub struct Animation {
    /// The iteration on the clock, while the animation is on.
    frame: Option<usize>,
    /// The path of each solver's frame, evaluated (the results table
    /// follows the frame).
    animated: [Option<Breakdown>; 3],
    /// The animation waits on its frame (`g` resumes, `.` steps).
    paused: bool,
    /// An index into [`ANIMATION_SPEEDS`].
    speed: usize,
    /// When the animation last moved on.
    at: Instant,
}

impl Default for Animation {
    fn default() -> Self {
        Animation {
            frame: None,
            animated: Default::default(),
            paused: false,
            speed: ANIMATION_SPEED,
            at: Instant::now(),
        }
    }
}

impl Animation {
    /// The iteration on the animation's clock, while it is on.
    pub fn frame(&self) -> Option<usize> {
        self.frame
    }

    /// The iteration `a`'s pane shows: its frame's (the clock's, when the
    /// run recorded every iteration; its last once the run is over).
    pub fn iteration_of(&self, planning: &Planning, a: Algorithm) -> Option<usize> {
        self.frame_of(planning, a).map(|f| f.iteration)
    }

    pub fn is_on(&self) -> bool {
        self.frame.is_some()
    }

    pub fn paused(&self) -> bool {
        self.paused
    }

    /// The animation is on and not paused.
    pub fn playing(&self) -> bool {
        self.frame.is_some() && !self.paused
    }

    pub fn frames_per_second(&self) -> u32 {
        ANIMATION_SPEEDS[self.speed.min(ANIMATION_SPEEDS.len() - 1)]
    }

    /// "1 frame a second", "12 frames a second".
    fn speed_words(&self) -> String {
        match self.frames_per_second() {
            1 => "1 frame a second".into(),
            n => format!("{n} frames a second"),
        }
    }

    /// `a`'s solver's frame on screen, when the animation is on: its
    /// newest recorded iteration up to the clock's (its first before it
    /// recorded one, its last once its run is over).
    pub fn frame_of<'p>(&self, planning: &'p Planning, a: Algorithm) -> Option<&'p AnimationFrame> {
        let k = self.frame?;
        let frames = &planning.answer(a).frames;
        let n = frames.partition_point(|f| f.iteration <= k);
        frames.get(n.saturating_sub(1))
    }

    /// The evaluated path of `a`'s frame, when the animation is on.
    pub fn breakdown(&self, a: Algorithm) -> Option<&Breakdown> {
        self.frame.and(self.animated[a as usize].as_ref())
    }

    /// The keys of the animation, from the key table: `a` starts it; the
    /// drive's keys come here while it is on.
    pub fn commands() -> impl Iterator<Item = &'static Binding> {
        keys::commands_of(Part::Animation)
    }

    /// `a`, and while the animation is on `g`, `.`, `+` and `-`.
    pub fn event(
        &mut self,
        action: Action,
        planning: &Planning,
        map: &Map,
        q: &mut Queue,
    ) -> EventState {
        match action {
            Action::Animate => self.toggle(planning, map, q),
            _ if self.frame.is_none() => return EventState::NotConsumed,
            Action::Play => self.pause_or_resume(q),
            Action::Step => {
                self.paused = true;
                self.next_frame(1, planning, map, q);
            }
            Action::Faster | Action::Slower => self.change_speed(action == Action::Faster, q),
            _ => return EventState::NotConsumed,
        }
        EventState::Consumed
    }

    /// `a`: start the animation, or stop it.
    fn toggle(&mut self, planning: &Planning, map: &Map, q: &mut Queue) {
        if self.frame.take().is_some() {
            q.push(Request::Say("animation stopped".into()));
        } else if planning.frames() == 0 {
            q.push(Request::Say(
                "nothing to animate: no iterations were recorded".into(),
            ));
        } else {
            self.show_frame(first_iteration(planning), planning, map);
            self.paused = false;
            self.at = Instant::now();
            q.push(Request::PauseDrive);
            q.push(Request::Say(
                "animation: g pauses, . one iteration, + - speed, Esc stops".into(),
            ));
        }
    }

    /// `g` while the animation is on.
    fn pause_or_resume(&mut self, q: &mut Queue) {
        self.paused = !self.paused;
        self.at = Instant::now();
        q.push(Request::Say(if self.paused {
            "animation paused: . one iteration, g resumes, Esc stops".into()
        } else {
            format!("animation: {} (+ - change it)", self.speed_words())
        }));
    }

    /// `+` / `-` while the animation is on.
    fn change_speed(&mut self, up: bool, q: &mut Queue) {
        let n = ANIMATION_SPEEDS.len() - 1;
        self.speed = if up {
            (self.speed + 1).min(n)
        } else {
            self.speed.saturating_sub(1)
        };
        q.push(Request::Say(format!("animation: {}", self.speed_words())));
    }

    /// Esc, or a rerun: the animation goes; what was stopped, if anything.
    pub fn stop(&mut self) -> Option<&'static str> {
        self.frame.take().map(|_| "animation stopped")
    }

    /// How long until the next frame is due, while the animation plays.
    pub fn wait(&self) -> Option<Duration> {
        self.playing()
            .then(|| period(self.frames_per_second()).saturating_sub(self.at.elapsed()))
    }

    /// A tick of the loop: the next frame when it is due; true if the
    /// screen changed.
    pub fn on_tick(&mut self, clock: Clock, planning: &Planning, map: &Map, q: &mut Queue) -> bool {
        let due = self.playing() && clock.due(self.at, period(self.frames_per_second()));
        if due {
            let (first, last) = (first_iteration(planning), last_iteration(planning));
            let stride = (last.saturating_sub(first) + 1)
                .div_ceil(PLAYED_FRAMES)
                .max(1);
            self.next_frame(stride, planning, map, q);
        }
        due
    }

    /// The clock `by` iterations on; the animation ends after the last
    /// recorded iteration of every solver.
    fn next_frame(&mut self, by: usize, planning: &Planning, map: &Map, q: &mut Queue) {
        self.at = Instant::now();
        let Some(i) = self.frame else { return };
        let last = last_iteration(planning);
        if i >= last {
            self.frame = None;
            q.push(Request::Say("animation done".into()));
        } else {
            self.show_frame((i + by).min(last), planning, map);
        }
    }

    /// Put the animation on frame `i` and evaluate each solver's best path
    /// of that frame for the results table.
    fn show_frame(&mut self, i: usize, planning: &Planning, map: &Map) {
        self.frame = Some(i);
        let mut ev = Evaluator::with_segments(map, planning.segments());
        for a in Algorithm::ALL {
            let best = self.frame_of(planning, a).map(|f| f.best.clone());
            self.animated[a as usize] = best.map(|z| ev.breakdown(&z));
        }
    }
}

/// The first iteration any solver recorded.
fn first_iteration(planning: &Planning) -> usize {
    (planning.answers().iter())
        .filter_map(|s| s.frames.first().map(|f| f.iteration))
        .min()
        .unwrap_or(0)
}

/// The last iteration any solver recorded.
fn last_iteration(planning: &Planning) -> usize {
    (planning.answers().iter())
        .filter_map(|s| s.frames.last().map(|f| f.iteration))
        .max()
        .unwrap_or(0)
}
