//! Figures for slides and reports, as SVG (plotters): a map with the
//! numbered grid, its obstacles, start and target, each solver's path and
//! the exact optimum dashed, with the objective and its terms below.
//!
//! The solvers keep the colours and glyphs of the interactive view (PS
//! cyan `o`, GA yellow `x`, PSO magenta `+`), in shades dark enough for
//! white paper and apart in greyscale.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::geometry::Point;
use crate::map::Map;
use crate::objective::Breakdown;
use crate::solver::Algorithm;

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

fn colour(a: Algorithm) -> RGBColor {
    let (r, g, b) = solver_rgb(a);
    RGBColor(r, g, b)
}

const OBSTACLE: RGBColor = RGBColor(110, 110, 110);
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
}

/// A figure could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("cannot draw the figure: {0}")]
pub struct FigureError(String);

fn fail<E: std::fmt::Display>(e: E) -> FigureError {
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
    let (w, h) = (f.map.width(), f.map.height());
    let cell = (640 / w.max(h)).clamp(4, 56) as u32;
    let lines = f.paths.len() + usize::from(f.optimum.is_some());
    let caption = 12 + 20 * lines as u32;
    let size = (cell * w as u32 + 90, cell * h as u32 + 100 + caption);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(fail)?;
        let (top, bottom) = root.split_vertically(size.1 - caption);
        draw_grid(&top, f, cell)?;
        draw_caption(&bottom, f)?;
        root.present().map_err(fail)?;
    }
    Ok(svg)
}

fn draw_grid(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    f: &PathFigure<'_>,
    cell: u32,
) -> Result<(), FigureError> {
    let map = f.map;
    let (w, h) = (map.width() as f64, map.height() as f64);
    let mut chart = ChartBuilder::on(area)
        .caption(&f.title, ("sans-serif", 18))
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
    let xy = |p: &Point| (p.x, p.y);
    let mark = (cell as f64 * 0.16).clamp(3.0, 7.0) as i32;
    let count = f.paths.len();
    for (k, d) in f.paths.iter().enumerate() {
        let c = colour(d.algorithm);
        let points: Vec<(f64, f64)> = d.breakdown.points.iter().map(xy).collect();
        // Paths that coincide stay visible: the first drawn is the widest.
        // An infeasible path is thin and pale, so that nobody takes it for
        // one the robot could drive (the caption says so too).
        let style = if !d.breakdown.feasible {
            c.mix(0.6).stroke_width(1)
        } else if count == 1 {
            c.stroke_width(3)
        } else {
            c.stroke_width((2 + 5 * (count - 1 - k) / (count - 1).max(1)) as u32)
        };
        chart
            .draw_series(std::iter::once(PathElement::new(points.clone(), style)))
            .map_err(fail)?;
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

fn draw_caption(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    f: &PathFigure<'_>,
) -> Result<(), FigureError> {
    let mut y = 4;
    let line = |text: String, c: &RGBColor, y: i32| {
        area.draw(&Text::new(
            text,
            (16, y),
            ("sans-serif", 14).into_font().color(c),
        ))
        .map_err(fail)
    };
    for d in &f.paths {
        let a = d.algorithm;
        let text = format!("{} {}: {}", solver_glyph(a), a.label(), terms(d.breakdown));
        line(text, &colour(a), y)?;
        y += 20;
    }
    if let Some(opt) = f.optimum {
        line(format!("- - exact optimum: {}", terms(opt)), &BLACK, y)?;
    }
    Ok(())
}
