//! The obstacles of a grid at its scale: whole cells of characters (free
//! cells dotted), half blocks where a character holds 1 x 2 cells, and
//! Braille dots beyond, a dot set where any cell under it is an obstacle
//! (asked of the map's [`Occupancy`], one count a dot). Only the window is
//! looked at: a frame costs the characters on screen, whatever the map.

use ratatui::buffer::Buffer;
use ratatui::layout::Position;

use evopath_engine::map::{Cell, Map};

use super::super::super::occupancy::Occupancy;
use super::super::layout::{Grid, Scale};
use super::{MapView, centre, put};

/// The Braille bit of the dot `dx` (0 left, 1 right) and `dy` (0 top to 3
/// bottom) of a character.
fn braille_bit(dx: usize, dy: usize) -> u32 {
    match (dx, dy) {
        (0, 3) => 0x40,
        (1, 3) => 0x80,
        (0, y) => 1 << y,
        (_, y) => 0x08 << y,
    }
}

/// The cells of the window that are on the map, row by row from the
/// bottom.
pub(super) fn window_cells(g: &Grid) -> impl Iterator<Item = Cell> + '_ {
    let (last_col, last_row) = g.window.last(g.width, g.height);
    let cols = g.window.col..=last_col;
    (g.window.row..=last_row).flat_map(move |r| cols.clone().map(move |c| Cell::new(c, r)))
}

impl MapView<'_> {
    /// The obstacles (and, at 2 x 1 and larger, the free cells' dots).
    pub(super) fn cells(&self, buf: &mut Buffer) {
        let movers: Vec<Cell> = self
            .algorithms
            .first()
            .and_then(|a| self.drive(*a))
            .map(|d| d.mover_cells().flatten().copied().collect())
            .unwrap_or_default();
        match self.grid.scale {
            Scale::Cells { .. } => self.whole_cells(buf, &movers),
            Scale::Chars(1) => self.halves(buf),
            Scale::Chars(k) => self.dots(buf, u32::from(k) - 2),
        }
        if matches!(self.grid.scale, Scale::Chars(_)) {
            let theme = &self.scene.theme;
            for c in movers.iter().filter(|c| self.world().is_obstacle(**c)) {
                let r = self.grid.rect(*c);
                if !r.is_empty() {
                    put(buf, r.as_position(), theme.mover_fill(), theme.mover());
                }
            }
        }
    }

    /// Cells of characters: each obstacle filled, each free cell a dot
    /// (unless the cell numbers take its place).
    fn whole_cells(&self, buf: &mut Buffer, movers: &[Cell]) {
        let (scene, g) = (&self.scene, &self.grid);
        let theme = &scene.theme;
        let numbers = self.digits().is_some();
        let world = self.world();
        for cell in window_cells(g) {
            let r = g.rect(cell);
            if world.is_obstacle(cell) {
                let (style, fill) = if movers.contains(&cell) {
                    (theme.mover(), theme.mover_fill())
                } else {
                    (theme.obstacle(), theme.obstacle_fill())
                };
                buf.set_style(r, style);
                for y in r.top()..r.bottom() {
                    for x in r.left()..r.right() {
                        put(buf, Position::new(x, y), fill, style);
                    }
                }
            } else if !numbers {
                put(buf, centre(r), theme.free_fill(), theme.free());
            }
        }
    }

    /// A character of 1 x 2 cells: its upper and lower half.
    fn halves(&self, buf: &mut Buffer) {
        let (g, world) = (&self.grid, self.world());
        let style = self.scene.theme.obstacle_block();
        for y in 0..g.area.height {
            let up = usize::from(g.area.height - 1 - y);
            let bottom = g.window.row + 2 * up;
            for x in 0..g.area.width {
                let col = g.window.col + usize::from(x);
                if let Some(glyph) = half_block(world, col, bottom) {
                    put(buf, Position::new(g.area.x + x, g.area.y + y), glyph, style);
                }
            }
        }
    }

    /// Braille dots of `2^j` x `2^j` cells (level `j` of the pyramid).
    fn dots(&self, buf: &mut Buffer, j: u32) {
        let (g, world, occupancy) = (&self.grid, self.world(), self.overview());
        let style = self.scene.theme.obstacle_dots();
        let d = 1usize << j;
        let (first_col, first_row) = (g.window.col / d, g.window.row / d);
        for y in 0..g.area.height {
            let up = usize::from(g.area.height - 1 - y);
            for x in 0..g.area.width {
                let bits = char_dots(occupancy, world, j, (first_col, first_row), (x, up));
                if bits != 0 {
                    let glyph = char::from_u32(0x2800 + bits).unwrap_or('⣿');
                    put(buf, Position::new(g.area.x + x, g.area.y + y), glyph, style);
                }
            }
        }
    }
}

/// The half block of the character of cells (`col`, `bottom`) and
/// (`col`, `bottom + 1`): none when both are free.
pub fn half_block(world: &Map, col: usize, bottom: usize) -> Option<char> {
    let low = world.is_obstacle(Cell::new(col, bottom));
    let high = world.is_obstacle(Cell::new(col, bottom + 1));
    match (high, low) {
        (true, true) => Some('█'),
        (true, false) => Some('▀'),
        (false, true) => Some('▄'),
        (false, false) => None,
    }
}

/// The Braille bits of the character `x` across and `up` rows from the
/// bottom of a grid whose first block of level `j` is `first`.
pub fn char_dots(
    occupancy: &Occupancy,
    world: &Map,
    j: u32,
    (first_col, first_row): (usize, usize),
    (x, up): (u16, usize),
) -> u32 {
    let col = first_col + 2 * usize::from(x);
    let row = first_row + 4 * up;
    let mut bits = 0;
    for dx in 0..2 {
        for dy in 0..4 {
            if occupancy.any(world, j, col + dx, row + 3 - dy) {
                bits |= braille_bit(dx, dy);
            }
        }
    }
    bits
}

#[cfg(test)]
mod tests {
    use super::braille_bit;

    #[test]
    fn the_braille_bits_are_the_unicode_dots() {
        // U+28FF has every dot; the left column is dots 1, 2, 3, 7.
        let all: u32 = (0..2)
            .flat_map(|x| (0..4).map(move |y| braille_bit(x, y)))
            .sum();
        assert_eq!(all, 0xFF);
        let left: u32 = (0..4).map(|y| braille_bit(0, y)).sum();
        assert_eq!(char::from_u32(0x2800 + left), Some('⡇'));
        assert_eq!(char::from_u32(0x2800 + braille_bit(1, 0)), Some('⠈'));
    }
}
