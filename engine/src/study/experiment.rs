//! Experiments: every solver over seeds 1..=N on one map, summarized against
//! the exact optimum, and rendered in the layout of the paper's Table 2.
//! The references (A*, any-angle) run beside them when asked, once each
//! (they draw no random numbers), and on maps where the exact search cannot
//! run every entry is measured against the better of the two
//! (docs/model.md, references).

use std::fmt::Write as _;
use std::sync::Arc;

use serde::Serialize;

use crate::map::{Map, Mode};
use crate::method::Method;
use crate::objective::{Breakdown, Evaluator, Segments};
use crate::optimum;
use crate::planning::{self, OutOfTime, Run};
use crate::reference::{self, ReferencePlanner, ReferenceRun};
use crate::solver::{Algorithm, NoObserver, RunConfig};

/// A run succeeds when its objective is within this of the exact optimum.
pub const SUCCESS_TOLERANCE: f64 = 1e-9;

/// Order statistics of a sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Stats {
    pub best: f64,
    pub median: f64,
    pub mean: f64,
    /// Sample standard deviation (n - 1); 0 for one value.
    pub std: f64,
    pub worst: f64,
}

impl Stats {
    /// Statistics of a non-empty sample (NaN everywhere when empty).
    pub fn of(values: &[f64]) -> Stats {
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        if n == 0 {
            return Stats {
                best: f64::NAN,
                median: f64::NAN,
                mean: f64::NAN,
                std: f64::NAN,
                worst: f64::NAN,
            };
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let var = if n > 1 {
            v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64
        } else {
            0.0
        };
        Stats {
            best: v[0],
            median: quantile(&v, 0.5),
            mean,
            std: var.sqrt(),
            worst: v[n - 1],
        }
    }
}

/// `share` (0.01 = 1%) as a percentage shown to `decimals` places, with a
/// value that would show as -0.00 shown as 0.00.
pub fn percentage(share: f64, decimals: i32) -> f64 {
    let p = share * 100.0;
    if p.abs() < 0.5 * 10f64.powi(-decimals) {
        0.0
    } else {
        p
    }
}

/// The q-quantile of sorted values, by linear interpolation.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let pos = q.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let (i, frac) = (pos.floor() as usize, pos.fract());
    let j = (i + 1).min(sorted.len() - 1);
    sorted[i] + (sorted[j] - sorted[i]) * frac
}

/// One solver over many seeds, or one reference's single run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// The solver or reference (`ps`, ..., `astar`, `anyangle`).
    pub algorithm: Method,
    /// Seeds run; 1 for a reference, which draws no random numbers and
    /// runs once whatever the seeds.
    pub runs: usize,
    /// Section 5 objective of the returned paths.
    pub objective: Stats,
    /// Runs that returned a feasible path.
    pub feasible: usize,
    /// Runs within [`SUCCESS_TOLERANCE`] of the exact optimum (cell mode).
    pub successes: Option<usize>,
    /// successes / runs.
    pub success_rate: Option<f64>,
    /// Wall-clock time per run, milliseconds.
    pub time_median_ms: f64,
    pub time_p10_ms: f64,
    pub time_p90_ms: f64,
    pub evaluations_median: f64,
    pub iterations_median: f64,
    /// Continuous mode: runs that returned a feasible path at or below the
    /// cell-mode exact optimum (within [`SUCCESS_TOLERANCE`]).
    pub at_or_below_cell: Option<usize>,
    /// Continuous mode: median of (objective - refined) / refined over the
    /// runs, against the refined reference ([`Reference`]).
    pub gap_to_refined_median: Option<f64>,
    /// Where the exact search cannot run: median and worst of (objective -
    /// reference) / reference over the runs, against the experiment's
    /// `reference_objective` (null when no reference found a path).
    pub gap_to_reference_median: Option<f64>,
    pub gap_to_reference_worst: Option<f64>,
}

