//! The paper's experiment section as a report: a README in markdown and the
//! SVG figures it links, for the initial, modified and Z-type environments.
//!
//! Every figure and number but the times is deterministic for a seed range:
//! paths, convergence and success are drawn against evaluations.
//!
//! The README's sections are written here in the order they appear (about
//! 600 lines); the animations are in `report/animations.rs`.

use std::fmt::Write as _;

use crate::animation::AnimationError;
use crate::drive::{Drive, End, Method};
use crate::experiment::{SUCCESS_TOLERANCE, quantile};
use crate::figure::{self, Band, Drawn, FigureError, LineChart, PathFigure};
use crate::map::{Map, MapErrorKind};
use crate::objective::{Breakdown, Evaluator, Segments};
use crate::optimum::{self, OptimumError};
use crate::planning::{self, OutOfTime, Run};
use crate::scenario::{self, ScenarioError};
use crate::solver::{Algorithm, NoObserver, RunConfig, TracePoint};

mod animations;
pub use animations::{ReportGif, animation_names, animations};

/// One file of a report.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportFile {
    pub name: String,
    pub contents: String,
}

/// What a report is made with.
pub struct ReportSpec {
    /// Seeds 1..=seeds per solver and map.
    pub seeds: u64,
    /// The command line that makes it, the program's version and the
    /// machine, as the README states them.
    pub command: String,
    pub version: String,
    pub machine: String,
    /// The deadline and the progress of the whole report.
    pub config: RunConfig,
    /// Link the animations ([`animations`] makes them) from the README.
    pub animations: bool,
}

