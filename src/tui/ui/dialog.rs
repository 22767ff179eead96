//! Small boxes over the screen: a yes/no question, or a file name to type.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, Paragraph, Widget, Wrap};

use super::super::theme::Theme;

pub struct Dialog<'a> {
    pub title: &'a str,
    pub lines: Vec<String>,
    pub theme: Theme,
}

impl Widget for &Dialog<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        Clear.render(area, buf);
        let lines: Vec<Line> = self.lines.iter().map(|l| Line::raw(l.clone())).collect();
        Paragraph::new(lines)
            .style(self.theme.dialog())
            .wrap(Wrap { trim: false })
            .block(
                Block::bordered()
                    .border_style(self.theme.warning())
                    .title(format!(" {} ", self.title)),
            )
            .render(area, buf);
    }
}
