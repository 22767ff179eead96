//! Rendered frames of the TUI on a `TestBackend`, through the real loop.
//!
//! Frames are reproducible: fixed seed, synchronous planning and a fixed run
//! time. After a solver change, regenerate every snapshot with
//! `INSTA_UPDATE=always cargo test --test tui_snapshots` and review the diff.

use std::time::Duration;

use evopath::map::{Map, Source};
use evopath::tui::{self, Options, worker};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{
    Event, KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};

fn options() -> Options {
    Options {
        ascii: false,
        color: false,
        planner: worker::Mode::Sync,
        fixed_elapsed: Some(Duration::from_micros(1234)),
        seed: 1,
        // A recovery file left in the working folder must not change a frame.
        offer_recovery: false,
        ..Options::default()
    }
}

fn key(c: char) -> Event {
    Event::Key(KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE))
}

fn mouse(kind: MouseEventKind, column: u16, row: u16) -> Event {
    Event::Mouse(MouseEvent {
        kind,
        column,
        row,
        modifiers: KeyModifiers::NONE,
    })
}

/// Run the loop on `map` at `w` x `h` with these events; the final frame.
fn frame(map: &str, w: u16, h: u16, opts: Options, events: Vec<Event>) -> String {
    let map = Map::builtin(map).unwrap_or_else(Map::initial);
    let (mut app, mut script) = tui::scripted(map, Source::Builtin("initial".into()), opts);
    for e in events {
        script.push(e);
    }
    let mut terminal = match Terminal::new(TestBackend::new(w, h)) {
        Ok(t) => t,
        Err(e) => match e {},
    };
    if let Err(e) = tui::run_loop(&mut terminal, &mut app, &mut script) {
        match e {}
    }
    terminal.backend().to_string()
}

#[test]
fn default_screen_120x40() {
    insta::assert_snapshot!(frame("initial", 120, 40, options(), vec![]));
}

#[test]
fn default_screen_80x24() {
    insta::assert_snapshot!(frame("initial", 80, 24, options(), vec![]));
}

#[test]
fn ascii_screen_120x40() {
    let opts = Options {
        ascii: true,
        ..options()
    };
    insta::assert_snapshot!(frame("ztype", 120, 40, opts, vec![]));
}

#[test]
fn overlay_view() {
    insta::assert_snapshot!(frame("initial", 120, 40, options(), vec![key('v')]));
}

#[test]
fn help_page() {
    insta::assert_snapshot!(frame("initial", 120, 40, options(), vec![key('?')]));
}

#[test]
fn parameters_panel() {
    let down = Event::Key(KeyEvent::new(KeyCode::Down, KeyModifiers::NONE));
    let right = Event::Key(KeyEvent::new(KeyCode::Right, KeyModifiers::NONE));
    // Open the panel, go to beta and raise it once.
    insta::assert_snapshot!(frame(
        "initial",
        120,
        40,
        options(),
        vec![key('p'), down, right]
    ));
}

#[test]
fn cell_numbers() {
    insta::assert_snapshot!(frame("initial", 120, 40, options(), vec![key('n')]));
}

#[test]
fn map_after_edits() {
    use MouseEventKind::{Down, Drag, Up};
    // In the PS pane (grid from column 5, row 2, cells 3 x 1): click cell
    // (col 4, row 8) to place an obstacle, then drag the block 62,72
    // (col 1, rows 6-7) two columns right.
    let x = |col: u16| 5 + 3 * col;
    let y = |row: u16| 2 + 9 - row;
    let events = vec![
        mouse(Down(MouseButton::Left), x(4), y(8)),
        mouse(Up(MouseButton::Left), x(4), y(8)),
        mouse(Down(MouseButton::Left), x(1), y(6)),
        mouse(Drag(MouseButton::Left), x(2), y(6)),
        mouse(Drag(MouseButton::Left), x(3), y(6)),
        mouse(Up(MouseButton::Left), x(3), y(6)),
    ];
    insta::assert_snapshot!(frame("initial", 120, 40, options(), events));
}

#[test]
fn too_small_screen() {
    insta::assert_snapshot!(frame("initial", 50, 12, options(), vec![]));
}

#[test]
fn unsaved_quit_question() {
    insta::assert_snapshot!(frame(
        "initial",
        80,
        24,
        options(),
        vec![key('c'), key('q')]
    ));
}

#[test]
fn dynamic_step_applied() {
    // The initial map's step 1: obstacle 62,72 moves to 58,68.
    insta::assert_snapshot!(frame("initial", 120, 40, options(), vec![key('e')]));
}

#[test]
fn animation_frame() {
    // The real runs' recorded frames, a few ticks into the animation: each
    // pane shows its solver's best path so far and its candidates (PS poll
    // points, GA population, PSO swarm) at that iteration.
    let map = Map::initial();
    let (mut app, mut script) = tui::scripted(map, Source::Builtin("initial".into()), options());
    let mut terminal = match Terminal::new(TestBackend::new(120, 40)) {
        Ok(t) => t,
        Err(e) => match e {},
    };
    script.push(key('a'));
    for _ in 0..3 {
        script.tick();
    }
    if let Err(e) = tui::run_loop(&mut terminal, &mut app, &mut script) {
        match e {}
    }
    assert_eq!(app.animation, Some(3));
    for slot in &app.slots {
        assert!(slot.frames.len() > 3, "{} frames", slot.frames.len());
        assert!(slot.frames.iter().all(|f| !f.candidates.is_empty()));
    }
    let screen = terminal.backend().to_string();
    assert!(screen.contains('•'), "candidates are drawn");
    insta::assert_snapshot!(screen);
}
