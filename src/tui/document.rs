//! The document: the open map, where it came from and what was saved, its
//! undo history and event steps, and the file operations (open through the
//! worker's load lane, save, save as, recover, a new map put in place).
//! `u`, `Ctrl-r`, `c`, `e`, `w` and `W` are its keys. Every change of the
//! map asks for a rerun. What a frame reads of the map is kept beside it,
//! so that no frame looks at every cell: the obstacles at every zoom
//! ([`Occupancy`]) and whether there are unsaved changes, both brought up
//! to date when the map changes.

use std::path::{Path, PathBuf};

use crate::benchmark;
use evopath_engine::map::{Cell, Map, Source};

use super::action::Action;
use super::component::{EventState, Part, Queue, Request, Saving};
use super::edit::{History, Snapshot};
use super::keys::{self, Binding};
use super::occupancy::Occupancy;
use super::picker;
use super::popups::Question;
use super::recovery;
use super::worker::{Job, Work, Worker};

/// A map to open: where from, and for a Moving AI `.map` which problem of
/// its scenarios (none: the first).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Opening {
    pub source: Source,
    pub problem: Option<usize>,
}

impl From<Source> for Opening {
    fn from(source: Source) -> Self {
        Opening {
            source,
            problem: None,
        }
    }
}

impl Opening {
    /// Read the map (the worker's load lane does, or the caller for a
    /// built-in map).
    pub fn load(&self) -> Result<Map, String> {
        benchmark::load(&self.source, self.problem)
    }
}

pub struct Document {
    map: Map,
    source: Source,
    /// The map as it was last opened or saved.
    saved: Map,
    history: History,
    /// Event steps applied so far.
    step: u32,
    /// The recovery file whose edits were opened (removed once saved).
    recovered: Option<PathBuf>,
    /// The map being opened, while the worker reads it.
    opening: Option<Opening>,
    /// The map came from a Moving AI `.map` file: a save asks for the name
    /// of a TOML file (never over the `.map`).
    imported: bool,
    /// The generation of the newest open (an older answer is dropped).
    opens: u64,
    /// The map's obstacles at every zoom.
    overview: Occupancy,
    /// The map differs from `saved`.
    dirty: bool,
    /// A new map never saved: unsaved however little it was edited.
    unsaved_new: bool,
    /// The map's file as it was on disk when opened or last saved (a save
    /// over a file changed since asks first).
    on_disk: Option<Stamp>,
}

/// What tells one version of a file from another without reading it: its
/// size, modification time and inode (a save by another program, atomic
/// or not, changes at least one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Stamp {
    len: u64,
    modified: Option<std::time::SystemTime>,
    inode: (u64, u64),
}

impl Stamp {
    /// The stamp of the file at `path` (through links); `None` when there
    /// is none.
    fn of(path: &Path) -> Option<Stamp> {
        use std::os::unix::fs::MetadataExt;
        let m = std::fs::metadata(path).ok()?;
        Some(Stamp {
            len: m.len(),
            modified: m.modified().ok(),
            inode: (m.dev(), m.ino()),
        })
    }

    /// The stamp of a map's file, if it came from one.
    fn of_source(source: &Source) -> Option<Stamp> {
        match source {
            Source::File(path) => Stamp::of(path),
            Source::Builtin(_) => None,
        }
    }
}

impl Document {
    pub fn new(map: Map, source: Source) -> Self {
        Document {
            on_disk: Stamp::of_source(&source),
            imported: benchmark::is_benchmark_source(&source),
            saved: map.clone(),
            overview: Occupancy::of(&map),
            dirty: false,
            map,
            source,
            history: History::default(),
            step: 0,
            recovered: None,
            opening: None,
            opens: 0,
            unsaved_new: false,
        }
    }

    pub fn map(&self) -> &Map {
        &self.map
    }

    pub fn source(&self) -> &Source {
        &self.source
    }

    /// Event steps applied so far.
    pub fn step(&self) -> u32 {
        self.step
    }

    /// Unsaved changes.
    pub fn dirty(&self) -> bool {
        self.unsaved_new || self.dirty
    }

    /// The map's obstacles at every zoom.
    pub fn overview(&self) -> &Occupancy {
        &self.overview
    }

