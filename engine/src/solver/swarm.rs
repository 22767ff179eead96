//! Particle swarm optimization (paper section III.C, eq. 6-7).

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::extensions::{Extensions, GlobalExtensions, HasExtensions};

use super::bounds::clamp_into;
use super::counted::{Counted, REFUSED};
use super::executor::Solver;
use super::local::{Descent, descent_allowance};
use super::{Candidates, Problem, Stop};
use super::{Cost, Ranking};
use crate::number::{SettingError, check_at_most, check_count, check_range};

/// Settings (the `[planner.pso]` table).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PsoSettings {
    /// Particles in the swarm.
    pub swarm: usize,
    /// Maximum iterations.
    pub iterations: usize,
    /// Stop after this many iterations without a better global best.
    pub stall: usize,
    /// When the swarm stalls, scatter it again this many times (keeping the
    /// global best) before stopping, and always while the best is still
    /// infeasible: an extension against premature convergence, not in the
    /// paper.
    pub restarts: usize,
    /// Inertia weight w (the paper's w1).
    pub inertia: f64,
    /// Cognitive weight c1 (towards the particle's own best).
    pub c1: f64,
    /// Social weight c2 (towards the swarm's best).
    pub c2: f64,
    /// Largest speed per coordinate, as a fraction of its range.
    pub velocity_clamp: f64,
    /// The extensions all three solvers share ([`Extensions`]).
    #[serde(flatten)]
    pub ext: Extensions,
    /// The extensions of the GA and PSO ([`GlobalExtensions`]).
    #[serde(flatten)]
    pub global: GlobalExtensions,
}

impl Default for PsoSettings {
    fn default() -> Self {
        PsoSettings {
            swarm: 30,
            iterations: 200,
            stall: 10,
            restarts: 10,
            inertia: 0.7298,
            c1: 1.49618,
            c2: 1.49618,
            velocity_clamp: 0.2,
            ext: Extensions {
                polish: true,
                local_radius: 2,
                window: 3,
                links_start: true,
                cells_first: true,
                restart_perturb: 0,
            },
            global: GlobalExtensions {
                local_search: 6,
                hybrid: false,
            },
        }
    }
}

impl HasExtensions for PsoSettings {
    fn extensions(&self) -> &Extensions {
        &self.ext
    }
    fn extensions_mut(&mut self) -> &mut Extensions {
        &mut self.ext
    }
    fn global(&self) -> Option<&GlobalExtensions> {
        Some(&self.global)
    }
    fn global_mut(&mut self) -> Option<&mut GlobalExtensions> {
        Some(&mut self.global)
    }
}

impl PsoSettings {
    /// The paper's PSO without our extensions: no re-scattering (but while
    /// the best is infeasible, the swarm is still scattered again rather
    /// than stopped), local search or polish; stop after 20 iterations
    /// without a better best (MATLAB's `MaxStallIterations`).
    pub fn plain() -> Self {
        PsoSettings {
            stall: 20,
            restarts: 0,
            ext: PsoSettings::default().ext.plain(),
            global: PsoSettings::default().global.plain(),
            ..PsoSettings::default()
        }
    }

    /// Checks every value; the error names the bad one.
    pub fn validate(&self) -> Result<(), SettingError> {
        check_count("swarm", self.swarm, 1, 100_000)?;
        check_count("iterations", self.iterations, 1, 10_000_000)?;
        check_count("stall", self.stall, 1, 10_000_000)?;
        check_range("inertia", self.inertia, 0.0, 2.0)?;
        check_range("c1", self.c1, 0.0, 10.0)?;
        check_range("c2", self.c2, 0.0, 10.0)?;
        check_count("restarts", self.restarts, 0, 1_000_000)?;
        check_at_most(
            "local_search",
            self.global.local_search,
            "swarm",
            self.swarm,
        )?;
        self.ext.validate()?;
        if !(self.velocity_clamp > 0.0 && self.velocity_clamp <= 1.0) {
            return Err(SettingError::Within {
                name: "velocity_clamp",
                within: "in (0, 1]",
                got: self.velocity_clamp,
            });
        }
        Ok(())
    }
}

