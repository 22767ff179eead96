//! The parameters panel's table: one row a setting, with how to show it,
//! how to step it and how to check the result. Solver settings are rows like
//! any other: add a line here.
//!
//! Longer than most files here (about 600 lines) because it is the table
//! itself, a row a setting, with the tests that hold every row to the map
//! file's own reading of its key; split, a row would lose its neighbours.

use evopath_engine::map::{MAX_WAYPOINTS, Map, Mode, Smoothness};
use evopath_engine::solver::Ranking;
use evopath_engine::solver::pattern_search::RestartFrom;
use evopath_engine::solver::{Encoding, Selection};

/// One adjustable setting of the map.
pub struct Param {
    /// The setting's map-file key, as `--set` and map files name it.
    pub key: &'static str,
    pub help: &'static str,
    pub show: fn(&Map) -> String,
    /// Step the value by `dir` (-1 or +1); false if nothing changed.
    pub step: fn(&mut Map, i32) -> bool,
    /// Whether the stepped map is acceptable: the solver settings' own
    /// `validate()`, so the panel refuses what a map file would refuse.
    pub check: fn(&Map) -> Result<(), String>,
}

/// Drop the float noise of repeated steps (0.1 + 0.2), so values print as
/// typed and stepping back returns exactly.
fn clean(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

/// A weight: snapped to multiples of `step`, never below zero.
fn weight(v: &mut f64, dir: i32, step: f64) -> bool {
    let next = clean(((*v + f64::from(dir) * step) / step).round() * step).max(0.0);
    if next == *v || !(0.0..=evopath_engine::map::MAX_WEIGHT).contains(&next) {
        return false;
    }
    *v = next;
    true
}

/// A solver's real setting: plus or minus `step`; its range is `check`'s.
fn real(v: &mut f64, dir: i32, step: f64) -> bool {
    let next = clean(*v + f64::from(dir) * step);
    if next == *v || !next.is_finite() {
        return false;
    }
    *v = next;
    true
}

/// A count: plus or minus `step`, by one at or below `step` so that every
/// small value is reachable, stopping at zero; its range is `check`'s.
fn count(v: &mut usize, dir: i32, step: usize) -> bool {
    let next = match (dir < 0, *v) {
        (true, n) if n <= step => n.saturating_sub(1),
        (true, n) => n - step,
        (false, n) if n < step => n + 1,
        (false, n) => n.saturating_add(step),
    };
    let changed = next != *v;
    *v = next;
    changed
}

/// The next (or previous) of `all`, wrapping around.
fn cycle<T: Copy + PartialEq>(v: &mut T, all: &[T], dir: i32) -> bool {
    let n = all.len();
    let Some(i) = all.iter().position(|a| a == v) else {
        return false;
    };
    let next = if dir < 0 {
        (i + n - 1) % n
    } else {
        (i + 1) % n
    };
    let changed = next != i;
    if let Some(a) = all.get(next) {
        *v = *a;
    }
    changed
}

fn toggle(v: &mut bool) -> bool {
    *v = !*v;
    true
}

fn number(v: f64) -> String {
    format!("{v}")
}

fn on_off(v: bool) -> String {
    if v { "on" } else { "off" }.to_string()
}

fn fine(_: &Map) -> Result<(), String> {
    Ok(())
}

fn ps_ok(m: &Map) -> Result<(), String> {
    m.planner.ps.validate()
}

fn ga_ok(m: &Map) -> Result<(), String> {
    m.planner.ga.validate()
}

fn pso_ok(m: &Map) -> Result<(), String> {
    m.planner.pso.validate()
}

const RESTART_FROM: [RestartFrom; 4] = [
    RestartFrom::Random,
    RestartFrom::Best,
    RestartFrom::Alternate,
    RestartFrom::Relink,
];
const ENCODINGS: [Encoding; 3] = [Encoding::Binary, Encoding::Gray, Encoding::Real];
const SELECTIONS: [Selection; 2] = [Selection::StochasticUniform, Selection::Tournament];

/// The rows, in panel order.
pub const PARAMS: &[Param] = &[
    Param {
        key: "alpha",
        help: "weight of path length (eq. 1)",
        show: |m| number(m.objective.alpha),
        step: |m, d| weight(&mut m.objective.alpha, d, 0.1),
        check: fine,
    },
    Param {
        key: "beta",
        help: "weight of smoothness (eq. 1)",
        show: |m| number(m.objective.beta),
        step: |m, d| weight(&mut m.objective.beta, d, 0.1),
        check: fine,
    },
    Param {
        key: "gamma",
        help: "weight of the safety term (eq. 2)",
        show: |m| number(m.objective.gamma),
        step: |m, d| weight(&mut m.objective.gamma, d, 1.0),
        check: fine,
    },
    Param {
        key: "c",
        help: "the constant C of eq. 2",
        show: |m| number(m.objective.c),
        step: |m, d| weight(&mut m.objective.c, d, 0.1),
        check: fine,
    },
    Param {
        key: "k",
        help: "safety margin: clearance below k adds gamma*C",
        show: |m| number(m.objective.k),
        step: |m, d| weight(&mut m.objective.k, d, 0.05),
        check: fine,
    },
    Param {
        key: "penalty",
        help: "added to infeasible paths (eq. 3)",
        show: |m| number(m.objective.penalty),
        step: |m, d| weight(&mut m.objective.penalty, d, 100.0),
        check: fine,
    },
    Param {
        key: "smoothness",
        help: "heading (eq. 5, the paper) or turn angle",
        show: |m| m.objective.smoothness.to_string(),
        step: |m, _| {
            m.objective.smoothness = match m.objective.smoothness {
                Smoothness::Heading => Smoothness::Turn,
                Smoothness::Turn => Smoothness::Heading,
            };
            true
        },
        check: fine,
    },
    Param {
        key: "waypoints",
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
        check: fine,
    },
    Param {
        key: "mode",
        help: "cell: waypoints snap to cell centres; continuous",
        show: |m| m.planner.mode.to_string(),
        step: |m, _| {
            m.planner.mode = match m.planner.mode {
                Mode::Cell => Mode::Continuous,
                Mode::Continuous => Mode::Cell,
            };
            true
        },
        check: fine,
    },
    Param {
        key: "ranking",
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
        check: fine,
    },
    Param {
        key: "ps.restarts",
        help: "extra local searches after the first; the best is kept",
        show: |m| m.planner.ps.restarts.to_string(),
        step: |m, d| count(&mut m.planner.ps.restarts, d, 1),
        check: ps_ok,
    },
    Param {
        key: "ps.complete_poll",
        help: "poll every point and take the best, else the first better",
        show: |m| on_off(m.planner.ps.complete_poll),
        step: |m, _| toggle(&mut m.planner.ps.complete_poll),
        check: ps_ok,
    },
    Param {
        key: "ps.restart_from",
        help: "random points, the best perturbed, alternate, or relink",
        show: |m| {
            match m.planner.ps.restart_from {
                RestartFrom::Random => "random",
                RestartFrom::Best => "best",
                RestartFrom::Alternate => "alternate",
                RestartFrom::Relink => "relink",
            }
            .to_string()
        },
        step: |m, d| cycle(&mut m.planner.ps.restart_from, &RESTART_FROM, d),
        check: ps_ok,
    },
    Param {
        key: "ps.perturb",
        help: "coordinates redrawn per restart from the best",
        show: |m| m.planner.ps.perturb.to_string(),
        step: |m, d| count(&mut m.planner.ps.perturb, d, 1),
        check: ps_ok,
    },
    Param {
        key: "ps.polish_radius",
        help: "cells of the descent after each local search; 0 = off",
        show: |m| m.planner.ps.polish_radius.to_string(),
        step: |m, d| count(&mut m.planner.ps.polish_radius, d, 1),
        check: ps_ok,
    },
    Param {
        key: "ps.window",
        help: "cells of the window move ending each polish; 0 = off",
        show: |m| m.planner.ps.window.to_string(),
        step: |m, d| count(&mut m.planner.ps.window, d, 1),
        check: ps_ok,
    },
    Param {
        key: "ps.links_start",
        help: "start from a fewest-segments path when there is no warm start",
        show: |m| on_off(m.planner.ps.links_start),
        step: |m, _| toggle(&mut m.planner.ps.links_start),
        check: ps_ok,
    },
    Param {
        key: "ps.cells_first",
        help: "search cell centres first, then refine (continuous mode)",
        show: |m| on_off(m.planner.ps.cells_first),
        step: |m, _| toggle(&mut m.planner.ps.cells_first),
        check: ps_ok,
    },
    Param {
        key: "ga.population",
        help: "individuals per generation",
        show: |m| m.planner.ga.population.to_string(),
        step: |m, d| count(&mut m.planner.ga.population, d, 10),
        check: ga_ok,
    },
    Param {
        key: "ga.generations",
        help: "most generations",
        show: |m| m.planner.ga.generations.to_string(),
        step: |m, d| count(&mut m.planner.ga.generations, d, 10),
        check: ga_ok,
    },
    Param {
        key: "ga.stall",
        help: "stop after this many generations without a better best",
        show: |m| m.planner.ga.stall.to_string(),
        step: |m, d| count(&mut m.planner.ga.stall, d, 5),
        check: ga_ok,
    },
    Param {
        key: "ga.encoding",
        help: "binary (the paper), gray, or real (SBX, an extension)",
        show: |m| {
            match m.planner.ga.encoding {
                Encoding::Binary => "binary",
                Encoding::Gray => "gray",
                Encoding::Real => "real",
            }
            .to_string()
        },
        step: |m, d| cycle(&mut m.planner.ga.encoding, &ENCODINGS, d),
        check: ga_ok,
    },
    Param {
        key: "ga.bits",
        help: "bits per coordinate (binary and gray)",
        show: |m| m.planner.ga.bits.to_string(),
        step: |m, d| {
            let next = m.planner.ga.bits.saturating_add_signed(d);
            let changed = next != m.planner.ga.bits;
            m.planner.ga.bits = next;
            changed
        },
        check: ga_ok,
    },
    Param {
        key: "ga.selection",
        help: "stochastic uniform (MATLAB's) or tournament",
        show: |m| {
            match m.planner.ga.selection {
                Selection::StochasticUniform => "stoch-unif",
                Selection::Tournament => "tournament",
            }
            .to_string()
        },
        step: |m, d| cycle(&mut m.planner.ga.selection, &SELECTIONS, d),
        check: ga_ok,
    },
    Param {
        key: "ga.tournament",
        help: "tournament size (selection = tournament)",
        show: |m| m.planner.ga.tournament.to_string(),
        step: |m, d| count(&mut m.planner.ga.tournament, d, 1),
        check: ga_ok,
    },
    Param {
        key: "ga.crossover_fraction",
        help: "share of the non-elite children made by crossover",
        show: |m| number(m.planner.ga.crossover_fraction),
        step: |m, d| real(&mut m.planner.ga.crossover_fraction, d, 0.05),
        check: ga_ok,
    },
    Param {
        key: "ga.elite_fraction",
        help: "share of the population kept unchanged",
        show: |m| number(m.planner.ga.elite_fraction),
        step: |m, d| real(&mut m.planner.ga.elite_fraction, d, 0.05),
        check: ga_ok,
    },
    Param {
        key: "ga.mutation_rate",
        help: "chance to flip a bit (mutate a gene); auto = 1/length",
        show: |m| {
            let v = m.planner.ga.mutation_rate;
            if v == 0.0 {
                "auto".to_string()
            } else {
                number(v)
            }
        },
        step: |m, d| real(&mut m.planner.ga.mutation_rate, d, 0.01),
        check: ga_ok,
    },
    Param {
        key: "ga.mutate_crossover_children",
        help: "also mutate crossover children (classic GA; MATLAB: off)",
        show: |m| on_off(m.planner.ga.mutate_crossover_children),
        step: |m, _| toggle(&mut m.planner.ga.mutate_crossover_children),
        check: ga_ok,
    },
    Param {
        key: "ga.local_search",
        help: "children given a descent per generation; 0 = plain GA",
        show: |m| m.planner.ga.local_search.to_string(),
        step: |m, d| count(&mut m.planner.ga.local_search, d, 1),
        check: ga_ok,
    },
    Param {
        key: "ga.local_radius",
        help: "cells a waypoint moves in one step of the descent",
        show: |m| m.planner.ga.local_radius.to_string(),
        step: |m, d| count(&mut m.planner.ga.local_radius, d, 1),
        check: ga_ok,
    },
    Param {
        key: "ga.polish",
        help: "descend from each new best, moving waypoints anywhere",
        show: |m| on_off(m.planner.ga.polish),
        step: |m, _| toggle(&mut m.planner.ga.polish),
        check: ga_ok,
    },
    Param {
        key: "ga.window",
        help: "cells of the window move ending each polish; 0 = off",
        show: |m| m.planner.ga.window.to_string(),
        step: |m, d| count(&mut m.planner.ga.window, d, 1),
        check: ga_ok,
    },
    Param {
        key: "ga.links_start",
        help: "start from a fewest-segments path when there is no warm start",
        show: |m| on_off(m.planner.ga.links_start),
        step: |m, _| toggle(&mut m.planner.ga.links_start),
        check: ga_ok,
    },
    Param {
        key: "ga.cells_first",
        help: "search cell centres first, then refine (continuous mode)",
        show: |m| on_off(m.planner.ga.cells_first),
        step: |m, _| toggle(&mut m.planner.ga.cells_first),
        check: ga_ok,
    },
    Param {
        key: "pso.swarm",
        help: "particles",
        show: |m| m.planner.pso.swarm.to_string(),
        step: |m, d| count(&mut m.planner.pso.swarm, d, 5),
        check: pso_ok,
    },
    Param {
        key: "pso.iterations",
        help: "most iterations",
        show: |m| m.planner.pso.iterations.to_string(),
        step: |m, d| count(&mut m.planner.pso.iterations, d, 10),
        check: pso_ok,
    },
    Param {
        key: "pso.stall",
        help: "stop after this many iterations without a better best",
        show: |m| m.planner.pso.stall.to_string(),
        step: |m, d| count(&mut m.planner.pso.stall, d, 5),
        check: pso_ok,
    },
    Param {
        key: "pso.restarts",
        help: "scatter a stalled swarm again this often (an extension)",
        show: |m| m.planner.pso.restarts.to_string(),
        step: |m, d| count(&mut m.planner.pso.restarts, d, 1),
        check: pso_ok,
    },
    Param {
        key: "pso.inertia",
        help: "inertia weight (eq. 6)",
        show: |m| number(m.planner.pso.inertia),
        step: |m, d| real(&mut m.planner.pso.inertia, d, 0.05),
        check: pso_ok,
    },
    Param {
        key: "pso.c1",
        help: "cognitive weight: towards the particle's own best (eq. 6)",
        show: |m| number(m.planner.pso.c1),
        step: |m, d| real(&mut m.planner.pso.c1, d, 0.1),
        check: pso_ok,
    },
    Param {
        key: "pso.c2",
        help: "social weight: towards the swarm's best (eq. 6)",
        show: |m| number(m.planner.pso.c2),
        step: |m, d| real(&mut m.planner.pso.c2, d, 0.1),
        check: pso_ok,
    },
    Param {
        key: "pso.velocity_clamp",
        help: "largest speed per coordinate, as a share of its range",
        show: |m| number(m.planner.pso.velocity_clamp),
        step: |m, d| real(&mut m.planner.pso.velocity_clamp, d, 0.05),
        check: pso_ok,
    },
    Param {
        key: "pso.local_search",
        help: "particles given a descent per iteration; 0 = plain PSO",
        show: |m| m.planner.pso.local_search.to_string(),
        step: |m, d| count(&mut m.planner.pso.local_search, d, 1),
        check: pso_ok,
    },
    Param {
        key: "pso.local_radius",
        help: "cells a waypoint moves in one step of the descent",
        show: |m| m.planner.pso.local_radius.to_string(),
        step: |m, d| count(&mut m.planner.pso.local_radius, d, 1),
        check: pso_ok,
    },
    Param {
        key: "pso.polish",
        help: "descend from each new best, moving waypoints anywhere",
        show: |m| on_off(m.planner.pso.polish),
        step: |m, _| toggle(&mut m.planner.pso.polish),
        check: pso_ok,
    },
    Param {
        key: "pso.window",
        help: "cells of the window move ending each polish; 0 = off",
        show: |m| m.planner.pso.window.to_string(),
        step: |m, d| count(&mut m.planner.pso.window, d, 1),
        check: pso_ok,
    },
    Param {
        key: "pso.links_start",
        help: "start from a fewest-segments path when there is no warm start",
        show: |m| on_off(m.planner.pso.links_start),
        step: |m, _| toggle(&mut m.planner.pso.links_start),
        check: pso_ok,
    },
    Param {
        key: "pso.cells_first",
        help: "search cell centres first, then refine (continuous mode)",
        show: |m| on_off(m.planner.pso.cells_first),
        step: |m, _| toggle(&mut m.planner.pso.cells_first),
        check: pso_ok,
    },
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
            assert!((p.step)(&mut m, 1), "{} did not step", p.key);
            assert_ne!((p.show)(&m), before, "{}", p.key);
            (p.step)(&mut m, -1);
            assert_eq!((p.show)(&m), before, "{}", p.key);
        }
    }

    #[test]
    fn every_row_accepts_the_builtin_maps() {
        for (name, _) in evopath_engine::map::BUILTIN {
            let Some(m) = Map::builtin(name) else {
                panic!("no built-in map {name}");
            };
            for p in PARAMS {
                assert_eq!((p.check)(&m), Ok(()), "{name}: {}", p.key);
            }
        }
    }

    #[test]
    fn every_row_is_a_map_file_setting_and_steps_as_set_would() {
        for p in PARAMS {
            let m = Map::initial();
            assert!(m.setting(p.key).is_some(), "{} is no setting", p.key);
            for dir in [1, -1] {
                let mut stepped = m.clone();
                if !(p.step)(&mut stepped, dir) || (p.check)(&stepped).is_err() {
                    continue;
                }
                // The same change through the one settings path.
                let value = stepped.setting(p.key).unwrap_or_default();
                let set = m.with_setting(p.key, &value);
                assert_eq!(set.as_ref().ok(), Some(&stepped), "{} = {value}", p.key);
            }
        }
    }

    fn row(label: &str) -> &'static Param {
        match PARAMS.iter().find(|p| p.key == label) {
            Some(p) => p,
            None => panic!("no row {label}"),
        }
    }

    #[test]
    fn solver_rows_are_checked_by_the_settings_validate() {
        let p = row("ga.population");
        let mut m = Map::initial();
        while m.planner.ga.population > 0 {
            (p.step)(&mut m, -1);
        }
        let refused = (p.check)(&m);
        assert!(
            refused.as_ref().is_err_and(|e| e.contains("population")),
            "{refused:?}"
        );
        let p = row("pso.inertia");
        let mut m = Map::initial();
        for _ in 0..100 {
            (p.step)(&mut m, 1);
        }
        assert!((p.check)(&m).is_err());
    }

    #[test]
    fn steps_print_as_typed() {
        let mut m = Map::initial();
        m.objective.alpha = 1.0;
        (row("alpha").step)(&mut m, 1);
        assert_eq!((row("alpha").show)(&m), "1.1");
        m.planner.pso.c1 = 0.2;
        (row("pso.c1").step)(&mut m, 1);
        assert_eq!((row("pso.c1").show)(&m), "0.3");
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
