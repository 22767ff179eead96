//! Every objective option solved as the paper's is: the turn smoothness
//! (cell mode, with the descents) and continuous mode (a cell phase, then a
//! refinement over the continuous coordinates), measured against the exact
//! optimum and the refined reference.

mod support;

use std::cell::RefCell;

use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use evopath_engine::experiment::{self, SUCCESS_TOLERANCE};
use evopath_engine::map::{Map, Mode, Smoothness};
use evopath_engine::objective::Evaluator;
use evopath_engine::optimum;
use evopath_engine::planning;
use evopath_engine::solver::{Algorithm, Iteration, NoObserver, RunConfig};
use evopath_engine::suite;

use support::small_suite;

fn opts(seed: u64) -> RunConfig {
    RunConfig {
        seed,
        ..RunConfig::default()
    }
}

fn builtin(name: &str, mode: Mode) -> Map {
    let mut m = Map::builtin(name).unwrap();
    m.planner.mode = mode;
    m
}

/// A w x h map with obstacles at `density`, start and target in opposite
/// corners and free, a random m and k.
fn random_map(rng: &mut ChaCha8Rng, w: usize, h: usize, density: f64) -> Map {
    let mut map = support::random_map(rng, w, h, density);
    map.planner.waypoints = rng.random_range(1..4);
    map.objective.k = rng.random_range(0.0..1.0);
    map
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// The refinement never returns a worse or an infeasible path than the
    /// feasible one it was given: from the exact cell optimum, and from
    /// random feasible points.
    #[test]
    fn the_refinement_never_returns_a_worse_or_infeasible_path(seed in 0u64..1_000_000) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut map = random_map(&mut rng, 7, 7, 0.15);
        if seed % 2 == 1 {
            map.objective.smoothness = Smoothness::Turn;
        }
        let mut continuous = map.clone();
        continuous.planner.mode = Mode::Continuous;
        let mut ev = Evaluator::new(&continuous);
        let mut starts: Vec<Vec<f64>> = Vec::new();
        if let Some(o) = optimum::exact(&map).unwrap() {
            starts.push(o.z);
        }
        for _ in 0..20 {
            let z: Vec<f64> = (0..2 * map.planner.waypoints)
                .map(|_| rng.random_range(0.0..7.0))
                .collect();
            if ev.breakdown(&z).feasible {
                starts.push(z);
            }
        }
        for z in starts.iter().take(3) {
            let given = ev.breakdown(z);
            let refined = planning::refined(&continuous, z);
            prop_assert!(refined.feasible, "from {:?}", z);
            prop_assert!(
                refined.objective <= given.objective,
                "{} after {} from {:?}",
                refined.objective,
                given.objective,
                z
            );
        }
    }
}

#[test]
fn a_continuous_run_ends_at_or_below_its_cell_phase() {
    for name in ["initial", "ztype"] {
        let cell = builtin(name, Mode::Cell);
        let continuous = builtin(name, Mode::Continuous);
        for a in Algorithm::ALL {
            let first = planning::plan(&cell, a, &opts(2), &mut NoObserver);
            let seen = RefCell::new(Vec::new());
            let mut observe = |it: &Iteration<'_>| {
                seen.borrow_mut().push((it.iteration, it.evaluations));
            };
            let run = planning::plan(&continuous, a, &opts(2), &mut observe);
            assert!(run.breakdown.feasible, "{name} {a}");
            assert!(
                run.breakdown.objective <= first.breakdown.objective,
                "{name} {a}: {} after a cell phase of {}",
                run.breakdown.objective,
                first.breakdown.objective
            );
            // One run: the refinement's evaluations come after the cell
            // phase's, and the observer and trace count on.
            assert!(run.evaluations > first.evaluations, "{name} {a}");
            assert!(run.iterations > first.iterations, "{name} {a}");
            let seen = seen.into_inner();
            assert!(
                seen.windows(2)
                    .all(|w| w[0].0 <= w[1].0 && w[0].1 <= w[1].1),
                "{name} {a}: the observer's counts go back"
            );
            assert_eq!(seen.last().map(|s| s.1), Some(run.evaluations));
            assert_eq!(
                run.trace.last().map(|t| t.best),
                Some(run.breakdown.objective)
            );
            assert!(run.breakdown.cells.is_none());
        }
    }
}

#[test]
fn a_budget_covers_both_phases() {
    let map = builtin("initial", Mode::Continuous);
    for limit in [500, 5_000, 30_000] {
        let options = RunConfig {
            seed: 1,
            max_evaluations: Some(limit),
            ..RunConfig::default()
        };
        for a in Algorithm::ALL {
            let run = planning::plan(&map, a, &options, &mut NoObserver);
            assert!(
                run.evaluations <= limit,
                "{a}: {} > {limit}",
                run.evaluations
            );
        }
    }
}

#[test]
fn without_cells_first_the_solvers_search_the_continuous_coordinates() {
    let mut map = builtin("initial", Mode::Continuous);
    map.planner.ps.ext.cells_first = false;
    map.planner.ga.ext.cells_first = false;
    map.planner.pso.ext.cells_first = false;
    for a in Algorithm::ALL {
        let direct = planning::plan(&map, a, &opts(1), &mut NoObserver);
        let mut with = map.clone();
        with.planner.ps.ext.cells_first = true;
        with.planner.ga.ext.cells_first = true;
        with.planner.pso.ext.cells_first = true;
        let two = planning::plan(&with, a, &opts(1), &mut NoObserver);
        assert_ne!(direct.best, two.best, "{a}: the setting changed nothing");
        assert!(direct.breakdown.feasible, "{a}");
    }
}

