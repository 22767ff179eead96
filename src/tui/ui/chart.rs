//! The convergence chart: each solver's best feasible objective so far, as
//! steps, against evaluations on a log axis, over the exact optimum (in
//! continuous mode the refined reference).
//!
//! One widget in one file (about 620 lines): its scales, curves, legend and
//! labels share the geometry `render` computes, and split apart they would
//! pass it around whole.
//!
//! The y-range is the feasible phase near its end (earlier, higher values
//! enter from the top), so that a gap of a few percent spans several rows.
//! The infeasible phase has no place on that scale (its objective carries
//! the penalty and, ranked by violation first, may rise): a strip under the
//! plot marks it, one dotted line a solver.

use ratatui::buffer::Buffer;
use ratatui::layout::{Position, Rect};
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Context, Line as Segment};
use ratatui::widgets::{Block, Paragraph, Widget};

use evopath_engine::solver::Algorithm;

use super::super::animation::Animation;
use super::super::planning::Planning;
use super::super::theme::Theme;
use super::super::worker::Best;

pub struct Convergence<'a> {
    pub planning: &'a Planning,
    pub animation: &'a Animation,
    pub theme: Theme,
    /// Measured against the refined reference (continuous mode).
    pub refined: bool,
}

/// An end label: its text, style and the value it labels (none: no
/// feasible path yet).
type Label = (String, Style, Option<f64>);

/// One solver's curve, ready to draw.
struct Curve {
    algorithm: Algorithm,
    /// (log10 evaluations, best feasible objective so far), each a step.
    steps: Vec<(f64, f64)>,
    /// Where the infeasible phase ends (log10 evaluations), if it had one.
    infeasible_until: Option<f64>,
    /// Where the curve ends (log10 evaluations): the run's end, or the
    /// animation's frame.
    end: f64,
    /// Where the whole run ended (log10 evaluations): the axis's end, the
    /// same at every frame of the animation.
    axis: f64,
}

fn lg(evaluations: usize) -> f64 {
    (evaluations.max(1) as f64).log10()
}

impl Curve {
    /// The curve of `points` up to `evaluations`, on an axis to `total`.
    fn of(algorithm: Algorithm, points: &[Best], evaluations: usize, total: usize) -> Curve {
        let mut steps: Vec<(f64, f64)> = Vec::new();
        for p in points
            .iter()
            .filter(|p| p.feasible && p.objective.is_finite())
        {
            // The best feasible so far never rises.
            let y = steps.last().map_or(p.objective, |s| s.1.min(p.objective));
            steps.push((lg(p.evaluations), y));
        }
        let first_feasible = steps.first().map(|s| s.0);
        let starts_infeasible = points.first().is_some_and(|p| !p.feasible);
        let end = lg(evaluations).max(steps.last().map_or(0.0, |s| s.0));
        Curve {
            algorithm,
            infeasible_until: starts_infeasible.then(|| first_feasible.unwrap_or(end)),
            steps,
            end,
            axis: lg(total).max(end),
        }
    }

    fn last(&self) -> Option<f64> {
        self.steps.last().map(|s| s.1)
    }
}

/// The y-range: from the lowest value (the optimum or a solver's end) to a
/// few times the spread of the ends above it, but no higher than the
/// highest feasible value. Padded so that no line lies on the border.
fn y_range(curves: &[Curve], optimum: Option<f64>) -> Option<(f64, f64, bool)> {
    let values = || curves.iter().flat_map(|c| c.steps.iter().map(|s| s.1));
    let ends: Vec<f64> = curves
        .iter()
        .filter_map(Curve::last)
        .chain(optimum)
        .collect();
    let lo = values().chain(optimum).fold(f64::INFINITY, f64::min);
    let top = values().chain(optimum).fold(f64::NEG_INFINITY, f64::max);
    let high_end = ends.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() || !top.is_finite() || !high_end.is_finite() {
        return None;
    }
    let least = (lo.abs() * 0.01).max(1e-3);
    let want = high_end + (2.0 * (high_end - lo)).max(least);
    let hi = top.min(want).max(lo + least);
    let pad = hi - lo;
    Some((lo - 0.1 * pad, hi + 0.05 * pad, top > hi + 1e-9))
}

