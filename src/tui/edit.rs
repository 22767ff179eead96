//! Map edits the TUI offers: connected obstacle blocks, moving them, cells
//! along a drag, and the undo history.

use evopath_engine::map::{Cell, Change, Map};

/// The 4-connected block of obstacle cells that contains `cell` (empty if
/// `cell` is not an obstacle), in cell-number order; the search stops at
/// `limit` cells (a block of `limit` cells may be larger).
pub fn block_at(map: &Map, cell: Cell, limit: usize) -> Vec<Cell> {
    if !map.is_obstacle(cell) {
        return Vec::new();
    }
    let mut seen = vec![false; map.cells()];
    let idx = |c: Cell| c.row * map.width() + c.col;
    let mut stack = vec![cell];
    seen[idx(cell)] = true;
    let mut block = Vec::new();
    while let Some(c) = stack.pop() {
        block.push(c);
        if block.len() >= limit {
            break;
        }
        for (dc, dr) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
            if let Some(n) = offset(map, c, dc, dr)
                && map.is_obstacle(n)
                && !seen[idx(n)]
            {
                seen[idx(n)] = true;
                stack.push(n);
            }
        }
    }
    block.sort_by_key(|c| map.number(*c));
    block
}

/// `cell` moved by (dc, dr), if that stays on the map.
pub fn offset(map: &Map, cell: Cell, dc: i64, dr: i64) -> Option<Cell> {
    let col = i64::try_from(cell.col).ok()? + dc;
    let row = i64::try_from(cell.row).ok()? + dr;
    let c = Cell::new(usize::try_from(col).ok()?, usize::try_from(row).ok()?);
    map.contains(c).then_some(c)
}

/// The signed shift from `from` to `to`.
pub fn shift(from: Cell, to: Cell) -> (i64, i64) {
    (
        to.col as i64 - from.col as i64,
        to.row as i64 - from.row as i64,
    )
}

/// Where `block` lands when shifted by (dc, dr), if it fits: on the map, off
/// start and target, and on cells that are free or part of the block.
pub fn landing(map: &Map, block: &[Cell], (dc, dr): (i64, i64)) -> Option<Vec<Cell>> {
    let own: std::collections::HashSet<Cell> = block.iter().copied().collect();
    block
        .iter()
        .map(|c| {
            let n = offset(map, *c, dc, dr)?;
            let fits = n != map.start && n != map.target && (map.is_free(n) || own.contains(&n));
            fits.then_some(n)
        })
        .collect()
}

/// The block shifted by (dc, dr), clipped to the map (for the ghost).
pub fn ghost(map: &Map, block: &[Cell], (dc, dr): (i64, i64)) -> Vec<Cell> {
    block
        .iter()
        .filter_map(|c| offset(map, *c, dc, dr))
        .collect()
}

/// Move `block` to `to` (as found by [`landing`]) with the engine's own
/// event change, the same as a map file's `move`. A move that does not fit
/// leaves the map as it was.
pub fn move_block(map: &mut Map, block: &[Cell], to: &[Cell]) {
    let _ = map.apply(&Change::Move {
        from: block.to_vec(),
        to: to.to_vec(),
    });
}

/// The cells on the straight line from `a` to `b`, both included
/// (Bresenham), so a fast drag leaves no gaps.
pub fn line(a: Cell, b: Cell) -> Vec<Cell> {
    let (mut x, mut y) = (a.col as i64, a.row as i64);
    let (x1, y1) = (b.col as i64, b.row as i64);
    let (dx, dy) = ((x1 - x).abs(), -(y1 - y).abs());
    let (sx, sy) = (if x < x1 { 1 } else { -1 }, if y < y1 { 1 } else { -1 });
    let mut err = dx + dy;
    let mut out = Vec::new();
    loop {
        out.push(Cell::new(x as usize, y as usize));
        if x == x1 && y == y1 {
            return out;
        }
        let e2 = 2 * err;
        if e2 >= dy {
            err += dy;
            x += sx;
        }
        if e2 <= dx {
            err += dx;
            y += sy;
        }
    }
}

/// A state to return to: the map and how many event steps were applied.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    pub map: Map,
    pub step: u32,
}

/// Undo and redo stacks of whole snapshots: the last 500 edits, or fewer
/// on a large map (no more than [`MAX_HISTORY_CELLS`] cells in all, 47
/// snapshots of a 1024 x 1024 map).
#[derive(Clone, Debug, Default)]
pub struct History {
    undo: Vec<Snapshot>,
    redo: Vec<Snapshot>,
    /// Changes of the history so far (pushes, undos, redos, clears).
    count: u64,
}

const MAX_HISTORY: usize = 500;

/// The most cells the undo history keeps, all snapshots together (a cell
/// is a byte of a map's obstacles).
pub const MAX_HISTORY_CELLS: usize = 50_000_000;

impl History {
    /// Remember the state before an edit.
    pub fn push(&mut self, before: Snapshot) {
        self.count += 1;
        self.undo.push(before);
        self.redo.clear();
        let cells = |h: &Vec<Snapshot>| h.iter().map(|s| s.map.cells()).sum::<usize>();
        while self.undo.len() > 1
            && (self.undo.len() > MAX_HISTORY || cells(&self.undo) > MAX_HISTORY_CELLS)
        {
            self.undo.remove(0);
        }
    }

    pub fn undo(&mut self, now: Snapshot) -> Option<Snapshot> {
        let prev = self.undo.pop()?;
        self.count += 1;
        self.redo.push(now);
        Some(prev)
    }

    pub fn redo(&mut self, now: Snapshot) -> Option<Snapshot> {
        let next = self.redo.pop()?;
        self.count += 1;
        self.undo.push(now);
        Some(next)
    }

    pub fn clear(&mut self) {
        self.count += 1;
        self.undo.clear();
        self.redo.clear();
    }

    /// How many times the history changed: equal counts mean no step was
    /// added, undone or redone in between.
    pub fn count(&self) -> u64 {
        self.count
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_initial_maps_block_62_72_is_two_cells() {
        let map = Map::initial();
        let Some(c) = map.cell(62) else {
            panic!("62 is on the map")
        };
        let block: Vec<usize> = block_at(&map, c, usize::MAX)
            .iter()
            .map(|c| map.number(*c))
            .collect();
        assert_eq!(block, vec![62, 72]);
    }

    #[test]
    fn line_has_no_gaps() {
        let l = line(Cell::new(0, 0), Cell::new(5, 2));
        assert_eq!(l.first(), Some(&Cell::new(0, 0)));
        assert_eq!(l.last(), Some(&Cell::new(5, 2)));
        for w in l.windows(2) {
            assert!(w[0].col.abs_diff(w[1].col) <= 1 && w[0].row.abs_diff(w[1].row) <= 1);
        }
    }
}
