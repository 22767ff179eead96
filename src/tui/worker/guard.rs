//! Panics in the worker's lanes: caught where the job runs, with their
//! message and the place they happened, so that the pane can say "PS
//! failed: <message> at <file:line>" and the program goes on.
//!
//! The message comes with the panic's payload; the place only reaches a
//! panic hook. So a hook is chained in front of whatever hook is there (the
//! terminal-restoring one of `tui::run`, or the default): for a panic on a
//! thread that is inside [`catching`] it notes the place in a thread-local
//! slot and keeps quiet (the pane shows it; the terminal stays as it is);
//! every other panic goes on to the previous hook unchanged. The loop's own
//! hook calls [`record`] too, so the order the two are installed in does
//! not matter.

use std::cell::{Cell, RefCell};
use std::panic::{AssertUnwindSafe, PanicHookInfo, catch_unwind};
use std::sync::Once;

/// A job that panicked: what it said and where.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LanePanic {
    pub message: String,
    /// `file:line`, when the hook saw it.
    pub location: Option<String>,
}

impl std::fmt::Display for LanePanic {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.location {
            Some(at) => write!(f, "{} at {at}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

thread_local! {
    /// This thread runs a job inside [`catching`].
    static CATCHING: Cell<bool> = const { Cell::new(false) };
    /// Where the last caught panic of this thread happened.
    static PLACE: RefCell<Option<String>> = const { RefCell::new(None) };
}

static CHAINED: Once = Once::new();

/// Chain the recording hook in front of the current one (once a process).
pub fn install() {
    CHAINED.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !record(info) {
                previous(info);
            }
        }));
    });
}

/// For a panic inside [`catching`]: note where it happened and say true
/// (the caller keeps quiet about it). False for every other panic.
pub fn record(info: &PanicHookInfo<'_>) -> bool {
    if !CATCHING.with(Cell::get) {
        return false;
    }
    let place = info
        .location()
        .map(|l| format!("{}:{}", l.file(), l.line()));
    PLACE.with(|p| *p.borrow_mut() = place);
    true
}

/// Run `work`; a panic in it comes back as a [`LanePanic`].
pub fn catching<R>(work: impl FnOnce() -> R) -> Result<R, LanePanic> {
    let outer = CATCHING.with(|c| c.replace(true));
    PLACE.with(|p| p.borrow_mut().take());
    let result = catch_unwind(AssertUnwindSafe(work));
    CATCHING.with(|c| c.set(outer));
    result.map_err(|payload| LanePanic {
        message: payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "panicked".to_string()),
        location: PLACE.with(|p| p.borrow_mut().take()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_caught_panic_keeps_its_message_and_place() {
        install();
        let line = line!() + 1;
        let caught = catching(|| panic!("boom {}", 7));
        assert_eq!(
            caught,
            Err(LanePanic {
                message: "boom 7".into(),
                location: Some(format!("{}:{line}", file!())),
            })
        );
        let caught: Result<(), _> = catching(|| std::panic::panic_any(3_u8));
        assert_eq!(caught.map_err(|p| p.message), Err("panicked".to_string()));
        assert_eq!(catching(|| 5), Ok(5));
    }
}
