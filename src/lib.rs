//! evopath's interactive view (the TUI) over the engine, `evopath-engine`.
//! The command line is the binary's (`src/main.rs`, `src/cli/`).

#[cfg(feature = "tui")]
pub mod tui;
