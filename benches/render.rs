//! What a frame of the TUI costs, drawn on a `TestBackend` (the real
//! layout and widgets, no terminal I/O), and what an edit costs on the UI
//! thread, on maps of 10 x 10, 256 x 256 and 1024 x 1024 cells (random
//! blocks, generated here).
//!
//! - `frame/WxH/MAP/fit`: the whole map (the default zoom);
//!   `frame/WxH/MAP/close`: zoomed in to a cell of 2 x 1 characters.
//! - `edit/MAP`: `space` at the cursor, then the frame after it; the
//!   solvers' work goes to the lanes (threads) and is not timed, but what
//!   the UI thread does for an edit is (the map's copy for the lanes, its
//!   obstacles at every zoom, the unsaved mark).
//!
//! Each app plans once with a budget of 200 evaluations before it is timed.

use std::hint::black_box;
use std::sync::mpsc;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use ratatui::Terminal;
use ratatui::backend::TestBackend;

use evopath::tui::action::Action;
use evopath::tui::clock::Clock;
use evopath::tui::planning::OptimumState;
use evopath::tui::ui::layout::Zoom;
use evopath::tui::worker::Threading;
use evopath::tui::{App, LoopEvent, Options};
use evopath_engine::map::{Cell, Map, Source};
use evopath_engine::solver::RunConfig;

/// A `side` x `side` map of random rectangular blocks over about a fifth
/// of its cells (a seeded generator: the same map every run).
fn blocks(side: usize) -> Map {
    let mut map = Map::new(side, side).expect("a side in 2..=1024");
    let mut x = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = |n: usize| {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x % n as u64) as usize
    };
    let target = map.cells() / 5;
    let mut placed = 0;
    while placed < target {
        let (w, h) = (1 + next(side / 10 + 1), 1 + next(side / 10 + 1));
        let (c0, r0) = (next(side), next(side));
        for c in c0..(c0 + w).min(side) {
            for r in r0..(r0 + h).min(side) {
                if map.set_obstacle(Cell::new(c, r), true) {
                    placed += 1;
                }
            }
        }
    }
    map
}

fn app(map: Map, threading: Threading) -> (App, mpsc::Receiver<LoopEvent>) {
    let options = Options {
        threading,
        color: true,
        limits: RunConfig {
            max_evaluations: Some(200),
            ..RunConfig::default()
        },
        offer_recovery: false,
        fixed_elapsed: Some(Duration::from_millis(1)),
        clock: Clock::Ticks,
        ..Options::default()
    };
    let (tx, rx) = mpsc::channel();
    let mut app = App::new(map, Source::Builtin("initial".into()), options, tx);
    // The first answers in, as the loop would hand them over.
    let done = |app: &App| {
        app.planning().all_answered() && *app.planning().optimum() != OptimumState::Pending
    };
    while !done(&app) {
        match rx.recv_timeout(Duration::from_secs(300)) {
            Ok(LoopEvent::Answer(a)) => {
                app.answered(*a);
            }
            _ => break,
        }
    }
    (app, rx)
}

fn frame(terminal: &mut Terminal<TestBackend>, app: &mut App) {
    let drawn = terminal.draw(|f| {
        let s = app.layout(f.area());
        app.draw(f, &s);
        app.set_screen(s);
    });
    if let Err(e) = drawn {
        match e {}
    }
}

fn terminal(w: u16, h: u16) -> Terminal<TestBackend> {
    match Terminal::new(TestBackend::new(w, h)) {
        Ok(t) => t,
        Err(e) => match e {},
    }
}

fn frames(c: &mut Criterion) {
    for side in [10, 256, 1024] {
        let map = if side == 10 {
            Map::initial()
        } else {
            blocks(side)
        };
        let (mut app, _rx) = app(map, Threading::Sync);
        for (w, h) in [(120, 40), (200, 50)] {
            let mut t = terminal(w, h);
            frame(&mut t, &mut app);
            c.bench_function(&format!("frame/{w}x{h}/{side}x{side}/fit"), |b| {
                b.iter(|| frame(&mut t, black_box(&mut app)))
            });
            if side > 10 {
                app.update(Action::Cursor(1, 1));
                for _ in 0..12 {
                    app.update(Action::ZoomIn);
                    frame(&mut t, &mut app);
                }
                assert!(matches!(app.viewport().look().zoom, Zoom::Level(0)));
                c.bench_function(&format!("frame/{w}x{h}/{side}x{side}/close"), |b| {
                    b.iter(|| frame(&mut t, black_box(&mut app)))
                });
                app.update(Action::Fit);
                frame(&mut t, &mut app);
            }
        }
    }
}

fn edits(c: &mut Criterion) {
    for side in [256, 1024] {
        let (mut app, rx) = app(blocks(side), Threading::Threads);
        let mut t = terminal(120, 40);
        // Off the start, which stays free.
        app.update(Action::Cursor(1, 1));
        frame(&mut t, &mut app);
        let before = app.document().map().obstacle_numbers().len();
        app.update(Action::ToggleObstacle);
        assert_ne!(
            app.document().map().obstacle_numbers().len(),
            before,
            "space edits"
        );
        c.bench_function(&format!("edit/{side}x{side}"), |b| {
            b.iter(|| {
                app.update(Action::ToggleObstacle);
                frame(&mut t, black_box(&mut app));
                // Answers are dropped unread: they are of older maps.
                while rx.try_recv().is_ok() {}
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(Duration::from_secs(3));
    targets = frames, edits
}
criterion_main!(benches);
