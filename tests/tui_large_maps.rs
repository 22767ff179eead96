//! The TUI on maps larger than the panes, through the real loop: the zoom
//! (`z`, `Z`, `f`, the wheel), the pans (`H` `J` `K` `L`, PgUp and the
//! rest, a middle or Ctrl drag), the window following the cursor, the
//! minimap, editing where a character holds many cells, a drive followed
//! by the window, opening a Moving AI `.map` from the picker and a
//! 1024 x 1024 map without waiting; and frames of the 256 x 256 Berlin
//! benchmark map at 120 x 40 (snapshots). The paper's 10 x 10 map keeps
//! its look (`tui_snapshots.rs`).

mod common;

use std::path::Path;

use std::time::{Duration, Instant};

use common::tui::{Masked, Session, key, options, scratch};
use evopath::tui::Options;
use evopath::tui::popups::Popup;
use evopath::tui::ui::layout::{Grid, Window};
use evopath::tui::worker::Threading;
use evopath_engine::map::{Cell, Map, Source};
use ratatui::crossterm::event::{KeyCode, KeyModifiers, MouseButton, MouseEventKind};
use ratatui::layout::Rect;

/// The Berlin map with a problem from the middle left to the right (601
/// of its scenarios, 243.6 cells long).
fn berlin() -> Map {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/maps/movingai/Berlin_0_256.map"
    );
    match evopath::benchmark::open(Path::new(path), Some(601)) {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    }
}

/// An empty `side` x `side` map with obstacles in a diagonal line of
/// blocks, start and target in their corners.
fn open_map(side: usize) -> Map {
    let Ok(mut map) = Map::new(side, side) else {
        panic!("a {side} x {side} map")
    };
    for i in (side / 8..side - side / 8).step_by(9) {
        for d in 0..3 {
            map.set_obstacle(Cell::new(i + d, i), true);
        }
    }
    map
}

fn session(map: Map) -> Session {
    Session::start(map, Source::Builtin("initial".into()), options(), (120, 40))
}

trait Viewing {
    fn grid(&self) -> Grid;
    fn window(&self) -> Window;
    fn level(&self) -> u8;
    fn keys(&mut self, keys: &str) -> &mut Self;
    fn obstacles(&self) -> Vec<usize>;
}

impl Viewing for Session {
    fn grid(&self) -> Grid {
        self.app.screen().grids[0]
    }

    fn window(&self) -> Window {
        self.grid().window
    }

    fn level(&self) -> u8 {
        self.app.screen().zooms.level
    }

    fn keys(&mut self, keys: &str) -> &mut Self {
        for c in keys.chars() {
            self.ch(c);
        }
        self.run()
    }

    fn obstacles(&self) -> Vec<usize> {
        self.map().obstacle_numbers()
    }
}

/// The screen position of the character that holds `cell` in the first
/// pane.
fn at(s: &Session, cell: Cell) -> (u16, u16) {
    let r = s.grid().rect(cell);
    assert!(
        !r.is_empty(),
        "{cell:?} is not in the window {:?}",
        s.window()
    );
    (r.x, r.y)
}

#[test]
fn a_large_map_opens_whole_and_zooms_in_and_out_at_the_cursor() {
    let mut s = session(open_map(256));
    assert_eq!((s.level(), s.app.screen().zooms.fit), (4, 4));
    assert!(s.grid().whole());
    // The cursor to (100, 60), then closer and closer around it.
    for _ in 0..100 {
        s.key(KeyCode::Right, KeyModifiers::NONE);
    }
    for _ in 0..60 {
        s.key(KeyCode::Up, KeyModifiers::NONE);
    }
    s.run();
    let cursor = Cell::new(100, 60);
    assert_eq!(s.app.editor().cursor(), cursor);
    for level in (0..4).rev() {
        s.keys("z");
        assert_eq!(s.level(), level);
        assert!(
            s.window().contains(cursor),
            "level {level}: {:?}",
            s.window()
        );
    }
    assert_eq!(s.grid().scale.words(), "1 cell = 2 x 1 chars");
    s.keys("z");
    assert!(s.status().is_some_and(|m| m.contains("closest zoom")));
    s.keys("Z");
    assert_eq!(s.level(), 1);
    s.keys("f");
    assert!(s.grid().whole());
    s.keys("Z");
    assert!(
        s.status()
            .is_some_and(|m| m.contains("whole map is in view"))
    );
}

