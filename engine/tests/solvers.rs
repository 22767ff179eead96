//! The solvers: standard test functions through the `Problem` trait, the
//! paper's maps against the exact optimum, determinism, budgets, cancel and
//! warm start.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use evopath_engine::map::{Map, Mode};
use evopath_engine::optimum;
use evopath_engine::planning::{self, Run};
use evopath_engine::solver::{
    Algorithm, Candidates, Encoding, GaSettings, Genetic, Iteration, NoObserver, Outcome,
    PatternSearch, Problem, PsSettings, PsoSettings, RunConfig, Solver, Stop, Swarm, execute,
};
use evopath_engine::solver::{Cost, Ranking};

/// A box-bounded test function.
struct Function {
    lower: Vec<f64>,
    upper: Vec<f64>,
    f: fn(&[f64]) -> f64,
}

impl Problem for Function {
    fn lower(&self) -> &[f64] {
        &self.lower
    }
    fn upper(&self) -> &[f64] {
        &self.upper
    }
    fn cost(&mut self, z: &[f64]) -> Cost {
        Cost::unconstrained((self.f)(z))
    }
}

fn sphere(z: &[f64]) -> f64 {
    z.iter().map(|x| x * x).sum()
}

fn rosenbrock(z: &[f64]) -> f64 {
    z.windows(2)
        .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
        .sum()
}

fn rastrigin(z: &[f64]) -> f64 {
    10.0 * z.len() as f64
        + z.iter()
            .map(|x| x * x - 10.0 * (2.0 * std::f64::consts::PI * x).cos())
            .sum::<f64>()
}

fn function(f: fn(&[f64]) -> f64, dim: usize, bound: f64) -> Function {
    Function {
        lower: vec![-bound; dim],
        upper: vec![bound; dim],
        f,
    }
}

