//! The help page: every key and mouse action, from the key table, and what
//! the open map is about.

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
}

impl HelpPage {
    pub fn scroll(&self) -> u16 {
        self.scroll
    }

    /// Up and down scroll; any other key closes the page.
    pub fn event(&mut self, action: Action) -> PopupState {
        match action {
            Action::Up => self.scroll = self.scroll.saturating_sub(1),
            Action::Down => self.scroll = self.scroll.saturating_add(1).min(200),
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