#[test]
fn keys_pan_by_most_of_a_pane_and_take_the_cursor_along() {
    let mut s = session(open_map(256));
    s.keys("zzzz");
    let w = s.window();
    assert_eq!((w.col, w.row, w.cols, w.rows), (0, 0, 19, 16));
    s.keys("L");
    assert_eq!(s.window().col, 14, "three quarters of 19 columns");
    assert!(s.window().contains(s.app.editor().cursor()));
    s.key(KeyCode::End, KeyModifiers::NONE).run();
    assert_eq!(s.window().col, 28);
    s.keys("K");
    assert_eq!(s.window().row, 12);
    s.key(KeyCode::PageUp, KeyModifiers::NONE).run();
    assert_eq!(s.window().row, 24);
    s.key(KeyCode::PageDown, KeyModifiers::NONE).keys("J");
    assert_eq!(s.window().row, 0);
    s.key(KeyCode::Home, KeyModifiers::NONE).keys("H");
    assert_eq!(s.window().col, 0);
    assert!(s.window().contains(s.app.editor().cursor()));
    // Far right, the window stops at the map's edge.
    s.keys(&"L".repeat(40));
    assert_eq!(s.window().col + s.window().cols, 256);
}

#[test]
fn the_window_follows_the_cursor_when_it_leaves() {
    let mut s = session(open_map(256));
    s.keys("zzzz");
    for _ in 0..25 {
        s.key(KeyCode::Right, KeyModifiers::NONE);
    }
    s.run();
    let (cursor, w) = (s.app.editor().cursor(), s.window());
    assert_eq!(cursor, Cell::new(25, 0));
    assert_eq!(
        w.col + w.cols - 1,
        25,
        "the least shift: the cursor at the right edge"
    );
    for _ in 0..25 {
        s.key(KeyCode::Up, KeyModifiers::NONE);
    }
    s.run();
    assert_eq!(s.window().row + s.window().rows - 1, 25);
    for _ in 0..20 {
        s.key(KeyCode::Left, KeyModifiers::NONE);
    }
    s.run();
    assert_eq!(s.window().col, 5);
}

#[test]
fn the_wheel_zooms_at_the_pointer_and_a_middle_or_ctrl_drag_pans() {
    let mut s = session(open_map(256));
    s.keys("zz"); // 2 x 4 cells a character
    let pointer = (s.grid().area.x + 20, s.grid().area.y + 8);
    let Some(under) = s.grid().cell_at(pointer.0, pointer.1) else {
        panic!("the pointer is on the map")
    };
    s.mouse(MouseEventKind::ScrollUp, pointer).run();
    assert_eq!(s.level(), 1);
    let now = s.grid().cell_at(pointer.0, pointer.1);
    let near =
        now.is_some_and(|c| c.col.abs_diff(under.col) <= 2 && c.row.abs_diff(under.row) <= 4);
    assert!(near, "{under:?} stays under the pointer: {now:?}");
    s.mouse(MouseEventKind::ScrollDown, pointer).run();
    assert_eq!(s.level(), 2);
    // The middle button drags the map: 5 characters left shows 10 columns
    // further right; 2 rows up shows 8 rows further down.
    let w = s.window();
    let (x, y) = pointer;
    s.mouse(MouseEventKind::Down(MouseButton::Middle), (x, y))
        .mouse(MouseEventKind::Drag(MouseButton::Middle), (x - 5, y - 2))
        .mouse(MouseEventKind::Up(MouseButton::Middle), (x - 5, y - 2))
        .run();
    assert_eq!(
        (s.window().col, s.window().row),
        (w.col + 10, w.row.saturating_sub(8))
    );
    // Ctrl with the left button does the same, and paints nothing.
    let (before, w) = (s.obstacles(), s.window());
    let ctrl = |kind, column, row| {
        ratatui::crossterm::event::Event::Mouse(ratatui::crossterm::event::MouseEvent {
            kind,
            column,
            row,
            modifiers: KeyModifiers::CONTROL,
        })
    };
    s.events(vec![
        ctrl(MouseEventKind::Down(MouseButton::Left), x, y),
        ctrl(MouseEventKind::Drag(MouseButton::Left), x + 3, y),
        ctrl(MouseEventKind::Up(MouseButton::Left), x + 3, y),
    ]);
    assert_eq!(s.window().col, w.col - 6);
    assert_eq!(s.obstacles(), before);
}

