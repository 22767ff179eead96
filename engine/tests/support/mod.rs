//! What the engine's tests share: random maps, the brute-force enumerator
//! of every m-tuple of free cells (the oracle of the exact search and of
//! the probes), scratch folders, and the small fixed sub-suite of the
//! success floors. The tests of the binary use it too (`tests/common`).
#![allow(dead_code)]

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use tempfile::TempDir;

use evopath_engine::geometry::Point;
use evopath_engine::map::{Cell, Map};
use evopath_engine::objective::Evaluator;

/// A `w` x `h` map with about `density` of its cells blocked, start at the
/// bottom-left corner and target at the top-right one (both free; no
/// random number is drawn for them).
pub fn random_map(rng: &mut ChaCha8Rng, w: usize, h: usize, density: f64) -> Map {
    let mut map = Map::new(w, h).expect("a side in 2..=1024");
    map.start = Cell::new(0, 0);
    map.target = Cell::new(w - 1, h - 1);
    for i in 0..map.cells() {
        let c = map.cell_at(i);
        if c != map.start && c != map.target && rng.random::<f64>() < density {
            map.set_obstacle(c, true);
        }
    }
    map
}

/// The free cells of `map`, in index order.
pub fn free_cells(map: &Map) -> Vec<Cell> {
    (0..map.cells())
        .map(|i| map.cell_at(i))
        .filter(|c| map.is_free(*c))
        .collect()
}

/// Calls `visit` with every decision vector whose m waypoints are centres
/// of free cells (every m-tuple, in a fixed order).
pub fn each_tuple(map: &Map, mut visit: impl FnMut(&[f64])) {
    let free = free_cells(map);
    let m = map.planner.waypoints;
    if free.is_empty() {
        return;
    }
    let mut idx = vec![0usize; m];
    let mut z = vec![0.0; 2 * m];
    loop {
        for (j, &i) in idx.iter().enumerate() {
            z[2 * j] = free[i].col as f64 + 0.5;
            z[2 * j + 1] = free[i].row as f64 + 0.5;
        }
        visit(&z);
        let mut k = 0;
        while k < m {
            idx[k] += 1;
            if idx[k] < free.len() {
                break;
            }
            idx[k] = 0;
            k += 1;
        }
        if k == m {
            return;
        }
    }
}

/// The least objective over every m-tuple of free cells, the paths
/// starting at `from` (the start cell's centre when None), and whether the
/// tuple that has it is feasible. Checks on the way that the evaluator's
/// fast cost and its full breakdown agree to the bit.
pub fn brute_force(map: &Map, from: Option<Point>) -> (f64, bool) {
    let mut ev = Evaluator::new(map);
    if let Some(p) = from {
        ev.set_start(p);
    }
    let mut best = (f64::INFINITY, false);
    each_tuple(map, |z| {
        let b = ev.breakdown(z);
        assert_eq!(
            ev.cost(z).objective,
            b.objective,
            "cost and breakdown of {z:?}"
        );
        if b.objective < best.0 {
            best = (b.objective, b.feasible);
        }
    });
    best
}

/// A fresh folder for one test, removed when it is dropped.
pub fn scratch() -> TempDir {
    tempfile::Builder::new()
        .prefix("evopath-test-")
        .tempdir()
        .expect("a temporary folder")
}

/// The first 12 maps of the `paper` suite (suite seed 1) with `change` made
/// to each, every solver over seeds 1..=2: the small fixed sub-suite the
/// success floors are checked on.
pub fn small_suite(change: impl Fn(&mut evopath_engine::map::Map)) -> evopath_engine::suite::Suite {
    use evopath_engine::suite::{self, Family, SuiteRun};
    let mut maps = suite::generate_all(Family::Paper, 1, 12);
    for g in &mut maps {
        change(&mut g.map);
    }
    let spec = SuiteRun {
        family: Family::Paper,
        suite_seed: 1,
        algorithms: &evopath_engine::solver::Algorithm::ALL,
        references: &[],
        seeds: 2,
        config: evopath_engine::solver::RunConfig::default(),
    };
    suite::run(&maps, &spec).expect("no deadline")
}