/// Digits after the point that tell the labels of a range apart.
fn decimals(span: f64) -> usize {
    match span {
        s if s < 0.1 => 4,
        s if s < 1.0 => 3,
        s if s < 10.0 => 2,
        s if s < 100.0 => 1,
        _ => 0,
    }
}

/// An evaluation count for an axis tick: 1, 10, 100, 1k, 10k, 100k, 1M.
fn tick(decade: i32) -> String {
    match decade {
        d if d < 3 => 10u64.pow(d.max(0).unsigned_abs()).to_string(),
        d if d < 6 => format!("{}k", 10u64.pow((d - 3).unsigned_abs())),
        d => format!("{}M", 10u64.pow((d - 6).unsigned_abs())),
    }
}

fn write(buf: &mut Buffer, x: u16, y: u16, text: &str, style: Style, right: u16) {
    let room = usize::from(right.saturating_sub(x));
    if room > 0 {
        buf.set_stringn(x, y, text, room, style);
    }
}

impl Convergence<'_> {
    /// Each solver's curve; during the animation it grows with the frame
    /// on the whole run's axis.
    fn curves(&self) -> Vec<Curve> {
        Algorithm::ALL
            .iter()
            .zip(self.planning.answers())
            .filter_map(|(a, s)| {
                s.run
                    .as_ref()
                    .map(|r| match self.animation.frame_of(self.planning, *a) {
                        Some(f) => {
                            let n = s.curve.partition_point(|b| b.evaluations <= f.evaluations);
                            Curve::of(*a, &s.curve[..n], f.evaluations, r.evaluations)
                        }
                        None => Curve::of(*a, &s.curve, r.evaluations, r.evaluations),
                    })
            })
            .collect()
    }

    /// The reference line's name: the exact optimum, or in continuous mode
    /// the cell optimum refined.
    fn reference(&self) -> &'static str {
        if self.refined { "refined" } else { "optimum" }
    }

    /// The bordered box, its title as long as the border allows (ratatui
    /// would cut it) and the legend in its bottom border.
    fn frame(&self, area: Rect, curves: &[Curve], optimum: Option<f64>) -> Block<'static> {
        let theme = &self.theme;
        let title = [
            " convergence: best feasible objective so far vs evaluations (log) ",
            " best feasible objective vs evaluations (log) ",
            " convergence ",
        ]
        .into_iter()
        .find(|t| t.chars().count() + 2 <= usize::from(area.width))
        .unwrap_or("");
        let mut legend: Vec<Span> = curves
            .iter()
            .map(|c| {
                let a = c.algorithm;
                Span::styled(
                    format!(" {} {} ", theme.glyph(a), a.name().to_uppercase()),
                    theme.solver(a),
                )
            })
            .collect();
        if optimum.is_some() {
            let text = format!(" ─ {} ", self.reference());
            legend.push(Span::styled(text, theme.optimum()));
        }
        Block::bordered()
            .border_style(theme.border())
            .title(title)
            .title_bottom(Line::from(legend).right_aligned())
    }

    /// The end labels: each curve's last value (or that it has none yet)
    /// and the optimum's; those that show the same value share one label
    /// on that value's row ("o PS x GA 15.751"). Where they need more than
    /// a third of `width`, they shrink to the glyphs and the value.
    fn labels(
        &self,
        curves: &[Curve],
        optimum: Option<f64>,
        digits: usize,
        width: u16,
    ) -> Vec<Label> {
        let theme = &self.theme;
        let value = |v: f64| format!("{v:.digits$}");
        // (long name, glyph, style, value)
        let ends: Vec<(String, String, Style, Option<f64>)> = curves
            .iter()
            .map(|c| {
                let a = c.algorithm;
                let name = format!("{} {}", theme.glyph(a), a.name().to_uppercase());
                let style = if c.last().is_some() {
                    theme.solver(a)
                } else {
                    theme.warning()
                };
                (name, theme.glyph(a).to_string(), style, c.last())
            })
            .chain(optimum.map(|o| {
                let name = self.reference().to_string();
                (name, "─".to_string(), theme.optimum(), Some(o))
            }))
            .collect();
        // Ends of one value shown, together.
        let mut groups: Vec<(Vec<usize>, Option<String>)> = Vec::new();
        for (i, e) in ends.iter().enumerate() {
            let shown = e.3.map(value);
            match groups.iter_mut().find(|g| shown.is_some() && g.1 == shown) {
                Some(g) => g.0.push(i),
                None => groups.push((vec![i], shown)),
            }
        }
        let label = |short: bool| -> Vec<Label> {
            (groups.iter())
                .map(|(members, shown)| {
                    let first = &ends[members[0]];
                    let names: Vec<&str> = members
                        .iter()
                        .map(|m| {
                            if short {
                                ends[*m].1.as_str()
                            } else {
                                ends[*m].0.as_str()
                            }
                        })
                        .collect();
                    let text = match shown {
                        Some(v) => format!("{} {v}", names.join(" ")),
                        None if short => format!("{} none feasible", names.join(" ")),
                        None => format!("{}: no feasible path yet", names.join(" ")),
                    };
                    (text, first.2, first.3)
                })
                .collect()
        };
        let labels = label(false);
        if widest(&labels) <= width / 3 {
            return labels;
        }
        label(true)
    }

    fn marker(&self, a: Option<Algorithm>) -> Marker {
        match (self.theme.ascii, a) {
            (true, Some(a)) => Marker::Custom(self.theme.glyph(a)),
            (true, None) => Marker::Custom('-'),
            (false, _) => Marker::Braille,
        }
    }
}

