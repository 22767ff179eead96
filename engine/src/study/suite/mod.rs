//! A benchmark suite with ground truth: families of maps generated from a
//! seed, the exact optimum of each, and every solver over seeds, summarized
//! by success (the exact optimum reached), feasibility, gap, evaluations
//! and time. On maps where the exact search cannot run (over 1024 cells,
//! or over 256 with the turn smoothness) the references stand in: every
//! run is measured against the better of A* and any-angle (docs/model.md,
//! references), which also run as entries of their own when asked.
//! `movingai` runs the Moving AI benchmark's problems the same way.
//!
//! A family is a rule for drawing one map from a random stream. Map `i` of
//! a suite with seed `s` is drawn from ChaCha8 seeded with `s` on stream
//! `i`, so a map does not depend on how many maps the suite has, and the
//! suite is the same on every machine and thread count. The runs use every
//! core (rayon); their results do not depend on the order they run in.

use std::fmt::Write as _;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde::Serialize;

mod families;
mod generate;
pub mod movingai;
mod new_map;

pub use generate::{Family, Generated, generate, generate_all, generate_all_sized, generate_sized};
pub use new_map::{Layout, NEW_MAP_SIDES, new_map};

use crate::experiment::{SUCCESS_TOLERANCE, exact_out_of_reach, quantile};
use crate::map::Mode;
use crate::method::Method;
use crate::objective::{Breakdown, Evaluator};
use crate::optimum::{self, OptimumError};
use crate::planning::{self, OutOfTime};
use crate::reference::{self, ReferencePlanner, ReferenceRun};
use crate::solver::{Algorithm, NoObserver, RunConfig, Stop};

/// What one solver run, or one reference's run, on one map gave.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseRun {
    pub algorithm: Method,
    /// The solver's seed; null for a reference, which runs once.
    pub seed: Option<u64>,
    pub objective: f64,
    pub feasible: bool,
    /// Reached the exact optimum (within [`SUCCESS_TOLERANCE`]); in
    /// continuous mode, a feasible path at or below the cell-mode optimum.
    /// None when the map has no feasible path.
    pub success: Option<bool>,
    /// (objective - optimum) / optimum, for feasible runs on maps with one;
    /// in continuous mode against the refined optimum.
    pub gap: Option<f64>,
    /// (objective - reference) / reference for feasible runs on maps where
    /// the exact search cannot run, against the case's
    /// `reference_objective`.
    pub gap_to_reference: Option<f64>,
    pub evaluations: usize,
    /// The run's own time: a solver's whole run, a reference's search.
    pub time_ms: f64,
}

/// One map of the suite: its shape, its optimum and the runs on it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Case {
    pub name: String,
    pub width: usize,
    pub height: usize,
    pub waypoints: usize,
    pub obstacles: usize,
    /// The exact optimum's objective (in continuous mode, of the map in
    /// cell mode); None when no feasible path exists.
    pub optimum: Option<f64>,
    /// Continuous mode: the exact optimum refined over the continuous
    /// coordinates, what the gaps are measured against.
    pub refined: Option<f64>,
    pub exact_ms: f64,
    /// Where the exact search cannot run: the lower objective of A* and
    /// any-angle (None when neither finds a path, and elsewhere).
    pub reference_objective: Option<f64>,
    /// Which reference gave it.
    pub reference_method: Option<Method>,
    pub runs: Vec<CaseRun>,
}

impl Case {
    /// The map has a feasible path to measure against: an exact optimum,
    /// or where there is none to compute, a reference's path.
    pub fn solvable(&self) -> bool {
        self.optimum.is_some() || self.reference_objective.is_some()
    }
}

/// One solver (or reference) over the whole suite.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SolverSummary {
    pub algorithm: Method,
    /// Runs on maps with a feasible path ([`Case::solvable`]).
    pub runs: usize,
    pub successes: usize,
    /// successes over the runs on maps with an exact optimum (null when
    /// no map has one).
    pub success_rate: f64,
    /// Share of those runs that returned a feasible path.
    pub feasible_rate: f64,
    /// Over feasible runs on maps with a feasible path.
    pub gap_median: f64,
    pub gap_worst: f64,
    /// Over feasible runs on maps measured against the references.
    pub gap_to_reference_median: f64,
    pub gap_to_reference_worst: f64,
    pub evaluations_median: f64,
    pub evaluations_p10: f64,
    pub evaluations_p90: f64,
    pub time_median_ms: f64,
    pub time_p90_ms: f64,
}