#[test]
fn a_click_where_a_character_holds_4_by_8_cells_changes_one_cell() {
    let mut s = session(open_map(256));
    s.keys("z"); // level 3: 4 x 8 cells a character
    assert_eq!(s.grid().scale.words(), "1 char = 4 x 8 cells");
    let before = s.obstacles();
    let (x, y) = (s.grid().area.x + 10, s.grid().area.y + 5);
    let Some(centre) = s.grid().cell_at(x, y) else {
        panic!("on the map")
    };
    s.down((x, y)).up((x, y)).run();
    let after = s.obstacles();
    assert_eq!(after.len(), before.len() + 1, "one cell more");
    assert!(after.contains(&s.map().number(centre)));
    assert_eq!(s.app.editor().cursor(), centre);
    // A second click on that character acts on the cursor's cell again.
    s.down((x, y)).up((x, y)).run();
    assert_eq!(s.obstacles(), before);
    // space toggles the cursor's one cell; u undoes it.
    s.keys(" ");
    assert_eq!(s.obstacles().len(), before.len() + 1);
    s.keys("u");
    assert_eq!(s.obstacles(), before);
}

#[test]
fn a_drag_where_a_character_holds_many_cells_paints_the_cells_on_its_way() {
    let mut s = session(open_map(256));
    s.keys("z"); // 4 x 8 cells a character
    let (x, y) = (s.grid().area.x + 2, s.grid().area.y + 3);
    let (Some(a), Some(b)) = (s.grid().cell_at(x, y), s.grid().cell_at(x + 6, y)) else {
        panic!("on the map")
    };
    let before = s.obstacles().len();
    s.down((x, y));
    for dx in 1..=6 {
        s.drag((x + dx, y));
    }
    s.up((x + 6, y)).run();
    assert_eq!(a.row, b.row);
    for col in a.col..=b.col {
        let c = Cell::new(col, a.row);
        assert!(
            s.map().is_obstacle(c),
            "{c:?} on the way from {a:?} to {b:?}"
        );
    }
    assert_eq!(s.obstacles().len(), before + b.col - a.col + 1);
    s.keys("u");
    assert_eq!(s.obstacles().len(), before, "one gesture, one undo");
}

#[test]
fn a_click_on_the_minimap_moves_the_window_there() {
    let mut s = session(open_map(256));
    s.keys("zzz");
    let Some(mini) = s.app.screen().minimap else {
        panic!("a minimap while zoomed in")
    };
    let (x, y) = (mini.area.right() - 1, mini.area.y);
    let Some(there) = mini.cell_at(x, y) else {
        panic!("the minimap's corner is on the map")
    };
    s.down((x, y)).up((x, y)).run();
    let w = s.window();
    assert!(w.contains(there), "{there:?} in {w:?}");
    // Centred on it, as far as the map's right edge lets it.
    assert_eq!(
        (w.col + w.cols, w.row + w.rows / 2),
        (256, there.row),
        "{there:?} {w:?}"
    );
    s.keys("f");
    assert!(s.app.screen().minimap.is_none());
}

