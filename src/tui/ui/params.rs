//! The parameters panel: the rows of the parameter table with their values.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget};

use crate::map::Map;

use super::super::params::PARAMS;
use super::super::theme::Theme;

pub struct ParamsPanel<'a> {
    pub map: &'a Map,
    pub selected: usize,
    /// The last message (a refused value), shown in the bottom border.
    pub status: Option<&'a str>,
    pub theme: Theme,
}

impl Widget for &ParamsPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        Clear.render(area, buf);
        let t = &self.theme;
        let width = PARAMS.iter().map(|p| p.key.len()).max().unwrap_or(16);
        let lines: Vec<Line> = PARAMS
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let style = if i == self.selected {
                    t.selected()
                } else {
                    t.dialog()
                };
                Line::from(vec![
                    Span::styled(format!(" {:<width$}", p.key), style),
                    Span::styled(format!("{:>10} ", (p.show)(self.map)), style),
                    Span::styled(format!(" {}", p.help), t.key_text()),
                ])
            })
            .collect();
        let visible = usize::from(area.height.saturating_sub(2));
        let scroll = self.selected.saturating_sub(visible.saturating_sub(1));
        let mut block = Block::bordered()
            .border_style(t.border())
            .title(" parameters (←→ change, any change reruns) ");
        if let Some(s) = self.status {
            block = block.title_bottom(Line::styled(format!(" {s} "), t.warning()));
        }
        Paragraph::new(lines)
            .scroll((u16::try_from(scroll).unwrap_or(0), 0))
            .block(block)
            .render(area, buf);
    }
}
