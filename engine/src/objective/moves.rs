//! Moves of one waypoint in cell mode, for the local descents: a probe
//! looks up only the two segments that meet at the moved waypoint (and,
//! with the turn smoothness, sums the turning angles again), and its cost
//! equals a full evaluation of the moved vector to the bit. The window
//! move places every waypoint at once: the best feasible point within a
//! few cells of each, by dynamic programming over the waypoints.

use super::Totals;
use super::evaluator::Evaluator;
use super::segments::SegmentInfo;
use crate::map::Smoothness;
use crate::solver::{Cost, WaypointMoves};

impl Evaluator {
    /// Totals of the current move point with segments `j` and `j + 1`
    /// replaced (when `replaced` is given) and waypoint `j` at cell `new`,
    /// summed in the same order as `cost_cached`, so that the cost is
    /// bit-identical to evaluating the moved vector.
    fn move_cost(&self, replaced: Option<(usize, usize, &SegmentInfo, &SegmentInfo)>) -> Cost {
        let mut t = Totals::default();
        let st = &self.moves;
        for (i, &c) in st.cells.iter().enumerate() {
            let c = match replaced {
                Some((j, new, _, _)) if j == i => new,
                _ => c,
            };
            if self.segments.blocked(c) {
                t.inside_points += 1;
            }
        }
        for (i, seg) in st.segments.iter().enumerate() {
            let info = match replaced {
                Some((j, _, into, _)) if i == j => into,
                Some((j, _, _, out)) if i == j + 1 => out,
                _ => seg,
            };
            t.add(info);
        }
        let cells = st.cells.iter().enumerate().map(|(i, &c)| match replaced {
            Some((j, new, _, _)) if j == i => new,
            _ => c,
        });
        let smoothness = self.smoothness_of(&t, self.path_through(cells));
        t.finish(smoothness);
        self.cost_of(&t)
    }
}

/// Single-waypoint moves in cell mode: each probe looks up the two segments
/// that meet at the moved waypoint (and sums the turning angles again with
/// the turn smoothness).
impl WaypointMoves for Evaluator {
    fn load(&mut self, z: &[f64]) -> Cost {
        let m = self.waypoints;
        let mut st = std::mem::take(&mut self.moves);
        st.cells.clear();
        st.segments.clear();
        st.probed = None;
        st.ends = (self.index_of(&self.start), self.index_of(&self.target));
        let mut prev = None;
        for pair in z.chunks_exact(2).take(m) {
            let idx = self.cell_index(pair[0], pair[1]);
            st.cells.push(idx);
            st.segments.push(match prev {
                None => self.start_segment(idx),
                Some(p) => self.cell_segment(p, idx),
            });
            prev = Some(idx);
        }
        let prev = prev.unwrap_or(st.ends.0);
        st.segments.push(self.cell_segment(prev, st.ends.1));
        self.moves = st;
        self.move_cost(None)
    }

    fn probe(&mut self, waypoint: usize, x: f64, y: f64, free_only: bool) -> Option<Cost> {
        debug_assert!(
            waypoint < self.moves.cells.len(),
            "probe of waypoint {waypoint} before load or beyond m"
        );
        let new = self.cell_index(x, y);
        if free_only && self.segments.blocked(new) {
            self.moves.probed = None;
            return None;
        }
        let st = &self.moves;
        let after = st.cells.get(waypoint + 1).copied().unwrap_or(st.ends.1);
        let into = match waypoint {
            0 => self.start_segment(new),
            j => self.cell_segment(st.cells[j - 1], new),
        };
        let out = self.cell_segment(new, after);
        self.moves.probed = Some((waypoint, new, into, out));
        Some(self.move_cost(Some((waypoint, new, &into, &out))))
    }

    fn best_within(
        &mut self,
        radius: usize,
        max_lookups: usize,
    ) -> Option<(Option<Vec<f64>>, usize)> {
        if self.weights.smoothness != Smoothness::Heading || self.moves.cells.is_empty() {
            return None;
        }
        let layers = self.window_layers(radius);
        if layers.iter().any(Vec::is_empty) {
            return Some((None, 0));
        }
        let lookups = layers[0].len()
            + layers
                .windows(2)
                .map(|p| p[0].len() * p[1].len())
                .sum::<usize>()
            + layers[layers.len() - 1].len();
        if lookups > max_lookups {
            return None;
        }
        let Some(cells) = self.window_programme(&layers) else {
            return Some((None, lookups));
        };
        let z = cells
            .iter()
            .flat_map(|&c| {
                let p = self.index_center(c);
                [p.x, p.y]
            })
            .collect();
        Some((Some(z), lookups))
    }

