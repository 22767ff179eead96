//! One map on screen, the window of it that the grid shows: obstacles
//! (`grid/cells.rs`, at every zoom), start and target, the paths of some
//! solvers as lines (a ratatui `Canvas`, at the screen's full Braille
//! resolution whatever the zoom), their waypoints by glyph, the animated
//! candidates, the block being moved, the robots and the cursor (one cell,
//! or the character that holds it).

use ratatui::buffer::Buffer;
use ratatui::layout::{Position, Rect};
use ratatui::style::Style;
use ratatui::widgets::Widget;
use ratatui::widgets::canvas::{Canvas, Context, Line};

use evopath_engine::drive::Drive;
use evopath_engine::geometry::Point;
use evopath_engine::map::{Cell, Map, Mode};
use evopath_engine::objective::{decode_path, decode_waypoint};
use evopath_engine::solver::Algorithm;

use super::super::occupancy::Occupancy;
use super::super::theme::Theme;
use super::Scene;
use super::layout::{Grid, Scale, View};

mod cells;

pub use cells::{char_dots, half_block};

/// The map with the paths of `algorithms`.
pub struct MapView<'a> {
    pub scene: Scene<'a>,
    pub grid: Grid,
    pub algorithms: &'a [Algorithm],
}

fn put(buf: &mut Buffer, pos: Position, ch: char, style: Style) {
    if let Some(c) = buf.cell_mut(pos) {
        c.set_char(ch).set_style(style);
    }
}

/// The middle of `r`, where a cell's one glyph goes.
fn centre(r: Rect) -> Position {
    Position::new(
        r.x + r.width.saturating_sub(1) / 2,
        r.y + r.height.saturating_sub(1) / 2,
    )
}

