//! Figures for slides and reports, as SVG (plotters): a map with the
//! numbered grid, its obstacles, start and target, each solver's path and
//! the exact optimum dashed, with the objective and its terms below.
//!
//! The solvers keep the colours and glyphs of the interactive view (PS
//! cyan `o`, GA yellow `x`, PSO magenta `+`), in shades dark enough for
//! white paper and apart in greyscale.

use std::sync::Once;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::geometry::Point;
use crate::map::Map;
use crate::objective::Breakdown;
use crate::solver::Algorithm;
use crate::text::escape_display;

/// A solver's colour in figures, as (red, green, blue).
pub fn solver_rgb(a: Algorithm) -> (u8, u8, u8) {
    match a {
        // Greyscale (0.299 R + 0.587 G + 0.114 B): 94, 150, 72.
        Algorithm::Ps => (0, 130, 160),
        Algorithm::Ga => (205, 145, 0),
        Algorithm::Pso => (185, 0, 160),
    }
}

/// The glyph of a solver's waypoints, as in the interactive view.
pub fn solver_glyph(a: Algorithm) -> char {
    match a {
        Algorithm::Ps => 'o',
        Algorithm::Ga => 'x',
        Algorithm::Pso => '+',
    }
}

pub(crate) fn colour(a: Algorithm) -> RGBColor {
    let (r, g, b) = solver_rgb(a);
    RGBColor(r, g, b)
}

/// The font of every figure, shipped with the program (DejaVu Sans, under
/// its free license: `assets/fonts/DejaVuSans-LICENSE`), so that bitmaps
/// draw their text on a machine with no fonts installed.
static FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// Register the shipped font as plotters' `sans-serif` and `monospace`
/// (once; every figure function calls it before it draws).
pub fn register_fonts() {
    static DONE: Once = Once::new();
    DONE.call_once(|| {
        for family in ["sans-serif", "monospace"] {
            // The font is the one compiled in: it parses.
            let _ = plotters::style::register_font(family, FontStyle::Normal, FONT);
        }
    });
}

/// The chart a map is drawn on: cells in map units, y up.
pub(crate) type MapChart<'a, DB> =
    ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

pub(crate) const OBSTACLE: RGBColor = RGBColor(110, 110, 110);
const GRID: RGBColor = RGBColor(215, 215, 215);
const NUMBER: RGBColor = RGBColor(150, 150, 150);

/// A path to draw: whose it is and its breakdown (its points and terms).
#[derive(Clone, Copy, Debug)]
pub struct Drawn<'a> {
    pub algorithm: Algorithm,
    pub breakdown: &'a Breakdown,
}

/// What a path figure shows.
#[derive(Clone, Debug)]
pub struct PathFigure<'a> {
    pub map: &'a Map,
    /// The title above the grid.
    pub title: String,
    pub paths: Vec<Drawn<'a>>,
    /// The exact optimum, drawn dashed.
    pub optimum: Option<&'a Breakdown>,
    /// The paper's cell numbers in the corner of each cell.
    pub numbers: bool,
    /// Paths a robot travelled (drives), drawn over the plans.
    pub trails: Vec<Trail>,
}

/// The path a robot travelled in a drive, and where it replanned.
#[derive(Clone, Debug, PartialEq)]
pub struct Trail {
    pub algorithm: Algorithm,
    pub points: Vec<Point>,
    /// Where the robot was when it took a new plan.
    pub replans: Vec<Point>,
    /// The caption's line for it.
    pub caption: String,
}

/// A figure could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("cannot draw the figure: {0}")]
pub struct FigureError(String);

pub(crate) fn fail<E: std::fmt::Display>(e: E) -> FigureError {
    FigureError(e.to_string())
}

/// The terms of a breakdown in one line.
pub fn terms(b: &Breakdown) -> String {
    format!(
        "objective {:.4} (length {:.3}, smoothness {:.3}, safety {:.3}{})",
        b.objective,
        b.length,
        b.smoothness,
        b.safety,
        if b.feasible { "" } else { ", infeasible" }
    )
}

/// The figure as an SVG document.
pub fn path_svg(f: &PathFigure<'_>) -> Result<String, FigureError> {
    panels_svg(std::slice::from_ref(f))
}

