//! What a drive reports (docs/model.md, drives): one planner's figures,
//! several planners side by side in the layout of the paper's Table 1, and
//! a map's drive in words.

use std::fmt::Write as _;

use serde::{Serialize, Serializer};

use super::{Drive, DriveError, End, Method, Replanning};
use crate::geometry::Point;
use crate::map::{Cell, Change, Map, Replan};
use crate::objective::{finite_or_null, points_as_pairs};
use crate::solver::RunConfig;

impl Drive {
    /// What the drive reports (docs/model.md, drives).
    pub fn report(&self) -> DriveReport {
        let mut times: Vec<f64> = self.replannings.iter().map(|r| r.time_ms).collect();
        times.sort_by(f64::total_cmp);
        DriveReport {
            method: self.method,
            end: self.end,
            arrived: (self.end == Some(End::Arrived)).then(|| self.tick.saturating_sub(1)),
            ticks: self.tick,
            length: self.length,
            replans: self.replannings.iter().filter(|r| r.tick > 0).count(),
            adopted: self
                .replannings
                .iter()
                .filter(|r| r.tick > 0 && r.adopted)
                .count(),
            plan_time_median_ms: median(&times),
            plan_time_worst_ms: times.last().copied().unwrap_or(f64::NAN),
            blocked_ticks: self.blocked_ticks,
            first_blocked: self.first_blocked,
            clearance: self.clearance,
            first_objective: self.replannings.first().map(|r| r.objective),
            last_objective: self
                .replannings
                .iter()
                .rev()
                .find(|r| r.adopted)
                .map(|r| r.objective),
            first_time_ms: self.replannings.first().map(|r| r.time_ms),
            travelled: self.travelled.clone(),
            replannings: self.replannings.clone(),
        }
    }
}

/// The median of sorted values (NaN when there are none).
fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => sorted[n / 2],
        _ => (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0,
    }
}

pub(super) fn option_finite<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Some(x) if x.is_finite() => s.serialize_f64(*x),
        _ => s.serialize_none(),
    }
}

/// What one drive reports.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DriveReport {
    pub method: Method,
    pub end: Option<End>,
    /// The tick in which the robot reached the target.
    pub arrived: Option<u32>,
    /// Ticks run.
    pub ticks: u32,
    /// Length of the path travelled.
    pub length: f64,
    /// Searches after tick 0.
    pub replans: usize,
    /// Searches after tick 0 whose plan was taken.
    pub adopted: usize,
    /// Planner time per search (tick 0 included), median and worst.
    #[serde(serialize_with = "finite_or_null")]
    pub plan_time_median_ms: f64,
    #[serde(serialize_with = "finite_or_null")]
    pub plan_time_worst_ms: f64,
    /// Ticks the robot waited because its plan was infeasible.
    pub blocked_ticks: u32,
    /// The first tick at which the rest of a plan was blocked.
    pub first_blocked: Option<u32>,
    /// Least distance between the path travelled and the obstacles as they
    /// were at each tick (null with no obstacles).
    #[serde(serialize_with = "finite_or_null")]
    pub clearance: f64,
    /// Objective of the plan made at tick 0.
    #[serde(serialize_with = "option_finite")]
    pub first_objective: Option<f64>,
    /// Objective of the last plan taken, from where it was made.
    #[serde(serialize_with = "option_finite")]
    pub last_objective: Option<f64>,
    pub first_time_ms: Option<f64>,
    /// The path travelled, as points.
    #[serde(serialize_with = "points_as_pairs")]
    pub travelled: Vec<Point>,
    pub replannings: Vec<Replanning>,
}

impl DriveReport {
    /// The report without its measured times: what two drives with the same
    /// map, settings and seed agree on.
    pub fn without_times(&self) -> DriveReport {
        let mut r = self.clone();
        r.plan_time_median_ms = 0.0;
        r.plan_time_worst_ms = 0.0;
        r.first_time_ms = None;
        r.replannings.iter_mut().for_each(|p| p.time_ms = 0.0);
        r
    }
}

/// Drives of several planners on one map.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Drives {
    pub map: String,
    pub seed: u64,
    pub speed: f64,
    pub replan: String,
    pub margin: f64,
    pub max_ticks: u32,
    pub reports: Vec<DriveReport>,
    /// Why the exact reference is not among the drives, when it was asked
    /// for with the others (`--algo all`) where it is not defined.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact_absent: Option<String>,
}

