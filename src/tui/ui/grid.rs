//! One map on screen: obstacles, start and target, the paths of some
//! solvers as lines (a ratatui `Canvas`), their waypoints by glyph, the
//! animated candidates, the block being moved and the cursor.

use ratatui::buffer::Buffer;
use ratatui::layout::{Position, Rect};
use ratatui::style::Style;
use ratatui::widgets::Widget;
use ratatui::widgets::canvas::{Canvas, Line};

use crate::geometry::Point;
use crate::map::{Cell, Map, Mode};
use crate::objective::{decode_path, decode_waypoint};
use crate::solver::Algorithm;

use super::super::app::App;
use super::layout::Grid;

/// The map with the paths of `algorithms`.
pub struct MapView<'a> {
    pub app: &'a App,
    pub grid: Grid,
    pub algorithms: &'a [Algorithm],
}

fn put(buf: &mut Buffer, pos: Position, ch: char, style: Style) {
    if let Some(c) = buf.cell_mut(pos) {
        c.set_char(ch).set_style(style);
    }
}

fn centre(r: Rect) -> Position {
    Position::new(
        r.x + r.width.saturating_sub(1) / 2,
        r.y + r.height.saturating_sub(1) / 2,
    )
}

impl MapView<'_> {
    /// The path each solver shows now: its result, or the animated frame.
    fn path(&self, a: Algorithm) -> Option<Vec<Point>> {
        let slot = &self.app.slots[a as usize];
        if let (Some(i), Some(last)) = (self.app.animation, slot.frames.len().checked_sub(1)) {
            return slot
                .frames
                .get(i.min(last))
                .map(|f| decode_path(&self.app.map, &f.best));
        }
        slot.run.as_ref().map(|r| r.breakdown.points.clone())
    }

    fn cells(&self, buf: &mut Buffer) {
        let (app, g) = (self.app, &self.grid);
        let theme = &app.theme;
        let digits = app.map.cells().to_string().len();
        let numbers = app.numbers && usize::from(g.cw) >= digits;
        for i in 0..app.map.cells() {
            let cell = app.map.cell_at(i);
            let r = g.rect(cell);
            if app.map.is_obstacle(cell) {
                buf.set_style(r, theme.obstacle());
                for y in r.top()..r.bottom() {
                    for x in r.left()..r.right() {
                        put(
                            buf,
                            Position::new(x, y),
                            theme.obstacle_fill(),
                            theme.obstacle(),
                        );
                    }
                }
            } else if !numbers {
                put(buf, centre(r), theme.free_fill(), theme.free());
            }
            if numbers && cell != app.map.start && cell != app.map.target {
                let text = format!("{:>w$}", app.map.number(cell), w = usize::from(g.cw));
                let style = if app.map.is_obstacle(cell) {
                    theme.obstacle()
                } else {
                    theme.number()
                };
                buf.set_stringn(r.x, r.y, text, usize::from(r.width), style);
            }
        }
    }

    fn lines(&self, buf: &mut Buffer) {
        let (app, area) = (self.app, self.grid.area);
        if area.is_empty() {
            return;
        }
        let paths: Vec<(Algorithm, Vec<Point>)> = self
            .algorithms
            .iter()
            .filter_map(|a| self.path(*a).map(|p| (*a, p)))
            .collect();
        let theme = app.theme;
        let canvas = Canvas::default()
            .x_bounds([0.0, app.map.width() as f64])
            .y_bounds([0.0, app.map.height() as f64])
            .paint(|ctx| {
                for (a, pts) in &paths {
                    ctx.marker(theme.marker(*a));
                    for w in pts.windows(2) {
                        ctx.draw(&Line::new(
                            w[0].x,
                            w[0].y,
                            w[1].x,
                            w[1].y,
                            theme.solver_color(*a),
                        ));
                    }
                    ctx.layer();
                }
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
        let (app, g) = (self.app, &self.grid);
        let Some(i) = app.animation else { return };
        let dot = app.theme.candidate();
        for a in self.algorithms {
            let slot = &app.slots[*a as usize];
            let Some(last) = slot.frames.len().checked_sub(1) else {
                continue;
            };
            let Some(frame) = slot.frames.get(i.min(last)) else {
                continue;
            };
            let map = &app.map;
            for xy in frame.candidates.chunks_exact(2) {
                let p = decode_waypoint(map.planner.mode, map.width(), map.height(), xy[0], xy[1]);
                if let Some(pos) = g.position(p.x, p.y) {
                    put(buf, pos, dot, app.theme.solver(*a));
                }
            }
        }
    }

    fn waypoints(&self, buf: &mut Buffer) {
        let (app, g) = (self.app, &self.grid);
        let many = self.algorithms.len() > 1;
        for (k, a) in self.algorithms.iter().enumerate() {
            let Some(pts) = self.path(*a) else { continue };
            let inner = pts.len().saturating_sub(1);
            for p in pts.iter().take(inner).skip(1) {
                let Some(mut pos) = g.position(p.x, p.y) else {
                    continue;
                };
                if many && app.map.planner.mode == Mode::Cell {
                    let r = g.rect(app.map.cell_of_point(p));
                    let k = u16::try_from(k).unwrap_or(0);
                    pos.x = r.x + (k * r.width / 3).min(r.width.saturating_sub(1));
                }
                let style = app
                    .theme
                    .solver(*a)
                    .add_modifier(ratatui::style::Modifier::BOLD);
                put(buf, pos, app.theme.glyph(*a), style);
            }
        }
    }

    fn marks(&self, buf: &mut Buffer) {
        let (app, g) = (self.app, &self.grid);
        let theme = &app.theme;
        if let Some((cells, fits)) = app.ghost() {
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
        put(buf, centre(g.rect(app.map.start)), 'S', theme.start());
        put(buf, centre(g.rect(app.map.target)), 'T', theme.target());
        if let Some((start, c)) = app.endpoint_ghost() {
            let (ch, style) = if start {
                ('S', theme.start())
            } else {
                ('T', theme.target())
            };
            put(buf, centre(g.rect(c)), ch, style.patch(theme.ghost()));
        }
        if app.drag.is_none() {
            buf.set_style(g.rect(clamp(&app.map, app.cursor)), theme.cursor());
        }
    }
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
        self.candidates(buf);
        self.waypoints(buf);
        self.marks(buf);
    }
}
