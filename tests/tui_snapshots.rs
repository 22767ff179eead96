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
    use evopath::objective::Evaluator;
    use evopath::solver::{Algorithm, Run, Stop, TracePoint};
    use evopath::tui::worker::{Frame, Lane, Outcome, Planned};
    // A recorded run of two iterations for PS, given to the app as the
    // worker would: the animation draws its candidates and best path.
    let map = Map::initial();
    let (mut app, mut script) =
        tui::scripted(map.clone(), Source::Builtin("initial".into()), options());
    let mut terminal = match Terminal::new(TestBackend::new(120, 40)) {
        Ok(t) => t,
        Err(e) => match e {},
    };
    if let Err(e) = tui::run_loop(&mut terminal, &mut app, &mut script) {
        match e {}
    }
    let best = vec![2.5, 4.5, 4.5, 5.5, 7.5, 8.5];
    let frames = vec![
        Frame {
            iteration: 1,
            evaluations: 10,
            best: vec![1.5, 1.5, 5.5, 5.5, 8.5, 8.5],
            candidates: vec![
                vec![0.5, 3.5, 3.5, 8.5, 6.5, 2.5],
                vec![9.5, 0.5, 2.5, 2.5, 4.5, 9.5],
            ],
        },
        Frame {
            iteration: 2,
            evaluations: 20,
            best: best.clone(),
            candidates: vec![vec![2.5, 5.5, 4.5, 6.5, 7.5, 9.5]],
        },
    ];
    let run = Run {
        algorithm: Algorithm::Ps,
        breakdown: Evaluator::new(&map).breakdown(&best),
        best,
        iterations: 2,
        evaluations: 20,
        elapsed: Duration::ZERO,
        stop: Stop::MaxIterations,
        trace: vec![
            TracePoint {
                iteration: 1,
                evaluations: 10,
                best: 1030.0,
            },
            TracePoint {
                iteration: 2,
                evaluations: 20,
                best: 17.0,
            },
        ],
    };
    app.planned(Planned {
        generation: app.generation(),
        lane: Lane::Solver(Algorithm::Ps),
        outcome: Outcome::Run {
            run: Box::new(run),
            frames,
        },
    });
    script.push(key('a'));
    if let Err(e) = tui::run_loop(&mut terminal, &mut app, &mut script) {
        match e {}
    }
    assert_eq!(app.animation, Some(0));
    insta::assert_snapshot!(terminal.backend().to_string());
}
