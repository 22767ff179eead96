//! A waypoint-wise local descent in cell mode: the memetic step of GA and
//! PSO and the polish (GPS search step) of pattern search. An extension,
//! not in the paper.
//!
//! The near moves form a pattern in the sense of pattern search: one
//! waypoint (the coordinate pair 2j, 2j+1) moves by (dx, dy) cells with
//! max(|dx|, |dy|) <= radius. The anywhere moves put one waypoint at any
//! cell centre. A descent takes the first improving move of a random order
//! until none improves, so it ends at a local minimum of its moves. It runs
//! only where the problem offers [`super::WaypointMoves`] (cell mode, maps
//! up to 1024 cells), so that each probe recomputes just the two segments
//! at the moved waypoint (and the turning angles next to it); elsewhere
//! the solvers run without it.
//!
//! Why it is there: on the built-in maps the optima sit exactly at the
//! safety margin, and most of their one-cell neighbours pay the safety or
//! infeasibility term, so the plain solvers settle in other basins
//! (docs/solvers.md has the landscape study).

use rustc_hash::FxHashSet;

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::Problem;
use super::bounds::{floor, snap_to_cells};
use super::counted::{Counted, Moves, Window};
use super::{Cost, Ranking};

/// Evaluations per variable that a solver's default evaluation limit allows
/// for each local descent (a descent on the built-in maps takes about 10
/// per variable).
pub(crate) const DESCENT_ALLOWANCE: usize = 50;

/// The evaluations that `count` descents per iteration over `dim` variables
/// add to a solver's default limit.
pub(crate) fn descent_allowance(count: usize, dim: usize) -> usize {
    count.saturating_mul(dim).saturating_mul(DESCENT_ALLOWANCE)
}

/// Largest number of anywhere moves (waypoints x cells) a pass may try:
/// 16 waypoints on a 32 x 32 map.
const ANYWHERE_MAX_MOVES: usize = 16 * 1024;

/// Reusable buffers of the descent.
#[derive(Clone, Debug, Default)]
pub(crate) struct Descent {
    /// (first coordinate, dx, dy); dy is unused for a lone last coordinate.
    moves: Vec<(usize, f64, f64)>,
    /// (first coordinate, x, y): a waypoint put at a cell centre.
    jumps: Vec<(usize, f64, f64)>,
    order: Vec<usize>,
    jump_order: Vec<usize>,
    /// `jumps` was made for the current box.
    jumps_ready: bool,
    /// The cell centres the descent works on.
    here: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    dim: usize,
    radius: usize,
    /// Cell tuples (packed) known to be local minima of the near moves
    /// (index 0), of the near and anywhere moves (1), and of those and the
    /// window move (2). A descent that reaches one skips the passes that
    /// cannot improve it.
    minima: [FxHashSet<u64>; 3],
    /// Reach of the window move that ends a descent with anywhere moves
    /// (every waypoint at once, within this many cells); 0: none.
    pub(crate) window: usize,
}

/// The first and last unit cell of a coordinate bounded to [lo, hi].
fn cell_range(lo: f64, hi: f64) -> (f64, f64) {
    (floor(lo), floor((hi - 1.0).max(lo)))
}

/// Random indices for the poll order, two from each 64-bit draw of the
/// generator: `below(n)` is the high half of a 32 x 32-bit product (Lemire's
/// method without the rejection step, so each index is off uniform by less
/// than n / 2^32; the order only needs to be shuffled, not exact).
#[derive(Default)]
struct Picks {
    spare: Option<u32>,
}

impl Picks {
    fn below(&mut self, n: usize, rng: &mut ChaCha8Rng) -> usize {
        let r = match self.spare.take() {
            Some(r) => r,
            None => {
                let v: u64 = rng.random();
                self.spare = Some((v >> 32) as u32);
                v as u32
            }
        };
        ((u64::from(r) * n as u64) >> 32) as usize
    }
}

/// Which moves a pass of the descent tries.
#[derive(Clone, Copy, PartialEq)]
enum Pass {
    /// One waypoint by (dx, dy) within the radius.
    Near,
    /// One waypoint to any cell centre (cell-constant problems).
    Anywhere,
}