/// Run a solver of `kind` on `problem` with a seed; the initial point of PS
/// is a fixed corner-ish point away from the optimum.
fn solve(kind: Algorithm, problem: &mut Function, seed: u64) -> Outcome {
    let dim = problem.dim();
    let mut solver: Box<dyn Solver> = match kind {
        Algorithm::Ps => {
            let settings = PsSettings {
                restarts: 4,
                ..PsSettings::default()
            };
            let start: Vec<f64> = problem.upper.iter().map(|u| 0.7 * u).collect();
            Box::new(PatternSearch::new(&settings, start))
        }
        Algorithm::Ga => {
            let settings = GaSettings {
                encoding: Encoding::Real,
                // MATLAB's scheme: only the mutation children mutate.
                mutate_crossover_children: false,
                population: 60,
                generations: 300,
                stall: 60,
                ..GaSettings::default()
            };
            Box::new(Genetic::new(&settings, dim, None))
        }
        Algorithm::Pso => {
            let settings = PsoSettings {
                iterations: 400,
                stall: 80,
                ..PsoSettings::default()
            };
            Box::new(Swarm::new(&settings, dim, None))
        }
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let controls = RunConfig::default();
    execute(
        solver.as_mut(),
        problem,
        &controls,
        &mut NoObserver,
        &mut rng,
    )
}

/// Seeds 1..=10 whose run ends below `tol`.
fn successes(kind: Algorithm, f: fn(&[f64]) -> f64, dim: usize, bound: f64, tol: f64) -> usize {
    (1..=10)
        .filter(|&seed| {
            let mut p = function(f, dim, bound);
            solve(kind, &mut p, seed).cost.objective < tol
        })
        .count()
}

#[test]
fn every_solver_finds_the_minimum_of_the_sphere() {
    for dim in 2..=6 {
        assert_eq!(
            successes(Algorithm::Ps, sphere, dim, 5.0, 1e-9),
            10,
            "ps, {dim}-d"
        );
        assert_eq!(
            successes(Algorithm::Ga, sphere, dim, 5.0, 1e-3),
            10,
            "ga, {dim}-d"
        );
        assert_eq!(
            successes(Algorithm::Pso, sphere, dim, 5.0, 1e-6),
            10,
            "pso, {dim}-d"
        );
    }
}

#[test]
fn solvers_follow_the_rosenbrock_valley() {
    // PSO is precise in 2-d; PS crawls along the curved valley with
    // coordinate steps; the real-coded GA gets close but not exact.
    assert_eq!(successes(Algorithm::Pso, rosenbrock, 2, 5.0, 1e-9), 10);
    assert!(successes(Algorithm::Pso, rosenbrock, 4, 5.0, 0.1) >= 8);
    for dim in 2..=4 {
        if dim < 4 {
            assert_eq!(
                successes(Algorithm::Pso, rosenbrock, dim, 5.0, 0.1),
                10,
                "pso, {dim}-d"
            );
        }
        assert_eq!(
            successes(Algorithm::Ps, rosenbrock, dim, 5.0, 0.3),
            10,
            "ps, {dim}-d"
        );
        assert!(
            successes(Algorithm::Ga, rosenbrock, dim, 5.0, 1.5) >= 8,
            "ga, {dim}-d"
        );
    }
}

#[test]
fn solvers_escape_rastrigin_local_minima() {
    // Rastrigin is separable: coordinate polls with restarts suit it. The
    // default random poll order (chosen for the maps) loses a few runs in
    // 4-6 dimensions that the consecutive order won (10/10 each).
    for (dim, floor) in [(2, 10), (3, 10), (4, 9), (5, 8), (6, 6)] {
        assert!(
            successes(Algorithm::Ps, rastrigin, dim, 5.12, 1e-6) >= floor,
            "ps, {dim}-d"
        );
    }
    for dim in 2..=6 {
        assert_eq!(
            successes(Algorithm::Ga, rastrigin, dim, 5.12, 1e-6),
            10,
            "ga, {dim}-d"
        );
    }
    for (dim, floor) in [(2, 10), (3, 9), (4, 6)] {
        assert!(
            successes(Algorithm::Pso, rastrigin, dim, 5.12, 1e-6) >= floor,
            "pso, {dim}-d"
        );
    }
}

fn opts(seed: u64) -> RunConfig {
    RunConfig {
        seed,
        ..RunConfig::default()
    }
}

fn map(name: &str) -> Map {
    Map::builtin(name).expect("built-in map")
}

/// Seeds 1..=30 (the measure) that reach the exact optimum; every
/// path must be feasible.
fn map_successes(name: &str, a: Algorithm) -> usize {
    let m = map(name);
    let opt = optimum::exact(&m)
        .expect("cell mode")
        .expect("a feasible path");
    (1..=30)
        .filter(|&seed| {
            let run = planning::plan(&m, a, &opts(seed), &mut NoObserver);
            assert!(run.breakdown.feasible, "{name} {a} seed {seed}: infeasible");
            assert!(run.breakdown.objective >= opt.breakdown.objective - 1e-9);
            (run.breakdown.objective - opt.breakdown.objective).abs() <= 1e-9
        })
        .count()
}

// Floors: the counts measured with the default settings over seeds 1..=30
// (deterministic, so any change to a solver that loses a success shows).
// Every solver reaches 30 of 30 everywhere (PS on the Z map through the
// window move; docs/solvers.md).
#[test]
fn solvers_on_the_initial_environment() {
    assert!(map_successes("initial", Algorithm::Ps) >= FLOOR_PS[0]);
    assert!(map_successes("initial", Algorithm::Ga) >= FLOOR_GA[0]);
    assert!(map_successes("initial", Algorithm::Pso) >= FLOOR_PSO[0]);
}

#[test]
fn solvers_on_the_modified_environment() {
    assert!(map_successes("modified", Algorithm::Ps) >= FLOOR_PS[1]);
    assert!(map_successes("modified", Algorithm::Ga) >= FLOOR_GA[1]);
    assert!(map_successes("modified", Algorithm::Pso) >= FLOOR_PSO[1]);
}

#[test]
fn solvers_on_the_ztype_environment() {
    assert!(map_successes("ztype", Algorithm::Ps) >= FLOOR_PS[2]);
    assert!(map_successes("ztype", Algorithm::Ga) >= FLOOR_GA[2]);
    assert!(map_successes("ztype", Algorithm::Pso) >= FLOOR_PSO[2]);
}

const FLOOR_PS: [usize; 3] = [30, 30, 30];
const FLOOR_GA: [usize; 3] = [30, 30, 30];
const FLOOR_PSO: [usize; 3] = [30, 30, 30];

fn without_time(mut r: Run) -> Run {
    r.elapsed = std::time::Duration::ZERO;
    r
}

#[test]
fn same_seed_same_run() {
    for a in Algorithm::ALL {
        for name in ["initial", "ztype"] {
            let m = map(name);
            let r1 = without_time(planning::plan(&m, a, &opts(7), &mut NoObserver));
            let r2 = without_time(planning::plan(&m, a, &opts(7), &mut NoObserver));
            assert_eq!(r1, r2, "{a} on {name}");
            let r3 = without_time(planning::plan(&m, a, &opts(8), &mut NoObserver));
            assert_ne!(r1.trace, r3.trace, "{a} on {name}: seeds 7 and 8 agree");
        }
    }
}

#[test]
fn evaluation_budget_is_respected() {
    for a in Algorithm::ALL {
        for limit in [1, 7, 50, 333] {
            let mut m = map("initial");
            m.planner.mode = Mode::Continuous;
            let options = RunConfig {
                max_evaluations: Some(limit),
                ..opts(3)
            };
            let run = planning::plan(&m, a, &options, &mut NoObserver);
            assert!(
                run.evaluations <= limit,
                "{a}: {} > {limit}",
                run.evaluations
            );
            assert_eq!(run.stop, Stop::MaxEvaluations, "{a} with {limit}");
        }
    }
}

#[test]
fn evaluation_budget_is_respected_in_cell_mode() {
    // In cell mode the descents' probes count too.
    for a in Algorithm::ALL {
        for limit in [1, 7, 50, 333, 5000] {
            let options = RunConfig {
                max_evaluations: Some(limit),
                ..opts(3)
            };
            let run = planning::plan(&map("ztype"), a, &options, &mut NoObserver);
            assert!(
                run.evaluations <= limit,
                "{a}: {} > {limit}",
                run.evaluations
            );
            assert_eq!(run.stop, Stop::MaxEvaluations, "{a} with {limit}");
            assert!(run.breakdown.objective.is_finite(), "{a} with {limit}");
        }
    }
}

#[test]
fn iteration_budget_is_respected() {
    for a in Algorithm::ALL {
        let options = RunConfig {
            max_iterations: Some(5),
            ..opts(3)
        };
        let run = planning::plan(&map("ztype"), a, &options, &mut NoObserver);
        assert_eq!(run.iterations, 5, "{a}");
        assert_eq!(run.stop, Stop::MaxIterations, "{a}");
        assert_eq!(run.trace.len(), 6, "{a}: iteration 0 and five more");
    }
}

#[test]
fn cancel_stops_within_one_iteration() {
    for a in Algorithm::ALL {
        let flag = Arc::new(AtomicBool::new(false));
        let options = RunConfig {
            cancel: Some(flag.clone()),
            ..opts(1)
        };
        let mut seen = 0;
        let mut observer = |it: &Iteration<'_>| {
            seen = it.iteration;
            if it.iteration == 3 {
                flag.store(true, Ordering::Relaxed);
            }
        };
        let run = planning::plan(&map("ztype"), a, &options, &mut observer);
        assert_eq!(run.stop, Stop::Cancelled, "{a}");
        assert!(run.iterations <= 4 && seen <= 4, "{a}: {}", run.iterations);
    }
}