#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error(transparent)]
    OutOfTime(#[from] OutOfTime),
    #[error(transparent)]
    Figure(#[from] FigureError),
    #[error("the built-in map {0} is missing")]
    Map(&'static str),
    #[error(transparent)]
    Scenario(MapErrorKind),
    #[error(transparent)]
    Animation(#[from] AnimationError),
}

/// The paper's values (Table 1: initial and modified; Table 2: Z-type):
/// objective and seconds, in the order GA, PS, PSO.
const PAPER_TABLE1: [(Algorithm, [f64; 4]); 3] = [
    (Algorithm::Ga, [17.8051, 18.4410, 0.9310, 1.1180]),
    (Algorithm::Ps, [17.3103, 17.7430, 0.6800, 0.8310]),
    (Algorithm::Pso, [16.9362, 17.7001, 2.2300, 2.5590]),
];
const PAPER_TABLE2: [(Algorithm, [f64; 2]); 3] = [
    (Algorithm::Ga, [22.4599, 0.9310]),
    (Algorithm::Ps, [22.0439, 0.7879]),
    (Algorithm::Pso, [21.9185, 2.5920]),
];

/// Points on the evaluation axis of the charts.
const CHART_POINTS: usize = 80;

/// Every solver's runs on one map, and its exact optimum.
struct Study {
    key: &'static str,
    map: Map,
    optimum: Option<optimum::Optimum>,
    runs: Vec<(Algorithm, Vec<Run>)>,
}

fn study(key: &'static str, seeds: u64, config: &RunConfig) -> Result<Study, ReportError> {
    let map = Map::builtin(key).ok_or(ReportError::Map(key))?;
    let total = Algorithm::ALL.len() * seeds as usize;
    let segments = Segments::of(&map);
    let optimum = match optimum::exact_with(&map, segments.clone(), config) {
        Ok(found) => found,
        Err(OptimumError::TimeLimit | OptimumError::Cancelled) => {
            return Err(OutOfTime { done: 0, total }.into());
        }
        Err(_) => None,
    };
    config.ticked();
    let mut ev = Evaluator::with_segments(&map, segments);
    let mut runs = Vec::new();
    let mut done = 0;
    for a in Algorithm::ALL {
        let mut of = Vec::with_capacity(seeds as usize);
        for seed in 1..=seeds {
            let run = planning::plan_with(
                &mut ev,
                &map,
                a,
                &config.for_run(seed, None),
                &mut NoObserver,
            );
            if run.out_of_time() {
                return Err(OutOfTime { done, total }.into());
            }
            of.push(run);
            done += 1;
            config.ticked();
        }
        runs.push((a, of));
    }
    Ok(Study {
        key,
        map,
        optimum,
        runs,
    })
}

/// The best objective so far after `x` evaluations (infinite before the
/// first evaluation).
fn best_at(trace: &[TracePoint], x: f64) -> f64 {
    let k = trace.partition_point(|t| t.evaluations as f64 <= x);
    if k == 0 {
        f64::INFINITY
    } else {
        trace[k - 1].best
    }
}

/// Evaluation counts spread evenly on a log scale from 1 to `max`.
fn log_grid(max: f64) -> Vec<f64> {
    let top = max.max(10.0).ln();
    (0..CHART_POINTS)
        .map(|i| (top * i as f64 / (CHART_POINTS - 1) as f64).exp())
        .collect()
}

fn bands(s: &Study, value: impl Fn(&[Run], f64) -> (f64, f64, f64)) -> Vec<Band> {
    let max = s
        .runs
        .iter()
        .flat_map(|(_, r)| r.iter().map(|r| r.evaluations as f64))
        .fold(10.0, f64::max);
    let xs = log_grid(max);
    s.runs
        .iter()
        .map(|(a, runs)| Band {
            algorithm: *a,
            points: xs
                .iter()
                .map(|&x| {
                    let (lo, mid, hi) = value(runs, x);
                    (x, lo, mid, hi)
                })
                .collect(),
        })
        .collect()
}

fn convergence(s: &Study, seeds: u64) -> Result<String, ReportError> {
    let b = bands(s, |runs, x| {
        let mut v: Vec<f64> = runs.iter().map(|r| best_at(&r.trace, x)).collect();
        v.sort_by(f64::total_cmp);
        (quantile(&v, 0.1), quantile(&v, 0.5), quantile(&v, 0.9))
    });
    let opt = s.optimum.as_ref().map(|o| o.breakdown.objective);
    let reference = opt.unwrap_or_else(|| {
        b.iter()
            .filter_map(|b| b.points.last().map(|p| p.2))
            .fold(f64::INFINITY, f64::min)
    });
    let chart = LineChart {
        title: format!(
            "{}: best objective so far (median of {seeds} seeds, band 10th-90th percentile)",
            s.map.name
        ),
        y_desc: "best objective so far".into(),
        bands: &b,
        y_range: (reference * 0.99, reference * 1.3),
        reference: opt.map(|o| (o, format!("exact optimum {o:.4}"))),
        legend_left: false,
    };
    Ok(figure::line_chart_svg(&chart)?)
}

fn success(s: &Study, seeds: u64) -> Result<Option<String>, ReportError> {
    let Some(opt) = s.optimum.as_ref().map(|o| o.breakdown.objective) else {
        return Ok(None);
    };
    let b = bands(s, |runs, x| {
        let hit = runs
            .iter()
            .filter(|r| best_at(&r.trace, x) <= opt + SUCCESS_TOLERANCE)
            .count() as f64;
        let share = hit / runs.len().max(1) as f64;
        (share, share, share)
    });
    let chart = LineChart {
        title: format!(
            "{}: share of {seeds} seeds at the exact optimum",
            s.map.name
        ),
        y_desc: "success rate".into(),
        bands: &b,
        y_range: (0.0, 1.02),
        reference: None,
        legend_left: true,
    };
    Ok(Some(figure::line_chart_svg(&chart)?))
}

fn path_figure<'a>(
    map: &'a Map,
    title: String,
    paths: Vec<Drawn<'a>>,
    optimum: Option<&'a Breakdown>,
) -> PathFigure<'a> {
    PathFigure {
        map,
        title,
        paths,
        optimum,
        numbers: true,
        trails: Vec::new(),
    }
}

/// The names of every file a report may write, README.md first: what is
/// checked in the folder before the experiments run.
pub fn file_names() -> Vec<String> {
    let mut names = vec!["README.md".to_string()];
    for key in ["initial", "modified", "ztype"] {
        names.extend(
            Algorithm::ALL
                .iter()
                .map(|a| format!("paths-{key}-{a}.svg")),
        );
        names.push(format!("paths-{key}-all.svg"));
        names.push(format!("convergence-{key}.svg"));
        names.push(format!("success-{key}.svg"));
    }
    for a in Algorithm::ALL {
        names.push(format!("dynamic-{a}.svg"));
        names.push(format!("drive-{a}.svg"));
    }
    names
}

/// The report's files, README.md first.
pub fn build(spec: &ReportSpec) -> Result<Vec<ReportFile>, ReportError> {
    let mut studies = Vec::new();
    for key in ["initial", "modified", "ztype"] {
        studies.push(study(key, spec.seeds, &spec.config)?);
    }
    let mut report = Report::default();
    report.header(spec);
    report.paths(&studies)?;
    let initial = &studies[0].map;
    let sc = scenario::run_with(
        initial,
        &Algorithm::ALL,
        false,
        &spec.config.for_run(1, None),
    )
    .map_err(|e| match e {
        ScenarioError::OutOfTime(t) => ReportError::OutOfTime(t),
        ScenarioError::Event(k) => ReportError::Scenario(k),
    })?;
    let mut after = initial.clone();
    after.apply_step(1).map_err(ReportError::Scenario)?;
    let moved = Moved {
        before: initial,
        after: &after,
        opt_before: studies[0].optimum.as_ref().map(|o| &o.breakdown),
        opt_after: optimum::exact(&after).ok().flatten(),
    };
    report.dynamic(&moved, &sc)?;
    report.drives(&moved, &spec.config)?;
    report.table1(&moved, &sc);
    report.table2(&studies[2], spec.seeds);
    report.charts(&studies, spec.seeds)?;
    if spec.animations {
        report.animations();
    }
    let mut files = report.files;
    files.insert(
        0,
        ReportFile {
            name: "README.md".into(),
            contents: report.md,
        },
    );
    Ok(files)
}

/// The README being written and the figures beside it.
#[derive(Default)]
struct Report {
    md: String,
    files: Vec<ReportFile>,
}

/// The initial map and the map after its event step, with their optima.
struct Moved<'a> {
    before: &'a Map,
    after: &'a Map,
    opt_before: Option<&'a Breakdown>,
    opt_after: Option<optimum::Optimum>,
}