/// Figures side by side in one SVG document (the initial and modified
/// environments, say), each with its own caption.
pub fn panels_svg(figures: &[PathFigure<'_>]) -> Result<String, FigureError> {
    register_fonts();
    let sizes: Vec<((u32, u32), u32, u32)> = figures.iter().map(panel_size).collect();
    let width = sizes.iter().map(|s| s.0.0).sum::<u32>().max(1);
    let height = sizes.iter().map(|s| s.0.1).max().unwrap_or(1);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(fail)?;
        let mut left = 0;
        for (f, &((w, _), cell, caption)) in figures.iter().zip(&sizes) {
            let area = root.margin(0, 0, left, 0);
            let area = area.shrink((0, 0), (w, height));
            let (top, bottom) = area.split_vertically(height - caption);
            draw_grid(&top, f, cell)?;
            draw_caption(&bottom, f)?;
            left += w as i32;
        }
        root.present().map_err(fail)?;
    }
    Ok(svg)
}

/// A panel's size in pixels, its cell size and its caption's height.
fn panel_size(f: &PathFigure<'_>) -> ((u32, u32), u32, u32) {
    let (w, h) = (f.map.width(), f.map.height());
    let cell = (640 / w.max(h)).clamp(4, 56) as u32;
    let width = (cell * w as u32 + 90).max(560);
    let lines = caption_lines(f, width).len();
    let caption = 12 + 20 * lines as u32;
    ((width, cell * h as u32 + 100 + caption), cell, caption)
}

/// Characters of the caption's font that fit in `width` pixels with the
/// caption's margins: the SVG draws the 14-point font at 11.3 px, and a
/// sans-serif character of digits and lower case is about 0.55 of that on
/// average (6.2 px).
fn caption_chars(width: u32) -> usize {
    (width.saturating_sub(32) * 10 / 62).max(20) as usize
}

/// `text` in lines of at most `chars` characters, broken between words;
/// the lines after the first indented.
fn wrap_caption(text: &str, chars: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let used = line.chars().count();
        if used > 0 && used + 1 + word.chars().count() > chars {
            lines.push(std::mem::take(&mut line));
            line.push_str("    ");
        }
        if !line.is_empty() && !line.ends_with("    ") {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.trim().is_empty() {
        lines.push(line);
    }
    lines
}

/// The caption's lines and their colours: a line a solver's path, a drive's
/// trail and the optimum, each wrapped to the panel's `width`.
fn caption_lines(f: &PathFigure<'_>, width: u32) -> Vec<(String, RGBColor)> {
    let chars = caption_chars(width);
    let mut out = Vec::new();
    for d in &f.paths {
        let a = d.algorithm;
        let text = if d.breakdown.feasible {
            format!("{} {}: {}", solver_glyph(a), a.label(), terms(d.breakdown))
        } else {
            format!(
                "{} {}: no feasible path found (dashed: the best path crosses an obstacle; {})",
                solver_glyph(a),
                a.label(),
                terms(d.breakdown)
            )
        };
        out.extend(
            wrap_caption(&text, chars)
                .into_iter()
                .map(|l| (l, colour(a))),
        );
    }
    for t in &f.trails {
        let c = colour(t.algorithm);
        out.extend(wrap_caption(&t.caption, chars).into_iter().map(|l| (l, c)));
    }
    if let Some(opt) = f.optimum {
        let text = format!("- - exact optimum: {}", terms(opt));
        out.extend(wrap_caption(&text, chars).into_iter().map(|l| (l, BLACK)));
    }
    out
}

fn draw_grid<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    f: &PathFigure<'_>,
    cell: u32,
) -> Result<(), FigureError> {
    let mut chart = map_chart(area, f, cell)?;
    draw_paths(&mut chart, f, cell)
}

