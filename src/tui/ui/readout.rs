//! The readout table: one row a solver and one for the exact optimum (in
//! continuous mode the refined reference; on a map too large for the exact
//! search, one row each for the A* and any-angle references, the gaps
//! measured against the better), with the best objective and the fastest
//! time marked. During the animation the rows are the frame's.

use std::time::Duration;

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::Style;
use ratatui::text::Text;
use ratatui::widgets::{Block, Cell, Row, Table, Widget};

use evopath_engine::objective::Breakdown;
use evopath_engine::optimum;
use evopath_engine::planning::Run;
use evopath_engine::reference::{ReferencePlanner, ReferenceRun};
use evopath_engine::solver::Algorithm;

use super::super::animation::Animation;
use super::super::planning::{OptimumState, Planning, References, SolverAnswer};
use super::super::theme::Theme;

pub struct Readout<'a> {
    pub planning: &'a Planning,
    pub animation: &'a Animation,
    pub theme: Theme,
    /// Show this run time instead of the measured one.
    pub fixed_elapsed: Option<Duration>,
    /// Measured against the refined reference (continuous mode).
    pub refined: bool,
}

/// A row's cells: text and style.
type Cells = Vec<(String, Style)>;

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

/// `v` with `decimals` digits and its sign, never "-0.00": a value that
/// rounds to zero is "+0.00" (a solver is never shown below the optimum
/// by rounding).
pub fn signed(v: f64, decimals: usize) -> String {
    let text = format!("{v:+.decimals$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => format!("+{rest}"),
        _ => text,
    }
}

/// The relative gap of an objective to `measure`, in percent (the
/// difference where `measure` is not positive).
fn gap_to(objective: f64, measure: f64) -> String {
    if measure > 0.0 {
        format!("{}%", signed((objective - measure) / measure * 100.0, 2))
    } else {
        signed(objective - measure, 3)
    }
}

/// The relative gap of an objective to the optimum, in percent.
pub fn gap(objective: f64, optimum: &OptimumState, pending: &str) -> String {
    match optimum {
        OptimumState::Ready(Some(o)) => gap_to(objective, o.objective),
        OptimumState::Ready(None) => "-".into(),
        OptimumState::NotDefined(_) => "n/a".into(),
        OptimumState::Pending => pending.into(),
    }
}

/// The columns kept in `width`: low-priority ones go until the table fits.
fn kept_columns(width: u16) -> Vec<usize> {
    let mut keep: Vec<usize> = (0..COLUMNS.len()).collect();
    let need = |keep: &[usize]| -> u16 { keep.iter().map(|i| COLUMNS[*i].1 + 1).sum::<u16>() + 1 };
    while need(&keep) > width.saturating_sub(2) && keep.len() > 2 {
        if let Some((pos, _)) = keep.iter().enumerate().min_by_key(|(_, i)| COLUMNS[**i].2) {
            keep.remove(pos);
        }
    }
    keep
}

