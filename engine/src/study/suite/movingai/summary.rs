//! What a benchmark run reports: per method, per map and over every
//! problem, computed from the problems' runs alone, so that a report made
//! of merged shards is the report of the whole run; the merge and its
//! refusals; the markdown tables.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::{BenchmarkReport, MethodRun, ProblemResult, RunIdentity, Shard};
use crate::experiment::quantile;
use crate::method::Method;

/// One method over a set of problems.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MethodSummary {
    pub method: Method,
    /// Runs on problems with a path (a solver's seeds each count).
    pub runs: usize,
    pub feasible: usize,
    /// feasible / runs (null without runs).
    pub feasible_share: Option<f64>,
    /// Over feasible runs: the path's length over the scenario's optimal
    /// length.
    pub length_ratio_median: Option<f64>,
    pub length_ratio_worst: Option<f64>,
    /// Over feasible runs: (objective - best reference) / best reference.
    pub gap_to_reference_median: Option<f64>,
    pub gap_to_reference_worst: Option<f64>,
    /// Over every run: its time (a solver's whole run, a reference's
    /// search).
    pub time_median_ms: Option<f64>,
    pub time_worst_ms: Option<f64>,
}

/// One map of a report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MapSummary {
    pub map: String,
    pub width: usize,
    pub height: usize,
    /// Problems of this map in the report, and of those the ones with a
    /// path.
    pub problems: usize,
    pub solvable: usize,
    pub summaries: Vec<MethodSummary>,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v
}

/// `method` over `problems`.
fn summarize(method: Method, problems: &[&ProblemResult]) -> MethodSummary {
    let runs_of = |p: &&ProblemResult| -> Vec<MethodRun> {
        p.runs
            .iter()
            .filter(|r| r.method == method)
            .cloned()
            .collect()
    };
    let all: Vec<MethodRun> = problems.iter().flat_map(runs_of).collect();
    let counted: Vec<MethodRun> = problems
        .iter()
        .filter(|p| p.solvable)
        .flat_map(runs_of)
        .collect();
    let feasible = counted.iter().filter(|r| r.feasible).count();
    let ratios = sorted(counted.iter().filter_map(|r| r.length_ratio).collect());
    let gaps = sorted(counted.iter().filter_map(|r| r.gap_to_reference).collect());
    let times = sorted(all.iter().map(|r| r.time_ms).collect());
    MethodSummary {
        method,
        runs: counted.len(),
        feasible,
        feasible_share: (!counted.is_empty()).then(|| feasible as f64 / counted.len() as f64),
        length_ratio_median: finite(quantile(&ratios, 0.5)),
        length_ratio_worst: ratios.last().copied(),
        gap_to_reference_median: finite(quantile(&gaps, 0.5)),
        gap_to_reference_worst: gaps.last().copied(),
        time_median_ms: finite(quantile(&times, 0.5)),
        time_worst_ms: times.last().copied(),
    }
}

/// The report of `run`'s problems `results` (any order; kept by their
/// number), for `shard` (None: the whole run).
pub fn report(
    run: RunIdentity,
    shard: Option<Shard>,
    mut results: Vec<ProblemResult>,
) -> BenchmarkReport {
    results.sort_by_key(|p| p.index);
    let every: Vec<&ProblemResult> = results.iter().collect();
    let summaries = run.methods.iter().map(|&m| summarize(m, &every)).collect();
    let maps = run
        .maps
        .iter()
        .map(|m| {
            let of: Vec<&ProblemResult> = results.iter().filter(|p| p.map == m.file).collect();
            MapSummary {
                map: m.file.clone(),
                width: m.width,
                height: m.height,
                problems: of.len(),
                solvable: of.iter().filter(|p| p.solvable).count(),
                summaries: run.methods.iter().map(|&k| summarize(k, &of)).collect(),
            }
        })
        .collect();
    BenchmarkReport {
        benchmark: "movingai".to_string(),
        shard,
        problems: results.len(),
        solvable: results.iter().filter(|p| p.solvable).count(),
        summaries,
        maps,
        results,
        run,
    }
}

/// The first way two runs differ, in words ("seeds 1 in A, 3 in B").
fn difference(a: &RunIdentity, b: &RunIdentity, an: &str, bn: &str) -> Option<String> {
    let differ = |what: &str, x: String, y: String| {
        (x != y).then(|| format!("{what} {x} in {an}, {y} in {bn}"))
    };
    let names = |r: &RunIdentity| -> String {
        r.methods
            .iter()
            .map(|m| m.name())
            .collect::<Vec<_>>()
            .join(",")
    };
    let sample = |r: &RunIdentity| {
        r.sample
            .map_or("none (every problem)".into(), |s| s.to_string())
    };
    let settings = |r: &RunIdentity| format!("[{}]", r.settings.join(" "));
    let files = |r: &RunIdentity| -> String {
        r.maps
            .iter()
            .map(|m| m.file.as_str())
            .collect::<Vec<_>>()
            .join(",")
    };
    differ("evopath", a.evopath.clone(), b.evopath.clone())
        .or_else(|| differ("seeds", a.seeds.to_string(), b.seeds.to_string()))
        .or_else(|| differ("sample", sample(a), sample(b)))
        .or_else(|| differ("planners", names(a), names(b)))
        .or_else(|| differ("settings", settings(a), settings(b)))
        .or_else(|| differ("maps", files(a), files(b)))
        .or_else(|| {
            let m = a.maps.iter().zip(&b.maps).find(|(x, y)| x != y)?;
            Some(format!(
                "{} is not the same map or problems in {an} and {bn}",
                m.0.file
            ))
        })
        .or_else(|| differ("problems", a.problems.to_string(), b.problems.to_string()))
}

