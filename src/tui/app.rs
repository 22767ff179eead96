//! The TUI's state and `update(Action)`: everything the screen shows, and
//! every change to it, without a terminal.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::Sender;
use std::time::{Duration, Instant};

use evopath_engine::map::{Cell, Map, Source};
use evopath_engine::objective::{Breakdown, Segments};
use evopath_engine::planning::Run;
use evopath_engine::solver::{Algorithm, RunConfig};

mod gesture;
mod panels;

use super::action::Focus;
use super::action::{Action, Pointer};
use super::drive::{self as driving, Clock, Drives, Follow};
use super::edit::{self, History, Snapshot};
use super::events::LoopEvent;
use super::picker;
use super::theme::Theme;
use super::ui::layout::{Screen, View};
use super::worker::{self, Frame, Job, Lane, Outcome, Planned, Worker};

/// How the TUI runs.
#[derive(Clone, Debug)]
pub struct Options {
    /// Draw lines with ASCII characters instead of Braille.
    pub ascii: bool,
    /// Colours (off with NO_COLOR).
    pub color: bool,
    /// Plan in threads, or synchronously (tests).
    pub planner: worker::Mode,
    /// Show this run time instead of the measured one (reproducible frames).
    pub fixed_elapsed: Option<Duration>,
    /// Limits for every run (iterations, evaluations; the seed and warm
    /// start are the TUI's own).
    pub limits: RunConfig,
    /// The most time each replan may take.
    pub time_limit: Option<Duration>,
    pub seed: u64,
    /// Where the map picker looks for `*.toml` and built-in maps are saved.
    pub maps_dir: PathBuf,
    /// Offer a recovery file left by a signal when a map is opened.
    pub offer_recovery: bool,
    /// Where the recently opened files are kept (none: not kept).
    pub recent: Option<PathBuf>,
    /// How long a status message stays on the status line.
    pub message_time: Duration,
    /// Where `x` writes its pictures of the screen.
    pub export_dir: PathBuf,
    /// What moves drives and the animation on (tests: every loop tick).
    pub clock: Clock,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            ascii: false,
            color: true,
            planner: worker::Mode::Threads,
            fixed_elapsed: None,
            limits: RunConfig::default(),
            time_limit: None,
            seed: 1,
            maps_dir: PathBuf::from("maps"),
            offer_recovery: true,
            recent: None,
            message_time: MESSAGE_TIME,
            export_dir: PathBuf::from("."),
            clock: Clock::Wall,
        }
    }
}

/// A question that waits for `y`.
#[derive(Clone, Debug, PartialEq)]
pub enum Question {
    Quit,
    Open(Source),
    /// Replace a file that is not the one this map came from.
    Overwrite(PathBuf),
    /// Save without the map's events, which no longer fit the edited map.
    DropEvents {
        path: PathBuf,
        what: String,
    },
    /// Open the edits that a signal saved to this recovery file.
    Recover(PathBuf),
}

/// What is open over the main screen.
#[derive(Clone, Debug, PartialEq)]
pub enum Modal {
    None,
    Help {
        scroll: u16,
    },
    Params {
        selected: usize,
        /// A value being typed for the selected row.
        entry: Option<String>,
    },
    Picker {
        entries: Vec<Source>,
        /// The chosen line of the entries that match `text`.
        selected: usize,
        /// A typed path, or part of a name that filters the list.
        text: String,
    },
    Question(Question),
    Name {
        text: String,
    },
}

/// A pointer gesture in progress.
#[derive(Clone, Debug, PartialEq)]
pub enum Drag {
    /// Painting (or erasing) obstacles; `last` is the previous cell on the grid.
    Paint {
        pane: usize,
        erase: bool,
        last: Option<Cell>,
        before: Box<Snapshot>,
    },
    /// Moving a connected block, picked up at `anchor`, now over `at`.
    Block {
        pane: usize,
        block: Vec<Cell>,
        anchor: Cell,
        at: Option<Cell>,
    },
    Start {
        pane: usize,
        at: Option<Cell>,
    },
    Target {
        pane: usize,
        at: Option<Cell>,
    },
}

/// A block picked up with `m`, following the cursor.
#[derive(Clone, Debug, PartialEq)]
pub struct Carry {
    pub block: Vec<Cell>,
    pub anchor: Cell,
}

/// One solver's latest answer.
#[derive(Clone, Debug, Default)]
pub struct Slot {
    pub run: Option<Run>,
    pub frames: Vec<Frame>,
    /// The best so far each time it changed (the chart's curve).
    pub curve: Vec<worker::Best>,
    pub planning: bool,
    pub error: Option<String>,
}

/// What the solvers are measured against on the current map: the exact
/// optimum, or in continuous mode the exact cell-mode optimum refined over
/// the continuous coordinates (the refined reference, docs/model.md).
#[derive(Clone, Debug, PartialEq)]
pub enum Optimum {
    Pending,
    /// `None`: no feasible path.
    Ready(Option<Box<Breakdown>>),
    /// Why it is not defined (turn smoothness, size).
    NotDefined(String),
}