/// A whole suite: how it was made, the summary per solver and every case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Suite {
    pub family: Family,
    pub suite_seed: u64,
    /// How the maps' waypoints decode (every map of a suite has the same).
    pub mode: Mode,
    pub maps: usize,
    pub seeds: u64,
    /// Maps with a feasible path (the others count for no solver).
    pub solvable: usize,
    /// Of those, the maps where the exact search cannot run, measured
    /// against the best reference.
    pub reference_maps: usize,
    pub exact_median_ms: f64,
    pub exact_worst_ms: f64,
    pub summaries: Vec<SolverSummary>,
    pub cases: Vec<Case>,
}

/// What a suite run takes besides the maps.
pub struct SuiteRun<'a> {
    pub family: Family,
    pub suite_seed: u64,
    pub algorithms: &'a [Algorithm],
    /// References to run as entries of their own, once a map.
    pub references: &'a [ReferencePlanner],
    pub seeds: u64,
    /// The deadline (the suite then fails with [`OutOfTime`]) and the
    /// progress, called after each map is done (from any thread).
    pub config: RunConfig,
}

/// The exact optimum and every solver over seeds 1..=seeds on each map,
/// in parallel over maps.
pub fn run(maps: &[Generated], spec: &SuiteRun<'_>) -> Result<Suite, OutOfTime> {
    // Runs finished, in every map (a map the deadline cut counts those it
    // did), as every experiment counts them.
    let done = AtomicUsize::new(0);
    let late = AtomicBool::new(false);
    let total = maps.len();
    let cases: Vec<Option<Case>> = maps
        .par_iter()
        .map(|g| {
            if late.load(Ordering::Relaxed) {
                return None;
            }
            let case = run_case(g, spec, &done);
            match &case {
                Some(_) => spec.config.ticked(),
                None => late.store(true, Ordering::Relaxed),
            }
            case
        })
        .collect();
    let Some(cases) = cases.into_iter().collect::<Option<Vec<Case>>>() else {
        let per_map = spec.algorithms.len() * spec.seeds as usize + spec.references.len();
        return Err(OutOfTime {
            done: done.load(Ordering::Relaxed),
            total: total * per_map,
        });
    };
    let mode = maps.first().map_or(Mode::Cell, |g| g.map.planner.mode);
    Ok(summarize(spec, mode, cases))
}

/// One map: None if the deadline cut it short. Each run finished (a
/// solver's, or a reference's that is an entry) counts in `done`.
fn run_case(g: &Generated, spec: &SuiteRun<'_>, done: &AtomicUsize) -> Option<Case> {
    let map = &g.map;
    let clock = Instant::now();
    // In continuous mode the ground truth is the optimum of the map in cell
    // mode (its cell centres are continuous points), and its refinement.
    let continuous = map.planner.mode == Mode::Continuous;
    let mut cells = map.clone();
    cells.planner.mode = Mode::Cell;
    let found = match optimum::exact_with(&cells, g.segments.clone(), &spec.config) {
        Ok(found) => found,
        Err(OptimumError::TimeLimit | OptimumError::Cancelled) => return None,
        // Outside the exact search's scope (a large map, or the turn
        // smoothness over 256 cells): the references stand in.
        Err(_) => None,
    };
    let exact_ms = clock.elapsed().as_secs_f64() * 1e3;
    let refined = found
        .as_ref()
        .filter(|_| continuous)
        .map(|o| planning::refined(map, &o.z).objective);
    let optimum = found.map(|o| o.breakdown.objective);
    let mut ev = Evaluator::with_segments(map, g.segments.clone());
    let out_of_reach = exact_out_of_reach(map);
    let references: Vec<ReferenceRun> = ReferencePlanner::ALL
        .into_iter()
        .filter(|r| out_of_reach || spec.references.contains(r))
        .map(|r| reference::run(r, map, &mut ev))
        .collect();
    let entries = references
        .iter()
        .filter(|r| spec.references.contains(&r.planner))
        .count();
    done.fetch_add(entries, Ordering::Relaxed);
    let truth = Truth {
        optimum,
        refined,
        reference: reference::best_of(&references)
            .filter(|_| out_of_reach)
            .map(|(_, f)| f),
    };
    let mut runs = Vec::with_capacity(spec.algorithms.len() * spec.seeds as usize);
    for &algorithm in spec.algorithms {
        for seed in 1..=spec.seeds {
            let run_config = spec.config.for_run(seed, None);
            let run = planning::plan_with(&mut ev, map, algorithm, &run_config, &mut NoObserver);
            if run.stop == Stop::TimeLimit {
                return None;
            }
            done.fetch_add(1, Ordering::Relaxed);
            let mut r = truth.case_run(algorithm.into(), &run.breakdown, run.elapsed);
            r.seed = Some(seed);
            r.evaluations = run.evaluations;
            runs.push(r);
        }
    }
    for r in references
        .iter()
        .filter(|r| spec.references.contains(&r.planner))
    {
        runs.push(truth.case_run(r.planner.into(), &r.breakdown, r.elapsed));
    }
    let best = reference::best_of(&references).filter(|_| out_of_reach);
    Some(Case {
        name: map.name.clone(),
        width: map.width(),
        height: map.height(),
        waypoints: map.planner.waypoints,
        obstacles: map.obstacles().count(),
        optimum,
        refined,
        exact_ms,
        reference_objective: best.map(|(_, f)| f),
        reference_method: best.map(|(r, _)| r.into()),
        runs,
    })
}

