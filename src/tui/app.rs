//! The app: the parts of the TUI side by side, and what goes between them.
//! Each part owns its state, its keys and its drawing (`component.rs`);
//! the app routes an action to the open popup, or else down the main
//! screen's parts until one takes it (gitui's chain), carries out what the
//! parts ask for ([`Request`]), hands the worker's answers to the part that
//! asked, and draws the screen from the parts (`app/draw.rs`).

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::mpsc::Sender;
use std::time::Duration;

use evopath_engine::map::{Map, Source};
use evopath_engine::solver::{Algorithm, RunConfig};

mod draw;
mod gif_export;

use super::action::{Action, Focus};
use super::animation::Animation;
use super::clock::Clock;
use super::component::{EventState, Part, Queue, Request};
use super::document::{Document, Opening};
use super::drive::DriveControl;
use super::editor::Editor;
use super::events::LoopEvent;
use super::keys::{self, Binding};
use super::planning::Planning;
use super::popups::{Popups, Question};
use super::status::Status;
use super::theme::Theme;
use super::ui::layout::{Look, Screen};
use super::viewport::Viewport;
use super::worker::{Answer, Computed, Lane, Threading, Worker};

/// How the TUI runs.
#[derive(Clone, Debug)]
pub struct Options {
    /// Draw lines with ASCII characters instead of Braille.
    pub ascii: bool,
    /// Colours (off with NO_COLOR).
    pub color: bool,
    /// The worker's lanes in threads, or each job run in the loop (tests).
    pub threading: Threading,
    /// Show this run time instead of the measured one (reproducible frames).
    pub fixed_elapsed: Option<Duration>,
    /// Limits of every run: the engine's run configuration, of which the
    /// TUI uses the iteration and evaluation limits (each job has its own
    /// seed, warm start, deadline and cancel flag).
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
    /// Test hook: every run of this solver panics in the worker.
    #[doc(hidden)]
    pub panic_in: Option<Algorithm>,
}

/// How long a status message stays by default.
pub const MESSAGE_TIME: Duration = Duration::from_secs(5);

impl Default for Options {
    fn default() -> Self {
        Options {
            ascii: false,
            color: true,
            threading: Threading::Threads,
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
            panic_in: None,
        }
    }
}

/// What the app asks of the loop.
#[derive(Default)]
struct Wants {
    quit: bool,
    /// The signal that ended the loop, if one did.
    signal: Option<i32>,
    /// The next frame drawn is to be written as SVG.
    export: bool,
    /// Ctrl-z: stop until `fg`.
    suspend: bool,
    /// A GIF is being made (`X`).
    exporting_gif: bool,
}

pub struct App {
    options: Options,
    document: Document,
    planning: Planning,
    animation: Animation,
    drive: DriveControl,
    editor: Editor,
    viewport: Viewport,
    status: Status,
    popups: Popups,
    worker: Worker,
    /// The layout of the last frame, for input.
    screen: Screen,
    wants: Wants,
    /// The loop's channel, for what a thread of the app itself sends back.
    tx: Sender<LoopEvent>,
}

impl App {
    pub fn new(map: Map, source: Source, options: Options, tx: Sender<LoopEvent>) -> Self {
        // A map file opened from the command line joins the recent files,
        // as one opened in the picker does.
        if let (Some(recent), Source::File(path)) = (&options.recent, &source) {
            super::picker::remember(recent, path);
        }
        let loop_tx = tx.clone();
        let notify = Arc::new(move |a| tx.send(LoopEvent::Answer(Box::new(a))).is_ok());
        let mut app = App {
            planning: Planning::new(&map, options.seed),
            document: Document::new(map, source),
            worker: Worker::new(options.threading, notify),
            animation: Animation::default(),
            drive: DriveControl::default(),
            editor: Editor::default(),
            viewport: Viewport::default(),
            status: Status::default(),
            popups: Popups::default(),
            screen: Screen::default(),
            wants: Wants::default(),
            tx: loop_tx,
            options,
        };
        app.replan(false);
        let mut q = Queue::new();
        app.document
            .offer_recovery(app.options.offer_recovery, &mut q);
        app.run(q);
        app
    }

    pub fn options(&self) -> &Options {
        &self.options
    }

    pub fn theme(&self) -> Theme {
        Theme::new(self.options.color, self.options.ascii)
    }

    pub fn document(&self) -> &Document {
        &self.document
    }

