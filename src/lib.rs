//! evopath: mobile robot path planning on a numbered grid with pattern search,
//! a genetic algorithm and particle swarm optimization, after Fetanat, Haghzad
//! and Bagheri Shouraki, "Optimization of Dynamic Mobile Robot Path Planning
//! based on Evolutionary Methods".
//!
//! The engine has no terminal dependency: `map` (grid, cells, TOML files),
//! `geometry` (inside / crosses / clearance), `objective` (eq. 1-5),
//! `optimum` (the exact minimum in cell mode), `solver` (PS, GA, PSO and
//! the driver that runs them), `experiment` (many seeds, the paper's Table 2)
//! and `scenario` (replanning through a map's events, the paper's Table 1).

pub mod experiment;
pub mod geometry;
pub mod map;
pub(crate) mod number;
pub mod objective;
pub mod optimum;
pub mod scenario;
pub mod solver;
#[cfg(feature = "tui")]
pub mod tui;