    /// The map changed (other than by painting cells): what is kept
    /// beside it follows.
    fn changed(&mut self) {
        self.dirty = self.map != self.saved;
        self.overview = Occupancy::of(&self.map);
    }

    /// The map being opened in the background, if any.
    pub fn opening(&self) -> Option<&Source> {
        self.opening.as_ref().map(|o| &o.source)
    }

    /// How many times the history changed (see [`History::count`]).
    pub fn history_count(&self) -> u64 {
        self.history.count()
    }

    /// The keys of the document, from the key table.
    pub fn commands() -> impl Iterator<Item = &'static Binding> {
        keys::commands_of(Part::Document)
    }

    /// `u`, `Ctrl-r`, `c`, `e`, `w` (a built-in or new map is saved under
    /// a name in `maps_dir`, asked for first) and `W` (any map under a
    /// name asked for, the current one proposed).
    pub fn event(&mut self, action: Action, maps_dir: &Path, q: &mut Queue) -> EventState {
        match action {
            Action::Undo => match self.history.undo(self.snapshot()) {
                Some(s) => self.restore(s, q),
                None => q.push(Request::Say("nothing to undo".into())),
            },
            Action::Redo => match self.history.redo(self.snapshot()) {
                Some(s) => self.restore(s, q),
                None => q.push(Request::Say("nothing to redo".into())),
            },
            Action::Clear => {
                self.edit(q, |m| {
                    m.clear_obstacles();
                    true
                });
            }
            Action::PlayEvents => self.play_events(q),
            Action::Save if self.imported => {
                let path = match &self.source {
                    Source::File(p) => p.with_extension("toml"),
                    Source::Builtin(_) => maps_dir.join(format!("{}.toml", self.map.file_stem())),
                };
                q.push(Request::AskName(path.display().to_string()));
            }
            Action::Save => q.push(match &self.source {
                Source::File(path) => Request::Save(Saving::to(path.clone(), true)),
                Source::Builtin(_) => Request::AskName(self.proposed_name(maps_dir)),
            }),
            Action::SaveAs => q.push(Request::AskName(match &self.source {
                Source::File(path) => path.display().to_string(),
                Source::Builtin(_) => self.proposed_name(maps_dir),
            })),
            _ => return EventState::NotConsumed,
        }
        EventState::Consumed
    }

    /// A file in `maps_dir` named for the map.
    fn proposed_name(&self, maps_dir: &Path) -> String {
        format!("{}/{}.toml", maps_dir.display(), self.map.file_stem())
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            map: self.map.clone(),
            step: self.step,
        }
    }

    fn restore(&mut self, s: Snapshot, q: &mut Queue) {
        self.map = s.map;
        self.step = s.step;
        self.changed();
        q.push(Request::Replan { warm: false });
    }

    /// Apply an undoable edit that may change any obstacle; rerun if it
    /// changed the map.
    pub fn edit(&mut self, q: &mut Queue, f: impl FnOnce(&mut Map) -> bool) -> bool {
        self.apply(q, None, true, f)
    }

    /// Apply an undoable edit that changes no obstacle but (perhaps) those
    /// of `cells`, so that only they are looked at again.
    pub fn edit_cells(
        &mut self,
        q: &mut Queue,
        cells: &[Cell],
        f: impl FnOnce(&mut Map) -> bool,
    ) -> bool {
        self.apply(q, Some(cells), true, f)
    }

    /// Apply a change of settings (no obstacle changes) that joins the
    /// newest undo step (no new step); rerun if it changed the map.
    pub fn edit_joined(&mut self, q: &mut Queue, f: impl FnOnce(&mut Map) -> bool) -> bool {
        self.apply(q, Some(&[]), false, f)
    }

    /// An edit: `f` on the map, kept if it says so and the map changed
    /// (a new undo step if `step`), else undone. `touched` names the only
    /// cells whose obstacles may change (`None`: any).
    fn apply(
        &mut self,
        q: &mut Queue,
        touched: Option<&[Cell]>,
        step: bool,
        f: impl FnOnce(&mut Map) -> bool,
    ) -> bool {
        let before = self.snapshot();
        if !(f(&mut self.map) && self.map != before.map) {
            self.map = before.map;
            return false;
        }
        match touched {
            Some(cells) => {
                for c in cells {
                    let now = self.map.is_obstacle(*c);
                    if now != before.map.is_obstacle(*c) {
                        self.overview.changed(*c, now);
                    }
                }
                self.dirty = self.map != self.saved;
            }
            None => self.changed(),
        }
        if step {
            self.history.push(before);
        }
        q.push(Request::Replan { warm: false });
        true
    }

    /// The state before a gesture's live edits ([`Document::paint`]).
    pub fn before_gesture(&self) -> Snapshot {
        self.snapshot()
    }

    /// Paint or erase cells live, without an undo step of their own (the
    /// gesture makes one when it ends, [`Document::end_gesture`]),
    /// rerunning with the newest map.
    pub fn paint(&mut self, cells: &[Cell], erase: bool, q: &mut Queue) {
        let mut changed = false;
        for c in cells {
            if self.map.is_obstacle(*c) == erase && self.map.set_obstacle(*c, !erase) {
                self.overview.changed(*c, !erase);
                changed = true;
            }
        }
        if changed {
            self.dirty = true;
            q.push(Request::Replan { warm: false });
        }
    }

    /// A gesture's live edits end: one undo step back to `before`, if the
    /// map changed.
    pub fn end_gesture(&mut self, before: Snapshot) {
        if self.map != before.map {
            self.history.push(before);
        }
        self.dirty = self.map != self.saved;
    }

    /// `e`: the next event step of the map, replanned warm.
    fn play_events(&mut self, q: &mut Queue) {
        let next = self.step + 1;
        let last = self.map.last_step();
        if next > last {
            q.push(Request::Say(match last {
                0 => "this map has no events".into(),
                1 => "the map's one event step is played (u undoes it)".into(),
                _ => format!("all {last} event steps are played (u undoes them)"),
            }));
            return;
        }
        let before = self.snapshot();
        match self.map.apply_step(next) {
            Ok(()) => {
                self.step = next;
                self.history.push(before);
                self.changed();
                q.push(Request::Replan { warm: true });
                let note = format!("event step {next} of {last}");
                q.push(Request::Say(format!(
                    "{note}: replanning from the last paths"
                )));
                q.push(Request::SayWhenPlanned(format!(
                    "{note}: replanned from the last paths"
                )));
            }
            Err(e) => q.push(Request::Say(format!("event step {next} cannot apply: {e}"))),
        }
    }

    /// Start opening another map: a file is read by the worker's load lane
    /// (so a large file never freezes the screen); a built-in map is here
    /// at once, with the generation to hand to [`Document::take_opening`].
    pub fn open(
        &mut self,
        opening: Opening,
        worker: &mut Worker,
        q: &mut Queue,
    ) -> Option<(u64, Result<Map, String>)> {
        self.opens += 1;
        self.opening = Some(opening.clone());
        if let Source::File(path) = &opening.source {
            q.push(Request::Say(format!("opening {}...", path.display())));
            worker.request(Job {
                generation: self.opens,
                work: Work::Load(opening),
            });
            return None;
        }
        let loaded = opening.load();
        Some((self.opens, loaded))
    }

    /// Whether a loaded map of `generation` is the one being opened (then
    /// it no longer is); an older one is dropped.
    pub fn take_opening(&mut self, generation: u64) -> bool {
        if generation != self.opens || self.opening.is_none() {
            return false;
        }
        self.opening = None;
        true
    }

    /// The opened map replaces this one, and its history.
    pub fn replace(&mut self, map: Map, source: Source, recent: Option<&Path>) {
        if let Source::File(p) = &source {
            remember(recent, p);
        }
        self.saved = map.clone();
        self.map = map;
        self.imported = benchmark::is_benchmark_source(&source);
        self.on_disk = Stamp::of_source(&source);
        self.source = source;
        self.history.clear();
        self.step = 0;
        self.recovered = None;
        self.changed();
        self.unsaved_new = false;
    }

    /// A new map (the new-map form's) replaces this one: unsaved, with no
    /// file yet (`w` asks for a name).
    pub fn create(&mut self, map: Map) {
        let source = Source::Builtin(map.file_stem());
        self.replace(map, source, None);
        self.unsaved_new = true;
    }

    /// Ask whether to open each recovery file of this map (newest first),
    /// if there are any.
    pub fn offer_recovery(&self, offer: bool, q: &mut Queue) {
        if !offer {
            return;
        }
        let found = recovery::existing(&self.source);
        if let Some((path, more)) = found.split_first() {
            let (path, more) = (path.clone(), more.to_vec());
            q.push(Request::Ask(Question::Recover { path, more }));
        }
    }

    /// Open the edits saved in a recovery file as unsaved edits of this map.
    pub fn recover(&mut self, path: PathBuf, q: &mut Queue) {
        match Map::load(&path) {
            Ok(map) if map.width() == self.map.width() && map.height() == self.map.height() => {
                self.history.push(self.snapshot());
                self.map = map;
                self.step = 0;
                self.changed();
                q.push(Request::Replan { warm: false });
                q.push(Request::Say(format!(
                    "recovered the edits from {}: w saves them",
                    path.display()
                )));
                self.recovered = Some(path);
            }
            Ok(_) => q.push(Request::Say(format!(
                "{} holds a map of another size: not opened",
                path.display()
            ))),
            Err(e) => q.push(Request::Say(format!("cannot read the recovery file: {e}"))),
        }
    }

    /// What to ask before saving as `saving` says, if anything: replacing
    /// a file that is not this map's own (unless `replace`), a file that
    /// changed on disk since it was opened or that belongs to another user
    /// (unless `confirmed`), dropping events that no longer fit (unless
    /// `drop_events`).
    fn question_before(&self, saving: &Saving, map: &Map) -> Option<Question> {
        let path = &saving.path;
        if !saving.replace && path.exists() && (self.imported || !self.is_source(path)) {
            return Some(Question::Overwrite(path.clone()));
        }
        if !saving.confirmed {
            if self.is_source(path) && Stamp::of(path) != self.on_disk {
                return Some(Question::Changed(saving.clone()));
            }
            if let Some(owner) = evopath_engine::save::foreign_owner(path) {
                let saving = saving.clone();
                return Some(Question::Foreign { saving, owner });
            }
        }
        if !saving.drop_events && !map.events_apply() {
            let what = events_named(map);
            let saving = saving.clone();
            return Some(Question::DropEvents { saving, what });
        }
        None
    }

    /// Save as `saving` says, asking first what [`Document::question_before`]
    /// finds. A saved file joins the `recent` files.
    pub fn save(&mut self, saving: Saving, recent: Option<&Path>, q: &mut Queue) {
        let mut map = self.map.clone();
        if let Some(question) = self.question_before(&saving, &map) {
            q.push(Request::Ask(question));
            return;
        }
        let path = saving.path;
        let fits = map.events_apply();
        if !fits {
            map.events.clear();
        }
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            // A missing folder is created; any other problem is reported by save.
            let _ = std::fs::create_dir_all(dir);
        }
        // A `.map` file's text is not a map file's to keep the layout of.
        let saved = match self.source.text().filter(|_| !self.imported) {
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
                self.on_disk = Stamp::of(&path);
                self.dirty = false;
                self.unsaved_new = false;
                remember(recent, &path);
                self.source = Source::File(path.clone());
                self.imported = false;
                q.push(Request::Say(format!("saved to {}{note}", path.display())));
            }
            // The way out first: a long reason may not fit the screen.
            Err(e) => q.push(Request::Say(format!(
                "save failed, edits kept (W saves under another name): {e}"
            ))),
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

    /// Whether `source` is the map that is open.
    pub fn is_open(&self, source: &Source) -> bool {
        match source {
            Source::Builtin(_) => *source == self.source,
            Source::File(p) => self.is_source(p),
        }
    }
}

/// The map's events by step: "2 events at steps 1, 3".
fn events_named(map: &Map) -> String {
    let steps: Vec<String> = map.events.iter().map(|e| e.step.to_string()).collect();
    let many = if steps.len() == 1 { "" } else { "s" };
    format!(
        "{} event{many} at step{many} {}",
        steps.len(),
        steps.join(", ")
    )
}

/// Add `path` to the recent files kept in `recent`, if they are kept.
fn remember(recent: Option<&Path>, path: &Path) {
    if let Some(file) = recent {
        picker::remember(file, path);
    }
}
