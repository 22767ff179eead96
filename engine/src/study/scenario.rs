//! A dynamic environment (paper section IV, Table 1): plan on the map, apply
//! each event step and replan, warm-started from each solver's previous best.

use std::fmt::Write as _;

use serde::Serialize;

use crate::map::{Map, MapErrorKind};
use crate::objective::Breakdown;
use crate::planning::{self, OutOfTime};
use crate::solver::{Algorithm, NoObserver, RunConfig};

/// One solver's plan at one step.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StepResult {
    pub algorithm: Algorithm,
    /// 0 for the initial environment, then each event step.
    pub step: u32,
    pub objective: f64,
    pub time_ms: f64,
    pub iterations: usize,
    pub evaluations: usize,
    pub warm: bool,
    pub breakdown: Breakdown,
}

/// Every solver through every step of a map's events.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scenario {
    pub map: String,
    pub seed: u64,
    pub cold: bool,
    /// Steps 0..=last_step.
    pub steps: Vec<u32>,
    /// Obstacle cell numbers after each step.
    pub obstacles: Vec<Vec<usize>>,
    pub results: Vec<StepResult>,
}

/// Why a scenario did not finish.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    #[error("cannot apply the map's events: {0}")]
    Event(#[from] MapErrorKind),
    #[error(transparent)]
    OutOfTime(#[from] OutOfTime),
}

/// Plan with each algorithm on `map`, then for each event step 1..=last
/// apply it and replan, warm-started from that solver's previous best
/// unless `cold`. Fails if an event cannot be applied.
pub fn run(
    map: &Map,
    algorithms: &[Algorithm],
    seed: u64,
    cold: bool,
) -> Result<Scenario, MapErrorKind> {
    run_with(map, algorithms, cold, &RunConfig::seeded(seed)).map_err(|e| match e {
        ScenarioError::Event(k) => k,
        ScenarioError::OutOfTime(_) => {
            unreachable!("without a deadline no run stops at a time limit")
        }
    })
}

/// [`run`] held by `config` (with its seed): fails once its deadline
/// passes.
pub fn run_with(
    map: &Map,
    algorithms: &[Algorithm],
    cold: bool,
    config: &RunConfig,
) -> Result<Scenario, ScenarioError> {
    let seed = config.seed;
    let mut current = map.clone();
    let last = map.last_step();
    let total = algorithms.len() * (last as usize + 1);
    let mut steps = Vec::new();
    let mut obstacles = Vec::new();
    let mut results = Vec::new();
    let mut previous: Vec<Option<Vec<f64>>> = vec![None; algorithms.len()];
    for step in 0..=last {
        if step > 0 {
            current.apply_step(step)?;
        }
        steps.push(step);
        obstacles.push(current.obstacle_numbers());
        for (k, &algorithm) in algorithms.iter().enumerate() {
            let warm = if cold { None } else { previous[k].take() };
            let run_config = config.for_run(seed, warm);
            let run = planning::plan(&current, algorithm, &run_config, &mut NoObserver);
            if run.out_of_time() {
                return Err(OutOfTime {
                    done: results.len(),
                    total,
                }
                .into());
            }
            results.push(StepResult {
                algorithm,
                step,
                objective: run.breakdown.objective,
                time_ms: run.elapsed.as_secs_f64() * 1e3,
                iterations: run.iterations,
                evaluations: run.evaluations,
                warm: run_config.warm_start.is_some(),
                breakdown: run.breakdown,
            });
            previous[k] = Some(run.best);
            config.ticked();
        }
    }
    Ok(Scenario {
        map: map.name.clone(),
        seed,
        cold,
        steps,
        obstacles,
        results,
    })
}

impl Scenario {
    /// The result of `algorithm` at `step`.
    pub fn result(&self, algorithm: Algorithm, step: u32) -> Option<&StepResult> {
        self.results
            .iter()
            .find(|r| r.algorithm == algorithm && r.step == step)
    }

    /// The paper's Table 1 layout: per algorithm, the objective at each step
    /// (initial, modified, ...) and then the time at each step.
    pub fn markdown(&self) -> String {
        let name = |s: u32| match (s, self.steps.len()) {
            (0, _) => "initial environment".to_string(),
            (1, 2) => "modified environment".to_string(),
            (s, _) => format!("step {s}"),
        };
        let mut s = String::from("| Algorithms |");
        for &st in &self.steps {
            let _ = write!(s, " Objective function at {} |", name(st));
        }
        for &st in &self.steps {
            let _ = write!(s, " Time for {} (sec) |", name(st));
        }
        s.push('\n');
        s.push_str(&"|---".repeat(1 + 2 * self.steps.len()));
        s.push_str("|\n");
        let mut algorithms: Vec<Algorithm> = Vec::new();
        for r in &self.results {
            if !algorithms.contains(&r.algorithm) {
                algorithms.push(r.algorithm);
            }
        }
        for a in algorithms {
            let _ = write!(s, "| {} |", a.label());
            for &st in &self.steps {
                match self.result(a, st) {
                    Some(r) => {
                        let _ = write!(s, " {:.4} |", r.objective);
                    }
                    None => s.push_str(" |"),
                }
            }
            for &st in &self.steps {
                match self.result(a, st) {
                    Some(r) => {
                        let _ = write!(s, " {:.6} |", r.time_ms / 1e3);
                    }
                    None => s.push_str(" |"),
                }
            }
            s.push('\n');
        }
        let _ = writeln!(
            s,
            "\nMap: {}; seed {}; {}.",
            crate::text::escape_display(&self.map),
            self.seed,
            if self.cold {
                "every step planned from scratch"
            } else {
                "each replanning warm-started from the solver's previous best"
            }
        );
        s
    }
}
