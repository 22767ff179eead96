//! The title bar: map, unsaved mark, seed, waypoints, mode and event step.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use super::super::document::Document;
use super::super::theme::Theme;
use super::status::fit;

pub struct TitleBar<'a> {
    pub document: &'a Document,
    /// The solvers' seed.
    pub seed: u64,
    /// The m the solvers' last runs had (the choice of `waypoints =
    /// "auto"`).
    pub planned_m: Option<usize>,
    pub theme: Theme,
}

impl Widget for &TitleBar<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = &self.theme;
        let map = self.document.map();
        buf.set_style(area, theme.title_bar());
        let dirty = if self.document.dirty() { " [+]" } else { "" };
        let steps = match map.last_step() {
            0 => String::new(),
            last => format!(" | step {}/{last}", self.document.step()),
        };
        let m = match (map.planner.waypoints_auto, self.planned_m) {
            (false, _) => map.planner.waypoints.to_string(),
            (true, Some(m)) => format!("auto ({m})"),
            (true, None) => "auto".into(),
        };
        let fields = format!(
            "{}{dirty} | seed {} | m {m} | {} | {}{}",
            evopath_engine::text::escape_display(&map.name),
            self.seed,
            map.planner.mode,
            map.objective.smoothness,
            steps,
        );
        // The program's name goes first when the fields need the room;
        // what still does not fit ends in an ellipsis.
        let width = usize::from(area.width);
        let full = format!(" evopath | {fields}");
        let text = if full.chars().count() <= width {
            full
        } else {
            fit(&format!(" {fields}"), width, theme.ellipsis())
        };
        Line::from(vec![Span::raw(text)])
            .style(theme.title_bar())
            .render(area, buf);
    }
}
