//! Editing through the real loop: mouse gestures and keys, checked against
//! the resulting map, and undo/redo back to the start.

mod common;

use std::time::Duration;

use common::tui::{Session, scratch};
use evopath::tui::action::Focus;
use evopath::tui::popups::{Popup, Question};
use evopath::tui::worker::Threading;
use evopath::tui::{self, Options};
use evopath_engine::map::{Cell, Map, Source};
use evopath_engine::solver::RunConfig;
use ratatui::crossterm::event::{
    Event, KeyCode, KeyEvent, KeyEventKind, KeyEventState, KeyModifiers, MouseButton,
    MouseEventKind,
};

fn session(map: Map) -> Session {
    session_at(map, Source::Builtin("initial".into()))
}

fn session_at(map: Map, source: Source) -> Session {
    // These tests are about editing: a small fixed budget keeps each of the
    // many replans short (the solvers' quality is tested in solvers.rs).
    let options = Options {
        fixed_elapsed: Some(Duration::from_millis(1)),
        // Built-in maps would look for a recovery file in the working folder;
        // the files these tests use are their own.
        offer_recovery: matches!(source, Source::File(_)),
        ..common::tui::options()
    };
    Session::start(map, source, options, (120, 40))
}

trait Editing {
    fn numbers(&self) -> Vec<usize>;
    fn undo_all(&mut self);
}

impl Editing for Session {
    fn numbers(&self) -> Vec<usize> {
        self.map().obstacle_numbers()
    }

    fn undo_all(&mut self) {
        for _ in 0..50 {
            self.ch('u');
        }
        self.run();
    }
}

fn initial() -> Vec<usize> {
    Map::initial().obstacle_numbers()
}

#[test]
fn click_places_and_removes_an_obstacle() {
    let mut s = session(Map::initial());
    let at = s.cell(4, 5); // cell 55, free
    s.down(at).up(at);
    s.run();
    assert!(s.numbers().contains(&55));
    assert!(s.dirty());
    s.down(at).up(at);
    s.run();
    assert_eq!(s.numbers(), initial());
}

#[test]
fn a_fast_drag_paints_every_cell_between_and_undo_reverts_it() {
    let mut s = session(Map::initial());
    // Row 4 (cells 41..=50) from column 0 to 9 in two events.
    let (a, b, c) = (s.cell(0, 4), s.cell(5, 4), s.cell(9, 4));
    s.down(a).drag(b).drag(c).up(c);
    s.run();
    for n in 41..=50 {
        assert!(s.numbers().contains(&n), "cell {n} not painted");
    }
    // One gesture, one undo.
    s.ch('u');
    s.run();
    assert_eq!(s.numbers(), initial());
    s.key(KeyCode::Char('r'), KeyModifiers::CONTROL);
    s.run();
    assert!(s.numbers().contains(&47));
}

#[test]
fn right_drag_erases() {
    let mut s = session(Map::initial());
    // Column 1, rows 5..=7: 52 is free, 62 and 72 are obstacles.
    let (a, b) = (s.cell(1, 5), s.cell(1, 7));
    s.mouse(MouseEventKind::Down(MouseButton::Right), a)
        .mouse(MouseEventKind::Drag(MouseButton::Right), b)
        .mouse(MouseEventKind::Up(MouseButton::Right), b);
    s.run();
    assert!(!s.numbers().contains(&62) && !s.numbers().contains(&72));
    assert!(!s.numbers().contains(&52), "erasing never adds");
    s.undo_all();
    assert_eq!(s.numbers(), initial());
}

#[test]
fn dragging_a_block_moves_it_as_the_papers_event() {
    let mut s = session(Map::initial());
    // Pick 62 (col 1, row 6) and drop it on 58 (col 7, row 5): 72 follows to 68.
    let (from, mid, to) = (s.cell(1, 6), s.cell(4, 6), s.cell(7, 5));
    s.down(from).drag(mid).drag(to);
    s.run();
    assert!(s.screen().contains('░'), "the ghost shows while dragging");
    s.up(to);
    s.run();
    let modified = Map::builtin("modified").map(|m| m.obstacle_numbers());
    assert_eq!(Some(s.numbers()), modified);
    s.undo_all();
    assert_eq!(s.numbers(), initial());
}

#[test]
fn a_block_that_does_not_fit_snaps_back() {
    let mut s = session(Map::initial());
    // Drop 62,72 onto 66 (col 5, row 6): 76 is an obstacle of another block,
    // and 66 too.
    let (from, to) = (s.cell(1, 6), s.cell(5, 6));
    s.down(from).drag(to).up(to);
    s.run();
    assert_eq!(s.numbers(), initial());
    assert!(s.status().is_some_and(|m| m.contains("snapped back")));
}

#[test]
fn releasing_off_the_grid_ends_the_drag_cleanly() {
    let mut s = session(Map::initial());
    let from = s.cell(1, 6);
    let mid = s.cell(3, 3);
    s.down(from).drag(mid).drag((119, 39)).up((119, 39));
    s.run();
    assert_eq!(s.numbers(), initial());
    assert!(s.app.editor().drag().is_none());
    // Painting that leaves the grid keeps what it painted.
    let a = s.cell(4, 5);
    let b = s.cell(6, 5);
    s.down(a).drag(b).drag((0, 39)).up((0, 39));
    s.run();
    assert!(s.numbers().contains(&55) && s.numbers().contains(&57));
    assert!(s.app.editor().drag().is_none());
}

