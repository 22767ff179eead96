//! Thousands of random events (keys, clicks, drags, resizes down to 1 x 1)
//! through the real loop on a `TestBackend`: nothing panics. And a planner
//! that panics is caught and says what and where in its pane.

mod common;

use std::time::{Duration, Instant};

use common::tui::Session;
use evopath::tui::Options;
use evopath::tui::worker::Threading;
use evopath_engine::map::{Map, Source};
use evopath_engine::solver::{Algorithm, RunConfig};
use ratatui::crossterm::event::{
    Event, KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};

/// xorshift64*: seeded, deterministic.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

/// Every key but the ones that quit or write files.
const KEYS: &[char] = &[
    '?', 'h', 'j', 'k', 'l', ' ', 'm', 's', 't', 'u', 'c', 'r', '[', ']', 'v', 'n', 'a', 'e', 'p',
    'g', '.', 'G', 'o', 'x', '1', '+', '-', 'y', 'z', 'Z', 'f', 'H', 'J', 'K', 'L', 'F',
];

fn random_event(rng: &mut Rng, size: (u16, u16)) -> Event {
    let (w, h) = (u64::from(size.0.max(1)), u64::from(size.1.max(1)));
    let (column, row) = (rng.below(w + 2) as u16, rng.below(h + 2) as u16);
    let modifiers = if rng.below(8) == 0 {
        KeyModifiers::CONTROL
    } else {
        KeyModifiers::NONE
    };
    let mouse = |kind| {
        Event::Mouse(MouseEvent {
            kind,
            column,
            row,
            modifiers,
        })
    };
    let button = match rng.below(8) {
        0 | 1 => MouseButton::Right,
        2 => MouseButton::Middle,
        _ => MouseButton::Left,
    };
    match rng.below(20) {
        0..=6 => Event::Key(KeyEvent::new(
            KeyCode::Char(KEYS[rng.below(KEYS.len() as u64) as usize]),
            KeyModifiers::NONE,
        )),
        7 => Event::Key(KeyEvent::new(
            [
                KeyCode::Up,
                KeyCode::Down,
                KeyCode::Left,
                KeyCode::Right,
                KeyCode::Enter,
                KeyCode::Backspace,
            ][rng.below(6) as usize],
            KeyModifiers::NONE,
        )),
        8 => Event::Key(KeyEvent::new(KeyCode::Char('r'), KeyModifiers::CONTROL)),
        9..=10 => mouse(MouseEventKind::Down(button)),
        11..=14 => mouse(MouseEventKind::Drag(button)),
        15..=16 => mouse(MouseEventKind::Up(button)),
        17 => mouse(
            [
                MouseEventKind::Moved,
                MouseEventKind::ScrollUp,
                MouseEventKind::ScrollDown,
            ][rng.below(3) as usize],
        ),
        _ => {
            let w = 1 + rng.below(140) as u16;
            let h = 1 + rng.below(50) as u16;
            Event::Resize(w, h)
        }
    }
}

#[test]
fn random_events_never_panic() {
    // `x` among the random keys writes pictures of the screen: to the
    // session's own folder, never the working folder (the harness sees to
    // it).
    let options = Options {
        color: true,
        fixed_elapsed: Some(Duration::from_millis(1)),
        limits: RunConfig {
            max_evaluations: Some(200),
            ..RunConfig::default()
        },
        maps_dir: std::env::temp_dir().join("evopath-fuzz-none"),
        ..common::tui::options()
    };
    // The paper's map, and one larger than the panes (zoom, pans, minimap).
    let Ok(mut large) = Map::new(64, 48) else {
        panic!("a 64 x 48 map")
    };
    for i in 0..large.cells() {
        if i % 7 == 3 || i % 11 == 5 {
            large.set_obstacle(large.cell_at(i), true);
        }
    }
    for (seed, map) in [(1u64, Map::initial()), (2, Map::initial()), (3, large)] {
        let mut rng = Rng(0x9E37_79B9 ^ seed.wrapping_mul(0x1234_5678_9ABC));
        let initial = Source::Builtin("initial".into());
        let mut s = Session::start(map, initial, options.clone(), (120, 40));
        let mut size = (120u16, 40u16);
        for _ in 0..1500 {
            let e = random_event(&mut rng, size);
            if let Event::Resize(w, h) = e {
                size = (w, h);
            }
            s.push(e);
            if rng.below(10) == 0 {
                s.tick();
            }
            // Run the loop a little at a time so every event is drawn.
            s.run();
            assert!(!s.app.should_quit(), "no quitting key is in the mix");
        }
        assert!(s.map().width() >= 2);
    }
}

