//! The questions: `y` says yes, any other key no (and `r` reloads a file
//! that changed on disk).

use std::path::PathBuf;

use ratatui::Frame;
use ratatui::layout::Rect;

use super::super::document::Opening;
use evopath_engine::map::{Map, Source};

use super::super::action::Action;
use super::super::component::{Queue, Request, Saving};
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
        saving: Saving,
        what: String,
    },
    /// Open the edits that a signal saved to this recovery file; `more`
    /// recovery files of the same map are offered after it.
    Recover {
        path: PathBuf,
        more: Vec<PathBuf>,
    },
    /// The file changed on disk since it was opened (another program saved
    /// it): overwrite, reload or cancel.
    Changed(Saving),
    /// The file belongs to another user: replace it (keeping its owner)?
    Foreign {
        saving: Saving,
        owner: u32,
    },
}

impl Question {
    /// Any key answers, and closes the question.
    pub fn event(&self, action: Action, q: &mut Queue) -> PopupState {
        let yes = action == Action::Answer(true);
        match self.clone() {
            Question::Recover { path, more } => {
                q.push(if yes {
                    Request::Recover(path)
                } else {
                    Request::Say(format!(
                        "kept {}; it is offered again until you delete it",
                        path.display()
                    ))
                });
                if let Some((next, rest)) = more.split_first() {
                    q.push(Request::Ask(Question::Recover {
                        path: next.clone(),
                        more: rest.to_vec(),
                    }));
                }
            }
            Question::Changed(saving) if action == Action::Reload => {
                q.push(Request::Open(Source::File(saving.path).into()));
            }
            _ if !yes => q.push(Request::Say("cancelled".into())),
            Question::Quit => q.push(Request::Quit),
            Question::Open(source) => q.push(Request::Open(source)),
            Question::New(map) => q.push(Request::Create(map)),
            Question::Overwrite(path) => q.push(Request::Save(Saving::to(path, true))),
            Question::DropEvents { saving, .. } => q.push(Request::Save(Saving {
                drop_events: true,
                ..saving
            })),
            Question::Changed(saving) | Question::Foreign { saving, .. } => {
                q.push(Request::Save(Saving {
                    confirmed: true,
                    ..saving
                }));
            }
        }
        PopupState::Closed
    }

    /// The keys that answer, as the question's last line says them.
    fn keys(&self) -> &'static str {
        match self {
            Question::Changed(_) => "y: overwrite    r: reload    any other key: cancel",
            _ => "y: yes    any other key: no",
        }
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
            Question::DropEvents { saving, what } => (
                "save without events?",
                format!(
                    "The edited obstacles no longer fit the map's {what}. Save {} without them?",
                    evopath_engine::text::escape_display(&saving.path.display().to_string())
                ),
            ),
            Question::Changed(saving) => (
                "changed on disk",
                format!(
                    "{} changed on disk since you opened it: overwrite it with your edits, reload it (your edits are dropped) or cancel?",
                    evopath_engine::text::escape_display(&saving.path.display().to_string())
                ),
            ),
            Question::Foreign { saving, owner } => (
                "another user's file",
                format!(
                    "{} belongs to another user (uid {owner}). Replace it? (its owner and permissions are kept)",
                    evopath_engine::text::escape_display(&saving.path.display().to_string())
                ),
            ),
            Question::Recover { path, .. } => (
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
            lines: vec![line, String::new(), self.keys().into()],
            theme,
        };
        f.render_widget(&dialog, centred(body, width, text_rows + 5));
    }
}