#[test]
fn the_refined_reference_is_at_or_below_the_cell_optimum() {
    for name in ["initial", "modified", "ztype"] {
        let map = builtin(name, Mode::Continuous);
        let r =
            experiment::Reference::of(&map, &RunConfig::default()).expect("a feasible path exists");
        let cell = optimum::exact(&builtin(name, Mode::Cell)).unwrap().unwrap();
        assert_eq!(r.cell_optimum, cell.breakdown.objective, "{name}");
        assert!(r.refined <= r.cell_optimum, "{name}");
        assert!(
            experiment::Reference::of(&builtin(name, Mode::Cell), &RunConfig::default()).is_none()
        );
    }
}

#[test]
fn compare_in_continuous_mode_counts_runs_at_or_below_the_cell_optimum() {
    let map = builtin("modified", Mode::Continuous);
    let e = experiment::compare(&map, &[Algorithm::Pso], 3);
    assert_eq!(e.optimum, None, "the exact optimum is a cell-mode notion");
    let r = e.reference.expect("continuous mode has a reference");
    let s = &e.summaries[0];
    let mut ev = Evaluator::new(&map);
    let mut below = 0;
    let mut gaps = Vec::new();
    for seed in 1..=3 {
        let run = planning::plan_with(&mut ev, &map, Algorithm::Pso, &opts(seed), &mut NoObserver);
        let b = &run.breakdown;
        if b.feasible && b.objective <= r.cell_optimum + SUCCESS_TOLERANCE {
            below += 1;
        }
        gaps.push((b.objective - r.refined) / r.refined);
    }
    gaps.sort_by(f64::total_cmp);
    assert_eq!(s.at_or_below_cell, Some(below));
    assert_eq!(s.gap_to_refined_median, Some(gaps[1]));
    assert_eq!(s.successes, None);
    let md = e.markdown();
    assert!(md.contains("at or below the cell optimum"), "{md}");
    assert!(md.contains("refined"), "{md}");
    // Cell mode has neither.
    let e = experiment::compare(&builtin("modified", Mode::Cell), &[Algorithm::Pso], 1);
    assert!(e.reference.is_none());
    assert_eq!(e.summaries[0].at_or_below_cell, None);
}

/// Floors a little under what the defaults reach on these maps
/// (`evopath suite --maps 12 --seeds 2 --set smoothness=turn`, and
/// `--set mode=continuous`).
fn assert_floors(s: &suite::Suite, ps: f64, others: f64) {
    assert!(s.solvable >= 10, "{}", s.solvable);
    for sum in &s.summaries {
        let floor = if sum.algorithm == Algorithm::Ps {
            ps
        } else {
            others
        };
        assert!(
            sum.success_rate >= floor,
            "{}: success {} below {floor}",
            sum.algorithm,
            sum.success_rate
        );
        assert!(sum.feasible_rate >= 0.95, "{}", sum.algorithm);
    }
}

#[test]
fn the_turn_smoothness_keeps_its_success_floors() {
    let s = small_suite(|m| m.objective.smoothness = Smoothness::Turn);
    assert_eq!(s.mode, Mode::Cell);
    assert_floors(&s, 0.85, 0.95);
}

#[test]
fn continuous_mode_keeps_its_floors_against_the_cell_optimum() {
    let s = small_suite(|m| m.planner.mode = Mode::Continuous);
    assert_eq!(s.mode, Mode::Continuous);
    for c in s.cases.iter().filter(|c| c.optimum.is_some()) {
        let (o, r) = (
            c.optimum.unwrap(),
            c.refined.expect("refined with an optimum"),
        );
        assert!(r <= o, "{}: refined {r} above {o}", c.name);
        for run in &c.runs {
            let below = run.feasible && run.objective <= o + SUCCESS_TOLERANCE;
            assert_eq!(run.success, Some(below), "{}", c.name);
        }
    }
    assert_floors(&s, 0.85, 0.9);
    let md = s.markdown();
    assert!(
        md.contains("at or below the exact optimum of the map in cell mode"),
        "{md}"
    );
}

#[test]
fn turn_probes_let_every_solver_reach_the_optimum_on_the_paper_maps() {
    for name in ["initial", "ztype"] {
        let mut map = builtin(name, Mode::Cell);
        map.objective.smoothness = Smoothness::Turn;
        let best = optimum::exact(&map).unwrap().unwrap().breakdown.objective;
        for a in Algorithm::ALL {
            let hits = (1..=3)
                .filter(|&seed| {
                    let run = planning::plan(&map, a, &opts(seed), &mut NoObserver);
                    (run.breakdown.objective - best).abs() <= SUCCESS_TOLERANCE
                })
                .count();
            assert!(hits >= 2, "{name} {a}: {hits} of 3 seeds at the optimum");
        }
    }
}

#[test]
fn without_cells_first_the_refinement_is_the_polish() {
    let mut map = builtin("initial", Mode::Continuous);
    map.planner.ps.ext.cells_first = false;
    map.planner.ga.ext.cells_first = false;
    map.planner.pso.ext.cells_first = false;
    let mut bare = map.clone();
    bare.planner.ps.ext.polish = false;
    bare.planner.ga.ext.polish = false;
    bare.planner.pso.ext.polish = false;
    for a in Algorithm::ALL {
        let direct = planning::plan(&bare, a, &opts(3), &mut NoObserver);
        let polished = planning::plan(&map, a, &opts(3), &mut NoObserver);
        // The same first phase (no probes in continuous mode), then more.
        assert_eq!(
            polished.trace[..direct.trace.len()],
            direct.trace[..],
            "{a}: the first phase differs"
        );
        assert!(polished.evaluations > direct.evaluations, "{a}");
        assert!(
            polished.breakdown.objective <= direct.breakdown.objective,
            "{a}"
        );
    }
}