impl MapView<'_> {
    /// `a`'s drive, while the drives are on.
    fn drive(&self, a: Algorithm) -> Option<&Drive> {
        self.scene.robots.and_then(|d| d.drive(a))
    }

    /// The obstacles on screen: the map, or during a drive the world of
    /// the first solver shown (events, movers and edits at its tick).
    fn world(&self) -> &Map {
        self.algorithms
            .first()
            .and_then(|a| self.drive(*a))
            .map_or(self.scene.map, |d| d.world())
    }

    /// The obstacles of [`MapView::world`] at every zoom.
    fn overview(&self) -> &Occupancy {
        let drive = self.scene.robots.zip(self.algorithms.first());
        drive
            .and_then(|(robots, a)| robots.overview(*a))
            .unwrap_or(self.scene.overview)
    }

    /// The path each solver shows now: its result, the animated frame, or
    /// during a drive the rest of its plan from the robot.
    fn path(&self, a: Algorithm) -> Option<Vec<Point>> {
        if self.scene.robots.is_some() {
            return self
                .drive(a)
                .filter(|d| !d.replannings().is_empty())
                .map(|d| d.rest());
        }
        let answer = self.scene.answer(a);
        if self.scene.animation.is_on() {
            return (self.scene.frame_of(a)).map(|f| decode_path(self.scene.map, &f.best));
        }
        answer.run.as_ref().map(|r| r.breakdown.points.clone())
    }

    /// The better reference's path, under the solvers' in the overlay
    /// view (on maps too large for the exact search; `R` hides it), not
    /// during a drive or the animation.
    fn reference(&self) -> Option<Vec<Point>> {
        let scene = &self.scene;
        let shown = scene.viewport.view() == View::Overlay
            && scene.viewport.reference()
            && scene.robots.is_none()
            && !scene.animation.is_on();
        shown
            .then(|| scene.planning.references().best())
            .flatten()
            .map(|r| r.breakdown.points.clone())
    }

    /// Whether `a`'s path on screen is infeasible (its final result; the
    /// animation's frames are not judged).
    fn infeasible(&self, a: Algorithm) -> bool {
        if self.scene.robots.is_some() {
            return self.drive(a).is_some_and(|d| d.waiting());
        }
        let answer = self.scene.answer(a);
        !self.scene.animation.is_on() && answer.run.as_ref().is_some_and(|r| !r.breakdown.feasible)
    }

    /// The width of the cell numbers when they are shown.
    fn digits(&self) -> Option<u16> {
        let digits = u16::try_from(self.scene.map.cells().to_string().len()).unwrap_or(u16::MAX);
        (self.scene.viewport.numbers() && self.grid.cell_width() >= digits).then_some(digits)
    }

    /// The paper's cell numbers, right-aligned on each cell's top row, over
    /// the path lines so that they stay readable.
    fn numbers(&self, buf: &mut Buffer) {
        let (scene, g) = (&self.scene, &self.grid);
        let theme = &scene.theme;
        if self.digits().is_none() {
            return;
        }
        for cell in cells::window_cells(g) {
            if cell == scene.map.start || cell == scene.map.target {
                continue;
            }
            let r = g.rect(cell);
            let text = format!(
                "{:>w$}",
                scene.map.number(cell),
                w = usize::from(g.cell_width())
            );
            let style = if self.world().is_obstacle(cell) {
                theme.obstacle()
            } else {
                theme.number()
            };
            for (k, ch) in text.chars().enumerate() {
                let x = r.x + u16::try_from(k).unwrap_or(u16::MAX);
                if ch != ' ' && x < r.right() {
                    put(buf, Position::new(x, r.y), ch, style);
                }
            }
        }
    }

    fn lines(&self, buf: &mut Buffer) {
        let (scene, area) = (&self.scene, self.grid.area);
        if area.is_empty() {
            return;
        }
        let paths: Vec<(Algorithm, Vec<Point>, bool)> = self
            .algorithms
            .iter()
            .filter_map(|a| self.path(*a).map(|p| (*a, p, self.infeasible(*a))))
            .collect();
        let theme = scene.theme;
        let drives: Vec<(Option<Vec<Point>>, Vec<Point>)> = self
            .algorithms
            .iter()
            .filter_map(|a| self.drive(*a))
            .map(|d| {
                (
                    d.previous_plan().map(<[Point]>::to_vec),
                    d.travelled().to_vec(),
                )
            })
            .collect();
        let reference = self.reference();
        let (x_bounds, y_bounds) = self.grid.bounds();
        let canvas = Canvas::default()
            .x_bounds(x_bounds)
            .y_bounds(y_bounds)
            .paint(|ctx| {
                if let Some(pts) = &reference {
                    for w in pts.windows(2) {
                        let c = theme.optimum_color();
                        ctx.draw(&Line::new(w[0].x, w[0].y, w[1].x, w[1].y, c));
                    }
                    ctx.layer();
                }
                drive_lines(ctx, &drives, &theme);
                path_lines(ctx, &paths, &theme);
            });
        // The canvas clears its background; draw it aside and copy only the
        // line characters, so obstacles stay shaded under a crossing path.
        let mut scratch = Buffer::empty(area);
        (&canvas).render(area, &mut scratch);
        for y in area.top()..area.bottom() {
            for x in area.left()..area.right() {
                let p = Position::new(x, y);
                let (Some(src), Some(dst)) = (scratch.cell(p), buf.cell_mut(p)) else {
                    continue;
                };
                let sym = src.symbol();
                if sym != " " && sym != "\u{2800}" {
                    dst.set_symbol(sym).set_fg(src.fg);
                }
            }
        }
    }

    fn candidates(&self, buf: &mut Buffer) {
        let (scene, g) = (&self.scene, &self.grid);
        if !scene.animation.is_on() {
            return;
        }
        let dot = scene.theme.candidate();
        for a in self.algorithms {
            let Some(frame) = scene.frame_of(*a) else {
                continue;
            };
            let map = scene.map;
            for xy in frame.candidates.chunks_exact(2) {
                let p = decode_waypoint(map.planner.mode, map.width(), map.height(), xy[0], xy[1]);
                if let Some(pos) = g.position(p.x, p.y) {
                    put(buf, pos, dot, scene.theme.solver(*a));
                }
            }
        }
    }

    /// Where a waypoint glyph goes. In cell mode it sits in its cell (the
    /// k-th of several solvers further right), on the row of the path's
    /// centre, beside the cell number rather than on it; `None` when the
    /// number fills the cell's only row (the number is marked instead).
    fn glyph_at(&self, p: &Point, k: u16, many: bool) -> Option<Position> {
        let (scene, g) = (&self.scene, &self.grid);
        if scene.map.planner.mode != Mode::Cell || matches!(g.scale, Scale::Chars(_)) {
            return g.position(p.x, p.y);
        }
        let r = g.rect(scene.map.cell_of_point(p));
        if r.is_empty() {
            return None;
        }
        let mid = centre(r);
        let spread = |w: u16| {
            if many {
                (k * w / 3).min(w.saturating_sub(1))
            } else {
                w.saturating_sub(1) / 2
            }
        };
        let cell = scene.map.cell_of_point(p);
        let numbered =
            self.digits().is_some() && cell != scene.map.start && cell != scene.map.target;
        match numbered.then(|| scene.map.number(cell).to_string().len()) {
            Some(_) if r.height >= 2 => Some(Position::new(
                r.x + spread(r.width),
                r.y + r.height.saturating_sub(1).div_ceil(2).max(1),
            )),
            Some(d) => {
                let free = r.width.saturating_sub(u16::try_from(d).unwrap_or(u16::MAX));
                (free > 0).then(|| Position::new(r.x + spread(free).min(free - 1), mid.y))
            }
            None => Some(Position::new(r.x + spread(r.width), mid.y)),
        }
    }

    fn waypoints(&self, buf: &mut Buffer) {
        let (scene, g) = (&self.scene, &self.grid);
        let many = self.algorithms.len() > 1;
        for (k, a) in self.algorithms.iter().enumerate() {
            let Some(pts) = self.path(*a) else { continue };
            let style = scene
                .theme
                .solver(*a)
                .add_modifier(ratatui::style::Modifier::BOLD);
            let inner = pts.len().saturating_sub(1);
            for p in pts.iter().take(inner).skip(1) {
                let k = u16::try_from(k).unwrap_or(0);
                match self.glyph_at(p, k, many) {
                    Some(pos) => put(buf, pos, scene.theme.glyph(*a), style),
                    None => {
                        // No room beside the number: the number itself shows
                        // the waypoint, in the solver's style.
                        let r = g.rect(scene.map.cell_of_point(p));
                        buf.set_style(r, style.add_modifier(ratatui::style::Modifier::UNDERLINED));
                    }
                }
            }
        }
    }

    /// Whether a waypoint of these solvers lies in `cell` (S or T hide it).
    fn waypoint_in(&self, cell: Cell) -> Option<Algorithm> {
        self.algorithms.iter().copied().find(|a| {
            self.path(*a).is_some_and(|pts| {
                let inner = pts.len().saturating_sub(1);
                pts.iter()
                    .take(inner)
                    .skip(1)
                    .any(|p| self.scene.map.cell_of_point(p) == cell)
            })
        })
    }

    fn marks(&self, buf: &mut Buffer) {
        let (scene, g) = (&self.scene, &self.grid);
        let theme = &scene.theme;
        if let Some((cells, fits)) = scene.editor.ghost(scene.map) {
            let style = if fits { theme.ghost() } else { theme.warning() };
            for c in cells {
                let r = g.rect(c);
                for y in r.top()..r.bottom() {
                    for x in r.left()..r.right() {
                        put(buf, Position::new(x, y), theme.ghost_fill(), style);
                    }
                }
            }
        }
        // A waypoint under S or T underlines it in the solver's colour.
        for (cell, ch, style) in [
            (scene.map.start, 'S', theme.start()),
            (scene.map.target, 'T', theme.target()),
        ] {
            let style = match self.waypoint_in(cell) {
                Some(a) => style
                    .patch(theme.solver(a))
                    .add_modifier(ratatui::style::Modifier::UNDERLINED),
                None => style,
            };
            if let Some(at) = spot(g.rect(cell)) {
                put(buf, at, ch, style);
            }
        }
        if let Some((start, c)) = scene.editor.endpoint_ghost(scene.map)
            && let Some(at) = spot(g.rect(c))
        {
            let (ch, style) = if start {
                ('S', theme.start())
            } else {
                ('T', theme.target())
            };
            put(buf, at, ch, style.patch(theme.ghost()));
        }
        for a in self.algorithms {
            // On a cell's centre the robot sits where S and T do.
            let at = |p: Point| {
                let c = scene.map.cell_of_point(&p);
                match spot(g.rect(c)) {
                    Some(mid) if (p - scene.map.center(c)).norm() < 1e-9 => Some(mid),
                    _ => g.position(p.x, p.y),
                }
            };
            if let Some(d) = self.drive(*a)
                && let Some(pos) = at(d.robot())
            {
                put(buf, pos, theme.robot(), theme.robot_style(*a));
            }
        }
        if scene.editor.drag().is_none() {
            let cursor = clamp(scene.map, scene.editor.cursor());
            buf.set_style(g.rect(cursor), theme.cursor());
        }
    }
}

