//! The exact optimum in cell mode (MODEL.md section 6): the ground truth that
//! every solver is measured against.
//!
//! With the heading smoothness every term but safety is a sum over segments,
//! and safety (eq. 2) only asks whether *some* segment comes closer than k.
//! So a layered shortest-path search over states (cell, "some segment so far
//! is closer than k") finds the exact minimum over all m-tuples of free cells
//! in O(m * cells^2).

use crate::map::{Cell, Map, Mode, Smoothness};
use crate::objective::{Breakdown, Evaluator};

/// Largest map (in cells) the exact search takes: it visits cells^2 segments.
pub const MAX_CELLS: usize = 1024;

/// The best feasible path in cell mode.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimum {
    /// The m waypoint cells.
    pub waypoints: Vec<Cell>,
    /// A decision vector that decodes to them (the cell centres).
    pub z: Vec<f64>,
    pub breakdown: Breakdown,
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OptimumError {
    #[error("the exact optimum is defined in cell mode only (the map's mode is {0})")]
    NotCellMode(Mode),
    #[error("the exact optimum needs the heading smoothness (eq. 5); this map uses turn")]
    TurnSmoothness,
    #[error("the exact optimum takes maps of at most {MAX_CELLS} cells; this one has {0}")]
    TooLarge(usize),
}

