//! Where everything goes on the screen, computed before drawing and kept
//! for input (which cell is under the pointer).

use ratatui::layout::{Constraint, Layout, Position, Rect};

use evopath_engine::map::{Cell, Map};

/// Three panes side by side, or all paths on one grid (the paper's Fig. 10).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    Panes,
    Overlay,
}

/// Height of the readout table: borders, header, three solvers, optimum.
pub const READOUT_HEIGHT: u16 = 7;
/// The chart is drawn only with at least this many rows.
pub const CHART_MIN_HEIGHT: u16 = 6;

/// A map drawn on screen: `cols` x `rows` cells of `cw` x `ch` characters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Grid {
    pub area: Rect,
    pub cw: u16,
    pub ch: u16,
    pub cols: usize,
    pub rows: usize,
}

impl Grid {
    /// The cell at a screen position, if the position is on the grid.
    pub fn cell_at(&self, x: u16, y: u16) -> Option<Cell> {
        if !self.area.contains(Position::new(x, y)) || self.cw == 0 || self.ch == 0 {
            return None;
        }
        let col = usize::from((x - self.area.x) / self.cw);
        let from_top = usize::from((y - self.area.y) / self.ch);
        (col < self.cols && from_top < self.rows).then(|| Cell::new(col, self.rows - 1 - from_top))
    }

    /// The screen rectangle of a cell (row 0 is at the bottom).
    pub fn rect(&self, cell: Cell) -> Rect {
        let col = u16::try_from(cell.col).unwrap_or(u16::MAX);
        let from_top = u16::try_from(self.rows.saturating_sub(cell.row + 1)).unwrap_or(u16::MAX);
        Rect::new(
            self.area.x.saturating_add(col.saturating_mul(self.cw)),
            self.area.y.saturating_add(from_top.saturating_mul(self.ch)),
            self.cw,
            self.ch,
        )
        .intersection(self.area)
    }

    /// The screen position of a world point (x right, y up).
    pub fn position(&self, x: f64, y: f64) -> Option<Position> {
        let (w, h) = (self.cols as f64, self.rows as f64);
        if !(0.0..=w).contains(&x) || !(0.0..=h).contains(&y) {
            return None;
        }
        let fx = (x / w * f64::from(self.area.width)).floor();
        let fy = ((h - y) / h * f64::from(self.area.height)).floor();
        let px = (fx as u16).min(self.area.width.saturating_sub(1));
        let py = (fy as u16).min(self.area.height.saturating_sub(1));
        Some(Position::new(self.area.x + px, self.area.y + py))
    }
}

/// The last frame's layout.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Screen {
    pub area: Rect,
    /// Set when the terminal is below the minimum size: (width, height).
    pub too_small: Option<(u16, u16)>,
    pub title: Rect,
    /// Pane blocks, and the grid inside each.
    pub panes: Vec<Rect>,
    pub grids: Vec<Grid>,
    pub readout: Rect,
    pub chart: Option<Rect>,
    /// Rows left over where the chart did not fit (a hint goes there).
    pub spare: Option<Rect>,
    /// Where the legend goes: rows under the overlay's map, else the
    /// readout's bottom border.
    pub legend: Rect,
    /// The cursor readout and the latest message.
    pub status: Rect,
    /// The open picker's list rows and the first entry shown in them.
    pub list: Option<(Rect, usize)>,
    pub keybar: Rect,
}

fn side(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX / 8)
}

fn clamp16(v: u32) -> u16 {
    u16::try_from(v).unwrap_or(u16::MAX)
}

/// The smallest terminal that shows this map: three panes of 2 x 1
/// character cells with borders, a title, the readout table, the status
/// line and the key bar. For the paper's 10 x 10 maps: 66 x 22.
pub fn min_size(map: &Map) -> (u16, u16) {
    min_size_in(map, View::Panes)
}

