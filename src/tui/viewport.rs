//! How the map is shown: three panes or one overlaid, the paper's cell
//! numbers, and on a map too large for the panes the zoom and the window
//! (`ui/layout/grid.rs` has the levels). `z` zooms in at the cursor, `Z`
//! out, `f` fits the whole map; `H` `J` `K` `L` (and PgUp, PgDn, Home,
//! End) pan by most of a pane; the wheel zooms at the pointer, a drag with
//! the middle button (or with Ctrl held) pans, a click on the minimap
//! moves the window there, and `F` has the window follow a robot during a
//! drive. The window follows the cursor when it leaves, and a pan takes the
//! cursor along (the app asks, [`Viewport::reveal`] and
//! [`Viewport::window`]).

use evopath_engine::geometry::Point;
use evopath_engine::map::{Cell, Map};
use evopath_engine::solver::Algorithm;

use super::action::{Action, Grab};
use super::component::{EventState, Part, Queue, Request};
use super::keys::{self, Binding};
use super::ui::layout::{Grid, Look, Scale, Screen, View, Window, Zoom, window_in};

#[derive(Default)]
pub struct Viewport {
    look: Look,
    /// The paper's cell numbers are shown.
    numbers: bool,
    /// The better reference path is not drawn in the overlay view.
    reference_hidden: bool,
    /// The robot the window follows during a drive.
    follow: Option<Algorithm>,
    /// Where a pan by dragging last had the pointer.
    grab: Option<(u16, u16)>,
}

/// Cells a character holds across and up at zoom level `level` (half a
/// cell across at level 0).
fn per_char(level: u8) -> (f64, f64) {
    let up = f64::from(1u32 << level.min(30));
    (up / 2.0, up)
}

/// `v` shifted by `by` cells, never below 0.
fn shifted(v: usize, by: i64) -> usize {
    let v = i64::try_from(v).unwrap_or(i64::MAX).saturating_add(by);
    usize::try_from(v.max(0)).unwrap_or(0)
}

impl Viewport {
    pub fn look(&self) -> Look {
        self.look
    }

    pub fn view(&self) -> View {
        self.look.view
    }

    pub fn numbers(&self) -> bool {
        self.numbers
    }

    /// Whether the overlay view draws the better reference path (on maps
    /// too large for the exact search, where there is one).
    pub fn reference(&self) -> bool {
        !self.reference_hidden
    }

    pub fn follows(&self) -> Option<Algorithm> {
        self.follow
    }

