//! What the screen says when the terminal is below the minimum size.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Widget, Wrap};

use super::super::theme::Theme;

pub struct TooSmall {
    pub need: (u16, u16),
    /// The overlay view's smaller need, when it would fit this terminal.
    pub overlay: Option<(u16, u16)>,
    pub theme: Theme,
}

impl Widget for &TooSmall {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let (w, h) = self.need;
        let text = vec![
            Line::from(format!(
                "terminal too small: {} x {}",
                area.width, area.height
            )),
            Line::from(format!("this map needs at least {w} x {h}")),
            Line::from(match self.overlay {
                Some((w, h)) => format!(
                    "enlarge it, or press v for the overlay view (one grid), which needs only {w} x {h}"
                ),
                None => "enlarge it".to_string(),
            }),
            Line::from("? help, q quit; other keys do nothing until the map fits"),
        ];
        Paragraph::new(text)
            .style(self.theme.warning())
            .wrap(Wrap { trim: true })
            .render(area, buf);
    }
}