/// The map of `f` on `area` with `cell` pixels a cell: its title, axes,
/// obstacles, grid, cell numbers, start and target; the chart to draw
/// paths on. The SVG figures and the GIF frames share it.
pub(crate) fn map_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    f: &PathFigure<'_>,
    cell: u32,
) -> Result<MapChart<'a, DB>, FigureError> {
    let map = f.map;
    let (w, h) = (map.width() as f64, map.height() as f64);
    let mut chart = ChartBuilder::on(area)
        .caption(escape_display(&f.title), ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(45)
        .build_cartesian_2d(0.0..w, 0.0..h)
        .map_err(fail)?;
    let ticks = |n: usize| if n <= 16 { n + 1 } else { 9 };
    chart
        .configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .x_labels(ticks(map.width()))
        .y_labels(ticks(map.height()))
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .x_desc("column (x)")
        .y_desc("row (y)")
        .draw()
        .map_err(fail)?;
    // Obstacles, then the grid over them.
    chart
        .draw_series(map.obstacles().map(|c| {
            let (x, y) = (c.col as f64, c.row as f64);
            Rectangle::new([(x, y), (x + 1.0, y + 1.0)], OBSTACLE.filled())
        }))
        .map_err(fail)?;
    let grid = GRID.stroke_width(1);
    for col in 0..=map.width() {
        let x = col as f64;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(x, 0.0), (x, h)],
                grid,
            )))
            .map_err(fail)?;
    }
    for row in 0..=map.height() {
        let y = row as f64;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.0, y), (w, y)],
                grid,
            )))
            .map_err(fail)?;
    }
    if f.numbers && cell >= 14 {
        let size = (cell as f64 * 0.26).clamp(7.0, 12.0);
        let style = ("sans-serif", size).into_font().color(&NUMBER);
        chart
            .draw_series((0..map.cells()).map(|i| {
                let c = map.cell_at(i);
                let at = (c.col as f64 + 0.06, c.row as f64 + 0.94);
                Text::new(map.number(c).to_string(), at, style.clone())
            }))
            .map_err(fail)?;
    }
    draw_ends(&mut chart, map, cell)?;
    Ok(chart)
}

/// S and T at the centres of the start and target cells (the animations
/// draw them again over the robot).
pub(crate) fn draw_ends<DB: DrawingBackend>(
    chart: &mut MapChart<'_, DB>,
    map: &Map,
    cell: u32,
) -> Result<(), FigureError> {
    let ends = ("sans-serif", (cell as f64 * 0.55).max(8.0))
        .into_font()
        .style(FontStyle::Bold)
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Center));
    for (label, c) in [("S", map.start), ("T", map.target)] {
        let p = map.center(c);
        chart
            .draw_series(std::iter::once(Text::new(label, (p.x, p.y), ends.clone())))
            .map_err(fail)?;
    }
    Ok(())
}

/// The paths, trails and optimum of `f` on its map's chart.
fn draw_paths<DB: DrawingBackend>(
    chart: &mut MapChart<'_, DB>,
    f: &PathFigure<'_>,
    cell: u32,
) -> Result<(), FigureError> {
    let xy = |p: &Point| (p.x, p.y);
    let mark = (cell as f64 * 0.16).clamp(3.0, 7.0) as i32;
    let count = f.paths.len();
    for (k, d) in f.paths.iter().enumerate() {
        let c = colour(d.algorithm);
        let points: Vec<(f64, f64)> = d.breakdown.points.iter().map(xy).collect();
        // Paths that coincide stay visible: the first drawn is the widest.
        // An infeasible path is thin, pale and dashed, so that nobody
        // takes it for one the robot could drive (the caption says so too).
        if !d.breakdown.feasible {
            let style = c.mix(0.7).stroke_width(2);
            chart
                .draw_series(std::iter::once(DashedPathElement::new(
                    points.clone(),
                    4,
                    4,
                    style,
                )))
                .map_err(fail)?;
        } else {
            let style = if count == 1 {
                c.stroke_width(3)
            } else {
                c.stroke_width((2 + 5 * (count - 1 - k) / (count - 1).max(1)) as u32)
            };
            chart
                .draw_series(std::iter::once(PathElement::new(points.clone(), style)))
                .map_err(fail)?;
        }
        let waypoints = &points[1..points.len().saturating_sub(1).max(1)];
        let style = c.stroke_width(2);
        match d.algorithm {
            Algorithm::Ps => chart
                .draw_series(waypoints.iter().map(|&p| Circle::new(p, mark, style)))
                .map(|_| ()),
            Algorithm::Ga => chart
                .draw_series(waypoints.iter().map(|&p| Cross::new(p, mark, style)))
                .map(|_| ()),
            Algorithm::Pso => chart
                .draw_series(waypoints.iter().map(|&p| {
                    EmptyElement::at(p)
                        + PathElement::new(vec![(-mark, 0), (mark, 0)], style)
                        + PathElement::new(vec![(0, -mark), (0, mark)], style)
                }))
                .map(|_| ()),
        }
        .map_err(fail)?;
    }
    for t in &f.trails {
        let c = colour(t.algorithm);
        let points: Vec<(f64, f64)> = t.points.iter().map(xy).collect();
        chart
            .draw_series(std::iter::once(PathElement::new(points, c.stroke_width(4))))
            .map_err(fail)?;
        // Replans: a black-ringed square where the robot took a new plan.
        let r = mark + 2;
        chart
            .draw_series(t.replans.iter().map(|p| {
                EmptyElement::at((p.x, p.y))
                    + Rectangle::new([(-r, -r), (r, r)], WHITE.filled())
                    + Rectangle::new([(-r, -r), (r, r)], BLACK.stroke_width(2))
            }))
            .map_err(fail)?;
    }
    // The optimum on top: dashes over a solver's path say it found it.
    if let Some(opt) = f.optimum {
        let points: Vec<(f64, f64)> = opt.points.iter().map(xy).collect();
        chart
            .draw_series(std::iter::once(DashedPathElement::new(
                points,
                7,
                5,
                BLACK.stroke_width(2),
            )))
            .map_err(fail)?;
    }
    Ok(())
}

