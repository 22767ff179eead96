//! Rendered frames of the TUI on a `TestBackend`, through the real loop.
//!
//! Frames are reproducible: fixed seed, synchronous planning, a small fixed
//! budget and a fixed run time (the harness, `tests/common/tui.rs`). Each
//! snapshot shows what its test is about: whole screens mask the evaluation
//! and iteration counts and the chart's plot (the chart tests show it), so a
//! change of solver tuning that keeps the results rewrites only the chart
//! snapshots. The `_in_colour` snapshots are of colours and styles too: each
//! row's symbols, then its runs of one style. Regenerate with
//! `INSTA_UPDATE=always cargo test --test tui_snapshots` and review the diff.

mod common;

use std::time::Duration;

use common::tui::{Masked, Session, code, key, mouse, options};
use evopath::tui::{self, Options};
use evopath_engine::map::{Cell, Map, Source};
use evopath_engine::solver::RunConfig;
use ratatui::crossterm::event::{Event, KeyCode, MouseButton, MouseEventKind};
use ratatui::layout::Rect;

/// The app on a test terminal, on the initial map's source.
fn shot(map: Map, w: u16, h: u16, opts: Options) -> Session {
    Session::start(map, Source::Builtin("initial".into()), opts, (w, h))
}

fn frame(map: &str, w: u16, h: u16, events: Vec<Event>) -> String {
    Session::builtin(map, (w, h)).events(events).masked()
}

/// The initial map with its start walled in: no path is feasible.
fn walled_in() -> Map {
    let mut map = Map::initial();
    for (col, row) in [(1, 0), (0, 1), (1, 1)] {
        map.set_obstacle(Cell::new(col, row), true);
    }
    map
}

#[test]
fn default_screen_120x40() {
    insta::assert_snapshot!(frame("initial", 120, 40, vec![]));
}

#[test]
fn default_screen_80x24() {
    insta::assert_snapshot!(frame("initial", 80, 24, vec![]));
}

#[test]
fn default_screen_200x50_shares_the_height() {
    let s = Session::builtin("initial", (200, 50));
    let chart = s.app.screen().chart.map_or(0, |c| c.height);
    assert!(chart >= 12, "the chart has {chart} rows");
    insta::assert_snapshot!(s.masked());
}

#[test]
fn ascii_screen_120x40() {
    let opts = Options {
        ascii: true,
        ..options()
    };
    let map = Map::builtin("ztype").unwrap_or_else(Map::initial);
    insta::assert_snapshot!(shot(map, 120, 40, opts).masked());
}

#[test]
fn overlay_view() {
    insta::assert_snapshot!(frame("initial", 120, 40, vec![key('v')]));
}

#[test]
fn help_page() {
    let s = Session::builtin("initial", (120, 40));
    let area = s.app.screen().area;
    let mut s = s;
    s.events(vec![key('?')]);
    let help = tui::ui::help_area(tui::ui::body(area));
    let screen = s.masked_around(Some(help));
    assert!(screen.contains("What you are looking at"), "{screen}");
    insta::assert_snapshot!(screen);
}

#[test]
fn parameters_panel() {
    // Open the panel, go to beta and raise it once.
    insta::assert_snapshot!(frame(
        "initial",
        120,
        40,
        vec![key('p'), code(KeyCode::Down), code(KeyCode::Right)]
    ));
}

#[test]
fn parameters_panel_at_80x24_leaves_the_results_visible() {
    let mut s = Session::builtin("initial", (80, 24));
    // Far down the list: the panel scrolls and says where it is.
    let mut events = vec![key('p')];
    events.extend(std::iter::repeat_n(code(KeyCode::Down), 20));
    s.events(events);
    let screen = s.masked();
    assert!(screen.contains("results"), "{screen}");
    assert!(screen.contains("o PS") && screen.contains("exact"));
    assert!(screen.contains("21 of"), "{screen}");
    insta::assert_snapshot!(screen);
}

