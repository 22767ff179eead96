//! Where everything goes on the screen, computed before drawing and kept
//! for input (which cell is under the pointer). A map that fits the panes
//! at 2 x 1 characters a cell is laid out whole, with cells as large as
//! the panes allow; a larger one is shown through a window at a zoom level
//! (`layout/grid.rs`), the whole map at the coarsest ("fit"), and a
//! minimap in the corner of the last grid while the window shows part of
//! it.

use ratatui::layout::{Constraint, Layout, Rect};

use evopath_engine::map::{Cell, Map};

mod grid;

pub use grid::{Grid, MAX_LEVEL, Scale, Window, window_at, window_in};

/// Three panes side by side, or all paths on one grid (the paper's Fig. 10).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    Panes,
    Overlay,
}

/// A zoom: the whole map, or a level (0 the closest, a cell of 2 x 1
/// characters).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Zoom {
    Fit,
    Level(u8),
}

/// How the map is looked at: the view, the zoom and where the window
/// starts (its bottom-left cell; the layout keeps it on the map).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Look {
    pub view: View,
    pub zoom: Zoom,
    pub origin: Cell,
}

impl Default for Look {
    fn default() -> Self {
        Look {
            view: View::Panes,
            zoom: Zoom::Fit,
            origin: Cell::new(0, 0),
        }
    }
}

/// The zoom levels on screen: `fit` is the level that shows the whole
/// map (0 when the map fits at 2 x 1 characters a cell or larger: no
/// other level), `level` the one shown.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Zooms {
    pub fit: u8,
    pub level: u8,
}

impl Zooms {
    /// Whether the map has zoom levels (it does not fit at 2 x 1).
    pub fn zoomable(&self) -> bool {
        self.fit > 0
    }
}

/// Height of the readout table on `map`: borders, header, three solvers
/// and the optimum, or on a map too large for the exact search the two
/// references.
pub fn readout_height(map: &Map) -> u16 {
    if map.cells() > evopath_engine::optimum::MAX_CELLS {
        8
    } else {
        7
    }
}
/// The chart is drawn only with at least this many rows.
pub const CHART_MIN_HEIGHT: u16 = 6;
/// Zoomed panes leave the chart its room only if they keep this many rows.
const ZOOMED_MIN_ROWS: u16 = 12;
/// The minimum terminal is that of a map of at most this many cells a side:
/// a larger map is zoomed out to fit.
const MIN_SIZE_CELLS: usize = 10;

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
    /// The zoom levels and the one shown.
    pub zooms: Zooms,
    /// The minimap (the whole map, inside a border) in the corner of the
    /// last grid, while the window shows only part of the map.
    pub minimap: Option<Grid>,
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

fn clamp16u(v: usize) -> u16 {
    u16::try_from(v).unwrap_or(u16::MAX)
}

/// The smallest terminal that shows this map: three panes of 2 x 1
/// character cells with borders, a title, the readout table, the status
/// line and the key bar; a map larger than 10 x 10 needs as much as that
/// one and is zoomed out. For the paper's 10 x 10 maps: 66 x 22.
pub fn min_size(map: &Map) -> (u16, u16) {
    min_size_in(map, View::Panes)
}

