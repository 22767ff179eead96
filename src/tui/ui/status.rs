//! The status line: which cell the mouse (or else the cursor) is on, with
//! its number, (col, row) and what is there; on a map larger than the
//! panes the zoom and the window ("1 char = 8 x 16 cells · cols 0-255,
//! rows 0-255"); then the latest message. A message that does not fit
//! goes on over the key bar's row while it is up (the zoom gives way
//! first); longer still, it ends in an ellipsis that points to the log
//! (`M`), never silently.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use evopath_engine::map::Cell;
use evopath_engine::solver::Algorithm;

use super::Scene;
use super::layout::Grid;

pub struct StatusLine<'a> {
    pub scene: Scene<'a>,
    /// The latest message, if any.
    pub message: Option<&'a str>,
    /// The first grid, on a map larger than the panes: its zoom and
    /// window are read out.
    pub view: Option<Grid>,
}

/// The zoom and the window of `g` in words.
pub fn zoom_words(g: &Grid) -> String {
    let (last_col, last_row) = g.window.last(g.width, g.height);
    let whole = if g.whole() { " (the whole map)" } else { "" };
    format!(
        "{}{whole} · cols {}-{last_col}, rows {}-{last_row}",
        g.scale.words(),
        g.window.col,
        g.window.row
    )
}

/// What is in `cell`: free, obstacle, S, T, and whose waypoints.
/// During a drive: the obstacles of PS's world at its tick, and each
/// solver's waypoints not yet passed.
pub fn contents(scene: &Scene, cell: Cell) -> String {
    let map = scene.map;
    let drive = |a: Algorithm| scene.robots.and_then(|d| d.drive(a));
    let world = drive(Algorithm::Ps).map_or(map, |d| d.world());
    let mut what = vec![
        if cell == map.start {
            "start S"
        } else if cell == map.target {
            "target T"
        } else if world.is_obstacle(cell) {
            "obstacle"
        } else {
            "free"
        }
        .to_string(),
    ];
    let owners: Vec<String> = Algorithm::ALL
        .iter()
        .zip(scene.planning.answers())
        .filter(|(a, s)| {
            let pts = match (scene.robots, drive(**a)) {
                (Some(_), Some(d)) if !d.replannings().is_empty() => d.rest(),
                (Some(_), _) => return false,
                (None, _) => match &s.run {
                    Some(r) => r.breakdown.points.clone(),
                    None => return false,
                },
            };
            let inner = pts.len().saturating_sub(1);
            pts.iter()
                .take(inner)
                .skip(1)
                .any(|p| map.cell_of_point(p) == cell)
        })
        .map(|(a, _)| a.name().to_uppercase())
        .collect();
    if !owners.is_empty() {
        what.push(format!("waypoint of {}", owners.join(", ")));
    }
    what.join(", ")
}

/// `text` cut to `width` characters, with an ellipsis when cut.
pub fn fit(text: &str, width: usize, ellipsis: &str) -> String {
    if text.chars().count() <= width {
        return text.to_string();
    }
    let keep = width.saturating_sub(ellipsis.chars().count());
    let mut out: String = text.chars().take(keep).collect();
    out.push_str(ellipsis);
    out.chars().take(width).collect()
}

impl StatusLine<'_> {
    /// The readout of the cell under the mouse, or else the cursor: long
    /// and short.
    fn place(&self) -> (String, String) {
        let scene = &self.scene;
        let (who, cell) = match scene.editor.hover() {
            Some(c) => ("mouse", c),
            None => ("cursor", scene.editor.cursor()),
        };
        let what = contents(scene, cell);
        let n = scene.map.number(cell);
        let long = format!(
            " {who}: cell {n} (col {}, row {}) {what}",
            cell.col, cell.row
        );
        let short = format!(" {n} ({},{}) {what}", cell.col, cell.row);
        (long, short)
    }

    /// The rows the line wants at `width`: two when the message does not
    /// fit on one beside the short readout.
    pub fn rows(&self, width: u16) -> u16 {
        let Some(msg) = self.message else { return 1 };
        let (_, short) = self.place();
        let need = short.chars().count() + 3 + msg.chars().count();
        if need <= usize::from(width) { 1 } else { 2 }
    }
}

