//! The title bar: map, unsaved mark, seed, waypoints, mode and event step.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use super::super::app::App;

pub struct TitleBar<'a> {
    pub app: &'a App,
}

impl Widget for &TitleBar<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.app;
        let theme = &app.theme;
        let map = &app.map;
        buf.set_style(area, theme.title_bar());
        let dirty = if app.dirty() { " [+]" } else { "" };
        let steps = match map.last_step() {
            0 => String::new(),
            last => format!(" | step {}/{last}", app.step),
        };
        let left = format!(
            " evopath | {}{dirty} | seed {} | m {} | {} | {}{}",
            map.name,
            app.seed,
            map.planner.waypoints,
            map.planner.mode,
            map.objective.smoothness,
            steps,
        );
        Line::from(vec![Span::raw(left)])
            .style(theme.title_bar())
            .render(area, buf);
    }
}