#[test]
fn a_block_too_large_to_move_is_erased_along_a_drag() {
    let Ok(mut map) = Map::new(128, 128) else {
        panic!("a map")
    };
    for c in 10..118 {
        for r in 60..100 {
            map.set_obstacle(Cell::new(c, r), true);
        }
    }
    let mut s = session(map);
    let wall = Cell::new(64, 80);
    let before = s.obstacles().len();
    let (x, y) = at(&s, wall);
    s.down((x, y)).up((x, y)).run();
    assert!(
        s.status().is_some_and(|m| m.contains("too large to move")),
        "{:?}",
        s.status()
    );
    assert_eq!(
        s.obstacles().len(),
        before - 1,
        "the click removed one cell"
    );
}

#[test]
fn the_berlin_map_fitted_at_120x40() {
    let s = session(berlin());
    let screen = s.masked();
    assert!(
        screen.contains("1 char = 8 x 16 cells (the whole map)"),
        "{screen}"
    );
    insta::assert_snapshot!(screen);
}

/// The panes and the status line.
fn panes(s: &Session) -> String {
    let sc = s.app.screen();
    let top = sc.panes[0];
    let rows = Rect::new(0, top.y, sc.area.width, top.height);
    format!("{}{}", s.region(rows), s.region(sc.status))
}

#[test]
fn the_berlin_map_zoomed_in_on_the_start_and_panned() {
    let mut s = session(berlin());
    let start = s.map().start;
    let on_start = at(&s, start);
    s.down(on_start).up(on_start).run();
    assert_eq!(
        s.app.editor().cursor(),
        start,
        "a click on S's character aims at S"
    );
    s.keys("zzzz");
    assert!(s.window().contains(start));
    let close = panes(&s);
    assert!(
        close.contains('S') && close.contains("1 cell = 2 x 1 chars"),
        "{close}"
    );
    assert!(s.app.screen().minimap.is_some());
    s.keys("LL");
    let panned = panes(&s);
    assert!(!s.window().contains(start));
    insta::assert_snapshot!(format!("{close}{panned}"));
}

#[test]
fn the_berlin_map_at_half_blocks_with_the_minimap_and_the_zoom_readout() {
    let mut s = session(berlin());
    let start = s.map().start;
    let on_start = at(&s, start);
    s.down(on_start).up(on_start).run();
    s.keys("zzz");
    assert_eq!(s.grid().scale.words(), "1 char = 1 x 2 cells");
    let Some(mini) = s.app.screen().minimap else {
        panic!("a minimap")
    };
    let boxed = Rect::new(
        mini.area.x - 1,
        mini.area.y - 1,
        mini.area.width + 2,
        mini.area.height + 2,
    );
    let status = s.region(s.app.screen().status);
    assert!(status.contains("1 char = 1 x 2 cells · cols"), "{status}");
    insta::assert_snapshot!(format!("{}{}{status}", panes(&s), s.region(boxed)));
}

#[test]
fn a_drive_on_the_berlin_map_with_the_window_following_pso() {
    let mut s = session(berlin());
    s.keys("zzzFFF");
    assert_eq!(
        s.app.viewport().follows(),
        Some(evopath_engine::solver::Algorithm::Pso)
    );
    s.keys("F");
    assert_eq!(s.app.viewport().follows(), None);
    s.keys("FFF");
    s.keys(".");
    for _ in 0..30 {
        s.ch('.');
    }
    s.run();
    let Some(robots) = s.app.drive().robots() else {
        panic!("the drive is on")
    };
    let Some(pso) = robots.drive(evopath_engine::solver::Algorithm::Pso) else {
        panic!("PSO drives")
    };
    let robot = pso.robot();
    let cell = s.map().cell_of_point(&robot);
    assert!(s.window().contains(cell), "{cell:?} in {:?}", s.window());
    insta::assert_snapshot!(panes(&s));
}