impl App {
    /// True when the solvers are measured against the refined reference
    /// (continuous mode), false against the exact optimum.
    pub fn refined_reference(&self) -> bool {
        self.map.planner.mode == evopath_engine::map::Mode::Continuous
    }
}

pub struct App {
    pub map: Map,
    pub source: Source,
    saved: Map,
    history: History,
    /// Event steps applied so far.
    pub step: u32,
    pub seed: u64,
    pub slots: [Slot; 3],
    pub optimum: Optimum,
    generation: u64,
    optimum_generation: u64,
    optimum_map: Option<Arc<Map>>,
    /// The segment geometry of the current map, shared by every lane.
    segments: Arc<Segments>,
    /// How many times a segment geometry was made (once per map version).
    pub geometries: u64,
    worker: Worker,
    pub view: View,
    pub numbers: bool,
    pub cursor: Cell,
    pub carry: Option<Carry>,
    pub drag: Option<Drag>,
    pub modal: Modal,
    pub status: Option<String>,
    /// The message on the status line and when it appeared (it expires).
    shown: Option<(String, Instant)>,
    /// The grid cell under the mouse pointer, if any.
    pub hover: Option<Cell>,
    /// The parameters panel's row, kept while the panel is closed.
    params_row: usize,
    /// The panel row whose last change is the newest undo step, and the
    /// history's count at that time: further presses on the row join it.
    coalesce: Option<(usize, u64)>,
    /// The message that replaces the current one once every solver has
    /// answered (an event step's "replanning" becomes "replanned").
    after_planning: Option<String>,
    /// The animation's frame index, while it is on.
    pub animation: Option<usize>,
    /// The path of each solver's animation frame, evaluated (the results
    /// table follows the frame).
    pub animated: [Option<Breakdown>; 3],
    /// The animation waits on its frame (`g` resumes, `.` steps).
    pub animation_paused: bool,
    /// The animation's speed, an index into [`ANIMATION_SPEEDS`].
    pub animation_speed: usize,
    /// When the animation last moved on.
    animation_at: Instant,
    /// The drives of the panes, once `g`, `.` or `G` started them.
    pub drive: Option<Drives>,
    /// The speed the next drive starts at (an index into
    /// [`driving::SPEEDS`]).
    drive_speed: usize,
    /// When the drives last ran a tick.
    drive_at: Instant,
    pub theme: Theme,
    pub options: Options,
    /// The layout of the last frame, for input.
    pub screen: Screen,
    quit: bool,
    /// The signal that ended the loop, if one did.
    signalled: Option<i32>,
    /// The recovery file whose edits were opened (removed once saved).
    recovered: Option<PathBuf>,
    /// Where a map loaded in the background is sent (None: load in place).
    loads: Option<Sender<LoopEvent>>,
    /// The map being loaded in the background.
    pub opening: Option<Source>,
    /// The next frame drawn is to be written as SVG.
    export: bool,
}

/// The animation's speeds, in frames (recorded iterations) per second.
pub const ANIMATION_SPEEDS: [u32; 7] = [1, 2, 4, 8, 12, 25, 50];

/// The speed the animation starts at: 12 frames a second.
pub const ANIMATION_SPEED: usize = 4;

/// The pause between two ticks at `per_second`.
fn period(per_second: u32) -> Duration {
    Duration::from_secs(1) / per_second.max(1)
}

/// How long a status message stays by default.
pub const MESSAGE_TIME: Duration = Duration::from_secs(5);

impl App {
    pub fn new(map: Map, source: Source, options: Options, tx: Sender<LoopEvent>) -> Self {
        let segments = Segments::of(&map);
        let mut app = App {
            saved: map.clone(),
            map,
            source,
            history: History::default(),
            step: 0,
            seed: options.seed,
            slots: Default::default(),
            optimum: Optimum::Pending,
            generation: 0,
            optimum_generation: 0,
            optimum_map: None,
            segments,
            geometries: 1,
            loads: (options.planner == worker::Mode::Threads).then(|| tx.clone()),
            opening: None,
            export: false,
            worker: Worker::new(
                options.planner,
                Arc::new(move |p| tx.send(LoopEvent::Planned(Box::new(p))).is_ok()),
            ),
            view: View::Panes,
            numbers: false,
            cursor: Cell::new(0, 0),
            carry: None,
            drag: None,
            modal: Modal::None,
            status: None,
            shown: None,
            hover: None,
            params_row: 0,
            coalesce: None,
            after_planning: None,
            animation: None,
            animated: Default::default(),
            animation_paused: false,
            animation_speed: ANIMATION_SPEED,
            animation_at: Instant::now(),
            drive: None,
            drive_speed: driving::DEFAULT_SPEED,
            drive_at: Instant::now(),
            theme: Theme::new(options.color, options.ascii),
            options,
            screen: Screen::default(),
            quit: false,
            signalled: None,
            recovered: None,
        };
        app.replan(false);
        app.offer_recovery();
        app
    }

