//! The title bar: map, unsaved mark, seed, waypoints, mode, event step and
//! the latest status message.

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
        if let Some(status) = &app.status {
            let text = format!(" {status} ");
            let w = u16::try_from(text.chars().count()).unwrap_or(u16::MAX);
            // Up to three quarters of the bar: the map name stays readable.
            let w = w.min(area.width - area.width / 4).max(1);
            let r = Rect::new(area.right().saturating_sub(w), area.y, w, 1).intersection(area);
            buf.set_stringn(
                r.x,
                r.y,
                text,
                usize::from(r.width),
                theme.title_bar().patch(theme.status()),
            );
        }
    }
}