#[test]
fn a_typed_parameter_value() {
    let mut events = vec![key('p'), code(KeyCode::Enter), code(KeyCode::Backspace)];
    events.extend("2.5".chars().map(key));
    insta::assert_snapshot!(frame("initial", 120, 40, events));
}

#[test]
fn the_picker_with_a_typed_path() {
    let mut s = Session::builtin("initial", (120, 40));
    s.events("omaps/z".chars().map(key).collect());
    let picker = |s: &Session| {
        let Some((rows, _)) = s.app.screen().list else {
            panic!("the picker is open")
        };
        s.region(Rect::new(
            rows.x - 1,
            rows.y - 3,
            rows.width + 2,
            rows.height + 4,
        ))
    };
    let typed = picker(&s);
    assert!(typed.contains("path or filter: maps/z_"), "{typed}");
    assert!(typed.contains("maps/ztype.toml") && !typed.contains("maps/initial.toml"));
    s.events(vec![code(KeyCode::Tab)]);
    let completed = picker(&s);
    assert!(
        completed.contains("path or filter: maps/ztype.toml_"),
        "{completed}"
    );
    insta::assert_snapshot!(format!("{typed}{completed}"));
}

#[test]
fn the_picker_lists_every_source_and_marks_the_open_map() {
    let mut s = Session::builtin("initial", (120, 40));
    s.events(vec![key('o')]);
    let Some((rows, _)) = s.app.screen().list else {
        panic!("the picker is open")
    };
    let screen = s.region(Rect::new(
        rows.x - 1,
        rows.y - 3,
        rows.width + 2,
        rows.height + 4,
    ));
    assert!(screen.contains("● initial (built-in)  (open)"), "{screen}");
    assert!(screen.contains("maps/initial.toml") && !screen.contains("Cargo.toml"));
    insta::assert_snapshot!(screen);
}

#[test]
fn cell_numbers_under_a_path() {
    let mut s = Session::builtin("initial", (120, 40));
    s.events(vec![key('n')]);
    let rows = s.rows();
    let map = s.map();
    let g = s.app.screen().grids[0];
    // Every number reads whole in its cell, paths and waypoints or not.
    for i in 0..map.cells() {
        let c = map.cell_at(i);
        if c == map.start || c == map.target {
            continue;
        }
        let r = g.rect(c);
        let text: String = rows[usize::from(r.y)]
            .iter()
            .skip(usize::from(r.x))
            .take(usize::from(r.width))
            .map(String::as_str)
            .collect();
        let n = map.number(c).to_string();
        assert!(text.ends_with(&n), "cell {n} reads {text:?}");
    }
    insta::assert_snapshot!(s.region(s.app.screen().panes[0]));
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
    insta::assert_snapshot!(frame("initial", 120, 40, events));
}

#[test]
fn too_small_screen() {
    insta::assert_snapshot!(frame("initial", 50, 12, vec![]));
}

#[test]
fn too_small_screen_that_the_overlay_fits() {
    let screen = frame("initial", 64, 24, vec![]);
    assert!(screen.contains("needs only 60 x 22"), "{screen}");
    insta::assert_snapshot!(screen);
}

#[test]
fn unsaved_quit_question() {
    insta::assert_snapshot!(frame("initial", 80, 24, vec![key('c'), key('q')]));
}

#[test]
fn dynamic_step_applied() {
    // The initial map's step 1: obstacle 62,72 moves to 58,68.
    insta::assert_snapshot!(frame("initial", 120, 40, vec![key('e')]));
}

