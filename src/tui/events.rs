//! What the TUI's loop reacts to: terminal input, the worker's answers,
//! ticks and signals, all on one channel.

use ratatui::crossterm::event::Event;

use super::worker;

/// Everything the loop reacts to, on one channel (ratatui demo2, bottom).
#[derive(Debug)]
pub enum LoopEvent {
    Input(Event),
    /// A job of the worker is done: a solver's run, the optimum, a tick
    /// of the drive or a map read from its file.
    Answer(Box<worker::Answer>),
    Tick,
    /// SIGTERM, SIGINT, SIGHUP or SIGQUIT arrived.
    Signal(i32),
    /// SIGTSTP arrived (`kill -TSTP`; Ctrl-z is a key in raw mode): stop
    /// as job control does, the terminal given back first.
    Suspend,
    /// SIGCONT arrived: the terminal is set up again and redrawn.
    Continued,
    /// A GIF export (`X`) ended: the status line's message.
    Exported(String),
}
