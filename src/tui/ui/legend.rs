//! The legend: what the shades, glyphs and lines on the grids mean, as many
//! items as fit, most basic first.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use evopath_engine::solver::Algorithm;

use super::super::theme::Theme;

pub struct Legend {
    pub theme: Theme,
    /// Candidates are on screen (the animation plays).
    pub candidates: bool,
    /// An infeasible path is on screen.
    pub infeasible: bool,
    /// A drive is on screen: Some(whether obstacles move on their own).
    pub drive: Option<bool>,
    /// The zoom level of the grids (0: cells of characters; 1: half
    /// blocks; more: Braille dots).
    pub zoom: u8,
    /// A waypoint lies on S or T, which is drawn over it.
    pub under_ends: bool,
}

/// The items: a sample drawn as on the grid, and what it means.
pub fn items(
    theme: &Theme,
    candidates: bool,
    infeasible: bool,
    drive: Option<bool>,
    (zoom, under_ends): (u8, bool),
) -> Vec<Vec<(String, Style)>> {
    let (fill, style) = match zoom {
        0 => (
            theme.obstacle_fill().to_string().repeat(2),
            theme.obstacle(),
        ),
        1 => ("▀▄".to_string(), theme.obstacle_block()),
        _ => ("⣿⡇".to_string(), theme.obstacle_dots()),
    };
    let mut items = vec![vec![(fill, style), (" obstacle".into(), theme.key_text())]];
    if zoom == 0 {
        items.push(vec![
            (theme.free_fill().to_string(), theme.free()),
            (" free".into(), theme.key_text()),
        ]);
    }
    items.push(vec![
        ("S".into(), theme.start()),
        (" start ".into(), theme.key_text()),
        ("T".into(), theme.target()),
        (" target".into(), theme.key_text()),
    ]);
    if infeasible {
        items.push(vec![
            (theme.infeasible_sample().into(), theme.infeasible()),
            (" infeasible path".into(), theme.key_text()),
        ]);
    }
    let mut waypoints = Vec::new();
    for a in Algorithm::ALL {
        waypoints.push((theme.glyph(a).to_string(), theme.solver(a)));
        waypoints.push((format!(" {} ", a.name().to_uppercase()), theme.key_text()));
    }
    waypoints.push(("waypoints".into(), theme.key_text()));
    items.push(waypoints);
    if theme.ascii {
        let mut lines: Vec<(String, Style)> = Algorithm::ALL
            .iter()
            .map(|a| (theme.line_glyph(*a).to_string(), theme.solver(*a)))
            .collect();
        lines.push((" paths".into(), theme.key_text()));
        items.push(lines);
    }
    if under_ends {
        items.push(vec![(
            "a waypoint on S or T is under it".into(),
            theme.key_text(),
        )]);
    }
    if let Some(movers) = drive {
        items.push(vec![
            (theme.robot().to_string(), theme.robot_style(Algorithm::Ps)),
            (" robot".into(), theme.key_text()),
        ]);
        if movers {
            items.push(vec![
                (theme.mover_fill().to_string().repeat(2), theme.mover()),
                (" moving obstacle".into(), theme.key_text()),
            ]);
        }
        items.push(vec![
            (
                theme.trail_sample().into(),
                Style::default().fg(theme.trail_color()),
            ),
            (" travelled".into(), theme.key_text()),
        ]);
        items.push(vec![
            (
                theme.previous_sample().into(),
                Style::default().fg(theme.previous_color()),
            ),
            (" previous plan".into(), theme.key_text()),
        ]);
    }
    if candidates {
        items.push(vec![
            (theme.candidate().to_string(), theme.key_text()),
            (" candidates".into(), theme.key_text()),
        ]);
    }
    items
}

impl Widget for &Legend {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let width = usize::from(area.width);
        let mut lines: Vec<Vec<Span>> = vec![Vec::new()];
        let mut used = 0;
        let all = items(
            &self.theme,
            self.candidates,
            self.infeasible,
            self.drive,
            (self.zoom, self.under_ends),
        );
        for item in all {
            let w: usize = item.iter().map(|(t, _)| t.chars().count()).sum::<usize>() + 2;
            if used + w > width {
                if lines.len() >= usize::from(area.height) {
                    break;
                }
                lines.push(Vec::new());
                used = 0;
                if w > width {
                    break;
                }
            }
            used += w;
            let line = lines.last_mut();
            if let Some(line) = line {
                line.push(Span::raw(" "));
                line.extend(item.into_iter().map(|(t, s)| Span::styled(t, s)));
                line.push(Span::raw(" "));
            }
        }
        for (i, spans) in lines.into_iter().enumerate() {
            let y = area.y + u16::try_from(i).unwrap_or(u16::MAX);
            if y < area.bottom() && !spans.is_empty() {
                Line::from(spans).render(Rect::new(area.x, y, area.width, 1), buf);
            }
        }
    }
}