#[test]
fn dragging_start_and_target_moves_them() {
    let mut s = session(Map::initial());
    let (start, to) = (s.cell(0, 0), s.cell(2, 0));
    s.down(start).drag(to).up(to);
    s.run();
    assert_eq!(s.map().start, Cell::new(2, 0));
    // Onto an obstacle (12 = col 1, row 1): snapped back.
    let (start, wall) = (s.cell(2, 0), s.cell(1, 1));
    s.down(start).drag(wall).up(wall);
    s.run();
    assert_eq!(s.map().start, Cell::new(2, 0));
    let (target, to) = (s.cell(9, 9), s.cell(9, 8));
    s.down(target).drag(to).up(to);
    s.run();
    assert_eq!(s.map().target, Cell::new(9, 8));
    s.undo_all();
    assert_eq!(*s.map(), Map::initial());
    assert!(!s.dirty());
}

#[test]
fn keys_edit_and_undo_back_to_the_start() {
    let mut s = session(Map::initial());
    // Cursor starts at cell 1 (bottom-left). Up 5, right 4: cell 55.
    for _ in 0..4 {
        s.key(KeyCode::Up, KeyModifiers::NONE).ch('l');
    }
    s.ch('k').ch(' ');
    s.run();
    assert!(s.numbers().contains(&55));
    // Carry the block 62,72 with m to 58,68: cursor to 62 (col 1, row 6).
    s.ch('h').ch('h').ch('h').ch('k').ch('m');
    for _ in 0..6 {
        s.ch('l');
    }
    s.ch('j').ch('m');
    s.run();
    assert!(s.numbers().contains(&58) && s.numbers().contains(&68));
    assert!(!s.numbers().contains(&62));
    // Start and target at the cursor (cell 58 is now an obstacle: refused).
    s.ch('s');
    s.run();
    assert_eq!(s.map().start, Cell::new(0, 0));
    s.ch('h').ch('s').ch('k').ch('k').ch('k').ch('t');
    s.run();
    assert_eq!(s.map().start, Cell::new(6, 5));
    assert_eq!(s.map().target, Cell::new(6, 8));
    s.ch('c');
    s.run();
    assert!(s.numbers().is_empty());
    s.undo_all();
    assert_eq!(*s.map(), Map::initial());
    // Redo replays every edit.
    for _ in 0..10 {
        s.key(KeyCode::Char('r'), KeyModifiers::CONTROL);
    }
    s.run();
    assert!(s.numbers().is_empty());
    assert_eq!(s.map().target, Cell::new(6, 8));
}

#[test]
fn key_releases_do_not_count() {
    let mut s = session(Map::initial());
    s.script.push(Event::Key(KeyEvent {
        code: KeyCode::Char(' '),
        modifiers: KeyModifiers::NONE,
        kind: KeyEventKind::Release,
        state: KeyEventState::NONE,
    }));
    s.run();
    assert_eq!(s.numbers(), initial());
}

#[test]
fn quitting_with_unsaved_changes_asks() {
    let mut s = session(Map::initial());
    s.ch('c').ch('q');
    s.run();
    assert!(s.screen().contains("unsaved changes"));
    s.ch('n');
    s.run();
    assert!(!s.app.should_quit());
    s.ch('q').ch('y');
    s.run();
    assert!(s.app.should_quit());
}

#[test]
fn quitting_a_clean_map_needs_no_answer() {
    let mut s = session(Map::initial());
    s.ch('q');
    s.run();
    assert!(s.app.should_quit());
}

#[test]
fn ctrl_c_quits_too() {
    let mut s = session(Map::initial());
    s.key(KeyCode::Char('c'), KeyModifiers::CONTROL);
    s.run();
    assert!(s.app.should_quit());
}

#[test]
fn esc_never_quits_from_any_mode() {
    let mut s = session(Map::initial());
    let esc = |s: &mut Session| {
        s.key(KeyCode::Esc, KeyModifiers::NONE);
    };
    // The main screen, idle and while the animation plays.
    esc(&mut s);
    s.ch('a');
    esc(&mut s);
    s.run();
    assert!(!s.app.should_quit());
    assert_eq!(s.app.animation().frame(), None, "Esc stops the animation");
    // Help, parameters (and a value being typed), picker.
    for open in ['?', 'p', 'o'] {
        s.ch(open);
        esc(&mut s);
        esc(&mut s);
    }
    s.ch('p').key(KeyCode::Enter, KeyModifiers::NONE);
    esc(&mut s);
    esc(&mut s);
    // Carrying a block: Esc puts it back.
    s.ch('k')
        .ch('k')
        .ch('k')
        .ch('k')
        .ch('k')
        .ch('k')
        .ch('l')
        .ch('m');
    esc(&mut s);
    s.run();
    assert!(!s.app.should_quit());
    assert!(s.app.editor().carry().is_none());
    assert_eq!(s.numbers(), initial());
    // The save-as name, then the unsaved-changes question.
    s.ch(' ').ch('w');
    esc(&mut s);
    s.ch('q');
    esc(&mut s);
    esc(&mut s);
    s.run();
    assert!(!s.app.should_quit());
    assert!(s.dirty());
    assert_eq!(s.app.focus(), Focus::Main);
}