/// The smallest terminal for `view`: the overlay view needs one grid where
/// the panes need three, so it shows larger maps.
pub fn min_size_in(map: &Map, view: View) -> (u16, u16) {
    let (w, h) = (side(map.width()), side(map.height()));
    let grids = match view {
        View::Panes => 3,
        View::Overlay => 1,
    };
    let width = (grids * (2 * w + 2)).max(60);
    let height = h + 2 + 1 + 1 + 1 + u32::from(READOUT_HEIGHT);
    (clamp16(width), clamp16(height))
}

/// Cell size that fits `cols` x `rows` cells in `w` x `h` characters: at
/// least 2 x 1, about twice as wide as tall (terminal characters are tall).
fn cell_size(w: u16, h: u16, cols: usize, rows: usize) -> (u16, u16) {
    let (cols, rows) = (side(cols).max(1), side(rows).max(1));
    let ch = (u32::from(h) / rows).min(u32::from(w) / (2 * cols)).max(1);
    let cw = (u32::from(w) / cols).min(2 * ch + 1).max(2);
    (clamp16(cw), clamp16(ch))
}

/// A grid of that cell size, centred horizontally in `inner`.
fn grid_in(inner: Rect, cw: u16, ch: u16, map: &Map) -> Grid {
    let width = clamp16(side(map.width()) * u32::from(cw)).min(inner.width);
    let height = clamp16(side(map.height()) * u32::from(ch)).min(inner.height);
    let x = inner.x + (inner.width - width) / 2;
    Grid {
        area: Rect::new(x, inner.y, width, height),
        cw,
        ch,
        cols: map.width(),
        rows: map.height(),
    }
}

/// The bottom border of a box, less its corners and a space each side.
fn bottom_border(r: Rect) -> Rect {
    Rect::new(
        r.x.saturating_add(2),
        r.bottom().saturating_sub(1),
        r.width.saturating_sub(4),
        r.height.min(1),
    )
}

fn inner(r: Rect) -> Rect {
    Rect::new(
        r.x.saturating_add(1),
        r.y.saturating_add(1),
        r.width.saturating_sub(2),
        r.height.saturating_sub(2),
    )
}

/// Lay out the screen for `map` in `view`.
pub fn compute(area: Rect, map: &Map, view: View) -> Screen {
    let (min_w, min_h) = min_size_in(map, view);
    if area.width < min_w || area.height < min_h {
        return Screen {
            area,
            too_small: Some((min_w, min_h)),
            ..Screen::default()
        };
    }
    let [title, body, status, keybar] = area.layout(&Layout::vertical([
        Constraint::Length(1),
        Constraint::Fill(1),
        Constraint::Length(1),
        Constraint::Length(1),
    ]));
    let frame = Screen {
        area,
        too_small: None,
        title,
        status,
        list: None,
        keybar,
        ..Screen::default()
    };
    match view {
        View::Panes => panes(body, map, frame),
        View::Overlay => overlay(body, map, frame),
    }
}

/// Three panes side by side over the readout, the chart under them.
fn panes(body: Rect, map: &Map, frame: Screen) -> Screen {
    let rows = side(map.height());
    let spare_h = body.height.saturating_sub(READOUT_HEIGHT + 2);
    let columns: [Rect; 3] = body.layout(&Layout::horizontal([Constraint::Fill(1); 3]));
    let inner_w = columns
        .iter()
        .map(|c| c.width)
        .min()
        .unwrap_or(0)
        .saturating_sub(2);
    // Leave the chart room (a third of the body on a tall terminal) when
    // that still gives one row a cell.
    let chart_share = (CHART_MIN_HEIGHT + 2).max(body.height / 3);
    let with_chart = spare_h.saturating_sub(chart_share);
    let h = if u32::from(with_chart) >= rows {
        with_chart
    } else {
        spare_h
    };
    let (cw, ch) = cell_size(inner_w, h, map.width(), map.height());
    let pane_h = clamp16(rows * u32::from(ch) + 2);
    let [panes_row, readout, chart] = body.layout(&Layout::vertical([
        Constraint::Length(pane_h),
        Constraint::Length(READOUT_HEIGHT),
        Constraint::Fill(1),
    ]));
    let panes: Vec<Rect> = columns
        .iter()
        .map(|c| Rect::new(c.x, panes_row.y, c.width, panes_row.height))
        .collect();
    let grids = panes
        .iter()
        .map(|p| grid_in(inner(*p), cw, ch, map))
        .collect();
    Screen {
        panes,
        grids,
        readout,
        chart: (chart.height >= CHART_MIN_HEIGHT).then_some(chart),
        spare: (chart.height > 0 && chart.height < CHART_MIN_HEIGHT).then_some(chart),
        legend: bottom_border(readout),
        ..frame
    }
}