/// The words of a screen region, whatever the lines wrap at.
fn words(s: &Session, r: ratatui::layout::Rect) -> String {
    let text = s.region(r).replace(['"', '│'], " ");
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// PS's run panics in the worker (the test hook): its pane says what and
/// where, GA and PSO plan on, and the app goes on.
fn a_panicking_planner_shows_its_message_and_place(threading: Threading) {
    let options = Options {
        panic_in: Some(Algorithm::Ps),
        threading,
        ..common::tui::options()
    };
    let initial = Source::Builtin("initial".into());
    let mut s = Session::start(Map::initial(), initial, options, (120, 40));
    let until = Instant::now() + Duration::from_secs(30);
    let planning = |s: &Session| s.app.planning().answers().iter().any(|a| a.planning);
    while planning(&s) && Instant::now() < until {
        std::thread::sleep(Duration::from_millis(10));
        s.run();
    }
    let ps = s.app.planning().answer(Algorithm::Ps);
    let error = ps.error.clone().unwrap_or_default();
    let want = "PS failed: injected panic in the observer (test hook) at src/tui/worker.rs:";
    assert!(error.starts_with(want), "{error:?}");
    assert!(ps.run.is_none());
    for a in [Algorithm::Ga, Algorithm::Pso] {
        let answer = s.app.planning().answer(a);
        assert!(answer.error.is_none() && answer.run.is_some(), "{a:?}");
    }
    let pane = words(&s, s.app.screen().panes[0]);
    assert!(pane.contains(&error), "{pane}");
    assert!(pane.contains("o PS") && pane.contains("failed"), "{pane}");
    // The app goes on: an edit reruns, and PS fails again, the same way.
    let at = s.cell(4, 5);
    s.down(at).up(at).run();
    assert!(s.dirty() && !s.app.should_quit());
}

#[test]
fn a_panicking_planner_says_what_and_where_in_its_pane() {
    a_panicking_planner_shows_its_message_and_place(Threading::Sync);
}

#[test]
fn a_panicking_planner_in_a_lane_thread_says_what_and_where() {
    a_panicking_planner_shows_its_message_and_place(Threading::Threads);
}

/// A map's name with a newline, bidi controls and an escape sequence: the
/// title, the help page and the status line show them as visible escapes,
/// never raw (issue 22).
#[test]
fn names_with_controls_and_bidi_characters_are_escaped_on_screen() {
    let mut map = Map::initial();
    map.name = "fake\nerror: planted\u{202e}txt\u{2066}\u{1b}[2J".into();
    map.description = "line\u{2028}two\u{202b}".into();
    let mut s = Session::start(
        map,
        Source::Builtin("initial".into()),
        common::tui::options(),
        (160, 100),
    );
    let check = |s: &Session, when: &str| {
        for row in s.rows() {
            for cell in row {
                assert!(
                    !cell.chars().any(evopath_engine::text::is_unprintable),
                    "{when}: {cell:?} raw on screen:\n{}",
                    s.screen()
                );
            }
        }
    };
    check(&s, "the first frame");
    assert!(
        s.screen().contains("fake\\u{a}error: planted\\u{202e}"),
        "{}",
        s.screen()
    );
    s.ch('?').run();
    check(&s, "the help page");
    assert!(
        s.screen().contains("line\\u{2028}two\\u{202b}"),
        "{}",
        s.screen()
    );
}
