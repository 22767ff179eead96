//! Where the obstacles are at every zoom, without looking at every cell:
//! a pyramid of obstacle counts over square blocks of 2 x 2, 4 x 4, ...
//! cells, so that a zoomed-out frame asks one count a Braille dot
//! (O(characters on screen), whatever the map's size). Built once per map
//! version (O(cells)) and kept in step cell by cell while the mouse paints.

use evopath_engine::map::{Cell, Map};

/// Obstacle counts of the blocks of each size `2^j` (level `j`, from 1:
/// level 0 is the map itself).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Occupancy {
    width: usize,
    height: usize,
    /// `levels[j - 1]` holds level `j`: `side(j)` columns a row, rows from
    /// the bottom.
    levels: Vec<Vec<u32>>,
}

/// How many blocks of `2^j` cells cover `n` cells.
fn blocks(n: usize, j: u32) -> usize {
    n.div_ceil(1 << j)
}

impl Occupancy {
    /// The pyramid of `map`'s obstacles, up to the level of one block for
    /// the whole map.
    pub fn of(map: &Map) -> Self {
        let (width, height) = (map.width(), map.height());
        let mut levels: Vec<Vec<u32>> = Vec::new();
        let top = usize::BITS - width.max(height).saturating_sub(1).leading_zeros();
        for j in 1..=top.max(1) {
            let (w, h) = (blocks(width, j), blocks(height, j));
            let mut level = vec![0u32; w * h];
            match levels.last() {
                None => {
                    for c in map.obstacles() {
                        level[(c.row / 2) * w + c.col / 2] += 1;
                    }
                }
                Some(below) => {
                    let bw = blocks(width, j - 1);
                    for (i, n) in below.iter().enumerate() {
                        if *n > 0 {
                            let (c, r) = (i % bw, i / bw);
                            level[(r / 2) * w + c / 2] += n;
                        }
                    }
                }
            }
            levels.push(level);
        }
        Occupancy {
            width,
            height,
            levels,
        }
    }

    /// Whether this pyramid is of a map of that size.
    pub fn fits(&self, map: &Map) -> bool {
        self.width == map.width() && self.height == map.height()
    }

    /// One cell became an obstacle (`obstacle`) or was freed; the caller
    /// says only real changes.
    pub fn changed(&mut self, cell: Cell, obstacle: bool) {
        if cell.col >= self.width || cell.row >= self.height {
            return;
        }
        for (k, level) in self.levels.iter_mut().enumerate() {
            let j = u32::try_from(k + 1).unwrap_or(u32::MAX);
            let w = blocks(self.width, j);
            let at = (cell.row >> j) * w + (cell.col >> j);
            if let Some(n) = level.get_mut(at) {
                *n = if obstacle {
                    n.saturating_add(1)
                } else {
                    n.saturating_sub(1)
                };
            }
        }
    }

    /// Whether block (`col`, `row`) of level `j` (its cells
    /// `col * 2^j ..`, `row * 2^j ..`) holds an obstacle; level 0 asks the
    /// map. Blocks off the map hold none.
    pub fn any(&self, map: &Map, j: u32, col: usize, row: usize) -> bool {
        if j == 0 {
            return map.is_obstacle(Cell::new(col, row));
        }
        let Some(level) = self
            .levels
            .get(usize::try_from(j - 1).unwrap_or(usize::MAX))
        else {
            // A block larger than the map: the first holds the whole map.
            return col == 0 && row == 0 && self.total() > 0;
        };
        let (w, h) = (blocks(self.width, j), blocks(self.height, j));
        col < w && row < h && level[row * w + col] > 0
    }

    /// Obstacle cells on the whole map.
    pub fn total(&self) -> u32 {
        self.levels
            .last()
            .map_or(0, |top| top.iter().copied().sum())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The brute-force answer: any obstacle in the block.
    fn any_slow(map: &Map, j: u32, col: usize, row: usize) -> bool {
        let s = 1usize << j;
        (col * s..(col + 1) * s)
            .flat_map(|c| (row * s..(row + 1) * s).map(move |r| Cell::new(c, r)))
            .any(|c| map.is_obstacle(c))
    }

    fn scattered(width: usize, height: usize) -> Map {
        let Ok(mut map) = Map::new(width, height) else {
            panic!("a {width} x {height} map");
        };
        let mut x = 7u64;
        for i in 0..map.cells() {
            x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            if (x >> 60) == 0 {
                map.set_obstacle(map.cell_at(i), true);
            }
        }
        map
    }

    #[test]
    fn every_block_agrees_with_its_cells_and_follows_edits() {
        for (w, h) in [(10, 10), (37, 5), (64, 64), (3, 70)] {
            let mut map = scattered(w, h);
            let mut occ = Occupancy::of(&map);
            let mut x = 3u64;
            for _ in 0..50 {
                x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
                let c = map.cell_at(usize::try_from(x >> 33).unwrap_or(0) % map.cells());
                let now = !map.is_obstacle(c);
                if map.set_obstacle(c, now) {
                    occ.changed(c, now);
                }
            }
            assert_eq!(occ, Occupancy::of(&map), "{w} x {h}: kept in step");
            for j in 0..=7 {
                for col in 0..blocks(w, j) + 1 {
                    for row in 0..blocks(h, j) + 1 {
                        assert_eq!(
                            occ.any(&map, j, col, row),
                            any_slow(&map, j, col, row),
                            "{w} x {h}, level {j}, block ({col}, {row})"
                        );
                    }
                }
            }
            assert_eq!(occ.total() as usize, map.obstacles().count());
        }
    }
}