#[test]
fn the_key_bar_shows_the_zoom_only_on_a_map_larger_than_the_panes() {
    let big = session(open_map(64));
    let bar = big.region(big.app.screen().keybar);
    assert!(bar.contains("z zoom") && bar.contains("f fit"), "{bar}");
    let small = Session::builtin("initial", (120, 40));
    let bar = small.region(small.app.screen().keybar);
    assert!(!bar.contains("zoom"), "{bar}");
    let mut small = small;
    small.events(vec![key('z')]);
    assert!(
        small
            .status()
            .is_some_and(|m| m.contains("whole map is in view"))
    );
}

#[test]
fn a_dragged_block_moves_by_whole_characters_where_they_hold_many_cells() {
    let Ok(mut map) = Map::new(128, 128) else {
        panic!("a map")
    };
    let block: Vec<Cell> = (40..44)
        .flat_map(|c| (40..48).map(move |r| Cell::new(c, r)))
        .collect();
    for c in &block {
        map.set_obstacle(*c, true);
    }
    let mut s = session(map);
    assert_eq!(s.grid().scale.words(), "1 char = 4 x 8 cells");
    let (x, y) = at(&s, Cell::new(41, 44));
    s.down((x, y))
        .drag((x + 2, y))
        .drag((x + 3, y - 1))
        .up((x + 3, y - 1))
        .run();
    let moved: Vec<usize> = block
        .iter()
        .map(|c| s.map().number(Cell::new(c.col + 12, c.row + 8)))
        .collect();
    let mut moved = moved;
    moved.sort_unstable();
    assert_eq!(
        s.obstacles(),
        moved,
        "3 characters right, 1 up: 12 and 8 cells"
    );
}

#[test]
fn a_benchmark_map_opens_from_the_picker_with_the_problem_asked_for() {
    let dir = scratch();
    let file = dir.path().join("tiny.map");
    let text = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n";
    let scen =
        "version 1\n0\ttiny.map\t4\t3\t0\t2\t3\t0\t3.8\n0\ttiny.map\t4\t3\t3\t2\t0\t0\t3.8\n";
    for (path, body) in [
        (file.clone(), text),
        (dir.path().join("tiny.map.scen"), scen),
    ] {
        if let Err(e) = std::fs::write(&path, body) {
            panic!("{}: {e}", path.display());
        }
    }
    let options = Options {
        maps_dir: dir.path().to_path_buf(),
        ..options()
    };
    let mut s = Session::start(
        Map::initial(),
        Source::Builtin("initial".into()),
        options,
        (120, 40),
    );
    s.keys("otiny");
    s.key(KeyCode::Enter, KeyModifiers::NONE).run();
    let Some(Popup::Problem(p)) = s.app.popups().open() else {
        panic!("the problem is asked for: {:?}", s.app.popups().open())
    };
    assert_eq!(p.text(), "1");
    assert!(s.screen().contains("problem: 1_"), "{}", s.screen());
    s.key(KeyCode::Backspace, KeyModifiers::NONE).keys("2");
    s.key(KeyCode::Enter, KeyModifiers::NONE).run();
    assert_eq!(*s.app.document().source(), Source::File(file.clone()));
    assert_eq!(
        (s.map().name.as_str(), s.map().number(s.map().start)),
        ("tiny", 4)
    );
    // A save asks for a TOML file beside it, never over the .map.
    s.keys("w");
    let Some(Popup::Name(n)) = s.app.popups().open() else {
        panic!("a name is asked for")
    };
    assert_eq!(n.text(), file.with_extension("toml").display().to_string());
}

