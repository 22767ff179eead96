//! The suite's families of maps, each a rule for drawing one map from a
//! random stream: maps like the paper's, mazes and rooms, and for big maps
//! caves, a city, rooms joined by doors and scattered blocks
//! (`families`). Map `i` of a suite with seed `s` is drawn from ChaCha8
//! seeded with `s` on stream `i`, at the family's own sizes or at one size
//! given for every map.

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use super::families;
use crate::map::{Cell, LARGE_MAP_CELLS, MAX_SIDE, Map, Planner, movingai};
use crate::objective::Segments;
use crate::planning::{self, fewest_links};

/// A family of generated maps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Family {
    /// Maps like the paper's: 6 to 12 cells a side, blocks of 1-4 cells at
    /// 10-35% density, weights and k drawn around the paper's, m of 2 to 4.
    Paper,
    /// Mazes of corridors 2 or 3 cells wide with some loops, 16 to 32 cells
    /// a side.
    Mazes,
    /// A grid of rooms joined by doors, 16 to 32 cells a side.
    Rooms,
    /// Caves grown by a cellular automaton (256 x 256 unless told).
    Caves,
    /// City blocks: a street grid with blocks of buildings.
    City,
    /// Rooms of a recursive division joined by doors.
    Doors,
    /// Scattered rectangular blocks.
    Blocks,
}

impl Family {
    pub const ALL: [Family; 7] = [
        Family::Paper,
        Family::Mazes,
        Family::Rooms,
        Family::Caves,
        Family::City,
        Family::Doors,
        Family::Blocks,
    ];

    /// The families of small maps, whose sizes are drawn (and whose maps
    /// have an exact optimum unless a size is given).
    pub const SMALL: [Family; 3] = [Family::Paper, Family::Mazes, Family::Rooms];

    /// The families drawn for big maps, at one size for every map.
    pub const LARGE: [Family; 4] = [Family::Caves, Family::City, Family::Doors, Family::Blocks];

    pub fn name(self) -> &'static str {
        match self {
            Family::Paper => "paper",
            Family::Mazes => "mazes",
            Family::Rooms => "rooms",
            Family::Caves => "caves",
            Family::City => "city",
            Family::Doors => "doors",
            Family::Blocks => "blocks",
        }
    }

    /// What the family draws, in one line.
    pub fn describe(self) -> &'static str {
        match self {
            Family::Paper => {
                "6-12 cells a side, blocks of 1-4 cells at 10-35% density, alpha and beta in [0.5, 2], gamma in [5, 20], k in [0.25, 1], m of 2 to 4"
            }
            Family::Mazes => {
                "16-32 cells a side, corridors 2-3 cells wide with some loops, k in [0.25, 0.75], m one more than the fewest waypoints of a feasible path"
            }
            Family::Rooms => {
                "16-32 cells a side, 2-4 x 2-4 rooms with doors 1-2 cells wide, k in [0.25, 0.75], m one more than the fewest waypoints of a feasible path"
            }
            Family::Caves => {
                "caves of a cellular automaton (42-48% fill, five rounds of the 4-5 rule), only the largest cave kept"
            }
            Family::City => {
                "streets 2-3 cells wide around blocks of 10-24 cells, each with 1-3 buildings or a park"
            }
            Family::Doors => {
                "rooms of a recursive division (rooms of 6-10 cells or more), walls one cell thick with doors of 1-3 cells"
            }
            Family::Blocks => {
                "rectangular blocks of 2 cells up to a tenth of the side, scattered at 15-30% density"
            }
        }
    }

    /// How many maps a suite of this family has unless told.
    pub fn default_maps(self) -> usize {
        match self {
            Family::Paper => 200,
            Family::Mazes | Family::Rooms => 20,
            Family::Caves | Family::City | Family::Doors | Family::Blocks => 10,
        }
    }

    /// The size of every map unless told: None for the small families,
    /// which draw theirs.
    pub fn default_size(self) -> Option<(usize, usize)> {
        match self {
            Family::Paper | Family::Mazes | Family::Rooms => None,
            Family::Caves | Family::City | Family::Doors | Family::Blocks => Some((256, 256)),
        }
    }

    /// The least side a size given for this family may have (the most is
    /// the map's limit, [`MAX_SIDE`]).
    pub fn min_side(self) -> usize {
        match self {
            Family::Paper => 6,
            Family::Mazes | Family::Rooms => 16,
            Family::Caves | Family::City | Family::Doors | Family::Blocks => 32,
        }
    }

    /// Whether this family takes maps of `w` x `h`; the reason when not.
    pub fn check_size(self, w: usize, h: usize) -> Result<(), String> {
        let lo = self.min_side();
        if (lo..=MAX_SIDE).contains(&w) && (lo..=MAX_SIDE).contains(&h) {
            Ok(())
        } else {
            Err(format!(
                "the {self} family takes sides of {lo} to {MAX_SIDE} cells, not {w}x{h}"
            ))
        }
    }
}

