//! Animations for slides and course pages: a drive or a search as an
//! animated GIF. The frames are drawn by the figures' own code (the map,
//! its grid, obstacles, start and target of `figure`), on plotters' bitmap
//! backend with the shipped font, so that they look like the report's SVGs
//! and need no font on the machine.
//!
//! - A drive ([`drive_gif`]): per solver a panel (side by side), one frame
//!   per tick: the obstacles where they are at that tick, the robot, the
//!   path travelled, the rest of the current plan and the previous plan
//!   dimmed; a caption with the tick, the length travelled and the replans.
//! - A search ([`search_gif`]): per solver a panel with the candidates of
//!   an iteration as faint paths, the best path so far bold, and its
//!   convergence growing frame by frame against the exact optimum.
//!
//! The last frame is held for a second.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::drive::DriveError;
use crate::figure::{self, FigureError, MapChart};
use crate::geometry::Point;
use crate::map::Map;

mod driving;
mod encode;
mod searching;

pub use driving::drive_gif;
pub use searching::{SEARCH_FRAMES, search_gif};

/// The smallest and largest `--size`, in pixels.
pub const MIN_SIZE: (u32, u32) = (200, 150);
pub const MAX_SIDE: u32 = 4000;
/// Frames a second at most (a GIF's delay is in hundredths of a second;
/// viewers slow anything under two down).
pub const MAX_FPS: u32 = 50;
/// How long the last frame stays, in hundredths of a second.
pub const HOLD: u16 = 100;

/// The size of a GIF with `panels` panels side by side when none is given.
pub fn default_size(panels: usize) -> (u32, u32) {
    if panels <= 1 { (800, 600) } else { (1200, 500) }
}

/// What a GIF is made with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GifOptions {
    /// Width and height in pixels.
    pub size: (u32, u32),
    pub fps: u32,
}

impl GifOptions {
    /// The delay of a frame, in hundredths of a second.
    pub fn delay(&self) -> u16 {
        (100 / self.fps.max(1)).max(2) as u16
    }

    fn check(&self) -> Result<(), AnimationError> {
        let (w, h) = self.size;
        if w < MIN_SIZE.0 || h < MIN_SIZE.1 || w > MAX_SIDE || h > MAX_SIDE {
            return Err(AnimationError::Size(format!(
                "the size must be from {}x{} to {MAX_SIDE}x{MAX_SIDE} pixels, got {w}x{h}",
                MIN_SIZE.0, MIN_SIZE.1
            )));
        }
        if !(1..=MAX_FPS).contains(&self.fps) {
            return Err(AnimationError::Size(format!(
                "the frames a second must be in 1..={MAX_FPS}, got {}",
                self.fps
            )));
        }
        Ok(())
    }
}

/// An animated GIF and what it holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Gif {
    pub bytes: Vec<u8>,
    pub frames: usize,
    /// Each frame's delay but the last's, in hundredths of a second.
    pub delay: u16,
    /// Where each panel's grid is in the frames.
    pub grids: Vec<Grid>,
}

/// Where a map's grid lies in a frame, in pixels: its outer edges (left
/// and top included, right and bottom at the last pixel), and its size in
/// cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Grid {
    pub left: i32,
    pub top: i32,
    pub right: i32,
    pub bottom: i32,
    pub width: usize,
    pub height: usize,
}

impl Grid {
    /// The pixel of a point of the map (cells in map units, y up).
    pub fn pixel(&self, p: Point) -> (i32, i32) {
        let fx = p.x / self.width as f64;
        let fy = p.y / self.height as f64;
        (
            self.left + (fx * f64::from(self.right - self.left)).round() as i32,
            self.bottom - (fy * f64::from(self.bottom - self.top)).round() as i32,
        )
    }
}

/// Why an animation could not be made.
#[derive(Debug, thiserror::Error)]
pub enum AnimationError {
    #[error(transparent)]
    Figure(#[from] FigureError),
    #[error(transparent)]
    Drive(#[from] DriveError),
    #[error("{0} did not finish within the time limit")]
    OutOfTime(&'static str),
    #[error("cannot encode the GIF: {0}")]
    Encode(String),
    #[error("{0}")]
    Size(String),
    /// Nothing to animate.
    #[error("nothing to animate: {0}")]
    Empty(&'static str),
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Draw one frame of `size` with `draw` (on a white page); its RGB pixels
/// and what `draw` returned.
fn render<T>(
    size: (u32, u32),
    draw: impl FnOnce(&Area<'_>) -> Result<T, FigureError>,
) -> Result<(Vec<u8>, T), FigureError> {
    figure::register_fonts();
    let mut rgb = vec![255u8; size.0 as usize * size.1 as usize * 3];
    let out = {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        let out = draw(&root)?;
        root.present().map_err(figure::fail)?;
        out
    };
    Ok((rgb, out))
}

/// The panels of a frame: `n` side by side.
fn panels<'a>(root: &Area<'a>, n: usize) -> Vec<Area<'a>> {
    root.split_evenly((1, n.max(1)))
}

/// The part of `area` where `map`'s chart has square cells (centred
/// across, at the top) and the size of a cell in pixels.
fn square<'a>(area: &Area<'a>, map: &Map) -> (Area<'a>, u32) {
    // The chart's margins (12), axis labels (45 left, 40 below) and title.
    let (aw, ah) = area.dim_in_pixel();
    let (extra_w, extra_h) = (12 * 2 + 45, 12 * 2 + 40 + 30);
    let (w, h) = (map.width() as u32, map.height() as u32);
    let cell = (aw.saturating_sub(extra_w) / w.max(1))
        .min(ah.saturating_sub(extra_h) / h.max(1))
        .max(1);
    let (cw, ch) = ((cell * w + extra_w).min(aw), (cell * h + extra_h).min(ah));
    let left = (aw - cw) / 2;
    let (right, bottom) = (aw - left - cw, ah - ch);
    (
        area.margin(0, bottom as i32, left as i32, right as i32),
        cell,
    )
}

/// Where the chart's grid lies.
fn grid_of(chart: &MapChart<'_, BitMapBackend<'_>>, map: &Map) -> Grid {
    let (w, h) = (map.width() as f64, map.height() as f64);
    let (left, bottom) = chart.backend_coord(&(0.0, 0.0));
    let (right, top) = chart.backend_coord(&(w, h));
    Grid {
        left,
        top,
        right,
        bottom,
        width: map.width(),
        height: map.height(),
    }
}

/// Lines of text from the top left of `area`, each in its colour, cut at
/// the area's right edge.
fn caption(area: &Area<'_>, lines: &[(String, RGBColor)]) -> Result<(), FigureError> {
    let mut y = 4;
    // About 7 pixels a character of the 15-pixel font, on average.
    let chars = (area.dim_in_pixel().0.saturating_sub(20) / 7).max(8) as usize;
    for (text, c) in lines {
        let text: String = if text.chars().count() > chars {
            text.chars()
                .take(chars - 1)
                .chain(std::iter::once('…'))
                .collect()
        } else {
            text.clone()
        };
        area.draw(&Text::new(
            text,
            (14, y),
            ("sans-serif", 15).into_font().color(c),
        ))
        .map_err(figure::fail)?;
        y += 19;
    }
    Ok(())
}

/// A solver's short name: PS, GA, PSO.
fn short(a: crate::solver::Algorithm) -> String {
    a.name().to_uppercase()
}

/// "1 replan", "3 replans".
fn plural(n: usize, word: &str) -> String {
    if n == 1 {
        format!("1 {word}")
    } else {
        format!("{n} {word}s")
    }
}
