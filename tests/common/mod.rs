//! Helpers shared by the tests that run the real binary: run it, read what
//! it printed, check a refusal, and make a scratch folder; and the TUI's
//! harness (`tui.rs`: the real loop on a test terminal). Each test file
//! uses some of them.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The evopath binary built for these tests.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_evopath"))
}

/// Run the binary with `args` and wait for it.
pub fn evopath(args: &[&str]) -> Output {
    bin().args(args).output().expect("the binary runs")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit `code` and exactly one line on stderr containing every needle.
pub fn assert_one_line(o: &Output, code: i32, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(code), "stderr: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err:?}");
    for n in needles {
        assert!(err.contains(n), "{err:?} lacks {n:?}");
    }
}

/// Bad input: exit 2, one `error: ` line on stderr containing `needle`,
/// nothing on stdout.
pub fn assert_refused(o: &Output, needle: &str) {
    assert_one_line(o, 2, &[needle]);
    assert!(stderr(o).starts_with("error: "), "{}", stderr(o));
    assert!(o.stdout.is_empty(), "stdout: {}", stdout(o));
}

/// A fresh folder for one test, unique to this process.
pub fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("evopath-test-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    dir
}

/// Write `text` to `dir/name`; its path as a string.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p.display().to_string()
}

/// The TUI's harness.
#[cfg(feature = "tui")]
pub mod tui;

/// The engine's test support (random maps, the small sub-suite, ...).
#[path = "../../engine/tests/support/mod.rs"]
pub mod engine;
#[allow(unused_imports)]
pub use engine::small_suite;