/// During a drive, under the plans: each previous plan dimmed, then the
/// path travelled.
fn drive_lines(ctx: &mut Context, drives: &[(Option<Vec<Point>>, Vec<Point>)], theme: &Theme) {
    for (previous, travelled) in drives {
        if let Some(pts) = previous {
            ctx.marker(theme.previous_marker());
            for w in pts.windows(2) {
                let c = theme.previous_color();
                ctx.draw(&Line::new(w[0].x, w[0].y, w[1].x, w[1].y, c));
            }
            ctx.layer();
        }
        ctx.marker(theme.trail_marker());
        for w in travelled.windows(2) {
            let c = theme.trail_color();
            ctx.draw(&Line::new(w[0].x, w[0].y, w[1].x, w[1].y, c));
        }
        ctx.layer();
    }
}

/// Each solver's path in its colour; an infeasible one in dashes of the
/// warning colour, unmistakable with or without colour.
fn path_lines(ctx: &mut Context, paths: &[(Algorithm, Vec<Point>, bool)], theme: &Theme) {
    for (a, pts, bad) in paths {
        if *bad {
            ctx.marker(theme.infeasible_marker());
            for w in pts.windows(2) {
                for (x0, y0, x1, y1) in dashes(w[0], w[1]) {
                    ctx.draw(&Line::new(x0, y0, x1, y1, theme.infeasible_color()));
                }
            }
        } else {
            ctx.marker(theme.marker(*a));
            for w in pts.windows(2) {
                let c = theme.solver_color(*a);
                ctx.draw(&Line::new(w[0].x, w[0].y, w[1].x, w[1].y, c));
            }
        }
        ctx.layer();
    }
}