    pub fn planning(&self) -> &Planning {
        &self.planning
    }

    pub fn animation(&self) -> &Animation {
        &self.animation
    }

    pub fn drive(&self) -> &DriveControl {
        &self.drive
    }

    pub fn editor(&self) -> &Editor {
        &self.editor
    }

    pub fn viewport(&self) -> &Viewport {
        &self.viewport
    }

    pub fn popups(&self) -> &Popups {
        &self.popups
    }

    /// The status line's message.
    pub fn status(&self) -> Option<&str> {
        self.status.message()
    }

    /// The layout of the last frame.
    pub fn screen(&self) -> &Screen {
        &self.screen
    }

    /// What receives input.
    pub fn focus(&self) -> Focus {
        self.popups.focus()
    }

    pub fn should_quit(&self) -> bool {
        self.wants.quit
    }

    /// A signal asks the program to end: leave the loop (the caller writes
    /// unsaved edits to a recovery file).
    pub fn signal(&mut self, signal: i32) {
        self.wants.signal = Some(signal);
        self.wants.quit = true;
    }

    pub fn signalled(&self) -> Option<i32> {
        self.wants.signal
    }

    /// True once after Ctrl-z: the loop is to stop until continued.
    pub fn take_suspend(&mut self) -> bool {
        std::mem::take(&mut self.wants.suspend)
    }

    /// True once after `x`: the frame just drawn is to be exported.
    pub fn take_export(&mut self) -> bool {
        std::mem::take(&mut self.wants.export)
    }

    /// Write an exported frame to a new file in the export folder, and say
    /// where (or why not).
    pub fn exported(&mut self, svg: Result<String, String>) {
        let stem = self.document.map().file_stem();
        let path = super::export::free_name(&self.options.export_dir, &stem);
        let written = svg
            .and_then(|s| evopath_engine::save::save_atomic(&path, &s).map_err(|e| e.to_string()));
        self.status.say(match written {
            Ok(()) => format!("wrote {}", path.display()),
            Err(e) => format!("cannot export the screen to {}: {e}", path.display()),
        });
    }

    /// Note when the status message changed, so that it expires
    /// [`Options::message_time`] after it appeared (called after every
    /// event).
    pub fn stamp_status(&mut self) {
        self.status.stamp();
    }

    /// How long the loop may wait for input before a tick: the next
    /// animation frame, the next tick of the drive, or when the status
    /// message expires, whichever comes first.
    pub fn tick(&self) -> Option<Duration> {
        let message = self.status.wait(self.options.message_time);
        [self.animation.wait(), self.drive.wait(), message]
            .into_iter()
            .flatten()
            .min()
    }

    /// Advance the animation and the drive when they are due; true if the
    /// screen changed.
    pub fn on_tick(&mut self) -> bool {
        let mut changed = self.status.expire(self.options.message_time);
        let mut q = Queue::new();
        let (clock, map) = (self.options.clock, self.document.map());
        changed |= self.animation.on_tick(clock, &self.planning, map, &mut q);
        changed |= self.drive.on_tick(clock, &mut self.worker);
        self.run(q);
        changed
    }

    /// An action from input: to the open popup, else to the main screen.
    pub fn update(&mut self, action: Action) {
        if action == Action::Nothing {
            return;
        }
        let mut q = Queue::new();
        if self.popups.open().is_some() {
            self.popups
                .event(action, &mut self.document, &self.options, &mut q);
        } else {
            self.main_event(action, &mut q);
        }
        self.run(q);
    }