#[test]
fn observer_sees_every_iteration_with_candidates() {
    for a in Algorithm::ALL {
        let mut calls = Vec::new();
        let mut observer = |it: &Iteration<'_>| {
            let kind_ok = match (a, it.candidates) {
                (Algorithm::Ps, Candidates::Poll { center, .. }) => center.len() == 6,
                (Algorithm::Ga, Candidates::Population(p)) => {
                    p.len() == GaSettings::default().population
                }
                (
                    Algorithm::Pso,
                    Candidates::Swarm {
                        positions,
                        velocities,
                    },
                ) => positions.len() == velocities.len() && !positions.is_empty(),
                _ => false,
            };
            assert!(kind_ok, "{a}: wrong candidates");
            calls.push((it.iteration, it.evaluations, it.best_cost.objective));
        };
        let run = planning::plan(&map("initial"), a, &opts(2), &mut observer);
        assert_eq!(calls.len(), run.iterations + 1, "{a}");
        assert!(calls.iter().enumerate().all(|(i, c)| c.0 == i), "{a}");
        let last = calls.last().copied().unwrap_or_default();
        assert_eq!(last.1, run.evaluations, "{a}");
        assert_eq!(last.2, run.breakdown.objective, "{a}");
        assert_eq!(run.trace.len(), calls.len(), "{a}");
    }
}

