//! What a solver lane records of a run while it plans: the frames of the
//! animation and the best-so-far curve of the convergence chart.

use std::time::{Duration, Instant};

use evopath_engine::solver::{Candidates, Iteration};

/// One iteration of a recorded run, for the animation.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimationFrame {
    pub iteration: usize,
    pub evaluations: usize,
    /// The run's time up to this iteration (the results table pairs it
    /// with the frame's evaluations).
    pub elapsed: Duration,
    /// The best decision vector so far.
    pub best: Vec<f64>,
    /// The coordinates of the candidates the solver looked at (poll points
    /// with their centre, the population, or the swarm's positions), one
    /// candidate after another: x, y pairs, as in a decision vector. Flat,
    /// so that recording a frame is one allocation, not one a candidate.
    pub candidates: Vec<f64>,
}

/// The best so far after an iteration: the convergence chart's data,
/// with feasibility, so that the chart keeps the infeasible phase (ranked
/// by violation first, its objective may rise) off the objective scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Best {
    pub evaluations: usize,
    pub objective: f64,
    pub feasible: bool,
}

/// Frames kept per run: every iteration of the runs on the paper's maps
/// (a few hundred), so that `.` in the animation shows each of them;
/// longer runs keep every second frame, then every fourth, and so on.
/// Every rerun records, so this also bounds what recording costs a live
/// replan (the animation plays at most 200 frames of a run, whatever it
/// recorded).
const MAX_FRAMES: usize = 1000;

/// The observer of a solver lane's run.
pub(super) struct Recorder {
    pub(super) frames: Vec<AnimationFrame>,
    pub(super) curve: Vec<Best>,
    stride: usize,
    seen: usize,
    began: Instant,
}

impl Recorder {
    pub(super) fn new() -> Self {
        Recorder {
            frames: Vec::new(),
            curve: Vec::new(),
            stride: 1,
            seen: 0,
            began: Instant::now(),
        }
    }

    pub(super) fn observe(&mut self, it: &Iteration<'_>) {
        let best = Best {
            evaluations: it.evaluations,
            objective: it.best_cost.objective,
            feasible: it.best_cost.feasible(),
        };
        let changed = self
            .curve
            .last()
            .is_none_or(|b| (b.objective, b.feasible) != (best.objective, best.feasible));
        if changed {
            self.curve.push(best);
        }
        self.seen += 1;
        if !(self.seen - 1).is_multiple_of(self.stride) {
            return;
        }
        let candidates = match it.candidates {
            Candidates::Poll { center, points, .. } => {
                let mut all = Vec::with_capacity(center.len() * (points.len() + 1));
                all.extend_from_slice(center);
                points.iter().for_each(|p| all.extend_from_slice(p));
                all
            }
            Candidates::Population(p) | Candidates::Swarm { positions: p, .. } => p.concat(),
        };
        self.frames.push(AnimationFrame {
            iteration: it.iteration,
            evaluations: it.evaluations,
            elapsed: self.began.elapsed(),
            best: it.best.to_vec(),
            candidates,
        });
        if self.frames.len() >= MAX_FRAMES {
            let mut i = 0;
            self.frames.retain(|_| {
                i += 1;
                i % 2 == 1
            });
            self.stride *= 2;
        }
    }
}
