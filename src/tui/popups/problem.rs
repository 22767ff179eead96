//! Which problem of a Moving AI map's scenarios to open: asked when a
//! `.map` file with a `.scen` file beside it is chosen in the picker (the
//! first is proposed; the load lane says if there is no such problem).

use ratatui::Frame;
use ratatui::layout::Rect;

use super::super::action::Action;
use super::super::component::{Queue, Request};
use super::super::document::{Document, Opening};
use super::super::theme::Theme;
use super::super::ui::{centred, dialog::Dialog};
use super::PopupState;
use super::map_picker::pick;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProblemPrompt {
    opening: Opening,
    text: String,
}

impl ProblemPrompt {
    pub fn new(opening: Opening) -> Self {
        let text = opening.problem.unwrap_or(1).to_string();
        ProblemPrompt { opening, text }
    }

    pub fn text(&self) -> &str {
        &self.text
    }

    /// Digits edit the number; Enter opens the map with that problem
    /// (asking first when there are unsaved edits); Esc cancels.
    pub fn event(&mut self, action: Action, doc: &Document, q: &mut Queue) -> PopupState {
        match action {
            Action::Type(c) if c.is_ascii_digit() && self.text.len() < 9 => self.text.push(c),
            Action::Type(_) => q.push(Request::Say("a problem is a number: 1 is the first".into())),
            Action::Backspace => {
                self.text.pop();
            }
            Action::Select => match self.text.parse::<usize>() {
                Ok(n) if n >= 1 => {
                    let opening = Opening {
                        problem: Some(n),
                        ..self.opening.clone()
                    };
                    return pick(opening, doc, q);
                }
                _ => q.push(Request::Say("type a problem number from 1".into())),
            },
            Action::Close => {
                q.push(Request::Say("not opened".into()));
                return PopupState::Closed;
            }
            _ => {}
        }
        PopupState::Open
    }

    pub fn draw(&self, f: &mut Frame, body: Rect, theme: Theme) {
        let name = match &self.opening.source {
            evopath_engine::map::Source::File(p) => p.display().to_string(),
            evopath_engine::map::Source::Builtin(n) => n.clone(),
        };
        let dialog = Dialog {
            title: "problem",
            lines: vec![
                format!("{name}: its scenarios set start and target."),
                format!("problem: {}_", self.text),
                String::new(),
                "Enter opens (1 is the first problem), Esc cancels".into(),
            ],
            theme,
        };
        f.render_widget(&dialog, centred(body, 72, 7));
    }
}
