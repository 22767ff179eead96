//! What the screen says when the terminal is below the minimum size.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::widgets::{Paragraph, Widget, Wrap};

use super::super::theme::Theme;

pub struct TooSmall {
    pub need: (u16, u16),
    pub theme: Theme,
}

impl Widget for &TooSmall {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let (w, h) = self.need;
        let text = format!(
            "enlarge the terminal to at least {w} x {h} (now {} x {}); q quits",
            area.width, area.height
        );
        Paragraph::new(text)
            .style(self.theme.warning())
            .wrap(Wrap { trim: true })
            .render(area, buf);
    }
}