impl fmt::Display for Family {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Family {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Family::ALL
            .into_iter()
            .find(|f| f.name() == s)
            .ok_or_else(|| {
                format!(
                    "unknown family {s:?} (use paper, mazes, rooms, caves, city, doors or blocks)"
                )
            })
    }
}

/// One generated map and its segment geometry (already partly computed
/// for the larger families, whose m is chosen by looking at it).
#[derive(Clone, Debug)]
pub struct Generated {
    pub map: Map,
    pub segments: Arc<Segments>,
}

/// Map `index` of the suite of `family` with seed `seed`, at the family's
/// own sizes.
pub fn generate(family: Family, seed: u64, index: usize) -> Generated {
    generate_sized(family, seed, index, None)
}

/// Map `index` of the suite of `family` with seed `seed`, `size` (w, h)
/// cells when given (checked by [`Family::check_size`]; the small families
/// then draw everything but their sides as they would), else the family's
/// own. Maps over [`LARGE_MAP_CELLS`] cells plan as large maps do
/// ([`Planner::for_large_maps`]: `waypoints = "auto"`, m chosen from the
/// any-angle path when a run starts) with the importer's penalty.
pub fn generate_sized(
    family: Family,
    seed: u64,
    index: usize,
    size: Option<(usize, usize)>,
) -> Generated {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index as u64);
    let size = size.or(family.default_size());
    let mut generated = match family {
        Family::Paper => {
            let mut map = paper_map(&mut rng, size);
            if map.cells() > LARGE_MAP_CELLS {
                plan_as_large(&mut map);
            }
            let segments = Segments::of(&map);
            Generated { map, segments }
        }
        Family::Mazes => with_fewest_links(&mut rng, |r| maze_map(r, size)),
        Family::Rooms => with_fewest_links(&mut rng, |r| rooms_map(r, size)),
        Family::Caves | Family::City | Family::Doors | Family::Blocks => {
            let (w, h) = size.unwrap_or((256, 256));
            large_map(&mut rng, family, w, h)
        }
    };
    let m = if generated.map.planner.waypoints_auto {
        let resolved = planning::resolved_with(&generated.map, &generated.segments);
        format!("m = auto ({})", resolved.planner.waypoints)
    } else {
        format!("m = {}", generated.map.planner.waypoints)
    };
    let map = &mut generated.map;
    map.name = format!("{family}-{index:03}");
    map.description = format!(
        "Map {index} of the `{family}` suite with seed {seed} ({}x{}, {m}): {}.",
        map.width(),
        map.height(),
        family.describe()
    );
    generated
}

/// Maps 0..count of a suite, drawn in parallel.
pub fn generate_all(family: Family, seed: u64, count: usize) -> Vec<Generated> {
    generate_all_sized(family, seed, count, None)
}

/// Maps 0..count of a suite at `size` ([`generate_sized`]), drawn in
/// parallel.
pub fn generate_all_sized(
    family: Family,
    seed: u64,
    count: usize,
    size: Option<(usize, usize)>,
) -> Vec<Generated> {
    (0..count)
        .into_par_iter()
        .map(|i| generate_sized(family, seed, i, size))
        .collect()
}

