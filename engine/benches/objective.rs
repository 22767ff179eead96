//! Nanoseconds per objective evaluation on the three paper maps, in cell mode
//! (with the pair cache warm) and in continuous mode, and per single-waypoint
//! probe (the local descents' incremental evaluation); on the 256 x 256
//! Berlin map; and per segment of the geometry against the map's side
//! (64 to 1024) and the segment's length (`segment/SIDE/LENGTH`: a walk
//! between cell centres, `scan/SIDE/LENGTH`: the band scan between any two
//! points), so that a segment's cost is seen to follow the cells it
//! crosses, not the map.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use evopath_engine::geometry::Point;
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

/// A `side` x `side` map with a fifth of its cells in 3 x 3 blocks
/// (seeded), start and target in opposite corners.
fn blocks_map(side: usize) -> Map {
    let mut map = Map::new(side, side).expect("a square map");
    let mut rng = ChaCha8Rng::seed_from_u64(side as u64);
    for _ in 0..side * side / 45 {
        let (c, r) = (rng.random_range(1..side - 4), rng.random_range(1..side - 4));
        for d in 0..9 {
            map.set_obstacle(evopath_engine::map::Cell::new(c + d % 3, r + d / 3), true);
        }
    }
    map
}

/// Segments of about `length` cells at random angles, inside the map.
fn segments_of(map: &Map, length: f64, n: usize, centres: bool) -> Vec<(Point, Point)> {
    let mut rng = ChaCha8Rng::seed_from_u64(length as u64);
    let side = map.width() as f64;
    let snap = |v: f64| if centres { v.floor() + 0.5 } else { v };
    (0..n)
        .map(|_| {
            let angle = rng.random::<f64>() * std::f64::consts::TAU;
            let (dx, dy) = (length * angle.cos(), length * angle.sin());
            let x0 = rng.random::<f64>() * (side - dx.abs()) + dx.min(0.0).abs();
            let y0 = rng.random::<f64>() * (side - dy.abs()) + dy.min(0.0).abs();
            let a = Point::new(
                snap(x0.clamp(0.0, side - 0.5)),
                snap(y0.clamp(0.0, side - 0.5)),
            );
            let b = Point::new(
                snap((x0 + dx).clamp(0.0, side - 0.5)),
                snap((y0 + dy).clamp(0.0, side - 0.5)),
            );
            (a, b)
        })
        .collect()
}

fn segment_costs(c: &mut Criterion) {
    let mut group = c.benchmark_group("geometry");
    for side in [64, 256, 1024] {
        let map = blocks_map(side);
        let ev = Evaluator::new(&map);
        for length in [4.0, 16.0, 64.0] {
            for centres in [true, false] {
                let segs = segments_of(&map, length, 512, centres);
                let name = if centres { "segment" } else { "scan" };
                let mut i = 0;
                group.bench_function(format!("{name}/{side}/{length}"), |b| {
                    b.iter(|| {
                        i = (i + 1) % segs.len();
                        let (a, e) = &segs[i];
                        black_box(if centres {
                            ev.segment_info(black_box(a), black_box(e))
                        } else {
                            ev.scanned_segment_info(black_box(a), black_box(e))
                        })
                    })
                });
            }
        }
    }
    group.finish();
}

criterion_group!(benches, objective, large_map, segment_costs);
criterion_main!(benches);