#[test]
fn status_line_with_a_cursor_readout() {
    let mut s = Session::builtin("initial", (120, 40));
    // The cursor two right and one up: cell 13, an obstacle; then the
    // mouse over the obstacle cell 62 (col 1, row 6) in the GA pane.
    s.events(vec![key('l'), key('l'), key('k')]);
    let status = s.app.screen().status;
    let cursor = s.region(status);
    assert!(
        cursor.contains("cursor: cell 13 (col 2, row 1) obstacle"),
        "{cursor}"
    );
    let r = s.app.screen().grids[1].rect(Cell::new(1, 6));
    s.events(vec![mouse(MouseEventKind::Moved, r.x, r.y)]);
    let hover = s.region(status);
    assert!(
        hover.contains("mouse: cell 62 (col 1, row 6) obstacle"),
        "{hover}"
    );
    // A waypoint names its solvers.
    let Some(w) = s.app.planning().answers()[0]
        .run
        .as_ref()
        .and_then(|r| r.breakdown.points.get(1).copied())
    else {
        panic!("a PS path")
    };
    let c = s.map().cell_of_point(&w);
    let r = s.app.screen().grids[0].rect(c);
    s.events(vec![mouse(MouseEventKind::Moved, r.x, r.y)]);
    let waypoint = s.region(status);
    assert!(waypoint.contains("waypoint of PS"), "{waypoint}");
    insta::assert_snapshot!(format!("{cursor}{hover}{waypoint}"));
}

#[test]
fn a_message_has_its_own_line_and_expires() {
    let opts = Options {
        message_time: Duration::ZERO,
        ..options()
    };
    let mut s = shot(Map::initial(), 120, 40, opts);
    s.events(vec![key('e')]);
    let status = s.app.screen().status;
    let shown = s.region(status);
    // Once every solver has answered, "replanning" says it is done.
    assert!(shown.contains("event step 1 of 1: replanned"), "{shown}");
    let title = s.region(s.app.screen().title);
    assert!(
        title.contains("step 1/1"),
        "the title keeps its fields: {title}"
    );
    s.script.tick();
    s.events(vec![]);
    let after = s.region(status);
    assert!(!after.contains("event step"), "{after}");
    assert!(after.contains("cursor: cell 1"), "{after}");
    insta::assert_snapshot!(format!("{shown}{after}"));
}

#[test]
fn a_long_message_goes_on_over_the_key_bar() {
    // Cell numbers of a 100-cell map need 3 columns; these cells have 2.
    let mut s = Session::builtin("initial", (66, 22));
    s.events(vec![key('n')]);
    let screen = s.app.screen();
    let rows = s.region(screen.status.union(screen.keybar));
    let said = s.status().unwrap_or_default().to_string();
    let words: String = rows.split_whitespace().collect::<Vec<_>>().join(" ");
    for word in said.split_whitespace() {
        assert!(words.contains(word), "{word:?} of {said:?} in {rows}");
    }
    assert!(!rows.contains('…'), "{rows}");
    insta::assert_snapshot!(rows);
}

#[test]
fn the_message_log() {
    // M: every message of the session, whole, the newest last.
    let mut s = Session::builtin("initial", (80, 24));
    s.events(vec![key('n'), key('u'), key('M')]);
    let screen = s.screen();
    assert!(screen.contains("cell numbers need cells 3 columns wide: widen the terminal or"));
    assert!(screen.contains("nothing to undo"));
    insta::assert_snapshot!(s.masked_around(Some(ui_help_area(&s))));
}

/// Where the help page and the message log are drawn.
fn ui_help_area(s: &Session) -> Rect {
    evopath::tui::ui::help_area(evopath::tui::ui::body(s.app.screen().area))
}

#[test]
fn help_filtered_by_a_word() {
    let mut s = Session::builtin("initial", (120, 40));
    let mut keys = vec![key('?'), key('/')];
    keys.extend("drive".chars().map(key));
    keys.push(common::tui::code(KeyCode::Enter));
    s.events(keys);
    let screen = s.screen();
    assert!(screen.contains("lines with \"drive\""), "{screen}");
    assert!(!screen.contains("toggle an obstacle"), "{screen}");
    insta::assert_snapshot!(s.masked_around(Some(ui_help_area(&s))));
}

#[test]
fn the_new_map_form() {
    let mut s = Session::builtin("initial", (120, 40));
    s.events(vec![key('N'), key('l'), common::tui::code(KeyCode::Down)]);
    let screen = s.screen();
    assert!(screen.contains("new map"), "{screen}");
    assert!(screen.contains("rooms"), "{screen}");
    let body = evopath::tui::ui::body(s.app.screen().area);
    let form = evopath::tui::ui::centred(body, 64, 9);
    insta::assert_snapshot!(s.masked_around(Some(form)));
}