/// A map of one of the large families: its grid drawn, the ends placed,
/// the objective's defaults (k = 0.5, as an imported map's) and the
/// planner of large maps ([`plan_as_large`]).
fn large_map(rng: &mut ChaCha8Rng, family: Family, w: usize, h: usize) -> Generated {
    let drawn = match family {
        Family::Caves => families::caves(rng, w, h),
        Family::City => families::city(rng, w, h),
        Family::Doors => families::doors(rng, w, h),
        _ => families::blocks(rng, w, h),
    };
    let mut map = blank(w, h);
    let cell = |i: usize| Cell::new(i % w, i / w);
    place_ends(&mut map, cell(drawn.start), cell(drawn.target));
    for (i, &b) in drawn.blocked.iter().enumerate() {
        if b {
            map.set_obstacle(cell(i), true);
        }
    }
    plan_as_large(&mut map);
    let segments = Segments::of(&map);
    Generated { map, segments }
}

/// A map over [`LARGE_MAP_CELLS`] cells plans as an imported one does:
/// [`Planner::for_large_maps`] (`waypoints = "auto"`) and a penalty above
/// any feasible path's cost ([`movingai::large_map_penalty`]).
pub(super) fn plan_as_large(map: &mut Map) {
    map.planner = Planner::for_large_maps();
    map.objective.penalty = movingai::large_map_penalty(map);
}

/// A draw from [lo, hi] spread evenly on a log scale.
fn log_uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    (lo.ln() + (hi.ln() - lo.ln()) * rng.random::<f64>()).exp()
}

/// Start and target: distinct cells at least `apart` apart (Manhattan),
/// drawn until found (the first pair at the greatest distance tried if
/// none is).
pub(super) fn far_pair(rng: &mut ChaCha8Rng, w: usize, h: usize, apart: usize) -> (Cell, Cell) {
    let mut best = (Cell::new(0, 0), Cell::new(w - 1, h - 1), 0);
    for _ in 0..200 {
        let a = Cell::new(rng.random_range(0..w), rng.random_range(0..h));
        let b = Cell::new(rng.random_range(0..w), rng.random_range(0..h));
        let d = a.col.abs_diff(b.col) + a.row.abs_diff(b.row);
        if d >= apart {
            return (a, b);
        }
        if d > best.2 {
            best = (a, b, d);
        }
    }
    (best.0, best.1)
}

/// Puts start and target on the map (both free).
pub(super) fn place_ends(map: &mut Map, start: Cell, target: Cell) {
    map.set_obstacle(start, false);
    map.set_obstacle(target, false);
    // Through a free cell that is neither, so that the two moves never
    // clash with the old start or target.
    if map.set_target(target) {
        map.set_start(start);
    } else {
        map.set_start(start);
        map.set_target(target);
    }
}

fn paper_map(rng: &mut ChaCha8Rng, size: Option<(usize, usize)>) -> Map {
    let (w, h) = size.unwrap_or_else(|| (rng.random_range(6..=12), rng.random_range(6..=12)));
    let mut map = blank(w, h);
    let (s, t) = far_pair(rng, w, h, (w + h) / 2);
    place_ends(&mut map, s, t);
    let density = rng.random_range(0.10..=0.35);
    scatter_blocks(rng, &mut map, density);
    let o = &mut map.objective;
    o.alpha = log_uniform(rng, 0.5, 2.0);
    o.beta = log_uniform(rng, 0.5, 2.0);
    o.gamma = rng.random_range(5.0..=20.0);
    o.k = rng.random_range(0.25..=1.0);
    map.planner.waypoints = rng.random_range(2..=4);
    map
}

/// Obstacle blocks of 1-4 cells (as the paper's maps have) on free cells
/// other than start and target, until `density` of the cells are covered.
pub(super) fn scatter_blocks(rng: &mut ChaCha8Rng, map: &mut Map, density: f64) {
    let (w, h) = (map.width(), map.height());
    const BLOCKS: [(usize, usize); 8] = [
        (1, 1),
        (2, 1),
        (1, 2),
        (3, 1),
        (1, 3),
        (2, 2),
        (4, 1),
        (1, 4),
    ];
    let wanted = (density * map.cells() as f64).round() as usize;
    let mut placed = 0;
    for _ in 0..20 * map.cells() {
        if placed >= wanted {
            break;
        }
        let (bw, bh) = BLOCKS[rng.random_range(0..BLOCKS.len())];
        let (c0, r0) = (rng.random_range(0..w), rng.random_range(0..h));
        for row in r0..(r0 + bh).min(h) {
            for col in c0..(c0 + bw).min(w) {
                let cell = Cell::new(col, row);
                if placed < wanted && map.is_free(cell) && map.set_obstacle(cell, true) {
                    placed += 1;
                }
            }
        }
    }
}

