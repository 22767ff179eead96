//! The map picker: what it lists, the typed path or filter, the entries
//! that match it with the open map marked, and where the list is.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget};

use evopath_engine::map::Source;

use super::super::picker::{label, matching};
use super::super::popups::MapPicker;
use super::super::theme::Theme;
use super::params::first_shown;

pub struct PickerView<'a> {
    pub picker: &'a MapPicker,
    /// Which entry is the open map.
    pub open: Option<usize>,
    pub theme: Theme,
}

/// The rows of the list inside the picker's box, and the first entry shown.
pub fn list(area: Rect, entries: &[Source], text: &str, selected: usize) -> (Rect, usize) {
    let rows = Rect::new(
        area.x + 1,
        area.y + 3,
        area.width.saturating_sub(2),
        area.height.saturating_sub(4),
    );
    let total = matching(entries, text).len();
    (rows, first_shown(selected, usize::from(rows.height), total))
}

/// The picker's box in `body` for this many entries.
pub fn area(body: Rect, entries: usize) -> Rect {
    let h = u16::try_from(entries).unwrap_or(u16::MAX).saturating_add(4);
    super::centred(body, 72, h.max(8))
}

impl Widget for &PickerView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        Clear.render(area, buf);
        let t = &self.theme;
        let (entries, text) = (self.picker.entries(), self.picker.text());
        let selected = self.picker.selected();
        let view = matching(entries, text);
        let (rows, first) = list(area, entries, text, selected);
        let mut lines = vec![
            Line::from(vec![
                Span::styled(" path or filter: ", t.key_text()),
                Span::styled(format!("{text}_"), t.dialog()),
            ]),
            Line::styled(
                " built-in maps, map files in ., maps/ and its folders, recent files",
                t.key_text(),
            ),
        ];
        if view.is_empty() {
            lines.push(Line::styled(
                " nothing matches: Enter opens the typed path, Tab completes it",
                t.key_text(),
            ));
        }
        for (row, i) in view
            .iter()
            .enumerate()
            .skip(first)
            .take(usize::from(rows.height))
        {
            let style = if row == selected {
                t.selected()
            } else {
                t.dialog()
            };
            let mark = if Some(*i) == self.open { "● " } else { "  " };
            let open = if Some(*i) == self.open {
                "  (open)"
            } else {
                ""
            };
            lines.push(Line::styled(
                format!("{mark}{}{open} ", label(&entries[*i])),
                style,
            ));
        }
        let place = match view.len() {
            0 => " no match ".to_string(),
            n => format!(" {} of {n} ", selected.min(n - 1) + 1),
        };
        Paragraph::new(lines)
            .block(
                Block::bordered()
                    .border_style(t.border())
                    .title(" open a map (Enter opens, Tab completes, Esc closes) ")
                    .title_bottom(Line::styled(place, t.key_text()).right_aligned()),
            )
            .render(area, buf);
    }
}
