//! Landscape study on the built-in maps in cell mode: how often does a local
//! descent from a uniformly random tuple of cells reach the exact optimum,
//! for several neighbourhoods? (docs/solvers.md, "Why the plain solvers
//! miss".)
//!
//! `cargo run --release --example landscape -- [DESCENTS]`
//!
//! Neighbourhoods: `R1`..`R3` move one waypoint by up to 1..3 cells in x and
//! y; `+translate` also moves two consecutive waypoints by the same one-cell
//! step; `+pairs` also moves two consecutive waypoints by any one-cell steps;
//! `any 1 wp` re-chooses one waypoint over every cell (best improvement),
//! `any 2 wps` two consecutive ones. Every descent takes the first improving
//! move in a random order (`any`: the best), ranking feasible first, then by
//! violation, then by objective (docs/model.md, rankings).

use evopath_engine::experiment::exact_objective;
use evopath_engine::map::Map;
use std::cell::RefCell;

use evopath_engine::objective::Evaluator;
use evopath_engine::solver::{Cost, Ranking};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A map's cells and its evaluator: a tuple of waypoint cells is costed
/// by the engine itself at the cells' centres.
struct Table {
    w: usize,
    h: usize,
    ev: RefCell<Evaluator>,
    z: RefCell<Vec<f64>>,
}

/// The cost of a tuple, compared with the guided ranking.
type Key = Cost;

fn better(a: &Key, b: &Key) -> bool {
    a.better(b, Ranking::Guided)
}

impl Table {
    fn new(map: &Map) -> Table {
        let mut ev = Evaluator::new(map);
        ev.prepare_cell_pairs();
        Table {
            w: map.width(),
            h: map.height(),
            ev: RefCell::new(ev),
            z: RefCell::new(vec![0.0; 2 * map.planner.waypoints]),
        }
    }

    fn key(&self, t: &[usize]) -> Key {
        let mut z = self.z.borrow_mut();
        for (j, &c) in t.iter().enumerate() {
            z[2 * j] = (c % self.w) as f64 + 0.5;
            z[2 * j + 1] = (c / self.w) as f64 + 0.5;
        }
        self.ev.borrow_mut().cost(&z)
    }

    fn moved(&self, c: usize, dx: i64, dy: i64) -> Option<usize> {
        let (col, row) = ((c % self.w) as i64 + dx, (c / self.w) as i64 + dy);
        (col >= 0 && row >= 0 && col < self.w as i64 && row < self.h as i64)
            .then(|| row as usize * self.w + col as usize)
    }
}

/// A move: for each of up to two waypoints (index, dx, dy).
type Move = Vec<(usize, i64, i64)>;

fn moves(m: usize, radius: i64, pairs: bool, translate: bool) -> Vec<Move> {
    let mut out = Vec::new();
    let deltas: Vec<(i64, i64)> = (-radius..=radius)
        .flat_map(|dx| (-radius..=radius).map(move |dy| (dx, dy)))
        .filter(|&d| d != (0, 0))
        .collect();
    for j in 0..m {
        for &(dx, dy) in &deltas {
            out.push(vec![(j, dx, dy)]);
        }
    }
    let unit: Vec<(i64, i64)> = (-1..=1)
        .flat_map(|dx| (-1..=1).map(move |dy| (dx, dy)))
        .filter(|&d| d != (0, 0))
        .collect();
    if pairs {
        for j in 0..m.saturating_sub(1) {
            for &(a, b) in &unit {
                for &(c, d) in &unit {
                    out.push(vec![(j, a, b), (j + 1, c, d)]);
                }
            }
        }
    } else if translate {
        for j in 0..m.saturating_sub(1) {
            for &(a, b) in &unit {
                out.push(vec![(j, a, b), (j + 1, a, b)]);
            }
        }
    }
    out
}

