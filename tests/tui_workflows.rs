//! Workflows and readouts through the real loop (issue 21): save as, a new
//! map in two keys, help to its last line and filtered, messages in full,
//! the picker's folders and candidates; and numbers that agree: drive ticks
//! as `drive --json` numbers them, the animation's totals, the cell the
//! status line names after a key, a typed value replacing the old one.

mod common;

use std::time::Duration;

use common::tui::{Session, scratch};
use evopath::tui::action::Focus;
use evopath::tui::popups::Popup;
use evopath::tui::{self, Options};
use evopath_engine::map::{Map, Source};
use evopath_engine::solver::Algorithm;
use ratatui::crossterm::event::{KeyCode, KeyModifiers, MouseEventKind};

fn options() -> Options {
    Options {
        fixed_elapsed: Some(Duration::from_millis(1)),
        ..common::tui::options()
    }
}

fn session(map: Map) -> Session {
    Session::start(map, Source::Builtin("initial".into()), options(), (120, 40))
}

fn enter(s: &mut Session) -> &mut Session {
    s.key(KeyCode::Enter, KeyModifiers::NONE)
}

fn typed(s: &mut Session, text: &str) {
    for c in text.chars() {
        s.ch(c);
    }
}

fn clear_field(s: &mut Session) {
    for _ in 0..300 {
        s.key(KeyCode::Backspace, KeyModifiers::NONE);
    }
}

/// `.` until the status line says `what`, at most `most` times; the
/// presses it took.
fn tick_until(s: &mut Session, what: &str, most: usize) -> Option<usize> {
    for n in 1..=most {
        s.ch('.');
        s.run();
        if s.status().is_some_and(|m| m.contains(what)) {
            return Some(n);
        }
    }
    None
}

