//! A search as a GIF: each solver's run recorded iteration by iteration
//! (the observer of `solver`, as the TUI's animation records it), then
//! played on one clock of iterations: the candidates faint, the best path
//! so far bold, its convergence growing against the exact optimum.

use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::encode::GifWriter;
use super::{AnimationError, Area, Gif, GifOptions, Grid, HOLD, caption, grid_of};
use crate::figure::{self, FigureError, PathFigure};
use crate::map::Map;
use crate::objective::{Segments, decode_path};
use crate::optimum::{self, OptimumError};
use crate::planning;
use crate::solver::{Algorithm, Candidates, Iteration, RunConfig};

/// Frames of a search at most: a longer run moves on more than one
/// iteration a frame.
pub const SEARCH_FRAMES: usize = 80;

/// The share of a search panel's height that its convergence chart takes.
const CHART_SHARE: f64 = 0.28;
/// The height of a search panel's caption, in pixels.
const CAPTION: u32 = 30;

/// The objective range of a convergence chart: from the optimum (or the
/// best value) to where the best so far stood a tenth into the run, so
/// that the approach to the optimum fills the chart (the first values of
/// a run are often far above it).
fn y_range(feasible: &[(f64, f64)], optimum: Option<f64>) -> (f64, f64) {
    let lo = (feasible.iter().map(|p| p.1))
        .chain(optimum)
        .fold(f64::INFINITY, f64::min);
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let early = feasible.get(feasible.len() / 10).map_or(lo, |p| p.1);
    let span = (early - lo).max(lo.abs() * 0.02).max(1e-3);
    (lo - span * 0.1, lo + span * 1.5)
}

/// One recorded iteration.
struct Step {
    iteration: usize,
    best: Vec<f64>,
    objective: f64,
    feasible: bool,
    /// The decision vectors the solver looked at in it.
    candidates: Vec<Vec<f64>>,
}

/// One solver's run, recorded.
struct Searched {
    algorithm: Algorithm,
    steps: Vec<Step>,
}

fn candidates_of(c: &Candidates<'_>) -> Vec<Vec<f64>> {
    match c {
        Candidates::Poll { center, points, .. } => std::iter::once(center.to_vec())
            .chain(points.iter().cloned())
            .collect(),
        Candidates::Population(p) | Candidates::Swarm { positions: p, .. } => p.to_vec(),
    }
}

fn search_of(map: &Map, a: Algorithm, config: &RunConfig) -> Result<Searched, AnimationError> {
    let mut steps = Vec::new();
    let mut observer = |it: &Iteration<'_>| {
        steps.push(Step {
            iteration: it.iteration,
            best: it.best.to_vec(),
            objective: it.best_cost.objective,
            feasible: it.best_cost.feasible(),
            candidates: candidates_of(&it.candidates),
        });
    };
    let run = planning::plan(map, a, config, &mut observer);
    if run.out_of_time() {
        return Err(AnimationError::OutOfTime("the search"));
    }
    Ok(Searched {
        algorithm: a,
        steps,
    })
}

/// The newest recorded step of `s` at the clock's iteration `k` (its
/// first before it recorded one, its last once its run is over).
fn step_at(s: &Searched, k: usize) -> Option<&Step> {
    let n = s.steps.partition_point(|st| st.iteration <= k);
    s.steps.get(n.saturating_sub(1))
}

/// Each of `algorithms` searching `map` with the seed of `config` (a
/// panel each, side by side), at most [`SEARCH_FRAMES`] frames, as a GIF.
pub fn search_gif(
    map: &Map,
    algorithms: &[Algorithm],
    config: &RunConfig,
    options: &GifOptions,
) -> Result<Gif, AnimationError> {
    options.check()?;
    let map = &*planning::resolved(map);
    let runs = algorithms
        .iter()
        .map(|&a| search_of(map, a, config))
        .collect::<Result<Vec<_>, _>>()?;
    let optimum = match optimum::exact_with(map, Segments::of(map), config) {
        Ok(found) => found.map(|o| o.breakdown.objective),
        Err(OptimumError::TimeLimit) => return Err(AnimationError::OutOfTime("the exact optimum")),
        // Not defined here (continuous mode, a large map): no line.
        Err(_) => None,
    };
    let first = (runs.iter())
        .filter_map(|r| r.steps.first().map(|s| s.iteration))
        .min()
        .unwrap_or(0);
    let last = (runs.iter())
        .filter_map(|r| r.steps.last().map(|s| s.iteration))
        .max()
        .unwrap_or(0);
    let frames = (last - first + 1).clamp(1, SEARCH_FRAMES);
    let mut gif = GifWriter::new(options.size, options.delay())?;
    let mut grids = Vec::new();
    for j in 0..frames {
        let k = first + (j * (last - first)).div_ceil((frames - 1).max(1));
        let (rgb, g) = super::render(options.size, |root| {
            let areas = super::panels(root, runs.len());
            let mut g = Vec::new();
            for (s, area) in runs.iter().zip(&areas) {
                let panel = Panel {
                    map,
                    run: s,
                    clock: k,
                    last,
                    optimum,
                    seed: config.seed,
                };
                g.push(panel.draw(area)?);
            }
            Ok(g)
        })?;
        if j == 0 {
            grids = g;
        }
        gif.push(&rgb)?;
    }
    let (bytes, frames) = gif.finish(HOLD)?;
    Ok(Gif {
        bytes,
        frames,
        delay: options.delay(),
        grids,
    })
}

