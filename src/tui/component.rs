//! What the TUI's parts share, in gitui's shape: a part owns its state,
//! answers an [`Action`](super::action::Action) and says whether it took it
//! ([`EventState`]), draws itself, and lists its commands from the one key
//! table ([`Part`] names the owner of each main-screen key).
//!
//! A part never reaches into another: what it wants from the rest of the
//! app (a rerun, a message, a question, a save) goes on a [`Queue`] of
//! [`Request`]s, which the app carries out in order as soon as the part
//! returns (gitui's `InternalEvent` queue).

use std::path::PathBuf;

use super::document::Opening;
use evopath_engine::map::Map;

use super::popups::Question;

/// Whether a part took an action (gitui's `EventState`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventState {
    Consumed,
    NotConsumed,
}

impl EventState {
    pub fn is_consumed(self) -> bool {
        self == EventState::Consumed
    }
}

/// The parts of the main screen that answer keys; each line of the main
/// key table names the part that answers it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// The app itself: quitting, Esc, exporting the screen.
    Shell,
    /// The cursor and the gestures on the grids.
    Editor,
    /// How the grids are shown: panes or overlay, numbers, zoom, window.
    Viewport,
    /// The map, its undo history, its file and its event steps.
    Document,
    /// The solvers' runs and their seed.
    Planning,
    /// The replay of the recorded searches.
    Animation,
    /// The robots' drive (and, while the animation plays, its controls go
    /// to the animation).
    Drive,
    /// The help page, the parameters panel and the map picker, opened from
    /// the main screen; the keys inside them are their own tables.
    Popups,
}

/// What a part asks of the rest of the app.
#[derive(Clone, Debug, PartialEq)]
pub enum Request {
    /// The map or the seed changed: rerun every solver; `warm` starts each
    /// from its previous best.
    Replan {
        warm: bool,
    },
    /// A message for the status line.
    Say(String),
    /// Clear the status line's message.
    Hush,
    /// Replace the message with this once every solver has answered (an
    /// event step's "replanning" becomes "replanned").
    SayWhenPlanned(String),
    /// Ask a yes/no question.
    Ask(Question),
    /// Ask for a file name to save to, proposing this one.
    AskName(String),
    /// Open another map (the question about unsaved edits is behind us).
    Open(Opening),
    /// Ask which problem of the scenarios beside a `.map` file to open.
    AskProblem(Opening),
    /// Put this new map in place of the open one (likewise).
    Create(Box<Map>),
    /// Save, as [`Saving`] says.
    Save(Saving),
    /// Open the edits of a recovery file.
    Recover(PathBuf),
    /// Stop the drive's clock (the animation starts).
    PauseDrive,
    Quit,
}

/// A save to `path`, and what the user already said yes to: `replace` a
/// file that is not this map's own, `drop_events` that no longer fit,
/// `confirmed` overwriting a file that changed on disk since it was opened
/// or that belongs to another user.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Saving {
    pub path: PathBuf,
    pub replace: bool,
    pub drop_events: bool,
    pub confirmed: bool,
}

impl Saving {
    /// A save to `path` that nothing was said yes to yet but (perhaps)
    /// replacing it.
    pub fn to(path: PathBuf, replace: bool) -> Self {
        Saving {
            path,
            replace,
            drop_events: false,
            confirmed: false,
        }
    }
}

/// Requests in the order they were made.
pub type Queue = Vec<Request>;