#[test]
fn the_too_small_screen_takes_only_resize_v_help_and_quit() {
    let mut s = session(Map::initial());
    let before = s.map().clone();
    let seed = s.app.planning().seed();
    s.script.push(Event::Resize(50, 16));
    for c in [
        ' ', 'c', 'm', 's', 't', 'u', 'r', ']', 'e', 'p', 'o', 'w', 'n', 'a', 'h', 'k',
    ] {
        s.ch(c);
    }
    s.key(KeyCode::Esc, KeyModifiers::NONE)
        .key(KeyCode::Up, KeyModifiers::NONE)
        .key(KeyCode::Char('r'), KeyModifiers::CONTROL);
    s.down((10, 10)).up((10, 10));
    s.run();
    assert!(s.app.screen().too_small.is_some());
    assert_eq!(*s.map(), before);
    assert_eq!(s.app.planning().seed(), seed);
    assert_eq!(s.app.focus(), Focus::Main);
    assert!(!s.app.viewport().numbers() && s.app.animation().frame().is_none());
    assert!(s.screen().contains("terminal too small"));
    // ? opens the help there, any key closes it.
    s.ch('?');
    s.run();
    assert_eq!(s.app.focus(), Focus::Help);
    assert!(s.screen().contains("help"));
    s.ch('x');
    // v: the overlay needs less room (66 x 22 would be the panes').
    s.script.push(Event::Resize(60, 24));
    s.run();
    assert!(s.screen().contains("press v"), "{}", s.screen());
    s.ch('v');
    s.run();
    assert!(s.app.screen().too_small.is_none(), "{}", s.screen());
    s.ch('v');
    s.run();
    assert!(s.app.screen().too_small.is_some());
    s.ch('q');
    s.run();
    assert!(s.app.should_quit());
}

#[test]
fn one_undo_step_per_setting_change() {
    let mut s = session(Map::initial());
    let beta = s.map().objective.beta;
    let gamma = s.map().objective.gamma;
    // beta is row 2: 30 presses up, then 3 down, are one step.
    s.ch('p').key(KeyCode::Down, KeyModifiers::NONE);
    for _ in 0..30 {
        s.key(KeyCode::Right, KeyModifiers::NONE);
    }
    for _ in 0..3 {
        s.key(KeyCode::Left, KeyModifiers::NONE);
    }
    // Another row is another step; and back on beta, a third.
    s.key(KeyCode::Down, KeyModifiers::NONE)
        .key(KeyCode::Right, KeyModifiers::NONE)
        .key(KeyCode::Up, KeyModifiers::NONE)
        .key(KeyCode::Right, KeyModifiers::NONE)
        .key(KeyCode::Esc, KeyModifiers::NONE);
    s.run();
    let raised = s.map().objective.beta;
    assert!((raised - (beta + 2.8)).abs() < 1e-9, "{raised}");
    assert!(s.map().objective.gamma > gamma);
    s.ch('u');
    s.run();
    assert!((s.map().objective.beta - (beta + 2.7)).abs() < 1e-9);
    s.ch('u');
    s.run();
    assert_eq!(s.map().objective.gamma, gamma);
    s.ch('u');
    s.run();
    assert_eq!(s.map().objective.beta, beta);
    assert_eq!(*s.map(), Map::initial());
}

#[test]
fn a_typed_value_sets_the_setting_and_a_bad_one_is_refused() {
    let mut s = session(Map::initial());
    let Some(row) = tui::params::params()
        .iter()
        .position(|p| p.key == "ga.population")
    else {
        panic!("no GA population row");
    };
    s.ch('p');
    for _ in 0..row {
        s.key(KeyCode::Down, KeyModifiers::NONE);
    }
    s.key(KeyCode::Enter, KeyModifiers::NONE);
    for _ in 0..5 {
        s.key(KeyCode::Backspace, KeyModifiers::NONE);
    }
    s.ch('1').ch('x').key(KeyCode::Enter, KeyModifiers::NONE);
    s.run();
    assert!(
        s.status().is_some_and(|m| m.contains("ga.population")),
        "{:?}",
        s.status()
    );
    assert_eq!(s.app.focus(), Focus::Text, "the entry stays open");
    s.key(KeyCode::Backspace, KeyModifiers::NONE)
        .ch('7')
        .key(KeyCode::Enter, KeyModifiers::NONE);
    s.run();
    assert_eq!(s.map().planner.ga.population, 17);
    // A word is read as a string: the mode.
    let Some(mode) = tui::params::params().iter().position(|p| p.key == "mode") else {
        panic!("no mode row");
    };
    for _ in mode..row {
        s.key(KeyCode::Up, KeyModifiers::NONE);
    }
    s.key(KeyCode::Enter, KeyModifiers::NONE);
    for _ in 0..12 {
        s.key(KeyCode::Backspace, KeyModifiers::NONE);
    }
    for c in "continuous".chars() {
        s.ch(c);
    }
    s.key(KeyCode::Enter, KeyModifiers::NONE)
        .key(KeyCode::Esc, KeyModifiers::NONE);
    s.run();
    assert_eq!(
        s.map().planner.mode,
        evopath_engine::map::Mode::Continuous,
        "{:?}",
        s.status()
    );
    // The panel opens again on the row it was left at.
    s.ch('p');
    s.run();
    assert!(matches!(s.app.popups().open(), Some(Popup::Params(p)) if p.selected() == mode));
}

