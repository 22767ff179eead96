//! A map on screen: which cells are shown (the window), at which scale,
//! and the way between screen positions and cells, both ways. Row 0 of the
//! map is at the bottom; the screen's rows count from the top.
//!
//! The zoom levels (`Scale`): level 0 is a cell of 2 x 1 characters (a
//! square, terminal characters being about twice as tall as wide); level
//! k >= 1 is a character holding 2^(k-1) x 2^k cells, so that a cell
//! stays square: half blocks (1 x 2 cells) at level 1, then Braille dots
//! (2 x 4 dots a character) of 2^(k-2) cells a side. Each level halves the
//! one before.

use ratatui::layout::{Position, Rect};

use evopath_engine::map::Cell;

/// How cells and characters meet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// A cell is `cw` x `ch` characters, at least 2 x 1: zoom level 0, and
    /// the larger cells of a small map on a large terminal.
    Cells { cw: u16, ch: u16 },
    /// Zoom level k >= 1: a character holds 2^(k-1) x 2^k cells.
    Chars(u8),
}

impl Scale {
    /// The scale of zoom level `level` (0: cells of 2 x 1 characters).
    pub fn of_level(level: u8) -> Scale {
        match level {
            0 => Scale::Cells { cw: 2, ch: 1 },
            k => Scale::Chars(k.min(MAX_LEVEL)),
        }
    }

    /// The zoom level: 0 for cells of characters, k for `Chars(k)`.
    pub fn level(self) -> u8 {
        match self {
            Scale::Cells { .. } => 0,
            Scale::Chars(k) => k,
        }
    }

    /// Cells a character holds across and up (1 x 1 where a cell takes
    /// characters).
    pub fn span(self) -> (usize, usize) {
        match self {
            Scale::Cells { .. } => (1, 1),
            Scale::Chars(k) => (1 << (k - 1), 1 << k),
        }
    }

    /// Characters a cell takes across and up (1 x 1 where a character
    /// holds cells).
    pub fn size(self) -> (u16, u16) {
        match self {
            Scale::Cells { cw, ch } => (cw.max(1), ch.max(1)),
            Scale::Chars(_) => (1, 1),
        }
    }

    /// Characters needed for `cols` x `rows` cells.
    pub fn chars_for(self, cols: usize, rows: usize) -> (usize, usize) {
        let (sx, sy) = self.span();
        let (cw, ch) = self.size();
        (
            cols.div_ceil(sx) * usize::from(cw),
            rows.div_ceil(sy) * usize::from(ch),
        )
    }

    /// Cells shown by `w` x `h` characters.
    pub fn cells_in(self, w: u16, h: u16) -> (usize, usize) {
        let (sx, sy) = self.span();
        let (cw, ch) = self.size();
        (usize::from(w / cw) * sx, usize::from(h / ch) * sy)
    }

    /// The zoom in words: "1 cell = 2 x 1 chars", "1 char = 8 x 16 cells".
    pub fn words(self) -> String {
        match self {
            Scale::Cells { cw, ch } => format!("1 cell = {cw} x {ch} chars"),
            Scale::Chars(_) => {
                let (x, y) = self.span();
                format!("1 char = {x} x {y} cells")
            }
        }
    }
}

/// The coarsest level: a character of 512 x 1024 cells shows a map of the
/// largest size (1024 a side) in 2 x 1 characters.
pub const MAX_LEVEL: u8 = 10;

/// The cells a grid shows: `cols` x `rows` from (`col`, `row`) at its
/// bottom left. Its far side may reach past the map (blank there).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Window {
    pub col: usize,
    pub row: usize,
    pub cols: usize,
    pub rows: usize,
}

impl Window {
    pub fn contains(&self, c: Cell) -> bool {
        (self.col..self.col + self.cols).contains(&c.col)
            && (self.row..self.row + self.rows).contains(&c.row)
    }

    /// The last column and row shown that are on a map of `width` x
    /// `height`.
    pub fn last(&self, width: usize, height: usize) -> (usize, usize) {
        (
            (self.col + self.cols).min(width).saturating_sub(1),
            (self.row + self.rows).min(height).saturating_sub(1),
        )
    }
}