/// A free map of w x h cells.
pub(super) fn blank(w: usize, h: usize) -> Map {
    match Map::new(w, h) {
        Ok(m) => m,
        // The families' sides are checked against the map's limits.
        Err(_) => Map::initial(),
    }
}

/// A maze: corridors `c` cells wide between walls one cell thick, carved by
/// a depth-first walk over a grid of corridor cells, then about one wall in
/// eight between neighbours opened to make loops.
fn maze_map(rng: &mut ChaCha8Rng, size: Option<(usize, usize)>) -> Map {
    let c = rng.random_range(2..=3);
    let (w, h) = size.unwrap_or_else(|| (rng.random_range(16..=32), rng.random_range(16..=32)));
    maze_of(rng, w, h, c)
}

/// A maze of w x h cells with corridors `c` cells wide (see [`maze_map`]).
pub(super) fn maze_of(rng: &mut ChaCha8Rng, w: usize, h: usize, c: usize) -> Map {
    let (nx, ny) = ((w - 1) / (c + 1), (h - 1) / (c + 1));
    let mut map = blank(w, h);
    let start = Cell::new(1, 1);
    let target = Cell::new(nx * (c + 1) - 1, ny * (c + 1) - 1);
    place_ends(&mut map, start, target);
    for i in 0..map.cells() {
        let cell = map.cell_at(i);
        map.set_obstacle(cell, true);
    }
    // Corridor cell (i, j) covers cols 1 + i(c+1) .. +c, rows likewise.
    let open = |map: &mut Map, col0: usize, row0: usize, cw: usize, ch: usize| {
        for row in row0..row0 + ch {
            for col in col0..col0 + cw {
                map.set_obstacle(Cell::new(col, row), false);
            }
        }
    };
    let origin = |i: usize| 1 + i * (c + 1);
    let mut seen = vec![false; nx * ny];
    let mut stack = vec![(0usize, 0usize)];
    seen[0] = true;
    open(&mut map, origin(0), origin(0), c, c);
    let mut walls = Vec::new();
    while let Some(&(i, j)) = stack.last() {
        let mut next = Vec::with_capacity(4);
        if i > 0 && !seen[j * nx + i - 1] {
            next.push((i - 1, j));
        }
        if i + 1 < nx && !seen[j * nx + i + 1] {
            next.push((i + 1, j));
        }
        if j > 0 && !seen[(j - 1) * nx + i] {
            next.push((i, j - 1));
        }
        if j + 1 < ny && !seen[(j + 1) * nx + i] {
            next.push((i, j + 1));
        }
        if next.is_empty() {
            stack.pop();
            continue;
        }
        let (a, b) = next[rng.random_range(0..next.len())];
        seen[b * nx + a] = true;
        open(&mut map, origin(a), origin(b), c, c);
        // The wall between (i, j) and (a, b).
        let (col0, row0) = (origin(i.min(a)), origin(j.min(b)));
        if a != i {
            open(&mut map, col0 + c, row0, 1, c);
        } else {
            open(&mut map, col0, row0 + c, c, 1);
        }
        stack.push((a, b));
    }
    // Loops: open some walls the walk left closed.
    for j in 0..ny {
        for i in 0..nx {
            if i + 1 < nx {
                walls.push((i, j, true));
            }
            if j + 1 < ny {
                walls.push((i, j, false));
            }
        }
    }
    for (i, j, east) in walls {
        if rng.random_range(0..8) == 0 {
            if east {
                open(&mut map, origin(i) + c, origin(j), 1, c);
            } else {
                open(&mut map, origin(i), origin(j) + c, c, 1);
            }
        }
    }
    map
}

/// Rooms: 2-4 columns by 2-4 rows of rooms, walls one cell thick, and in
/// every wall between two rooms a door 1 or 2 cells wide.
fn rooms_map(rng: &mut ChaCha8Rng, size: Option<(usize, usize)>) -> Map {
    let (w, h) = size.unwrap_or_else(|| (rng.random_range(16..=32), rng.random_range(16..=32)));
    let (rx, ry) = (rng.random_range(2..=4), rng.random_range(2..=4));
    rooms_of(rng, w, h, rx, ry)
}

