//! The help page: every key and mouse action, from the key table, and what
//! the open map is about; `/` filters its lines by a typed word.

use std::cell::Cell;

use ratatui::Frame;
use ratatui::layout::Rect;

use evopath_engine::map::Map;

use super::super::action::Action;
use super::super::theme::Theme;
use super::super::ui::{self, help::HelpView, layout};
use super::PopupState;

#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct HelpPage {
    scroll: u16,
    /// Only the lines holding this word are shown (none when empty).
    filter: String,
    /// The filter is being typed.
    typing: bool,
    /// The largest scroll of the last frame drawn (its wrapped rows less
    /// the rows shown), so that ↓ stops at the last line.
    most: Cell<u16>,
}

impl HelpPage {
    pub fn scroll(&self) -> u16 {
        self.scroll
    }

    pub fn filter(&self) -> &str {
        &self.filter
    }

    /// The filter is being typed (the keys type it).
    pub fn typing(&self) -> bool {
        self.typing
    }

    /// The page drawn could scroll this far (set by the view).
    pub fn set_most(&self, most: u16) {
        self.most.set(most);
    }

    /// Up and down scroll, `/` types a filter; any other key closes the
    /// page. While the filter is typed: Enter keeps it, Esc drops it.
    pub fn event(&mut self, action: Action) -> PopupState {
        if self.typing {
            match action {
                Action::Type(c) => self.filter.push(c),
                Action::Backspace => {
                    self.filter.pop();
                }
                Action::Select => self.typing = false,
                Action::Close => {
                    self.typing = false;
                    self.filter.clear();
                }
                _ => {}
            }
            self.scroll = 0;
            return PopupState::Open;
        }
        match action {
            Action::Up => self.scroll = self.scroll.min(self.most.get()).saturating_sub(1),
            Action::Down => self.scroll = self.scroll.saturating_add(1).min(self.most.get()),
            Action::Filter => {
                self.typing = true;
                self.filter.clear();
                self.scroll = 0;
            }
            _ => return PopupState::Closed,
        }
        PopupState::Open
    }

    pub fn draw(&self, f: &mut Frame, body: Rect, theme: Theme, map: &Map) {
        let view = HelpView {
            page: self,
            theme,
            min_size: layout::min_size(map),
            map,
        };
        f.render_widget(&view, ui::help_area(body));
    }
}
