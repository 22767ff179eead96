//! Drawing: the layout, then one widget a file. A widget takes the parts
//! it draws (a [`Scene`] for the grids and what reads them), never the app;
//! `app/draw.rs` puts them on the screen.

use ratatui::layout::Rect;

use evopath_engine::map::Map;
use evopath_engine::solver::Algorithm;

use super::animation::Animation;
use super::drive::Robots;
use super::editor::Editor;
use super::occupancy::Occupancy;
use super::planning::{Planning, SolverAnswer};
use super::theme::Theme;
use super::viewport::Viewport;
use super::worker::AnimationFrame;

pub mod chart;
pub mod dialog;
pub mod drives;
pub mod grid;
pub mod help;
pub mod keybar;
pub mod layout;
pub mod legend;
pub mod minimap;
pub mod pane;
pub mod params;
pub mod picker;
pub mod readout;
pub mod status;
pub mod title;
pub mod too_small;

/// What the grids show and the status line reads: the map (and its
/// obstacles at every zoom), the solvers' answers, the animation's frame,
/// the robots, the cursor and gestures of the editor and how the viewport
/// shows the map.
#[derive(Clone, Copy)]
pub struct Scene<'a> {
    pub map: &'a Map,
    pub planning: &'a Planning,
    pub animation: &'a Animation,
    /// The robots, while the drive is on.
    pub robots: Option<&'a Robots>,
    pub editor: &'a Editor,
    pub viewport: &'a Viewport,
    /// The map's obstacles at every zoom.
    pub overview: &'a Occupancy,
    pub theme: Theme,
}

impl<'a> Scene<'a> {
    pub fn answer(&self, a: Algorithm) -> &'a SolverAnswer {
        self.planning.answer(a)
    }

    /// `a`'s animation frame on screen, while the animation is on.
    pub fn frame_of(&self, a: Algorithm) -> Option<&'a AnimationFrame> {
        self.animation.frame_of(self.planning, a)
    }
}

/// A box of at most `w` x `h` centred in `area`.
pub fn centred(area: Rect, w: u16, h: u16) -> Rect {
    let w = w.min(area.width);
    let h = h.min(area.height);
    Rect::new(
        area.x + (area.width - w) / 2,
        area.y + (area.height - h) / 2,
        w,
        h,
    )
}

/// A box of at most `w` x `h` at the right edge of `area`, centred
/// vertically.
pub fn right(area: Rect, w: u16, h: u16) -> Rect {
    let c = centred(area, w, h);
    Rect::new(area.right() - c.width, c.y, c.width, c.height)
}

/// The help page's box in `body`.
pub fn help_area(body: Rect) -> Rect {
    centred(body, 100, 60)
}

/// The body under the title and over the status line and key bar.
pub fn body(area: Rect) -> Rect {
    Rect::new(
        area.x,
        area.y + 1,
        area.width,
        area.height.saturating_sub(3),
    )
}