#[test]
fn warm_start_never_returns_worse() {
    for name in ["initial", "modified", "ztype"] {
        let m = map(name);
        let opt = optimum::exact(&m).expect("cell mode").expect("feasible");
        // A feasible but poor path: the result of a 3-iteration PS run.
        let short = RunConfig {
            max_iterations: Some(3),
            ..opts(5)
        };
        let poor = planning::plan(&m, Algorithm::Ga, &short, &mut NoObserver);
        for a in Algorithm::ALL {
            for (z, f) in [
                (&opt.z, opt.breakdown.objective),
                (&poor.best, poor.breakdown.objective),
            ] {
                let options = RunConfig {
                    warm_start: Some(z.clone()),
                    ..opts(9)
                };
                let run = planning::plan(&m, a, &options, &mut NoObserver);
                assert!(
                    run.breakdown.objective <= f + 1e-12,
                    "{a} on {name}: {} > {f}",
                    run.breakdown.objective
                );
            }
        }
    }
}

#[test]
fn literal_ranking_follows_the_plain_objective_and_guided_ranking_feasibility() {
    // Without penalty and safety weight, the straight line through the
    // obstacles (13.51) beats every feasible path (the best is 14.80): the
    // literal objective prefers it, the guided ranking never does.
    let mut m = map("initial");
    m.objective.penalty = 0.0;
    m.objective.gamma = 0.0;
    let mut literal = m.clone();
    literal.planner.ranking = Ranking::Literal;
    let best_feasible = optimum::exact(&m).unwrap().unwrap().breakdown.objective;
    for a in Algorithm::ALL {
        let lit = planning::plan(&literal, a, &opts(4), &mut NoObserver);
        let guided = planning::plan(&m, a, &opts(4), &mut NoObserver);
        assert!(guided.breakdown.feasible, "{a}");
        assert!(guided.breakdown.objective >= best_feasible - 1e-9, "{a}");
        assert!(!lit.breakdown.feasible, "{a}: {:?}", lit.breakdown.cells);
        assert!(lit.breakdown.objective < best_feasible, "{a}");
        // The reported breakdown is the objective of the returned vector.
        let again = evopath_engine::objective::Evaluator::new(&literal).breakdown(&lit.best);
        assert_eq!(lit.breakdown.objective, again.objective, "{a}");
        assert_eq!(
            lit.trace.last().map(|t| t.best),
            Some(lit.breakdown.objective)
        );
    }
}

#[test]
fn continuous_mode_returns_a_feasible_path() {
    let mut m = map("initial");
    m.planner.mode = Mode::Continuous;
    for a in Algorithm::ALL {
        let run = planning::plan(&m, a, &opts(1), &mut NoObserver);
        assert!(run.breakdown.feasible, "{a}");
        assert!(run.breakdown.cells.is_none());
    }
}

#[test]
fn plain_settings_run_without_local_search() {
    // The plain algorithms evaluate only their own candidates: at most the
    // population (swarm) per generation (iteration), and pattern search
    // only its polls; the defaults spend most evaluations in descents.
    for name in ["initial", "ztype"] {
        let mut m = map(name);
        m.planner.ps = PsSettings::plain();
        m.planner.ga = GaSettings::plain();
        m.planner.pso = PsoSettings::plain();
        let ga = planning::plan(&m, Algorithm::Ga, &opts(3), &mut NoObserver);
        assert!(ga.evaluations <= m.planner.ga.population * (ga.iterations + 1));
        let pso = planning::plan(&m, Algorithm::Pso, &opts(3), &mut NoObserver);
        assert!(pso.evaluations <= m.planner.pso.swarm * (pso.iterations + 1));
        let ps = planning::plan(&m, Algorithm::Ps, &opts(3), &mut NoObserver);
        let dirs = 2 * 2 * m.planner.waypoints;
        assert!(ps.evaluations <= 1 + dirs * ps.iterations, "{name}: ps");
        let default = planning::plan(&map(name), Algorithm::Pso, &opts(3), &mut NoObserver);
        assert!(
            default.evaluations > PsoSettings::default().swarm * (default.iterations + 1),
            "{name}: the default PSO descends"
        );
    }
}

