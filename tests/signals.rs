//! The TUI under signals, on a real terminal: tmux runs the binary as a
//! person would, the test sends SIGTERM, SIGINT, SIGHUP and SIGQUIT, and
//! reads the terminal's state back from tmux afterwards.
//!
//! These tests need tmux. Without it each says `skipped: tmux not found`
//! and passes, except when the environment variable `CI` is set: there a
//! missing tmux fails them, so that CI never skips them unnoticed.

mod common;

use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// Whether tmux is here to run the test; without it, skip (saying so), or
/// under CI fail.
fn tmux_found() -> bool {
    let found = Command::new("tmux")
        .arg("-V")
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        assert!(
            std::env::var_os("CI").is_none(),
            "tmux not found: tests/signals.rs needs tmux, and CI is set, so it may not be skipped (install tmux)"
        );
        eprintln!("skipped: tmux not found");
    }
    found
}

/// A tmux server of this test's own (its own socket), killed on drop.
struct Tmux {
    socket: String,
}

impl Tmux {
    fn new(tag: &str) -> Tmux {
        Tmux {
            socket: format!("evopath-signals-{}-{tag}", std::process::id()),
        }
    }

    fn run(&self, args: &[&str]) -> Output {
        Command::new("tmux")
            .arg("-L")
            .arg(&self.socket)
            .args(args)
            .output()
            .expect("tmux runs (tmux_found said it is here)")
    }

    fn screen(&self) -> String {
        String::from_utf8_lossy(&self.run(&["capture-pane", "-p", "-t", "t"]).stdout).into_owned()
    }

    fn format(&self, f: &str) -> String {
        let o = self.run(&["display-message", "-p", "-t", "t", f]);
        String::from_utf8_lossy(&o.stdout).trim().to_string()
    }

    /// Wait until the screen contains `text`.
    fn wait_for(&self, text: &str, within: Duration) -> String {
        let until = Instant::now() + within;
        loop {
            let s = self.screen();
            if s.contains(text) || Instant::now() > until {
                return s;
            }
            std::thread::sleep(Duration::from_millis(100));
        }
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        let _ = self.run(&["kill-server"]);
    }
}