/// The widest label and a space.
fn widest(labels: &[Label]) -> u16 {
    labels
        .iter()
        .map(|l| l.0.chars().count())
        .max()
        .unwrap_or(0) as u16
        + 1
}

/// The chart laid out: what it shows and where.
struct Plot<'a> {
    chart: &'a Convergence<'a>,
    curves: Vec<Curve>,
    optimum: Option<f64>,
    /// The y-range, and whether higher values enter from the top.
    range: Option<(f64, f64, bool)>,
    /// The evaluation axis's end (log10).
    x_hi: f64,
    /// Some curve starts infeasible: a strip under the plot marks it.
    strip: bool,
    digits: usize,
    /// Inside the border.
    inner: Rect,
    /// The plot itself, between the value labels and the end labels.
    area: Rect,
    labels: Vec<Label>,
}

impl Plot<'_> {
    fn value(&self, v: f64) -> String {
        format!("{v:.digits$}", digits = self.digits)
    }

    /// The screen row of the value `v` in the range `lo..hi`.
    fn row(&self, v: f64, (lo, hi): (f64, f64)) -> u16 {
        let plot = self.area;
        let t = ((hi - v) / (hi - lo)).clamp(0.0, 1.0);
        let dots = f64::from(plot.height) * 4.0 - 1.0;
        // As the canvas rounds a value to its dot row.
        plot.y + ((t * dots).round() as u16 / 4).min(plot.height - 1)
    }

    /// The optimum's line and each curve's steps.
    fn curves_on(&self, buf: &mut Buffer, (lo, hi): (f64, f64)) {
        let theme = &self.chart.theme;
        let canvas = Canvas::default()
            .x_bounds([0.0, self.x_hi])
            .y_bounds([lo, hi])
            .paint(|ctx| {
                if let Some(o) = self.optimum {
                    ctx.marker(self.chart.marker(None));
                    let line = Segment::new(0.0, o, self.x_hi, o, theme.optimum_color());
                    ctx.draw(&line);
                    ctx.layer();
                }
                // Curves that lie on one another take turns along the
                // stretch they share, a column pair each, so that every
                // one of them stays in view.
                let flats: Vec<Vec<Flat>> = self.curves.iter().map(|c| flats(c, hi)).collect();
                let columns = f64::from(self.area.width.max(1));
                let share = Share {
                    flats: &flats,
                    chunk: 2.0 * self.x_hi / columns,
                    tolerance: (hi - lo) / (f64::from(self.area.height.max(1)) * 8.0),
                };
                for (i, c) in self.curves.iter().enumerate() {
                    ctx.marker(self.chart.marker(Some(c.algorithm)));
                    steps(ctx, c, hi, theme.solver_color(c.algorithm), (i, &share));
                    ctx.layer();
                }
            });
        (&canvas).render(self.area, buf);
    }

    /// The value axis: top, bottom and the optimum's row.
    fn value_axis(&self, buf: &mut Buffer, (lo, hi, clipped): (f64, f64, bool)) {
        let (theme, plot, inner) = (&self.chart.theme, self.area, self.inner);
        for y in plot.top()..plot.bottom() {
            put(buf, plot.x - 1, y, '│', theme.border());
        }
        let mut ticks = vec![(plot.y, hi), (plot.bottom() - 1, lo)];
        if let Some(o) = self.optimum {
            ticks.push((self.row(o, (lo, hi)), o));
        }
        let left = plot.x - inner.x;
        for (y, v) in ticks {
            // Higher values enter from the top: its tick says so (▲).
            let mark = if clipped && y == plot.y { '▲' } else { '┤' };
            put(buf, plot.x - 1, y, mark, theme.border());
            let text = format!("{:>w$}", self.value(v), w = usize::from(left - 1));
            write(buf, inner.x, y, &text, theme.key_text(), plot.x - 1);
        }
    }

    /// End labels, at their curve's row, moved to a free row when two
    /// would meet.
    fn end_labels(&self, buf: &mut Buffer, range: (f64, f64)) {
        let plot = self.area;
        let mut used: Vec<u16> = Vec::new();
        let mut place = |want: u16| {
            // Above first: a moved label never reads as below its value.
            let free = (0..plot.height)
                .flat_map(|d| [want.saturating_sub(d), want.saturating_add(d)])
                .find(|y| *y >= plot.y && *y < plot.bottom() && !used.contains(y));
            if let Some(y) = free {
                used.push(y);
            }
            free
        };
        let mut order: Vec<&Label> = self.labels.iter().collect();
        order.sort_by_key(|l| l.2.map_or(0, |v| self.row(v, range)));
        for (text, style, v) in order {
            let want = v.map_or(plot.y, |v| self.row(v, range));
            if let Some(y) = place(want) {
                write(buf, plot.right() + 1, y, text, *style, self.inner.right());
            }
        }
    }

    /// The infeasible phase, off the objective scale: one dotted line a
    /// solver, under the plot.
    fn infeasible_strip(&self, buf: &mut Buffer) {
        let (theme, plot, x_hi) = (&self.chart.theme, self.area, self.x_hi);
        let y = plot.bottom();
        write(
            buf,
            self.inner.x,
            y,
            "infeas",
            theme.infeasible(),
            plot.x - 1,
        );
        put(buf, plot.x - 1, y, '┤', theme.border());
        let lanes = [3.0, 2.0, 1.0];
        let canvas = Canvas::default()
            .x_bounds([0.0, x_hi])
            .y_bounds([0.0, 3.0])
            .paint(|ctx| {
                for (c, lane) in self.curves.iter().zip(lanes) {
                    let Some(until) = c.infeasible_until else {
                        continue;
                    };
                    ctx.marker(self.chart.marker(Some(c.algorithm)));
                    let color = theme.solver_color(c.algorithm);
                    let mut x = 0.0;
                    // Dotted: the infeasible path's look.
                    while x < until {
                        let e = (x + x_hi / 80.0).min(until);
                        ctx.draw(&Segment::new(x, lane, e, lane, color));
                        x = e + x_hi / 60.0;
                    }
                    ctx.layer();
                }
            });
        (&canvas).render(Rect::new(plot.x, y, plot.width, 1), buf);
    }

    /// The evaluation axis: a tick a decade, and its unit where it fits.
    fn evaluation_axis(&self, buf: &mut Buffer) {
        let (theme, plot, inner) = (&self.chart.theme, self.area, self.inner);
        let y = inner.bottom() - 1;
        let mut free_from = plot.x;
        for d in 0..=(self.x_hi.floor() as i32) {
            let t = f64::from(d) / self.x_hi;
            let x = plot.x + (t * f64::from(plot.width - 1)).round() as u16;
            let text = tick(d);
            let w = text.len() as u16;
            let x0 = x.saturating_sub(w / 2).max(plot.x.saturating_sub(1));
            if x0 >= free_from && x0 + w <= inner.right() {
                write(buf, x0, y, &text, theme.key_text(), inner.right());
                free_from = x0 + w + 1;
            }
        }
        let unit = "evaluations";
        let ux = plot.right().saturating_sub(unit.len() as u16);
        if ux >= free_from {
            write(buf, ux, y, unit, theme.key_text(), inner.right());
        }
    }

    fn render(&self, buf: &mut Buffer) {
        let theme = &self.chart.theme;
        match self.range {
            Some((lo, hi, clipped)) => {
                self.curves_on(buf, (lo, hi));
                self.value_axis(buf, (lo, hi, clipped));
                self.end_labels(buf, (lo, hi));
            }
            None => {
                let plot = self.area;
                let mid = plot.y + plot.height / 2;
                Paragraph::new("no feasible path yet: every path so far crosses an obstacle")
                    .style(theme.warning())
                    .centered()
                    .render(Rect::new(plot.x, mid, plot.width, 1), buf);
            }
        }
        if self.strip {
            self.infeasible_strip(buf);
        }
        self.evaluation_axis(buf);
    }
}