    /// A signal asks the program to end: leave the loop (the caller writes
    /// unsaved edits to a recovery file).
    pub fn signal(&mut self, signal: i32) {
        self.signalled = Some(signal);
        self.quit = true;
    }

    pub fn signalled(&self) -> Option<i32> {
        self.signalled
    }

    /// Ask whether to open the recovery file of this map, if there is one.
    fn offer_recovery(&mut self) {
        let path = super::recovery::path_for(&self.source);
        if self.options.offer_recovery && path.is_file() {
            self.modal = Modal::Question(Question::Recover(path));
        }
    }

    /// Open the edits saved in a recovery file as unsaved edits of this map.
    fn recover(&mut self, path: PathBuf) {
        match Map::load(&path) {
            Ok(map) if map.width() == self.map.width() && map.height() == self.map.height() => {
                self.history.push(self.snapshot());
                self.map = map;
                self.step = 0;
                self.clamp_cursor();
                self.replan(false);
                self.status = Some(format!(
                    "recovered the edits from {}: w saves them",
                    path.display()
                ));
                self.recovered = Some(path);
            }
            Ok(_) => {
                self.status = Some(format!(
                    "{} holds a map of another size: not opened",
                    path.display()
                ))
            }
            Err(e) => self.status = Some(format!("cannot read the recovery file: {e}")),
        }
    }

    /// How many times the exact optimum was asked for.
    pub fn optimum_requests(&self) -> u64 {
        self.optimum_generation
    }

    /// The generation of the newest planning request (answers with another
    /// one are dropped).
    pub fn generation(&self) -> u64 {
        self.generation
    }

    pub fn should_quit(&self) -> bool {
        self.quit
    }

    /// Unsaved changes.
    pub fn dirty(&self) -> bool {
        self.map != self.saved
    }

    pub fn focus(&self) -> Focus {
        match self.modal {
            Modal::None => Focus::Main,
            Modal::Help { .. } => Focus::Help,
            Modal::Params { entry: Some(_), .. } => Focus::Text,
            Modal::Params { .. } => Focus::Params,
            Modal::Picker { .. } => Focus::Picker,
            Modal::Question(_) => Focus::Question,
            Modal::Name { .. } => Focus::Text,
        }
    }

    /// The run time to show: the engine's, or the fixed one of the options.
    pub fn elapsed(&self, run: &Run) -> Duration {
        self.options.fixed_elapsed.unwrap_or(run.elapsed)
    }

    /// How long the loop may wait for input before a tick: the next
    /// animation frame, the next tick of the drive, or when the status
    /// message expires, whichever comes first.
    pub fn tick(&self) -> Option<Duration> {
        let animation = self.animation_playing().then(|| {
            self.animation_period()
                .saturating_sub(self.animation_at.elapsed())
        });
        let drive = self
            .drive
            .as_ref()
            .filter(|d| d.playing && !d.stepping)
            .map(|d| period(d.ticks_per_second()).saturating_sub(self.drive_at.elapsed()));
        let message = self
            .shown
            .as_ref()
            .map(|(_, at)| self.options.message_time.saturating_sub(at.elapsed()));
        [animation, drive, message].into_iter().flatten().min()
    }

    /// The animation is on and not paused.
    pub fn animation_playing(&self) -> bool {
        self.animation.is_some() && !self.animation_paused
    }

    pub fn animation_frames_per_second(&self) -> u32 {
        ANIMATION_SPEEDS[self.animation_speed.min(ANIMATION_SPEEDS.len() - 1)]
    }

    fn animation_period(&self) -> Duration {
        period(self.animation_frames_per_second())
    }

    /// Whether a tick of the loop is the time for the next step of what
    /// plays, last moved at `at`, every `every` (always, with
    /// [`Clock::Ticks`]).
    fn due(&self, at: Instant, every: Duration) -> bool {
        self.options.clock == Clock::Ticks || at.elapsed() + Duration::from_millis(1) >= every
    }

    /// True once after `x`: the frame just drawn is to be exported.
    pub fn take_export(&mut self) -> bool {
        std::mem::take(&mut self.export)
    }

    /// Write an exported frame to a new file in the export folder, and say
    /// where (or why not).
    pub fn exported(&mut self, svg: Result<String, String>) {
        let path = super::export::free_name(&self.options.export_dir, &self.map.file_stem());
        self.status = Some(
            match svg.and_then(|s| {
                evopath_engine::save::save_atomic(&path, &s).map_err(|e| e.to_string())
            }) {
                Ok(()) => format!("wrote {}", path.display()),
                Err(e) => format!("cannot export the screen to {}: {e}", path.display()),
            },
        );
    }

    /// Note when the status message changed, so that it expires
    /// [`Options::message_time`] after it appeared (called after every
    /// event).
    pub fn stamp_status(&mut self) {
        if self.status.as_deref() != self.shown.as_ref().map(|(s, _)| s.as_str()) {
            self.shown = self.status.clone().map(|s| (s, Instant::now()));
        }
    }