/// What continuous-mode results are measured against: the exact optimum
/// of the map in cell mode (cell centres are points of the continuous
/// space, so a good continuous solver reaches it or goes below), and that
/// optimum refined over the continuous coordinates
/// ([`planning::refined`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Reference {
    pub cell_optimum: f64,
    pub refined: f64,
}

impl Reference {
    /// The reference of a continuous-mode `map` (None in cell mode, or when
    /// the map in cell mode has no exact optimum, or the configuration
    /// ends it).
    pub fn of(map: &Map, config: &RunConfig) -> Option<Reference> {
        Reference::with_segments(map, &Segments::of(map), config)
    }

    /// [`Reference::of`] on the segment geometry `segments` of `map`.
    fn with_segments(map: &Map, segments: &Arc<Segments>, config: &RunConfig) -> Option<Reference> {
        if map.planner.mode != Mode::Continuous {
            return None;
        }
        let (cell_optimum, refined) = refined_optimum(map, segments.clone(), config).ok()??;
        Some(Reference {
            cell_optimum,
            refined: refined.objective,
        })
    }

    /// `summary` of `runs` measured against this reference.
    pub fn measure(&self, summary: &mut Summary, runs: &[Run]) {
        let below = runs
            .iter()
            .filter(|r| {
                r.breakdown.feasible
                    && r.breakdown.objective <= self.cell_optimum + SUCCESS_TOLERANCE
            })
            .count();
        let mut gaps: Vec<f64> = runs
            .iter()
            .map(|r| (r.breakdown.objective - self.refined) / self.refined)
            .collect();
        gaps.sort_by(f64::total_cmp);
        summary.at_or_below_cell = Some(below);
        summary.gap_to_refined_median = Some(quantile(&gaps, 0.5));
    }
}

/// The exact optimum of `map` taken in cell mode (its objective), and that
/// optimum's path refined over the continuous coordinates
/// ([`planning::refined`]); `Ok(None)` when no path is feasible.
pub fn refined_optimum(
    map: &Map,
    segments: Arc<Segments>,
    config: &RunConfig,
) -> Result<Option<(f64, Breakdown)>, optimum::OptimumError> {
    let mut cells = map.clone();
    cells.planner.mode = Mode::Cell;
    let Some(best) = optimum::exact_with(&cells, segments, config)? else {
        return Ok(None);
    };
    let refined = planning::refined(map, &best.z);
    Ok(Some((best.breakdown.objective, refined)))
}

/// Summarize runs of one algorithm against an optional exact optimum.
pub fn summarize(algorithm: impl Into<Method>, runs: &[Run], optimum: Option<f64>) -> Summary {
    let objectives: Vec<f64> = runs.iter().map(|r| r.breakdown.objective).collect();
    let mut times: Vec<f64> = runs.iter().map(|r| r.elapsed.as_secs_f64() * 1e3).collect();
    times.sort_by(f64::total_cmp);
    let mut evals: Vec<f64> = runs.iter().map(|r| r.evaluations as f64).collect();
    evals.sort_by(f64::total_cmp);
    let mut iters: Vec<f64> = runs.iter().map(|r| r.iterations as f64).collect();
    iters.sort_by(f64::total_cmp);
    let successes = optimum.map(|opt| {
        objectives
            .iter()
            .filter(|&&f| (f - opt).abs() <= SUCCESS_TOLERANCE)
            .count()
    });
    Summary {
        algorithm: algorithm.into(),
        runs: runs.len(),
        objective: Stats::of(&objectives),
        feasible: runs.iter().filter(|r| r.breakdown.feasible).count(),
        successes,
        success_rate: successes.map(|s| s as f64 / runs.len().max(1) as f64),
        time_median_ms: quantile(&times, 0.5),
        time_p10_ms: quantile(&times, 0.1),
        time_p90_ms: quantile(&times, 0.9),
        evaluations_median: quantile(&evals, 0.5),
        iterations_median: quantile(&iters, 0.5),
        at_or_below_cell: None,
        gap_to_refined_median: None,
        gap_to_reference_median: None,
        gap_to_reference_worst: None,
    }
}