#[test]
fn an_infeasible_path() {
    let s = shot(walled_in(), 120, 40, options());
    assert!(
        s.app
            .planning()
            .answers()
            .iter()
            .all(|slot| slot.run.as_ref().is_some_and(|r| !r.breakdown.feasible))
    );
    let r = s.app.screen().panes[0];
    let top = Rect::new(0, r.y, 120, r.height);
    let panes = s.region(top);
    assert!(panes.contains("INFEASIBLE: crosses obstacles"), "{panes}");
    let legend = s.region(s.app.screen().legend);
    assert!(legend.contains("infeasible path"), "{legend}");
    insta::assert_snapshot!(format!("{panes}{legend}"));
}

#[test]
fn an_infeasible_path_and_the_cursor_in_colour() {
    // Colours and styles, not symbols only: the infeasible path in red
    // dashes over the obstacles, S and T, and the cursor (reversed) on S.
    let opts = Options {
        color: true,
        ..options()
    };
    let s = shot(walled_in(), 120, 40, opts);
    let grid = s.app.screen().grids[0].area;
    let styles = s.styles(grid);
    assert!(styles.contains("fg=LightRed"), "{styles}");
    assert!(styles.contains("REVERSED"), "{styles}");
    insta::assert_snapshot!(styles);
}

#[test]
fn a_moving_obstacle_during_a_drive_in_colour() {
    // The patrol map's moving block is shaded apart from the fixed
    // obstacles; each robot sits on S in its solver's colour.
    let opts = Options {
        color: true,
        ..options()
    };
    let map = Map::builtin("patrol").unwrap_or_else(Map::initial);
    let mut s = shot(map, 120, 40, opts);
    s.events(vec![key('G'), key('.'), key('.')]);
    let grid = s.app.screen().grids[0].area;
    let styles = s.styles(grid);
    assert!(styles.contains("fg=Black bg=Gray"), "the mover: {styles}");
    assert!(styles.contains('@') && styles.contains("fg=Black bg=Cyan BOLD"));
    insta::assert_snapshot!(styles);
}

#[test]
fn the_chart_before_any_feasible_path() {
    let s = shot(walled_in(), 120, 40, options());
    let Some(chart) = s.app.screen().chart else {
        panic!("a chart at 120 x 40")
    };
    let text = s.region(chart);
    assert!(text.contains("no feasible path yet"), "{text}");
    assert!(text.contains("infeas"), "{text}");
    insta::assert_snapshot!(text);
}

#[test]
fn the_chart_shows_the_gap_of_ps_on_the_ztype_map() {
    // Seed 16 without the window move and the fewest-links start: PS ends
    // at 22.253 (+1.47%), GA at the optimum 21.931.
    let opts = Options {
        seed: 16,
        ..options()
    };
    let mut map = Map::builtin("ztype").unwrap_or_else(Map::initial);
    for (window, links) in [
        (
            &mut map.planner.ps.ext.window,
            &mut map.planner.ps.ext.links_start,
        ),
        (
            &mut map.planner.ga.ext.window,
            &mut map.planner.ga.ext.links_start,
        ),
        (
            &mut map.planner.pso.ext.window,
            &mut map.planner.pso.ext.links_start,
        ),
    ] {
        *window = 0;
        *links = false;
    }
    let s = shot(map, 120, 40, opts);
    let Some(chart) = s.app.screen().chart else {
        panic!("a chart at 120 x 40")
    };
    let text = s.region(chart);
    let row_of = |needle: &str| {
        text.lines()
            .position(|l| l.contains(needle))
            .unwrap_or_else(|| panic!("{needle:?} not in\n{text}"))
    };
    let ps = row_of("o PS ");
    let optimum = row_of("┤⠤");
    assert!(
        optimum >= ps + 3,
        "PS ends {} rows above the optimum\n{text}",
        optimum - ps
    );
    insta::assert_snapshot!(text);
}