#[test]
fn a_kept_evaluator_of_another_map_is_replaced() {
    // plan_with must plan on the map it is given, whatever evaluator it is
    // handed: an evaluator of the initial map on the modified map gives the
    // modified map's run.
    let (initial, modified) = (map("initial"), map("modified"));
    for a in Algorithm::ALL {
        let mut ev = evopath_engine::objective::Evaluator::new(&initial);
        assert!(ev.made_for(&initial) && !ev.made_for(&modified));
        let kept = without_time(planning::plan_with(
            &mut ev,
            &modified,
            a,
            &opts(4),
            &mut NoObserver,
        ));
        let fresh = without_time(planning::plan(&modified, a, &opts(4), &mut NoObserver));
        assert_eq!(kept, fresh, "{a}");
        assert!(ev.made_for(&modified));
    }
    let mut other = map("initial");
    other.planner.waypoints = 2;
    assert!(!evopath_engine::objective::Evaluator::new(&initial).made_for(&other));
    other = map("initial");
    other.objective.gamma = 5.0;
    assert!(!evopath_engine::objective::Evaluator::new(&initial).made_for(&other));
}

/// An evaluator that records the cost of every evaluation and probe.
struct Recording {
    ev: evopath_engine::objective::Evaluator,
    seen: Vec<(Vec<f64>, Cost)>,
    here: Vec<f64>,
    probed: Vec<f64>,
}

impl Recording {
    fn new(map: &Map) -> Self {
        Recording {
            ev: evopath_engine::objective::Evaluator::new(map),
            seen: Vec::new(),
            here: Vec::new(),
            probed: Vec::new(),
        }
    }

    /// The first recorded point that no later one ranks strictly before.
    fn best(&self, ranking: Ranking) -> Option<&(Vec<f64>, Cost)> {
        self.seen
            .iter()
            .reduce(|a, b| if b.1.better(&a.1, ranking) { b } else { a })
    }
}

impl Problem for Recording {
    fn lower(&self) -> &[f64] {
        self.ev.lower()
    }
    fn upper(&self) -> &[f64] {
        self.ev.upper()
    }
    fn cost(&mut self, z: &[f64]) -> Cost {
        let c = self.ev.cost(z);
        self.seen.push((z.to_vec(), c));
        c
    }
    fn cell_constant(&self) -> bool {
        self.ev.cell_constant()
    }
    fn ranking(&self) -> Ranking {
        self.ev.ranking()
    }
    fn waypoint_moves(&mut self) -> Option<&mut dyn evopath_engine::solver::WaypointMoves> {
        self.ev.waypoint_moves()?;
        Some(self)
    }
}

impl evopath_engine::solver::WaypointMoves for Recording {
    fn load(&mut self, z: &[f64]) -> Cost {
        self.here = z.to_vec();
        self.ev.load(z)
    }
    fn probe(&mut self, waypoint: usize, x: f64, y: f64, free_only: bool) -> Option<Cost> {
        let c = self.ev.probe(waypoint, x, y, free_only)?;
        self.probed = self.here.clone();
        self.probed[2 * waypoint] = x;
        self.probed[2 * waypoint + 1] = y;
        self.seen.push((self.probed.clone(), c));
        Some(c)
    }
    fn commit(&mut self) {
        self.ev.commit();
        self.here = self.probed.clone();
    }
    fn key(&self) -> Option<u64> {
        self.ev.key()
    }
}

/// Each of the three memetic solvers, with a map's settings.
fn map_solver(map: &Map, algorithm: Algorithm, dim: usize) -> Box<dyn Solver> {
    match algorithm {
        Algorithm::Ps => Box::new(PatternSearch::new(
            &map.planner.ps,
            planning::straight_line(map),
        )),
        Algorithm::Ga => Box::new(Genetic::new(&map.planner.ga, dim, None)),
        Algorithm::Pso => Box::new(Swarm::new(&map.planner.pso, dim, None)),
    }
}

