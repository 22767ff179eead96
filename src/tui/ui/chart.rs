//! The convergence chart: best objective against evaluations for the three
//! solvers, on log axes where the data spans more than a decade.
//!
//! The legend sits in the bottom border: ratatui's own legend box covers the
//! top right of the plot, where the curves of a slow solver still run.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Block, Chart, Dataset, GraphType, Widget};

use crate::solver::Algorithm;

use super::super::app::{App, Optimum};

pub struct Convergence<'a> {
    pub app: &'a App,
}

/// An axis: linear, or log10 when the values span more than `decades`.
#[derive(Clone, Copy)]
struct Scale {
    log: bool,
    lo: f64,
    hi: f64,
}

impl Scale {
    fn of(values: impl Iterator<Item = f64> + Clone, decades: f64) -> Scale {
        let lo = values.clone().fold(f64::INFINITY, f64::min);
        let hi = values.fold(f64::NEG_INFINITY, f64::max);
        if !lo.is_finite() || !hi.is_finite() {
            return Scale {
                log: false,
                lo: 0.0,
                hi: 1.0,
            };
        }
        let log = lo > 0.0 && hi / lo > 10f64.powf(decades);
        let (lo, hi) = if log {
            (lo.log10(), hi.log10())
        } else {
            (lo, hi)
        };
        let (lo, hi) = if hi - lo < 1e-9 {
            (lo - 0.5, hi + 0.5)
        } else {
            (lo, hi)
        };
        Scale { log, lo, hi }
    }

    fn map(&self, v: f64) -> f64 {
        if self.log {
            v.max(f64::MIN_POSITIVE).log10()
        } else {
            v
        }
    }

    fn label(&self, t: f64) -> String {
        let v = self.lo + (self.hi - self.lo) * t;
        let v = if self.log { 10f64.powf(v) } else { v };
        if v.abs() >= 1000.0 {
            format!("{v:.0}")
        } else {
            format!("{v:.1}")
        }
    }

    fn labels(&self) -> Vec<Span<'static>> {
        [0.0, 0.5, 1.0].map(|t| Span::raw(self.label(t))).to_vec()
    }
}

impl Widget for &Convergence<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.app;
        let theme = &app.theme;
        let traces: Vec<(Algorithm, Vec<(f64, f64)>)> = Algorithm::ALL
            .iter()
            .zip(&app.slots)
            .filter_map(|(a, s)| s.run.as_ref().map(|r| (*a, r)))
            .map(|(a, r)| {
                let pts = r
                    .trace
                    .iter()
                    .filter(|t| t.best.is_finite())
                    .map(|t| (t.evaluations.max(1) as f64, t.best))
                    .collect();
                (a, pts)
            })
            .collect();
        let optimum = match &app.optimum {
            Optimum::Ready(Some(b)) => Some(b.objective),
            _ => None,
        };
        let all = || traces.iter().flat_map(|(_, p)| p.iter().copied());
        let xs = Scale::of(all().map(|p| p.0), 2.0);
        let ys = Scale::of(all().map(|p| p.1).chain(optimum), 1.0);
        let mapped: Vec<(Algorithm, Vec<(f64, f64)>)> = traces
            .iter()
            .map(|(a, pts)| {
                (
                    *a,
                    pts.iter().map(|(x, y)| (xs.map(*x), ys.map(*y))).collect(),
                )
            })
            .collect();
        let opt_line: Vec<(f64, f64)> = optimum
            .map(|o| vec![(xs.lo, ys.map(o)), (xs.hi, ys.map(o))])
            .unwrap_or_default();
        let mut datasets: Vec<Dataset> = mapped
            .iter()
            .map(|(a, pts)| {
                Dataset::default()
                    .marker(if theme.ascii {
                        Marker::Custom(theme.glyph(*a))
                    } else {
                        Marker::Braille
                    })
                    .graph_type(if pts.len() > 1 {
                        GraphType::Line
                    } else {
                        GraphType::Scatter
                    })
                    .style(theme.solver(*a))
                    .data(pts)
            })
            .collect();
        if !opt_line.is_empty() {
            datasets.push(
                Dataset::default()
                    .marker(if theme.ascii {
                        Marker::Custom('-')
                    } else {
                        Marker::Braille
                    })
                    .graph_type(GraphType::Line)
                    .style(theme.optimum())
                    .data(&opt_line),
            );
        }
        let title = format!(
            " convergence: best objective{} vs evaluations{} ",
            if ys.log { " (log)" } else { "" },
            if xs.log { " (log)" } else { "" },
        );
        let mut legend: Vec<Span> = mapped
            .iter()
            .map(|(a, _)| {
                Span::styled(
                    format!(" {} {} ", theme.glyph(*a), a.name().to_uppercase()),
                    theme.solver(*a),
                )
            })
            .collect();
        if !opt_line.is_empty() {
            legend.push(Span::styled(" optimum ", theme.optimum()));
        }
        let block = Block::bordered()
            .border_style(theme.border())
            .title(title)
            .title_bottom(Line::from(legend).right_aligned());
        let chart = Chart::new(datasets)
            .legend_position(None)
            .block(block)
            .x_axis(
                Axis::default()
                    .bounds([xs.lo, xs.hi])
                    .labels(xs.labels())
                    .style(theme.border()),
            )
            .y_axis(
                Axis::default()
                    .bounds([ys.lo, ys.hi])
                    .labels(ys.labels())
                    .style(theme.border()),
            );
        Widget::render(chart, area, buf);
    }
}