    /// The main screen: the status message goes (but for the pointer),
    /// then the parts in turn until one takes the action; which part took
    /// it. The order matters once: the animation takes the drive's keys
    /// while it is on. The key table names each key's part, and a test
    /// holds the two equal.
    fn main_event(&mut self, action: Action, q: &mut Queue) -> Option<Part> {
        if !matches!(action, Action::Pointer(_) | Action::Hover(_)) {
            self.status.hush();
        }
        let seed = self.planning.seed();
        let (cursor, look) = (self.editor.cursor(), self.viewport.look());
        // The animation and the drive each take the screen: the keys act on
        // the one shown, so neither starts under the other.
        if action == Action::Animate && self.drive.robots().is_some() {
            q.push(Request::Say(
                "the drive is on: Esc stops it, then a animates the searches".into(),
            ));
            return Some(Part::Animation);
        }
        if action == Action::ResetDrive && self.animation.is_on() {
            self.animation.stop();
        }
        if action == Action::Messages {
            self.popups.show_log(self.status.log());
            return Some(Part::Popups);
        }
        let part = if self.shell_event(action, q).is_consumed() {
            Part::Shell
        } else if (self.editor)
            .event(action, &mut self.document, q)
            .is_consumed()
        {
            Part::Editor
        } else if (self.viewport)
            .event(action, (self.document.map(), &self.screen, cursor), q)
            .is_consumed()
        {
            Part::Viewport
        } else if (self.document)
            .event(action, &self.options.maps_dir, q)
            .is_consumed()
        {
            Part::Document
        } else if self.planning.event(action, q).is_consumed() {
            Part::Planning
        } else if (self.animation)
            .event(action, &self.planning, self.document.map(), q)
            .is_consumed()
        {
            Part::Animation
        } else if (self.drive)
            .event(action, (self.document.map(), seed), &mut self.worker, q)
            .is_consumed()
        {
            Part::Drive
        } else if (self.popups)
            .event(action, &mut self.document, &self.options, q)
            .is_consumed()
        {
            Part::Popups
        } else {
            return None;
        };
        self.keep_in_view(cursor, look);
        if action == Action::Follow {
            self.track_robot();
        }
        Some(part)
    }

    /// The window follows the cursor when it left it; a window that moved
    /// otherwise (a pan, a zoom) takes the cursor along.
    fn keep_in_view(&mut self, cursor: evopath_engine::map::Cell, look: Look) {
        let now = self.viewport.look();
        if now != look {
            self.editor.unhover();
        }
        if self.editor.cursor() != cursor {
            self.viewport.reveal(self.editor.cursor(), &self.screen);
        } else if now != look
            && now.view == look.view
            && let Some(w) = self.viewport.window(&self.screen)
        {
            let map = self.document.map();
            self.editor.keep_in(w, (map.width(), map.height()));
        }
    }

    /// During a drive, the window follows the chosen robot (and the cursor
    /// stays in view).
    fn track_robot(&mut self) {
        let (Some(a), Some(robots)) = (self.viewport.follows(), self.drive.robots()) else {
            return;
        };
        let Some(d) = robots.drive(a) else { return };
        let look = self.viewport.look();
        self.viewport.track(d.robot(), &self.screen);
        let cursor = self.editor.cursor();
        self.keep_in_view(cursor, look);
    }

    /// The app's own keys: quit (asking first when there are unsaved
    /// edits), Esc, and exporting the screen.
    fn shell_event(&mut self, action: Action, q: &mut Queue) -> EventState {
        match action {
            Action::Quit if self.document.dirty() => q.push(Request::Ask(Question::Quit)),
            Action::Quit => self.wants.quit = true,
            Action::Cancel => {
                let mut done: Vec<&str> = Vec::new();
                done.extend(self.animation.stop());
                done.extend(self.drive.cancel());
                done.extend(self.editor.cancel());
                q.push(Request::Say(if done.is_empty() {
                    "nothing to stop (q quits)".into()
                } else {
                    done.join(", ")
                }));
            }
            Action::Export => self.wants.export = true,
            Action::Suspend => self.wants.suspend = true,
            Action::ExportGif => self.export_gif(q),
            _ => return EventState::NotConsumed,
        }
        EventState::Consumed
    }