/// The summary of a reference's one run, against an optional exact
/// optimum: the fields of a solver's, with one run, no iterations and no
/// evaluations (a reference does not evaluate the objective while it
/// searches; its path is scored once).
pub fn summarize_reference(run: &ReferenceRun, optimum: Option<f64>) -> Summary {
    let f = run.breakdown.objective;
    let time = run.elapsed.as_secs_f64() * 1e3;
    let successes = optimum.map(|opt| usize::from((f - opt).abs() <= SUCCESS_TOLERANCE));
    Summary {
        algorithm: Method::Reference(run.planner),
        runs: 1,
        objective: Stats::of(&[f]),
        feasible: usize::from(run.breakdown.feasible),
        successes,
        success_rate: successes.map(|s| s as f64),
        time_median_ms: time,
        time_p10_ms: time,
        time_p90_ms: time,
        evaluations_median: 0.0,
        iterations_median: 0.0,
        at_or_below_cell: None,
        gap_to_refined_median: None,
        gap_to_reference_median: None,
        gap_to_reference_worst: None,
    }
}

/// `summary`'s gaps to the best reference `best` from its runs'
/// objectives.
fn measure_against_reference(summary: &mut Summary, objectives: &[f64], best: f64) {
    let mut gaps: Vec<f64> = objectives
        .iter()
        .map(|f| (f - best) / best.abs().max(f64::MIN_POSITIVE))
        .collect();
    gaps.sort_by(f64::total_cmp);
    summary.gap_to_reference_median = Some(quantile(&gaps, 0.5));
    summary.gap_to_reference_worst = gaps.last().copied();
}

/// True where the exact search cannot run on `map` (taken in cell mode, as
/// continuous mode measures against the cell-mode optimum): over 1024
/// cells, or over 256 with the turn smoothness. The references stand in
/// there.
pub fn exact_out_of_reach(map: &Map) -> bool {
    let mut cells = map.clone();
    cells.planner.mode = Mode::Cell;
    optimum::defined_for(&cells).is_err()
}

/// Every requested solver over seeds 1..=seeds on one map.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Experiment {
    pub map: String,
    pub seeds: u64,
    /// The exact optimum's objective (cell mode).
    pub optimum: Option<f64>,
    /// Continuous mode: the cell-mode optimum and its refinement.
    pub reference: Option<Reference>,
    /// Where the exact search cannot run ([`exact_out_of_reach`]): the
    /// lower objective of A* and any-angle, what `gap_to_reference_*`
    /// measure against (null when neither found a path, or elsewhere).
    pub reference_objective: Option<f64>,
    /// Which reference gave `reference_objective`.
    pub reference_method: Option<Method>,
    /// Solvers first, then references.
    pub summaries: Vec<Summary>,
    /// Why there is no exact optimum, in words (the text outputs say it;
    /// the JSON has `optimum` null).
    #[serde(skip)]
    pub exact_absent: Option<String>,
}

/// Why `map` has no exact optimum when `found` is none: the map's size
/// where the exact search cannot run (even in cell mode), its mode, or no
/// feasible path.
fn exact_absence(map: &Map, found: Option<f64>, reference: Option<&Reference>) -> Option<String> {
    if found.is_some() {
        return None;
    }
    let mut cells = map.clone();
    cells.planner.mode = Mode::Cell;
    Some(match optimum::defined_for(&cells) {
        Err(e) => e.to_string(),
        Ok(()) if map.planner.mode != Mode::Cell && reference.is_some() => {
            optimum::defined_for(map)
                .err()
                .map_or_else(String::new, |e| e.to_string())
        }
        Ok(()) => "no feasible path from start to target".to_string(),
    })
}

/// The exact optimum's objective, when it is defined for this map.
pub fn exact_objective(map: &Map) -> Option<f64> {
    exact_objective_until(map, &Segments::of(map), &RunConfig::default()).unwrap_or(None)
}

