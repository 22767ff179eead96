//! The reference planners (model section 10) on three shipped
//! Moving AI maps: time per A* plan and per any-angle plan, on a short, a
//! middle and the longest problem of each map's scenario file.
//!
//! `cargo bench -p evopath-engine --bench references -- --quick`

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use evopath_engine::map::Map;
use evopath_engine::map::movingai::{apply_problem, parse_map, parse_scen};
use evopath_engine::reference::anyangle;
use evopath_engine::reference::astar;

const MAPS: [(&str, &str, &str); 3] = [
    ("den312d", "den312d.map", "den312d.map.scen"),
    ("berlin-256", "Berlin_0_256.map", "Berlin_0_256.map.scen"),
    (
        "maze512",
        "maze512-1-0.map",
        "maze512-1-0-every-100th.map.scen",
    ),
];

/// The map with the problems of a tenth, a half and the end of its
/// scenario file (the files sort problems by length).
fn problems(map_file: &str, scen_file: &str) -> Vec<(&'static str, Map)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../maps/movingai");
    let read = |f: &str| {
        std::fs::read_to_string(format!("{dir}/{f}")).unwrap_or_else(|e| panic!("{f}: {e}"))
    };
    let base = parse_map(&read(map_file), map_file).unwrap_or_else(|e| panic!("{map_file}: {e}"));
    let all = parse_scen(&read(scen_file)).unwrap_or_else(|e| panic!("{scen_file}: {e}"));
    let n = all.len();
    [("short", n / 10), ("middle", n / 2), ("long", n - 1)]
        .into_iter()
        .map(|(label, i)| {
            let mut map = base.clone();
            apply_problem(&mut map, map_file, &all[i]).unwrap_or_else(|e| panic!("{e}"));
            (label, map)
        })
        .collect()
}

fn references(c: &mut Criterion) {
    for (name, map_file, scen_file) in MAPS {
        for (label, map) in problems(map_file, scen_file) {
            c.bench_function(&format!("astar/{name}/{label}"), |b| {
                b.iter(|| black_box(astar::plan(black_box(&map))))
            });
            c.bench_function(&format!("anyangle/{name}/{label}"), |b| {
                b.iter(|| black_box(anyangle::plan(black_box(&map))))
            });
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(2));
    targets = references
}
criterion_main!(benches);