    /// The keys of the viewport, from the key table.
    pub fn commands() -> impl Iterator<Item = &'static Binding> {
        keys::commands_of(Part::Viewport)
    }

    /// `v`, `n`, the zoom, the pans and the follow; `screen` is the last
    /// frame's layout, `cursor` the editor's.
    pub fn event(
        &mut self,
        action: Action,
        (map, screen, cursor): (&Map, &Screen, Cell),
        q: &mut Queue,
    ) -> EventState {
        match action {
            Action::ToggleOverlay => {
                self.look.view = match self.look.view {
                    View::Panes => View::Overlay,
                    View::Overlay => View::Panes,
                };
            }
            Action::ToggleNumbers => self.toggle_numbers(map, screen, q),
            Action::ToggleReference => {
                self.reference_hidden = !self.reference_hidden;
                let state = if self.reference_hidden {
                    "hidden"
                } else {
                    "shown"
                };
                q.push(Request::Say(format!(
                    "the reference path is {state} in the overlay view (v)"
                )));
            }
            Action::ZoomIn => self.zoom_by(-1, cursor, screen, q),
            Action::ZoomOut => self.zoom_by(1, cursor, screen, q),
            Action::ZoomAt(at, inward) => {
                self.follow = None;
                self.zoom_by(if inward { -1 } else { 1 }, at, screen, q);
            }
            Action::Fit => {
                self.look.zoom = Zoom::Fit;
                if !screen.zooms.zoomable() {
                    q.push(Request::Say("the whole map is in view".into()));
                }
            }
            Action::Pan(dx, dy) => self.pan(dx, dy, screen, q),
            Action::Grab(g) => self.grab(g, screen),
            Action::Look(at) => {
                self.follow = None;
                self.centre_on(at, screen);
            }
            Action::Follow => self.cycle_follow(screen, q),
            _ => return EventState::NotConsumed,
        }
        EventState::Consumed
    }

    /// `n`: cell numbers on or off, and a word when the cells are too
    /// narrow to show them.
    fn toggle_numbers(&mut self, map: &Map, screen: &Screen, q: &mut Queue) {
        self.numbers = !self.numbers;
        let digits = map.cells().to_string().len();
        let narrow = screen
            .grids
            .first()
            .is_some_and(|g| usize::from(g.cell_width()) < digits);
        if self.numbers && narrow {
            let or = if screen.zooms.zoomable() {
                ", press v or zoom in (z)"
            } else {
                " or press v"
            };
            q.push(Request::Say(format!(
                "cell numbers need cells {digits} columns wide: widen the terminal{or}"
            )));
        }
    }

    /// The first grid of the last frame, if the map was on screen.
    fn grid(screen: &Screen) -> Option<&Grid> {
        screen.grids.first()
    }

    /// The zoom level shown now, by the last frame (at most its fit).
    fn level(&self, screen: &Screen) -> u8 {
        match self.look.zoom {
            Zoom::Fit => screen.zooms.fit,
            Zoom::Level(k) => k.min(screen.zooms.fit),
        }
    }

    /// The window the next frame shows, by the last frame's grid (its
    /// room and the map's size).
    pub fn window(&self, screen: &Screen) -> Option<Window> {
        let g = Self::grid(screen)?;
        if !screen.zooms.zoomable() {
            return Some(g.window);
        }
        let scale = Scale::of_level(self.level(screen));
        Some(window_in(
            g.room,
            scale,
            (g.width, g.height),
            self.look.origin,
        ))
    }

    /// One level closer (`step` -1) or farther (+1), keeping `at` where
    /// it is on screen.
    fn zoom_by(&mut self, step: i8, at: Cell, screen: &Screen, q: &mut Queue) {
        let zooms = screen.zooms;
        if !zooms.zoomable() {
            q.push(Request::Say(
                "the whole map is in view at the closest zoom (a cell of 2 x 1 characters or more)"
                    .into(),
            ));
            return;
        }
        let old = self.level(screen);
        let new = match step {
            -1 if old == 0 => {
                return q.push(Request::Say(
                    "closest zoom: a cell is 2 x 1 characters (Z zooms out, f fits the map)".into(),
                ));
            }
            -1 => old - 1,
            _ if old >= zooms.fit => {
                return q.push(Request::Say("the whole map is in view (z zooms in)".into()));
            }
            _ => old + 1,
        };
        let Some(w) = self.window(screen) else { return };
        let ratio = per_char(new).0 / per_char(old).0;
        let keep = |at: usize, from: usize| {
            let off = (at as f64 - from as f64) * ratio;
            (at as f64 - off).max(0.0) as usize
        };
        self.look.origin = Cell::new(keep(at.col, w.col), keep(at.row, w.row));
        self.look.zoom = if new >= zooms.fit {
            Zoom::Fit
        } else {
            Zoom::Level(new)
        };
        self.settle(screen);
    }

    /// Keep the stored origin where the layout will put the window, so
    /// that a pan back moves at once.
    fn settle(&mut self, screen: &Screen) {
        if let Some(w) = self.window(screen) {
            self.look.origin = Cell::new(w.col, w.row);
        }
    }

    /// `H` `J` `K` `L`: three quarters of the window that way.
    fn pan(&mut self, dx: i8, dy: i8, screen: &Screen, q: &mut Queue) {
        let Some(w) = self.window(screen).filter(|_| screen.zooms.zoomable()) else {
            return q.push(Request::Say("the whole map is in view".into()));
        };
        let Some(g) = Self::grid(screen) else { return };
        if w.cols >= g.width && w.rows >= g.height {
            return q.push(Request::Say("the whole map is in view (z zooms in)".into()));
        }
        self.follow = None;
        let (sx, sy) = Scale::of_level(self.level(screen)).span();
        let step = |n: usize, s: usize| i64::try_from((n * 3 / 4).max(s) / s * s).unwrap_or(0);
        self.look.origin = Cell::new(
            shifted(w.col, i64::from(dx) * step(w.cols, sx)),
            shifted(w.row, i64::from(dy) * step(w.rows, sy)),
        );
        self.settle(screen);
    }

    /// A drag with the middle button or Ctrl: the map follows the pointer.
    fn grab(&mut self, g: Grab, screen: &Screen) {
        match g {
            Grab::At(x, y) => self.grab = Some((x, y)),
            Grab::Release => self.grab = None,
            Grab::To(x, y) => {
                let (Some((gx, gy)), Some(w)) = (self.grab, self.window(screen)) else {
                    return;
                };
                self.follow = None;
                let (fx, fy) = per_char(self.level(screen));
                let (dx, dy) = (i64::from(x) - i64::from(gx), i64::from(y) - i64::from(gy));
                let cells_x = (dx as f64 * fx).trunc() as i64;
                let cells_y = (dy as f64 * fy).trunc() as i64;
                self.look.origin = Cell::new(shifted(w.col, -cells_x), shifted(w.row, cells_y));
                let used = |cells: i64, f: f64| (cells as f64 / f).round() as i64;
                let x = i64::from(gx) + used(cells_x, fx);
                let y = i64::from(gy) + used(cells_y, fy);
                self.grab = Some((
                    u16::try_from(x.max(0)).unwrap_or(0),
                    u16::try_from(y.max(0)).unwrap_or(0),
                ));
                self.settle(screen);
            }
        }
    }

    /// Put the window's centre on `at` (as near as the map allows).
    fn centre_on(&mut self, at: Cell, screen: &Screen) {
        let Some(w) = self.window(screen) else { return };
        self.look.origin = Cell::new(
            at.col.saturating_sub(w.cols / 2),
            at.row.saturating_sub(w.rows / 2),
        );
        self.settle(screen);
    }

    /// The window follows the cursor when it leaves: the least shift that
    /// brings it back in.
    pub fn reveal(&mut self, cursor: Cell, screen: &Screen) {
        let Some(w) = self.window(screen).filter(|_| screen.zooms.zoomable()) else {
            return;
        };
        if w.contains(cursor) {
            return;
        }
        let (sx, sy) = Scale::of_level(self.level(screen)).span();
        let place = |c: usize, from: usize, n: usize, s: usize| {
            if c < from {
                c
            } else if c >= from + n {
                (c + 1).saturating_sub(n).next_multiple_of(s)
            } else {
                from
            }
        };
        self.look.origin = Cell::new(
            place(cursor.col, w.col, w.cols, sx),
            place(cursor.row, w.row, w.rows, sy),
        );
        self.settle(screen);
    }

    /// `F`: follow PS's robot, then GA's, PSO's, none.
    fn cycle_follow(&mut self, screen: &Screen, q: &mut Queue) {
        self.follow = match self.follow {
            None => Some(Algorithm::Ps),
            Some(Algorithm::Ps) => Some(Algorithm::Ga),
            Some(Algorithm::Ga) => Some(Algorithm::Pso),
            Some(Algorithm::Pso) => None,
        };
        let whole = if screen.zooms.zoomable() && self.level(screen) < screen.zooms.fit {
            ""
        } else {
            " (the whole map is in view: z zooms in)"
        };
        q.push(Request::Say(match self.follow {
            Some(a) => format!(
                "the window follows {}'s robot during a drive{whole}; F: the next",
                a.name().to_uppercase()
            ),
            None => "the window follows no robot".into(),
        }));
    }

    /// During a drive: keep the followed robot in the middle half of the
    /// window (recentred when it leaves it).
    pub fn track(&mut self, robot: Point, screen: &Screen) {
        if self.follow.is_none() {
            return;
        }
        let Some(w) = self.window(screen).filter(|_| screen.zooms.zoomable()) else {
            return;
        };
        let (x, y) = (robot.x.max(0.0) as usize, robot.y.max(0.0) as usize);
        let middle = |v: usize, from: usize, n: usize| {
            (from + n / 4..from + n - n / 4).contains(&v) || n < 4
        };
        if !middle(x, w.col, w.cols) || !middle(y, w.row, w.rows) {
            self.centre_on(Cell::new(x, y), screen);
        }
    }

    /// Another map is open: the whole of it, from its corner.
    pub fn reset(&mut self) {
        self.look.zoom = Zoom::Fit;
        self.look.origin = Cell::new(0, 0);
        self.grab = None;
    }
}
