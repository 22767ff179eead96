//! The Moving AI benchmark as a suite (Sturtevant, "Benchmarks for
//! Grid-Based Pathfinding", 2012): the `.scen` problems of a set of
//! imported maps, every solver over seeds and both references on each,
//! summarized per map and over all of them by the feasible share, the path
//! length over the scenario's optimal length, the objective's gap to the
//! better reference (docs/model.md, references) and the time per run.
//!
//! Which problems run is decided before anything runs and does not depend
//! on threads or machines: every problem of a map (ordered by bucket, then
//! as the files give them), or `sample` of them spread evenly over that
//! order; then the run's problems, map after map, are numbered from 0 and
//! shard K of N takes those whose number is K - 1 modulo N. A report keeps
//! every problem's runs, so the reports of all N shards merge into the
//! report of the whole run ([`merge`]), times aside.

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

mod summary;

pub use summary::{MapSummary, MethodSummary, merge, plural, report};

use crate::map::Map;
use crate::map::movingai::{self, BenchmarkProblem};
use crate::method::Method;
use crate::objective::{Breakdown, Evaluator, Segments};
use crate::planning::{self, OutOfTime};
use crate::reference::{self, ReferencePlanner};
use crate::solver::{Algorithm, NoObserver, RunConfig, Stop};

/// One imported map and the problems of the scenario files that name it.
#[derive(Clone, Debug)]
pub struct BenchmarkMap {
    /// The map's file name as the problems name it (`arena.map`).
    pub file: String,
    /// The map as the importer made it (`movingai::parse_map`), with any
    /// settings the caller changed; each problem puts its start and goal
    /// on a copy (`movingai::apply_problem`).
    pub map: Map,
    /// Every problem, in the order of the files (by name) and their lines.
    pub problems: Vec<BenchmarkProblem>,
}

/// Part K (1-based) of N of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// Whether the run's problem number `n` (from 0) is in this part.
    pub fn holds(&self, n: usize) -> bool {
        n % self.count == self.index - 1
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;
    /// `K/N` with 1 <= K <= N.
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("a shard is K/N with 1 <= K <= N (the K-th of N parts), not {s:?}");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if n == 0 || k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { index: k, count: n })
    }
}

/// What a benchmark run takes besides the maps.
pub struct BenchmarkRun<'a> {
    /// The solvers; both references always run (they are what the gaps
    /// are measured against).
    pub algorithms: &'a [Algorithm],
    /// Seeds 1..=seeds of each solver on each problem.
    pub seeds: u64,
    /// Problems per map, spread over its buckets; None for all.
    pub sample: Option<usize>,
    pub shard: Option<Shard>,
    /// What the caller changed on every map, in its own words (`--plain`,
    /// `--set ps.restarts=60`): part of what makes two reports parts of
    /// one run.
    pub settings: Vec<String>,
    /// The deadline (the run then fails with [`OutOfTime`]) and the
    /// progress, called after each problem (from any thread).
    pub config: RunConfig,
}

/// What makes a run the run it is: two reports merge only when these are
/// equal.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunIdentity {
    /// The engine's version: another version may plan otherwise.
    pub evopath: String,
    pub methods: Vec<Method>,
    pub seeds: u64,
    pub sample: Option<usize>,
    pub settings: Vec<String>,
    pub maps: Vec<MapIdentity>,
    /// Problems of the whole run (every shard).
    pub problems: usize,
}

/// One map of a run, as far as merging needs to know it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MapIdentity {
    pub file: String,
    pub width: usize,
    pub height: usize,
    /// Problems its scenario files hold, and of those the run's.
    pub problems: usize,
    pub selected: usize,
    /// A hash (64-bit FNV-1a, hex) of its obstacles, settings and problems.
    pub fingerprint: String,
}

/// One problem and every run on it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProblemResult {
    /// The problem's number in the run (from 0).
    pub index: usize,
    pub map: String,
    /// Its line in its scenario file, and its bucket.
    pub line: usize,
    pub bucket: usize,
    /// Benchmark coordinates (x from the left, y from the top).
    pub start: (usize, usize),
    pub goal: (usize, usize),
    /// The scenario's optimal length.
    pub optimal_length: f64,
    /// The m the solvers ran with.
    pub waypoints: usize,
    /// A* found a path: the problem counts for the feasible share.
    pub solvable: bool,
    /// The lower objective of A* and any-angle, and which.
    pub reference_objective: Option<f64>,
    pub reference_method: Option<Method>,
    /// Solvers (seed after seed), then A*, then any-angle.
    pub runs: Vec<MethodRun>,
}