    /// The keys of the app itself, from the key table.
    pub fn commands() -> impl Iterator<Item = &'static Binding> {
        keys::commands_of(Part::Shell)
    }

    /// Carry out what the parts asked for, in order; what a request leads
    /// to is carried out at once, before the next one (as a call would).
    fn run(&mut self, queue: Queue) {
        for request in queue {
            self.apply(request);
        }
    }

    fn apply(&mut self, request: Request) {
        let mut q = Queue::new();
        match request {
            Request::Replan { warm } => self.replan(warm),
            Request::Say(message) => self.status.say(message),
            Request::Hush => self.status.hush(),
            Request::SayWhenPlanned(message) => self.status.when_planned(message),
            Request::Ask(question) => self.popups.ask(question),
            Request::AskName(proposed) => self.popups.ask_name(proposed),
            Request::Open(opening) => self.open(opening),
            Request::AskProblem(opening) => self.popups.ask_problem(opening),
            Request::Create(map) => self.create(*map),
            Request::Save(saving) => {
                let recent = self.options.recent.as_deref();
                (self.document).save(saving, recent, &mut q);
            }
            Request::Recover(path) => self.document.recover(path, &mut q),
            Request::PauseDrive => self.drive.pause(),
            Request::Quit => self.wants.quit = true,
        }
        self.run(q);
    }

    /// Rerun all solvers on the current map (and the optimum if the problem
    /// changed); `warm` starts each from its previous best. The animation
    /// stops, and the drive follows the change.
    fn replan(&mut self, warm: bool) {
        let map = self.document.map();
        self.editor.clamp_to(map);
        self.animation.stop();
        let mut q = Queue::new();
        self.drive.follow(map, self.planning.seed(), &mut q);
        self.run(q);
        let (map, options) = (self.document.map(), &self.options);
        (self.planning).replan(
            map,
            warm,
            &options.limits,
            options.time_limit,
            options.panic_in,
            &mut self.worker,
        );
    }

    /// An answer of the worker, for the part that asked; stale ones are
    /// dropped. True if the screen changed.
    pub fn answered(&mut self, answer: Answer) -> bool {
        let Answer {
            generation,
            lane,
            result,
        } = answer;
        let mut q = Queue::new();
        let changed = match (lane, result) {
            (Lane::Solver(a), result) => {
                if self.planning.solved(a, generation, result) && self.planning.all_answered() {
                    self.status.planned();
                }
                true
            }
            (Lane::Optimum, result) => {
                self.planning.optimum_found(generation, result);
                true
            }
            (Lane::Drive, Ok(Computed::Drove(drives, overviews))) => {
                let changed = self
                    .drive
                    .drove(generation, Ok((drives, overviews)), &mut q);
                self.track_robot();
                changed
            }
            (Lane::Drive, Err(p)) => self.drive.drove(generation, Err(p), &mut q),
            (Lane::Load, Ok(Computed::Loaded(opening, loaded))) => {
                self.opened(generation, opening.source, *loaded);
                true
            }
            (Lane::Load, Err(p)) => {
                if self.document.take_opening(generation) {
                    q.push(Request::Say(format!(
                        "cannot open: reading the map failed: {p}"
                    )));
                }
                true
            }
            (Lane::Drive | Lane::Load, Ok(_)) => false,
        };
        self.run(q);
        changed
    }

    /// Open another map, discarding the current one and its history. A
    /// file is read by the worker, so a large file never freezes the
    /// screen; [`App::answered`] takes it.
    pub fn open(&mut self, opening: impl Into<Opening>) {
        let opening = opening.into();
        let mut q = Queue::new();
        let now = (self.document).open(opening.clone(), &mut self.worker, &mut q);
        self.run(q);
        if let Some((generation, loaded)) = now {
            self.opened(generation, opening.source, loaded);
        }
    }

    /// A map loaded for [`App::open`]: it replaces the current one (an
    /// answer for a map no longer being opened is dropped).
    fn opened(&mut self, generation: u64, source: Source, loaded: Result<Map, String>) {
        if !self.document.take_opening(generation) {
            return;
        }
        let map = match loaded {
            Ok(map) => map,
            Err(e) => return self.status.say(format!("cannot open: {e}")),
        };
        let recent = self.options.recent.as_deref();
        self.document.replace(map, source, recent);
        self.editor.reset();
        self.viewport.reset();
        self.planning.clear();
        self.drive.stop();
        self.replan(false);
        let name = &self.document.map().name;
        self.status.say(format!("opened {name}"));
        let mut q = Queue::new();
        (self.document).offer_recovery(self.options.offer_recovery, &mut q);
        self.run(q);
    }

    /// A new map from the form replaces the open one, unsaved.
    fn create(&mut self, map: Map) {
        self.document.create(map);
        self.editor.reset();
        self.planning.clear();
        self.drive.stop();
        self.replan(false);
        let name = &self.document.map().name;
        self.status.say(format!("made {name}: w saves it"));
    }

    /// The layout of the last frame, for input.
    pub fn set_screen(&mut self, screen: Screen) {
        self.popups
            .set_screen(screen.area.width, screen.area.height);
        self.screen = screen;
    }

    /// Route an action on the main screen as [`App::update`] does, and say
    /// which part took it (tests of the key table).
    #[doc(hidden)]
    pub fn route(&mut self, action: Action) -> Option<Part> {
        let mut q = Queue::new();
        let part = self.main_event(action, &mut q);
        self.run(q);
        part
    }
}

#[cfg(test)]
mod tests;