    /// Drop the status message once its time is up; true if it went.
    fn expire_status(&mut self) -> bool {
        let due = self
            .shown
            .as_ref()
            .is_some_and(|(_, at)| at.elapsed() >= self.options.message_time);
        if due {
            self.status = None;
            self.shown = None;
        }
        due
    }

    /// Longest recording among the solvers.
    pub fn frames(&self) -> usize {
        self.slots.iter().map(|s| s.frames.len()).max().unwrap_or(0)
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            map: self.map.clone(),
            step: self.step,
        }
    }

    fn restore(&mut self, s: Snapshot) {
        self.map = s.map;
        self.step = s.step;
        self.clamp_cursor();
        self.replan(false);
    }

    fn clamp_cursor(&mut self) {
        self.cursor.col = self.cursor.col.min(self.map.width() - 1);
        self.cursor.row = self.cursor.row.min(self.map.height() - 1);
    }

    /// Apply an undoable edit; rerun if it changed the map.
    pub fn edit(&mut self, f: impl FnOnce(&mut Map) -> bool) -> bool {
        let before = self.snapshot();
        if f(&mut self.map) && self.map != before.map {
            self.history.push(before);
            self.replan(false);
            true
        } else {
            self.map = before.map;
            false
        }
    }

    /// Apply an edit that joins the newest undo step (no new step); rerun if
    /// it changed the map.
    fn edit_joined(&mut self, f: impl FnOnce(&mut Map) -> bool) -> bool {
        let before = self.map.clone();
        if f(&mut self.map) && self.map != before {
            self.replan(false);
            true
        } else {
            self.map = before;
            false
        }
    }

    /// Rerun all solvers on the current map (and the optimum if the map
    /// changed); `warm` starts each from its previous best.
    pub fn replan(&mut self, warm: bool) {
        self.generation += 1;
        self.animation = None;
        self.follow_drive();
        let map = Arc::new(self.map.clone());
        if !self.segments.fits(&map) {
            self.segments = Segments::of(&map);
            self.geometries += 1;
        }
        let dim = 2 * self.map.planner.waypoints;
        for (slot, algorithm) in self.slots.iter_mut().zip(Algorithm::ALL) {
            let warm_start = warm
                .then(|| slot.run.as_ref().map(|r| r.best.clone()))
                .flatten()
                .filter(|b| b.len() == dim);
            slot.planning = true;
            self.worker.request(Job {
                generation: self.generation,
                lane: Lane::Solver(algorithm),
                map: map.clone(),
                segments: self.segments.clone(),
                seed: self.seed,
                warm_start,
                limits: self.options.limits.clone(),
                time_limit: self.options.time_limit,
            });
        }
        if !self
            .optimum_map
            .as_deref()
            .is_some_and(|m| evopath_engine::optimum::same_problem(m, &map))
        {
            self.optimum_generation += 1;
            self.optimum = Optimum::Pending;
            self.optimum_map = Some(map.clone());
            self.worker.request(Job {
                generation: self.optimum_generation,
                lane: Lane::Optimum,
                map,
                segments: self.segments.clone(),
                seed: 0,
                warm_start: None,
                limits: self.options.limits.clone(),
                time_limit: self.options.time_limit,
            });
        }
    }

    /// A worker's answer; stale generations are dropped.
    pub fn planned(&mut self, p: Planned) {
        match p.lane {
            Lane::Solver(a) if p.generation == self.generation => {
                let slot = &mut self.slots[a as usize];
                slot.planning = false;
                match p.outcome {
                    Outcome::Run { run, frames, curve } => {
                        slot.run = Some(*run);
                        slot.frames = frames;
                        slot.curve = curve;
                        slot.error = None;
                    }
                    Outcome::Failed(e) => slot.error = Some(e),
                    Outcome::Optimum(_) => {}
                }
                if self.slots.iter().all(|s| !s.planning)
                    && let Some(done) = self.after_planning.take()
                    && self
                        .status
                        .as_deref()
                        .is_some_and(|m| m.ends_with("replanning from the last paths"))
                {
                    self.status = Some(done);
                }
            }
            Lane::Optimum if p.generation == self.optimum_generation => {
                self.optimum = match p.outcome {
                    Outcome::Optimum(Ok(o)) => Optimum::Ready(o),
                    Outcome::Optimum(Err(e)) | Outcome::Failed(e) => Optimum::NotDefined(e),
                    Outcome::Run { .. } => Optimum::Pending,
                };
            }
            _ => {}
        }
    }

    /// Advance the animation and the drive when they are due; true if the
    /// screen changed.
    pub fn on_tick(&mut self) -> bool {
        let mut changed = self.expire_status();
        if self.animation_playing() && self.due(self.animation_at, self.animation_period()) {
            self.next_frame();
            changed = true;
        }
        let drive_due = self.drive.as_ref().is_some_and(|d| {
            d.playing && !d.stepping && self.due(self.drive_at, period(d.ticks_per_second()))
        });
        if drive_due {
            self.drive_tick();
            changed = true;
        }
        changed
    }

    /// The animation's next frame; it ends after the last one.
    fn next_frame(&mut self) {
        self.animation_at = Instant::now();
        let Some(i) = self.animation else { return };
        if i + 1 >= self.frames() {
            self.animation = None;
            self.status = Some("animation done".into());
        } else {
            self.show_frame(i + 1);
        }
    }

    /// Each solver's recorded frame at animation index `i` (its last one
    /// when it recorded fewer).
    pub fn frame_of(&self, a: Algorithm) -> Option<&Frame> {
        let i = self.animation?;
        let frames = &self.slots[a as usize].frames;
        frames.get(i.min(frames.len().checked_sub(1)?))
    }

    /// Put the animation on frame `i` and evaluate each solver's best path
    /// of that frame for the results table.
    fn show_frame(&mut self, i: usize) {
        self.animation = Some(i);
        let mut ev =
            evopath_engine::objective::Evaluator::with_segments(&self.map, self.segments.clone());
        for a in Algorithm::ALL {
            let b = self.frame_of(a).map(|f| f.best.clone());
            self.animated[a as usize] = b.map(|z| ev.breakdown(&z));
        }
    }

    /// Run one tick of the drives: here when planning is synchronous, else
    /// in a thread of its own, so that the screen never waits for the
    /// tick's replans ([`App::drove`] takes the answer).
    fn drive_tick(&mut self) {
        self.drive_at = Instant::now();
        let Some(d) = &mut self.drive else { return };
        if d.ended() || d.stepping {
            return;
        }
        if let Some(tx) = &self.loads {
            let (generation, mut work) = d.detach();
            let tx = tx.clone();
            // Named like the planner threads: a panic there leaves the
            // terminal alone and comes back as a failed tick.
            let spawned = std::thread::Builder::new()
                .name("plan-drive".into())
                .spawn(move || {
                    let ok = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        driving::step_all(&mut work)
                    }))
                    .is_ok();
                    let answer = if ok { work } else { Vec::new() };
                    let _ = tx.send(LoopEvent::Drove(generation, answer));
                });
            if spawned.is_ok() {
                return;
            }
            d.stepping = false;
        }
        d.step();
        self.drive_stepped();
    }

    /// A tick computed off the UI thread; true if the screen changed.
    pub fn drove(&mut self, generation: u64, drives: Vec<evopath_engine::drive::Drive>) -> bool {
        let Some(d) = &mut self.drive else {
            return false;
        };
        if generation != d.generation {
            return false;
        }
        if drives.is_empty() {
            self.drive = None;
            self.status = Some("the drive stopped: a planner failed during the tick".into());
            return true;
        }
        d.stepped(generation, drives);
        self.drive_stepped();
        true
    }

    /// After a tick: once every robot has arrived (or stopped), say how.
    fn drive_stepped(&mut self) {
        if let Some(d) = &mut self.drive
            && d.ended()
            && d.playing
        {
            d.playing = false;
            self.status = Some(format!("drive done: {}", d.summary()));
        }
    }

    /// The drives follow a change of the map or the seed: an obstacle edit
    /// is a world change at their next tick, anything else starts them
    /// again at tick 0.
    fn follow_drive(&mut self) {
        let Some(d) = &mut self.drive else { return };
        let ticks = d.ticks;
        match d.follow(&self.map, self.seed) {
            Follow::Edited(false) => {
                self.status = Some(
                    "edited during the drive; an obstacle on a robot or a target was left out"
                        .into(),
                )
            }
            Follow::Restarted if ticks > 0 => {
                self.status =
                    Some("the map or the seed changed: the drive starts again at tick 0".into())
            }
            _ => {}
        }
    }

    /// `g`: start or pause the drive, or pause and resume the animation.
    fn play(&mut self) {
        if self.animation.is_some() {
            self.animation_paused = !self.animation_paused;
            self.animation_at = Instant::now();
            self.status = Some(if self.animation_paused {
                "animation paused: . one iteration, g resumes, Esc stops".into()
            } else {
                format!(
                    "animation: {} frames a second (+ - change it)",
                    self.animation_frames_per_second()
                )
            });
            return;
        }
        let restart = self.drive.as_ref().is_none_or(|d| d.ended());
        if restart {
            self.drive = Some(Drives::new(&self.map, self.seed, self.drive_speed));
        }
        let Some(d) = &mut self.drive else { return };
        d.playing = !d.playing;
        // The first tick comes at once; then one at the chosen speed.
        self.drive_at = Instant::now() - period(d.ticks_per_second());
        self.status = Some(if d.playing {
            format!(
                "drive: {} ticks a second (g pauses, . one tick, + - speed, G back to tick 0, Esc stops)",
                d.ticks_per_second()
            )
        } else {
            format!(
                "drive paused after {} ticks: g resumes, . one tick",
                d.ticks
            )
        });
    }

    /// `.`: one tick of the drive, or one frame of the animation (paused).
    fn step_once(&mut self) {
        if self.animation.is_some() {
            self.animation_paused = true;
            self.next_frame();
            return;
        }
        let d = self
            .drive
            .get_or_insert_with(|| Drives::new(&self.map, self.seed, self.drive_speed));
        d.playing = false;
        if d.ended() {
            self.status = Some(format!("drive done: {} (G: back to tick 0)", d.summary()));
        } else if d.stepping {
            self.status = Some("the tick is still being planned".into());
        } else {
            self.drive_tick();
        }
    }

    /// `+` / `-`: the speed of the animation while it is on, else of the
    /// drive.
    fn change_speed(&mut self, up: bool) {
        if self.animation.is_some() {
            let n = ANIMATION_SPEEDS.len() - 1;
            self.animation_speed = if up {
                (self.animation_speed + 1).min(n)
            } else {
                self.animation_speed.saturating_sub(1)
            };
            self.status = Some(format!(
                "animation: {} frames a second",
                self.animation_frames_per_second()
            ));
            return;
        }
        let n = driving::SPEEDS.len() - 1;
        self.drive_speed = if up {
            (self.drive_speed + 1).min(n)
        } else {
            self.drive_speed.saturating_sub(1)
        };
        if let Some(d) = &mut self.drive {
            d.speed = self.drive_speed;
        }
        self.status = Some(format!(
            "drive: {} ticks a second",
            driving::SPEEDS[self.drive_speed]
        ));
    }

    pub fn update(&mut self, action: Action) {
        if action == Action::Nothing {
            return;
        }
        match self.modal.clone() {
            Modal::None => self.update_main(action),
            Modal::Help { scroll } => match action {
                Action::Up => {
                    self.modal = Modal::Help {
                        scroll: scroll.saturating_sub(1),
                    }
                }
                Action::Down => {
                    self.modal = Modal::Help {
                        scroll: scroll.saturating_add(1).min(200),
                    }
                }
                _ => self.modal = Modal::None,
            },
            Modal::Params {
                selected,
                entry: Some(text),
            } => self.update_entry(action, selected, text),
            Modal::Params { selected, .. } => self.update_params(action, selected),
            Modal::Picker {
                entries,
                selected,
                text,
            } => self.update_picker(action, entries, selected, text),
            Modal::Question(q) => {
                self.modal = Modal::None;
                match (action, q) {
                    (Action::Answer(true), Question::Quit) => self.quit = true,
                    (Action::Answer(true), Question::Open(source)) => self.open(source),
                    (Action::Answer(true), Question::Overwrite(path)) => {
                        self.save(path, true, false)
                    }
                    (Action::Answer(true), Question::DropEvents { path, .. }) => {
                        self.save(path, true, true)
                    }
                    (Action::Answer(true), Question::Recover(path)) => self.recover(path),
                    (_, Question::Recover(path)) => {
                        self.status = Some(format!(
                            "kept {}; it is offered again until you delete it",
                            path.display()
                        ))
                    }
                    _ => self.status = Some("cancelled".into()),
                }
            }
            Modal::Name { mut text } => match action {
                Action::Type(c) => {
                    text.push(c);
                    self.modal = Modal::Name { text };
                }
                Action::Backspace => {
                    text.pop();
                    self.modal = Modal::Name { text };
                }
                Action::Select => {
                    let name = text.trim();
                    if name.is_empty() {
                        self.status = Some("type a file name to save to".into());
                        self.modal = Modal::Name { text };
                        return;
                    }
                    if name.ends_with('/') || Path::new(name).is_dir() {
                        self.status = Some(format!("{name} is a folder: type a file name"));
                        self.modal = Modal::Name { text };
                        return;
                    }
                    self.modal = Modal::None;
                    let mut path = PathBuf::from(name);
                    if path.extension().is_none_or(|e| e != "toml") {
                        path.as_mut_os_string().push(".toml");
                    }
                    self.save(path, false, false);
                }
                Action::Close => {
                    self.modal = Modal::None;
                    self.status = Some("not saved".into());
                }
                _ => {}
            },
        }
    }

    fn update_main(&mut self, action: Action) {
        if !matches!(action, Action::Pointer(_) | Action::Hover(_)) {
            self.status = None;
        }
        match action {
            Action::Quit => {
                if self.dirty() {
                    self.modal = Modal::Question(Question::Quit);
                } else {
                    self.quit = true;
                }
            }
            Action::Cancel => {
                let mut done = Vec::new();
                if self.animation.take().is_some() {
                    done.push("animation stopped");
                }
                if self.drive.take().is_some() {
                    done.push("drive stopped");
                }
                if self.carry.take().is_some() {
                    done.push("block put back");
                }
                if self.drag.take().is_some() {
                    done.push("drag cancelled");
                }
                self.status = Some(if done.is_empty() {
                    "nothing to stop (q quits)".into()
                } else {
                    done.join(", ")
                });
            }
            Action::Hover(at) => self.hover = at.map(|h| h.cell),
            Action::Help => self.modal = Modal::Help { scroll: 0 },
            Action::ToggleOverlay => {
                self.view = match self.view {
                    View::Panes => View::Overlay,
                    View::Overlay => View::Panes,
                };
                self.drag = None;
            }
            Action::ToggleNumbers => {
                self.numbers = !self.numbers;
                let digits = self.map.cells().to_string().len();
                let narrow = self
                    .screen
                    .grids
                    .first()
                    .is_some_and(|g| usize::from(g.cw) < digits);
                if self.numbers && narrow {
                    self.status = Some(format!(
                        "cell numbers need cells {digits} columns wide: widen the terminal or press v"
                    ));
                }
            }
            Action::Animate => {
                if self.animation.take().is_some() {
                    self.status = Some("animation stopped".into());
                } else if self.frames() == 0 {
                    self.status = Some("nothing to animate: no iterations were recorded".into());
                } else {
                    self.show_frame(0);
                    self.animation_paused = false;
                    self.animation_at = Instant::now();
                    if let Some(d) = &mut self.drive {
                        d.playing = false;
                    }
                    self.status =
                        Some("animation: g pauses, . one iteration, + - speed, Esc stops".into());
                }
            }
            Action::Play => self.play(),
            Action::Step => self.step_once(),
            Action::Faster => self.change_speed(true),
            Action::Slower => self.change_speed(false),
            Action::ResetDrive => {
                self.drive = Some(Drives::new(&self.map, self.seed, self.drive_speed));
                self.status = Some("drive at tick 0: g plays, . one tick".into());
            }
            Action::PlayEvents => self.play_events(),
            Action::Params => {
                self.modal = Modal::Params {
                    selected: self.params_row,
                    entry: None,
                }
            }
            Action::Open => {
                let recent = self
                    .options
                    .recent
                    .as_deref()
                    .map(picker::load_recent)
                    .unwrap_or_default();
                let entries = picker::entries(&self.options.maps_dir, &recent);
                // The open map is chosen first (and marked in the list).
                let selected = entries.iter().position(|e| self.is_open(e)).unwrap_or(0);
                self.modal = Modal::Picker {
                    entries,
                    selected,
                    text: String::new(),
                }
            }
            Action::Export => self.export = true,
            Action::Save => match &self.source {
                Source::File(path) => {
                    let path = path.clone();
                    self.save(path, true, false);
                }
                Source::Builtin(_) => {
                    let dir = self.options.maps_dir.display().to_string();
                    self.modal = Modal::Name {
                        text: format!("{dir}/{}.toml", self.map.file_stem()),
                    };
                }
            },
            Action::Undo => match self.history.undo(self.snapshot()) {
                Some(s) => self.restore(s),
                None => self.status = Some("nothing to undo".into()),
            },
            Action::Redo => match self.history.redo(self.snapshot()) {
                Some(s) => self.restore(s),
                None => self.status = Some("nothing to redo".into()),
            },
            Action::Clear => {
                self.edit(|m| {
                    m.clear_obstacles();
                    true
                });
            }
            Action::Rerun => {
                self.seed = splitmix(self.seed) % 100_000;
                self.replan(false);
            }
            Action::SeedDown => {
                self.seed = self.seed.saturating_sub(1);
                self.replan(false);
            }
            Action::SeedUp => {
                self.seed = self.seed.saturating_add(1);
                self.replan(false);
            }
            Action::Cursor(dc, dr) => {
                if let Some(c) = edit::offset(&self.map, self.cursor, dc.into(), dr.into()) {
                    self.cursor = c;
                }
            }
            Action::ToggleObstacle => {
                let c = self.cursor;
                let wall = !self.map.is_obstacle(c);
                if !self.edit(|m| m.set_obstacle(c, wall)) {
                    self.status = Some("start and target stay free".into());
                }
            }
            Action::Carry => self.carry_or_drop(),
            Action::PutStart => {
                let c = self.cursor;
                if !self.edit(|m| m.set_start(c)) && self.map.start != c {
                    self.status =
                        Some("the start goes on a free cell other than the target".into());
                }
            }
            Action::PutTarget => {
                let c = self.cursor;
                if !self.edit(|m| m.set_target(c)) && self.map.target != c {
                    self.status =
                        Some("the target goes on a free cell other than the start".into());
                }
            }
            Action::Pointer(p) => {
                let (Pointer::Down(_, at) | Pointer::Drag(_, at) | Pointer::Up(_, at)) = p;
                self.hover = at.map(|h| h.cell);
                self.pointer(p)
            }
            _ => {}
        }
    }

    fn carry_or_drop(&mut self) {
        match self.carry.take() {
            Some(carry) => {
                let shift = edit::shift(carry.anchor, self.cursor);
                match edit::landing(&self.map, &carry.block, shift) {
                    Some(to) => {
                        self.edit(|m| {
                            edit::move_block(m, &carry.block, &to);
                            true
                        });
                    }
                    None => {
                        self.status = Some("the block does not fit here".into());
                        self.carry = Some(carry);
                    }
                }
            }
            None => {
                let block = edit::block_at(&self.map, self.cursor);
                if block.is_empty() {
                    self.status = Some("no obstacle at the cursor to pick up".into());
                } else {
                    self.carry = Some(Carry {
                        block,
                        anchor: self.cursor,
                    });
                    self.status = Some("carrying: move, then m to drop (Esc puts back)".into());
                }
            }
        }
    }

    fn play_events(&mut self) {
        let next = self.step + 1;
        let last = self.map.last_step();
        if next > last {
            self.status = Some(match last {
                0 => "this map has no events".into(),
                1 => "the map's one event step is played (u undoes it)".into(),
                _ => format!("all {last} event steps are played (u undoes them)"),
            });
            return;
        }
        let before = self.snapshot();
        match self.map.apply_step(next) {
            Ok(()) => {
                self.step = next;
                self.history.push(before);
                self.replan(true);
                let note = format!("event step {next} of {last}");
                self.status = Some(format!("{note}: replanning from the last paths"));
                self.after_planning = Some(format!("{note}: replanned from the last paths"));
            }
            Err(e) => self.status = Some(format!("event step {next} cannot apply: {e}")),
        }
    }

    /// Open another map, discarding the current one and its history. A
    /// file loads in a background thread when the TUI plans in threads, so
    /// a large file never freezes the screen; [`App::opened`] takes it.
    pub fn open(&mut self, source: Source) {
        if let (Source::File(path), Some(tx)) = (&source, &self.loads) {
            let shown = path.display().to_string();
            let (tx, s) = (tx.clone(), source.clone());
            let spawned = std::thread::Builder::new()
                .name("load".into())
                .spawn(move || {
                    let loaded = s.load();
                    let _ = tx.send(LoopEvent::Opened(s, Box::new(loaded)));
                });
            if spawned.is_ok() {
                self.status = Some(format!("opening {shown}..."));
                self.opening = Some(source);
                return;
            }
        }
        let loaded = source.load();
        self.opened(source, loaded);
    }

    /// A map loaded for [`App::open`]: it replaces the current one (an
    /// answer for a map no longer being opened is dropped).
    pub fn opened(&mut self, source: Source, loaded: Result<Map, String>) {
        if self.opening.take().is_some_and(|o| o != source) {
            return;
        }
        match loaded {
            Ok(map) => {
                if let Source::File(p) = &source {
                    self.remember(p);
                }
                self.saved = map.clone();
                self.map = map;
                self.source = source;
                self.history.clear();
                self.step = 0;
                self.carry = None;
                self.drag = None;
                self.slots = Default::default();
                self.drive = None;
                self.clamp_cursor();
                self.replan(false);
                self.status = Some(format!("opened {}", self.map.name));
                self.recovered = None;
                self.offer_recovery();
            }
            Err(e) => self.status = Some(format!("cannot open: {e}")),
        }
    }

    /// Save to `path`, asking first before replacing a file that is not
    /// this map's own (unless `replace`) and before dropping events that no
    /// longer fit (unless `drop_events`).
    fn save(&mut self, path: PathBuf, replace: bool, drop_events: bool) {
        if !replace && path.exists() && !self.is_source(&path) {
            self.modal = Modal::Question(Question::Overwrite(path));
            return;
        }
        let mut map = self.map.clone();
        let fits = map.events_apply();
        if !fits {
            if !drop_events {
                let steps: Vec<String> = map.events.iter().map(|e| e.step.to_string()).collect();
                let what = format!(
                    "{} event{} at step{} {}",
                    steps.len(),
                    if steps.len() == 1 { "" } else { "s" },
                    if steps.len() == 1 { "" } else { "s" },
                    steps.join(", ")
                );
                self.modal = Modal::Question(Question::DropEvents { path, what });
                return;
            }
            map.events.clear();
        }
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            // A missing folder is created; any other problem is reported by save.
            let _ = std::fs::create_dir_all(dir);
        }
        let saved = match self.source.text() {
            Some(text) => map.save_over(&path, &text),
            None => map.save(&path),
        };
        match saved {
            Ok(()) => {
                let note = if fits { "" } else { " without its events" };
                if !fits {
                    self.history.push(self.snapshot());
                    self.map = map;
                    self.step = 0;
                }
                if let Some(r) = self.recovered.take() {
                    let _ = std::fs::remove_file(r);
                }
                self.saved = self.map.clone();
                self.remember(&path);
                self.source = Source::File(path.clone());
                self.status = Some(format!("saved to {}{note}", path.display()));
            }
            Err(e) => self.status = Some(format!("save failed, edits kept: {e}")),
        }
    }

    /// Whether `path` is the file this map was loaded from (or last saved to).
    fn is_source(&self, path: &Path) -> bool {
        match &self.source {
            Source::File(own) => {
                own == path
                    || matches!(
                        (std::fs::canonicalize(own), std::fs::canonicalize(path)),
                        (Ok(a), Ok(b)) if a == b
                    )
            }
            Source::Builtin(_) => false,
        }
    }
}

/// A well-mixed next seed (SplitMix64), so `r` jumps far.
fn splitmix(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