/// One run of one method on one problem.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MethodRun {
    pub method: Method,
    /// Null for a reference, which runs once.
    pub seed: Option<u64>,
    /// Null when a reference found no path.
    pub objective: Option<f64>,
    pub feasible: bool,
    pub length: Option<f64>,
    /// Feasible runs: length / the scenario's optimal length.
    pub length_ratio: Option<f64>,
    /// Feasible runs: (objective - reference) / reference.
    pub gap_to_reference: Option<f64>,
    /// A solver's evaluations; nodes expanded for a reference.
    pub evaluations: usize,
    /// All the run computes: a solver's whole run, its start included; a
    /// reference's search.
    pub time_ms: f64,
}

/// A whole run, or one shard of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BenchmarkReport {
    /// Always `movingai`: what kind of report a file holds.
    pub benchmark: String,
    pub run: RunIdentity,
    /// The part this report holds; null for a whole run.
    pub shard: Option<Shard>,
    /// Problems in this report, and of those the ones with a path.
    pub problems: usize,
    pub solvable: usize,
    /// Per method over every problem of the report.
    pub summaries: Vec<MethodSummary>,
    pub maps: Vec<MapSummary>,
    pub results: Vec<ProblemResult>,
}

/// Why a run stopped.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BenchmarkError {
    #[error(transparent)]
    OutOfTime(#[from] OutOfTime),
    #[error("{map}: scenario line {line}: {message}")]
    Problem {
        map: String,
        line: usize,
        message: String,
    },
}

/// The problems of a run, map after map: (map, problem) indices.
pub fn select(maps: &[BenchmarkMap], sample: Option<usize>) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for (mi, m) in maps.iter().enumerate() {
        let mut order: Vec<usize> = (0..m.problems.len()).collect();
        order.sort_by_key(|&i| m.problems[i].bucket);
        let n = order.len();
        match sample {
            Some(k) if k < n => {
                // k points evenly spread over the order, each in the middle
                // of its stretch.
                out.extend((0..k).map(|i| (mi, order[(2 * i + 1) * n / (2 * k)])));
            }
            _ => out.extend(order.into_iter().map(|i| (mi, i))),
        }
    }
    out
}

/// Every selected problem of this run's shard: both references, then
/// every solver over seeds, in parallel over problems.
pub fn run(
    maps: &[BenchmarkMap],
    spec: &BenchmarkRun<'_>,
) -> Result<BenchmarkReport, BenchmarkError> {
    let selection = select(maps, spec.sample);
    let identity = identity(maps, spec, &selection);
    let mine: Vec<(usize, (usize, usize))> = selection
        .into_iter()
        .enumerate()
        .filter(|(n, _)| spec.shard.is_none_or(|s| s.holds(*n)))
        .collect();
    // One geometry per map: its problems change only start and goal.
    let geometries: Vec<Arc<Segments>> = maps.iter().map(|m| Segments::of(&m.map)).collect();
    let late = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
    let results: Vec<Option<Result<ProblemResult, BenchmarkError>>> = mine
        .par_iter()
        .map(|&(index, (mi, pi))| {
            if late.load(Ordering::Relaxed) {
                return None;
            }
            let r = run_problem(&maps[mi], &geometries[mi], pi, index, spec);
            match &r {
                Some(_) => {
                    done.fetch_add(1, Ordering::Relaxed);
                    spec.config.ticked();
                }
                None => late.store(true, Ordering::Relaxed),
            }
            r
        })
        .collect();
    let per_problem = spec.algorithms.len() * spec.seeds as usize + ReferencePlanner::ALL.len();
    let out_of_time = || OutOfTime {
        done: done.load(Ordering::Relaxed) * per_problem,
        total: mine.len() * per_problem,
    };
    let mut kept = Vec::with_capacity(results.len());
    for r in results {
        kept.push(r.ok_or_else(out_of_time)??);
    }
    Ok(report(identity, spec.shard, kept))
}