impl Descent {
    /// A descent whose anywhere passes end with a window move of `window`
    /// cells (0: none).
    pub(crate) fn with_window(window: usize) -> Descent {
        Descent {
            window,
            ..Descent::default()
        }
    }

    /// The move lists for `dim` variables in the box; `jumps` (the anywhere
    /// moves) only when `anywhere` and there are at most
    /// [`ANYWHERE_MAX_MOVES`] of them. The memory of minima belongs to one
    /// neighbourhood and one box, so it starts empty when they change.
    fn prepare(&mut self, dim: usize, radius: usize, anywhere: bool, lower: &[f64], upper: &[f64]) {
        if self.dim != dim || self.radius != radius || self.lower != lower || self.upper != upper {
            self.dim = dim;
            self.radius = radius;
            self.lower = lower.to_vec();
            self.upper = upper.to_vec();
            self.minima.iter_mut().for_each(FxHashSet::clear);
            self.jumps_ready = false;
            self.moves.clear();
            let r = radius as i64;
            for j in (0..dim).step_by(2) {
                for dx in -r..=r {
                    for dy in -r..=r {
                        if (dx, dy) != (0, 0) {
                            self.moves.push((j, dx as f64, dy as f64));
                        }
                    }
                }
            }
        }
        if anywhere && !self.jumps_ready {
            self.jumps_ready = true;
            self.jumps.clear();
            let count: f64 = (0..dim)
                .step_by(2)
                .map(|j| {
                    let (x0, x1) = cell_range(lower[j], upper[j]);
                    let (y0, y1) = cell_range(lower[j + 1], upper[j + 1]);
                    (x1 - x0 + 1.0) * (y1 - y0 + 1.0)
                })
                .sum();
            if count > ANYWHERE_MAX_MOVES as f64 {
                return;
            }
            for j in (0..dim).step_by(2) {
                let (x0, x1) = cell_range(lower[j], upper[j]);
                let (y0, y1) = cell_range(lower[j + 1], upper[j + 1]);
                let (cols, rows) = ((x1 - x0) as usize + 1, (y1 - y0) as usize + 1);
                for row in 0..rows {
                    for col in 0..cols {
                        let (x, y) = (x0 + col as f64 + 0.5, y0 + row as f64 + 0.5);
                        self.jumps.push((j, x, y));
                    }
                }
            }
        }
    }

    /// Descent from `z` (cost `fz`), both updated in place: passes over the
    /// moves of one waypoint within `radius` until one finds nothing; then,
    /// with `anywhere` on a cell-constant problem, a pass that puts one
    /// waypoint at any cell centre, and back to the near moves if that
    /// improved (a variable neighbourhood descent). Each pass tries its
    /// moves in a new random order (drawn as it goes) and ends at the first
    /// improvement (the counted problem keeps the best of its probes).
    /// Returns whether `z` moved.
    pub(crate) fn run(
        &mut self,
        problem: &mut Counted<'_>,
        (z, fz): (&mut [f64], &mut Cost),
        radius: usize,
        anywhere: bool,
        rng: &mut ChaCha8Rng,
    ) -> bool {
        let dim = z.len();
        // Unit steps are cells only where the cost is constant on cells, and
        // incremental probes need whole waypoints. Without them (maps over
        // 1024 cells, the turn smoothness) every probe would be a full
        // evaluation, up to microseconds on large maps: no descent there.
        if dim == 0 || radius == 0 || !dim.is_multiple_of(2) || !problem.cell_constant() {
            return false;
        }
        // The descent works on the cell centres of `z` (the same cost), so
        // that a move of k cells is k cells from any point of a cell, also
        // from a coordinate on the upper bound.
        let mut here = std::mem::take(&mut self.here);
        here.clear();
        here.extend_from_slice(z);
        snap_to_cells(&mut here, problem.lower(), problem.upper());
        self.prepare(dim, radius, anywhere, problem.lower(), problem.upper());
        let ranking = problem.ranking();
        let Some(mut moves) = problem.moves(&here) else {
            self.here = here;
            return false;
        };
        // Anywhere moves try every cell: only where the map is small enough
        // for the pass to stay cheap (else `prepare` made none).
        let anywhere = anywhere && !self.jumps.is_empty();
        let moved = self.descend(&mut moves, (&mut here, fz), anywhere, ranking, rng);
        if moved {
            z.copy_from_slice(&here);
        }
        self.here = here;
        moved
    }