/// The minimum of the objective over every m-tuple of free cells, among the
/// feasible paths; `Ok(None)` when no feasible path exists.
pub fn exact(map: &Map) -> Result<Option<Optimum>, OptimumError> {
    if map.planner.mode != Mode::Cell {
        return Err(OptimumError::NotCellMode(map.planner.mode));
    }
    if map.objective.smoothness != Smoothness::Heading {
        return Err(OptimumError::TurnSmoothness);
    }
    if map.cells() > MAX_CELLS {
        return Err(OptimumError::TooLarge(map.cells()));
    }
    let mut ev = Evaluator::new(map);
    let w = map.objective;
    let n = map.cells();
    let m = map.planner.waypoints;
    let free: Vec<usize> = (0..n).filter(|&i| map.is_free(map.cell_at(i))).collect();
    let index = |c: Cell| c.row * map.width() + c.col;
    let (start, target) = (index(map.start), index(map.target));

    // cost[flag][cell] of the best partial path ending at `cell` after the
    // current layer; parent[layer][flag][cell] = (previous cell, its flag).
    const NONE: usize = usize::MAX;
    let mut cost = [vec![f64::INFINITY; n], vec![f64::INFINITY; n]];
    cost[0][start] = 0.0;
    let mut sources = vec![(start, 0usize)];
    let mut parents: Vec<[Vec<(usize, usize)>; 2]> = Vec::with_capacity(m);
    for _ in 0..m {
        let mut next = [vec![f64::INFINITY; n], vec![f64::INFINITY; n]];
        let mut parent = [vec![(NONE, 0); n], vec![(NONE, 0); n]];
        for &(a, fa) in &sources {
            let base = cost[fa][a];
            for &b in &free {
                let seg = ev.cell_segment(a, b);
                if seg.crosses {
                    continue;
                }
                let f = fa | usize::from(seg.close);
                let c = base + w.alpha * seg.length + w.beta * seg.heading;
                if c < next[f][b] {
                    next[f][b] = c;
                    parent[f][b] = (a, fa);
                }
            }
        }
        sources = (0..2)
            .flat_map(|f| free.iter().map(move |&b| (b, f)))
            .filter(|&(b, f)| next[f][b].is_finite())
            .collect();
        cost = next;
        parents.push(parent);
    }
    let safety = w.gamma * w.c;
    let mut best: Option<(f64, usize, usize)> = None;
    for &(a, fa) in &sources {
        let seg = ev.cell_segment(a, target);
        if seg.crosses {
            continue;
        }
        let f = fa | usize::from(seg.close);
        let total = cost[fa][a]
            + w.alpha * seg.length
            + w.beta * seg.heading
            + if f == 1 { safety } else { 0.0 };
        if best.is_none_or(|(b, _, _)| total < b) {
            best = Some((total, a, fa));
        }
    }
    let Some((_, mut cell, mut flag)) = best else {
        return Ok(None);
    };
    let mut waypoints = vec![Cell::new(0, 0); m];
    for layer in (0..m).rev() {
        waypoints[layer] = map.cell_at(cell);
        (cell, flag) = parents[layer][flag][cell];
    }
    let z: Vec<f64> = waypoints
        .iter()
        .flat_map(|c| [c.col as f64 + 0.5, c.row as f64 + 0.5])
        .collect();
    let breakdown = ev.breakdown(&z);
    Ok(Some(Optimum {
        waypoints,
        z,
        breakdown,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A random small map with about `density` of its cells blocked.
    fn random_map(seed: u64, w: usize, h: usize, density: f64) -> Map {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut map = Map::new(w, h).unwrap();
        for i in 0..map.cells() {
            let c = map.cell_at(i);
            if rng.random::<f64>() < density {
                map.set_obstacle(c, true);
            }
        }
        map
    }

    /// Minimum objective over all m-tuples of free cells, and whether the
    /// minimizer is feasible.
    fn brute_force(map: &Map) -> (f64, bool) {
        let mut ev = Evaluator::new(map);
        let free: Vec<Cell> = (0..map.cells())
            .map(|i| map.cell_at(i))
            .filter(|c| map.is_free(*c))
            .collect();
        let m = map.planner.waypoints;
        let mut idx = vec![0usize; m];
        let mut best = (f64::INFINITY, false);
        loop {
            let z: Vec<f64> = idx
                .iter()
                .flat_map(|&i| [free[i].col as f64 + 0.5, free[i].row as f64 + 0.5])
                .collect();
            let b = ev.breakdown(&z);
            if b.objective < best.0 {
                best = (b.objective, b.feasible);
            }
            // Next tuple.
            let mut k = 0;
            while k < m {
                idx[k] += 1;
                if idx[k] < free.len() {
                    break;
                }
                idx[k] = 0;
                k += 1;
            }
            if k == m {
                return best;
            }
        }
    }

    #[test]
    fn layered_search_agrees_with_brute_force() {
        let mut compared = 0;
        for seed in 1..=12 {
            for m in [1, 2] {
                let mut map = random_map(seed, 5 + (seed as usize % 2), 5, 0.25);
                map.planner.waypoints = m;
                // Vary the safety margin so both flag states matter.
                map.objective.k = [0.0, 0.5, 1.2][seed as usize % 3];
                let (bf, bf_feasible) = brute_force(&map);
                match exact(&map).unwrap() {
                    Some(opt) => {
                        assert!(
                            bf_feasible,
                            "seed {seed} m {m}: brute force found no feasible path"
                        );
                        assert!(
                            (opt.breakdown.objective - bf).abs() < 1e-9,
                            "seed {seed} m {m}: layered {} vs brute {bf}",
                            opt.breakdown.objective
                        );
                        assert!(opt.breakdown.feasible);
                        compared += 1;
                    }
                    None => assert!(!bf_feasible, "seed {seed} m {m}: layered found nothing"),
                }
            }
        }
        assert!(compared >= 12, "only {compared} maps had a feasible path");
    }

    #[test]
    fn no_feasible_path_is_reported() {
        // A wall across the whole map.
        let mut map = Map::new(5, 5).unwrap();
        for col in 0..5 {
            map.set_obstacle(Cell::new(col, 2), true);
        }
        assert_eq!(exact(&map).unwrap(), None);
    }

    #[test]
    fn refuses_continuous_mode_and_turn() {
        let mut map = Map::new(4, 4).unwrap();
        map.planner.mode = Mode::Continuous;
        assert_eq!(
            exact(&map),
            Err(OptimumError::NotCellMode(Mode::Continuous))
        );
        map.planner.mode = Mode::Cell;
        map.objective.smoothness = Smoothness::Turn;
        assert_eq!(exact(&map), Err(OptimumError::TurnSmoothness));
    }
}