/// Global-best particle swarm (section III.C).
///
/// Each iteration moves every particle by eq. 6-7 in their standard form
/// (Kennedy and Eberhart 1995; Clerc and Kennedy 2002):
///
/// v = w v + c1 r1 (pbest - x) + c2 r2 (gbest - x),   x = x + v,
///
/// with r1, r2 drawn uniformly from [0, 1] for every particle and every
/// coordinate. The paper's printed eq. 6 omits r1 and r2; without them the
/// swarm is a deterministic linear system that collapses onto gbest, so we
/// follow the standard form. Speeds are clamped to `velocity_clamp` of each
/// coordinate's range; a particle leaving the box is put back on its edge and
/// that speed component is zeroed. Personal and global bests are updated
/// after the whole swarm has moved (synchronous update).
pub struct Swarm {
    settings: PsoSettings,
    ranking: Ranking,
    warm: Option<Vec<f64>>,
    x: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    pbest: Vec<Vec<f64>>,
    pcost: Vec<Cost>,
    stall: usize,
    restarts_done: usize,
    /// This iteration's cost of each particle, and the descent's buffers.
    xcost: Vec<Cost>,
    descent: Descent,
    ranked: Vec<usize>,
}

impl Swarm {
    /// A swarm over `dim` variables; a warm start becomes particle 0.
    pub fn new(settings: &PsoSettings, dim: usize, warm: Option<Vec<f64>>) -> Self {
        let n = settings.swarm;
        Swarm {
            settings: settings.clone(),
            ranking: Ranking::default(),
            warm,
            x: vec![vec![0.0; dim]; n],
            v: vec![vec![0.0; dim]; n],
            pbest: vec![vec![0.0; dim]; n],
            pcost: vec![REFUSED; n],
            stall: 0,
            restarts_done: 0,
            xcost: vec![REFUSED; n],
            descent: Descent::with_window(settings.ext.window),
            ranked: Vec::new(),
        }
    }

    /// Random positions and velocities for every particle; their personal
    /// bests start there.
    fn scatter(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng, warm: Option<Vec<f64>>) {
        let (lo, hi) = (problem.lower().to_vec(), problem.upper().to_vec());
        let clamp = self.settings.velocity_clamp;
        for i in 0..self.x.len() {
            for d in 0..lo.len() {
                let span = hi[d] - lo[d];
                self.x[i][d] = lo[d] + span * rng.random::<f64>();
                self.v[i][d] = clamp * span * (2.0 * rng.random::<f64>() - 1.0);
            }
        }
        if let Some(mut w) = warm {
            clamp_into(&mut w, &lo, &hi);
            self.x[0].copy_from_slice(&w);
        }
        let perturb = self.settings.ext.restart_perturb.min(lo.len());
        if self.restarts_done > 0 && perturb > 0 {
            for i in (1..self.x.len()).step_by(2) {
                self.x[i].copy_from_slice(problem.best().0);
                self.v[i].fill(0.0);
                for _ in 0..perturb {
                    let d = rng.random_range(0..lo.len());
                    self.x[i][d] = lo[d] + (hi[d] - lo[d]) * rng.random::<f64>();
                }
            }
        }
        for i in 0..self.x.len() {
            let c = problem.cost(&self.x[i]);
            self.pbest[i].copy_from_slice(&self.x[i]);
            self.pcost[i] = c;
        }
    }
}