/// `rx` x `ry` rooms on w x h cells (see [`rooms_map`]).
pub(super) fn rooms_of(rng: &mut ChaCha8Rng, w: usize, h: usize, rx: usize, ry: usize) -> Map {
    let mut map = blank(w, h);
    // Wall positions: evenly spaced with a jitter of one cell.
    let walls = |rng: &mut ChaCha8Rng, side: usize, rooms: usize| -> Vec<usize> {
        (1..rooms)
            .map(|k| {
                let at = k * side / rooms;
                (at + rng.random_range(0..=2))
                    .saturating_sub(1)
                    .clamp(2, side - 3)
            })
            .collect()
    };
    let xs = walls(rng, w, rx);
    let ys = walls(rng, h, ry);
    for &x in &xs {
        for row in 0..h {
            map.set_obstacle(Cell::new(x, row), true);
        }
    }
    for &y in &ys {
        for col in 0..w {
            map.set_obstacle(Cell::new(col, y), true);
        }
    }
    // Doors: in each stretch of wall between two crossings.
    let bounds = |cuts: &[usize], side: usize| -> Vec<(usize, usize)> {
        let mut edges = vec![0];
        edges.extend(cuts.iter().map(|&c| c + 1));
        let mut ends: Vec<usize> = cuts.to_vec();
        ends.push(side);
        edges.into_iter().zip(ends).collect()
    };
    let door = |rng: &mut ChaCha8Rng, lo: usize, hi: usize| -> (usize, usize) {
        let width = rng.random_range(1..=2).min(hi - lo);
        (rng.random_range(lo..=hi - width), width)
    };
    for &x in &xs {
        for (lo, hi) in bounds(&ys, h) {
            if hi > lo {
                let (at, width) = door(rng, lo, hi);
                for row in at..at + width {
                    map.set_obstacle(Cell::new(x, row), false);
                }
            }
        }
    }
    for &y in &ys {
        for (lo, hi) in bounds(&xs, w) {
            if hi > lo {
                let (at, width) = door(rng, lo, hi);
                for col in at..at + width {
                    map.set_obstacle(Cell::new(col, y), false);
                }
            }
        }
    }
    // Ends on free cells far apart (a few hundred draws find them; the
    // last draw is used, and cleared, if they do not).
    let mut ends = far_pair(rng, w, h, (w + h) * 2 / 3);
    for _ in 0..500 {
        if !map.is_obstacle(ends.0) && !map.is_obstacle(ends.1) {
            break;
        }
        ends = far_pair(rng, w, h, (w + h) * 2 / 3);
    }
    place_ends(&mut map, ends.0, ends.1);
    map
}

/// A map from `draw` with m one more than the fewest waypoints of a
/// feasible path (so a solver has one to spare), at least 2 and at most
/// 16; drawn again (up to 20 times) while no feasible path has 17
/// segments or fewer (16 waypoints). Over [`LARGE_MAP_CELLS`] cells (a
/// size given) the map plans as large maps do ([`plan_as_large`]), drawn
/// again while the any-angle reference finds no path.
fn with_fewest_links(rng: &mut ChaCha8Rng, draw: impl Fn(&mut ChaCha8Rng) -> Map) -> Generated {
    let mut last = None;
    for _ in 0..20 {
        let mut map = draw(rng);
        map.objective.k = rng.random_range(0.25..=0.75);
        let segments = Segments::of(&map);
        let found = if map.cells() > LARGE_MAP_CELLS {
            plan_as_large(&mut map);
            planning::reference_path(&map, &segments).map(|_| map.planner.waypoints)
        } else {
            let found = fewest_links(&map, &segments).filter(|&l| l <= 17);
            map.planner.waypoints = found.map_or(16, |l| l.clamp(2, 16));
            // Above any feasible path, as the importer's.
            let (w, h, m) = (map.width(), map.height(), map.planner.waypoints);
            map.objective.penalty = 10.0 * (w + h) as f64 * (m + 1) as f64;
            found
        };
        if found.is_some() {
            return Generated { map, segments };
        }
        last = Some(Generated { map, segments });
    }
    last.unwrap_or_else(|| {
        let map = Map::initial();
        let segments = Segments::of(&map);
        Generated { map, segments }
    })
}
