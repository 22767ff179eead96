//! Each solver's full default run on each built-in map: `cold` as `plan`
//! runs it (a fresh evaluator, so the run also computes the geometry of every
//! segment it visits), `warm` with an evaluator kept between runs
//! (`plan_with`, as `compare` does).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use evopath_engine::map::Map;
use evopath_engine::objective::Evaluator;
use evopath_engine::planning;
use evopath_engine::solver::{Algorithm, NoObserver, RunConfig};

fn solvers(c: &mut Criterion) {
    for name in ["initial", "modified", "ztype"] {
        let Some(map) = Map::builtin(name) else {
            continue;
        };
        for a in Algorithm::ALL {
            let mut seed = 0;
            c.bench_function(&format!("cold/{}/{name}", a.name()), |b| {
                b.iter(|| {
                    seed += 1;
                    let options = RunConfig {
                        seed,
                        ..RunConfig::default()
                    };
                    black_box(planning::plan(
                        black_box(&map),
                        a,
                        &options,
                        &mut NoObserver,
                    ))
                })
            });
            let mut ev = Evaluator::new(&map);
            c.bench_function(&format!("warm/{}/{name}", a.name()), |b| {
                b.iter(|| {
                    seed += 1;
                    let options = RunConfig {
                        seed,
                        ..RunConfig::default()
                    };
                    black_box(planning::plan_with(
                        &mut ev,
                        black_box(&map),
                        a,
                        &options,
                        &mut NoObserver,
                    ))
                })
            });
        }
    }
}

criterion_group!(benches, solvers);
criterion_main!(benches);
