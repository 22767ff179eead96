//! The families drawn for big maps (any size from 32 x 32 to the map
//! limit): caves grown by a cellular automaton, a city of street blocks,
//! rooms of a recursive division joined by doors, and scattered
//! rectangular blocks. Each draws the obstacles of a w x h grid from its
//! random stream and puts start and target in the largest connected region
//! (the benchmark's moves: 8-connected without corner cutting), far apart:
//! the ends of a double sweep of breadth-first searches from a drawn cell
//! of that region.
//!
//! Cells are indices `row * w + col`, row 0 at the bottom, as the map's.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use crate::reference::Grid;

/// A drawn grid: which cells are obstacles, and the start and target
/// cells (free, connected, far apart).
pub(super) struct Drawn {
    pub blocked: Vec<bool>,
    pub start: usize,
    pub target: usize,
}

/// Caves: every cell an obstacle with probability 0.45 (the border
/// always), then five rounds of the 4-5 rule (a cell becomes an obstacle
/// when at least 5 of the 9 cells of its 3 x 3 block are, cells off the
/// map counting as obstacles); the free cells outside the largest region
/// are filled.
pub(super) fn caves(rng: &mut ChaCha8Rng, w: usize, h: usize) -> Drawn {
    let border = |i: usize| {
        let (c, r) = (i % w, i / w);
        c == 0 || r == 0 || c + 1 == w || r + 1 == h
    };
    let fill = rng.random_range(0.42..=0.48);
    let mut blocked: Vec<bool> = (0..w * h)
        .map(|i| border(i) || rng.random::<f64>() < fill)
        .collect();
    for _ in 0..5 {
        blocked = (0..w * h)
            .map(|i| {
                let (c, r) = ((i % w) as isize, (i / w) as isize);
                let mut walls = 0;
                for dr in -1..=1 {
                    for dc in -1..=1 {
                        let (cc, rr) = (c + dc, r + dr);
                        let off = cc < 0 || rr < 0 || cc >= w as isize || rr >= h as isize;
                        if off || blocked[rr as usize * w + cc as usize] {
                            walls += 1;
                        }
                    }
                }
                border(i) || walls >= 5
            })
            .collect();
    }
    ends(rng, w, h, blocked, true)
}

/// A city: streets 2 or 3 cells wide around blocks of 10 to 24 cells a
/// side; about one block in eight is a park (free), every other holds one
/// to three buildings side by side along its longer side, each a rectangle
/// one cell in from its lot (a pavement around it).
pub(super) fn city(rng: &mut ChaCha8Rng, w: usize, h: usize) -> Drawn {
    let street = rng.random_range(2..=3);
    let xs = intervals(rng, w, street);
    let ys = intervals(rng, h, street);
    let mut blocked = vec![false; w * h];
    let mut fill = |x0: usize, x1: usize, y0: usize, y1: usize| {
        for r in y0..y1 {
            for c in x0..x1 {
                blocked[r * w + c] = true;
            }
        }
    };
    for &(x0, x1) in &xs {
        for &(y0, y1) in &ys {
            if rng.random_range(0..8) == 0 {
                continue;
            }
            let wide = x1 - x0 >= y1 - y0;
            let (lo, hi) = if wide { (x0, x1) } else { (y0, y1) };
            let lots = rng.random_range(1..=3).min((hi - lo) / 4).max(1);
            let mut cuts: Vec<usize> = (1..lots).map(|k| lo + k * (hi - lo) / lots).collect();
            cuts.insert(0, lo);
            cuts.push(hi);
            for pair in cuts.windows(2) {
                let (a, b) = (pair[0] + 1, pair[1].saturating_sub(1));
                if b <= a {
                    continue;
                }
                if wide {
                    if y1 - y0 > 2 {
                        fill(a, b, y0 + 1, y1 - 1);
                    }
                } else if x1 - x0 > 2 {
                    fill(x0 + 1, x1 - 1, a, b);
                }
            }
        }
    }
    ends(rng, w, h, blocked, false)
}

/// The blocks between streets along one side: (first, end) of each, the
/// map's edge closing the last.
fn intervals(rng: &mut ChaCha8Rng, side: usize, street: usize) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut at = rng.random_range(0..=street);
    while at + 4 <= side {
        let end = (at + rng.random_range(10..=24)).min(side);
        out.push((at, end));
        at = end + street;
    }
    out
}