#[test]
fn animation_frame() {
    // The real runs' recorded frames, a few ticks into the animation: each
    // pane shows its solver's best path so far and its candidates (PS poll
    // points, GA population, PSO swarm) at that iteration.
    // A budget that leaves every solver a few iterations after its window
    // moves (each costs up to a few thousand evaluations).
    let opts = Options {
        limits: RunConfig {
            max_evaluations: Some(8000),
            ..RunConfig::default()
        },
        ..options()
    };
    let map = Map::builtin("initial").unwrap_or_else(Map::initial);
    let mut s = shot(map, 120, 40, opts);
    s.script.push(key('a'));
    for _ in 0..2 {
        s.script.tick();
    }
    s.events(vec![]);
    assert_eq!(s.app.animation().frame(), Some(2));
    for slot in s.app.planning().answers() {
        assert!(
            slot.frames.len() > 2,
            "{} frames: {:?}",
            slot.frames.len(),
            slot.run
                .as_ref()
                .map(|r| (r.algorithm, r.iterations, r.evaluations))
        );
        assert!(slot.frames.iter().all(|f| !f.candidates.is_empty()));
    }
    let screen = s.masked();
    assert!(screen.contains('•'), "candidates are drawn");
    insta::assert_snapshot!(screen);
}

#[test]
fn drive_at_tick_0() {
    // G puts a robot on S in every pane, nothing planned yet; the moving
    // block of the patrol map is shaded apart from the fixed obstacles.
    let mut s = Session::builtin("patrol", (120, 40));
    s.events(vec![key('G')]);
    let d = s.app.drive().robots().expect("G starts a drive");
    assert_eq!(d.ticks, 0);
    assert!(!d.playing);
    let screen = s.masked();
    assert_eq!(
        screen.matches('@').count(),
        4,
        "one robot a pane, one in the legend"
    );
    // No tick has run yet: the panes say so, not "tick 0".
    assert!(screen.contains("─ at the start ┐"), "{screen}");
    let panes = s.region(s.app.screen().panes[0]);
    assert!(!panes.contains("tick 0"), "{panes}");
    insta::assert_snapshot!(screen);
}

#[test]
fn drive_mid_way_after_a_replan() {
    // The initial map's event at tick 10 moves the block at 62, 72 onto
    // 58, 68: each robot replans from where it is; its old plan stays,
    // dimmed, beside the new one and the path travelled.
    let mut s = Session::builtin("initial", (120, 40));
    let mut keys = vec![key('G')];
    keys.extend(std::iter::repeat_n(key('.'), 12));
    s.events(keys);
    let d = s.app.drive().robots().expect("a drive");
    assert_eq!(d.ticks, 12);
    for drive in d.drives() {
        assert!(
            drive
                .replannings()
                .iter()
                .any(|r| r.tick == 10 && r.adopted),
            "{} replanned at the event",
            drive.method()
        );
        assert!(drive.previous_plan().is_some());
        assert!(drive.end().is_none());
    }
    let screen = s.masked();
    // Twelve ticks ran: ticks 0 to 11, numbered as drive --json does.
    assert!(screen.contains("tick 11 · driving"), "{screen}");
    insta::assert_snapshot!(screen);
}

#[test]
fn drive_arrived() {
    // g plays; each tick of the script is one tick of the drive until all
    // three robots (and the exact planner's, in the table) are on T and the
    // drive pauses itself.
    let mut s = Session::builtin("initial", (120, 40));
    s.script.push(key('g'));
    for _ in 0..40 {
        s.script.tick();
    }
    s.events(vec![]);
    let d = s.app.drive().robots().expect("a drive");
    assert!(d.ended() && !d.playing);
    let screen = s.masked();
    let status = s.app.screen().status;
    let above = s.region(ratatui::layout::Rect::new(0, 0, 120, status.y));
    assert_eq!(
        above.matches("arrived at tick 29").count(),
        7,
        "in each pane and each table row (the exact one too)"
    );
    let said = s.status().unwrap_or_default();
    assert_eq!(said.matches("arrived at tick 29").count(), 4, "{said}");
    assert!(
        said.contains("exact arrived"),
        "exact in lower case: {said}"
    );
    insta::assert_snapshot!(screen);
}