/// What a case's runs are measured against.
struct Truth {
    optimum: Option<f64>,
    /// Continuous mode: the refined optimum.
    refined: Option<f64>,
    /// Out of the exact search's reach: the best reference's objective.
    reference: Option<f64>,
}

impl Truth {
    /// A run of `algorithm` that returned `b` in `elapsed`, measured (no
    /// seed, no evaluations: the caller sets a solver's).
    fn case_run(&self, algorithm: Method, b: &Breakdown, elapsed: Duration) -> CaseRun {
        let gap = |o: f64| (b.objective - o) / o.abs().max(f64::MIN_POSITIVE);
        let success = self.optimum.map(|o| match self.refined {
            Some(_) => b.feasible && b.objective <= o + SUCCESS_TOLERANCE,
            None => (b.objective - o).abs() <= SUCCESS_TOLERANCE,
        });
        CaseRun {
            algorithm,
            seed: None,
            objective: b.objective,
            feasible: b.feasible,
            success,
            gap: self
                .refined
                .or(self.optimum)
                .filter(|_| b.feasible)
                .map(gap),
            gap_to_reference: self.reference.filter(|_| b.feasible).map(gap),
            evaluations: 0,
            time_ms: elapsed.as_secs_f64() * 1e3,
        }
    }
}

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v
}

fn summarize(spec: &SuiteRun<'_>, mode: Mode, cases: Vec<Case>) -> Suite {
    let exact = sorted(cases.iter().map(|c| c.exact_ms).collect());
    let methods: Vec<Method> = spec
        .algorithms
        .iter()
        .map(|&a| Method::from(a))
        .chain(spec.references.iter().map(|&r| Method::from(r)))
        .collect();
    let summaries = methods
        .into_iter()
        .map(|algorithm| summarize_method(&cases, algorithm))
        .collect();
    Suite {
        family: spec.family,
        suite_seed: spec.suite_seed,
        mode,
        maps: cases.len(),
        seeds: spec.seeds,
        solvable: cases.iter().filter(|c| c.solvable()).count(),
        reference_maps: cases
            .iter()
            .filter(|c| c.reference_objective.is_some())
            .count(),
        exact_median_ms: quantile(&exact, 0.5),
        exact_worst_ms: exact.last().copied().unwrap_or(f64::NAN),
        summaries,
        cases,
    }
}

