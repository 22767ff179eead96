//! Pattern search (paper section III.A): generalized pattern search on the
//! positive basis 2N, as MATLAB's `patternsearch` runs it, with our
//! extensions on by default (diagonal poll directions, random poll order,
//! restarts, polish); `PsSettings::plain()` is MATLAB's method.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::extensions::{Extensions, HasExtensions};

use super::bounds::{clamp_into, snap_to_cells};
use super::counted::{Counted, REFUSED};
use super::executor::Solver;
use super::{Candidates, Problem, Stop};
use super::{Cost, Ranking};
use crate::number::{SettingError, check_count, check_range};

/// Where the restarts of pattern search begin.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RestartFrom {
    /// Uniformly random points in the bounds.
    Random,
    /// The best point so far with some coordinates redrawn.
    Best,
    /// Random and best in turn.
    Alternate,
    /// Path relinking: a point between the best and the end of one of the
    /// last 16 local searches, x_i = e_i + u_i (best_i - e_i) with u_i
    /// uniform in [0, 1]; every third restart is a random point instead.
    #[default]
    Relink,
}

/// The order of the poll directions in each iteration (MATLAB
/// `PollOrderAlgorithm`); only matters for an opportunistic poll.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PollOrder {
    /// +e1..+eN, -e1..-eN, then the diagonals.
    #[default]
    Consecutive,
    /// The last successful direction first, then the others consecutively.
    Success,
    /// A new random order every poll.
    Random,
}

/// Settings (the `[planner.ps]` table).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PsSettings {
    /// Extra local searches from random initial points after the first one
    /// (PS is local; the best of all searches is returned).
    pub restarts: usize,
    /// Evaluate every poll point and move to the best (MATLAB
    /// `UseCompletePoll`); by default the poll is opportunistic and moves to
    /// the first improving point.
    pub complete_poll: bool,
    /// Also poll the four diagonal moves of each consecutive coordinate pair
    /// (x, y of one waypoint): x ± mesh·(e_2j ± e_2j+1), after the 2N
    /// coordinate moves. Still a positive spanning set, so still GPS; an
    /// extension (MATLAB polls 2N only).
    pub diagonals: bool,
    /// Reach of the poll in mesh units: ±k·e_i for k up to this, and with
    /// `diagonals` every move (dx, dy) of a waypoint with max(|dx|, |dy|) up
    /// to this. 1 is the classic pattern; larger is an extension (still a
    /// positive spanning set, so still GPS).
    pub poll_radius: usize,
    /// Order of the poll directions.
    pub poll_order: PollOrder,
    /// Mesh size of the first poll (step 2: "a scalar = 1").
    pub initial_mesh: f64,
    /// Mesh factor after a successful poll (step 6).
    pub expansion: f64,
    /// Mesh factor after an unsuccessful poll (step 7).
    pub contraction: f64,
    /// Step 8: stop when the mesh is below this.
    pub mesh_tolerance: f64,
    /// Step 8: stop when a successful poll moved less than this.
    pub step_tolerance: f64,
    /// Step 8: stop when a successful poll changed the objective by less.
    pub function_tolerance: f64,
    /// Where restarts begin: uniformly random points, the best point so
    /// far with `restart_perturb` of its coordinates redrawn at random (iterated
    /// local search), or between the best and an earlier end (relinking).
    /// An extension.
    pub restart_from: RestartFrom,
    /// Iterations of one local search, per variable (MATLAB: 100).
    pub iterations_per_variable: usize,
    /// Evaluations of one local search, per variable (MATLAB: 2000).
    pub evaluations_per_variable: usize,
    /// The extensions all three solvers share ([`Extensions`]).
    #[serde(flatten)]
    pub ext: Extensions,
}

impl Default for PsSettings {
    fn default() -> Self {
        PsSettings {
            restarts: 45,
            complete_poll: false,
            diagonals: true,
            poll_radius: 1,
            poll_order: PollOrder::Random,
            initial_mesh: 1.0,
            expansion: 2.0,
            contraction: 0.5,
            mesh_tolerance: 1e-6,
            step_tolerance: 1e-6,
            function_tolerance: 1e-6,
            restart_from: RestartFrom::Relink,
            iterations_per_variable: 100,
            evaluations_per_variable: 2000,
            ext: Extensions {
                polish: true,
                local_radius: 2,
                window: 3,
                links_start: true,
                cells_first: true,
                restart_perturb: 2,
            },
        }
    }
}

impl HasExtensions for PsSettings {
    fn extensions(&self) -> &Extensions {
        &self.ext
    }
    fn extensions_mut(&mut self) -> &mut Extensions {
        &mut self.ext
    }
}