#[test]
fn animation_paused_at_a_fixed_iteration() {
    // a, then g pauses and . steps: the panes hold the frame, with its
    // iteration and best so far in the titles.
    let mut s = Session::builtin("initial", (120, 40));
    s.events(vec![key('a'), key('g'), key('.'), key('.'), key('.')]);
    s.script.tick();
    s.events(vec![]);
    assert_eq!(
        s.app.animation().frame(),
        Some(3),
        "paused: ticks do not move it on"
    );
    assert!(s.app.animation().paused());
    let screen = s.masked();
    assert!(screen.contains("results at the animation's frame, paused"));
    assert!(screen.contains(" iteration 3 · best "));
    insta::assert_snapshot!(screen);
}

#[test]
fn a_blocked_robot_waits_at_80x24() {
    // The gates map closes the robots' way for a while: step until one
    // waits, at the smallest terminal. The pane titles shorten to fit.
    let mut s = Session::builtin("gates", (80, 24));
    s.events(vec![key('G')]);
    let mut waiting = false;
    for _ in 0..40 {
        s.events(vec![key('.')]);
        let d = s.app.drive().robots().expect("a drive");
        if d.drives().iter().any(|x| x.waiting()) {
            waiting = true;
            break;
        }
    }
    assert!(waiting, "a robot waits on the gates map");
    let screen = s.masked();
    assert!(screen.contains("blocked: waiting"));
    assert!(screen.contains("o PS") && screen.contains("x GA") && screen.contains("+ PSO"));
    insta::assert_snapshot!(screen);
}

#[test]
fn continuous_mode_measures_against_the_refined_cell_optimum() {
    let mut map = Map::initial();
    map.planner.mode = evopath_engine::map::Mode::Continuous;
    let shot = shot(map, 120, 40, options());
    let readout = shot.region(shot.app.screen().readout);
    assert!(
        readout.contains("gap to the refined cell optimum"),
        "{readout}"
    );
    assert!(readout.contains("\"│ref. "), "{readout}");
    assert!(readout.contains("cell opt. refined"), "{readout}");
    // The reference row is feasible and at or below every solver's cell
    // phase: a number, not "n/a".
    assert!(!readout.contains("n/a"), "{readout}");
}

#[test]
fn coinciding_curves_all_stay_in_view() {
    // On the initial map all three solvers end at the exact optimum: their
    // curves lie on one another there and take turns, so each solver's
    // colour is on the optimum's row, and the tied end labels share it.
    // The solvers' own budgets: they reach the optimum early and stay.
    let opts = Options {
        color: true,
        limits: RunConfig::default(),
        ..options()
    };
    let s = shot(Map::initial(), 120, 40, opts);
    let Some(chart) = s.app.screen().chart else {
        panic!("a chart at 120 x 40")
    };
    let rows = s.rows();
    let row = (chart.y..chart.bottom())
        .find(|y| {
            let text: String = rows[usize::from(*y)].concat();
            text.contains("o PS x GA + PSO")
        })
        .expect("one label for the tied ends");
    let text: String = rows[usize::from(row)].concat();
    assert!(text.contains("15.751"), "{text}");
    let theme = evopath::tui::theme::Theme::new(true, false);
    let buf = s.terminal.backend().buffer();
    for a in evopath_engine::solver::Algorithm::ALL {
        let colour = theme.solver_color(a);
        let seen = (chart.x..chart.right()).any(|x| {
            let c = &buf[(x, row)];
            c.fg == colour && c.symbol() != " " && !c.symbol().chars().all(char::is_alphanumeric)
        });
        assert!(seen, "{a:?}'s curve on the optimum's row {row}: {text}");
    }
    insta::assert_snapshot!(s.styles(Rect::new(chart.x, row, chart.width, 1)));
}