#[test]
fn drive_ticks_are_numbered_as_drive_json_numbers_them() {
    // The CLI's drive of the paper's map: the event moves the obstacle at
    // tick 10, which blocks the first plan.
    let out = common::evopath(&["drive", "--map", "initial", "--algo", "ps", "--json"]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let json: serde_json::Value = match serde_json::from_slice(&out.stdout) {
        Ok(v) => v,
        Err(e) => panic!("drive --json: {e}"),
    };
    let report = &json["reports"][0];
    let blocked = report["first_blocked"].as_u64();
    assert_eq!(blocked, Some(10), "{report}");
    let event_tick = report["replannings"]
        .as_array()
        .and_then(|r| r.iter().find(|p| p["blocked"] == true))
        .and_then(|p| p["tick"].as_u64());
    assert_eq!(event_tick, Some(10));

    // The TUI: the press that runs tick 10 says what moved, and every
    // number on screen is 10.
    let mut s = session(Map::initial());
    let presses = tick_until(&mut s, "moved to", 20);
    assert_eq!(presses, Some(11), "ticks 0 to 10 are 11 ticks");
    assert_eq!(
        s.status(),
        Some("tick 10: 62, 72 moved to 58, 68"),
        "the status line says what changed"
    );
    let robots = s.app.drive().robots().expect("a drive");
    assert_eq!(robots.last_tick(), Some(10));
    let screen = s.screen();
    assert!(screen.contains("tick 10 · "), "{screen}");
    assert!(!screen.contains("tick 11"), "{screen}");
    // The drive table's tick column says 10 for every robot.
    let ps = robots.drive(Algorithm::Ps).expect("PS drives");
    assert_eq!(ps.replannings().last().map(|r| r.tick), Some(10));
    assert!(ps.replannings().last().is_some_and(|r| r.blocked));
    let row = screen
        .lines()
        .find(|l| l.contains("o PS   "))
        .unwrap_or_default()
        .to_string();
    assert!(row.contains(" 10 "), "{row}");
    // Before tick 0 the clock says so.
    s.key(KeyCode::Char('G'), KeyModifiers::SHIFT);
    s.run();
    assert!(s.screen().contains("start"), "{}", s.screen());
}

#[test]
fn a_move_that_waits_for_the_robot_says_so() {
    // A mover that would step onto the start, where the robot stands.
    let text = "name = \"wait\"\nwidth = 10\nheight = 10\nobstacles = [2]\nstart = 1\ntarget = 100\n\
        [drive]\nspeed = 0.01\n\
        [[movers]]\ncells = [2]\nsteps = [[-1, 0]]\nevery = 1\nfirst = 1\n";
    let map = match Map::from_toml(text, None) {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    };
    let mut s = session(map);
    let presses = tick_until(&mut s, "waits", 5);
    assert!(presses.is_some(), "{:?}", s.status());
    assert!(
        s.status()
            .is_some_and(|m| m.starts_with("tick 1: a move waits")),
        "{:?}",
        s.status()
    );
}

#[test]
fn a_is_refused_during_a_drive_and_g_then_acts_on_the_drive() {
    let mut s = session(Map::initial());
    s.ch('.').ch('a');
    s.run();
    assert!(!s.app.animation().is_on(), "no animation under the drive");
    assert!(
        s.status().is_some_and(|m| m.contains("the drive is on")),
        "{:?}",
        s.status()
    );
    s.ch('.');
    s.run();
    assert_eq!(s.app.drive().robots().map(|d| d.ticks), Some(2));
}

#[test]
fn the_animation_table_shows_the_runs_real_totals_and_every_solver_steps() {
    let mut s = session(Map::initial());
    s.ch('a').ch('g');
    s.run();
    let k = s.app.animation().frame().expect("the animation is on");
    for _ in 0..3 {
        s.ch('.');
    }
    s.run();
    assert_eq!(s.app.animation().frame(), Some(k + 3), ". is one iteration");
    // Every solver moves on one iteration a press, until its run is over,
    // and its last frame is its run's last iteration.
    let shown =
        |s: &Session| Algorithm::ALL.map(|a| s.app.animation().iteration_of(s.app.planning(), a));
    let before = shown(&s);
    s.ch('.');
    s.run();
    let after = shown(&s);
    for (i, a) in Algorithm::ALL.iter().enumerate() {
        let answer = s.app.planning().answer(*a);
        let total = answer.run.as_ref().map(|r| r.iterations);
        assert_eq!(answer.frames.last().map(|f| f.iteration), total, "{a:?}");
        let (b, n) = (before[i].unwrap_or(0), after[i].unwrap_or(0));
        assert!(n == b + 1 || Some(b) == total, "{a:?}: {b} then {n}");
    }
    let screen = s.screen();
    assert!(screen.contains("iteration"), "{screen}");
    for a in Algorithm::ALL {
        let run = s.app.planning().answer(a).run.as_ref().expect("a run");
        let shown = s.app.animation().iteration_of(s.app.planning(), a);
        let want = format!("{} of {}", shown.unwrap_or(0), run.iterations);
        let row = screen
            .lines()
            .find(|l| l.contains(&format!(" {} ", a.name().to_uppercase())) && l.contains(" of "))
            .unwrap_or_default();
        assert!(row.contains(&want), "{a:?}: {want:?} in {row:?}");
    }
}

#[test]
fn after_a_key_the_status_line_names_the_cursors_cell() {
    let mut s = session(Map::initial());
    let at = s.cell(5, 5);
    s.mouse(MouseEventKind::Moved, at);
    s.run();
    let line = |s: &Session| {
        s.screen()
            .lines()
            .rev()
            .nth(1)
            .unwrap_or_default()
            .to_string()
    };
    assert!(line(&s).contains("mouse: cell 56"), "{}", line(&s));
    s.ch('l');
    s.run();
    assert!(line(&s).contains("cursor: cell 2 "), "{}", line(&s));
}

/// The parameters panel on `key`'s row.
fn params_at(s: &mut Session, key: &str) {
    let Some(row) = tui::params::params().iter().position(|p| p.key == key) else {
        panic!("no {key} row");
    };
    s.ch('p');
    for _ in 0..row {
        s.key(KeyCode::Down, KeyModifiers::NONE);
    }
    s.run();
}

#[test]
fn a_typed_value_replaces_the_old_one_and_errors_are_plain() {
    let mut s = session(Map::initial());
    params_at(&mut s, "alpha");
    enter(&mut s);
    typed(&mut s, "2.5");
    enter(&mut s).run();
    assert_eq!(s.map().objective.alpha, 2.5, "{:?}", s.status());
    // A word where a number goes: the map file's plain message.
    enter(&mut s);
    typed(&mut s, "three");
    enter(&mut s).run();
    assert_eq!(
        s.status(),
        Some("alpha must be a number, got \"three\""),
        "as a map file says it"
    );
    assert_eq!(s.app.focus(), Focus::Text);
    // A corrected value clears the error.
    clear_field(&mut s);
    typed(&mut s, "3");
    enter(&mut s).run();
    assert_eq!(s.map().objective.alpha, 3.0);
    assert_eq!(s.status(), None);
}

#[test]
fn a_click_and_the_wheel_choose_a_parameters_row() {
    let mut s = session(Map::initial());
    s.ch('p');
    s.run();
    let Some((rows, first)) = s.app.screen().list else {
        panic!("the panel's rows are known")
    };
    s.down((rows.x + 2, rows.y + 3))
        .up((rows.x + 2, rows.y + 3));
    s.run();
    let row = |s: &Session| match s.app.popups().open() {
        Some(Popup::Params(p)) => p.selected(),
        _ => usize::MAX,
    };
    assert_eq!(row(&s), first + 3);
    s.mouse(MouseEventKind::ScrollDown, (rows.x + 2, rows.y));
    s.run();
    assert_eq!(row(&s), first + 4);
}

#[test]
fn save_as_saves_a_map_from_a_read_only_file_elsewhere() {
    let dir = scratch();
    let original = dir.path().join("locked.toml");
    let text = Map::initial().to_toml();
    std::fs::write(&original, &text).expect("written");
    let mut perms = std::fs::metadata(&original).expect("there").permissions();
    perms.set_readonly(true);
    std::fs::set_permissions(&original, perms).expect("read-only");
    let map = Map::load(&original).expect("loads");
    let source = Source::File(original.clone());
    let mut s = Session::start(map, source, options(), (120, 40));
    s.ch('l').ch(' ');
    s.ch('w');
    s.run();
    let said = s.status().unwrap_or_default().to_string();
    assert!(said.contains("save failed"), "{said}");
    assert!(said.contains("W saves under another name"), "{said}");
    assert!(s.dirty());
    // W: the name prompt on the current name.
    s.key(KeyCode::Char('W'), KeyModifiers::SHIFT);
    s.run();
    match s.app.popups().open() {
        Some(Popup::Name(p)) => assert_eq!(p.text(), original.display().to_string()),
        other => panic!("the name prompt, not {other:?}"),
    }
    for _ in 0..".toml".len() {
        s.key(KeyCode::Backspace, KeyModifiers::NONE);
    }
    typed(&mut s, "-copy");
    enter(&mut s).run();
    let copy = dir.path().join("locked-copy.toml");
    assert!(!s.dirty(), "{:?}", s.status());
    assert_eq!(Map::load(&copy).ok().as_ref(), Some(s.map()));
    assert_eq!(std::fs::read_to_string(&original).ok(), Some(text));
}

#[test]
fn n_makes_each_kind_of_map_with_a_path_from_start_to_target() {
    for (kind, presses, name) in [
        ("empty", 0usize, "Empty"),
        ("random", 1, "Random"),
        ("maze", 2, "Maze"),
        ("rooms", 3, "Rooms"),
    ] {
        let mut s = session(Map::initial());
        s.key(KeyCode::Char('N'), KeyModifiers::SHIFT);
        s.run();
        assert_eq!(s.app.focus(), Focus::NewMap, "{kind}");
        // Width 14 typed over the proposed 10, height by steps.
        s.key(KeyCode::Up, KeyModifiers::NONE)
            .key(KeyCode::Up, KeyModifiers::NONE);
        typed(&mut s, "14");
        s.key(KeyCode::Down, KeyModifiers::NONE);
        s.key(KeyCode::Right, KeyModifiers::NONE)
            .key(KeyCode::Right, KeyModifiers::NONE);
        s.key(KeyCode::Down, KeyModifiers::NONE);
        // The kind: empty, then presses to the right.
        for _ in 0..2 {
            s.key(KeyCode::Left, KeyModifiers::NONE);
        }
        for _ in 0..presses {
            s.key(KeyCode::Right, KeyModifiers::NONE);
        }
        enter(&mut s).run();
        let map = s.map();
        assert_eq!((map.width(), map.height()), (14, 12), "{kind}");
        assert!(map.name.starts_with(name), "{kind}: {}", map.name);
        assert!(s.dirty(), "a new map is unsaved");
        assert!(
            s.status().is_some_and(|m| m.starts_with("made ")),
            "{:?}",
            s.status()
        );
        let optimum = evopath_engine::optimum::exact(map).ok().flatten();
        assert!(
            optimum.is_some_and(|o| o.breakdown.feasible),
            "{kind}: a feasible path"
        );
        assert_eq!(map.obstacles().count() == 0, kind == "empty", "{kind}");
        // q asks: the new map is not saved.
        s.ch('q');
        s.run();
        assert_eq!(s.app.focus(), Focus::Question);
    }
}

#[test]
fn help_scrolls_to_its_last_line_and_filters_by_a_word() {
    let mut s = Session::builtin("initial", (80, 24));
    s.ch('?');
    for _ in 0..400 {
        s.ch('j');
    }
    s.run();
    let screen = s.screen();
    assert!(screen.contains("Minimum terminal"), "{screen}");
    assert!(screen.contains("drag S / T"), "{screen}");
    // One k brings the page one row back at once.
    s.ch('k');
    s.run();
    assert!(!s.screen().contains("Minimum terminal"), "{}", s.screen());
    // The wheel scrolls too.
    s.mouse(MouseEventKind::ScrollDown, (10, 10));
    s.run();
    assert!(s.screen().contains("Minimum terminal"));
    // / filters.
    s.ch('/');
    typed(&mut s, "drag");
    enter(&mut s).run();
    let screen = s.screen();
    assert!(screen.contains("drag obstacle"), "{screen}");
    assert!(!screen.contains("quit (asks first"), "{screen}");
    assert_eq!(s.app.focus(), Focus::Help);
}

#[test]
fn m_shows_every_message_whole() {
    let mut s = Session::builtin("initial", (80, 24));
    s.ch('u').ch('c');
    s.key(KeyCode::Esc, KeyModifiers::NONE);
    s.run();
    s.key(KeyCode::Char('M'), KeyModifiers::SHIFT);
    s.run();
    let Some(Popup::Messages(log)) = s.app.popups().open() else {
        panic!("the log is open")
    };
    assert!(
        log.messages().iter().any(|m| m == "nothing to undo"),
        "{:?}",
        log.messages()
    );
    assert!(
        s.screen().contains("nothing to stop (q quits)"),
        "{}",
        s.screen()
    );
}

#[test]
fn tab_lists_the_candidates_and_enter_opens_a_folder_in_the_picker() {
    let dir = scratch();
    let maps = dir.path().join("few");
    std::fs::create_dir_all(&maps).expect("a folder");
    for name in ["alpha.toml", "alps.toml"] {
        std::fs::write(maps.join(name), Map::initial().to_toml()).expect("written");
    }
    let mut s = session(Map::initial());
    s.ch('o');
    typed(&mut s, &format!("{}/al", maps.display()));
    s.key(KeyCode::Tab, KeyModifiers::NONE);
    s.run();
    let said = s.status().unwrap_or_default().to_string();
    assert!(
        said.contains("alpha.toml") && said.contains("alps.toml"),
        "{said}"
    );
    // Enter on the folder lists its maps in the picker.
    for _ in 0.."al".len() + 1 {
        s.key(KeyCode::Backspace, KeyModifiers::NONE);
    }
    enter(&mut s).run();
    let Some(Popup::Picker(p)) = s.app.popups().open() else {
        panic!("the picker stays open: {:?}", s.status())
    };
    assert!(p.text().ends_with("few/"), "{}", p.text());
    assert!(s.screen().contains("alps.toml"), "{}", s.screen());
}

#[test]
fn a_map_opened_from_the_command_line_joins_the_recent_files() {
    let dir = scratch();
    let path = dir.path().join("mine.toml");
    std::fs::write(&path, Map::initial().to_toml()).expect("written");
    let recent = dir.path().join("state").join("recent");
    let options = Options {
        recent: Some(recent.clone()),
        ..options()
    };
    let map = Map::load(&path).expect("loads");
    let s = Session::start(map, Source::File(path.clone()), options, (120, 40));
    let listed = evopath::tui::picker::load_recent(&recent);
    let canonical = std::fs::canonicalize(&path).expect("there");
    assert_eq!(listed, vec![canonical]);
    drop(s);
}

#[test]
fn the_animation_speaks_of_one_frame_a_second() {
    let mut s = session(Map::initial());
    s.ch('a');
    for _ in 0..6 {
        s.ch('-');
    }
    s.run();
    assert_eq!(s.status(), Some("animation: 1 frame a second"));
}

#[test]
fn the_chart_follows_the_animations_frame() {
    let mut s = session(Map::initial());
    let Some(chart) = s.app.screen().chart else {
        panic!("a chart at 120 x 40")
    };
    // Dots of the curves: Braille cells other than the blank one.
    let dots = |s: &Session| {
        s.region(chart)
            .chars()
            .filter(|c| ('\u{2801}'..='\u{28ff}').contains(c))
            .count()
    };
    let whole = dots(&s);
    s.ch('a').ch('g');
    s.run();
    let first = dots(&s);
    assert!(
        first < whole,
        "at the first frame {first} dots, the whole run {whole}"
    );
}