#[test]
fn the_event_step_gives_the_modified_map() {
    let mut s = session(Map::initial());
    s.ch('e');
    s.run();
    let modified = Map::builtin("modified").map(|m| m.obstacle_numbers());
    assert_eq!(Some(s.numbers()), modified);
    assert_eq!(s.app.document().step(), 1);
    s.ch('e');
    s.run();
    assert!(s.status().is_some_and(|m| m.contains("played")));
    s.ch('u');
    s.run();
    assert_eq!(s.numbers(), initial());
    assert_eq!(s.app.document().step(), 0);
}

#[test]
fn parameters_change_the_map_and_undo() {
    let mut s = session(Map::initial());
    s.ch('p');
    // Down to "waypoints m" (row 7) and raise it.
    for _ in 0..7 {
        s.key(KeyCode::Down, KeyModifiers::NONE);
    }
    s.key(KeyCode::Right, KeyModifiers::NONE)
        .key(KeyCode::Esc, KeyModifiers::NONE);
    s.run();
    assert_eq!(s.map().planner.waypoints, 4);
    assert!(s.screen().contains("m 4"));
    s.ch('u');
    s.run();
    assert_eq!(s.map().planner.waypoints, 3);
}

#[test]
fn a_solver_setting_changes_the_map_and_reruns() {
    let mut s = session(Map::initial());
    let Some(row) = tui::params::params()
        .iter()
        .position(|p| p.key == "ga.population")
    else {
        panic!("no GA population row");
    };
    let population = s.map().planner.ga.population;
    let generation = s.app.planning().generation();
    s.ch('p');
    for _ in 0..row {
        s.key(KeyCode::Down, KeyModifiers::NONE);
    }
    s.key(KeyCode::Right, KeyModifiers::NONE);
    s.run();
    assert_eq!(s.map().planner.ga.population, population + 10);
    assert_eq!(s.app.planning().generation(), generation + 1, "one rerun");
    assert!(s.app.planning().answers().iter().all(|slot| !slot.planning));
    // Down past the smallest population: refused by GaSettings::validate,
    // with a status line, and the last good value stays.
    for _ in 0..(population / 10 + 12) {
        s.key(KeyCode::Left, KeyModifiers::NONE);
    }
    s.run();
    let last = s.map().planner.ga.population;
    assert!(last < 20 && s.map().planner.ga.validate().is_ok(), "{last}");
    assert!(
        s.status()
            .is_some_and(|m| m.starts_with("ga.population: ") && m.contains("must be")),
        "{:?}",
        s.status()
    );
    assert!(s.screen().contains("ga.population: "));
    // The presses on one row are one undo step.
    s.key(KeyCode::Esc, KeyModifiers::NONE).ch('u');
    s.run();
    assert_eq!(s.map().planner.ga.population, population);
}

#[test]
fn saving_a_builtin_asks_for_a_name_and_a_failed_save_keeps_the_edits() {
    let scratch = scratch();
    let dir = scratch.path();
    let mut s = session(Map::initial());
    s.ch('c').ch('w');
    s.run();
    assert!(s.screen().contains("save as"));
    // Replace the proposed name with a path that cannot be written.
    for _ in 0..200 {
        s.key(KeyCode::Backspace, KeyModifiers::NONE);
    }
    for c in "/proc/evopath/x".chars() {
        s.ch(c);
    }
    s.key(KeyCode::Enter, KeyModifiers::NONE);
    // Clearing every obstacle leaves the map's event nothing to move.
    s.run();
    assert!(
        s.screen().contains("save without events?"),
        "{}",
        s.screen()
    );
    s.ch('y');
    s.run();
    assert!(s.status().is_some_and(|m| m.contains("save failed")));
    assert!(s.dirty() && s.numbers().is_empty());
    // Now a good one.
    s.ch('w');
    for _ in 0..200 {
        s.key(KeyCode::Backspace, KeyModifiers::NONE);
    }
    let path = dir.join("cleared");
    for c in path.display().to_string().chars() {
        s.ch(c);
    }
    s.key(KeyCode::Enter, KeyModifiers::NONE).ch('y');
    s.run();
    assert!(!s.dirty(), "{:?}", s.status());
    let saved = Map::load(&dir.join("cleared.toml")).map(|m| m.obstacle_numbers());
    assert_eq!(saved.map_err(|e| e.to_string()), Ok(Vec::new()));
}

