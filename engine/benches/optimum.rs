//! Milliseconds per exact optimum (cell mode, heading smoothness, the map's
//! m) on maps of about 32 x 32 cells: a generated maze and a generated room
//! map of the benchmark suite, and the Moving AI 32 x 32 random map with the
//! first problem of its scenario file (maps/movingai/).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use evopath_engine::map::Map;
use evopath_engine::map::movingai;
use evopath_engine::optimum;
use evopath_engine::suite::{Family, generate};

fn bench_map(c: &mut Criterion, name: &str, map: &Map) {
    c.bench_function(&format!("exact/{name}"), |b| {
        b.iter(|| black_box(optimum::exact(black_box(map)).expect("exact optimum")))
    });
}

fn generated(c: &mut Criterion) {
    // Suite seed 1: maze 1 is 30 x 31 cells, room map 12 is 30 x 28.
    for (family, index) in [(Family::Mazes, 1), (Family::Rooms, 12)] {
        let g = generate(family, 1, index);
        bench_map(c, &g.map.name, &g.map);
    }
}

fn moving_ai(c: &mut Criterion) {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../maps/movingai");
    let name = "random-32-32-10";
    let read =
        |file: String| std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{file}: {e}"));
    let text = read(format!("{dir}/{name}.map"));
    let scen = read(format!("{dir}/{name}-even-1.scen"));
    let mut map = movingai::parse_map(&text, name).unwrap_or_else(|e| panic!("{name}: {e}"));
    let problems = movingai::parse_scen(&scen).unwrap_or_else(|e| panic!("{name}: {e}"));
    movingai::apply_problem(&mut map, &format!("{name}.map"), &problems[0])
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    bench_map(c, name, &map);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(Duration::from_secs(4));
    targets = generated, moving_ai
}
criterion_main!(benches);