impl Readout<'_> {
    fn elapsed(&self, run: &Run) -> Duration {
        self.fixed_elapsed.unwrap_or(run.elapsed)
    }

    /// The best objective shown and the fastest time, for their marks.
    fn bests(&self) -> (f64, Option<Duration>) {
        let shown = |a: Algorithm| match self.animation.breakdown(a) {
            Some(b) => Some(b.objective),
            None => self
                .planning
                .answer(a)
                .run
                .as_ref()
                .map(|r| r.breakdown.objective),
        };
        let best = Algorithm::ALL
            .into_iter()
            .filter_map(shown)
            .fold(f64::INFINITY, f64::min);
        let runs = self
            .planning
            .answers()
            .iter()
            .filter_map(|s| s.run.as_ref());
        (best, runs.map(|r| self.elapsed(r)).min())
    }

    /// A solver's row: its run's terms (during the animation the frame's
    /// best path, evaluations and iteration), time, stop reason and gap.
    fn solver_row(&self, a: Algorithm, (best, fastest): (f64, Option<Duration>)) -> Cells {
        let theme = &self.theme;
        let wait = theme.ellipsis();
        let answer = self.planning.answer(a);
        let name = format!("{} {}", theme.glyph(a), a.name().to_uppercase());
        let mut cells: Cells = vec![(name, theme.solver(a))];
        let frame = self.animation.frame_of(self.planning, a);
        let Some(run) = &answer.run else {
            let text = match &answer.error {
                Some(e) => (e.clone(), theme.warning()),
                None => (wait.to_string(), theme.planning()),
            };
            cells.extend(std::iter::repeat_n((wait.to_string(), theme.planning()), 8));
            cells.push(text);
            cells.push((wait.to_string(), theme.planning()));
            return cells;
        };
        let b = match self.animation.breakdown(a) {
            Some(b) if frame.is_some() => b,
            _ => &run.breakdown,
        };
        let mark = |on: bool| if on { theme.best_mark() } else { "" };
        let [obj, len, smooth, safety, feas] = terms(b);
        let is_best = b.objective == best;
        // During the animation: the time up to the frame, beside the
        // frame's evaluations (a fixed time is scaled the same way).
        let t = match (frame, self.fixed_elapsed) {
            (Some(f), Some(fixed)) => {
                fixed.mul_f64(f.evaluations as f64 / run.evaluations.max(1) as f64)
            }
            (Some(f), None) => f.elapsed.min(run.elapsed),
            (None, _) => self.elapsed(run),
        };
        let is_fast = frame.is_none() && Some(t) == fastest;
        let plain = Style::default();
        let flagged = |on: bool, style: Style| if on { style } else { plain };
        cells.push((
            format!("{obj}{}", mark(is_best)),
            flagged(is_best, theme.best()),
        ));
        cells.push((len, plain));
        cells.push((smooth, plain));
        cells.push((safety, plain));
        cells.push((feas, flagged(!b.feasible, theme.infeasible())));
        cells.push((
            format!("{}{}", millis(t), mark(is_fast)),
            flagged(is_fast, theme.best()),
        ));
        let (evals, iters) = frame.map_or((run.evaluations, run.iterations), |f| {
            (f.evaluations, f.iteration)
        });
        cells.push((evals.to_string(), plain));
        cells.push((iters.to_string(), plain));
        let shown = self.animation.iteration_of(self.planning, a);
        cells.push(self.stop(answer, run, shown));
        cells.push((self.gap(b.objective), plain));
        cells
    }

    /// A row's gap: to the exact optimum, or where the map is too large for
    /// it, to the better reference.
    fn gap(&self, objective: f64) -> String {
        let references = self.planning.references();
        match references {
            References::Off => gap(objective, self.planning.optimum(), self.theme.ellipsis()),
            References::Pending => self.theme.ellipsis().to_string(),
            References::Ready(_) => references
                .best()
                .map_or_else(|| "-".into(), |b| gap_to(objective, b.breakdown.objective)),
        }
    }

    /// A reference's row (A* or any-angle): its path's terms, its search
    /// time, and its gap to the better reference.
    fn reference_row(&self, planner: ReferencePlanner) -> Cells {
        let theme = &self.theme;
        let style = theme.optimum();
        // The row's name fits the solver column (6 wide).
        let name = match planner {
            ReferencePlanner::Astar => "A*",
            ReferencePlanner::AnyAngle => "any∠",
        };
        let mut row: Cells = vec![(name.into(), style)];
        let run: Option<&ReferenceRun> = match self.planning.references() {
            References::Ready(runs) => runs.iter().find(|r| r.planner == planner),
            _ => None,
        };
        match run {
            Some(r) if r.path.is_some() => {
                row.extend(terms(&r.breakdown).into_iter().map(|t| (t, style)));
                row.push((millis(self.fixed_elapsed.unwrap_or(r.elapsed)), style));
                row.extend(["-", "-"].map(|t| (t.to_string(), style)));
                row.push(("reference".into(), style));
                row.push((self.gap(r.breakdown.objective), style));
            }
            Some(_) => {
                row.extend(std::iter::repeat_n(("-".to_string(), style), 8));
                row.push(("no path".into(), style));
                row.push(("-".into(), style));
            }
            None => row.extend(std::iter::repeat_n(
                (theme.ellipsis().to_string(), theme.planning()),
                10,
            )),
        }
        row
    }

    /// The stop column: the animation's iteration, "planning", the
    /// failure, or why the run stopped.
    fn stop(&self, answer: &SolverAnswer, run: &Run, frame: Option<usize>) -> (String, Style) {
        let theme = &self.theme;
        if let Some(i) = frame {
            // The header says "iteration" during the animation.
            (format!("{i} of {}", run.iterations), theme.planning())
        } else if answer.planning {
            (format!("planning{}", theme.ellipsis()), theme.planning())
        } else if let Some(e) = &answer.error {
            (e.clone(), theme.warning())
        } else {
            (run.stop.name().to_string(), Style::default())
        }
    }

    /// The exact optimum's row (the refined reference's in continuous
    /// mode). A reason it is not defined is written across the row after.
    fn optimum_row(&self) -> Cells {
        let theme = &self.theme;
        let wait = theme.ellipsis();
        let style = theme.optimum();
        // The row's name fits the solver column (6 wide).
        let (name, what) = if self.refined {
            ("ref.", "cell opt. refined")
        } else {
            ("exact", "optimum (sec. 6)")
        };
        let mut row: Cells = vec![(name.into(), style)];
        let optimum = self.planning.optimum();
        match optimum {
            OptimumState::Ready(Some(b)) => {
                row.extend(terms(b).into_iter().map(|t| (t, style)));
                row.extend(["-", "-", "-", what].map(|t| (t.to_string(), style)));
                row.push((gap(b.objective, optimum, wait), style));
            }
            OptimumState::Ready(None) => {
                row.extend(std::iter::repeat_n(("-".to_string(), style), 8));
                row.push(("no feasible path".into(), style));
                row.push(("-".into(), style));
            }
            OptimumState::NotDefined(_) => {}
            OptimumState::Pending => row.extend(std::iter::repeat_n(
                (wait.to_string(), theme.planning()),
                10,
            )),
        }
        row
    }

    fn title(&self) -> String {
        let on = self.animation.is_on();
        format!(
            " results{} (* best objective{}; gap to the {}) ",
            match (on, self.animation.paused()) {
                (true, true) => " at the animation's frame, paused",
                (true, false) => " at the animation's frame",
                (false, _) => "",
            },
            if on { "" } else { ", fastest time" },
            if self.planning.references().shown() {
                format!(
                    "better reference: no exact search over {} cells",
                    optimum::MAX_CELLS
                )
            } else if self.refined {
                "refined cell optimum".into()
            } else {
                "exact optimum".into()
            }
        )
    }

    /// The exact optimum's row: "exact" and why it is not defined, across
    /// the columns (a cell would cut it).
    fn why_not_defined(&self, area: Rect, buf: &mut Buffer) {
        let OptimumState::NotDefined(why) = self.planning.optimum() else {
            return;
        };
        if self.planning.references().shown() {
            // The references take the row; the title says why.
            return;
        }
        let y = area.y + 2 + 3;
        let x = area.x + 1 + COLUMNS[0].1 + 1;
        let right = area.right().saturating_sub(1);
        if y + 1 < area.bottom() && x < right {
            let width = usize::from(right - x);
            let text = super::status::fit(why, width, self.theme.ellipsis());
            buf.set_stringn(x, y, text, width, self.theme.optimum());
        }
    }
}