impl Widget for &Convergence<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = &self.theme;
        let curves = self.curves();
        let optimum = self.planning.optimum().objective();
        let block = self.frame(area, &curves, optimum);
        let inner = block.inner(area);
        block.render(area, buf);
        if inner.height < 3 || inner.width < 20 {
            return;
        }
        if curves.is_empty() {
            Paragraph::new(format!("planning{}", theme.ellipsis()))
                .style(theme.planning())
                .centered()
                .render(
                    Rect::new(inner.x, inner.y + inner.height / 2, inner.width, 1),
                    buf,
                );
            return;
        }
        let range = y_range(&curves, optimum);
        let strip = curves.iter().any(|c| c.infeasible_until.is_some());
        // Labels: values on the left, the curves' end values on the right.
        let digits = range.map_or(1, |(lo, hi, _)| decimals(hi - lo));
        let value = |v: f64| format!("{v:.digits$}");
        let left = range.map_or(3, |(lo, hi, _)| value(lo).len().max(value(hi).len())) as u16;
        let left = left.max(if strip { 6 } else { 0 }) + 1;
        let labels = self.labels(&curves, optimum, digits, inner.width);
        let right = widest(&labels).min(inner.width / 3);
        let rows = inner.height - 1 - u16::from(strip);
        let plot = Rect::new(
            inner.x + left,
            inner.y,
            inner.width.saturating_sub(left + right),
            rows,
        );
        if plot.width < 4 || plot.height < 1 {
            return;
        }
        Plot {
            chart: self,
            x_hi: curves.iter().map(|c| c.axis).fold(1.0, f64::max),
            curves,
            optimum,
            range,
            strip,
            digits,
            inner,
            area: plot,
            labels,
        }
        .render(buf);
    }
}

