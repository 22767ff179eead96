//! Nanoseconds per objective evaluation on the three paper maps, in cell mode
//! (with the pair cache warm) and in continuous mode, and per single-waypoint
//! probe (the local descents' incremental evaluation).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use evopath_engine::map::{Map, Mode};
use evopath_engine::objective::Evaluator;
use evopath_engine::solver::Problem;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn vectors(map: &Map, n: usize) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (w, h) = (map.width() as f64, map.height() as f64);
    (0..n)
        .map(|_| {
            (0..map.planner.waypoints)
                .flat_map(|_| [rng.random::<f64>() * w, rng.random::<f64>() * h])
                .collect()
        })
        .collect()
}

fn objective(c: &mut Criterion) {
    for name in ["initial", "modified", "ztype"] {
        for mode in [Mode::Cell, Mode::Continuous] {
            let mut map = Map::builtin(name).expect("built-in map");
            map.planner.mode = mode;
            let zs = vectors(&map, 1024);
            let mut ev = Evaluator::new(&map);
            for z in &zs {
                ev.cost(z);
            }
            let mut i = 0;
            c.bench_function(&format!("cost/{name}/{mode}"), |b| {
                b.iter(|| {
                    i = (i + 1) % zs.len();
                    black_box(ev.cost(black_box(&zs[i])))
                })
            });
        }
        // One waypoint moved from a loaded point, as the local descents of
        // the solvers probe (cell mode, heading smoothness).
        let map = Map::builtin(name).expect("built-in map");
        let zs = vectors(&map, 1024);
        let mut ev = Evaluator::new(&map);
        ev.prepare_cell_pairs();
        if let Some(moves) = ev.waypoint_moves() {
            moves.load(&zs[0]);
            let m = map.planner.waypoints;
            let mut i = 0;
            c.bench_function(&format!("probe/{name}"), |b| {
                b.iter(|| {
                    i = (i + 1) % zs.len();
                    let z = &zs[i];
                    let j = i % m;
                    black_box(moves.probe(j, z[2 * j], z[2 * j + 1], false))
                })
            });
        }
        let zs = vectors(&map, 64);
        let mut ev = Evaluator::new(&map);
        let mut i = 0;
        c.bench_function(&format!("breakdown/{name}"), |b| {
            b.iter(|| {
                i = (i + 1) % zs.len();
                black_box(ev.breakdown(black_box(&zs[i])))
            })
        });
    }
}

/// A large map: the 256 x 256 benchmark map the repository ships.
fn large_map(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../maps/movingai/Berlin_0_256.map"
    );
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut map = evopath_engine::map::movingai::parse_map(&text, "Berlin_0_256")
        .unwrap_or_else(|e| panic!("{path}: {e}"));
    for mode in [Mode::Cell, Mode::Continuous] {
        map.planner.mode = mode;
        let zs = vectors(&map, 256);
        let mut ev = Evaluator::new(&map);
        let mut i = 0;
        c.bench_function(&format!("cost/berlin-256/{mode}"), |b| {
            b.iter(|| {
                i = (i + 1) % zs.len();
                black_box(ev.cost(black_box(&zs[i])))
            })
        });
    }
}

criterion_group!(benches, objective, large_map);
criterion_main!(benches);