impl Report {
    /// The title, how it was made, and what the numbers mean.
    fn header(&mut self, spec: &ReportSpec) {
        let seeds = spec.seeds;
        let _ = writeln!(
            self.md,
            "# The paper's experiments, reproduced by evopath\n"
        );
        let _ = writeln!(
            self.md,
            "Made by `{}` (evopath {}) on {}. Seeds 1..={seeds} per solver and map. Every figure and number but the times is the same on every run of this command; the times are this machine's.\n",
            spec.command, spec.version, spec.machine
        );
        let _ = writeln!(
            self.md,
            "The maps are reconstructions of the paper's (its figures are not in its text), and the paper does not say how many waypoints it used, so its values and ours differ. The exact optimum is the minimum over every path with the map's number of waypoints (cell mode); a solver's run succeeds when it reaches it within {SUCCESS_TOLERANCE:e}.\n"
        );
    }

    /// Paths, per map: each solver alone, then all three (seed 1).
    fn paths(&mut self, studies: &[Study]) -> Result<(), ReportError> {
        let _ = writeln!(self.md, "## Paths (seed 1)\n");
        for s in studies {
            let opt = s.optimum.as_ref().map(|o| &o.breakdown);
            let first: Vec<Drawn<'_>> = s
                .runs
                .iter()
                .map(|(a, r)| Drawn {
                    algorithm: *a,
                    breakdown: &r[0].breakdown,
                })
                .collect();
            let _ = writeln!(self.md, "### {}\n", s.map.name);
            for d in &first {
                let name = format!("paths-{}-{}.svg", s.key, d.algorithm);
                let title = format!("{}: {} (seed 1)", s.map.name, d.algorithm.label());
                let svg = figure::path_svg(&path_figure(&s.map, title, vec![*d], opt))?;
                self.files.push(ReportFile {
                    name: name.clone(),
                    contents: svg,
                });
                let _ = writeln!(
                    self.md,
                    "![{} on {}]({name})\n",
                    d.algorithm.label(),
                    s.map.name
                );
            }
            let name = format!("paths-{}-all.svg", s.key);
            let title = format!("{}: the three solvers (seed 1)", s.map.name);
            let svg = figure::path_svg(&path_figure(&s.map, title, first.clone(), opt))?;
            self.files.push(ReportFile {
                name: name.clone(),
                contents: svg,
            });
            let _ = writeln!(self.md, "![All three on {}]({name})\n", s.map.name);
        }
        Ok(())
    }