fn descend(tab: &Table, t: &mut [usize], mv: &[Move], rng: &mut ChaCha8Rng) -> (Key, usize) {
    let mut k = tab.key(t);
    let mut evals = 1;
    let mut order: Vec<usize> = (0..mv.len()).collect();
    let mut trial = t.to_vec();
    loop {
        for i in (1..order.len()).rev() {
            let j = rng.random_range(0..=i);
            order.swap(i, j);
        }
        let mut improved = false;
        'poll: for &o in &order {
            trial.copy_from_slice(t);
            for &(j, dx, dy) in &mv[o] {
                match tab.moved(trial[j], dx, dy) {
                    Some(c) => trial[j] = c,
                    None => continue 'poll,
                }
            }
            let tk = tab.key(&trial);
            evals += 1;
            if better(&tk, &k) {
                k = tk;
                t.copy_from_slice(&trial);
                improved = true;
                break;
            }
        }
        if !improved {
            return (k, evals);
        }
    }
}

/// Best-improvement block descent: re-choose `block` consecutive waypoints
/// over all cells, cycling over blocks until none improves.
fn block_descent(tab: &Table, t: &mut [usize], block: usize) -> (Key, usize) {
    let n = tab.w * tab.h;
    let m = t.len();
    let mut k = tab.key(t);
    let mut evals = 1;
    loop {
        let mut improved = false;
        for j in 0..=(m - block) {
            let mut best = (k, t[j..j + block].to_vec());
            let mut trial = t.to_vec();
            let total = n.pow(block as u32);
            for code in 0..total {
                let mut c = code;
                for b in 0..block {
                    trial[j + b] = c % n;
                    c /= n;
                }
                let tk = tab.key(&trial);
                evals += 1;
                if better(&tk, &best.0) {
                    best = (tk, trial[j..j + block].to_vec());
                }
            }
            if better(&best.0, &k) {
                k = best.0;
                t[j..j + block].copy_from_slice(&best.1);
                improved = true;
            }
        }
        if !improved {
            return (k, evals);
        }
    }
}

fn main() {
    let descents: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(300);
    let success = |k: Key, opt: f64| k.feasible() && (k.objective - opt).abs() < 1e-6;
    println!("map      neighbourhood  hits of the exact optimum  evaluations per descent");
    for name in ["initial", "modified", "ztype"] {
        let Some(map) = Map::builtin(name) else {
            continue;
        };
        let Some(opt) = exact_objective(&map) else {
            continue;
        };
        let tab = Table::new(&map);
        let m = map.planner.waypoints;
        let n = map.cells();
        let start = |rng: &mut ChaCha8Rng| -> Vec<usize> {
            (0..m).map(|_| rng.random_range(0..n)).collect()
        };
        for (label, r, p, tr) in [
            ("R1", 1, false, false),
            ("R2", 2, false, false),
            ("R3", 3, false, false),
            ("R1+translate", 1, false, true),
            ("R1+pairs", 1, true, false),
            ("R2+pairs", 2, true, false),
        ] {
            let mv = moves(m, r, p, tr);
            let mut rng = ChaCha8Rng::seed_from_u64(7);
            let (mut hits, mut evals) = (0, 0);
            for _ in 0..descents {
                let mut t = start(&mut rng);
                let (k, e) = descend(&tab, &mut t, &mv, &mut rng);
                evals += e;
                hits += usize::from(success(k, opt));
            }
            println!(
                "{name:8} {label:14} {hits:4}/{descents}  {:.0}",
                evals as f64 / descents as f64
            );
        }
        // Exhaustive re-choice of one waypoint, or two consecutive ones,
        // over every cell (the second is expensive: a tenth of the starts).
        for block in [1, 2] {
            let mut rng = ChaCha8Rng::seed_from_u64(7);
            let (mut hits, mut evals) = (0, 0);
            let d = if block == 1 {
                descents
            } else {
                (descents / 10).max(1)
            };
            for _ in 0..d {
                let mut t = start(&mut rng);
                let (k, e) = block_descent(&tab, &mut t, block);
                evals += e;
                hits += usize::from(success(k, opt));
            }
            println!(
                "{name:8} any {block} wp{}       {hits:4}/{d}  {:.0}",
                if block == 1 { " " } else { "s" },
                evals as f64 / d as f64
            );
        }
    }
}