#[test]
fn the_picker_opens_a_builtin_map() {
    let mut s = session(Map::initial());
    s.ch('o')
        .key(KeyCode::Down, KeyModifiers::NONE)
        .key(KeyCode::Down, KeyModifiers::NONE)
        .key(KeyCode::Enter, KeyModifiers::NONE);
    s.run();
    assert_eq!(Some(s.map().clone()), Map::builtin("ztype"));
}

#[test]
fn the_picker_starts_on_the_open_map_and_takes_the_mouse() {
    let path = std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/maps/ztype.toml"));
    let Ok(map) = Map::load(&path) else {
        panic!("maps/ztype.toml loads")
    };
    let mut s = session_at(map, Source::File(path.clone()));
    s.ch('o');
    s.run();
    let Some(Popup::Picker(p)) = s.app.popups().open() else {
        panic!("the picker is open")
    };
    let (entries, selected) = (p.entries().to_vec(), p.selected());
    assert!(
        s.app.document().is_open(&entries[selected]),
        "{:?}",
        entries[selected]
    );
    assert!(s.screen().contains("(open)"));
    // A click on "initial (built-in)" (the first entry) chooses it, a
    // second click opens it.
    let Some((rows, first)) = s.app.screen().list else {
        panic!("the picker's list is laid out")
    };
    assert_eq!(first, 0);
    let at = (rows.x + 3, rows.y);
    s.down(at).up(at);
    s.run();
    assert!(matches!(
        s.app.popups().open(),
        Some(Popup::Picker(p)) if p.selected() == 0
    ));
    s.down(at).up(at);
    s.run();
    assert_eq!(
        *s.app.document().source(),
        Source::Builtin("initial".into())
    );
    assert_eq!(*s.map(), Map::initial());
}

#[test]
fn the_picker_opens_a_typed_path_completed_with_tab_and_remembers_it() {
    let scratch = scratch();
    let dir = scratch.path();
    let file = dir.join("mymap.toml");
    let Some(ztype) = Map::builtin("ztype") else {
        panic!("the built-in ztype map")
    };
    ztype.save(&file).unwrap();
    let recent = dir.join("state/recent");
    let options = Options {
        recent: Some(recent.clone()),
        ..common::tui::options()
    };
    let initial = Source::Builtin("initial".into());
    let mut s = Session::start(Map::initial(), initial, options, (120, 40));
    s.ch('o');
    // Letters type (q and o do not close the picker); Tab completes.
    for c in format!("{}/my", dir.display()).chars() {
        s.ch(c);
    }
    s.key(KeyCode::Tab, KeyModifiers::NONE);
    s.run();
    let Some(Popup::Picker(p)) = s.app.popups().open() else {
        panic!("the picker is open")
    };
    assert_eq!(p.text(), file.display().to_string());
    assert!(s.screen().contains("nothing matches"), "{}", s.screen());
    s.key(KeyCode::Enter, KeyModifiers::NONE);
    s.run();
    assert_eq!(*s.app.document().source(), Source::File(file.clone()));
    assert_eq!(s.map().name, ztype.name);
    // Next time the picker lists it among the recent files.
    s.ch('o');
    s.run();
    let Some(Popup::Picker(p)) = s.app.popups().open() else {
        panic!("the picker is open")
    };
    let entries = p.entries();
    let listed = entries.iter().any(|e| {
        matches!(e, Source::File(p)
        if std::fs::canonicalize(p).ok() == std::fs::canonicalize(&file).ok())
    });
    assert!(listed, "{entries:?}");
}

/// Type `text` into the save-as box, replacing what it proposes.
fn save_as(s: &mut Session, text: &str) {
    s.ch('w');
    for _ in 0..300 {
        s.key(KeyCode::Backspace, KeyModifiers::NONE);
    }
    for c in text.chars() {
        s.ch(c);
    }
    s.key(KeyCode::Enter, KeyModifiers::NONE);
    s.run();
}

#[test]
fn saving_over_another_file_asks_first_naming_it() {
    let scratch = scratch();
    let dir = scratch.path();
    let mine = dir.join("mine.toml");
    std::fs::write(&mine, "# hand-written\n").unwrap();
    let mut s = session(Map::builtin("ztype").unwrap());
    let at = s.cell(0, 9);
    s.down(at).up(at);
    save_as(&mut s, &mine.display().to_string());
    assert!(s.screen().contains("replace?"), "{}", s.screen());
    assert!(s.screen().contains("mine.toml"));
    s.ch('n');
    s.run();
    assert_eq!(std::fs::read_to_string(&mine).unwrap(), "# hand-written\n");
    assert!(s.dirty());
    save_as(&mut s, &mine.display().to_string());
    s.ch('y');
    s.run();
    assert!(!s.dirty(), "{:?}", s.status());
    assert_eq!(Map::load(&mine).unwrap(), *s.map());
    // Now it is this map's own file: `w` saves without asking.
    s.down(at).up(at).ch('w');
    s.run();
    assert!(!s.dirty(), "{:?}", s.status());
}