fn draw_caption<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    f: &PathFigure<'_>,
) -> Result<(), FigureError> {
    let width = area.dim_in_pixel().0;
    let mut y = 4;
    for (text, c) in caption_lines(f, width) {
        area.draw(&Text::new(
            escape_display(&text),
            (16, y),
            ("sans-serif", 14).into_font().color(&c),
        ))
        .map_err(fail)?;
        y += 20;
    }
    Ok(())
}

/// One solver's curve over a sample of runs: at each x, the 10th
/// percentile, the median and the 90th percentile.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    pub algorithm: Algorithm,
    /// (x, low, median, high), x increasing.
    pub points: Vec<(f64, f64, f64, f64)>,
}

/// A chart of curves against evaluations (log scale).
#[derive(Clone, Debug)]
pub struct LineChart<'a> {
    pub title: String,
    pub y_desc: String,
    pub bands: &'a [Band],
    /// The y range drawn; values outside it are drawn at its edge.
    pub y_range: (f64, f64),
    /// A horizontal reference line (the exact optimum) and its label.
    pub reference: Option<(f64, String)>,
    /// The legend in the upper left corner (else the upper right).
    pub legend_left: bool,
}

/// The chart as an SVG document: each band shaded, its median a line in
/// the solver's colour, the reference dashed beneath. (Over 80 lines: the
/// plotters calls of one chart in the order they draw, mesh to legend.)
pub fn line_chart_svg(c: &LineChart<'_>) -> Result<String, FigureError> {
    let x_max = c
        .bands
        .iter()
        .flat_map(|b| b.points.iter().map(|p| p.0))
        .fold(10.0_f64, f64::max);
    let (y0, y1) = c.y_range;
    let clamp = |y: f64| if y.is_nan() { y1 } else { y.clamp(y0, y1) };
    register_fonts();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (720, 440)).into_drawing_area();
        root.fill(&WHITE).map_err(fail)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(escape_display(&c.title), ("sans-serif", 18))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d((1.0..x_max).log_scale(), y0..y1)
            .map_err(fail)?;
        chart
            .configure_mesh()
            .light_line_style(GRID.mix(0.5))
            .x_desc("evaluations (log scale)")
            .y_desc(&c.y_desc)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .map_err(fail)?;
        if let Some((y, label)) = &c.reference {
            chart
                .draw_series(std::iter::once(DashedPathElement::new(
                    vec![(1.0, *y), (x_max, *y)],
                    7,
                    5,
                    BLACK.stroke_width(1),
                )))
                .map_err(fail)?
                .label(label.as_str())
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK));
        }
        for b in c.bands {
            let col = colour(b.algorithm);
            let mut outline: Vec<(f64, f64)> = b.points.iter().map(|p| (p.0, clamp(p.1))).collect();
            outline.extend(b.points.iter().rev().map(|p| (p.0, clamp(p.3))));
            chart
                .draw_series(std::iter::once(Polygon::new(
                    outline,
                    col.mix(0.18).filled(),
                )))
                .map_err(fail)?;
        }
        for b in c.bands {
            let col = colour(b.algorithm);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    b.points
                        .iter()
                        .map(|p| (p.0, clamp(p.2)))
                        .collect::<Vec<_>>(),
                    col.stroke_width(2),
                )))
                .map_err(fail)?
                .label(format!(
                    "{} {}",
                    solver_glyph(b.algorithm),
                    b.algorithm.label()
                ))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(if c.legend_left {
                SeriesLabelPosition::UpperLeft
            } else {
                SeriesLabelPosition::UpperRight
            })
            .background_style(WHITE.mix(0.85))
            .border_style(GRID)
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(fail)?;
        root.present().map_err(fail)?;
    }
    Ok(svg)
}
