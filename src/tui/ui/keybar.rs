//! The key bar: the main keys from the key table, or the keys of the open
//! panel.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use super::super::action::Focus;
use super::super::app::App;
use super::super::keys;

pub struct KeyBar<'a> {
    pub app: &'a App,
}

impl Widget for &KeyBar<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = &self.app.theme;
        let entries: Vec<(&str, &str)> = match self.app.focus() {
            Focus::Main => keys::bar().collect(),
            focus => keys::bar_of(keys::table(focus)).collect(),
        };
        let mut spans = Vec::new();
        let mut used = 0usize;
        for (k, name) in entries {
            let w = k.chars().count() + name.chars().count() + 3;
            if used + w > usize::from(area.width) {
                break;
            }
            used += w;
            spans.push(Span::styled(format!(" {k}"), theme.key()));
            spans.push(Span::styled(format!(" {name} "), theme.key_text()));
        }
        Line::from(spans).render(area, buf);
    }
}
