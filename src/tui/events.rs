//! What the TUI's loop reacts to: terminal input, planner answers, ticks,
//! signals and maps loaded in the background, all on one channel.

use ratatui::crossterm::event::Event;

use super::worker;
use evopath_engine::drive::Drive;
use evopath_engine::map::{Map, Source};

/// Everything the loop reacts to, on one channel (ratatui demo2, bottom).
#[derive(Debug)]
pub enum LoopEvent {
    Input(Event),
    Planned(Box<worker::Planned>),
    Tick,
    /// SIGTERM, SIGINT, SIGHUP or SIGQUIT arrived.
    Signal(i32),
    /// A map file loaded in the background (see `App::open`).
    Opened(Source, Box<Result<Map, String>>),
    /// A tick of the drives computed off the UI thread, with the generation
    /// of the drives it started from.
    Drove(u64, Vec<Drive>),
}