impl Widget for &StatusLine<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = &self.scene.theme;
        let width = usize::from(area.width);
        let (long, short) = self.place();
        let zoom = self.view.as_ref().map(zoom_words);
        let with_zoom = |p: &str| zoom.as_ref().map(|z| format!("{p} │ {z}"));
        let Some(msg) = self.message else {
            // The zoom goes with the long or the short cell readout, else
            // the long one alone, cut.
            let place = [with_zoom(&long), with_zoom(&short)]
                .into_iter()
                .flatten()
                .find(|p| p.chars().count() <= width)
                .unwrap_or(long);
            let line = Span::styled(fit(&place, width, theme.ellipsis()), theme.key_text());
            Line::from(line).render(area, buf);
            return;
        };
        let mut spans = Vec::new();
        let need = msg.chars().count() + 3;
        let two = area.height >= 2 && short.chars().count() + need > width;
        let place = if two {
            Some(short)
        } else {
            [
                with_zoom(&long),
                Some(long.clone()),
                with_zoom(&short),
                Some(short.clone()),
            ]
            .into_iter()
            .flatten()
            .find(|p| p.chars().count() + need <= width)
        };
        let used = match place {
            Some(p) => {
                let used = p.chars().count() + 3;
                spans.push(Span::styled(p, theme.key_text()));
                spans.push(Span::styled(" │ ", theme.border()));
                used
            }
            None => {
                spans.push(Span::raw(" "));
                1
            }
        };
        let room = width.saturating_sub(used);
        if !two {
            spans.push(Span::styled(
                fit(msg, room, theme.ellipsis()),
                theme.status(),
            ));
            Line::from(spans).render(area, buf);
            return;
        }
        // Two rows: the message broken between words, the second row
        // under the first's start; what is still left ends in "… (M)".
        let (first, rest) = split_at_word(msg, room);
        spans.push(Span::styled(first, theme.status()));
        Line::from(spans).render(area, buf);
        let indent = used.min(width / 2);
        let tail = format!("{} (M: messages)", theme.ellipsis());
        let second = if rest.chars().count() <= width - indent {
            rest
        } else {
            let keep = (width - indent).saturating_sub(tail.chars().count());
            format!("{}{tail}", rest.chars().take(keep).collect::<String>())
        };
        let row = Rect::new(area.x, area.y + 1, area.width, 1);
        Line::from(vec![
            Span::raw(" ".repeat(indent)),
            Span::styled(second, theme.status()),
        ])
        .render(row, buf);
    }
}

/// `text` split so that the first part fits `width`, at a space where
/// there is one.
fn split_at_word(text: &str, width: usize) -> (String, String) {
    if text.chars().count() <= width {
        return (text.to_string(), String::new());
    }
    let head: String = text.chars().take(width).collect();
    let cut = match head.rfind(' ') {
        Some(i) if i > 0 => i,
        _ => head.len(),
    };
    let first = text[..cut].trim_end().to_string();
    let rest = text[cut..].trim_start().to_string();
    (first, rest)
}

#[cfg(test)]
mod tests {
    use super::{fit, split_at_word};

    #[test]
    fn a_message_breaks_between_words() {
        let (a, b) = split_at_word("one two three", 8);
        assert_eq!((a.as_str(), b.as_str()), ("one two", "three"));
        let (a, b) = split_at_word("abcdefghij", 4);
        assert_eq!((a.as_str(), b.as_str()), ("abcd", "efghij"));
    }

    #[test]
    fn a_cut_message_ends_in_an_ellipsis() {
        assert_eq!(fit("abcdef", 6, "…"), "abcdef");
        assert_eq!(fit("abcdefg", 6, "…"), "abcde…");
        assert_eq!(fit("abcdefg", 6, "..."), "abc...");
    }
}