/// A map drawn on screen: the window of a map of `width` x `height` cells
/// at `scale`, in `area`; `room` is what the grid may grow to in its pane
/// (at a closer zoom).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Grid {
    pub area: Rect,
    pub room: Rect,
    pub scale: Scale,
    pub window: Window,
    pub width: usize,
    pub height: usize,
}

impl Default for Grid {
    fn default() -> Self {
        Grid {
            area: Rect::default(),
            room: Rect::default(),
            scale: Scale::of_level(0),
            window: Window::default(),
            width: 0,
            height: 0,
        }
    }
}

/// Round `v` down to a multiple of `m`.
fn down(v: usize, m: usize) -> usize {
    v - v % m.max(1)
}

/// The window of `cols` x `rows` cells nearest to `origin` on a map of
/// `width` x `height` at `scale`: on the map where it fits, else from its
/// first cell; where a character holds several cells, it starts on a
/// character's boundary so that characters hold the same cells as the
/// map is panned.
pub fn window_at(
    (width, height): (usize, usize),
    (cols, rows): (usize, usize),
    scale: Scale,
    origin: Cell,
) -> Window {
    let (sx, sy) = scale.span();
    let place = |at: usize, shown: usize, side: usize, step: usize| {
        if shown >= side {
            return 0;
        }
        let last = (side - shown).div_ceil(step) * step;
        down(at, step).min(last)
    };
    Window {
        col: place(origin.col, cols, width, sx),
        row: place(origin.row, rows, height, sy),
        cols,
        rows,
    }
}

/// The window that `room` characters show at `scale` from `origin`: as
/// many cells as fit, no more than the map (rounded up to whole
/// characters), kept on the map by [`window_at`].
pub fn window_in(
    room: Rect,
    scale: Scale,
    (width, height): (usize, usize),
    origin: Cell,
) -> Window {
    let (sx, sy) = scale.span();
    let (cols, rows) = scale.cells_in(room.width, room.height);
    let cols = cols.min(width.next_multiple_of(sx));
    let rows = rows.min(height.next_multiple_of(sy));
    window_at((width, height), (cols, rows), scale, origin)
}

impl Grid {
    /// Characters a cell takes across (0 where a character holds cells).
    pub fn cell_width(&self) -> u16 {
        match self.scale {
            Scale::Cells { cw, .. } => cw,
            Scale::Chars(_) => 0,
        }
    }

    /// The cells under the character at a screen position, clipped to the
    /// map: (lowest col and row, highest col and row).
    pub fn span_at(&self, x: u16, y: u16) -> Option<(Cell, Cell)> {
        if !self.area.contains(Position::new(x, y)) {
            return None;
        }
        let (cw, ch) = self.scale.size();
        let (sx, sy) = self.scale.span();
        let across = usize::from((x - self.area.x) / cw);
        let from_top = usize::from((y - self.area.y) / ch);
        let down_rows = usize::from(self.area.height / ch).checked_sub(from_top + 1)?;
        let col = self.window.col + across * sx;
        let row = self.window.row + down_rows * sy;
        if col >= self.width || row >= self.height {
            return None;
        }
        let high = Cell::new(
            (col + sx).min(self.width) - 1,
            (row + sy).min(self.height) - 1,
        );
        Some((Cell::new(col, row), high))
    }

    /// The cell at a screen position, if the position is on the map: the
    /// cell itself, or where a character holds several the one at its
    /// centre.
    pub fn cell_at(&self, x: u16, y: u16) -> Option<Cell> {
        let (low, high) = self.span_at(x, y)?;
        Some(Cell::new(
            low.col + (high.col - low.col).div_ceil(2),
            low.row + (high.row - low.row).div_ceil(2),
        ))
    }