    /// The dynamic environment: plan, move the obstacle, replan warm.
    fn dynamic(&mut self, moved: &Moved<'_>, sc: &scenario::Scenario) -> Result<(), ReportError> {
        let (initial, after) = (moved.before, moved.after);
        let (opt_before, opt_after) = (moved.opt_before, &moved.opt_after);
        let _ = writeln!(
            self.md,
            "## The dynamic environment (seed 1)\n\nEach solver plans on the initial environment; then the obstacle at cells 62 and 72 moves to 58 and 68 (the paper's Fig. 7) and it replans, warm-started from its previous best.\n"
        );
        for a in Algorithm::ALL {
            let step = |k: u32| sc.results.iter().find(|r| r.algorithm == a && r.step == k);
            let (Some(r0), Some(r1)) = (step(0), step(1)) else {
                continue;
            };
            let panels = [
                path_figure(
                    initial,
                    format!("initial: {}", a.label()),
                    vec![Drawn {
                        algorithm: a,
                        breakdown: &r0.breakdown,
                    }],
                    opt_before,
                ),
                path_figure(
                    after,
                    format!("after the move: {}", a.label()),
                    vec![Drawn {
                        algorithm: a,
                        breakdown: &r1.breakdown,
                    }],
                    opt_after.as_ref().map(|o| &o.breakdown),
                ),
            ];
            let name = format!("dynamic-{a}.svg");
            self.files.push(ReportFile {
                name: name.clone(),
                contents: figure::panels_svg(&panels)?,
            });
            let _ = writeln!(
                self.md,
                "![{} before and after the move]({name})\n",
                a.label()
            );
        }
        Ok(())
    }

    /// Drives: the robot moves while the obstacle moves (at tick 10).
    fn drives(&mut self, moved: &Moved<'_>, config: &RunConfig) -> Result<(), ReportError> {
        let (initial, after) = (moved.before, moved.after);
        let _ = writeln!(
            self.md,
            "## A drive on the initial environment (seed 1)\n\nThe robot travels along its plan, half a cell a tick; at tick 10 the obstacle moves (the same change), the rest of the plan is blocked and the robot replans from where it is. The thick line is the path travelled, a ringed square each place where it took a new plan; the map is the world after the move.\n"
        );
        for a in Algorithm::ALL {
            let Ok(mut drive) = Drive::new(initial, Method::Solver(a), config.for_run(1, None))
            else {
                continue;
            };
            let mut replans = Vec::new();
            let mut before = drive.robot();
            while let Some(t) = drive.step() {
                if t.replanning
                    .as_ref()
                    .is_some_and(|r| r.adopted && r.tick > 0)
                {
                    replans.push(before);
                }
                before = t.robot;
            }
            if matches!(drive.end(), Some(End::TimeLimit | End::Cancelled)) {
                return Err(OutOfTime { done: 0, total: 3 }.into());
            }
            let r = drive.report();
            let ticks: Vec<String> = r
                .replannings
                .iter()
                .filter(|p| p.adopted && p.tick > 0)
                .map(|p| p.tick.to_string())
                .collect();
            let caption = format!(
                "{} {}: travelled {:.4} in {} ticks, {}; {} new plan{} (tick{} {}), {} blocked ticks",
                figure::solver_glyph(a),
                a.label(),
                r.length,
                r.ticks,
                r.arrived.map_or("did not arrive".to_string(), |t| format!(
                    "arrived at tick {t}"
                )),
                ticks.len(),
                if ticks.len() == 1 { "" } else { "s" },
                if ticks.len() == 1 { "" } else { "s" },
                if ticks.is_empty() {
                    "none".to_string()
                } else {
                    ticks.join(", ")
                },
                r.blocked_ticks
            );
            // The world after the move, with start and target where they were
            // (the drive's own world has its start at the robot).
            let mut fig = path_figure(
                after,
                format!("drive: {} (seed 1)", a.label()),
                Vec::new(),
                None,
            );
            fig.trails.push(figure::Trail {
                algorithm: a,
                points: drive.travelled().to_vec(),
                replans,
                caption,
            });
            let name = format!("drive-{a}.svg");
            self.files.push(ReportFile {
                name: name.clone(),
                contents: figure::path_svg(&fig)?,
            });
            let _ = writeln!(self.md, "![{} driving]({name})\n", a.label());
        }
        Ok(())
    }