#[test]
fn dropping_events_is_asked_and_names_them() {
    let scratch = scratch();
    let dir = scratch.path();
    let mut s = session(Map::initial());
    s.ch('c');
    save_as(&mut s, &dir.join("cleared.toml").display().to_string());
    let screen = s.screen();
    assert!(screen.contains("save without events?"), "{screen}");
    assert!(
        matches!(
            s.app.popups().open(),
            Some(Popup::Question(Question::DropEvents { what, .. }))
                if what == "1 event at step 1"
        ),
        "{:?}",
        s.app.popups().open()
    );
    s.ch('n');
    s.run();
    assert!(!dir.join("cleared.toml").exists());
    assert!(s.dirty() && !s.map().events.is_empty());
}

#[test]
fn an_empty_name_or_a_folder_is_not_saved() {
    let scratch = scratch();
    let dir = scratch.path();
    let mut s = session(Map::builtin("ztype").unwrap());
    let at = s.cell(0, 9);
    s.down(at).up(at);
    save_as(&mut s, "   ");
    assert!(s.screen().contains("save as"), "the box stays open");
    assert!(s.status().is_some_and(|m| m.contains("type a file name")));
    s.key(KeyCode::Esc, KeyModifiers::NONE);
    s.run();
    save_as(&mut s, &format!("{}/", dir.display()));
    assert!(
        s.status().is_some_and(|m| m.contains("is a folder")),
        "{:?}",
        s.status()
    );
    s.key(KeyCode::Esc, KeyModifiers::NONE);
    s.run();
    assert!(
        std::fs::read_dir(dir).unwrap().next().is_none(),
        "nothing written"
    );
    assert!(s.dirty());
}

#[test]
fn a_signal_ends_the_loop_and_the_edits_recover_next_time() {
    let scratch = scratch();
    let dir = scratch.path();
    let file = dir.join("z.toml");
    std::fs::write(&file, evopath_engine::map::BUILTIN[2].1).unwrap();
    let source = Source::File(file.clone());
    let mut s = session_at(Map::load(&file).unwrap(), source.clone());
    let at = s.cell(0, 9);
    s.down(at).up(at);
    s.script.events.push_back(tui::LoopEvent::Signal(15));
    s.ch('c'); // never reached: the signal ends the loop first
    s.run();
    assert!(s.app.should_quit());
    assert_eq!(s.app.signalled(), Some(15));
    assert!(s.dirty());
    let edited = s.map().clone();
    let path = tui::recovery::write(&edited, &source).unwrap();
    assert_eq!(path, dir.join("z.toml.recover"));
    assert_eq!(
        Map::load(&file).unwrap(),
        Map::builtin("ztype").unwrap(),
        "the file is untouched"
    );

    // Opened again: the recovery file is offered; `n` keeps it.
    let mut s = session_at(Map::load(&file).unwrap(), source.clone());
    assert!(s.screen().contains("recover?"), "{}", s.screen());
    s.ch('n');
    s.run();
    assert!(path.exists());
    assert!(!s.dirty());
    // `y` opens the edits as unsaved changes; saving removes the file.
    let mut s = session_at(Map::load(&file).unwrap(), source);
    s.ch('y');
    s.run();
    assert_eq!(*s.map(), edited);
    assert!(s.dirty());
    s.ch('w');
    s.run();
    assert!(!s.dirty(), "{:?}", s.status());
    assert_eq!(Map::load(&file).unwrap(), edited);
    assert!(!path.exists());
}

#[test]
fn one_geometry_per_map_version_and_no_optimum_rerun_for_solver_settings() {
    let mut s = session(Map::initial());
    assert_eq!(
        (
            s.app.planning().geometries(),
            s.app.planning().optimum_requests()
        ),
        (1, 1)
    );
    // An edit: one new geometry for all four lanes, one new optimum.
    let at = s.cell(4, 5);
    s.down(at).up(at);
    s.run();
    assert_eq!(
        (
            s.app.planning().geometries(),
            s.app.planning().optimum_requests()
        ),
        (2, 2)
    );
    // A solver setting and a new seed: the same geometry, the same optimum.
    let Some(row) = tui::params::params()
        .iter()
        .position(|p| p.key == "ga.population")
    else {
        panic!("no GA population row");
    };
    s.ch('p');
    for _ in 0..row {
        s.key(KeyCode::Down, KeyModifiers::NONE);
    }
    s.key(KeyCode::Right, KeyModifiers::NONE)
        .key(KeyCode::Esc, KeyModifiers::NONE)
        .ch('r');
    s.run();
    assert!(s.app.planning().generation() >= 4, "the solvers reran");
    assert_eq!(
        (
            s.app.planning().geometries(),
            s.app.planning().optimum_requests()
        ),
        (2, 2)
    );
    // A weight: the same geometry (k unchanged), a new optimum. The panel
    // opens on the row it was left at.
    let Some(alpha) = tui::params::params().iter().position(|p| p.key == "alpha") else {
        panic!("no alpha row");
    };
    let n = tui::params::params().len();
    s.ch('p');
    for _ in 0..(alpha + n - row) % n {
        s.key(KeyCode::Down, KeyModifiers::NONE);
    }
    s.key(KeyCode::Right, KeyModifiers::NONE)
        .key(KeyCode::Esc, KeyModifiers::NONE);
    s.run();
    assert_eq!(
        (
            s.app.planning().geometries(),
            s.app.planning().optimum_requests()
        ),
        (2, 3)
    );
    // Undo back to the first map: a new version again.
    s.undo_all();
    assert_eq!(*s.map(), Map::initial());
    assert_eq!(s.app.planning().geometries(), 3);
}