impl PsSettings {
    /// The paper's method as MATLAB runs it: one local search, the 2N poll
    /// in MATLAB's consecutive order, no polish, no cell phase.
    pub fn plain() -> Self {
        PsSettings {
            restarts: 0,
            diagonals: false,
            poll_order: PollOrder::Consecutive,
            ext: PsSettings::default().ext.plain(),
            ..PsSettings::default()
        }
    }

    /// Checks every value; the error names the bad one.
    pub fn validate(&self) -> Result<(), SettingError> {
        check_count("restarts", self.restarts, 0, 100_000)?;
        check_count("poll_radius", self.poll_radius, 1, 10)?;
        self.ext.validate()?;
        check_range("initial_mesh", self.initial_mesh, 1e-12, 1e12)?;
        check_range("expansion", self.expansion, 1.0, 1e3)?;
        if !(self.contraction > 0.0 && self.contraction < 1.0) {
            return Err(SettingError::Within {
                name: "contraction",
                within: "strictly between 0 and 1",
                got: self.contraction,
            });
        }
        check_range("mesh_tolerance", self.mesh_tolerance, 0.0, 1e12)?;
        check_range("step_tolerance", self.step_tolerance, 0.0, 1e12)?;
        check_range("function_tolerance", self.function_tolerance, 0.0, 1e12)?;
        check_count(
            "iterations_per_variable",
            self.iterations_per_variable,
            1,
            1_000_000,
        )?;
        check_count(
            "evaluations_per_variable",
            self.evaluations_per_variable,
            1,
            1_000_000,
        )?;
        Ok(())
    }
}

/// Generalized pattern search (section III.A, steps 1-8) with seeded
/// restarts.
///
/// Each iteration is one poll (step 3) of the 2N points x ± k·mesh·e_i (k up
/// to `poll_radius`) and, with `diagonals` (the default), the four diagonal
/// moves of each waypoint; in a new random order each poll by default, or
/// MATLAB's consecutive +e1..+eN, -e1..-eN (`plain()`). Points outside the
/// bounds are skipped, as MATLAB does. A successful poll moves there and doubles the mesh (step 6),
/// an unsuccessful one halves it (step 7). When the cost is constant on unit
/// cells (cell mode), the search starts at cell centres and a mesh below one
/// cell ends it: every neighbouring cell has been polled and a finer mesh
/// cannot change the cost.
pub struct PatternSearch {
    settings: PsSettings,
    ranking: Ranking,
    initial: Vec<f64>,
    cells: bool,
    x: Vec<f64>,
    fx: Cost,
    mesh: f64,
    poll: Vec<Vec<f64>>,
    directions: Vec<Direction>,
    polled: usize,
    /// Direction of each poll slot, and the order of the next poll.
    slot_direction: Vec<usize>,
    order: Vec<usize>,
    last_success: Option<usize>,
    restarts_done: usize,
    local_iterations: usize,
    local_start_evaluations: usize,
    /// The last local search ended; the next step starts a new one.
    pending_restart: bool,
    /// Where earlier local searches ended.
    ends: Vec<Vec<f64>>,
    descent: super::local::Descent,
}

impl PatternSearch {
    /// A search starting at `initial` (step 1: the straight line or a warm
    /// start), then at random points for the restarts.
    pub fn new(settings: &PsSettings, initial: Vec<f64>) -> Self {
        PatternSearch {
            settings: settings.clone(),
            ranking: Ranking::default(),
            x: initial.clone(),
            initial,
            cells: false,
            fx: REFUSED,
            mesh: settings.initial_mesh,
            poll: Vec::new(),
            directions: Vec::new(),
            polled: 0,
            slot_direction: Vec::new(),
            order: Vec::new(),
            last_success: None,
            restarts_done: 0,
            local_iterations: 0,
            local_start_evaluations: 0,
            pending_restart: false,
            ends: Vec::new(),
            descent: super::local::Descent::with_window(settings.ext.window),
        }
    }

    fn begin_local(&mut self, problem: &mut Counted<'_>) {
        self.last_success = None;
        clamp_into(&mut self.x, problem.lower(), problem.upper());
        if self.cells {
            snap_to_cells(&mut self.x, problem.lower(), problem.upper());
        }
        self.fx = problem.cost(&self.x);
        self.mesh = self.settings.initial_mesh;
        self.polled = 0;
        self.local_iterations = 0;
        self.local_start_evaluations = problem.evaluations();
    }

