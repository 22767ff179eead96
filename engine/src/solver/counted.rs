//! The problem as a solver sees it during a run ([`Counted`]): evaluations
//! counted and limited, the memory of cell tuples, the best point so far,
//! the cancel flag and the deadline, and single-waypoint moves through it
//! ([`Moves`]).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use super::memo::CellMemo;
use super::{Cost, Problem, Ranking, Stop};

/// How often (in evaluations) a run looks at its cancel flag and deadline:
/// often enough that a cancel is noticed within a fraction of a
/// millisecond, rarely enough that reading the clock costs nothing.
pub const WATCH_EVERY: usize = 256;

/// The problem as a solver sees it during a run: it counts evaluations,
/// refuses any beyond a limit, and keeps the best point evaluated so far.
///
/// A refused evaluation costs infinitely much (it never becomes a best) and
/// marks the problem exhausted, so the executor stops after that iteration:
/// a run never evaluates more than `max_evaluations` vectors. Every
/// [`WATCH_EVERY`] evaluations it looks at the run's cancel flag and
/// deadline; once either ends the run, every further evaluation is refused,
/// so the iteration in progress ends within a few hundred evaluations.
///
/// When the cost is constant on unit cells (cell mode), a vector in a tuple
/// of cells already evaluated is answered from a [`CellMemo`] and is not
/// counted as an evaluation. Single-waypoint moves go through [`Moves`].
pub struct Counted<'a> {
    inner: &'a mut dyn Problem,
    evaluations: usize,
    limit: usize,
    exhausted: bool,
    memo: Option<CellMemo>,
    best: Incumbent,
    /// The current point of the waypoint moves, and the last probe.
    moves_at: Vec<f64>,
    probed: (usize, f64, f64),
    cancel: Option<Arc<AtomicBool>>,
    deadline: Option<Instant>,
    /// Why the run must end now (cancelled or out of time), once it must.
    halted: Option<Stop>,
    /// Costs answered from the memory of cells (not evaluations).
    recalled: usize,
}

impl<'a> Counted<'a> {
    /// `inner` with at most `limit` evaluations, ranked by its own
    /// ranking; the best is the first evaluated point that no later one
    /// ranks strictly before.
    pub fn new(inner: &'a mut dyn Problem, limit: usize) -> Self {
        Counted {
            memo: memo_for(&*inner),
            best: Incumbent::new(inner.dim(), inner.ranking()),
            inner,
            evaluations: 0,
            limit,
            exhausted: false,
            moves_at: Vec::new(),
            probed: (0, 0.0, 0.0),
            cancel: None,
            deadline: None,
            halted: None,
            recalled: 0,
        }
    }

    /// Watch `cancel` and `deadline` while evaluating.
    pub(crate) fn watch(&mut self, cancel: Option<Arc<AtomicBool>>, deadline: Option<Instant>) {
        self.cancel = cancel;
        self.deadline = deadline;
    }

    /// Evaluations up to `limit` in all (a phase of a run).
    pub(crate) fn set_limit(&mut self, limit: usize) {
        self.limit = limit;
        self.exhausted = false;
    }

    /// Go on with `inner`, a problem over the same variables (the next
    /// phase of a run): the count of evaluations stays; the memory of cells
    /// and the best start anew, since costs on `inner` may differ.
    pub(crate) fn switch_to(&mut self, inner: &'a mut dyn Problem) {
        self.inner = inner;
        self.renew();
    }

    /// Go on with the same problem as a new phase: the memory of cells and
    /// the best start anew.
    pub(crate) fn renew(&mut self) {
        self.memo = memo_for(&*self.inner);
        self.best = Incumbent::new(self.inner.dim(), self.inner.ranking());
        self.moves_at.clear();
    }

    /// Why the run must end now: cancelled, or out of time.
    pub fn halted(&self) -> Option<Stop> {
        self.halted
    }

