//! The parameters panel's table: one row a setting, with how to show it,
//! how to step it and how to check the result. Solver settings are rows like
//! any other: add a line here; the extensions the solvers share come from
//! the engine's one definition of them.
//!
//! Longer than most files here (about 600 lines) because it is the table
//! itself, a row a setting, with the tests that hold every row to the map
//! file's own reading of its key; split, a row would lose its neighbours.

use std::sync::OnceLock;

use evopath_engine::map::{MAX_WAYPOINTS, Map, Mode, Smoothness};
use evopath_engine::solver::Ranking;
use evopath_engine::solver::extensions::{Field, Slot, Value};
use evopath_engine::solver::pattern_search::RestartFrom;
use evopath_engine::solver::{Algorithm, EXTENSIONS};
use evopath_engine::solver::{Encoding, Selection};

/// One adjustable setting of the map.
pub struct Param {
    /// The setting's map-file key, as `--set` and map files name it.
    pub key: &'static str,
    pub help: &'static str,
    pub access: Access,
}

/// How a row reads and changes its setting.
pub enum Access {
    /// A setting of its own.
    Own {
        show: fn(&Map) -> String,
        /// Step the value by `dir` (-1 or +1); false if nothing changed.
        step: fn(&mut Map, i32) -> bool,
        /// Whether the stepped map is acceptable: the solver settings' own
        /// `validate()`, so the panel refuses what a map file would refuse.
        check: fn(&Map) -> Result<(), String>,
    },
    /// An extension a solver shares with the others (the engine's
    /// [`EXTENSIONS`]: the one definition of its key, help and range).
    Extension(Algorithm, Field),
}

impl Param {
    /// The setting's value as the panel shows it.
    pub fn show(&self, m: &Map) -> String {
        match &self.access {
            Access::Own { show, .. } => show(m),
            Access::Extension(a, f) => match m.planner.solver(*a).extension(*f) {
                Some(Value::Count(n)) => n.to_string(),
                Some(Value::Switch(b)) => on_off(b),
                None => "-".into(),
            },
        }
    }

    /// Step the value by `dir` (-1 or +1); false if nothing changed.
    pub fn step(&self, m: &mut Map, dir: i32) -> bool {
        match &self.access {
            Access::Own { step, .. } => step(m, dir),
            Access::Extension(a, f) => match m.planner.solver_mut(*a).extension_mut(*f) {
                Some(Slot::Count(v)) => count(v, dir, 1),
                Some(Slot::Switch(v)) => toggle(v),
                None => false,
            },
        }
    }

    /// Whether the map is acceptable with this row's value.
    pub fn check(&self, m: &Map) -> Result<(), String> {
        match &self.access {
            Access::Own { check, .. } => check(m),
            Access::Extension(Algorithm::Ps, _) => ps_ok(m),
            Access::Extension(Algorithm::Ga, _) => ga_ok(m),
            Access::Extension(Algorithm::Pso, _) => pso_ok(m),
        }
    }
}

/// Every row, in panel order: the objective and planner settings, then
/// for each solver its own settings and its extensions (from the engine's
/// [`EXTENSIONS`]).
pub fn params() -> &'static [Param] {
    static ROWS: OnceLock<Vec<Param>> = OnceLock::new();
    ROWS.get_or_init(|| {
        let solver_of = |key: &str| {
            Algorithm::ALL
                .into_iter()
                .find(|a| key.starts_with(&format!("{}.", a.name())))
        };
        let mut rows: Vec<Param> = Vec::new();
        for p in OWN.iter().filter(|p| solver_of(p.key).is_none()) {
            rows.push(p.copy());
        }
        for a in Algorithm::ALL {
            for p in OWN.iter().filter(|p| solver_of(p.key) == Some(a)) {
                rows.push(p.copy());
            }
            for e in EXTENSIONS.iter().filter(|e| e.solvers.contains(&a)) {
                // The keys live as long as the program: made once.
                let key: &'static str =
                    Box::leak(format!("{}.{}", a.name(), e.key).into_boxed_str());
                rows.push(Param {
                    key,
                    help: e.short,
                    access: Access::Extension(a, e.field),
                });
            }
        }
        rows
    })
}

