//! The readout table: one row a solver and one for the exact optimum, with
//! the best objective and the fastest time marked.

use std::time::Duration;

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::Style;
use ratatui::text::Text;
use ratatui::widgets::{Block, Cell, Row, Table, Widget};

use evopath_engine::objective::Breakdown;
use evopath_engine::solver::Algorithm;

use super::super::app::{App, Optimum};

pub struct Readout<'a> {
    pub app: &'a App,
}

/// Columns: header, width, and the priority to keep it on a narrow screen
/// (higher stays longer).
const COLUMNS: [(&str, u16, u8); 11] = [
    ("solver", 6, 9),
    ("objective", 10, 9),
    ("length", 7, 4),
    ("smooth", 7, 3),
    ("safety", 6, 2),
    ("feasible", 8, 8),
    ("time ms", 9, 8),
    ("evals", 7, 6),
    ("iters", 6, 1),
    ("stop", 18, 0),
    ("gap", 10, 7),
];

/// A run time in milliseconds, the table's one unit (its header says so).
pub fn millis(d: Duration) -> String {
    let ms = d.as_secs_f64() * 1e3;
    if ms < 10.0 {
        format!("{ms:.2}")
    } else {
        format!("{ms:.1}")
    }
}

fn terms(b: &Breakdown) -> [String; 5] {
    [
        format!("{:.3}", b.objective),
        format!("{:.3}", b.length),
        format!("{:.3}", b.smoothness),
        format!("{:.1}", b.safety),
        if b.feasible { "yes" } else { "no" }.to_string(),
    ]
}

/// The relative gap of an objective to the optimum, in percent.
pub fn gap(objective: f64, optimum: &Optimum, pending: &str) -> String {
    match optimum {
        Optimum::Ready(Some(o)) if o.objective > 0.0 => {
            format!("{:+.2}%", (objective - o.objective) / o.objective * 100.0)
        }
        Optimum::Ready(Some(o)) => format!("{:+.3}", objective - o.objective),
        Optimum::Ready(None) => "-".into(),
        Optimum::NotDefined(_) => "n/a".into(),
        Optimum::Pending => pending.into(),
    }
}