/// The smallest terminal for `view`: the overlay view needs one grid where
/// the panes need three.
pub fn min_size_in(map: &Map, view: View) -> (u16, u16) {
    let w = side(map.width().min(MIN_SIZE_CELLS));
    let h = side(map.height().min(MIN_SIZE_CELLS));
    let grids = match view {
        View::Panes => 3,
        View::Overlay => 1,
    };
    let width = (grids * (2 * w + 2)).max(60);
    let height = h + 2 + 1 + 1 + 1 + u32::from(readout_height(map));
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

/// Whether the whole map fits `w` x `h` characters at 2 x 1 a cell.
fn fits(w: u16, h: u16, map: &Map) -> bool {
    u32::from(w) >= 2 * side(map.width()) && u32::from(h) >= side(map.height())
}

/// The closest zoom level (from 1) that shows the whole map in `w` x `h`
/// characters.
fn fit_level(w: u16, h: u16, map: &Map) -> Option<u8> {
    (1..=MAX_LEVEL).find(|k| {
        let (cw, ch) = Scale::Chars(*k).chars_for(map.width(), map.height());
        cw <= usize::from(w) && ch <= usize::from(h)
    })
}

/// The grid of `map` at `scale` in `inner` from `origin`, as large as
/// `inner` allows, centred horizontally.
fn grid_in(inner: Rect, scale: Scale, map: &Map, origin: Cell) -> Grid {
    let window = window_in(inner, scale, (map.width(), map.height()), origin);
    let (gw, gh) = scale.chars_for(window.cols, window.rows);
    let width = clamp16u(gw).min(inner.width);
    let height = clamp16u(gh).min(inner.height);
    let x = inner.x + (inner.width - width) / 2;
    Grid {
        area: Rect::new(x, inner.y, width, height),
        room: inner,
        scale,
        window,
        width: map.width(),
        height: map.height(),
    }
}

/// The scale of a zoomed map whose whole shows at level `fit`.
fn zoomed(zoom: Zoom, fit: u8) -> Scale {
    match zoom {
        Zoom::Fit => Scale::of_level(fit),
        Zoom::Level(k) => Scale::of_level(k.min(fit)),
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

/// Lay out the screen for `map` as `look` has it.
pub fn compute(area: Rect, map: &Map, look: Look) -> Screen {
    let (min_w, min_h) = min_size_in(map, look.view);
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
    let mut screen = match look.view {
        View::Panes => panes(body, map, look, frame),
        View::Overlay => overlay(body, map, look, frame),
    };
    screen.minimap = screen
        .grids
        .last()
        .filter(|g| screen.zooms.zoomable() && !g.whole())
        .and_then(|g| minimap_in(g, map));
    screen
}

/// Three panes side by side over the readout, the chart under them.
fn panes(body: Rect, map: &Map, look: Look, frame: Screen) -> Screen {
    let rows = side(map.height());
    let spare_h = body.height.saturating_sub(readout_height(map) + 2);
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
    let (scale, fit, grid_h) = if fits(inner_w, h, map) {
        let (cw, ch) = cell_size(inner_w, h, map.width(), map.height());
        (Scale::Cells { cw, ch }, 0, clamp16(rows * u32::from(ch)))
    } else {
        // Zoomed: the whole map at the closest level that the panes' rows
        // allow if the chart keeps its least height, else at the level
        // that leaves the chart its room (if the panes keep enough rows).
        let height = |k: u8| Scale::of_level(k).chars_for(map.width(), map.height()).1;
        let close = fit_level(inner_w, spare_h, map).unwrap_or(MAX_LEVEL);
        let chart_keeps = usize::from(spare_h) >= height(close) + usize::from(CHART_MIN_HEIGHT);
        let roomy = (!chart_keeps && with_chart >= ZOOMED_MIN_ROWS)
            .then(|| fit_level(inner_w, with_chart, map))
            .flatten();
        let fit = roomy.unwrap_or(close);
        let fit_h = height(fit);
        (zoomed(look.zoom, fit), fit, clamp16u(fit_h).min(spare_h))
    };
    let pane_h = grid_h.saturating_add(2);
    let [panes_row, readout, chart] = body.layout(&Layout::vertical([
        Constraint::Length(pane_h),
        Constraint::Length(readout_height(map)),
        Constraint::Fill(1),
    ]));
    let panes: Vec<Rect> = columns
        .iter()
        .map(|c| Rect::new(c.x, panes_row.y, c.width, panes_row.height))
        .collect();
    let grids = panes
        .iter()
        .map(|p| grid_in(inner(*p), scale, map, look.origin))
        .collect();
    Screen {
        panes,
        grids,
        zooms: Zooms {
            fit,
            level: scale.level(),
        },
        readout,
        chart: (chart.height >= CHART_MIN_HEIGHT).then_some(chart),
        spare: (chart.height > 0 && chart.height < CHART_MIN_HEIGHT).then_some(chart),
        legend: bottom_border(readout),
        ..frame
    }
}

/// One grid with every path, the chart beside it, the readout under them.
fn overlay(body: Rect, map: &Map, look: Look, frame: Screen) -> Screen {
    let rows = side(map.height());
    let [top, readout] = body.layout(&Layout::vertical([
        Constraint::Fill(1),
        Constraint::Length(readout_height(map)),
    ]));
    let mut max_w = top.width * 3 / 5;
    if u32::from(max_w.saturating_sub(2)) < 2 * side(map.width()) {
        max_w = top.width;
    }
    let (pane, scale, fit) = if fits(max_w.saturating_sub(2), top.height.saturating_sub(2), map) {
        let (cw, ch) = cell_size(
            max_w.saturating_sub(2),
            top.height.saturating_sub(2),
            map.width(),
            map.height(),
        );
        let pane_w = clamp16(side(map.width()) * u32::from(cw) + 2).min(top.width);
        let pane_h = clamp16(rows * u32::from(ch) + 2).min(top.height);
        let pane = Rect::new(top.x, top.y, pane_w, pane_h);
        (pane, Scale::Cells { cw, ch }, 0)
    } else {
        // Zoomed: the grid takes three fifths of the width, the chart the rest.
        let pane = Rect::new(top.x, top.y, top.width * 3 / 5, top.height);
        let room = inner(pane);
        let fit = fit_level(room.width, room.height, map).unwrap_or(MAX_LEVEL);
        (pane, zoomed(look.zoom, fit), fit)
    };
    let (pane_w, pane_h) = (pane.width, pane.height);
    let chart = Rect::new(top.x + pane_w, top.y, top.width - pane_w, top.height);
    let under = Rect::new(top.x, top.y + pane_h, pane_w, top.height - pane_h);
    Screen {
        panes: vec![pane],
        grids: vec![grid_in(inner(pane), scale, map, look.origin)],
        zooms: Zooms {
            fit,
            level: scale.level(),
        },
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

/// The minimap in the bottom-right corner of `g`: the whole map at the
/// closest level that fits a third of the grid's width and half its
/// height, inside a border (the grid returned is inside it).
fn minimap_in(g: &Grid, map: &Map) -> Option<Grid> {
    let w = (g.area.width / 3).saturating_sub(2);
    let h = (g.area.height / 2).saturating_sub(2);
    if w < 4 || h < 2 {
        return None;
    }
    let scale = Scale::Chars(fit_level(w, h, map)?);
    let (cw, ch) = scale.chars_for(map.width(), map.height());
    let (cw, ch) = (clamp16u(cw), clamp16u(ch));
    let inner = Rect::new(
        g.area.right().checked_sub(cw + 1)?,
        g.area.bottom().checked_sub(ch + 1)?,
        cw,
        ch,
    );
    Some(grid_in(inner, scale, map, Cell::new(0, 0)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ratatui::layout::Position;

    fn look(view: View) -> Look {
        Look {
            view,
            ..Look::default()
        }
    }

    #[test]
    fn the_paper_maps_need_66_by_22() {
        assert_eq!(min_size(&Map::initial()), (66, 22));
        let big = Map::new(32, 32).unwrap();
        assert_eq!(min_size_in(&big, View::Panes), (66, 22));
        assert_eq!(min_size_in(&big, View::Overlay), (60, 22));
    }

    #[test]
    fn cells_round_trip_through_the_screen() {
        let map = Map::initial();
        for (w, h) in [(66, 22), (80, 24), (120, 40), (200, 60)] {
            for view in [View::Panes, View::Overlay] {
                let s = compute(Rect::new(0, 0, w, h), &map, look(view));
                assert!(s.too_small.is_none());
                assert!(!s.zooms.zoomable() && s.minimap.is_none());
                for g in &s.grids {
                    assert!(g.cell_width() >= 2 && g.whole());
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
    fn a_large_map_fits_at_its_coarsest_level_and_zooms_to_2_by_1() {
        let map = Map::new(256, 256).unwrap();
        let area = Rect::new(0, 0, 120, 40);
        let fit = compute(area, &map, look(View::Panes));
        assert_eq!(fit.zooms, Zooms { fit: 4, level: 4 });
        assert!(fit.grids.iter().all(Grid::whole));
        assert_eq!(fit.grids[0].scale.words(), "1 char = 8 x 16 cells");
        assert!(fit.minimap.is_none(), "the whole map is in view");
        let close = Look {
            zoom: Zoom::Level(0),
            origin: Cell::new(100, 100),
            ..look(View::Panes)
        };
        let s = compute(area, &map, close);
        assert_eq!(s.zooms, Zooms { fit: 4, level: 0 });
        let g = s.grids[0];
        assert_eq!((g.window.col, g.window.row), (100, 100));
        assert_eq!((g.window.cols, g.window.rows), (19, 16));
        assert!(s.minimap.is_some());
        let overlay = compute(area, &map, look(View::Overlay));
        assert!(overlay.zooms.zoomable() && overlay.chart.is_some());
    }

    #[test]
    fn below_the_minimum_there_is_no_grid() {
        let s = compute(Rect::new(0, 0, 65, 22), &Map::initial(), look(View::Panes));
        assert_eq!(s.too_small, Some((66, 22)));
        assert!(s.grids.is_empty());
    }
}
