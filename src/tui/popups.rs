//! The popups over the main screen, one component each: the help page,
//! the parameters panel, the map picker, the new-map form, the message
//! log, the file-name prompt, the problem of a benchmark map and the
//! yes/no questions. At most one is open; while it is, it takes every key
//! (its own key table), and the key bar shows its keys. From the main
//! screen, `?`, `p`, `o`, `N` and `M` open the first five.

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
mod messages;
mod name;
mod new_map;
mod params;
mod problem;
mod question;

pub use help::HelpPage;
pub use map_picker::MapPicker;
pub use messages::MessageLog;
pub use name::NamePrompt;
pub use new_map::{NewMapForm, largest_for};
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
    NewMap(NewMapForm),
    Messages(MessageLog),
    Name(NamePrompt),
    Problem(ProblemPrompt),
    Question(Question),
}

#[derive(Default)]
pub struct Popups {
    open: Option<Popup>,
    /// The parameters panel's row, kept while the panel is closed.
    params_row: usize,
    /// The terminal's size, for the new-map form's largest map.
    screen: (u16, u16),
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
            Some(Popup::Help(p)) if p.typing() => Focus::Text,
            Some(Popup::Help(_)) => Focus::Help,
            Some(Popup::NewMap(_)) => Focus::NewMap,
            Some(Popup::Messages(_)) => Focus::Messages,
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

    /// The terminal's size (the new-map form offers what it shows).
    pub fn set_screen(&mut self, width: u16, height: u16) {
        self.screen = (width, height);
    }

    /// Open the message log on these messages, the newest last.
    pub fn show_log(&mut self, messages: Vec<String>) {
        self.open = Some(Popup::Messages(MessageLog::new(messages)));
    }

    /// With a popup open: its keys (every key goes to it). Else `?`, `p`,
    /// `o` and `N`, which open the help page, the parameters panel at its
    /// last row, the map picker on the open map and the new-map form (`M`,
    /// the message log, is opened by the app, which keeps the messages).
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
                Action::NewMap => {
                    let max = largest_for(self.screen.0, self.screen.1);
                    Popup::NewMap(NewMapForm::new(doc.map(), max))
                }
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
            Popup::NewMap(p) => p.event(action, doc.dirty(), q),
            Popup::Messages(p) => p.event(action),
            Popup::Name(p) => p.event(action, q),
            Popup::Problem(p) => p.event(action, doc, q),
            Popup::Question(p) => p.event(action, q),
        };
        if state == PopupState::Closed {
            self.open = None;
        }
        EventState::Consumed
    }

    /// The open list's rows and the first entry shown in them, for the
    /// mouse: the picker's maps, the parameters panel's rows (`body` and
    /// `panel` as in [`Popups::draw`]).
    pub fn picker_list(&self, (body, panel): (Rect, Rect)) -> Option<(Rect, usize)> {
        match &self.open {
            Some(Popup::Picker(p)) => Some(p.list(body)),
            Some(Popup::Params(p)) => Some(p.rows(panel)),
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
            Some(Popup::NewMap(p)) => p.draw(f, body, theme),
            Some(Popup::Messages(p)) => p.draw(f, body, theme),
            Some(Popup::Name(p)) => p.draw(f, body, theme),
            Some(Popup::Problem(p)) => p.draw(f, body, theme),
            Some(Popup::Question(p)) => p.draw(f, body, theme),
        }
    }

    /// Whether the open popup shows on a screen too small for the map
    /// (the help page and questions do: quit?).
    pub fn shows_when_too_small(&self) -> bool {
        matches!(
            self.open,
            Some(Popup::Help(_) | Popup::Question(_) | Popup::Messages(_))
        )
    }
}