    /// One poll; returns whether it was successful.
    fn poll(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng) -> Option<(usize, Cost)> {
        self.polled = 0;
        let mut chosen: Option<(usize, Cost)> = None;
        let directions = self.directions.len();
        if self.order.len() != directions {
            self.order = (0..directions).collect();
            self.slot_direction = vec![0; directions];
        }
        match self.settings.poll_order {
            PollOrder::Consecutive => {}
            PollOrder::Success => {
                for (i, o) in self.order.iter_mut().enumerate() {
                    *o = i;
                }
                if let Some(d) = self.last_success.filter(|&d| d < directions) {
                    self.order[..=d].rotate_right(1);
                }
            }
            PollOrder::Random => {
                for i in (1..directions).rev() {
                    let j = rng.random_range(0..=i);
                    self.order.swap(i, j);
                }
            }
        }
        for step in 0..directions {
            let k = self.order[step];
            // Coordinate i moves by si·mesh, and coordinate j by sj·mesh if
            // this is a diagonal move.
            let ((i, si), second) = self.directions[k];
            let inside = |i: usize, s: f64| {
                let v = self.x[i] + s * self.mesh;
                (v >= problem.lower()[i] && v <= problem.upper()[i]).then_some(v)
            };
            let Some(v) = inside(i, si) else { continue };
            let w = match second {
                Some((j, sj)) => match inside(j, sj) {
                    Some(w) => Some((j, w)),
                    None => continue,
                },
                None => None,
            };
            let slot = self.polled;
            self.poll[slot].copy_from_slice(&self.x);
            self.poll[slot][i] = v;
            if let Some((j, w)) = w {
                self.poll[slot][j] = w;
            }
            self.slot_direction[slot] = k;
            self.polled += 1;
            let c = problem.cost(&self.poll[slot]);
            let reference = chosen.map_or(self.fx, |(_, c)| c);
            if c.better(&reference, self.ranking) {
                chosen = Some((slot, c));
                if !self.settings.complete_poll {
                    break;
                }
            }
        }
        chosen
    }

    /// Why the current local search is over, if it is.
    fn local_stop(
        &mut self,
        problem: &Counted<'_>,
        success: Option<(f64, Cost, Cost)>,
    ) -> Option<Stop> {
        let s = &self.settings;
        let n = self.x.len();
        if let Some((step, before, after)) = success {
            if step < s.step_tolerance {
                return Some(Stop::StepTolerance);
            }
            if before.violation == after.violation
                && (before.objective - after.objective).abs() < s.function_tolerance
            {
                return Some(Stop::FunctionTolerance);
            }
        } else {
            let floor = if self.cells { 1.0 } else { s.mesh_tolerance };
            if self.mesh < floor {
                return Some(Stop::MeshTolerance);
            }
        }
        if self.local_iterations >= s.iterations_per_variable.saturating_mul(n) {
            return Some(Stop::MaxIterations);
        }
        let used = problem.evaluations() - self.local_start_evaluations;
        if used >= s.evaluations_per_variable.saturating_mul(n) {
            return Some(Stop::MaxEvaluations);
        }
        None
    }
}

/// Ends of local searches kept for relinking restarts.
const RELINK_POOL: usize = 16;

/// One poll direction: coordinate i moves by si·mesh, and coordinate j by
/// sj·mesh if there is a second one.
type Direction = ((usize, f64), Option<(usize, f64)>);

/// The poll directions over n variables: +e1..+eN, -e1..-eN (MATLAB's
/// order), then ±k·e_i for k = 2..=radius, then, with `diagonals`, every
/// other move (dx, dy) with max(|dx|, |dy|) <= radius of each coordinate
/// pair (2j, 2j+1), that is of each waypoint.
fn poll_directions(n: usize, diagonals: bool, radius: usize) -> Vec<Direction> {
    let mut out: Vec<Direction> = Vec::new();
    for sign in [1.0, -1.0] {
        for i in 0..n {
            out.push(((i, sign), None));
        }
    }
    let r = radius.max(1) as i64;
    for k in 2..=r {
        for sign in [1.0, -1.0] {
            for i in 0..n {
                out.push(((i, sign * k as f64), None));
            }
        }
    }
    if diagonals {
        // +k before -k, as x ± mesh·(e_2j ± e_2j+1) at radius 1.
        let steps: Vec<i64> = (1..=r).flat_map(|k| [k, -k]).collect();
        for pair in 0..n / 2 {
            for &dx in &steps {
                for &dy in &steps {
                    out.push(((2 * pair, dx as f64), Some((2 * pair + 1, dy as f64))));
                }
            }
        }
    }
    out
}