    /// Table 1 with the paper's values.
    fn table1(&mut self, moved: &Moved<'_>, sc: &scenario::Scenario) {
        let (opt_before, opt_after) = (moved.opt_before, &moved.opt_after);
        let _ = writeln!(
            self.md,
            "## Table 1: initial and modified environment (seed 1)\n\n| Algorithm | Objective, initial | Objective, modified | Time, initial (s) | Time, modified (s) | Paper: objective, initial | Paper: objective, modified | Paper: time, initial (s) | Paper: time, modified (s) |\n|---|---|---|---|---|---|---|---|---|"
        );
        for (a, p) in PAPER_TABLE1 {
            let step = |k: u32| sc.results.iter().find(|r| r.algorithm == a && r.step == k);
            let (Some(r0), Some(r1)) = (step(0), step(1)) else {
                continue;
            };
            let _ = writeln!(
                self.md,
                "| {} | {:.4} | {:.4} | {:.6} | {:.6} | {:.4} | {:.4} | {:.4} | {:.4} |",
                a.label(),
                r0.objective,
                r1.objective,
                r0.time_ms / 1e3,
                r1.time_ms / 1e3,
                p[0],
                p[1],
                p[2],
                p[3]
            );
        }
        let opt_line = |o: Option<f64>| o.map_or("n/a".to_string(), |o| format!("{o:.4}"));
        let _ = writeln!(
            self.md,
            "\nExact optima: initial {}, modified {}. Ours are lower than the paper's because the maps are reconstructions and the solvers here reach the exact optimum of them; the times are a compiled program's on this machine against MATLAB on a Core 2 Duo.\n",
            opt_line(opt_before.map(|b| b.objective)),
            opt_line(opt_after.as_ref().map(|o| o.breakdown.objective))
        );
    }

    /// Table 2: the Z-type map over the seeds.
    fn table2(&mut self, z: &Study, seeds: u64) {
        let opt_line = |o: Option<f64>| o.map_or("n/a".to_string(), |o| format!("{o:.4}"));
        let zopt = z.optimum.as_ref().map(|o| o.breakdown.objective);
        let _ = writeln!(
            self.md,
            "## Table 2: Z-type environment (seeds 1..={seeds})\n\n| Algorithm | Objective, median | Success | Time, median (s) | Paper: objective | Paper: time (s) |\n|---|---|---|---|---|---|"
        );
        for (a, p) in PAPER_TABLE2 {
            let Some((_, runs)) = z.runs.iter().find(|(b, _)| *b == a) else {
                continue;
            };
            let mut obj: Vec<f64> = runs.iter().map(|r| r.breakdown.objective).collect();
            obj.sort_by(f64::total_cmp);
            let mut t: Vec<f64> = runs.iter().map(|r| r.elapsed.as_secs_f64()).collect();
            t.sort_by(f64::total_cmp);
            let hits = zopt.map_or(0, |o| {
                obj.iter()
                    .filter(|v| (*v - o).abs() <= SUCCESS_TOLERANCE)
                    .count()
            });
            let _ = writeln!(
                self.md,
                "| {} | {:.4} | {hits} of {} | {:.6} | {:.4} | {:.4} |",
                a.label(),
                quantile(&obj, 0.5),
                runs.len(),
                quantile(&t, 0.5),
                p[0],
                p[1]
            );
        }
        let _ = writeln!(
            self.md,
            "\nExact optimum of the reconstructed Z-type map: {}. The paper's PSO reports a value below it, so the paper's Z map or waypoint count differs from the reconstruction.\n",
            opt_line(zopt)
        );
    }

    /// Convergence and success against evaluations.
    fn charts(&mut self, studies: &[Study], seeds: u64) -> Result<(), ReportError> {
        let _ = writeln!(
            self.md,
            "## Convergence\n\nThe best objective so far against evaluations, median over the seeds with the 10th-90th percentile band; values above the chart (no feasible path yet, or far from the optimum) are drawn at its top edge.\n"
        );
        for s in studies {
            let name = format!("convergence-{}.svg", s.key);
            self.files.push(ReportFile {
                name: name.clone(),
                contents: convergence(s, seeds)?,
            });
            let _ = writeln!(self.md, "![Convergence on {}]({name})\n", s.map.name);
        }
        let _ = writeln!(
            self.md,
            "## Success against evaluations\n\nThe share of seeds whose best so far is the exact optimum.\n"
        );
        for s in studies {
            if let Some(svg) = success(s, seeds)? {
                let name = format!("success-{}.svg", s.key);
                self.files.push(ReportFile {
                    name: name.clone(),
                    contents: svg,
                });
                let _ = writeln!(self.md, "![Success on {}]({name})\n", s.map.name);
            }
        }
        Ok(())
    }
}