    /// Polish the best point so far: a descent from it with near moves
    /// within `radius` and anywhere moves (what it finds becomes the best).
    pub(crate) fn polish(
        &mut self,
        problem: &mut Counted<'_>,
        radius: usize,
        rng: &mut ChaCha8Rng,
    ) {
        let (z, c) = problem.best();
        let (mut z, mut c) = (z.to_vec(), c);
        self.run(problem, (&mut z, &mut c), radius, true, rng);
    }

    /// The passes of [`Descent::run`] from the loaded point `z`.
    fn descend(
        &mut self,
        problem: &mut Moves<'_, '_>,
        (z, fz): (&mut [f64], &mut Cost),
        anywhere: bool,
        ranking: Ranking,
        rng: &mut ChaCha8Rng,
    ) -> bool {
        let mut moved = false;
        let deepest = match (anywhere, self.window) {
            (false, _) => 0,
            (true, 0) => 1,
            (true, _) => 2,
        };
        loop {
            let here = problem.key();
            let known = |set: &FxHashSet<u64>| here.is_some_and(|k| set.contains(&k));
            if known(&self.minima[deepest]) {
                return moved;
            }
            let mut improved =
                !known(&self.minima[0]) && self.pass(Pass::Near, problem, (z, fz), ranking, rng);
            if !improved && !problem.exhausted() {
                self.remember(0, here);
                if anywhere && !known(&self.minima[1]) {
                    improved = self.pass(Pass::Anywhere, problem, (z, fz), ranking, rng);
                    if !improved && !problem.exhausted() {
                        self.remember(1, here);
                    }
                }
                if !improved && deepest == 2 && !problem.exhausted() {
                    improved = match problem.window(self.window, z, fz) {
                        Window::Moved => true,
                        Window::Stays => {
                            self.remember(2, here);
                            false
                        }
                        Window::NotTried => false,
                    };
                }
            }
            if !improved {
                return moved;
            }
            moved = true;
        }
    }

    fn remember(&mut self, kind: usize, key: Option<u64>) {
        if let Some(k) = key {
            self.minima[kind].insert(k);
        }
    }