/// One problem; None when the deadline cut it short.
fn run_problem(
    base: &BenchmarkMap,
    geometry: &Arc<Segments>,
    problem: usize,
    index: usize,
    spec: &BenchmarkRun<'_>,
) -> Option<Result<ProblemResult, BenchmarkError>> {
    let p = &base.problems[problem];
    let mut map = base.map.clone();
    if let Err(e) = movingai::apply_problem(&mut map, &base.file, p) {
        return Some(Err(BenchmarkError::Problem {
            map: base.file.clone(),
            line: p.line,
            message: e.message,
        }));
    }
    let mut ev = Evaluator::with_segments(&map, geometry.clone());
    let references: Vec<_> = ReferencePlanner::ALL
        .into_iter()
        .map(|r| reference::run(r, &map, &mut ev))
        .collect();
    let best = reference::best_of(&references);
    let measure = Measure {
        optimal_length: p.optimal_length,
        reference: best.map(|(_, f)| f),
    };
    let mut runs = Vec::with_capacity(spec.algorithms.len() * spec.seeds as usize + 2);
    for &a in spec.algorithms {
        for seed in 1..=spec.seeds {
            let config = spec.config.for_run(seed, None);
            let began = Instant::now();
            let run = planning::plan_with(&mut ev, &map, a, &config, &mut NoObserver);
            let time = began.elapsed();
            if run.stop == Stop::TimeLimit {
                return None;
            }
            let mut r = measure.run(a.into(), &run.breakdown, run.evaluations);
            r.seed = Some(seed);
            r.time_ms = time.as_secs_f64() * 1e3;
            runs.push(r);
        }
    }
    for r in &references {
        let mut run = measure.run(r.planner.into(), &r.breakdown, r.expanded());
        run.time_ms = r.elapsed.as_secs_f64() * 1e3;
        runs.push(run);
    }
    Some(Ok(ProblemResult {
        index,
        map: base.file.clone(),
        line: p.line,
        bucket: p.bucket,
        start: p.start,
        goal: p.goal,
        optimal_length: p.optimal_length,
        waypoints: map.planner.waypoints,
        solvable: references[0].path.is_some(),
        reference_objective: measure.reference,
        reference_method: best.map(|(r, _)| r.into()),
        runs,
    }))
}

/// What a problem's runs are measured against.
struct Measure {
    optimal_length: f64,
    reference: Option<f64>,
}

impl Measure {
    /// The run of `method` that returned `b` (no seed, no time: the caller
    /// sets them).
    fn run(&self, method: Method, b: &Breakdown, evaluations: usize) -> MethodRun {
        let finite = |v: f64| v.is_finite().then_some(v);
        let feasible = b.feasible.then_some(());
        MethodRun {
            method,
            seed: None,
            objective: finite(b.objective),
            feasible: b.feasible,
            length: finite(b.length),
            length_ratio: feasible
                .and_then(|()| finite(b.length / self.optimal_length.max(f64::MIN_POSITIVE))),
            gap_to_reference: feasible
                .and(self.reference)
                .and_then(|r| finite((b.objective - r) / r.abs().max(f64::MIN_POSITIVE))),
            evaluations,
            time_ms: 0.0,
        }
    }
}

/// The identity of a run on `maps` by `spec` with `selection`.
fn identity(
    maps: &[BenchmarkMap],
    spec: &BenchmarkRun<'_>,
    selection: &[(usize, usize)],
) -> RunIdentity {
    let methods = spec
        .algorithms
        .iter()
        .map(|&a| Method::from(a))
        .chain(Method::REFERENCES)
        .collect();
    RunIdentity {
        evopath: env!("CARGO_PKG_VERSION").to_string(),
        methods,
        seeds: spec.seeds,
        sample: spec.sample,
        settings: spec.settings.clone(),
        maps: maps
            .iter()
            .enumerate()
            .map(|(mi, m)| MapIdentity {
                file: m.file.clone(),
                width: m.map.width(),
                height: m.map.height(),
                problems: m.problems.len(),
                selected: selection.iter().filter(|(i, _)| *i == mi).count(),
                fingerprint: fingerprint(m),
            })
            .collect(),
        problems: selection.len(),
    }
}

/// 64-bit FNV-1a of a map's obstacles, its objective and planner settings
/// (as its TOML writes them) and its problems, as hex.
fn fingerprint(m: &BenchmarkMap) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for &b in bytes {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    eat(m.map.to_toml().as_bytes());
    for p in &m.problems {
        let fields = [p.line, p.bucket, p.start.0, p.start.1, p.goal.0, p.goal.1];
        for f in fields {
            eat(&(f as u64).to_le_bytes());
        }
        eat(&p.optimal_length.to_bits().to_le_bytes());
    }
    format!("{h:016x}")
}