    /// The screen rectangle of a cell (its characters, or the character
    /// that holds it); empty when the cell is outside the window.
    pub fn rect(&self, cell: Cell) -> Rect {
        if !self.window.contains(cell) || cell.col >= self.width || cell.row >= self.height {
            return Rect::new(self.area.x, self.area.y, 0, 0);
        }
        let (cw, ch) = self.scale.size();
        let (sx, sy) = self.scale.span();
        let across = u16::try_from((cell.col - self.window.col) / sx).unwrap_or(u16::MAX);
        let up = (cell.row - self.window.row) / sy;
        let rows = usize::from(self.area.height / ch);
        let from_top = u16::try_from(rows.saturating_sub(up + 1)).unwrap_or(u16::MAX);
        Rect::new(
            self.area.x.saturating_add(across.saturating_mul(cw)),
            self.area.y.saturating_add(from_top.saturating_mul(ch)),
            cw,
            ch,
        )
        .intersection(self.area)
    }

    /// The world rectangle on screen: x from and to, y from and to.
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        let w = &self.window;
        (
            [w.col as f64, (w.col + w.cols) as f64],
            [w.row as f64, (w.row + w.rows) as f64],
        )
    }

    /// The screen position of a world point (x right, y up), if it is in
    /// the window.
    pub fn position(&self, x: f64, y: f64) -> Option<Position> {
        let ([x0, x1], [y0, y1]) = self.bounds();
        let (w, h) = (x1 - x0, y1 - y0);
        if !(x0..=x1).contains(&x) || !(y0..=y1).contains(&y) || w <= 0.0 || h <= 0.0 {
            return None;
        }
        let fx = ((x - x0) / w * f64::from(self.area.width)).floor();
        let fy = ((y1 - y) / h * f64::from(self.area.height)).floor();
        let px = (fx as u16).min(self.area.width.saturating_sub(1));
        let py = (fy as u16).min(self.area.height.saturating_sub(1));
        Some(Position::new(self.area.x + px, self.area.y + py))
    }

    /// Whether the window shows the whole map.
    pub fn whole(&self) -> bool {
        let w = &self.window;
        w.col == 0 && w.row == 0 && w.cols >= self.width && w.rows >= self.height
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(scale: Scale, origin: Cell, (w, h): (u16, u16), map: (usize, usize)) -> Grid {
        let window = window_at(map, scale.cells_in(w, h), scale, origin);
        Grid {
            area: Rect::new(3, 2, w, h),
            room: Rect::new(3, 2, w, h),
            scale,
            window,
            width: map.0,
            height: map.1,
        }
    }

    #[test]
    fn every_level_maps_cells_and_characters_both_ways() {
        for level in 0..=5 {
            let scale = Scale::of_level(level);
            for origin in [Cell::new(0, 0), Cell::new(37, 50), Cell::new(250, 250)] {
                let g = grid(scale, origin, (20, 10), (100, 120));
                let (sx, sy) = scale.span();
                assert_eq!(g.window.col % sx, 0);
                assert_eq!(g.window.row % sy, 0);
                for col in g.window.col..g.window.col + g.window.cols {
                    for row in g.window.row..g.window.row + g.window.rows {
                        let c = Cell::new(col, row);
                        let r = g.rect(c);
                        if col >= 100 || row >= 120 {
                            assert!(r.is_empty());
                            continue;
                        }
                        let Some((low, high)) = g.span_at(r.x, r.y) else {
                            panic!("level {level}: {c:?} at {r:?} has no span");
                        };
                        assert!(low.col <= col && col <= high.col, "{c:?} {low:?} {high:?}");
                        assert!(low.row <= row && row <= high.row, "{c:?} {low:?} {high:?}");
                        assert_eq!(g.rect(g.cell_at(r.x, r.y).unwrap_or(low)), r);
                    }
                }
                let outside = Cell::new(g.window.col + g.window.cols, g.window.row);
                assert!(g.rect(outside).is_empty());
            }
        }
    }

    #[test]
    fn a_window_stays_on_the_map_and_reaches_its_far_side() {
        let scale = Scale::Chars(4); // 8 x 16 cells a character
        let w = window_at((250, 100), (80, 32), scale, Cell::new(1000, 1000));
        assert_eq!((w.col, w.row), (176, 80));
        assert!(w.col + w.cols >= 250 && w.row + w.rows >= 100);
        let all = window_at((250, 100), (400, 400), scale, Cell::new(90, 90));
        assert_eq!((all.col, all.row), (0, 0));
    }
}
