//! The parameters panel's table: one row a setting, with how to show it and
//! how to step it. Solver settings are rows like any other: add a line here.

use crate::map::{MAX_WAYPOINTS, Map, Mode, Smoothness};
use crate::objective::Ranking;

/// One adjustable setting of the map.
pub struct Param {
    pub label: &'static str,
    pub help: &'static str,
    pub show: fn(&Map) -> String,
    /// Step the value by `dir` (-1 or +1); false if nothing changed.
    pub step: fn(&mut Map, i32) -> bool,
}

fn weight(v: &mut f64, dir: i32, step: f64) -> bool {
    let next = ((*v + f64::from(dir) * step) / step).round() * step;
    let next = next.max(0.0);
    if next == *v || !next.is_finite() {
        return false;
    }
    *v = next;
    true
}

fn number(v: f64) -> String {
    format!("{v}")
}

/// The rows, in panel order.
pub const PARAMS: &[Param] = &[
    Param {
        label: "alpha",
        help: "weight of path length (eq. 1)",
        show: |m| number(m.objective.alpha),
        step: |m, d| weight(&mut m.objective.alpha, d, 0.1),
    },
    Param {
        label: "beta",
        help: "weight of smoothness (eq. 1)",
        show: |m| number(m.objective.beta),
        step: |m, d| weight(&mut m.objective.beta, d, 0.1),
    },
    Param {
        label: "gamma",
        help: "weight of the safety term (eq. 2)",
        show: |m| number(m.objective.gamma),
        step: |m, d| weight(&mut m.objective.gamma, d, 1.0),
    },
    Param {
        label: "C",
        help: "the constant C of eq. 2",
        show: |m| number(m.objective.c),
        step: |m, d| weight(&mut m.objective.c, d, 0.1),
    },
    Param {
        label: "k",
        help: "safety margin: clearance below k adds gamma*C",
        show: |m| number(m.objective.k),
        step: |m, d| weight(&mut m.objective.k, d, 0.05),
    },
    Param {
        label: "penalty",
        help: "added to infeasible paths (eq. 3)",
        show: |m| number(m.objective.penalty),
        step: |m, d| weight(&mut m.objective.penalty, d, 100.0),
    },
    Param {
        label: "smoothness",
        help: "heading (eq. 5, the paper) or turn angle",
        show: |m| m.objective.smoothness.to_string(),
        step: |m, _| {
            m.objective.smoothness = match m.objective.smoothness {
                Smoothness::Heading => Smoothness::Turn,
                Smoothness::Turn => Smoothness::Heading,
            };
            true
        },
    },
    Param {
        label: "waypoints m",
        help: "intermediate points (the paper's n = m + 2)",
        show: |m| m.planner.waypoints.to_string(),
        step: |m, d| {
            let next = m
                .planner
                .waypoints
                .saturating_add_signed(d as isize)
                .clamp(1, MAX_WAYPOINTS);
            let changed = next != m.planner.waypoints;
            m.planner.waypoints = next;
            changed
        },
    },
    Param {
        label: "mode",
        help: "cell: waypoints snap to cell centres; continuous",
        show: |m| m.planner.mode.to_string(),
        step: |m, _| {
            m.planner.mode = match m.planner.mode {
                Mode::Cell => Mode::Continuous,
                Mode::Continuous => Mode::Cell,
            };
            true
        },
    },
    Param {
        label: "ranking",
        help: "guided (feasible first) or literal (the paper's objective)",
        show: |m| {
            match m.planner.ranking {
                Ranking::Guided => "guided",
                Ranking::Literal => "literal",
            }
            .to_string()
        },
        step: |m, _| {
            m.planner.ranking = match m.planner.ranking {
                Ranking::Guided => Ranking::Literal,
                Ranking::Literal => Ranking::Guided,
            };
            true
        },
    },
    // Solver settings (`m.planner.ps`, `.ga`, `.pso`) go here, one row each.
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_row_steps_and_steps_back() {
        for p in PARAMS {
            let mut m = Map::initial();
            let before = (p.show)(&m);
            // Waypoints at 3 and weights above 0 can go either way.
            assert!((p.step)(&mut m, 1), "{} did not step", p.label);
            assert_ne!((p.show)(&m), before, "{}", p.label);
            (p.step)(&mut m, -1);
            assert_eq!((p.show)(&m), before, "{}", p.label);
        }
    }

    #[test]
    fn weights_stop_at_zero() {
        let mut m = Map::initial();
        for _ in 0..100 {
            (PARAMS[0].step)(&mut m, -1);
        }
        assert_eq!(m.objective.alpha, 0.0);
    }
}
