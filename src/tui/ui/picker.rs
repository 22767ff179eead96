//! The map picker: built-in maps and `maps/*.toml`.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, Paragraph, Widget};

use crate::map::Source;

use super::super::theme::Theme;

pub struct Picker<'a> {
    pub entries: &'a [Source],
    pub selected: usize,
    pub theme: Theme,
}

/// How a map source reads in the picker and the title.
pub fn label(s: &Source) -> String {
    match s {
        Source::Builtin(name) => format!("{name} (built-in)"),
        Source::File(p) => p.display().to_string(),
    }
}

impl Widget for &Picker<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        Clear.render(area, buf);
        let t = &self.theme;
        let lines: Vec<Line> = self
            .entries
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let style = if i == self.selected {
                    t.selected()
                } else {
                    t.dialog()
                };
                Line::styled(format!(" {} ", label(s)), style)
            })
            .collect();
        let visible = usize::from(area.height.saturating_sub(2));
        let scroll = self.selected.saturating_sub(visible.saturating_sub(1));
        Paragraph::new(lines)
            .scroll((u16::try_from(scroll).unwrap_or(0), 0))
            .block(
                Block::bordered()
                    .border_style(t.border())
                    .title(" open a map (Enter opens, Esc closes) "),
            )
            .render(area, buf);
    }
}
