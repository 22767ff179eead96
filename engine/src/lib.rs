//! evopath: mobile robot path planning on a numbered grid with pattern search,
//! a genetic algorithm and particle swarm optimization, after Fetanat, Haghzad
//! and Bagheri Shouraki, "Optimization of Dynamic Mobile Robot Path Planning
//! based on Evolutionary Methods".
//!
//! The engine has no terminal dependency. It is a stack: each module uses
//! only the ones above it in this list (a test, `tests/layers.rs`, keeps it
//! so), and the folders of `src/` follow it: `base/` (1), `solver/` (2),
//! `map/` (3), `objective/` (4), `plan/` (5 and 6), `study/` (7 to 10).
//!
//! 1. `geometry`: points, squares, inside / crosses / clearance; `number`:
//!    numbers read from files; `text`: file text made safe to print;
//!    `save`: atomic saving of every file the program writes.
//! 2. `solver`: box-bounded minimisation with PS, GA and PSO, the driver
//!    that runs them, costs and rankings; it knows nothing of maps.
//! 3. `map`: the grid, the paper's cell numbers, TOML files, Moving AI import.
//! 4. `objective`: a map's objective (eq. 1-5) as a solver problem, and the
//!    segment geometry that evaluators on one map share.
//! 5. `optimum` (the exact minimum in cell mode) and `reference` (A* and
//!    any-angle, where the exact search cannot run).
//! 6. `planning` (a map, its objective and a solver bound into one run) and
//!    `method` (the names of every planner: solver, exact, reference).
//! 7. `experiment` (many seeds, the paper's Table 2), `scenario`
//!    (replanning through a map's events, Table 1) and `drive` (a robot
//!    that moves along its plan in ticks while obstacles move, and replans).
//! 8. `suite`: generated families of maps with their exact optima or
//!    references, every solver over seeds on each, and the Moving AI
//!    benchmark's problems; `figure`: maps and paths as SVG.
//! 9. `animation`: a drive or a search as an animated GIF, its frames
//!    drawn by `figure`'s code on a bitmap with the shipped font.
//! 10. `report`: the paper's experiment section, its tables and figures
//!     (and with animations, the GIFs of a drive and of each search).
//!
//! The TUI (`tui`, behind the `tui` feature) and the command line (the
//! binary) sit on top.

mod base;
pub mod map;
pub mod objective;
mod plan;
pub mod solver;
mod study;

// Each module by its own name, wherever its folder puts it.
pub use base::number;
pub use base::{geometry, save, text};
pub use plan::{method, optimum, planning, reference};
pub use study::{animation, drive, experiment, figure, report, scenario, suite};