impl Swarm {
    /// The memetic step: local descents from the positions of the
    /// `local_search` best particles among those that are at their personal
    /// best this iteration (they improved it, or came back to its cells); a
    /// particle moves to where its descent ends and remembers it. Then, if
    /// that found a new global best, a descent from it that may also put one
    /// waypoint at any cell (`polish`). True if it found a new global best.
    fn improve_particles(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng) -> bool {
        if self.settings.global.local_search == 0 || !problem.has_moves() {
            return false;
        }
        let ranking = self.ranking;
        let before = problem.best().1;
        let (costs, pcost) = (&self.xcost, &self.pcost);
        self.ranked.clear();
        self.ranked
            .extend((0..self.x.len()).filter(|&i| costs[i] == pcost[i]));
        self.ranked
            .sort_unstable_by(|&a, &b| costs[a].compare(&costs[b], ranking).then(a.cmp(&b)));
        let count = self.settings.global.local_search.min(self.ranked.len());
        for k in 0..count {
            let i = self.ranked[k];
            let moved = self.descent.run(
                problem,
                (&mut self.x[i], &mut self.xcost[i]),
                self.settings.ext.local_radius,
                false,
                rng,
            );
            if moved && self.xcost[i].better(&self.pcost[i], ranking) {
                self.pcost[i] = self.xcost[i];
                self.pbest[i].copy_from_slice(&self.x[i]);
            }
        }
        if self.settings.ext.polish && problem.best().1.better(&before, ranking) {
            self.descent
                .polish(problem, self.settings.ext.local_radius, rng);
        }
        problem.best().1.better(&before, ranking)
    }
}

impl Solver for Swarm {
    fn start(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng) {
        self.ranking = problem.ranking();
        let warm = self.warm.take();
        let warmed = warm.is_some();
        self.scatter(problem, rng, warm);
        // A warm start (a previous plan, a fewest-links path) is often the
        // best particle for many iterations, and the swarm's moves do not
        // refine it: polish it once at the start.
        if warmed && self.settings.ext.polish && problem.has_moves() {
            self.descent
                .polish(problem, self.settings.ext.local_radius, rng);
        }
    }

    fn step(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng) -> Option<Stop> {
        let s = &self.settings;
        let (lo, hi) = (problem.lower(), problem.upper());
        let g = problem.best().0;
        for i in 0..self.x.len() {
            let (x, v, p) = (&mut self.x[i], &mut self.v[i], &self.pbest[i]);
            for d in 0..x.len() {
                let vmax = s.velocity_clamp * (hi[d] - lo[d]);
                let (r1, r2): (f64, f64) = (rng.random(), rng.random());
                // Eq. 6 with the standard r1, r2; eq. 7.
                let vd = s.inertia * v[d] + s.c1 * r1 * (p[d] - x[d]) + s.c2 * r2 * (g[d] - x[d]);
                v[d] = if vd.is_nan() {
                    0.0
                } else {
                    vd.clamp(-vmax, vmax)
                };
                x[d] += v[d];
                if x[d] < lo[d] || x[d] > hi[d] {
                    x[d] = x[d].clamp(lo[d], hi[d]);
                    v[d] = 0.0;
                }
            }
        }
        let before = problem.best().1;
        for i in 0..self.x.len() {
            let c = problem.cost(&self.x[i]);
            self.xcost[i] = c;
            if c.better(&self.pcost[i], self.ranking) {
                self.pcost[i] = c;
                self.pbest[i].copy_from_slice(&self.x[i]);
            }
        }
        self.improve_particles(problem, rng);
        let improved = problem.best().1.better(&before, self.ranking);
        self.stall = if improved { 0 } else { self.stall + 1 };
        if self.stall < self.settings.stall {
            return None;
        }
        // An infeasible best is never a result worth stopping on while the
        // iteration budget lasts.
        if self.restarts_done < self.settings.restarts || !problem.best().1.feasible() {
            self.restarts_done += 1;
            self.stall = 0;
            self.scatter(problem, rng, None);
            return None;
        }
        Some(Stop::Stall)
    }

    fn candidates(&self) -> Candidates<'_> {
        Candidates::Swarm {
            positions: &self.x,
            velocities: &self.v,
        }
    }

    /// Every particle of every iteration, plus for each local descent
    /// `DESCENT_ALLOWANCE` evaluations per variable.
    fn default_limits(&self, dim: usize) -> (usize, usize) {
        let s = &self.settings;
        let per_iteration = s
            .swarm
            .saturating_add(descent_allowance(s.global.local_search, dim));
        (
            s.iterations,
            per_iteration
                .saturating_mul(s.iterations.saturating_add(1))
                .saturating_mul(s.restarts.saturating_add(1)),
        )
    }
}
