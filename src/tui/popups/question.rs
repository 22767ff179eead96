//! The yes/no questions: `y` says yes, any other key no.

use std::path::PathBuf;

use ratatui::Frame;
use ratatui::layout::Rect;

use super::super::document::Opening;
use evopath_engine::map::Map;

use super::super::action::Action;
use super::super::component::{Queue, Request};
use super::super::theme::Theme;
use super::super::ui::{centred, dialog::Dialog};
use super::PopupState;

/// A question that waits for `y`.
#[derive(Clone, Debug, PartialEq)]
pub enum Question {
    Quit,
    Open(Opening),
    /// Put a new map in place of one with unsaved edits.
    New(Box<Map>),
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

impl Question {
    /// Any key answers, and closes the question.
    pub fn event(&self, action: Action, q: &mut Queue) -> PopupState {
        q.push(match (action, self.clone()) {
            (Action::Answer(true), Question::Quit) => Request::Quit,
            (Action::Answer(true), Question::Open(source)) => Request::Open(source),
            (Action::Answer(true), Question::New(map)) => Request::Create(map),
            (Action::Answer(true), Question::Overwrite(path)) => Request::Save {
                path,
                replace: true,
                drop_events: false,
            },
            (Action::Answer(true), Question::DropEvents { path, .. }) => Request::Save {
                path,
                replace: true,
                drop_events: true,
            },
            (Action::Answer(true), Question::Recover(path)) => Request::Recover(path),
            (_, Question::Recover(path)) => Request::Say(format!(
                "kept {}; it is offered again until you delete it",
                path.display()
            )),
            _ => Request::Say("cancelled".into()),
        });
        PopupState::Closed
    }

    /// The question's title and its line.
    fn words(&self) -> (&'static str, String) {
        match self {
            Question::Quit => ("quit?", "There are unsaved changes. Quit anyway?".into()),
            Question::Open(_) => (
                "open?",
                "There are unsaved changes. Open the other map anyway?".into(),
            ),
            Question::New(map) => (
                "new map?",
                format!(
                    "There are unsaved changes. Make the new map ({}) anyway?",
                    evopath_engine::text::escape_display(&map.name)
                ),
            ),
            Question::Overwrite(path) => (
                "replace?",
                format!(
                    "{} exists and is not the file this map came from. Replace it?",
                    evopath_engine::text::escape_display(&path.display().to_string())
                ),
            ),
            Question::DropEvents { path, what } => (
                "save without events?",
                format!(
                    "The edited obstacles no longer fit the map's {what}. Save {} without them?",
                    evopath_engine::text::escape_display(&path.display().to_string())
                ),
            ),
            Question::Recover(path) => (
                "recover?",
                format!(
                    "Unsaved edits of this map were written to {} when evopath was stopped. Open them? (no keeps the file)",
                    evopath_engine::text::escape_display(&path.display().to_string())
                ),
            ),
        }
    }

    pub fn draw(&self, f: &mut Frame, body: Rect, theme: Theme) {
        let (title, line) = self.words();
        let width: u16 = 60;
        let text_rows =
            u16::try_from(line.chars().count().div_ceil(usize::from(width - 2))).unwrap_or(4);
        let dialog = Dialog {
            title,
            lines: vec![line, String::new(), "y: yes    any other key: no".into()],
            theme,
        };
        f.render_widget(&dialog, centred(body, width, text_rows + 5));
    }
}