/// A segment cut into dashes (world coordinates), gaps between them.
fn dashes(a: Point, b: Point) -> Vec<(f64, f64, f64, f64)> {
    const DASH: f64 = 0.35;
    const GAP: f64 = 0.45;
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len = dx.hypot(dy);
    if len <= 0.0 || !len.is_finite() {
        return Vec::new();
    }
    let mut out = Vec::new();
    let mut t = 0.0;
    while t < len {
        let e = (t + DASH).min(len);
        out.push((
            a.x + dx * t / len,
            a.y + dy * t / len,
            a.x + dx * e / len,
            a.y + dy * e / len,
        ));
        t = e + GAP;
    }
    out
}

/// Where a cell's glyph goes, if the cell is in the window.
fn spot(r: Rect) -> Option<Position> {
    (!r.is_empty()).then(|| centre(r))
}

fn clamp(map: &Map, c: Cell) -> Cell {
    Cell::new(c.col.min(map.width() - 1), c.row.min(map.height() - 1))
}

impl Widget for &MapView<'_> {
    fn render(self, _area: Rect, buf: &mut Buffer) {
        let area = self.grid.area.intersection(buf.area);
        if area.is_empty() {
            return;
        }
        self.cells(buf);
        self.lines(buf);
        self.numbers(buf);
        self.candidates(buf);
        self.waypoints(buf);
        self.marks(buf);
    }
}