/// Options with the worker's lanes in threads, as on a real terminal.
fn threaded() -> Options {
    Options {
        threading: Threading::Threads,
        limits: RunConfig {
            max_evaluations: Some(500),
            ..RunConfig::default()
        },
        ..common::tui::options()
    }
}

#[test]
fn opening_a_file_loads_in_the_background() {
    let scratch = scratch();
    let dir = scratch.path();
    let file = dir.join("z.toml");
    std::fs::write(&file, evopath_engine::map::BUILTIN[2].1).unwrap();
    let initial = Source::Builtin("initial".into());
    let mut s = Session::start(Map::initial(), initial, threaded(), (120, 40));
    s.app.open(Source::File(file.clone()));
    // The loop goes on while the file loads; the map changes when it arrives.
    assert_eq!(
        s.app.document().opening(),
        Some(&Source::File(file.clone()))
    );
    assert_eq!(*s.map(), Map::initial());
    let until = std::time::Instant::now() + Duration::from_secs(20);
    while s.app.document().opening().is_some() && std::time::Instant::now() < until {
        s.run();
        std::thread::sleep(Duration::from_millis(10));
    }
    assert_eq!(Some(s.map().clone()), Map::builtin("ztype"));
    assert_eq!(*s.app.document().source(), Source::File(file));
}

#[test]
fn x_exports_the_screen_as_svg_and_never_over_a_file() {
    let mut s = session(Map::initial());
    let dir = s.dir.path().join("export");
    std::fs::create_dir_all(&dir).unwrap();
    let first = dir.join("initial-environment-screen-1.svg");
    std::fs::write(&first, "mine").unwrap();
    s.ch('x');
    s.run();
    let second = dir.join("initial-environment-screen-2.svg");
    assert_eq!(
        s.status(),
        Some(format!("wrote {}", second.display()).as_str())
    );
    assert_eq!(std::fs::read_to_string(&first).unwrap(), "mine");
    let svg = std::fs::read_to_string(&second).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let words: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(str::trim))
        .collect();
    // The panes' titles and the results table, as on the screen.
    for w in ["PS", "GA", "PSO", "Initial"] {
        assert!(words.contains(&w), "{w} in {words:?}");
    }
    assert!(words.len() > 50, "{}", words.len());
    let root = doc.root_element();
    assert_eq!(root.attribute("width"), Some("1080"), "120 columns of 9 px");
    assert_eq!(root.attribute("height"), Some("720"), "40 rows of 18 px");
    // The message of the export is on the next frame, not in the picture.
    assert!(s.screen().contains("wrote"), "{}", s.screen());
}

/// The frames of a GIF and its size.
fn gif_frames(path: &std::path::Path) -> (usize, (u16, u16)) {
    let bytes = std::fs::read(path).unwrap();
    let mut d = gif::DecodeOptions::new()
        .read_info(&bytes[..])
        .expect("a GIF");
    let size = (d.width(), d.height());
    let mut n = 0;
    while d.read_next_frame().expect("a frame").is_some() {
        n += 1;
    }
    (n, size)
}

#[test]
fn capital_x_exports_the_search_or_the_drive_as_a_gif_never_over_a_file() {
    let mut s = session(Map::initial());
    let dir = s.dir.path().join("export");
    std::fs::create_dir_all(&dir).unwrap();
    let first = dir.join("initial-environment-search-1.gif");
    std::fs::write(&first, "mine").unwrap();
    s.ch('X');
    s.run();
    let search = dir.join("initial-environment-search-2.gif");
    let said = s.status().unwrap_or_default().to_string();
    assert!(
        said.starts_with(&format!("wrote {} (", search.display()))
            && said.contains("of the search, seed 1"),
        "{said}"
    );
    assert_eq!(std::fs::read_to_string(&first).unwrap(), "mine");
    let (frames, size) = gif_frames(&search);
    assert!(frames > 1, "{frames} frames");
    assert_eq!(size, (1200, 500), "three panels");
    // Once robots are started, X makes the drive.
    s.ch('G');
    s.run();
    assert!(s.app.drive().robots().is_some());
    s.ch('X');
    s.run();
    let drive = dir.join("initial-environment-drive-1.gif");
    let said = s.status().unwrap_or_default().to_string();
    assert!(said.contains("frames of the drive"), "{said}");
    let (frames, _) = gif_frames(&drive);
    // A frame a tick of the longest of the three drives, with the
    // session's limits and seed.
    let limits = s.app.options().limits.for_run(1, None);
    let ticks = (evopath_engine::solver::Algorithm::ALL.iter())
        .map(|&a| {
            let method = evopath_engine::drive::Method::Solver(a);
            let mut d =
                evopath_engine::drive::Drive::new(&Map::initial(), method, limits.clone()).unwrap();
            d.run();
            d.report().ticks as usize
        })
        .max();
    assert_eq!(Some(frames), ticks);
}