#[test]
fn a_1024_by_1024_map_shows_at_once_and_plans_in_the_background() {
    let dir = scratch();
    let file = dir.path().join("large.toml");
    let Ok(mut map) = Map::new(1024, 1024) else {
        panic!("a 1024 x 1024 map")
    };
    for i in (0..map.cells()).step_by(7) {
        map.set_obstacle(map.cell_at(i), true);
    }
    map.name = "Large".into();
    if let Err(e) = map.save(&file) {
        panic!("{e}");
    }
    let threaded = Options {
        threading: Threading::Threads,
        ..options()
    };
    let mut s = Session::start(
        Map::initial(),
        Source::Builtin("initial".into()),
        threaded,
        (120, 40),
    );
    let asked = Instant::now();
    s.app.open(Source::File(file.clone()));
    let until = asked + Duration::from_secs(60);
    while s.app.document().opening().is_some() && Instant::now() < until {
        s.run();
        std::thread::sleep(Duration::from_millis(5));
    }
    s.run();
    let shown = asked.elapsed();
    assert_eq!(s.map().name, "Large", "opened within {shown:?}");
    assert!(s.grid().whole() && s.app.screen().zooms.fit > 0);
    assert!(s.screen().contains("Large"));
    // Keys and frames go on while the solvers run: zoom in and out.
    let frame = Instant::now();
    s.keys("zZ");
    assert!(
        frame.elapsed() < Duration::from_secs(2),
        "{:?}",
        frame.elapsed()
    );
}

/// Where the exact search cannot run, the readout has a row for A* and one
/// for the any-angle reference, scored by the objective, and the solvers'
/// gaps are to the better of them; the title gives the m that
/// `waypoints = "auto"` chose; `R` hides and shows the reference path in
/// the overlay view.
#[test]
fn the_references_stand_in_for_the_exact_optimum_on_a_large_map() {
    let map = berlin();
    assert!(
        map.planner.waypoints_auto,
        "an imported large map plans with auto"
    );
    let resolved = evopath_engine::planning::resolved(&map).planner.waypoints;
    let mut s = session(map.clone());
    let screen = s.screen();
    assert!(screen.contains(&format!("m auto ({resolved})")), "{screen}");
    assert!(
        screen.contains("gap to the better reference: no exact search over 1024 cells"),
        "{screen}"
    );
    let mut ev = evopath_engine::objective::Evaluator::new(&map);
    let objectives: Vec<f64> = evopath_engine::reference::ReferencePlanner::ALL
        .into_iter()
        .map(|p| {
            evopath_engine::reference::run(p, &map, &mut ev)
                .breakdown
                .objective
        })
        .collect();
    let row = |name: &str| {
        screen
            .lines()
            .find(|l| l.contains(&format!("│{name} ")))
            .unwrap_or_else(|| panic!("no {name} row in\n{screen}"))
            .to_string()
    };
    for (name, objective) in ["A*", "any\u{2220}"].into_iter().zip(&objectives) {
        let line = row(name);
        assert!(line.contains(&format!("{objective:.3}")), "{line}");
        assert!(line.contains("reference"), "{line}");
    }
    // The better reference's own gap is +0.00%, the other's above it.
    let best = objectives.iter().copied().fold(f64::INFINITY, f64::min);
    let (better, worse) = if objectives[0] == best {
        ("A*", "any\u{2220}")
    } else {
        ("any\u{2220}", "A*")
    };
    assert!(row(better).contains("+0.00%"), "{}", row(better));
    assert!(!row(worse).contains("+0.00%") || objectives[0] == objectives[1]);
    s.keys("v");
    assert!(s.app.viewport().reference(), "shown by default");
    s.keys("R");
    assert!(!s.app.viewport().reference(), "{}", s.screen());
    assert!(
        s.status().is_some_and(|m| m.contains("hidden")),
        "{:?}",
        s.status()
    );
    s.keys("R");
    assert!(s.app.viewport().reference());
}
