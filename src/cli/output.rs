//! What the commands print: through one writer that escapes control
//! characters (a map's name cannot set the window title or clear the screen),
//! ends quietly when the reader closes the pipe, and reports any other write
//! error (a full disk) as one line with a non-zero exit.

use std::io::{self, Write};

use super::Failure;

/// Exit status after the reader closed the pipe: what a Unix tool killed by
/// SIGPIPE reports (128 + 13).
pub const BROKEN_PIPE: i32 = 141;

pub use evopath_engine::text::{escape_controls, escape_display, escape_json, one_line};

/// The failure for a write to stdout that did not go through.
pub fn write_failure(e: &io::Error) -> Failure {
    if e.kind() == io::ErrorKind::BrokenPipe {
        Failure {
            message: String::new(),
            code: BROKEN_PIPE,
        }
    } else {
        Failure {
            message: format!("cannot write the output: {e}"),
            code: 1,
        }
    }
}

/// Write `text` to stdout (control characters escaped) and flush it.
pub fn emit(text: &str) -> Result<(), Failure> {
    let mut out = io::stdout().lock();
    out.write_all(escape_controls(text).as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| write_failure(&e))
}

/// Write JSON text and a newline to stdout, its unprintable characters as
/// JSON escapes (the same value; serde escapes only those below U+0020).
pub fn emit_json(json: &str) -> Result<(), Failure> {
    let mut out = io::stdout().lock();
    out.write_all(format!("{}\n", escape_json(json)).as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| write_failure(&e))
}

/// Print to stdout through [`emit`]; `?` passes a failed write on.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cli::output::emit(&format!($($arg)*))?
    };
}

/// [`out!`] with a newline.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::cli::output::emit(&format!("{}\n", format_args!($($arg)*)))?
    };
}

pub(crate) use {out, outln};

/// One line on stderr; a closed stderr is ignored (nothing else could say it).
pub fn note(text: &str) {
    let _ = writeln!(io::stderr().lock(), "{}", one_line(text));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_what_a_terminal_would_act_on() {
        let title = "\u{1b}]0;pwned\u{7}\u{1b}[2J map";
        let e = escape_controls(title);
        assert!(!e.chars().any(|c| c.is_control()), "{e:?}");
        assert!(e.contains("\\u{1b}]0;pwned\\u{7}"), "{e}");
        assert_eq!(escape_controls("a\tb\nc"), "a\tb\nc");
        assert_eq!(one_line("a\nb\n"), "a\\u{a}b");
        assert_eq!(escape_controls("\u{9b}31m"), "\\u{9b}31m");
    }

    #[test]
    fn a_closed_pipe_is_quiet_and_a_full_disk_is_not() {
        let pipe = write_failure(&io::Error::from(io::ErrorKind::BrokenPipe));
        assert_eq!((pipe.code, pipe.message.as_str()), (BROKEN_PIPE, ""));
        let full = write_failure(&io::Error::from_raw_os_error(28));
        assert_eq!(full.code, 1);
        assert!(full.message.contains("cannot write the output"));
    }
}
