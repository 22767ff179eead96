//! A drive as a GIF: each solver's drive run to its end, then one frame
//! per tick with a panel per solver (a drive that ended earlier stays on
//! its last tick).

use std::sync::Arc;

use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::encode::GifWriter;
use super::{AnimationError, Area, Gif, GifOptions, Grid, HOLD, caption, grid_of, plural};
use crate::drive::{Drive, End, Method};
use crate::figure::{self, FigureError, PathFigure};
use crate::geometry::Point;
use crate::map::Map;
use crate::solver::{Algorithm, RunConfig};

/// The height of a drive panel's caption, in pixels.
const CAPTION: u32 = 64;

/// What one tick of a drive leaves to draw.
struct Tick {
    /// The tick's number (as `drive` numbers them, from 0).
    tick: u32,
    /// The world after the tick, with the map's own start (the drive's
    /// world has its start at the robot): shared by the ticks that left
    /// the obstacles alone.
    world: Arc<Map>,
    robot: Point,
    /// How many points of the drive's travelled path it has reached.
    travelled: usize,
    rest: Vec<Point>,
    previous: Option<Vec<Point>>,
    length: f64,
    replans: usize,
    waiting: bool,
    arrived: bool,
}

/// One solver's drive, tick by tick.
struct Driven {
    algorithm: Algorithm,
    ticks: Vec<Tick>,
    travelled: Vec<Point>,
}

fn drive_of(map: &Map, a: Algorithm, config: &RunConfig) -> Result<Driven, AnimationError> {
    let mut drive = Drive::new(map, Method::Solver(a), config.clone())?;
    let mut ticks: Vec<Tick> = Vec::new();
    while let Some(t) = drive.step() {
        let world = match ticks.last() {
            Some(last) if !t.changed => last.world.clone(),
            _ => {
                let mut w = drive.world().clone();
                w.start = map.start;
                Arc::new(w)
            }
        };
        ticks.push(Tick {
            tick: t.tick,
            world,
            robot: t.robot,
            travelled: drive.travelled().len(),
            rest: drive.rest(),
            previous: drive.previous_plan().map(<[Point]>::to_vec),
            length: drive.length(),
            replans: drive.replannings().iter().filter(|r| r.tick > 0).count(),
            waiting: t.waited,
            arrived: t.arrived,
        });
    }
    if matches!(drive.end(), Some(End::TimeLimit | End::Cancelled)) {
        return Err(AnimationError::OutOfTime("the drive"));
    }
    Ok(Driven {
        algorithm: a,
        ticks,
        travelled: drive.travelled().to_vec(),
    })
}

/// `map`'s drive by each of `algorithms` (a panel each, side by side) with
/// the seed of `config`, one frame per tick, as a GIF.
pub fn drive_gif(
    map: &Map,
    algorithms: &[Algorithm],
    config: &RunConfig,
    options: &GifOptions,
) -> Result<Gif, AnimationError> {
    options.check()?;
    let drives = algorithms
        .iter()
        .map(|&a| drive_of(map, a, config))
        .collect::<Result<Vec<_>, _>>()?;
    let frames = drives.iter().map(|d| d.ticks.len()).max().unwrap_or(0);
    if frames == 0 {
        return Err(AnimationError::Empty("the drive ran no tick"));
    }
    let mut gif = GifWriter::new(options.size, options.delay())?;
    let mut grids = Vec::new();
    for k in 0..frames {
        let (rgb, g) = super::render(options.size, |root| {
            let areas = super::panels(root, drives.len());
            let mut g = Vec::new();
            for (d, area) in drives.iter().zip(&areas) {
                let t = &d.ticks[k.min(d.ticks.len().saturating_sub(1))];
                g.push(draw_panel(area, d, t, config.seed)?);
            }
            Ok(g)
        })?;
        if k == 0 {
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

/// One solver's panel at one tick.
fn draw_panel(area: &Area<'_>, d: &Driven, t: &Tick, seed: u64) -> Result<Grid, FigureError> {
    let a = d.algorithm;
    let c = figure::colour(a);
    // The grid with its caption below, in the middle of the panel.
    let (_, h) = area.dim_in_pixel();
    let (top, _) = area.split_vertically(h.saturating_sub(CAPTION));
    let used = super::square(&top, &t.world).0.dim_in_pixel().1 + CAPTION;
    let offset = (h.saturating_sub(used) / 2) as i32;
    let area = area.margin(offset, 0, 0, 0);
    let (top, cell) = super::square(&top.margin(offset, 0, 0, 0), &t.world);
    let below = area.margin(top.dim_in_pixel().1 as i32, 0, 0, 0);
    let fig = PathFigure {
        map: &t.world,
        title: format!("{} drive, seed {seed}", super::short(a)),
        paths: Vec::new(),
        optimum: None,
        numbers: false,
        trails: Vec::new(),
    };
    let mut chart = figure::map_chart(&top, &fig, cell)?;
    let xy = |p: &Point| (p.x, p.y);
    if let Some(previous) = &t.previous {
        chart
            .draw_series(std::iter::once(DashedPathElement::new(
                previous.iter().map(xy).collect::<Vec<_>>(),
                5,
                4,
                c.mix(0.3).stroke_width(2),
            )))
            .map_err(figure::fail)?;
    }
    chart
        .draw_series(std::iter::once(PathElement::new(
            t.rest.iter().map(xy).collect::<Vec<_>>(),
            c.mix(0.7).stroke_width(2),
        )))
        .map_err(figure::fail)?;
    let mut trail: Vec<(f64, f64)> = d.travelled[..t.travelled].iter().map(xy).collect();
    trail.push(xy(&t.robot));
    chart
        .draw_series(std::iter::once(PathElement::new(trail, c.stroke_width(4))))
        .map_err(figure::fail)?;
    let r = ((cell as f64) * 0.36).max(3.0) as i32;
    chart
        .draw_series(std::iter::once(Circle::new(
            xy(&t.robot),
            r,
            c.stroke_width(3),
        )))
        .map_err(figure::fail)?;
    // S and T over the robot and the paths, in the cells they name.
    figure::draw_ends(&mut chart, &t.world, cell.max(24))?;
    let grid = grid_of(&chart, &t.world);
    let state = if t.arrived {
        format!("arrived at tick {}", t.tick)
    } else if t.waiting {
        "waiting: the plan is blocked".to_string()
    } else {
        "on its way".to_string()
    };
    let lines = [
        (
            format!(
                "{} {}: tick {}",
                figure::solver_glyph(a),
                super::short(a),
                t.tick
            ),
            c,
        ),
        (
            format!("travelled {:.3}, {}", t.length, plural(t.replans, "replan")),
            BLACK,
        ),
        (state, BLACK),
    ];
    caption(&below, &lines)?;
    Ok(grid)
}