/// One grid with every path, the chart beside it, the readout under them.
fn overlay(body: Rect, map: &Map, frame: Screen) -> Screen {
    let rows = side(map.height());
    let [top, readout] = body.layout(&Layout::vertical([
        Constraint::Fill(1),
        Constraint::Length(READOUT_HEIGHT),
    ]));
    let mut max_w = top.width * 3 / 5;
    if u32::from(max_w.saturating_sub(2)) < 2 * side(map.width()) {
        max_w = top.width;
    }
    let (cw, ch) = cell_size(
        max_w.saturating_sub(2),
        top.height.saturating_sub(2),
        map.width(),
        map.height(),
    );
    let pane_w = clamp16(side(map.width()) * u32::from(cw) + 2).min(top.width);
    let pane_h = clamp16(rows * u32::from(ch) + 2).min(top.height);
    let pane = Rect::new(top.x, top.y, pane_w, pane_h);
    let chart = Rect::new(top.x + pane_w, top.y, top.width - pane_w, top.height);
    let under = Rect::new(top.x, top.y + pane_h, pane_w, top.height - pane_h);
    Screen {
        panes: vec![pane],
        grids: vec![grid_in(inner(pane), cw, ch, map)],
        readout,
        chart: (chart.width >= 24 && chart.height >= CHART_MIN_HEIGHT).then_some(chart),
        spare: None,
        legend: if under.height > 0 {
            Rect::new(
                under.x + 1,
                under.y,
                under.width.saturating_sub(2),
                under.height,
            )
        } else {
            bottom_border(readout)
        },
        ..frame
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_maps_need_66_by_22() {
        assert_eq!(min_size(&Map::initial()), (66, 22));
        let big = Map::new(32, 32).unwrap();
        assert_eq!(min_size_in(&big, View::Panes), (198, 44));
        assert_eq!(min_size_in(&big, View::Overlay), (66, 44));
    }

    #[test]
    fn cells_round_trip_through_the_screen() {
        let map = Map::initial();
        for (w, h) in [(66, 22), (80, 24), (120, 40), (200, 60)] {
            for view in [View::Panes, View::Overlay] {
                let s = compute(Rect::new(0, 0, w, h), &map, view);
                assert!(s.too_small.is_none());
                for g in &s.grids {
                    assert!(g.cw >= 2 && g.ch >= 1);
                    assert!(
                        s.area
                            .contains(Position::new(g.area.right() - 1, g.area.bottom() - 1))
                    );
                    for i in 0..map.cells() {
                        let c = map.cell_at(i);
                        let r = g.rect(c);
                        assert_eq!(g.cell_at(r.x, r.y), Some(c));
                        assert_eq!(g.cell_at(r.right() - 1, r.bottom() - 1), Some(c));
                    }
                }
            }
        }
    }

    #[test]
    fn below_the_minimum_there_is_no_grid() {
        let s = compute(Rect::new(0, 0, 65, 22), &Map::initial(), View::Panes);
        assert_eq!(s.too_small, Some((66, 22)));
        assert!(s.grids.is_empty());
    }
}