    /// Look at the cancel flag and the deadline now.
    pub(crate) fn look(&mut self) -> Option<Stop> {
        if self.halted.is_none() {
            if self
                .cancel
                .as_ref()
                .is_some_and(|c| c.load(Ordering::Relaxed))
            {
                self.halted = Some(Stop::Cancelled);
            } else if self.deadline.is_some_and(|d| Instant::now() >= d) {
                self.halted = Some(Stop::TimeLimit);
            }
        }
        self.halted
    }

    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// True once an evaluation was refused, the limit is reached or the
    /// run must end.
    pub fn exhausted(&self) -> bool {
        self.exhausted || self.evaluations >= self.limit || self.halted.is_some()
    }

    /// Evaluations still allowed.
    pub fn remaining(&self) -> usize {
        self.limit.saturating_sub(self.evaluations)
    }

    /// The best point evaluated so far and its cost ([`REFUSED`] before the
    /// first evaluation).
    pub fn best(&self) -> (&[f64], Cost) {
        (&self.best.z, self.best.cost)
    }

    /// The ranking the best is kept under.
    pub fn ranking(&self) -> Ranking {
        self.best.ranking
    }

    /// True (and exhausted) when no further evaluation is allowed.
    fn refuses(&mut self) -> bool {
        if self.evaluations >= self.limit || self.halted.is_some() {
            self.exhausted = true;
            true
        } else {
            false
        }
    }

    /// Counts `n` evaluations, and looks at the cancel flag and the
    /// deadline each time the count passes a multiple of [`WATCH_EVERY`].
    fn count(&mut self, n: usize) {
        let before = self.evaluations / WATCH_EVERY;
        self.evaluations += n;
        if self.evaluations / WATCH_EVERY != before {
            self.look();
        }
    }

    /// Single-waypoint moves from `z`, if the inner problem offers them;
    /// `z`'s cost is not counted (the caller already knows it).
    pub(crate) fn moves(&mut self, z: &[f64]) -> Option<Moves<'_, 'a>> {
        self.inner.waypoint_moves()?.load(z);
        self.moves_at.clear();
        self.moves_at.extend_from_slice(z);
        Some(Moves { counted: self })
    }

    /// Whether the inner problem offers single-waypoint moves (where the
    /// local descents run).
    pub fn has_moves(&mut self) -> bool {
        self.inner.waypoint_moves().is_some()
    }
}

/// The cost given to an evaluation beyond the budget.
pub const REFUSED: Cost = Cost {
    objective: f64::INFINITY,
    violation: f64::INFINITY,
};

/// Single-waypoint moves ([`super::WaypointMoves`]) from a current point,
/// through the counter: every probe is one evaluation (probes skip the
/// tuple memory), none is made beyond the limit, and a probe better than
/// the best becomes the best.
pub(crate) struct Moves<'c, 'a> {
    counted: &'c mut Counted<'a>,
}

impl Moves<'_, '_> {
    /// The cost of the current point with `waypoint` at (x, y); with
    /// `free_only`, None (not counted) when (x, y) is inside an obstacle.
    pub(crate) fn probe(
        &mut self,
        waypoint: usize,
        x: f64,
        y: f64,
        free_only: bool,
    ) -> Option<Cost> {
        let c = &mut *self.counted;
        if c.refuses() {
            return Some(REFUSED);
        }
        let cost = c.inner.waypoint_moves()?.probe(waypoint, x, y, free_only)?;
        c.count(1);
        c.probed = (waypoint, x, y);
        if cost.better(&c.best.cost, c.best.ranking) {
            c.best.z.copy_from_slice(&c.moves_at);
            place(&mut c.best.z, waypoint, x, y);
            c.best.cost = cost;
        }
        Some(cost)
    }

    /// Makes the last probe the current point.
    pub(crate) fn commit(&mut self) {
        let c = &mut *self.counted;
        if let Some(m) = c.inner.waypoint_moves() {
            m.commit();
            let (w, x, y) = c.probed;
            place(&mut c.moves_at, w, x, y);
        }
    }

