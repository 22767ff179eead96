//! The extensions the solvers share, none of them in the paper (`--plain`
//! turns them off): each defined once, with its key, its meaning, its
//! range and its plain value. The solvers' settings embed them
//! ([`Extensions`] in all three, [`GlobalExtensions`] in the GA and PSO),
//! the map file reads and writes them in each solver's table, and the
//! parameters panel and the settings table of docs/model.md are made from
//! [`EXTENSIONS`].

use serde::{Deserialize, Serialize};

use super::Algorithm;
use crate::number::{SettingError, check_count};

// Each setting's meaning, written once: the doc of its field and its entry
// in [`EXTENSIONS`] both come from here.
macro_rules! doc_polish {
    () => {
        "After each local search (PS) or when the memetic step finds a new best (GA, PSO), a variable neighbourhood descent: one waypoint moved by up to `local_radius` cells, and when that finds nothing one waypoint put at any cell, ending with the window move. The GPS search step on the cell mesh: cell mode, maps up to 1024 cells."
    };
}
macro_rules! doc_local_radius {
    () => {
        "Reach of the local descents (the polish, and the memetic step of the GA and PSO), in cells per coordinate."
    };
}
macro_rules! doc_window {
    () => {
        "Reach of the window move that ends each polish: every waypoint at once within this many cells, the best feasible point of that window by dynamic programming over the waypoints. Only with the heading smoothness (whose terms but safety are sums over segments). 0 turns it off."
    };
}
macro_rules! doc_links_start {
    () => {
        "Without a warm start, start from a path with the fewest segments that cross no obstacle (a breadth-first search over the segments between free cell centres), when it fits in m waypoints: PS's initial point, the GA's first individual, PSO's first particle. Maps of at most 1024 cells."
    };
}
macro_rules! doc_cells_first {
    () => {
        "In continuous mode, search the cell centres first (as in cell mode, with the local descents), then refine the best over the continuous coordinates with a pattern search on a shrinking mesh. No effect in cell mode."
    };
}
macro_rules! doc_restart_perturb {
    () => {
        "Coordinates redrawn at random from the best point when a restart (PS), a re-seeding (GA) or a re-scattering (PSO) starts from it: an iterated local search. 0 restarts from random points only (PS keeps its `restart_from` choice)."
    };
}
macro_rules! doc_local_search {
    () => {
        "Members improved by a local descent each iteration (the GA's new children drawn at random, PSO's particles at their personal best, the best first), written back: a memetic GA or PSO. Cell mode with the heading smoothness, maps up to 1024 cells. 0 is the plain algorithm."
    };
}
macro_rules! doc_hybrid {
    () => {
        "When the global search ends, run one pattern search (the map's `[planner.ps]` settings without restarts) from its best point: MATLAB's `HybridFcn = @patternsearch`."
    };
}

/// The extensions of all three solvers. Each solver has its own defaults
/// of them (a map file's table is read over the solver's defaults).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Extensions {
    #[doc = doc_polish!()]
    pub polish: bool,
    #[doc = doc_local_radius!()]
    pub local_radius: usize,
    #[doc = doc_window!()]
    pub window: usize,
    #[doc = doc_links_start!()]
    pub links_start: bool,
    #[doc = doc_cells_first!()]
    pub cells_first: bool,
    #[doc = doc_restart_perturb!()]
    pub restart_perturb: usize,
}

impl Extensions {
    /// These extensions with every one off that `--plain` turns off (the
    /// reaches and the perturbation stay: they do nothing then).
    pub fn plain(self) -> Self {
        Extensions {
            polish: false,
            window: 0,
            links_start: false,
            cells_first: false,
            ..self
        }
    }

    /// Checks every value against [`EXTENSIONS`]; the error names the bad
    /// one.
    pub fn validate(&self) -> Result<(), SettingError> {
        check(Field::LocalRadius, self.local_radius)?;
        check(Field::Window, self.window)?;
        check(Field::RestartPerturb, self.restart_perturb)
    }
}

/// The extensions of the population-based solvers (GA and PSO).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GlobalExtensions {
    #[doc = doc_local_search!()]
    pub local_search: usize,
    #[doc = doc_hybrid!()]
    pub hybrid: bool,
}

impl GlobalExtensions {
    /// These extensions as `--plain` has them: no memetic step, no hybrid.
    pub fn plain(self) -> Self {
        GlobalExtensions {
            local_search: 0,
            hybrid: false,
        }
    }
}

/// Which extension a setting is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    Polish,
    LocalRadius,
    Window,
    LinksStart,
    CellsFirst,
    RestartPerturb,
    LocalSearch,
    Hybrid,
}

/// What values a setting takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A whole number in `lo..=hi`.
    Count { lo: usize, hi: usize },
    /// On or off.
    Switch,
}

/// One extension setting: what every place that shows or reads it uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extension {
    pub field: Field,
    /// The key in a solver's table (`[planner.ga] window = 3`).
    pub key: &'static str,
    /// What it does, in full (the docs).
    pub doc: &'static str,
    /// What it does, in a line (the parameters panel).
    pub short: &'static str,
    pub kind: Kind,
    /// The solvers that have it.
    pub solvers: &'static [Algorithm],
}

const ALL: &[Algorithm] = &Algorithm::ALL;
const GLOBAL: &[Algorithm] = &[Algorithm::Ga, Algorithm::Pso];