    /// One pass: the first improving move in a random order, applied.
    fn pass(
        &mut self,
        kind: Pass,
        problem: &mut Moves<'_, '_>,
        (z, fz): (&mut [f64], &mut Cost),
        ranking: Ranking,
        rng: &mut ChaCha8Rng,
    ) -> bool {
        let dim = z.len();
        let (n, order) = match kind {
            Pass::Near => (self.moves.len(), &mut self.order),
            Pass::Anywhere => (self.jumps.len(), &mut self.jump_order),
        };
        if order.len() != n {
            *order = (0..n).collect();
        }
        let skip_blocked = ranking == Ranking::Guided && fz.feasible();
        let mut picks = Picks::default();
        for t in 0..n {
            if problem.exhausted() {
                return false;
            }
            let pick = t + picks.below(n - t, rng);
            let order = match kind {
                Pass::Near => &mut self.order,
                Pass::Anywhere => &mut self.jump_order,
            };
            order.swap(t, pick);
            let k = order[t];
            let (lo, hi) = (&self.lower, &self.upper);
            let (j, x, y) = match kind {
                Pass::Near => {
                    let (j, dx, dy) = self.moves[k];
                    let y = z.get(j + 1).map_or(0.0, |v| v + dy);
                    (j, z[j] + dx, y)
                }
                Pass::Anywhere => {
                    let (j, x, y) = self.jumps[k];
                    if floor(x) == floor(z[j]) && floor(y) == floor(z[j + 1]) {
                        continue;
                    }
                    (j, x, y)
                }
            };
            if x < lo[j] || x > hi[j] {
                continue;
            }
            if j + 1 < dim && (y < lo[j + 1] || y > hi[j + 1]) {
                continue;
            }
            let set = |v: &mut [f64]| {
                v[j] = x;
                if j + 1 < dim {
                    v[j + 1] = y;
                }
            };
            // With feasibility first, a feasible point is never improved by
            // a waypoint inside an obstacle: no need to evaluate it.
            let Some(c) = problem.probe(j / 2, x, y, skip_blocked) else {
                continue;
            };
            if c.better(fz, ranking) {
                set(z);
                *fz = c;
                problem.commit();
                return true;
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;
    use crate::map::Map;
    use crate::objective::Evaluator;

    fn random_point(rng: &mut ChaCha8Rng, ev: &Evaluator) -> Vec<f64> {
        ev.lower()
            .iter()
            .zip(ev.upper())
            .map(|(lo, hi)| lo + (hi - lo) * rng.random::<f64>())
            .collect()
    }

    /// Every move of one waypoint within `radius` cells, or to any cell.
    fn neighbours(z: &[f64], radius: i64, anywhere: bool) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        for j in (0..z.len()).step_by(2) {
            for col in 0..10 {
                for row in 0..10 {
                    let (dx, dy) = (col - z[j].floor() as i64, row - z[j + 1].floor() as i64);
                    let near = dx.abs().max(dy.abs()) <= radius;
                    if (dx, dy) != (0, 0) && (near || anywhere) {
                        let mut v = z.to_vec();
                        v[j] = col as f64 + 0.5;
                        v[j + 1] = row as f64 + 0.5;
                        out.push(v);
                    }
                }
            }
        }
        out
    }

    #[test]
    fn descent_ends_where_no_move_improves() {
        for anywhere in [false, true] {
            let map = Map::builtin("ztype").unwrap();
            let mut ev = Evaluator::new(&map);
            let mut check = Evaluator::new(&map);
            let mut rng = ChaCha8Rng::seed_from_u64(11);
            let mut descent = Descent::default();
            for _ in 0..20 {
                let mut z = random_point(&mut rng, &ev);
                let start = check.cost(&z);
                let mut fz = start;
                let mut counted = Counted::new(&mut ev, usize::MAX);
                descent.run(&mut counted, (&mut z, &mut fz), 2, anywhere, &mut rng);
                assert_eq!(fz, check.cost(&z), "the cost kept is the point's");
                assert!(!start.better(&fz, Ranking::Guided), "never worse");
                let (best, best_cost) = counted.best();
                if fz.better(&start, Ranking::Guided) {
                    assert_eq!(best_cost, fz, "the counter keeps the probes' best");
                    assert_eq!(check.cost(best), fz, "the best is the point of its cost");
                }
                for v in neighbours(&z, 2, anywhere) {
                    let c = check.cost(&v);
                    assert!(
                        !c.better(&fz, Ranking::Guided),
                        "{v:?} ({c:?}) improves on {z:?} ({fz:?}), anywhere {anywhere}"
                    );
                }
            }
        }
    }

    #[test]
    fn descent_from_the_upper_bound_reaches_every_near_cell() {
        // A coordinate on the upper bound (a GA gene of all ones, a clamped
        // particle) lies in the last cell; moves of k cells from it are k
        // cells away, and the end is a local minimum of the same moves.
        let map = Map::builtin("initial").unwrap();
        let mut ev = Evaluator::new(&map);
        let mut check = Evaluator::new(&map);
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let mut z = ev.upper().to_vec();
        let mut fz = check.cost(&z);
        let mut counted = Counted::new(&mut ev, usize::MAX);
        let mut descent = Descent::default();
        let moved = descent.run(&mut counted, (&mut z, &mut fz), 2, false, &mut rng);
        assert!(moved);
        assert_eq!(fz, check.cost(&z));
        for v in neighbours(&z, 2, false) {
            assert!(!check.cost(&v).better(&fz, Ranking::Guided), "{v:?}");
        }
    }

    #[test]
    fn descent_respects_the_evaluation_limit() {
        let map = Map::builtin("initial").unwrap();
        let mut ev = Evaluator::new(&map);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for limit in [0, 1, 9, 40] {
            let mut z = random_point(&mut rng, &ev);
            let mut fz = ev.cost(&z);
            let mut counted = Counted::new(&mut ev, limit);
            let mut descent = Descent::default();
            descent.run(&mut counted, (&mut z, &mut fz), 3, true, &mut rng);
            assert!(counted.evaluations() <= limit, "{limit}");
        }
    }
}