impl Widget for &Readout<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.app;
        let theme = &app.theme;
        let wait = theme.ellipsis();
        // Drop low-priority columns until the table fits.
        let mut keep: Vec<usize> = (0..COLUMNS.len()).collect();
        let width =
            |keep: &[usize]| -> u16 { keep.iter().map(|i| COLUMNS[*i].1 + 1).sum::<u16>() + 1 };
        while width(&keep) > area.width.saturating_sub(2) && keep.len() > 2 {
            if let Some((pos, _)) = keep.iter().enumerate().min_by_key(|(_, i)| COLUMNS[**i].2) {
                keep.remove(pos);
            }
        }
        let runs: Vec<_> = app.slots.iter().map(|s| s.run.as_ref()).collect();
        let shown = |k: usize| match (&app.animated[k], app.animation) {
            (Some(b), Some(_)) => Some(b.objective),
            _ => runs[k].map(|r| r.breakdown.objective),
        };
        let best = (0..runs.len())
            .filter_map(shown)
            .fold(f64::INFINITY, f64::min);
        let fastest = runs.iter().flatten().map(|r| app.elapsed(r)).min();
        let mut rows = Vec::new();
        for (a, slot) in Algorithm::ALL.iter().zip(&app.slots) {
            let name = format!("{} {}", theme.glyph(*a), a.name().to_uppercase());
            let mut cells: Vec<(String, Style)> = vec![(name, theme.solver(*a))];
            // During the animation the row is the frame's: its best path,
            // evaluations and iteration.
            let frame = app.frame_of(*a);
            match &slot.run {
                Some(run) => {
                    let b = match &app.animated[*a as usize] {
                        Some(b) if frame.is_some() => b,
                        _ => &run.breakdown,
                    };
                    let mark = |on: bool| if on { theme.best_mark() } else { "" };
                    let [obj, len, smooth, safety, feas] = terms(b);
                    let is_best = b.objective == best;
                    let t = app.elapsed(run);
                    let is_fast = Some(t) == fastest;
                    let plain = Style::default();
                    cells.push((
                        format!("{obj}{}", mark(is_best)),
                        if is_best { theme.best() } else { plain },
                    ));
                    cells.push((len, plain));
                    cells.push((smooth, plain));
                    cells.push((safety, plain));
                    cells.push((
                        feas,
                        if b.feasible {
                            plain
                        } else {
                            theme.infeasible()
                        },
                    ));
                    cells.push((
                        format!("{}{}", millis(t), mark(is_fast)),
                        if is_fast { theme.best() } else { plain },
                    ));
                    let (evals, iters) = frame.map_or((run.evaluations, run.iterations), |f| {
                        (f.evaluations, f.iteration)
                    });
                    cells.push((evals.to_string(), plain));
                    cells.push((iters.to_string(), plain));
                    let stop = if frame.is_some() {
                        let i = frame.map_or(0, |f| f.iteration);
                        (
                            format!("iteration {i} of {}", run.iterations),
                            theme.planning(),
                        )
                    } else if slot.planning {
                        (format!("planning{wait}"), theme.planning())
                    } else if let Some(e) = &slot.error {
                        (e.clone(), theme.warning())
                    } else {
                        (run.stop.name().to_string(), plain)
                    };
                    cells.push(stop);
                    cells.push((gap(b.objective, &app.optimum, wait), plain));
                }
                None => {
                    let text = match &slot.error {
                        Some(e) => (e.clone(), theme.warning()),
                        None => (wait.to_string(), theme.planning()),
                    };
                    cells.extend(std::iter::repeat_n((wait.to_string(), theme.planning()), 8));
                    cells.push(text);
                    cells.push((wait.to_string(), theme.planning()));
                }
            }
            rows.push(cells);
        }
        let style = theme.optimum();
        // The row's name fits the solver column (6 wide).
        let (name, what) = if app.refined_reference() {
            ("ref.", "cell opt. refined")
        } else {
            ("exact", "optimum (sec. 6)")
        };
        let mut opt: Vec<(String, Style)> = vec![(name.into(), style)];
        match &app.optimum {
            Optimum::Ready(Some(b)) => {
                opt.extend(terms(b).into_iter().map(|t| (t, style)));
                opt.extend(["-", "-", "-", what].map(|t| (t.to_string(), style)));
                opt.push((gap(b.objective, &app.optimum, wait), style));
            }
            Optimum::Ready(None) => {
                opt.extend(std::iter::repeat_n(("-".to_string(), style), 8));
                opt.push(("no feasible path".into(), style));
                opt.push(("-".into(), style));
            }
            // Written across the row below: the reason, whole.
            Optimum::NotDefined(_) => {}
            Optimum::Pending => opt.extend(std::iter::repeat_n(
                (wait.to_string(), theme.planning()),
                10,
            )),
        }
        rows.push(opt);
        let pick = |cells: Vec<(String, Style)>| {
            Row::new(
                keep.iter()
                    .filter_map(|i| cells.get(*i).cloned())
                    .map(|(t, s)| Cell::from(Text::from(t)).style(s)),
            )
        };
        let header = Row::new(keep.iter().map(|i| Cell::from(COLUMNS[*i].0))).style(theme.header());
        let widths: Vec<Constraint> = keep
            .iter()
            .map(|i| Constraint::Length(COLUMNS[*i].1))
            .collect();
        let table = Table::new(rows.into_iter().map(pick), widths)
            .header(header)
            .column_spacing(1)
            .block(
                Block::bordered()
                    .border_style(theme.border())
                    .title(format!(
                        " results{} (* best objective{}; gap to the {}) ",
                        match (app.animation, app.animation_paused) {
                            (Some(_), true) => " at the animation's frame, paused",
                            (Some(_), false) => " at the animation's frame",
                            (None, _) => "",
                        },
                        if app.animation.is_some() {
                            ""
                        } else {
                            ", fastest time"
                        },
                        if app.refined_reference() {
                            "refined cell optimum"
                        } else {
                            "exact optimum"
                        }
                    )),
            );
        Widget::render(table, area, buf);
        if let Optimum::NotDefined(why) = &app.optimum {
            // The exact optimum's row: "exact" and why it is not defined,
            // across the columns (a cell would cut it).
            let y = area.y + 2 + 3;
            let x = area.x + 1 + COLUMNS[0].1 + 1;
            let right = area.right().saturating_sub(1);
            if y + 1 < area.bottom() && x < right {
                let width = usize::from(right - x);
                let text = super::status::fit(why, width, wait);
                buf.set_stringn(x, y, text, width, theme.optimum());
            }
        }
    }
}