    /// A window move ([`super::WaypointMoves::best_within`]) from the
    /// current point `z` (cost `fz`): the best point with every waypoint
    /// within `radius` cells of `z`'s. It counts one evaluation per two
    /// segment lookups (as a probe looks up two) and one for the point it
    /// proposes, and runs only if the budget allows all of them. When that
    /// point ranks before `fz` it becomes the current point and `z` and
    /// `fz` are updated.
    pub(crate) fn window(&mut self, radius: usize, z: &mut [f64], fz: &mut Cost) -> Window {
        let c = &mut *self.counted;
        if c.halted.is_some() {
            return Window::NotTried;
        }
        let left = c.limit.saturating_sub(c.evaluations);
        // Two lookups an evaluation, and one evaluation for the result.
        let max_lookups = left.saturating_sub(1).saturating_mul(2);
        let Some((found, lookups)) = c
            .inner
            .waypoint_moves()
            .and_then(|m| m.best_within(radius, max_lookups))
        else {
            return Window::NotTried;
        };
        let Some(w) = found else {
            c.count(lookups.div_ceil(2));
            return Window::Stays;
        };
        c.count(lookups.div_ceil(2) + 1);
        let Some(m) = c.inner.waypoint_moves() else {
            return Window::NotTried;
        };
        let cost = m.load(&w);
        c.best.offer(&w, cost);
        if cost.better(fz, c.best.ranking) {
            z.copy_from_slice(&w);
            *fz = cost;
            c.moves_at.copy_from_slice(&w);
            Window::Moved
        } else {
            // Back to the current point (its cost is known: not counted).
            m.load(&c.moves_at);
            Window::Stays
        }
    }

    /// The packed cells of the current point.
    pub(crate) fn key(&mut self) -> Option<u64> {
        self.counted.inner.waypoint_moves()?.key()
    }

    /// True once a probe was refused or the limit is reached.
    pub(crate) fn exhausted(&self) -> bool {
        self.counted.exhausted()
    }
}

/// What a window move did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Window {
    /// A better point of the window is now the current point.
    Moved,
    /// The current point is the best of its window.
    Stays,
    /// Not offered, or over the budget.
    NotTried,
}

/// Puts waypoint `w` of `z` at (x, y) (a lone last coordinate takes x).
fn place(z: &mut [f64], w: usize, x: f64, y: f64) {
    z[2 * w] = x;
    if let Some(v) = z.get_mut(2 * w + 1) {
        *v = y;
    }
}

impl Problem for Counted<'_> {
    fn lower(&self) -> &[f64] {
        self.inner.lower()
    }
    fn upper(&self) -> &[f64] {
        self.inner.upper()
    }
    fn cost(&mut self, z: &[f64]) -> Cost {
        let key = self.memo.as_ref().map(|m| m.key(z));
        if let (Some(memo), Some(key)) = (&self.memo, &key)
            && let Some(c) = memo.get(key)
        {
            // Answers from memory are not evaluations, but a run of them
            // must notice a cancel too.
            self.recalled += 1;
            if self.recalled.is_multiple_of(WATCH_EVERY) {
                self.look();
            }
            return c;
        }
        if self.refuses() {
            return REFUSED;
        }
        self.count(1);
        let c = self.inner.cost(z);
        if let (Some(memo), Some(key)) = (&mut self.memo, key) {
            memo.insert(key, c);
        }
        self.best.offer(z, c);
        c
    }
    fn cell_constant(&self) -> bool {
        self.inner.cell_constant()
    }
    fn ranking(&self) -> Ranking {
        self.best.ranking
    }
}

/// The memory of cell tuples for `problem`, where its cost is constant on
/// unit cells.
fn memo_for(problem: &dyn Problem) -> Option<CellMemo> {
    if problem.cell_constant() {
        CellMemo::new(problem.lower(), problem.upper())
    } else {
        None
    }
}

/// The best of what has been evaluated, under a ranking.
#[derive(Clone, Debug)]
struct Incumbent {
    z: Vec<f64>,
    cost: Cost,
    ranking: Ranking,
}

impl Incumbent {
    fn new(dim: usize, ranking: Ranking) -> Self {
        Incumbent {
            z: vec![0.0; dim],
            cost: REFUSED,
            ranking,
        }
    }

    /// Keep `z` if it ranks strictly before the incumbent.
    fn offer(&mut self, z: &[f64], cost: Cost) {
        if cost.better(&self.cost, self.ranking) {
            self.z.copy_from_slice(z);
            self.cost = cost;
        }
    }
}