impl Param {
    fn copy(&self) -> Param {
        Param {
            key: self.key,
            help: self.help,
            access: match &self.access {
                Access::Own { show, step, check } => Access::Own {
                    show: *show,
                    step: *step,
                    check: *check,
                },
                Access::Extension(a, f) => Access::Extension(*a, *f),
            },
        }
    }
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
    m.planner.ps.validate().map_err(|e| e.to_string())
}

fn ga_ok(m: &Map) -> Result<(), String> {
    m.planner.ga.validate().map_err(|e| e.to_string())
}

fn pso_ok(m: &Map) -> Result<(), String> {
    m.planner.pso.validate().map_err(|e| e.to_string())
}

const RESTART_FROM: [RestartFrom; 4] = [
    RestartFrom::Random,
    RestartFrom::Best,
    RestartFrom::Alternate,
    RestartFrom::Relink,
];
const ENCODINGS: [Encoding; 3] = [Encoding::Binary, Encoding::Gray, Encoding::Real];
const SELECTIONS: [Selection; 2] = [Selection::StochasticUniform, Selection::Tournament];

/// The rows of the settings that are not extensions, in panel order (see
/// [`params`]).
const OWN: &[Param] = &[
    Param {
        key: "alpha",
        help: "weight of path length (eq. 1)",
        access: Access::Own {
            show: |m| number(m.objective.alpha),
            step: |m, d| weight(&mut m.objective.alpha, d, 0.1),
            check: fine,
        },
    },
    Param {
        key: "beta",
        help: "weight of smoothness (eq. 1)",
        access: Access::Own {
            show: |m| number(m.objective.beta),
            step: |m, d| weight(&mut m.objective.beta, d, 0.1),
            check: fine,
        },
    },
    Param {
        key: "gamma",
        help: "weight of the safety term (eq. 2)",
        access: Access::Own {
            show: |m| number(m.objective.gamma),
            step: |m, d| weight(&mut m.objective.gamma, d, 1.0),
            check: fine,
        },
    },
    Param {
        key: "c",
        help: "the constant C of eq. 2",
        access: Access::Own {
            show: |m| number(m.objective.c),
            step: |m, d| weight(&mut m.objective.c, d, 0.1),
            check: fine,
        },
    },
    Param {
        key: "k",
        help: "safety margin: clearance below k adds gamma*C",
        access: Access::Own {
            show: |m| number(m.objective.k),
            step: |m, d| weight(&mut m.objective.k, d, 0.05),
            check: fine,
        },
    },
    Param {
        key: "penalty",
        help: "added to infeasible paths (eq. 3)",
        access: Access::Own {
            show: |m| number(m.objective.penalty),
            step: |m, d| weight(&mut m.objective.penalty, d, 100.0),
            check: fine,
        },
    },
    Param {
        key: "smoothness",
        help: "heading (eq. 5, the paper) or turn angle",
        access: Access::Own {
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
    },
    Param {
        key: "waypoints",
        help: "intermediate points (n = m + 2), or auto below 1",
        access: Access::Own {
            show: |m| {
                if m.planner.waypoints_auto {
                    "auto".into()
                } else {
                    m.planner.waypoints.to_string()
                }
            },
            step: |m, d| {
                let p = &mut m.planner;
                if p.waypoints_auto {
                    // Up from auto: a fixed m again.
                    p.waypoints_auto = d < 0;
                    return !p.waypoints_auto;
                }
                if p.waypoints == 1 && d < 0 {
                    p.waypoints_auto = true;
                    return true;
                }
                let next = p
                    .waypoints
                    .saturating_add_signed(d as isize)
                    .clamp(1, MAX_WAYPOINTS);
                let changed = next != p.waypoints;
                p.waypoints = next;
                changed
            },
            check: fine,
        },
    },
    Param {
        key: "mode",
        help: "cell: waypoints snap to cell centres; continuous",
        access: Access::Own {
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
    },
    Param {
        key: "ranking",
        help: "guided (feasible first) or literal (the paper's objective)",
        access: Access::Own {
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
    },
    Param {
        key: "ps.restarts",
        help: "extra local searches after the first; the best is kept",
        access: Access::Own {
            show: |m| m.planner.ps.restarts.to_string(),
            step: |m, d| count(&mut m.planner.ps.restarts, d, 1),
            check: ps_ok,
        },
    },
    Param {
        key: "ps.complete_poll",
        help: "poll every point and take the best, else the first better",
        access: Access::Own {
            show: |m| on_off(m.planner.ps.complete_poll),
            step: |m, _| toggle(&mut m.planner.ps.complete_poll),
            check: ps_ok,
        },
    },
    Param {
        key: "ps.restart_from",
        help: "random points, the best perturbed, alternate, or relink",
        access: Access::Own {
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
    },
    Param {
        key: "ga.population",
        help: "individuals per generation",
        access: Access::Own {
            show: |m| m.planner.ga.population.to_string(),
            step: |m, d| count(&mut m.planner.ga.population, d, 10),
            check: ga_ok,
        },
    },
    Param {
        key: "ga.generations",
        help: "most generations",
        access: Access::Own {
            show: |m| m.planner.ga.generations.to_string(),
            step: |m, d| count(&mut m.planner.ga.generations, d, 10),
            check: ga_ok,
        },
    },
    Param {
        key: "ga.stall",
        help: "stop after this many generations without a better best",
        access: Access::Own {
            show: |m| m.planner.ga.stall.to_string(),
            step: |m, d| count(&mut m.planner.ga.stall, d, 5),
            check: ga_ok,
        },
    },
    Param {
        key: "ga.encoding",
        help: "binary (the paper), gray, or real (SBX, an extension)",
        access: Access::Own {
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
    },
    Param {
        key: "ga.bits",
        help: "bits per coordinate (binary and gray)",
        access: Access::Own {
            show: |m| m.planner.ga.bits.to_string(),
            step: |m, d| {
                let next = m.planner.ga.bits.saturating_add_signed(d);
                let changed = next != m.planner.ga.bits;
                m.planner.ga.bits = next;
                changed
            },
            check: ga_ok,
        },
    },
    Param {
        key: "ga.selection",
        help: "stochastic uniform (MATLAB's) or tournament",
        access: Access::Own {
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
    },
    Param {
        key: "ga.tournament",
        help: "tournament size (selection = tournament)",
        access: Access::Own {
            show: |m| m.planner.ga.tournament.to_string(),
            step: |m, d| count(&mut m.planner.ga.tournament, d, 1),
            check: ga_ok,
        },
    },
    Param {
        key: "ga.crossover_fraction",
        help: "share of the non-elite children made by crossover",
        access: Access::Own {
            show: |m| number(m.planner.ga.crossover_fraction),
            step: |m, d| real(&mut m.planner.ga.crossover_fraction, d, 0.05),
            check: ga_ok,
        },
    },
    Param {
        key: "ga.elite_fraction",
        help: "share of the population kept unchanged",
        access: Access::Own {
            show: |m| number(m.planner.ga.elite_fraction),
            step: |m, d| real(&mut m.planner.ga.elite_fraction, d, 0.05),
            check: ga_ok,
        },
    },
    Param {
        key: "ga.mutation_rate",
        help: "chance to flip a bit (mutate a gene); auto = 1/length",
        access: Access::Own {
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
    },
    Param {
        key: "ga.mutate_crossover_children",
        help: "also mutate crossover children (classic GA; MATLAB: off)",
        access: Access::Own {
            show: |m| on_off(m.planner.ga.mutate_crossover_children),
            step: |m, _| toggle(&mut m.planner.ga.mutate_crossover_children),
            check: ga_ok,
        },
    },
    Param {
        key: "pso.swarm",
        help: "particles",
        access: Access::Own {
            show: |m| m.planner.pso.swarm.to_string(),
            step: |m, d| count(&mut m.planner.pso.swarm, d, 5),
            check: pso_ok,
        },
    },
    Param {
        key: "pso.iterations",
        help: "most iterations",
        access: Access::Own {
            show: |m| m.planner.pso.iterations.to_string(),
            step: |m, d| count(&mut m.planner.pso.iterations, d, 10),
            check: pso_ok,
        },
    },
    Param {
        key: "pso.stall",
        help: "stop after this many iterations without a better best",
        access: Access::Own {
            show: |m| m.planner.pso.stall.to_string(),
            step: |m, d| count(&mut m.planner.pso.stall, d, 5),
            check: pso_ok,
        },
    },
    Param {
        key: "pso.restarts",
        help: "scatter a stalled swarm again this often (an extension)",
        access: Access::Own {
            show: |m| m.planner.pso.restarts.to_string(),
            step: |m, d| count(&mut m.planner.pso.restarts, d, 1),
            check: pso_ok,
        },
    },
    Param {
        key: "pso.inertia",
        help: "inertia weight (eq. 6)",
        access: Access::Own {
            show: |m| number(m.planner.pso.inertia),
            step: |m, d| real(&mut m.planner.pso.inertia, d, 0.05),
            check: pso_ok,
        },
    },
    Param {
        key: "pso.c1",
        help: "cognitive weight: towards the particle's own best (eq. 6)",
        access: Access::Own {
            show: |m| number(m.planner.pso.c1),
            step: |m, d| real(&mut m.planner.pso.c1, d, 0.1),
            check: pso_ok,
        },
    },
    Param {
        key: "pso.c2",
        help: "social weight: towards the swarm's best (eq. 6)",
        access: Access::Own {
            show: |m| number(m.planner.pso.c2),
            step: |m, d| real(&mut m.planner.pso.c2, d, 0.1),
            check: pso_ok,
        },
    },
    Param {
        key: "pso.velocity_clamp",
        help: "largest speed per coordinate, as a share of its range",
        access: Access::Own {
            show: |m| number(m.planner.pso.velocity_clamp),
            step: |m, d| real(&mut m.planner.pso.velocity_clamp, d, 0.05),
            check: pso_ok,
        },
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_row_steps_and_steps_back() {
        for p in params() {
            let mut m = Map::initial();
            let before = p.show(&m);
            // Waypoints at 3 and weights above 0 can go either way.
            assert!(p.step(&mut m, 1), "{} did not step", p.key);
            assert_ne!(p.show(&m), before, "{}", p.key);
            p.step(&mut m, -1);
            assert_eq!(p.show(&m), before, "{}", p.key);
        }
    }

    #[test]
    fn every_row_accepts_the_builtin_maps() {
        for (name, _) in evopath_engine::map::BUILTIN {
            let Some(m) = Map::builtin(name) else {
                panic!("no built-in map {name}");
            };
            for p in params() {
                assert_eq!(p.check(&m), Ok(()), "{name}: {}", p.key);
            }
        }
    }

    #[test]
    fn every_row_is_a_map_file_setting_and_steps_as_set_would() {
        for p in params() {
            let m = Map::initial();
            assert!(m.setting(p.key).is_some(), "{} is no setting", p.key);
            for dir in [1, -1] {
                let mut stepped = m.clone();
                if !p.step(&mut stepped, dir) || p.check(&stepped).is_err() {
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
        match params().iter().find(|p| p.key == label) {
            Some(p) => p,
            None => panic!("no row {label}"),
        }
    }

    #[test]
    fn solver_rows_are_checked_by_the_settings_validate() {
        let p = row("ga.population");
        let mut m = Map::initial();
        while m.planner.ga.population > 0 {
            p.step(&mut m, -1);
        }
        let refused = p.check(&m);
        assert!(
            refused.as_ref().is_err_and(|e| e.contains("population")),
            "{refused:?}"
        );
        let p = row("pso.inertia");
        let mut m = Map::initial();
        for _ in 0..100 {
            p.step(&mut m, 1);
        }
        assert!(p.check(&m).is_err());
    }

    #[test]
    fn steps_print_as_typed() {
        let mut m = Map::initial();
        m.objective.alpha = 1.0;
        row("alpha").step(&mut m, 1);
        assert_eq!(row("alpha").show(&m), "1.1");
        m.planner.pso.c1 = 0.2;
        row("pso.c1").step(&mut m, 1);
        assert_eq!(row("pso.c1").show(&m), "0.3");
    }

    #[test]
    fn weights_stop_at_zero() {
        let mut m = Map::initial();
        for _ in 0..100 {
            params()[0].step(&mut m, -1);
        }
        assert_eq!(m.objective.alpha, 0.0);
    }
}