#[test]
fn g_plays_and_pauses_the_drive_and_dot_runs_one_tick() {
    let mut s = session(Map::initial());
    s.ch('g');
    s.run();
    let d = s.app.drive().robots().expect("g starts a drive");
    assert!(d.playing);
    assert_eq!(d.ticks, 0, "no tick before the clock's");
    s.script.tick();
    s.script.tick();
    s.run();
    assert_eq!(s.app.drive().robots().map(|d| d.ticks), Some(2));
    s.ch('g');
    s.script.tick();
    s.run();
    let d = s.app.drive().robots().expect("still there");
    assert!(!d.playing, "g pauses");
    assert_eq!(d.ticks, 2, "a paused drive ignores the clock");
    s.ch('.');
    s.run();
    let d = s.app.drive().robots().expect("still there");
    assert_eq!(d.ticks, 3);
    assert!(!d.playing);
    // Each pane's robot left S along its plan.
    for drive in d.drives() {
        assert!(drive.length() > 0.0, "{} moved", drive.method());
        assert_eq!(drive.tick(), 3);
    }
    // Ticks 0, 1 and 2 have run: the screen numbers them as drive --json.
    assert!(s.screen().contains("tick 2"), "{}", s.screen());
    assert!(!s.screen().contains("tick 3"));
}

#[test]
fn plus_and_minus_change_the_speed_and_capital_g_goes_back_to_tick_0() {
    let mut s = session(Map::initial());
    s.ch('.').ch('.');
    s.run();
    let speed = |s: &Session| s.app.drive().robots().map(|d| d.ticks_per_second());
    assert_eq!(speed(&s), Some(4));
    s.ch('+').ch('+');
    s.run();
    assert_eq!(speed(&s), Some(16));
    s.ch('-');
    s.run();
    assert_eq!(speed(&s), Some(8));
    s.ch('=');
    s.run();
    assert_eq!(speed(&s), Some(16), "= is + without shift");
    s.key(KeyCode::Char('G'), KeyModifiers::SHIFT);
    s.run();
    let d = s.app.drive().robots().expect("G keeps the drive");
    assert_eq!(d.ticks, 0);
    assert!(
        d.drives()
            .iter()
            .all(|x| x.tick() == 0 && x.length() == 0.0)
    );
    assert_eq!(d.ticks_per_second(), 16, "the speed stays");
    s.key(KeyCode::Esc, KeyModifiers::NONE);
    s.run();
    assert!(s.app.drive().robots().is_none(), "Esc stops the drive");
    assert!(s.screen().contains("drive stopped"));
}

#[test]
fn an_edit_during_a_drive_reaches_every_world_at_the_next_tick() {
    let mut s = session(Map::initial());
    for _ in 0..3 {
        s.ch('.');
    }
    s.run();
    let at = s.cell(4, 5); // cell 55, free
    s.down(at).up(at);
    s.run();
    let d = s.app.drive().robots().expect("the drive goes on");
    assert_eq!(d.ticks, 3, "an edit keeps the tick");
    let c = Cell::new(4, 5);
    assert!(d.drives().iter().all(|x| x.world().is_obstacle(c)));
    // Moving the start is not an obstacle edit: the drive starts again.
    s.ch('l');
    s.ch('s');
    s.run();
    assert_eq!(s.app.drive().robots().map(|d| d.ticks), Some(0));
    assert!(s.screen().contains("the drive starts again"));
    s.ch(']');
    s.run();
    assert_eq!(
        s.app.drive().robots().map(|d| d.ticks),
        Some(0),
        "a new seed too"
    );
}

#[test]
fn the_animation_pauses_steps_and_changes_speed() {
    let mut s = session(Map::initial());
    s.ch('a');
    s.run();
    assert_eq!(s.app.animation().frame(), Some(0));
    let fps = s.app.animation().frames_per_second();
    s.ch('+');
    s.run();
    assert!(s.app.animation().frames_per_second() > fps);
    s.ch('g');
    s.script.tick();
    s.run();
    assert!(s.app.animation().paused());
    assert_eq!(
        s.app.animation().frame(),
        Some(0),
        "paused: the clock does not move it"
    );
    s.ch('.').ch('.');
    s.run();
    assert_eq!(s.app.animation().frame(), Some(2), ". steps one iteration");
    s.ch('g');
    s.script.tick();
    s.run();
    assert_eq!(s.app.animation().frame(), Some(3), "g resumes");
    assert!(
        s.app.drive().robots().is_none(),
        "the keys went to the animation"
    );
}

#[test]
fn a_drive_tick_runs_off_the_ui_thread() {
    let initial = Source::Builtin("initial".into());
    let mut s = Session::start(Map::initial(), initial, threaded(), (120, 40));
    s.ch('.').run();
    // The key returned at once; the tick's replans come back as an event.
    let until = std::time::Instant::now() + Duration::from_secs(30);
    while s.app.drive().robots().is_some_and(|d| d.ticks == 0) && std::time::Instant::now() < until
    {
        s.run();
        std::thread::sleep(Duration::from_millis(10));
    }
    let d = s.app.drive().robots().expect("a drive");
    assert_eq!(d.ticks, 1);
    assert!(!d.stepping);
    assert!(d.drives().iter().all(|x| x.tick() == 1 && x.length() > 0.0));
}