/// [`exact_objective`] held by `config`: it fails once the configuration
/// ends it (where the optimum is not defined, `Ok(None)`).
fn exact_objective_until(
    map: &Map,
    segments: &Arc<Segments>,
    config: &RunConfig,
) -> Result<Option<f64>, optimum::OptimumError> {
    match optimum::exact_with(map, segments.clone(), config) {
        Ok(found) => Ok(found.map(|o| o.breakdown.objective)),
        Err(e @ (optimum::OptimumError::TimeLimit | optimum::OptimumError::Cancelled)) => Err(e),
        Err(_) => Ok(None),
    }
}

/// Run `algorithms` on `map` for seeds 1..=seeds with default options.
///
/// The runs share one evaluator, so only the first pays for computing the
/// segment geometry of the cells it visits (see [`planning::plan_with`]).
pub fn compare(map: &Map, algorithms: &[Algorithm], seeds: u64) -> Experiment {
    match compare_with(map, algorithms, seeds, &RunConfig::default()) {
        Ok(e) => e,
        Err(_) => unreachable!("without a deadline no run stops at a time limit"),
    }
}

/// [`compare`] held by `config` (its seed and warm start are not used):
/// fails once its deadline passes.
pub fn compare_with(
    map: &Map,
    algorithms: &[Algorithm],
    seeds: u64,
    config: &RunConfig,
) -> Result<Experiment, OutOfTime> {
    compare_with_references(map, algorithms, &[], seeds, config)
}

/// [`compare_with`], and each of `references` once, as entries after the
/// solvers'. Where the exact search cannot run both references run (the
/// gaps are measured against the better), whether or not they are entries.
/// The progress steps once for the exact optimum, once per reference run
/// and once per solver run.
pub fn compare_with_references(
    map: &Map,
    algorithms: &[Algorithm],
    references: &[ReferencePlanner],
    seeds: u64,
    config: &RunConfig,
) -> Result<Experiment, OutOfTime> {
    let total = algorithms.len() * seeds as usize + references.len();
    // One segment geometry for the exact optimum and every run.
    let segments = Segments::of(map);
    let optimum =
        exact_objective_until(map, &segments, config).map_err(|_| OutOfTime { done: 0, total })?;
    let reference = Reference::with_segments(map, &segments, config);
    if config.ended() {
        return Err(OutOfTime { done: 0, total });
    }
    config.ticked();
    let mut ev = Evaluator::with_segments(map, segments);
    let out_of_reach = exact_out_of_reach(map);
    let planners: Vec<ReferencePlanner> = ReferencePlanner::ALL
        .into_iter()
        .filter(|r| out_of_reach || references.contains(r))
        .collect();
    let reference_runs: Vec<ReferenceRun> = planners
        .iter()
        .map(|&r| {
            let run = reference::run(r, map, &mut ev);
            config.ticked();
            run
        })
        .collect();
    let best = reference::best_of(&reference_runs).filter(|_| out_of_reach);
    let mut done = references.len();
    let mut summaries = Vec::with_capacity(algorithms.len() + references.len());
    for &a in algorithms {
        let mut runs: Vec<Run> = Vec::with_capacity(seeds as usize);
        for seed in 1..=seeds {
            let run_config = config.for_run(seed, None);
            let run = planning::plan_with(&mut ev, map, a, &run_config, &mut NoObserver);
            if run.out_of_time() {
                return Err(OutOfTime { done, total });
            }
            runs.push(run);
            done += 1;
            config.ticked();
        }
        let mut summary = summarize(a, &runs, optimum);
        if let Some(r) = &reference {
            r.measure(&mut summary, &runs);
        }
        if let Some((_, f)) = best {
            let objectives: Vec<f64> = runs.iter().map(|r| r.breakdown.objective).collect();
            measure_against_reference(&mut summary, &objectives, f);
        }
        summaries.push(summary);
    }
    for run in reference_runs
        .iter()
        .filter(|r| references.contains(&r.planner))
    {
        let mut summary = summarize_reference(run, optimum);
        if let Some((_, f)) = best {
            measure_against_reference(&mut summary, &[run.breakdown.objective], f);
        }
        summaries.push(summary);
    }
    Ok(Experiment {
        map: map.name.clone(),
        seeds,
        optimum,
        reference,
        reference_objective: best.map(|(_, f)| f),
        reference_method: best.map(|(r, _)| Method::Reference(r)),
        summaries,
        exact_absent: exact_absence(map, optimum, reference.as_ref()),
    })
}

