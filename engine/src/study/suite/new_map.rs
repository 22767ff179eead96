//! A new map in two keys (the TUI's `N`): the suite's generators at a size
//! and a seed of the user's, with start and target joined by a path.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::generate::{
    blank, far_pair, maze_of, place_ends, plan_as_large, rooms_of, scatter_blocks,
};
use crate::map::{Cell, LARGE_MAP_CELLS, Map};
use crate::objective::Segments;
use crate::planning::fewest_links;

/// What a new map holds: the suite's generators at a size of the user's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Layout {
    /// No obstacles.
    Empty,
    /// Blocks of 1-4 cells, as the paper's maps have, covering this share
    /// of the cells (0 to 0.6).
    Random(f64),
    /// A maze of corridors 2 cells wide with some loops (the `mazes` family).
    Maze,
    /// Rooms joined by doors (the `rooms` family), about one room every 8
    /// cells each way.
    Rooms,
}

impl Layout {
    pub fn name(self) -> &'static str {
        match self {
            Layout::Empty => "empty",
            Layout::Random(_) => "random",
            Layout::Maze => "maze",
            Layout::Rooms => "rooms",
        }
    }
}

/// The smallest and largest side of a new map.
pub const NEW_MAP_SIDES: std::ops::RangeInclusive<usize> = 10..=1024;

/// A new map of `width` x `height` cells holding `layout`, drawn from
/// `seed`, with start and target on free cells joined by a path (through
/// free cells, side to side): in opposite corners of an empty map, else far
/// apart. m is one more than the fewest waypoints of a feasible path for a
/// maze or rooms (at least 2, at most 16), 3 otherwise; a map over
/// [`LARGE_MAP_CELLS`] cells plans as large maps do
/// ([`crate::map::Planner::for_large_maps`]: `waypoints = "auto"`). Sides outside
/// [`NEW_MAP_SIDES`] are refused.
pub fn new_map(width: usize, height: usize, layout: Layout, seed: u64) -> Result<Map, String> {
    let sides = NEW_MAP_SIDES;
    if !sides.contains(&width) || !sides.contains(&height) {
        return Err(format!(
            "a new map has {} to {} cells a side, not {width} x {height}",
            sides.start(),
            sides.end()
        ));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut map = match layout {
        Layout::Empty => {
            let mut map = blank(width, height);
            place_ends(&mut map, Cell::new(0, 0), Cell::new(width - 1, height - 1));
            map
        }
        Layout::Random(density) => {
            let density = density.clamp(0.0, 0.6);
            let mut map = blank(width, height);
            let (s, t) = far_pair(&mut rng, width, height, (width + height) / 2);
            place_ends(&mut map, s, t);
            scatter_blocks(&mut rng, &mut map, density);
            map
        }
        Layout::Maze => maze_of(&mut rng, width, height, 2),
        Layout::Rooms => {
            let rooms = |side: usize| (side / 8).clamp(2, 16);
            rooms_of(&mut rng, width, height, rooms(width), rooms(height))
        }
    };
    // The target goes to the farthest cell the start reaches, should the
    // obstacles cut it off.
    if let Some(t) = reachable_target(&map) {
        let start = map.start;
        place_ends(&mut map, start, t);
    }
    if map.cells() > LARGE_MAP_CELLS {
        plan_as_large(&mut map);
    } else if matches!(layout, Layout::Maze | Layout::Rooms) {
        let segments = Segments::of(&map);
        map.planner.waypoints =
            fewest_links(&map, &segments).map_or(16, |links| links.clamp(2, 16));
        let (w, h, m) = (map.width(), map.height(), map.planner.waypoints);
        map.objective.penalty = map
            .objective
            .penalty
            .max(10.0 * (w + h) as f64 * (m + 1) as f64);
    }
    let size = format!("{width} x {height}");
    map.name = match layout {
        Layout::Empty => format!("Empty {size}"),
        Layout::Random(d) => format!("Random {size}, {:.0}% obstacles", d * 100.0),
        Layout::Maze => format!("Maze {size}"),
        Layout::Rooms => format!("Rooms {size}"),
    };
    map.description = format!(
        "A new {} map of {size} cells drawn from seed {seed}.",
        layout.name()
    );
    Ok(map)
}

/// When the target is cut off from the start (moving side to side through
/// free cells), the free cell the start reaches that is farthest from it;
/// none when the target is reached.
fn reachable_target(map: &Map) -> Option<Cell> {
    let (w, h) = (map.width(), map.height());
    let mut seen = vec![false; w * h];
    let at = |c: Cell| c.row * w + c.col;
    let mut queue = std::collections::VecDeque::from([map.start]);
    seen[at(map.start)] = true;
    let mut last = map.start;
    while let Some(c) = queue.pop_front() {
        if c == map.target {
            return None;
        }
        last = c;
        let mut next = Vec::with_capacity(4);
        if c.col > 0 {
            next.push(Cell::new(c.col - 1, c.row));
        }
        if c.col + 1 < w {
            next.push(Cell::new(c.col + 1, c.row));
        }
        if c.row > 0 {
            next.push(Cell::new(c.col, c.row - 1));
        }
        if c.row + 1 < h {
            next.push(Cell::new(c.col, c.row + 1));
        }
        for n in next {
            if !seen[at(n)] && !map.is_obstacle(n) {
                seen[at(n)] = true;
                queue.push_back(n);
            }
        }
    }
    (last != map.start).then_some(last)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_map_of_each_layout_joins_start_and_target() {
        let layouts = [
            Layout::Empty,
            Layout::Random(0.3),
            Layout::Random(0.6),
            Layout::Maze,
            Layout::Rooms,
        ];
        for layout in layouts {
            for (w, h) in [(10, 10), (23, 14), (40, 30)] {
                for seed in 1..=5 {
                    let Ok(map) = new_map(w, h, layout, seed) else {
                        panic!("{layout:?} {w}x{h}")
                    };
                    assert_eq!((map.width(), map.height()), (w, h));
                    assert!(!map.is_obstacle(map.start) && !map.is_obstacle(map.target));
                    assert_ne!(map.start, map.target);
                    assert_eq!(
                        reachable_target(&map),
                        None,
                        "{layout:?} {w}x{h} seed {seed}"
                    );
                    assert_eq!(new_map(w, h, layout, seed).ok(), Some(map.clone()));
                    let obstacles = map.obstacles().count();
                    match layout {
                        Layout::Empty => assert_eq!(obstacles, 0),
                        _ => assert!(obstacles > 0, "{layout:?}"),
                    }
                }
            }
        }
        assert!(new_map(9, 10, Layout::Empty, 1).is_err());
    }
}
