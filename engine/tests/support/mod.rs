//! What the engine's tests share: the small fixed sub-suite of the
//! success floors. The tests of the binary use it too (`tests/common`).
#![allow(dead_code)]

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
        seeds: 2,
        config: evopath_engine::solver::RunConfig::default(),
    };
    suite::run(&maps, &spec).expect("no deadline")
}
