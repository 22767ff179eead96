//! The readout during a drive: one row a solver, and one for the exact
//! planner's drive where it is defined (a reference robot, not drawn in the
//! panes), with its tick, length travelled, replans, the last and the worst
//! planning time, blocked ticks and where its robot stands (docs/model.md,
//! drives).

use std::time::Duration;

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::Style;
use ratatui::widgets::{Block, Cell, Row, Table, Widget};

use evopath_engine::solver::Algorithm;

use super::super::drive::{Robots, SPEEDS, state};
use super::super::theme::Theme;
use super::readout::millis;

pub struct DriveReadout<'a> {
    pub robots: &'a Robots,
    pub theme: Theme,
    /// Show this time instead of the measured ones (reproducible frames).
    pub fixed_elapsed: Option<Duration>,
}

const COLUMNS: [(&str, u16); 8] = [
    ("solver", 6),
    ("tick", 5),
    ("travelled", 9),
    ("replans", 7),
    ("last ms", 8),
    ("worst ms", 8),
    ("blocked", 7),
    ("state", 20),
];

impl Widget for &DriveReadout<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = &self.theme;
        let drives = self.robots;
        // Measured times, or the fixed one of the options (reproducible
        // frames).
        let time = |ms: f64| {
            let d = self
                .fixed_elapsed
                .unwrap_or_else(|| Duration::from_secs_f64(ms.max(0.0) / 1e3));
            millis(d)
        };
        let mut rows = Vec::new();
        let lanes = Algorithm::ALL
            .into_iter()
            .filter_map(|a| drives.drive(a).map(|d| (Some(a), d)))
            .chain(drives.exact().map(|d| (None, d)));
        for (a, d) in lanes {
            let plans = d.replannings();
            let last = plans.last().map_or("-".into(), |r| time(r.time_ms));
            let worst = plans
                .iter()
                .map(|r| r.time_ms)
                .max_by(f64::total_cmp)
                .map_or("-".into(), time);
            let plain = Style::default();
            let now = if d.waiting() { theme.warning() } else { plain };
            let name = match a {
                Some(a) => (
                    format!("{} {}", theme.glyph(a), a.name().to_uppercase()),
                    theme.solver(a),
                ),
                None => ("exact".to_string(), theme.optimum()),
            };
            let cells = [
                name,
                // The last tick this robot ran, numbered as `drive --json`.
                (
                    d.tick()
                        .checked_sub(1)
                        .map_or("-".into(), |t| t.to_string()),
                    plain,
                ),
                (format!("{:.3}", d.length()), plain),
                (
                    plans.iter().filter(|r| r.tick > 0).count().to_string(),
                    plain,
                ),
                (last, plain),
                (worst, plain),
                (d.blocked_ticks().to_string(), plain),
                (state(d), now),
            ];
            rows.push(Row::new(
                cells.into_iter().map(|(t, s)| Cell::from(t).style(s)),
            ));
        }
        let header = Row::new(COLUMNS.iter().map(|(h, _)| Cell::from(*h))).style(theme.header());
        let widths = COLUMNS.iter().map(|(_, w)| Constraint::Length(*w));
        let play = if drives.playing { "playing" } else { "paused" };
        let title = format!(
            " drive: {play}, {} ticks/s (g play/pause, . tick, + - speed, G restart, Esc stops) ",
            SPEEDS[drives.speed.min(SPEEDS.len() - 1)]
        );
        let table = Table::new(rows, widths)
            .header(header)
            .column_spacing(1)
            .block(Block::bordered().border_style(theme.border()).title(title));
        Widget::render(table, area, buf);
    }
}