impl PatternSearch {
    /// Where the next local search starts (`restart_from`): a random
    /// point, the best with `restart_perturb` coordinates redrawn, or a
    /// point between the best and an earlier end (relinking).
    fn restart_point(&mut self, problem: &Counted<'_>, rng: &mut ChaCha8Rng) {
        let n = self.x.len();
        let from = match self.settings.restart_from {
            RestartFrom::Random => RestartFrom::Random,
            RestartFrom::Best => RestartFrom::Best,
            RestartFrom::Alternate if self.restarts_done.is_multiple_of(2) => RestartFrom::Best,
            RestartFrom::Alternate => RestartFrom::Random,
            // Every third restart is random, so that new ends keep
            // coming into the pool.
            RestartFrom::Relink if self.ends.len() > 1 && !self.restarts_done.is_multiple_of(3) => {
                RestartFrom::Relink
            }
            RestartFrom::Relink => RestartFrom::Random,
        };
        match from {
            RestartFrom::Relink => {
                let e = &self.ends[rng.random_range(0..self.ends.len())];
                let best = problem.best().0;
                for (i, x) in self.x.iter_mut().enumerate() {
                    *x = e[i] + rng.random::<f64>() * (best[i] - e[i]);
                }
            }
            RestartFrom::Best => {
                self.x.copy_from_slice(problem.best().0);
                for _ in 0..self.settings.ext.restart_perturb.min(n) {
                    let i = rng.random_range(0..n);
                    let (lo, hi) = (problem.lower()[i], problem.upper()[i]);
                    self.x[i] = lo + (hi - lo) * rng.random::<f64>();
                }
            }
            _ => {
                for (i, x) in self.x.iter_mut().enumerate() {
                    let (lo, hi) = (problem.lower()[i], problem.upper()[i]);
                    *x = lo + (hi - lo) * rng.random::<f64>();
                }
            }
        }
    }
}

impl Solver for PatternSearch {
    fn start(&mut self, problem: &mut Counted<'_>, _rng: &mut ChaCha8Rng) {
        self.ranking = problem.ranking();
        self.cells = problem.cell_constant();
        // An initial point of the wrong length is cut or padded with the
        // middle of the box, so that every buffer matches the problem.
        let n = problem.dim();
        let (lo, hi) = (problem.lower(), problem.upper());
        self.x = (0..n)
            .map(|i| {
                self.initial
                    .get(i)
                    .copied()
                    .unwrap_or(0.5 * (lo[i] + hi[i]))
            })
            .collect();
        self.directions = poll_directions(n, self.settings.diagonals, self.settings.poll_radius);
        self.poll = vec![vec![0.0; n]; self.directions.len()];
        self.begin_local(problem);
    }

    fn step(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng) -> Option<Stop> {
        if self.pending_restart {
            self.pending_restart = false;
            self.restarts_done += 1;
            self.restart_point(problem, rng);
            self.begin_local(problem);
        }
        self.local_iterations += 1;
        let before = self.fx;
        let success = self.poll(problem, rng).map(|(slot, c)| {
            self.last_success = Some(self.slot_direction[slot]);
            self.x.copy_from_slice(&self.poll[slot]);
            self.fx = c;
            let step = self.mesh;
            self.mesh *= self.settings.expansion;
            (step, before, c)
        });
        if success.is_none() {
            self.mesh *= self.settings.contraction;
        }
        let stop = self.local_stop(problem, success)?;
        if self.settings.ext.polish {
            // The search step of GPS on the cell mesh: each waypoint within
            // `local_radius` cells, then anywhere.
            let mut c = self.fx;
            let radius = self.settings.ext.local_radius;
            self.descent
                .run(problem, (&mut self.x, &mut c), radius, true, rng);
            self.fx = c;
        }
        if self.settings.restart_from == RestartFrom::Relink {
            if self.ends.len() < RELINK_POOL {
                self.ends.push(self.x.clone());
            } else {
                let k = self.restarts_done % RELINK_POOL;
                self.ends[k].copy_from_slice(&self.x);
            }
        }
        if self.restarts_done < self.settings.restarts {
            self.pending_restart = true;
            None
        } else {
            Some(stop)
        }
    }

    fn candidates(&self) -> Candidates<'_> {
        Candidates::Poll {
            center: &self.x,
            points: &self.poll[..self.polled],
            mesh: self.mesh,
        }
    }

    /// MATLAB's 100 x nvars iterations and 2000 x nvars evaluations, for
    /// each local search.
    fn default_limits(&self, dim: usize) -> (usize, usize) {
        let searches = self.settings.restarts.saturating_add(1);
        let s = &self.settings;
        (
            s.iterations_per_variable
                .saturating_mul(dim)
                .saturating_mul(searches),
            s.evaluations_per_variable
                .saturating_mul(dim)
                .saturating_mul(searches),
        )
    }
}
