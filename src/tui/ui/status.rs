//! The status line: which cell the mouse (or else the cursor) is on, with
//! its number, (col, row) and what is there; on a map larger than the
//! panes the zoom and the window ("1 char = 8 x 16 cells · cols 0-255,
//! rows 0-255"); then the latest message. A message that does not fit ends
//! in an ellipsis, never silently (the zoom gives way first).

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

impl Widget for &StatusLine<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let scene = &self.scene;
        let theme = &scene.theme;
        let width = usize::from(area.width);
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
        let zoom = self.view.as_ref().map(zoom_words);
        let with_zoom = |p: &str| zoom.as_ref().map(|z| format!("{p} │ {z}"));
        let mut spans = Vec::new();
        match self.message {
            None => {
                // The zoom goes with the long or the short cell readout,
                // else the long one alone, cut.
                let place = [with_zoom(&long), with_zoom(&short)]
                    .into_iter()
                    .flatten()
                    .find(|p| p.chars().count() <= width)
                    .unwrap_or(long);
                spans.push(Span::styled(
                    fit(&place, width, theme.ellipsis()),
                    theme.key_text(),
                ));
            }
            Some(msg) => {
                let need = msg.chars().count() + 3;
                let place = [
                    with_zoom(&long),
                    Some(long.clone()),
                    with_zoom(&short),
                    Some(short.clone()),
                ]
                .into_iter()
                .flatten()
                .find(|p| p.chars().count() + need <= width);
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
                spans.push(Span::styled(
                    fit(msg, width.saturating_sub(used), theme.ellipsis()),
                    theme.status(),
                ));
            }
        }
        Line::from(spans).render(area, buf);
    }
}

#[cfg(test)]
mod tests {
    use super::fit;

    #[test]
    fn a_cut_message_ends_in_an_ellipsis() {
        assert_eq!(fit("abcdef", 6, "…"), "abcdef");
        assert_eq!(fit("abcdefg", 6, "…"), "abcde…");
        assert_eq!(fit("abcdefg", 6, "..."), "abc...");
    }
}