    fn key(&self) -> Option<u64> {
        let cells = (self.width * self.height) as u64;
        let mut key: u64 = 0;
        for &c in &self.moves.cells {
            match key.checked_mul(cells).and_then(|k| k.checked_add(c as u64)) {
                Some(k) => key = k,
                // A tuple that does not pack on a map without a table
                // (many waypoints on a large map): its hash, which two
                // tuples share only by chance.
                None if !self.segments.has_table() => {
                    use std::hash::{Hash, Hasher};
                    let mut h = rustc_hash::FxHasher::default();
                    self.moves.cells.hash(&mut h);
                    return Some(h.finish());
                }
                None => return None,
            }
        }
        // Distinct tuples that pack share a key only if the tuple is
        // shorter: the waypoint count is fixed.
        Some(key)
    }

    fn commit(&mut self) {
        if let Some((j, new, into, out)) = self.moves.probed.take() {
            self.moves.cells[j] = new;
            self.moves.segments[j] = into;
            self.moves.segments[j + 1] = out;
        }
    }
}

impl Evaluator {
    /// The free cells of each waypoint's window: within `r` cells (in x
    /// and in y) of the current point's.
    fn window_layers(&self, r: usize) -> Vec<Vec<usize>> {
        let (w, h) = (self.width, self.height);
        self.moves
            .cells
            .iter()
            .map(|&c| {
                let (col, row) = (c % w, c / w);
                let rows = row.saturating_sub(r)..=(row + r).min(h - 1);
                rows.flat_map(|y| {
                    (col.saturating_sub(r)..=(col + r).min(w - 1)).map(move |x| y * w + x)
                })
                .filter(|&i| !self.segments.blocked(i))
                .collect()
            })
            .collect()
    }

    /// The best feasible cells, one from each layer, by dynamic
    /// programming over the waypoints; None when no choice is feasible.
    ///
    /// Two programmes at once: over paths that keep clearance k on every
    /// segment (no safety term), and over all feasible paths (which pay
    /// gamma C at most once). The best is the smaller of the two.
    fn window_programme(&self, layers: &[Vec<usize>]) -> Option<Vec<usize>> {
        let wt = self.weights;
        // Each segment's share of the objective, or None when it makes the
        // path infeasible; `close` decides the safety term.
        let term = |s: &SegmentInfo| {
            (!s.crosses).then_some((wt.alpha * s.length + wt.beta * s.heading, s.close))
        };
        const NONE: f64 = f64::INFINITY;
        let mut best: Vec<[f64; 2]> = layers[0]
            .iter()
            .map(|&c| match term(&self.start_segment(c)) {
                Some((t, close)) => [if close { NONE } else { t }, t],
                None => [NONE; 2],
            })
            .collect();
        let mut back: Vec<Vec<[usize; 2]>> = Vec::with_capacity(layers.len());
        back.push(vec![[0; 2]; layers[0].len()]);
        for j in 1..layers.len() {
            let mut next = vec![[NONE; 2]; layers[j].len()];
            let mut from = vec![[0usize; 2]; layers[j].len()];
            for (i, &b) in layers[j].iter().enumerate() {
                for (k, &a) in layers[j - 1].iter().enumerate() {
                    let Some((t, close)) = term(&self.cell_segment(a, b)) else {
                        continue;
                    };
                    if !close && best[k][0] + t < next[i][0] {
                        next[i][0] = best[k][0] + t;
                        from[i][0] = k;
                    }
                    if best[k][1] + t < next[i][1] {
                        next[i][1] = best[k][1] + t;
                        from[i][1] = k;
                    }
                }
            }
            best = next;
            back.push(from);
        }
        let target = self.moves.ends.1;
        let safety = wt.gamma * wt.c;
        let mut end: Option<(f64, usize, usize)> = None;
        for (i, &a) in layers[layers.len() - 1].iter().enumerate() {
            let Some((t, close)) = term(&self.cell_segment(a, target)) else {
                continue;
            };
            for (which, extra) in [(0, 0.0), (1, safety)] {
                if which == 0 && close {
                    continue;
                }
                let total = best[i][which] + t + extra;
                if total.is_finite() && end.is_none_or(|e| total < e.0) {
                    end = Some((total, i, which));
                }
            }
        }
        let (_, mut i, which) = end?;
        let mut cells = vec![0; layers.len()];
        for j in (0..layers.len()).rev() {
            cells[j] = layers[j][i];
            i = back[j][i][which];
        }
        Some(cells)
    }
}
