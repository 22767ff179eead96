//! Replanning time per tick of a drive (docs/model.md, drives): one tick
//! with a replan, from a drive stopped just before it.
//!
//! - `blocked/METHOD/initial`: tick 10 of the paper's map, where the event
//!   (62, 72 -> 58, 68) blocks the first plan: the world changes, a new
//!   segment table is made, and the planner searches from the robot's
//!   off-centre position, warm-started from the rest of the plan.
//! - `every/METHOD/MAP`: tick 12 with `replan = "every"`, a replan on a
//!   world that the drive has seen before (its segment table is reused).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use evopath_engine::drive::{Drive, Method};
use evopath_engine::map::{Map, Replan};
use evopath_engine::solver::RunConfig;

/// The drive of `map` by `method` after `ticks` ticks.
fn drive_at(map: &Map, method: Method, ticks: u32) -> Drive {
    let mut d = Drive::new(map, method, RunConfig::seeded(1)).expect("the built-in maps drive");
    for _ in 0..ticks {
        d.step();
    }
    d
}

fn replanning(c: &mut Criterion) {
    let initial = Map::initial();
    for method in Method::ALL {
        let before = drive_at(&initial, method, 10);
        c.bench_function(&format!("blocked/{method}/initial"), |b| {
            b.iter(|| {
                let mut d = before.clone();
                black_box(d.step())
            })
        });
    }
    for name in ["initial", "patrol"] {
        let Some(mut map) = Map::builtin(name) else {
            continue;
        };
        map.drive.replan = Replan::Every;
        for method in Method::ALL {
            let before = drive_at(&map, method, 12);
            c.bench_function(&format!("every/{method}/{name}"), |b| {
                b.iter(|| {
                    let mut d = before.clone();
                    black_box(d.step())
                })
            });
        }
    }
}

criterion_group!(benches, replanning);
criterion_main!(benches);