#[test]
fn a_run_returns_the_best_of_every_evaluation_and_probe() {
    // The driver, not the solver, keeps the best: whatever a solver looks
    // at (polls, children, particles, the probes of its descents), the
    // outcome is the first point that nothing evaluated later beats.
    for name in ["initial", "ztype"] {
        let map = Map::builtin(name).unwrap();
        for algorithm in Algorithm::ALL {
            for seed in 1..=3 {
                let mut problem = Recording::new(&map);
                let dim = problem.dim();
                let mut solver = map_solver(&map, algorithm, dim);
                let controls = RunConfig {
                    max_evaluations: Some(3000),
                    ..RunConfig::default()
                };
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let out = execute(
                    solver.as_mut(),
                    &mut problem,
                    &controls,
                    &mut NoObserver,
                    &mut rng,
                );
                let (z, c) = problem.best(map.planner.ranking).cloned().unwrap();
                assert!(
                    problem.seen.len() >= out.evaluations,
                    "{name} {algorithm} {seed}: every counted evaluation reached the problem"
                );
                assert_eq!(out.cost, c, "{name} {algorithm} {seed}");
                assert_eq!(
                    problem.ev.cost(&out.best),
                    out.cost,
                    "{name} {algorithm} {seed}"
                );
                assert_eq!(problem.ev.cost(&z), out.cost, "{name} {algorithm} {seed}");
                let trace_end = out.trace.last().unwrap().best;
                assert_eq!(trace_end, out.cost.objective, "{name} {algorithm} {seed}");
            }
        }
    }
}

#[test]
fn a_hybrid_continues_the_global_run_and_is_never_worse() {
    // The hybrid's first phase is the global solver's own run (same limits,
    // same draws), so the pattern search after it can only improve on it;
    // the two phases share one evaluation count.
    let base = Map::builtin("ztype").unwrap();
    for algorithm in [Algorithm::Ga, Algorithm::Pso] {
        for seed in 1..=4 {
            let mut plain = base.clone();
            plain.planner.ga = GaSettings::plain();
            plain.planner.pso = PsoSettings::plain();
            let mut hybrid = plain.clone();
            hybrid.planner.ga.global.hybrid = true;
            hybrid.planner.pso.global.hybrid = true;
            let options = RunConfig {
                seed,
                ..RunConfig::default()
            };
            let alone = planning::plan(&plain, algorithm, &options, &mut NoObserver);
            let both = planning::plan(&hybrid, algorithm, &options, &mut NoObserver);
            let (a, b) = (&alone.breakdown, &both.breakdown);
            assert!(
                (b.feasible && !a.feasible)
                    || (b.feasible == a.feasible && b.objective <= a.objective),
                "{algorithm} {seed}: {} then {}",
                a.objective,
                b.objective
            );
            assert!(both.evaluations > alone.evaluations, "{algorithm} {seed}");
            assert!(both.iterations > alone.iterations, "{algorithm} {seed}");
            assert!(
                both.trace
                    .windows(2)
                    .all(|w| w[0].evaluations <= w[1].evaluations
                        && w[0].iteration <= w[1].iteration),
                "{algorithm} {seed}: one count across the phases"
            );
        }
    }
}

/// The sphere, but a NaN with the sign bit set wherever the first
/// coordinate is negative: half the box answers NaN.
fn sphere_with_negative_nans(z: &[f64]) -> f64 {
    if z[0] < 0.0 { -f64::NAN } else { sphere(z) }
}

#[test]
fn a_nan_cost_ranks_worst_whatever_its_sign_bit() {
    // `total_cmp` would put -NaN before every number, so a solver that
    // ranked by it would return a NaN point as its best.
    assert!((-f64::NAN).is_sign_negative());
    for kind in Algorithm::ALL {
        for seed in 1..=3 {
            let mut problem = function(sphere_with_negative_nans, 2, 5.0);
            let out = solve(kind, &mut problem, seed);
            assert!(
                out.cost.objective.is_finite(),
                "{kind} seed {seed}: best {:?} at {:?}",
                out.cost,
                out.best
            );
            assert!(out.best[0] >= 0.0, "{kind} seed {seed}: {:?}", out.best);
        }
    }
}