/// The reports of the shards of one run (each with the name of the file it
/// came from, for messages) joined into the report of the whole run. Refused
/// with the reason: reports of different runs, a shard twice or missing, a
/// whole run among shards.
pub fn merge(parts: Vec<(String, BenchmarkReport)>) -> Result<BenchmarkReport, String> {
    let Some((first_name, first)) = parts.first() else {
        return Err("nothing to merge: give the JSON files of the shards".into());
    };
    for (name, p) in &parts[1..] {
        if let Some(d) = difference(&first.run, &p.run, first_name, name) {
            return Err(format!(
                "{first_name} and {name} are parts of different runs: {d}"
            ));
        }
    }
    let count = match first.shard {
        Some(s) => s.count,
        None if parts.len() == 1 => 1,
        None => {
            return Err(format!(
                "{first_name} is a whole run, not a shard: it merges with nothing"
            ));
        }
    };
    let mut seen: BTreeMap<usize, &str> = BTreeMap::new();
    for (name, p) in &parts {
        let shard = p.shard.unwrap_or(Shard { index: 1, count: 1 });
        if shard.count != count {
            return Err(format!(
                "{first_name} is a shard of {count} parts, {name} of {}: shard the run the same way",
                shard.count
            ));
        }
        if let Some(other) = seen.insert(shard.index, name) {
            return Err(format!("shard {shard} is in both {other} and {name}"));
        }
    }
    if let Some(k) = (1..=count).find(|k| !seen.contains_key(k)) {
        return Err(format!(
            "shard {k}/{count} is missing: give the JSON of every shard of the run"
        ));
    }
    let run = first.run.clone();
    let results: Vec<ProblemResult> = parts.into_iter().flat_map(|(_, p)| p.results).collect();
    if results.len() != run.problems {
        return Err(format!(
            "the shards hold {} problems, but the run has {}: a file was changed or cut",
            results.len(),
            run.problems
        ));
    }
    Ok(report(run, None, results))
}

/// A share as a percentage, a ratio, a gap and a time, or "n/a".
fn share(v: Option<f64>) -> String {
    v.map_or("n/a".into(), |s| format!("{:.1}%", 100.0 * s))
}

fn ratio(v: Option<f64>) -> String {
    v.map_or("n/a".into(), |r| format!("{r:.4}"))
}

fn gap(v: Option<f64>) -> String {
    v.map_or("n/a".into(), |g| {
        let p = 100.0 * g;
        format!("{:+.2}%", if p.abs() < 0.005 { 0.0 } else { p })
    })
}

fn ms(v: Option<f64>) -> String {
    v.map_or("n/a".into(), |t| format!("{t:.2}"))
}

impl BenchmarkReport {
    /// The report as markdown: what ran, then a table over every problem
    /// and one per map.
    pub fn markdown(&self) -> String {
        let mut out = String::new();
        let r = &self.run;
        let sample = r.sample.map_or("every problem".to_string(), |s| {
            format!("{s} problems a map spread over its buckets")
        });
        let shard = self.shard.map_or(String::new(), |s| format!(", shard {s}"));
        let _ = writeln!(
            out,
            "Moving AI benchmark: {} maps, {} problems ({sample}{shard}), {} with a path; solvers over seeds 1..={}, references once a problem. Length: the path's over the scenario's optimal length; gap: the objective's over the better reference's; time: a solver's whole run, a reference's search.\n",
            r.maps.len(),
            self.problems,
            self.solvable,
            r.seeds
        );
        table(&mut out, "All maps", &self.summaries);
        for m in &self.maps {
            let title = format!(
                "{} ({} x {}, {} problem{}, {} with a path)",
                crate::text::escape_display(&m.map),
                m.width,
                m.height,
                m.problems,
                plural(m.problems),
                m.solvable
            );
            table(&mut out, &title, &m.summaries);
        }
        out
    }
}

/// "s" unless one.
pub fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

fn table(out: &mut String, title: &str, rows: &[MethodSummary]) {
    let _ = writeln!(out, "### {title}\n");
    out.push_str("| planner | runs | feasible | length / optimal median | worst | gap to reference median | worst | time median (ms) | worst |\n");
    out.push_str("|---|---|---|---|---|---|---|---|---|\n");
    for s in rows {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            s.method.label(),
            s.runs,
            share(s.feasible_share),
            ratio(s.length_ratio_median),
            ratio(s.length_ratio_worst),
            gap(s.gap_to_reference_median),
            gap(s.gap_to_reference_worst),
            ms(s.time_median_ms),
            ms(s.time_worst_ms)
        );
    }
    out.push('\n');
}