/// The evopath process: the child of the pane's shell.
fn evopath_pid(tmux: &Tmux) -> String {
    let shell = tmux.format("#{pane_pid}");
    let until = Instant::now() + Duration::from_secs(10);
    loop {
        let children = std::fs::read_to_string(format!("/proc/{shell}/task/{shell}/children"))
            .unwrap_or_default();
        if let Some(pid) = children.split_whitespace().next() {
            return pid.to_string();
        }
        assert!(Instant::now() < until, "no evopath process under the shell");
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Open the TUI on a copy of the Z-type map, edit it if `edit`, send
/// `signal`, and check what the terminal and the files look like after.
/// Needs tmux.
fn end_by(signal: &str, number: i32, edit: bool) {
    if !tmux_found() {
        return;
    }
    let scratch = common::tui::scratch();
    let dir = scratch.path();
    let map = dir.join("z.toml");
    std::fs::write(&map, evopath_engine::map::BUILTIN[2].1).unwrap();
    let tmux = Tmux::new(signal);
    let script = format!(
        "cd {} && {} --map z.toml; echo EXIT=$?; stty -a; echo STTY-END; sleep 30",
        dir.display(),
        env!("CARGO_BIN_EXE_evopath")
    );
    start_tui(&tmux, &script);
    let screen = tmux.wait_for("evopath |", Duration::from_secs(20));
    assert!(
        screen.contains("evopath |"),
        "the TUI did not start:\n{screen}"
    );
    assert_eq!(tmux.format("#{alternate_on}"), "1");
    if edit {
        // A click on a free cell of the first pane adds an obstacle.
        let _ = tmux.run(&["send-keys", "-t", "t", "-l", "\x1b[<0;12;4M\x1b[<0;12;4m"]);
        let s = tmux.wait_for("[+]", Duration::from_secs(10));
        assert!(s.contains("[+]"), "the click made no edit:\n{s}");
    }
    let pid = evopath_pid(&tmux);
    let k = Command::new("kill")
        .args(["-s", signal, &pid])
        .status()
        .unwrap();
    assert!(k.success());
    let screen = tmux.wait_for("STTY-END", Duration::from_secs(20));
    assert!(
        screen.contains(&format!("EXIT={}", 128 + number)),
        "{signal}: {screen}"
    );
    assert_eq!(
        tmux.format("#{alternate_on}"),
        "0",
        "{signal}: main screen back"
    );
    assert_eq!(tmux.format("#{mouse_any_flag}"), "0", "{signal}: mouse off");
    assert_eq!(tmux.format("#{mouse_button_flag}"), "0");
    assert_eq!(tmux.format("#{cursor_flag}"), "1", "{signal}: cursor shown");
    let stty = screen.split("EXIT=").nth(1).unwrap_or_default();
    let words: Vec<&str> = stty.split_whitespace().collect();
    for mode in ["icanon", "echo", "isig", "icrnl", "opost"] {
        assert!(
            words.contains(&mode),
            "{signal}: tty left raw ({mode}):\n{stty}"
        );
    }
    let recovery = dir.join("z.toml.recover");
    if edit {
        assert!(
            screen.contains("unsaved edits written to z.toml.recover"),
            "{signal}: {screen}"
        );
        let recovered = evopath_engine::map::Map::load(&recovery).unwrap();
        assert_ne!(Some(recovered), evopath_engine::map::Map::builtin("ztype"));
    } else {
        assert!(!recovery.exists());
    }
    assert_eq!(
        std::fs::read_to_string(&map).unwrap(),
        evopath_engine::map::BUILTIN[2].1,
        "{signal}: the map file is untouched"
    );
}

#[test]
fn sigterm_restores_the_terminal_and_keeps_the_edits() {
    end_by("TERM", 15, true);
}

#[test]
fn sighup_restores_the_terminal_and_keeps_the_edits() {
    end_by("HUP", 1, true);
}

#[test]
fn sigint_restores_the_terminal() {
    end_by("INT", 2, false);
}

#[test]
fn sigquit_restores_the_terminal() {
    end_by("QUIT", 3, false);
}

/// Start `script` in a new tmux session of `tmux`, and wait for the TUI.
fn start_tui(tmux: &Tmux, script: &str) {
    start_tui_with(tmux, script, &[]);
}

/// [`start_tui`], with more tmux commands after the session's (`;` first).
fn start_tui_with(tmux: &Tmux, script: &str, then: &[&str]) {
    let mut args = vec![
        "new-session",
        "-d",
        "-s",
        "t",
        "-x",
        "120",
        "-y",
        "40",
        script,
    ];
    args.extend_from_slice(then);
    let o = tmux.run(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Wait for the TUI's screen, and edit the map (a click adds an obstacle).
fn wait_and_edit(tmux: &Tmux) {
    let screen = tmux.wait_for("evopath |", Duration::from_secs(20));
    assert!(
        screen.contains("evopath |"),
        "the TUI did not start:\n{screen}"
    );
    let _ = tmux.run(&["send-keys", "-t", "t", "-l", "\x1b[<0;12;4M\x1b[<0;12;4m"]);
    let s = tmux.wait_for("[+]", Duration::from_secs(10));
    assert!(s.contains("[+]"), "the click made no edit:\n{s}");
}

#[test]
fn ctrl_z_gives_the_terminal_back_and_fg_restores_it() {
    if !tmux_found() {
        return;
    }
    let scratch = common::tui::scratch();
    let dir = scratch.path();
    std::fs::write(dir.join("z.toml"), evopath_engine::map::BUILTIN[2].1).unwrap();
    let tmux = Tmux::new("ctrl-z");
    // An interactive shell, with job control, as a user has.
    start_tui(&tmux, "env PS1='$ ' bash --norc --noprofile -i");
    let command = format!(
        "cd {} && {} --map z.toml",
        dir.display(),
        env!("CARGO_BIN_EXE_evopath")
    );
    let _ = tmux.run(&["send-keys", "-t", "t", "-l", &command]);
    let _ = tmux.run(&["send-keys", "-t", "t", "Enter"]);
    let screen = tmux.wait_for("evopath |", Duration::from_secs(20));
    assert!(
        screen.contains("evopath |"),
        "the TUI did not start:\n{screen}"
    );
    assert_eq!(tmux.format("#{alternate_on}"), "1");
    assert_eq!(tmux.format("#{mouse_any_flag}"), "1");
    let _ = tmux.run(&["send-keys", "-t", "t", "C-z"]);
    let screen = tmux.wait_for("Stopped", Duration::from_secs(10));
    assert!(
        screen.contains("Stopped"),
        "the shell has the terminal:\n{screen}"
    );
    assert_eq!(tmux.format("#{alternate_on}"), "0", "main screen back");
    assert_eq!(tmux.format("#{mouse_any_flag}"), "0", "mouse off");
    assert_eq!(tmux.format("#{cursor_flag}"), "1", "cursor shown");
    // The shell reads a line as usual (raw mode is off), and `fg` comes back.
    let _ = tmux.run(&["send-keys", "-t", "t", "-l", "clear; fg"]);
    let _ = tmux.run(&["send-keys", "-t", "t", "Enter"]);
    let until = Instant::now() + Duration::from_secs(10);
    while tmux.format("#{alternate_on}") != "1" && Instant::now() < until {
        std::thread::sleep(Duration::from_millis(100));
    }
    let screen = tmux.wait_for("evopath |", Duration::from_secs(10));
    assert!(screen.contains("evopath |"), "redrawn after fg:\n{screen}");
    assert!(
        screen.contains("results"),
        "the whole screen drawn:\n{screen}"
    );
    assert_eq!(
        tmux.format("#{alternate_on}"),
        "1",
        "alternate screen again"
    );
    assert_eq!(
        tmux.format("#{mouse_any_flag}"),
        "1",
        "mouse reporting again"
    );
    // Keys work again: q quits, and the shell is back.
    let _ = tmux.run(&["send-keys", "-t", "t", "q"]);
    let until = Instant::now() + Duration::from_secs(10);
    while tmux.format("#{alternate_on}") != "0" && Instant::now() < until {
        std::thread::sleep(Duration::from_millis(100));
    }
    assert_eq!(
        tmux.format("#{alternate_on}"),
        "0",
        "q quit:\n{}",
        tmux.screen()
    );
}

#[test]
fn a_signal_while_the_picker_lists_a_fifo_still_writes_the_recovery_file() {
    if !tmux_found() {
        return;
    }
    let scratch = common::tui::scratch();
    let dir = scratch.path();
    std::fs::write(dir.join("z.toml"), evopath_engine::map::BUILTIN[2].1).unwrap();
    let fifo = dir.join("trap.toml");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let tmux = Tmux::new("fifo");
    start_tui(
        &tmux,
        &format!(
            "cd {} && {} --map z.toml; echo EXIT=$?; sleep 30",
            dir.display(),
            env!("CARGO_BIN_EXE_evopath")
        ),
    );
    wait_and_edit(&tmux);
    // The picker lists the folder, the FIFO in it too.
    let _ = tmux.run(&["send-keys", "-t", "t", "o"]);
    let screen = tmux.wait_for("(built-in)", Duration::from_secs(10));
    assert!(
        screen.contains("(built-in)"),
        "the picker is open:\n{screen}"
    );
    assert!(
        !screen.contains("trap.toml"),
        "a FIFO is not listed:\n{screen}"
    );
    let pid = evopath_pid(&tmux);
    assert!(
        Command::new("kill")
            .args(["-s", "TERM", &pid])
            .status()
            .unwrap()
            .success()
    );
    let screen = tmux.wait_for("EXIT=", Duration::from_secs(20));
    assert!(screen.contains("EXIT=143"), "{screen}");
    assert!(
        screen.contains("unsaved edits written to z.toml.recover"),
        "{screen}"
    );
    assert!(dir.join("z.toml.recover").is_file());
}

#[test]
fn recovery_goes_to_the_state_folder_when_the_maps_folder_is_gone() {
    if !tmux_found() {
        return;
    }
    let scratch = common::tui::scratch();
    let dir = scratch.path();
    let sub = dir.join("sub");
    std::fs::create_dir(&sub).unwrap();
    std::fs::write(sub.join("z.toml"), evopath_engine::map::BUILTIN[2].1).unwrap();
    let state = dir.join("state");
    let tmux = Tmux::new("state");
    start_tui(
        &tmux,
        &format!(
            "cd {} && XDG_STATE_HOME={} {} --map sub/z.toml; echo EXIT=$?; sleep 30",
            dir.display(),
            state.display(),
            env!("CARGO_BIN_EXE_evopath")
        ),
    );
    wait_and_edit(&tmux);
    std::fs::remove_dir_all(&sub).unwrap();
    let pid = evopath_pid(&tmux);
    assert!(
        Command::new("kill")
            .args(["-s", "TERM", &pid])
            .status()
            .unwrap()
            .success()
    );
    let screen = tmux.wait_for("EXIT=", Duration::from_secs(20));
    assert!(screen.contains("EXIT=143"), "{screen}");
    let name = format!("{}/sub/z.toml.recover", dir.display()).replace('/', "%");
    let recovery = state.join("evopath").join(name);
    assert!(
        recovery.is_file(),
        "{} is there:\n{screen}",
        recovery.display()
    );
    let flat = screen.replace('\n', "");
    assert!(flat.contains("unsaved edits written to"), "{screen}");
    assert!(
        flat.contains("state/evopath/%"),
        "the message says where:\n{screen}"
    );
    let recovered = evopath_engine::map::Map::load(&recovery).unwrap();
    assert_ne!(Some(recovered), evopath_engine::map::Map::builtin("ztype"));
}

/// The lines of a screen, each without trailing blanks, without the blank
/// lines at the end.
fn screen_lines(text: &str) -> Vec<String> {
    let mut lines: Vec<String> = text.lines().map(|l| l.trim_end().to_string()).collect();
    while lines.last().is_some_and(String::is_empty) {
        lines.pop();
    }
    lines
}

/// `--record`: the cast parses (asciicast v2: a header with the terminal's
/// size, then `[time, "o", text]` events in time order), and replayed on a
/// terminal emulator of the same size (vt100) it ends on the screen the
/// TUI showed; a SIGTERM ends the session and the cast is whole. tmux
/// keeps the last frame on screen (no alternate screen), so that it can be
/// read back after the TUI has gone.
#[test]
fn a_recorded_session_replays_to_the_screen_the_tui_showed() {
    if !tmux_found() {
        return;
    }
    let scratch = common::tui::scratch();
    let dir = scratch.path();
    let tmux = Tmux::new("record");
    let script = format!(
        "sleep 0.3; cd {} && {} --record s.cast 2>err.txt; sleep 30",
        dir.display(),
        env!("CARGO_BIN_EXE_evopath")
    );
    start_tui_with(
        &tmux,
        &script,
        &[
            ";",
            "set-option",
            "-w",
            "-t",
            "t",
            "alternate-screen",
            "off",
        ],
    );
    let screen = tmux.wait_for("exact ", Duration::from_secs(30));
    assert!(
        screen.contains("evopath |"),
        "the TUI did not start:\n{screen}"
    );
    // Some keys, so that the cast holds more than the first frame.
    let _ = tmux.run(&["send-keys", "-t", "t", "?"]);
    std::thread::sleep(Duration::from_millis(400));
    let _ = tmux.run(&["send-keys", "-t", "t", "Escape"]);
    std::thread::sleep(Duration::from_millis(400));
    let pid = evopath_pid(&tmux);
    assert!(
        Command::new("kill")
            .args(["-s", "TERM", &pid])
            .status()
            .unwrap()
            .success()
    );
    let until = Instant::now() + Duration::from_secs(20);
    while std::path::Path::new(&format!("/proc/{pid}")).exists() {
        assert!(Instant::now() < until, "the TUI did not end");
        std::thread::sleep(Duration::from_millis(50));
    }
    let shown = screen_lines(&tmux.screen());
    let cast = std::fs::read_to_string(dir.join("s.cast")).expect("the cast is written");
    let mut lines = cast.lines();
    let header: serde_json::Value = serde_json::from_str(lines.next().unwrap()).unwrap();
    assert_eq!(header["version"], 2);
    assert_eq!(
        (header["width"].as_u64(), header["height"].as_u64()),
        (Some(120), Some(40))
    );
    let size = |n: u16| std::num::NonZeroU16::new(n).unwrap();
    let mut parser = vt100::Parser::new(size(40), size(120), 0);
    let mut last = 0.0;
    let mut events = 0;
    for line in lines {
        let e: (f64, String, String) = serde_json::from_str(line).expect("an event");
        assert!(e.0 >= last, "times in order: {line}");
        last = e.0;
        if e.1 == "o" {
            parser.process(e.2.as_bytes());
            events += 1;
        }
    }
    assert!(events > 2, "{events} frames");
    let replayed = screen_lines(&parser.screen().contents());
    assert!(
        replayed.iter().any(|l| l.contains("evopath |")),
        "{replayed:?}"
    );
    assert_eq!(
        replayed, shown,
        "the cast ends on the screen the TUI showed"
    );
    let left: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}
