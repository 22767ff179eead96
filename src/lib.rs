//! evopath's interactive view (the TUI) over the engine, `evopath-engine`,
//! and the opening of Moving AI benchmark maps that the TUI and the
//! command line share (`benchmark`). The command line is the binary's
//! (`src/main.rs`, `src/cli/`).

pub mod benchmark;
#[cfg(feature = "tui")]
pub mod tui;