fn put(buf: &mut Buffer, x: u16, y: u16, ch: char, style: Style) {
    if let Some(c) = buf.cell_mut(Position::new(x, y)) {
        c.set_char(ch).set_style(style);
    }
}

/// A flat stretch of a curve: from x to x, at y.
type Flat = (f64, f64, f64);

/// The flat stretches of a curve at or under the plot's top.
fn flats(c: &Curve, top: f64) -> Vec<Flat> {
    (c.steps.iter().enumerate())
        .filter(|(_, s)| s.1 <= top)
        .map(|(i, &(x, y))| (x, c.steps.get(i + 1).map_or(c.end, |s| s.0), y))
        .collect()
}

/// Where curves lie on one another: every curve's flat stretches, the
/// width of a turn (two columns) and the distance under which two values
/// share a row of dots.
struct Share<'a> {
    flats: &'a [Vec<Flat>],
    chunk: f64,
    tolerance: f64,
}

impl Share<'_> {
    /// The curves flat at `y` over `x` (curve indices, in order).
    fn at(&self, x: f64, y: f64) -> Vec<usize> {
        (self.flats.iter().enumerate())
            .filter(|(_, fs)| {
                fs.iter()
                    .any(|&(a, b, v)| a <= x && x <= b && (v - y).abs() <= self.tolerance)
            })
            .map(|(i, _)| i)
            .collect()
    }
}

