//! The minimap: the whole map in a small box in the corner of the last
//! grid, its obstacles in half blocks or Braille dots, the window shown as
//! an outline, S, T and the robots. A click on it moves the window there
//! (`input.rs`).

use ratatui::buffer::Buffer;
use ratatui::layout::{Position, Rect};
use ratatui::widgets::{Block, Clear, Widget};

use evopath_engine::map::Map;
use evopath_engine::solver::Algorithm;

use super::super::occupancy::Occupancy;
use super::Scene;
use super::grid::{char_dots, half_block};
use super::layout::{Grid, Scale, Window};

pub struct Minimap<'a> {
    pub scene: Scene<'a>,
    /// The minimap's own grid (the whole map), inside its border.
    pub grid: Grid,
    /// What the panes show.
    pub window: Window,
}

fn put(buf: &mut Buffer, x: u16, y: u16, ch: char, style: ratatui::style::Style) {
    if let Some(c) = buf.cell_mut(Position::new(x, y)) {
        c.set_char(ch).set_style(style);
    }
}

impl Minimap<'_> {
    /// The obstacles of the first pane's world (during a drive, its tick).
    fn world(&self) -> (&Map, &Occupancy) {
        let scene = &self.scene;
        match scene
            .robots
            .and_then(|r| r.drive(Algorithm::Ps).zip(r.overview(Algorithm::Ps)))
        {
            Some((d, o)) => (d.world(), o),
            None => (scene.map, scene.overview),
        }
    }

    fn obstacles(&self, buf: &mut Buffer) {
        let g = &self.grid;
        let (world, occupancy) = self.world();
        let Scale::Chars(k) = g.scale else { return };
        let style = if k == 1 {
            self.scene.theme.obstacle_block()
        } else {
            self.scene.theme.obstacle_dots()
        };
        for y in 0..g.area.height {
            let up = usize::from(g.area.height - 1 - y);
            for x in 0..g.area.width {
                let glyph = if k == 1 {
                    half_block(world, usize::from(x), 2 * up)
                } else {
                    let bits = char_dots(occupancy, world, u32::from(k) - 2, (0, 0), (x, up));
                    (bits != 0).then(|| char::from_u32(0x2800 + bits).unwrap_or('⣿'))
                };
                if let Some(glyph) = glyph {
                    put(buf, g.area.x + x, g.area.y + y, glyph, style);
                }
            }
        }
    }

    /// The window's outline, on the characters that hold its edges.
    fn outline(&self, buf: &mut Buffer) {
        let (g, w) = (&self.grid, &self.window);
        let (last_col, last_row) = w.last(g.width, g.height);
        let corner = |col, row| g.rect(evopath_engine::map::Cell::new(col, row));
        let (low, high) = (corner(w.col, w.row), corner(last_col, last_row));
        if low.is_empty() || high.is_empty() {
            return;
        }
        let (x0, x1, y0, y1) = (low.x, high.x, high.y, low.y);
        let style = self.scene.theme.window_outline();
        for y in y0..=y1 {
            for x in x0..=x1 {
                let glyph = match (x == x0, x == x1, y == y0, y == y1) {
                    _ if x0 == x1 && y0 == y1 => '□',
                    _ if x0 == x1 => '│',
                    _ if y0 == y1 => '─',
                    (true, _, true, _) => '┌',
                    (_, true, true, _) => '┐',
                    (true, _, _, true) => '└',
                    (_, true, _, true) => '┘',
                    (true, _, _, _) | (_, true, _, _) => '│',
                    (_, _, true, _) | (_, _, _, true) => '─',
                    _ => continue,
                };
                put(buf, x, y, glyph, style);
            }
        }
    }

    /// S, T and the robots.
    fn marks(&self, buf: &mut Buffer) {
        let (scene, g) = (&self.scene, &self.grid);
        let theme = &scene.theme;
        for (cell, ch, style) in [
            (scene.map.start, 'S', theme.start()),
            (scene.map.target, 'T', theme.target()),
        ] {
            let r = g.rect(cell);
            if !r.is_empty() {
                put(buf, r.x, r.y, ch, style);
            }
        }
        for a in Algorithm::ALL {
            let Some(d) = scene.robots.and_then(|r| r.drive(a)) else {
                continue;
            };
            let p = d.robot();
            if let Some(at) = g.position(p.x, p.y) {
                put(buf, at.x, at.y, theme.robot(), theme.robot_style(a));
            }
        }
    }
}

impl Widget for &Minimap<'_> {
    fn render(self, _area: Rect, buf: &mut Buffer) {
        let a = self.grid.area;
        let outer = Rect::new(
            a.x.saturating_sub(1),
            a.y.saturating_sub(1),
            a.width + 2,
            a.height + 2,
        )
        .intersection(buf.area);
        Clear.render(outer, buf);
        Block::bordered()
            .border_style(self.scene.theme.border())
            .render(outer, buf);
        self.obstacles(buf);
        self.outline(buf);
        self.marks(buf);
    }
}