/// One method over every case.
fn summarize_method(cases: &[Case], algorithm: Method) -> SolverSummary {
    let of = |c: &'_ Case| -> Vec<CaseRun> {
        c.runs
            .iter()
            .filter(|r| r.algorithm == algorithm)
            .cloned()
            .collect()
    };
    let runs: Vec<CaseRun> = cases.iter().filter(|c| c.solvable()).flat_map(of).collect();
    let exact_runs = cases
        .iter()
        .filter(|c| c.optimum.is_some())
        .map(|c| of(c).len())
        .sum::<usize>();
    let n = runs.len();
    let share = |k: usize, n: usize| if n == 0 { 0.0 } else { k as f64 / n as f64 };
    let successes = runs.iter().filter(|r| r.success == Some(true)).count();
    let feasible = runs.iter().filter(|r| r.feasible).count();
    let gaps = sorted(runs.iter().filter_map(|r| r.gap).collect());
    let to_reference = sorted(runs.iter().filter_map(|r| r.gap_to_reference).collect());
    let all: Vec<CaseRun> = cases.iter().flat_map(of).collect();
    let evals = sorted(all.iter().map(|r| r.evaluations as f64).collect());
    let times = sorted(all.iter().map(|r| r.time_ms).collect());
    let no_optimum = exact_runs == 0 && cases.iter().any(|c| c.reference_objective.is_some());
    SolverSummary {
        algorithm,
        runs: n,
        successes,
        success_rate: if no_optimum {
            f64::NAN
        } else {
            share(successes, exact_runs)
        },
        feasible_rate: share(feasible, n),
        gap_median: quantile(&gaps, 0.5),
        gap_worst: gaps.last().copied().unwrap_or(f64::NAN),
        gap_to_reference_median: quantile(&to_reference, 0.5),
        gap_to_reference_worst: to_reference.last().copied().unwrap_or(f64::NAN),
        evaluations_median: quantile(&evals, 0.5),
        evaluations_p10: quantile(&evals, 0.1),
        evaluations_p90: quantile(&evals, 0.9),
        time_median_ms: quantile(&times, 0.5),
        time_p90_ms: quantile(&times, 0.9),
    }
}

impl Suite {
    /// The summary as a markdown table (times in seconds, as every
    /// markdown table of evopath gives them).
    pub fn markdown(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "Suite `{}` (seed {}): {} maps, {} with a feasible path; seeds 1..={} per solver. Exact optimum: median {:.6} sec, worst {:.6} sec.\n",
            self.family,
            self.suite_seed,
            self.maps,
            self.solvable,
            self.seeds,
            self.exact_median_ms / 1e3,
            self.exact_worst_ms / 1e3
        );
        if self.mode == Mode::Continuous {
            out.push_str("Continuous mode: success is a feasible path at or below the exact optimum of the map in cell mode; gaps are against that optimum refined over the continuous coordinates.\n\n");
        }
        let references = self.reference_maps > 0;
        if references {
            let _ = writeln!(
                out,
                "{} maps are out of the exact search's reach (over 1024 cells, or over 256 with the turn smoothness): their runs are measured against the better of A* and any-angle (gap to reference), and count for no success. References run once a map.\n",
                self.reference_maps
            );
        }
        let (extra, rule) = if references {
            (
                " gap to reference median | gap to reference worst |",
                "---|---|",
            )
        } else {
            ("", "")
        };
        let _ = writeln!(
            out,
            "| solver | runs | success | feasible | gap median | gap worst |{extra} evaluations median (p10-p90) | time median (p90) (sec) |"
        );
        let _ = writeln!(out, "|---|---|---|---|---|---|{rule}---|---|");
        for s in &self.summaries {
            let success = if s.success_rate.is_finite() {
                format!("{:.1}% ({})", 100.0 * s.success_rate, s.successes)
            } else {
                "n/a".to_string()
            };
            let extra = if references {
                format!(
                    " {} | {} |",
                    percent(s.gap_to_reference_median),
                    percent(s.gap_to_reference_worst)
                )
            } else {
                String::new()
            };
            let _ = writeln!(
                out,
                "| {} | {} | {success} | {:.1}% | {} | {} |{extra} {:.0} ({:.0}-{:.0}) | {:.6} ({:.6}) |",
                s.algorithm.label(),
                s.runs,
                100.0 * s.feasible_rate,
                percent(s.gap_median),
                percent(s.gap_worst),
                s.evaluations_median,
                s.evaluations_p10,
                s.evaluations_p90,
                s.time_median_ms / 1e3,
                s.time_p90_ms / 1e3
            );
        }
        out
    }
}

/// A gap as a signed percentage, or "n/a"; a gap that rounds to zero is
/// "+0.00%", never "-0.00%".
pub fn percent(gap: f64) -> String {
    if !gap.is_finite() {
        return "n/a".into();
    }
    let text = format!("{:+.2}%", 100.0 * gap);
    if text == "-0.00%" {
        "+0.00%".into()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gap_that_rounds_to_zero_has_no_minus() {
        assert_eq!(percent(-1e-9), "+0.00%");
        assert_eq!(percent(0.0123), "+1.23%");
        assert_eq!(percent(-0.0123), "-1.23%");
        assert_eq!(percent(f64::NAN), "n/a");
    }
}
