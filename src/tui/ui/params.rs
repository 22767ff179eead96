//! The parameters panel: the rows of the parameter table with their values,
//! where the list is, and the value being typed.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget};

use evopath_engine::map::Map;

use super::super::params::params;
use super::super::popups::ParamsPanel;
use super::super::theme::Theme;

pub struct ParamsView<'a> {
    pub panel: &'a ParamsPanel,
    pub map: &'a Map,
    pub theme: Theme,
}

/// The first row shown so that `selected` is in view with one row of
/// context below it where there is one.
pub fn first_shown(selected: usize, visible: usize, total: usize) -> usize {
    let last = total.saturating_sub(visible);
    (selected + 2).saturating_sub(visible).min(last)
}

impl Widget for &ParamsView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        Clear.render(area, buf);
        let t = &self.theme;
        let (selected, entry) = (self.panel.selected(), self.panel.entry());
        let width = params().iter().map(|p| p.key.len()).max().unwrap_or(16);
        // What is left of a row for its description: cut with an ellipsis.
        let room = usize::from(area.width.saturating_sub(2)).saturating_sub(width + 1 + 11 + 1);
        let lines: Vec<Line> = params()
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let chosen = i == selected;
                let style = if chosen { t.selected() } else { t.dialog() };
                let help = super::status::fit(p.help, room, t.ellipsis());
                let key = Span::styled(format!(" {:<width$}", p.key), style);
                let help = Span::styled(format!(" {help}"), t.key_text());
                match entry {
                    // The old value, selected: the first key replaces it.
                    Some(text) if chosen && self.panel.fresh() => {
                        let pad = 10usize.saturating_sub(text.chars().count() + 1);
                        Line::from(vec![
                            key,
                            Span::styled(" ".repeat(pad), style),
                            Span::styled(text.to_string(), t.old_value()),
                            Span::styled("_ ", style),
                            help,
                        ])
                    }
                    Some(text) if chosen => Line::from(vec![
                        key,
                        Span::styled(format!("{:>10} ", format!("[{text}_]")), style),
                        help,
                    ]),
                    _ => Line::from(vec![
                        key,
                        Span::styled(format!("{:>10} ", p.show(self.map)), style),
                        help,
                    ]),
                }
            })
            .collect();
        let total = lines.len();
        let visible = usize::from(area.height.saturating_sub(2));
        let first = first_shown(selected, visible, total);
        let above = if first > 0 { "▲ " } else { "" };
        let below = if first + visible < total { " ▼" } else { "" };
        let place = format!(" {above}{} of {total}{below} ", selected + 1);
        let title = if entry.is_some() {
            " parameters: type a value, Enter sets it, Esc cancels "
        } else {
            " parameters (←→ change, Enter types a value) "
        };
        let block = Block::bordered()
            .border_style(t.border())
            .title(title)
            .title_bottom(Line::styled(place, t.key_text()).right_aligned());
        Paragraph::new(lines)
            .scroll((u16::try_from(first).unwrap_or(0), 0))
            .block(block)
            .render(area, buf);
    }
}

#[cfg(test)]
mod tests {
    use super::first_shown;

    #[test]
    fn the_selected_row_stays_in_view() {
        for total in [5, 39] {
            for visible in [3, 10, 39] {
                for selected in 0..total {
                    let first = first_shown(selected, visible, total);
                    assert!(first <= selected && selected < first + visible);
                }
            }
        }
    }
}