impl Experiment {
    /// The paper's Table 2 layout (Algorithms | Objective function | Time
    /// (sec)), with our columns after it. Objective = median over seeds.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "| Algorithms | Objective function | Time (sec) | Best | Mean | Std | Worst | Success | Time p10-p90 (sec) | Evaluations |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
        for m in &self.summaries {
            let success = match (m.successes, m.success_rate, m.at_or_below_cell) {
                (Some(k), Some(r), _) => format!("{k}/{} ({:.0}%)", m.runs, r * 100.0),
                (_, _, Some(k)) => format!(
                    "{k}/{} at or below the cell optimum; gap to refined {:.2}%",
                    m.runs,
                    percentage(m.gap_to_refined_median.unwrap_or(f64::NAN), 2)
                ),
                _ => match (m.gap_to_reference_median, m.gap_to_reference_worst) {
                    (Some(g), Some(w)) => format!(
                        "gap to the best reference {:.2}% (worst {:.2}%)",
                        percentage(g, 2),
                        percentage(w, 2)
                    ),
                    _ => "n/a".to_string(),
                },
            };
            let _ = writeln!(
                s,
                "| {} | {:.4} | {:.6} | {:.4} | {:.4} | {:.4} | {:.4} | {} | {:.6}-{:.6} | {:.0} |",
                m.algorithm.label(),
                m.objective.median,
                m.time_median_ms / 1e3,
                m.objective.best,
                m.objective.mean,
                m.objective.std,
                m.objective.worst,
                success,
                m.time_p10_ms / 1e3,
                m.time_p90_ms / 1e3,
                m.evaluations_median,
            );
        }
        let _ = writeln!(s);
        let opt = match (self.optimum, self.reference) {
            (Some(o), _) => format!("{o:.6}"),
            (None, Some(r)) => format!(
                "not defined (continuous mode); cell-mode optimum {:.6}, refined {:.6}",
                r.cell_optimum, r.refined
            ),
            (None, None) => match (self.reference_method, self.reference_objective) {
                (Some(m), Some(f)) => format!(
                    "out of the exact search's reach (over 1024 cells, or over 256 with the turn smoothness); the best reference is {} at {f:.6}, and gaps are against it",
                    m.label()
                ),
                _ => format!(
                    "none ({})",
                    self.exact_absent.as_deref().unwrap_or("no feasible path")
                ),
            },
        };
        let once = if self
            .summaries
            .iter()
            .any(|m| m.algorithm.is_deterministic())
        {
            "; references run once (they draw no random numbers)"
        } else {
            ""
        };
        let _ = writeln!(
            s,
            "Map: {}; seeds 1..={}{once}; objective and time are medians; exact optimum: {opt}.",
            crate::text::escape_display(&self.map),
            self.seeds
        );
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_of_a_small_sample() {
        let s = Stats::of(&[3.0, 1.0, 2.0, 4.0]);
        assert_eq!((s.best, s.median, s.worst, s.mean), (1.0, 2.5, 4.0, 2.5));
        assert!((s.std - (5.0f64 / 3.0).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn quantiles_interpolate() {
        let v = [0.0, 10.0, 20.0];
        assert_eq!(quantile(&v, 0.25), 5.0);
        assert_eq!(quantile(&v, 0.9), 18.0);
    }
}