/// A best-so-far curve as steps: flat until the next improvement, then
/// down. Values above the plot's top enter from it. Where other curves
/// are flat at the same value, curve `i` draws every n-th turn of the
/// stretch (n the curves there), so that none hides the others.
fn steps(
    ctx: &mut Context,
    c: &Curve,
    top: f64,
    color: ratatui::style::Color,
    (me, share): (usize, &Share),
) {
    let clip = |y: f64| y.min(top);
    for (i, &(x, y)) in c.steps.iter().enumerate() {
        let next = c.steps.get(i + 1).map_or(c.end, |s| s.0);
        if y <= top {
            flat(ctx, (x, next, y), color, (me, share));
        }
        if let Some(&(nx, ny)) = c.steps.get(i + 1)
            && ny < top
        {
            ctx.draw(&Segment::new(nx, clip(y), nx, ny, color));
        }
    }
}

/// One flat stretch, in turns where other curves share it.
fn flat(
    ctx: &mut Context,
    (x0, x1, y): Flat,
    color: ratatui::style::Color,
    (me, share): (usize, &Share),
) {
    if share.chunk <= 0.0 || x1 <= x0 {
        ctx.draw(&Segment::new(x0, y, x1, y, color));
        return;
    }
    let mut k = (x0 / share.chunk).floor();
    while k * share.chunk < x1 {
        let (a, b) = ((k * share.chunk).max(x0), ((k + 1.0) * share.chunk).min(x1));
        let here = share.at((a + b) / 2.0, y);
        let turn = here.iter().position(|&j| j == me);
        let draw = match turn {
            Some(t) if here.len() > 1 => (k as usize) % here.len() == t,
            _ => true,
        };
        if draw {
            ctx.draw(&Segment::new(a, y, b, y, color));
        }
        k += 1.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_read_as_people_write_counts() {
        let t: Vec<String> = (0..7).map(tick).collect();
        assert_eq!(t, ["1", "10", "100", "1k", "10k", "100k", "1M"]);
    }

    #[test]
    fn the_infeasible_phase_stays_off_the_curve() {
        let p = |evaluations, objective, feasible| Best {
            evaluations,
            objective,
            feasible,
        };
        let c = Curve::of(
            Algorithm::Ps,
            &[
                p(1, 1030.0, false),
                p(100, 1040.0, false),
                p(1000, 20.0, true),
                p(2000, 18.0, true),
            ],
            3000,
            3000,
        );
        assert_eq!(c.steps, vec![(3.0, 20.0), (2000f64.log10(), 18.0)]);
        assert_eq!(c.infeasible_until, Some(3.0));
        assert_eq!(c.last(), Some(18.0));
    }

    #[test]
    fn at_an_animation_frame_a_curve_ends_there_on_the_whole_runs_axis() {
        let p = |evaluations, objective| Best {
            evaluations,
            objective,
            feasible: true,
        };
        let points = [p(10, 30.0), p(100, 20.0)];
        let c = Curve::of(Algorithm::Ga, &points, 100, 10_000);
        assert_eq!(c.end, 2.0, "the curve stops at the frame's evaluations");
        assert_eq!(c.axis, 4.0, "the axis stays the whole run's");
        let whole = Curve::of(Algorithm::Ga, &points, 10_000, 10_000);
        assert_eq!(whole.end, 4.0);
    }

    #[test]
    fn a_gap_of_a_few_percent_fills_a_good_part_of_the_range() {
        let c = |a, end: f64| Curve {
            algorithm: a,
            steps: vec![(0.0, 40.0), (3.0, end)],
            infeasible_until: None,
            end: 4.0,
            axis: 4.0,
        };
        let curves = [c(Algorithm::Ps, 21.13), c(Algorithm::Ga, 20.0)];
        let Some((lo, hi, clipped)) = y_range(&curves, Some(20.0)) else {
            panic!("a range")
        };
        assert!(clipped, "40 is above the top");
        let gap = (21.13 - 20.0) / (hi - lo);
        assert!(gap > 0.2, "the gap is {gap} of the range");
    }
}