impl Widget for &Readout<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = &self.theme;
        let keep = kept_columns(area.width);
        let bests = self.bests();
        let mut rows: Vec<Cells> = Algorithm::ALL
            .into_iter()
            .map(|a| self.solver_row(a, bests))
            .collect();
        if self.planning.references().shown() {
            rows.extend(ReferencePlanner::ALL.map(|p| self.reference_row(p)));
        } else {
            rows.push(self.optimum_row());
        }
        let pick = |cells: Cells| {
            Row::new(
                keep.iter()
                    .filter_map(|i| cells.get(*i).cloned())
                    .map(|(t, s)| Cell::from(Text::from(t)).style(s)),
            )
        };
        let animating = self.animation.is_on();
        let header = Row::new(keep.iter().map(|i| match COLUMNS[*i].0 {
            "stop" if animating => Cell::from("iteration"),
            h => Cell::from(h),
        }))
        .style(theme.header());
        let widths: Vec<Constraint> = keep
            .iter()
            .map(|i| Constraint::Length(COLUMNS[*i].1))
            .collect();
        let block = Block::bordered()
            .border_style(theme.border())
            .title(self.title());
        let table = Table::new(rows.into_iter().map(pick), widths)
            .header(header)
            .column_spacing(1)
            .block(block);
        Widget::render(table, area, buf);
        self.why_not_defined(area, buf);
    }
}

#[cfg(test)]
mod tests {
    use super::signed;

    #[test]
    fn a_gap_that_rounds_to_zero_is_never_negative() {
        assert_eq!(signed(-0.000_01, 2), "+0.00");
        assert_eq!(signed(-0.004, 3), "-0.004");
        assert_eq!(signed(-0.5, 2), "-0.50");
        assert_eq!(signed(0.0, 2), "+0.00");
        assert_eq!(signed(1.234, 2), "+1.23");
    }
}