/// Rooms by recursive division: a region at least twice the smallest room
/// (6 to 10 cells) plus a wall across is split by a wall one cell thick
/// across its longer side, with a door of 1 to 3 cells in it. A wall
/// never ends beside a door of the walls around its region, so every room
/// is reached.
pub(super) fn doors(rng: &mut ChaCha8Rng, w: usize, h: usize) -> Drawn {
    let least = rng.random_range(6..=10);
    let mut blocked = vec![false; w * h];
    let mut regions = vec![(0, 0, w, h)];
    while let Some((x0, y0, x1, y1)) = regions.pop() {
        let (rw, rh) = (x1 - x0, y1 - y0);
        let across_x = match rw.cmp(&rh) {
            std::cmp::Ordering::Greater => true,
            std::cmp::Ordering::Less => false,
            std::cmp::Ordering::Equal => rng.random_range(0..2) == 0,
        };
        // A wall at column p (or row p) from (lo..hi) on the other axis.
        let (first, end, lo, hi) = if across_x {
            (x0, x1, y0, y1)
        } else {
            (y0, y1, x0, x1)
        };
        if end - first < 2 * least + 1 {
            continue;
        }
        let at = |p: usize, q: usize| if across_x { q * w + p } else { p * w + q };
        let free_beside = |blocked: &[bool], p: usize, q: Option<usize>| {
            q.is_some_and(|q| q < if across_x { h } else { w } && !blocked[at(p, q)])
        };
        let candidates: Vec<usize> = (first + least..end - least)
            .filter(|&p| {
                !free_beside(&blocked, p, lo.checked_sub(1)) && !free_beside(&blocked, p, Some(hi))
            })
            .collect();
        if candidates.is_empty() {
            continue;
        }
        let p = candidates[rng.random_range(0..candidates.len())];
        for q in lo..hi {
            blocked[at(p, q)] = true;
        }
        let width = rng.random_range(1..=3).min(hi - lo);
        let door = rng.random_range(lo..=hi - width);
        for q in door..door + width {
            blocked[at(p, q)] = false;
        }
        if across_x {
            regions.push((x0, y0, p, y1));
            regions.push((p + 1, y0, x1, y1));
        } else {
            regions.push((x0, y0, x1, p));
            regions.push((x0, p + 1, x1, y1));
        }
    }
    ends(rng, w, h, blocked, false)
}

/// Scattered blocks: rectangles of 2 cells up to a tenth of the shorter
/// side (at least 3), placed anywhere (they may overlap) until 15-30% of
/// the cells are obstacles.
pub(super) fn blocks(rng: &mut ChaCha8Rng, w: usize, h: usize) -> Drawn {
    let density = rng.random_range(0.15..=0.30);
    let wanted = (density * (w * h) as f64) as usize;
    let largest = (w.min(h) / 10).max(3);
    let mut blocked = vec![false; w * h];
    let mut placed = 0;
    for _ in 0..w * h {
        if placed >= wanted {
            break;
        }
        let (bw, bh) = (rng.random_range(2..=largest), rng.random_range(2..=largest));
        let (c0, r0) = (rng.random_range(0..w), rng.random_range(0..h));
        for r in r0..(r0 + bh).min(h) {
            for c in c0..(c0 + bw).min(w) {
                if !blocked[r * w + c] {
                    blocked[r * w + c] = true;
                    placed += 1;
                }
            }
        }
    }
    ends(rng, w, h, blocked, false)
}

/// Start and target far apart in the largest region of free cells; with
/// `fill`, the free cells of every other region become obstacles. A grid
/// with no two connected free cells is cleared first (no family draws
/// one on the sizes it takes, but the ends must exist).
fn ends(rng: &mut ChaCha8Rng, w: usize, h: usize, mut blocked: Vec<bool>, fill: bool) -> Drawn {
    let mut region = largest_region(w, h, &blocked);
    if region.len() < 2 {
        blocked.iter_mut().for_each(|b| *b = false);
        region = (0..w * h).collect();
    }
    if fill {
        let mut keep = vec![false; w * h];
        region.iter().for_each(|&i| keep[i] = true);
        for (i, b) in blocked.iter_mut().enumerate() {
            *b = !keep[i];
        }
    }
    let grid = grid_of(w, h, &blocked);
    let from = region[rng.random_range(0..region.len())];
    let start = farthest(&grid, from);
    let target = farthest(&grid, start);
    Drawn {
        blocked,
        start,
        target,
    }
}

fn grid_of(w: usize, h: usize, blocked: &[bool]) -> Grid {
    Grid {
        width: w,
        height: h,
        free: blocked.iter().map(|b| !b).collect(),
    }
}

/// Breadth-first search over the benchmark's moves from `from`: the hops
/// to every cell (usize::MAX where it does not reach).
fn hops(grid: &Grid, from: usize) -> Vec<usize> {
    let mut dist = vec![usize::MAX; grid.width * grid.height];
    let mut queue = std::collections::VecDeque::from([from]);
    dist[from] = 0;
    let mut moves = [(0, false); 8];
    while let Some(i) = queue.pop_front() {
        let n = grid.moves(i, &mut moves);
        for &(j, _) in &moves[..n] {
            if dist[j] == usize::MAX {
                dist[j] = dist[i] + 1;
                queue.push_back(j);
            }
        }
    }
    dist
}

/// The cell most hops from `from` (the lowest index of those).
fn farthest(grid: &Grid, from: usize) -> usize {
    let dist = hops(grid, from);
    let mut best = from;
    for (i, &d) in dist.iter().enumerate() {
        if d != usize::MAX && d > dist[best] {
            best = i;
        }
    }
    best
}

/// The cells of the largest region of free cells (the first of that size
/// by index), in index order.
fn largest_region(w: usize, h: usize, blocked: &[bool]) -> Vec<usize> {
    let grid = grid_of(w, h, blocked);
    let mut seen = vec![false; w * h];
    let mut best: Vec<usize> = Vec::new();
    let mut moves = [(0, false); 8];
    for i in 0..w * h {
        if blocked[i] || seen[i] {
            continue;
        }
        seen[i] = true;
        let mut cells = vec![i];
        let mut next = 0;
        while let Some(&c) = cells.get(next) {
            next += 1;
            let n = grid.moves(c, &mut moves);
            for &(j, _) in &moves[..n] {
                if !seen[j] {
                    seen[j] = true;
                    cells.push(j);
                }
            }
        }
        if cells.len() > best.len() {
            best = cells;
        }
    }
    best.sort_unstable();
    best
}