/// One solver's panel at one iteration of the clock.
struct Panel<'a> {
    map: &'a Map,
    run: &'a Searched,
    clock: usize,
    /// The clock's last iteration (the chart's right end).
    last: usize,
    optimum: Option<f64>,
    seed: u64,
}

impl Panel<'_> {
    fn draw(&self, area: &Area<'_>) -> Result<Grid, FigureError> {
        let a = self.run.algorithm;
        let c = figure::colour(a);
        let (_, h) = area.dim_in_pixel();
        let chart_h = (f64::from(h) * CHART_SHARE) as u32;
        let (top, rest) = area.split_vertically(h.saturating_sub(chart_h + CAPTION));
        let (words, plot) = rest.split_vertically(CAPTION);
        let (top, cell) = super::square(&top, self.map);
        let fig = PathFigure {
            map: self.map,
            title: format!("{} search, seed {}", super::short(a), self.seed),
            paths: Vec::new(),
            optimum: None,
            numbers: false,
            trails: Vec::new(),
        };
        let mut chart = figure::map_chart(&top, &fig, cell)?;
        let step = step_at(self.run, self.clock);
        if let Some(st) = step {
            let faint = c.mix(0.3).stroke_width(1);
            chart
                .draw_series(st.candidates.iter().map(|z| {
                    let pts: Vec<(f64, f64)> = decode_path(self.map, z)
                        .iter()
                        .map(|p| (p.x, p.y))
                        .collect();
                    PathElement::new(pts, faint)
                }))
                .map_err(figure::fail)?;
            let best: Vec<(f64, f64)> = decode_path(self.map, &st.best)
                .iter()
                .map(|p| (p.x, p.y))
                .collect();
            let style = if st.feasible {
                c.stroke_width(4)
            } else {
                c.mix(0.7).stroke_width(2)
            };
            chart
                .draw_series(std::iter::once(PathElement::new(best, style)))
                .map_err(figure::fail)?;
        }
        figure::draw_ends(&mut chart, self.map, cell.max(24))?;
        let grid = grid_of(&chart, self.map);
        let text = match step {
            Some(st) => format!(
                "{} {}: iteration {}, best {:.4}{}",
                figure::solver_glyph(a),
                super::short(a),
                st.iteration,
                st.objective,
                if st.feasible { "" } else { " (infeasible)" }
            ),
            None => format!(
                "{} {}: no iteration recorded",
                figure::solver_glyph(a),
                super::short(a)
            ),
        };
        caption(&words, &[(text, c)])?;
        self.convergence(&plot)?;
        Ok(grid)
    }

    /// The best feasible objective against iterations, up to the clock,
    /// and the exact optimum dashed.
    fn convergence(&self, area: &Area<'_>) -> Result<(), FigureError> {
        let c = figure::colour(self.run.algorithm);
        let feasible: Vec<(f64, f64)> = (self.run.steps.iter())
            .filter(|s| s.feasible && s.objective.is_finite())
            .map(|s| (s.iteration as f64, s.objective))
            .collect();
        let (lo, hi) = y_range(&feasible, self.optimum);
        let x_max = (self.last as f64).max(1.0);
        let mut chart = ChartBuilder::on(area)
            .margin(6)
            .margin_left(14)
            .x_label_area_size(34)
            .y_label_area_size(54)
            .build_cartesian_2d(0.0..x_max, lo..hi)
            .map_err(figure::fail)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .disable_y_mesh()
            .x_labels(5)
            .y_labels(4)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.3}"))
            .label_style(("sans-serif", 12))
            .x_desc("iteration")
            .draw()
            .map_err(figure::fail)?;
        if let Some(opt) = self.optimum {
            chart
                .draw_series(std::iter::once(DashedPathElement::new(
                    vec![(0.0, opt), (x_max, opt)],
                    6,
                    4,
                    BLACK.stroke_width(1),
                )))
                .map_err(figure::fail)?;
        }
        // Values above the chart are drawn at its top edge.
        let shown: Vec<(f64, f64)> = feasible
            .into_iter()
            .filter(|p| p.0 <= self.clock as f64)
            .map(|(x, y)| (x, y.min(hi)))
            .collect();
        // A step curve: the best so far holds until it improves.
        let mut curve = Vec::with_capacity(shown.len() * 2 + 1);
        for (i, &(x, y)) in shown.iter().enumerate() {
            if i > 0 {
                curve.push((x, shown[i - 1].1));
            }
            curve.push((x, y));
        }
        if let Some(&(_, y)) = shown.last() {
            curve.push((self.clock as f64, y));
        }
        chart
            .draw_series(std::iter::once(PathElement::new(curve, c.stroke_width(2))))
            .map_err(figure::fail)?;
        Ok(())
    }
}
