//! The popups over the main screen, one component each: the help page,
//! the parameters panel, the map picker, the file-name prompt, the
//! problem of a benchmark map and the yes/no questions. At most one is open; while it is, it takes every key
//! (its own key table), and the key bar shows its keys. From the main
//! screen, `?`, `p` and `o` open the first three.

use ratatui::Frame;
use ratatui::layout::Rect;

use super::action::{Action, Focus};
use super::app::Options;
use super::component::{EventState, Part, Queue};
use super::document::{Document, Opening};
use super::keys::{self, Binding};
use super::theme::Theme;

mod help;
mod map_picker;
mod name;
mod params;
mod problem;
mod question;

pub use help::HelpPage;
pub use map_picker::MapPicker;
pub use name::NamePrompt;
pub use params::ParamsPanel;
pub use problem::ProblemPrompt;
pub use question::Question;

/// What a popup is after an event: still open, or done with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PopupState {
    Open,
    Closed,
}

/// The popup that is open.
#[derive(Clone, Debug, PartialEq)]
pub enum Popup {
    Help(HelpPage),
    Params(ParamsPanel),
    Picker(MapPicker),
    Name(NamePrompt),
    Problem(ProblemPrompt),
    Question(Question),
}

#[derive(Default)]
pub struct Popups {
    open: Option<Popup>,
    /// The parameters panel's row, kept while the panel is closed.
    params_row: usize,
}

impl Popups {
    /// The popup that is open, if any.
    pub fn open(&self) -> Option<&Popup> {
        self.open.as_ref()
    }

    /// What receives the keys: the open popup, else the main screen.
    pub fn focus(&self) -> Focus {
        match &self.open {
            None => Focus::Main,
            Some(Popup::Help(_)) => Focus::Help,
            Some(Popup::Params(p)) if p.entry().is_some() => Focus::Text,
            Some(Popup::Params(_)) => Focus::Params,
            Some(Popup::Picker(_)) => Focus::Picker,
            Some(Popup::Question(_)) => Focus::Question,
            Some(Popup::Name(_) | Popup::Problem(_)) => Focus::Text,
        }
    }

    /// The keys of the open popup, from the key table (none when no popup
    /// is open).
    pub fn commands(&self) -> &'static [Binding] {
        match self.focus() {
            Focus::Main => &[],
            focus => keys::table(focus),
        }
    }

    /// The main-screen keys that open a popup, from the key table.
    pub fn openers() -> impl Iterator<Item = &'static Binding> {
        keys::commands_of(Part::Popups)
    }

    pub fn ask(&mut self, question: Question) {
        self.open = Some(Popup::Question(question));
    }

    pub fn ask_name(&mut self, proposed: String) {
        self.open = Some(Popup::Name(NamePrompt::new(proposed)));
    }

    pub fn ask_problem(&mut self, opening: Opening) {
        self.open = Some(Popup::Problem(ProblemPrompt::new(opening)));
    }

    /// With a popup open: its keys (every key goes to it). Else `?`, `p`
    /// and `o`, which open the help page, the parameters panel at its last
    /// row and the map picker on the open map.
    pub fn event(
        &mut self,
        action: Action,
        doc: &mut Document,
        options: &Options,
        q: &mut Queue,
    ) -> EventState {
        let Some(open) = &mut self.open else {
            self.open = Some(match action {
                Action::Help => Popup::Help(HelpPage::default()),
                Action::Params => Popup::Params(ParamsPanel::at(self.params_row)),
                Action::Open => Popup::Picker(MapPicker::new(options, doc)),
                _ => return EventState::NotConsumed,
            });
            return EventState::Consumed;
        };
        let state = match open {
            Popup::Help(p) => p.event(action),
            Popup::Params(p) => {
                let state = p.event(action, doc, q);
                self.params_row = p.selected();
                state
            }
            Popup::Picker(p) => p.event(action, doc, q),
            Popup::Name(p) => p.event(action, q),
            Popup::Problem(p) => p.event(action, doc, q),
            Popup::Question(p) => p.event(action, q),
        };
        if state == PopupState::Closed {
            self.open = None;
        }
        EventState::Consumed
    }

    /// The open picker's list rows and the first entry shown, for the
    /// mouse (`body` as in [`Popups::draw`]).
    pub fn picker_list(&self, body: Rect) -> Option<(Rect, usize)> {
        match &self.open {
            Some(Popup::Picker(p)) => Some(p.list(body)),
            _ => None,
        }
    }

    /// Draw the open popup over `body` (the parameters panel over `panel`,
    /// which leaves the results in view where it can).
    pub fn draw(&self, f: &mut Frame, (body, panel): (Rect, Rect), theme: Theme, doc: &Document) {
        match &self.open {
            None => {}
            Some(Popup::Help(p)) => p.draw(f, body, theme, doc.map()),
            Some(Popup::Params(p)) => p.draw(f, panel, theme, doc.map()),
            Some(Popup::Picker(p)) => p.draw(f, body, theme, doc),
            Some(Popup::Name(p)) => p.draw(f, body, theme),
            Some(Popup::Problem(p)) => p.draw(f, body, theme),
            Some(Popup::Question(p)) => p.draw(f, body, theme),
        }
    }

    /// Whether the open popup shows on a screen too small for the map
    /// (the help page and questions do: quit?).
    pub fn shows_when_too_small(&self) -> bool {
        matches!(self.open, Some(Popup::Help(_) | Popup::Question(_)))
    }
}