/// Every extension setting, in the order of the panel and the docs.
pub const EXTENSIONS: [Extension; 8] = [
    Extension {
        field: Field::LocalSearch,
        key: "local_search",
        doc: doc_local_search!(),
        short: "members improved by a descent each iteration; 0 = plain",
        kind: Kind::Count { lo: 0, hi: 100_000 },
        solvers: GLOBAL,
    },
    Extension {
        field: Field::LocalRadius,
        key: "local_radius",
        doc: doc_local_radius!(),
        short: "reach of the descents, in cells",
        kind: Kind::Count { lo: 1, hi: 10 },
        solvers: ALL,
    },
    Extension {
        field: Field::Polish,
        key: "polish",
        doc: doc_polish!(),
        short: "descent with anywhere moves after a new best",
        kind: Kind::Switch,
        solvers: ALL,
    },
    Extension {
        field: Field::Window,
        key: "window",
        doc: doc_window!(),
        short: "cells of the window move ending each polish; 0 = off",
        kind: Kind::Count { lo: 0, hi: 10 },
        solvers: ALL,
    },
    Extension {
        field: Field::LinksStart,
        key: "links_start",
        doc: doc_links_start!(),
        short: "start from a fewest-links path",
        kind: Kind::Switch,
        solvers: ALL,
    },
    Extension {
        field: Field::CellsFirst,
        key: "cells_first",
        doc: doc_cells_first!(),
        short: "continuous mode: search the cell centres first",
        kind: Kind::Switch,
        solvers: ALL,
    },
    Extension {
        field: Field::Hybrid,
        key: "hybrid",
        doc: doc_hybrid!(),
        short: "a pattern search after the global search",
        kind: Kind::Switch,
        solvers: GLOBAL,
    },
    Extension {
        field: Field::RestartPerturb,
        key: "restart_perturb",
        doc: doc_restart_perturb!(),
        short: "coordinates redrawn when restarting from the best",
        kind: Kind::Count {
            lo: 0,
            hi: 1_000_000,
        },
        solvers: ALL,
    },
];

impl Field {
    /// Its entry in [`EXTENSIONS`].
    pub fn extension(self) -> &'static Extension {
        EXTENSIONS
            .iter()
            .find(|e| e.field == self)
            .unwrap_or(&EXTENSIONS[0])
    }
}

/// `value` checked against the range of `field`, named by its key.
fn check(field: Field, value: usize) -> Result<(), SettingError> {
    let e = field.extension();
    match e.kind {
        Kind::Count { lo, hi } => check_count(e.key, value, lo, hi),
        Kind::Switch => Ok(()),
    }
}

/// A setting's value, to show or to change.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Value {
    Count(usize),
    Switch(bool),
}

/// A setting's place in a solver's settings, to change it.
#[derive(Debug, PartialEq, Eq)]
pub enum Slot<'a> {
    Count(&'a mut usize),
    Switch(&'a mut bool),
}

/// Where a solver's extensions are: every solver has [`Extensions`], the
/// GA and PSO [`GlobalExtensions`] too.
pub trait HasExtensions {
    fn extensions(&self) -> &Extensions;
    fn extensions_mut(&mut self) -> &mut Extensions;
    fn global(&self) -> Option<&GlobalExtensions> {
        None
    }
    fn global_mut(&mut self) -> Option<&mut GlobalExtensions> {
        None
    }

    /// The value of `field`, if this solver has it.
    fn extension(&self, field: Field) -> Option<Value> {
        let e = self.extensions();
        Some(match field {
            Field::Polish => Value::Switch(e.polish),
            Field::LocalRadius => Value::Count(e.local_radius),
            Field::Window => Value::Count(e.window),
            Field::LinksStart => Value::Switch(e.links_start),
            Field::CellsFirst => Value::Switch(e.cells_first),
            Field::RestartPerturb => Value::Count(e.restart_perturb),
            Field::LocalSearch => Value::Count(self.global()?.local_search),
            Field::Hybrid => Value::Switch(self.global()?.hybrid),
        })
    }

    /// The place of `field`, if this solver has it.
    fn extension_mut(&mut self, field: Field) -> Option<Slot<'_>> {
        if matches!(field, Field::LocalSearch | Field::Hybrid) {
            let g = self.global_mut()?;
            return Some(match field {
                Field::LocalSearch => Slot::Count(&mut g.local_search),
                _ => Slot::Switch(&mut g.hybrid),
            });
        }
        let e = self.extensions_mut();
        Some(match field {
            Field::Polish => Slot::Switch(&mut e.polish),
            Field::LocalRadius => Slot::Count(&mut e.local_radius),
            Field::Window => Slot::Count(&mut e.window),
            Field::LinksStart => Slot::Switch(&mut e.links_start),
            Field::CellsFirst => Slot::Switch(&mut e.cells_first),
            _ => Slot::Count(&mut e.restart_perturb),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_has_one_entry_and_its_solvers_have_it() {
        use crate::solver::{GaSettings, PsSettings, PsoSettings};
        for e in &EXTENSIONS {
            assert_eq!(e.field.extension().key, e.key);
            assert_eq!(EXTENSIONS.iter().filter(|o| o.field == e.field).count(), 1);
            let solvers: [&dyn HasExtensions; 3] = [
                &PsSettings::default(),
                &GaSettings::default(),
                &PsoSettings::default(),
            ];
            for (a, s) in Algorithm::ALL.iter().zip(solvers) {
                assert_eq!(
                    s.extension(e.field).is_some(),
                    e.solvers.contains(a),
                    "{a} {}",
                    e.key
                );
            }
        }
    }
}
