//! The key bar: the main keys from the key table, or the keys of the open
//! popup.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use super::super::theme::Theme;

pub struct KeyBar<'a> {
    /// (keys, short name), most useful first: a narrow bar keeps the front.
    pub entries: Vec<(&'a str, &'a str)>,
    pub theme: Theme,
}

impl Widget for &KeyBar<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = &self.theme;
        let mut spans = Vec::new();
        let mut used = 0usize;
        for (k, name) in &self.entries {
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
