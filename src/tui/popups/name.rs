//! The file-name prompt of `w` on a built-in map: a name to save to,
//! proposed in the maps folder.

use std::path::{Path, PathBuf};

use ratatui::Frame;
use ratatui::layout::Rect;

use super::super::action::Action;
use super::super::component::{Queue, Request, Saving};
use super::super::theme::Theme;
use super::super::ui::{centred, dialog::Dialog};
use super::PopupState;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NamePrompt {
    text: String,
}

impl NamePrompt {
    pub fn new(proposed: String) -> Self {
        NamePrompt { text: proposed }
    }

    pub fn text(&self) -> &str {
        &self.text
    }

    /// Typing edits the name; Enter saves to it (`.toml` added), unless it
    /// is empty or a folder; Esc cancels.
    pub fn event(&mut self, action: Action, q: &mut Queue) -> PopupState {
        match action {
            Action::Type(c) => self.text.push(c),
            Action::Backspace => {
                self.text.pop();
            }
            Action::Select => {
                let name = self.text.trim();
                if name.is_empty() {
                    q.push(Request::Say("type a file name to save to".into()));
                    return PopupState::Open;
                }
                if name.ends_with('/') || Path::new(name).is_dir() {
                    q.push(Request::Say(format!(
                        "{name} is a folder: type a file name"
                    )));
                    return PopupState::Open;
                }
                let mut path = PathBuf::from(name);
                if path.extension().is_none_or(|e| e != "toml") {
                    path.as_mut_os_string().push(".toml");
                }
                q.push(Request::Save(Saving::to(path, false)));
                return PopupState::Closed;
            }
            Action::Close => {
                q.push(Request::Say("not saved".into()));
                return PopupState::Closed;
            }
            _ => {}
        }
        PopupState::Open
    }

    pub fn draw(&self, f: &mut Frame, body: Rect, theme: Theme) {
        let dialog = Dialog {
            title: "save as",
            lines: vec![
                format!("{}_", self.text),
                String::new(),
                "Enter saves (atomically), Esc cancels".into(),
            ],
            theme,
        };
        f.render_widget(&dialog, centred(body, 60, 6));
    }
}
