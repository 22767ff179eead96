//! The help page: every key and mouse action, from the key table.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget, Wrap};

use evopath_engine::map::{DriveSettings, Map};

use super::super::keys::{KEYS, MOUSE, PANELS};
use super::super::popups::HelpPage;
use super::super::theme::Theme;
use super::legend;

pub struct HelpView<'a> {
    pub page: &'a HelpPage,
    pub theme: Theme,
    /// The minimum terminal size for the current map.
    pub min_size: (u16, u16),
    /// The open map, described at the top.
    pub map: &'a Map,
}

/// What the screen shows, for newcomers (one paragraph, wrapped to the
/// page).
const LOOKING_AT: &str = "Three panes plan the same map with pattern search (PS), a genetic \
    algorithm (GA) and particle swarm optimisation (PSO), after Fetanat et al. Each draws its \
    best path from S to T through its waypoints (o x +); a dashed red path is infeasible: it \
    crosses obstacles. Cells are numbered as in the paper, 1 at the bottom left (n shows the \
    numbers); the status line names the cell under the mouse or the cursor. The results table \
    compares the three with the exact optimum (in continuous mode, with the cell optimum refined \
    off the centres); the chart shows each solver's best feasible \
    objective so far against evaluations. g drives: each pane's robot (@) follows its solver's \
    plan a tick at a time while obstacles move (events, movers, your edits), and replans from \
    where it is when its plan is blocked; the dots are the path travelled, the dim line the plan \
    before the current one.";

/// Whether a map describes a drive of its own: a `[drive]` table, movers,
/// or events at ticks.
pub fn has_drive(map: &Map) -> bool {
    !map.movers.is_empty()
        || map.drive != DriveSettings::default()
        || map.events.iter().any(|e| e.tick.is_some())
}

/// The open map in words, and its drive when it has one.
pub fn map_lines(map: &Map) -> Vec<String> {
    let mut out = Vec::new();
    if !map.description.trim().is_empty() {
        out.push(evopath_engine::text::escape_display(map.description.trim()));
    }
    if has_drive(map) {
        out.extend(evopath_engine::drive::describe(map));
    }
    out
}

/// The help page's lines.
pub fn lines(theme: &Theme, min_size: (u16, u16), map: &Map) -> Vec<Line<'static>> {
    let row = |k: &str, h: &str| {
        Line::from(vec![
            Span::styled(format!("  {k:<16}"), theme.key()),
            Span::raw(h.to_string()),
        ])
    };
    let mut out = vec![Line::styled("What you are looking at", theme.header())];
    out.push(Line::raw(LOOKING_AT));
    let mut legend = vec![Span::raw(" ")];
    for item in legend::items(theme, true, true, Some(true), (0, true)) {
        legend.push(Span::raw(" "));
        legend.extend(item.into_iter().map(|(t, s)| Span::styled(t, s)));
        legend.push(Span::raw(" "));
    }
    out.push(Line::from(legend));
    out.push(Line::raw(""));
    out.push(Line::styled(
        format!(
            "This map: {}",
            evopath_engine::text::escape_display(&map.name)
        ),
        theme.header(),
    ));
    let about = map_lines(map);
    if about.is_empty() {
        out.push(Line::raw("(no description)"));
    }
    out.extend(about.into_iter().map(Line::raw));
    out.push(Line::raw(""));
    out.push(Line::styled("Keys", theme.header()));
    out.extend(KEYS.iter().map(|b| row(b.keys, b.help)));
    for p in PANELS {
        out.push(Line::raw(""));
        out.push(Line::styled(p.name, theme.header()));
        out.extend(p.keys.iter().map(|b| row(b.keys, b.help)));
    }
    out.push(Line::raw(""));
    out.push(Line::styled("Mouse", theme.header()));
    out.extend(MOUSE.iter().map(|(k, h)| {
        Line::from(vec![
            Span::styled(format!("  {k:<22}"), theme.key()),
            Span::raw(h.to_string()),
        ])
    }));
    out.push(Line::raw(""));
    out.push(Line::raw(format!(
        "Minimum terminal: {} x {} for this map. Every edit reruns PS, GA and PSO.",
        min_size.0, min_size.1
    )));
    out
}

/// The text of a line, for the filter.
fn text_of(line: &Line) -> String {
    line.spans.iter().map(|s| s.content.as_ref()).collect()
}

impl Widget for &HelpView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        Clear.render(area, buf);
        let page = self.page;
        let mut lines = lines(&self.theme, self.min_size, self.map);
        let word = page.filter().to_lowercase();
        if !word.is_empty() {
            // A heading that holds the word keeps its whole part.
            let header = self.theme.header();
            let mut in_match = false;
            lines.retain(|l| {
                let hit = text_of(l).to_lowercase().contains(&word);
                if l.style == header {
                    in_match = hit;
                }
                hit || in_match && !text_of(l).is_empty()
            });
            if lines.is_empty() {
                lines.push(Line::raw(format!("no line holds \"{}\"", page.filter())));
            }
        }
        let paragraph = Paragraph::new(lines).wrap(Wrap { trim: false });
        // Wrapped rows, as drawn: the last line can be scrolled to.
        let visible = area.height.saturating_sub(2);
        let total = paragraph.line_count(area.width.saturating_sub(2));
        let total = u16::try_from(total).unwrap_or(u16::MAX);
        let most = total.saturating_sub(visible);
        page.set_most(most);
        let scroll = page.scroll().min(most);
        let title = match (page.typing(), page.filter()) {
            (true, f) => format!(" help: lines with: {f}_ (Enter keeps them, Esc shows all) "),
            (false, "") => " help (↑↓ scroll, / filter, any other key closes) ".to_string(),
            (false, f) => {
                format!(" help: lines with \"{f}\" (/ another word, any other key closes) ")
            }
        };
        let last = (scroll + visible).min(total);
        let place = format!(
            " {}{}-{last} of {total}{} ",
            if scroll > 0 { "▲ " } else { "" },
            (scroll + 1).min(total),
            if last < total { " ▼" } else { "" }
        );
        paragraph
            .scroll((scroll, 0))
            .block(
                Block::bordered()
                    .border_style(self.theme.border())
                    .title(title)
                    .title_bottom(Line::styled(place, self.theme.key_text()).right_aligned()),
            )
            .render(area, buf);
    }
}