/// Drive `map` with each method, one after another, with the same seed
/// (`config.seed`). Stops early (the reports so far, the last one
/// unfinished) when the cancel flag is set or the deadline passes.
pub fn run_all(map: &Map, methods: &[Method], config: &RunConfig) -> Result<Drives, DriveError> {
    let seed = config.seed;
    let mut reports = Vec::new();
    for &method in methods {
        let mut drive = Drive::new(map, method, config.clone())?;
        drive.run();
        reports.push(drive.report());
        if matches!(drive.end(), Some(End::Cancelled | End::TimeLimit)) {
            break;
        }
    }
    Ok(Drives {
        map: map.name.clone(),
        seed,
        speed: map.drive.speed,
        replan: map.drive.replan.to_string(),
        margin: map.drive.margin,
        max_ticks: map.drive.max_ticks,
        reports,
        exact_absent: None,
    })
}

/// A map's drive in words, one line each: the `[drive]` settings, the
/// events with their ticks, the movers (for `show` and help pages).
pub fn describe(map: &Map) -> Vec<String> {
    let d = &map.drive;
    let replan = match d.replan {
        Replan::Blocked => "when the rest of the plan is blocked".to_string(),
        Replan::Every => "every tick".to_string(),
        Replan::Ticks(n) => format!("every {n} ticks and whenever blocked"),
    };
    let mut out = vec![format!(
        "drive: {} cells per tick, replan {replan}, margin {}, at most {} ticks",
        d.speed, d.margin, d.max_ticks
    )];
    let numbers = |cells: &[Cell]| {
        cells
            .iter()
            .map(|c| map.number(*c).to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    for e in &map.events {
        let what = match &e.change {
            Change::Move { from, to } => format!("{} move to {}", numbers(from), numbers(to)),
            Change::Add(c) => format!("obstacles added at {}", numbers(c)),
            Change::Remove(c) => format!("obstacles removed at {}", numbers(c)),
        };
        out.push(format!(
            "event at tick {} (scenario step {}): {what}",
            e.drive_tick(d),
            e.step
        ));
    }
    for (i, m) in map.movers.iter().enumerate() {
        let steps: Vec<String> = m.steps.iter().map(|(x, y)| format!("({x},{y})")).collect();
        out.push(format!(
            "mover {}: cells {}, offsets {}, every {} tick(s) from tick {}, {}",
            i + 1,
            numbers(&m.cells),
            steps.join(" "),
            m.every,
            m.first,
            m.repeat.name()
        ));
    }
    out
}

fn secs(ms: Option<f64>) -> String {
    match ms {
        Some(v) if v.is_finite() => format!("{:.6}", v / 1e3),
        _ => "-".into(),
    }
}

fn num(v: Option<f64>) -> String {
    match v {
        Some(v) if v.is_finite() => format!("{v:.4}"),
        _ => "-".into(),
    }
}

impl Drives {
    /// The layout of the paper's Table 1 (objective and time of the first
    /// plan and of the last plan taken), extended with the drive figures.
    pub fn markdown(&self) -> String {
        let mut s = String::from(
            "| Algorithms | Objective function of the first plan | Objective function of the last plan | Time for the first plan (sec) | Arrived (tick) | Ticks | Length travelled | Replans (taken) | Plan time median (sec) | Plan time worst (sec) | Blocked ticks | Least clearance |\n",
        );
        s.push_str(&"|---".repeat(12));
        s.push_str("|\n");
        for r in &self.reports {
            let arrived = match (r.arrived, r.end) {
                (Some(t), _) => t.to_string(),
                (None, Some(e)) => format!("no ({})", e.name()),
                (None, None) => "no".into(),
            };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {:.4} | {} ({}) | {} | {} | {} | {} |",
                r.method.label(),
                num(r.first_objective),
                num(r.last_objective),
                secs(r.first_time_ms),
                arrived,
                r.ticks,
                r.length,
                r.replans,
                r.adopted,
                secs(Some(r.plan_time_median_ms)),
                secs(Some(r.plan_time_worst_ms)),
                r.blocked_ticks,
                num(Some(r.clearance)),
            );
        }
        let _ = writeln!(
            s,
            "\nMap: {}; seed {}; speed {} cells per tick; replan {}; margin {}; at most {} ticks.",
            crate::text::escape_display(&self.map),
            self.seed,
            self.speed,
            self.replan,
            self.margin,
            self.max_ticks
        );
        if let Some(why) = &self.exact_absent {
            let _ = writeln!(s, "Exact reference: not driven ({why}).");
        }
        s
    }
}
