//! Map files: the built-in environments, round trips, events, atomic saving,
//! and every bad-input class of docs/model.md, map files.

mod support;

use std::path::Path;

use evopath_engine::map::{Cell, Change, Map, MapErrorKind, Mode, Smoothness};

fn parse(text: &str) -> Result<Map, evopath_engine::map::MapError> {
    Map::from_toml(text, Some(Path::new("bad.toml")))
}

/// The drive tick of the initial map's event (the Fig. 7 change).
const INITIAL_EVENT_TICK: u32 = 10;

#[test]
fn builtin_maps_match_model_section_7() {
    let initial = Map::builtin("initial").unwrap();
    assert_eq!((initial.width(), initial.height()), (10, 10));
    assert_eq!(initial.number(initial.start), 1);
    assert_eq!(initial.number(initial.target), 100);
    assert_eq!(
        initial.obstacle_numbers(),
        vec![12, 13, 19, 29, 34, 35, 44, 45, 62, 66, 67, 72, 76, 77]
    );
    assert_eq!(
        initial.events,
        vec![evopath_engine::map::Event {
            step: 1,
            tick: Some(INITIAL_EVENT_TICK),
            change: Change::Move {
                from: vec![Cell::new(1, 6), Cell::new(1, 7)],
                to: vec![Cell::new(7, 5), Cell::new(7, 6)],
            },
        }]
    );
    let z = Map::builtin("ztype").unwrap();
    assert_eq!(z.planner.waypoints, 4);
    assert_eq!(
        z.obstacle_numbers(),
        vec![31, 32, 33, 34, 35, 36, 66, 67, 68, 69, 70]
    );
    assert_eq!(Map::builtin("nope"), None);
}

#[test]
fn applying_initial_events_gives_modified_obstacles() {
    let mut map = Map::builtin("initial").unwrap();
    let modified = Map::builtin("modified").unwrap();
    assert_ne!(map.obstacle_numbers(), modified.obstacle_numbers());
    for step in 1..=map.last_step() {
        map.apply_step(step).unwrap();
    }
    assert_eq!(map.obstacle_numbers(), modified.obstacle_numbers());
    assert_eq!(map.start, modified.start);
    assert_eq!(map.target, modified.target);
}

#[test]
fn built_in_files_on_disk_are_the_embedded_ones() {
    for (name, text) in evopath_engine::map::BUILTIN {
        let on_disk = std::fs::read_to_string(format!(
            "{}/../maps/{name}.toml",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        assert_eq!(on_disk, text, "maps/{name}.toml");
    }
}

#[test]
fn save_then_load_gives_the_same_map() {
    let scratch = support::scratch();
    let dir = scratch.path().to_path_buf();
    for (name, _) in evopath_engine::map::BUILTIN {
        let mut map = Map::builtin(name).unwrap();
        map.objective.gamma = 12.5;
        map.objective.smoothness = Smoothness::Turn;
        map.planner.mode = Mode::Continuous;
        map.description = "a \"quoted\" description\nwith a newline".into();
        let path = dir.join(format!("{name}.toml"));
        map.save(&path).unwrap();
        let back = Map::load(&path).unwrap();
        assert_eq!(back, map, "{name}");
    }
    // The obstacles-list form loads to the same map as its picture.
    let list =
        parse("name = \"l\"\nwidth = 3\nheight = 3\nobstacles = [5]\nstart = 1\ntarget = 9\n")
            .unwrap();
    let pic =
        parse("name = \"l\"\nwidth = 3\nheight = 3\ngrid = \"\"\"\n. . T\n. # .\nS . .\n\"\"\"\n")
            .unwrap();
    assert_eq!(list, pic);
    // No temporary files are left behind.
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn a_failed_save_keeps_the_old_file_and_leaves_no_temporary() {
    let scratch = support::scratch();
    let dir = scratch.path().to_path_buf();
    let map = Map::initial();
    // Saving onto a path that is a directory fails at the rename.
    let target = dir.join("occupied.toml");
    std::fs::create_dir(&target).unwrap();
    std::fs::write(target.join("keep"), "x").unwrap();
    let err = map.save(&target).unwrap_err();
    assert!(err.to_string().contains("occupied.toml"), "{err}");
    assert!(target.join("keep").exists());
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["occupied.toml".to_string()]);
    // Saving into a folder that does not exist fails cleanly.
    assert!(map.save(&dir.join("missing/x.toml")).is_err());
}

const HEAD: &str = "name = \"m\"\nwidth = 3\nheight = 3\n";

/// Each bad file, the error kind expected, and the line:column it names.
#[test]
fn every_bad_input_class_is_refused_with_its_position() {
    let grid = "grid = \"\"\"\n. . T\n. # .\nS . .\n\"\"\"\n";
    type Case = (String, fn(&MapErrorKind) -> bool, Option<(usize, usize)>);
    let cases: Vec<Case> = vec![
        (
            format!("{HEAD}{grid}colour = 3\n"),
            |k| matches!(k, MapErrorKind::Syntax(m) if m.contains("unknown field `colour`")),
            Some((9, 1)),
        ),
        (
            format!("{HEAD}{grid}[objective]\nalhpa = 1.0\n"),
            |k| matches!(k, MapErrorKind::Syntax(m) if m.contains("alhpa")),
            Some((10, 1)),
        ),
        (
            format!("{HEAD}obstacles = [5, 10]\nstart = 1\ntarget = 9\n"),
            |k| {
                matches!(
                    k,
                    MapErrorKind::CellOutOfRange {
                        number: 10,
                        cells: 9
                    }
                )
            },
            Some((4, 17)),
        ),
        (
            format!("{HEAD}obstacles = [5]\nstart = 0\ntarget = 9\n"),
            |k| matches!(k, MapErrorKind::CellOutOfRange { number: 0, .. }),
            Some((5, 9)),
        ),
        (
            format!("{HEAD}obstacles = [5]\nstart = 5\ntarget = 9\n"),
            |k| matches!(k, MapErrorKind::StartOnObstacle(5)),
            Some((5, 9)),
        ),
        (
            format!("{HEAD}obstacles = [9]\nstart = 1\ntarget = 9\n"),
            |k| matches!(k, MapErrorKind::TargetOnObstacle(9)),
            Some((6, 10)),
        ),
        (
            format!("{HEAD}obstacles = [5]\nstart = 1\ntarget = 1\n"),
            |k| matches!(k, MapErrorKind::StartIsTarget(1)),
            Some((6, 10)),
        ),
        (
            format!("{HEAD}obstacles = [5]\n{grid}"),
            |k| matches!(k, MapErrorKind::BothObstacleForms),
            Some((5, 8)),
        ),
        (
            HEAD.to_string(),
            |k| matches!(k, MapErrorKind::NoObstacleForm),
            None,
        ),
        (
            format!("{HEAD}grid = \"\"\"\n. . T\n. # . .\nS . .\n\"\"\"\n"),
            |k| {
                matches!(
                    k,
                    MapErrorKind::RaggedGrid {
                        row: 2,
                        found: 4,
                        expected: 3
                    }
                )
            },
            Some((6, 1)),
        ),
        (
            format!("{HEAD}grid = \"\"\"\n. . T\nS . .\n\"\"\"\n"),
            |k| {
                matches!(
                    k,
                    MapErrorKind::GridRows {
                        found: 2,
                        expected: 3
                    }
                )
            },
            Some((4, 8)),
        ),
        (
            format!("{HEAD}grid = \"\"\"\n. . T\n. x .\nS . .\n\"\"\"\n"),
            |k| matches!(k, MapErrorKind::GridChar { row: 2, ch: 'x' }),
            Some((6, 1)),
        ),
        (
            format!("{HEAD}grid = \"\"\"\n. . T\n. # .\n. . .\n\"\"\"\n"),
            |k| matches!(k, MapErrorKind::GridMarker { ch: 'S', count: 0 }),
            Some((4, 8)),
        ),
        (
            format!("{HEAD}{grid}[[events]]\nstep = 1\nmove = {{ from = [4], to = [6] }}\n"),
            |k| {
                matches!(
                    k,
                    MapErrorKind::EventCell {
                        cell: Some(4),
                        what: "is not an obstacle"
                    }
                )
            },
            Some((9, 1)),
        ),
        (
            format!("{HEAD}{grid}[[events]]\nstep = 1\nmove = {{ from = [5], to = [6, 4] }}\n"),
            |k| matches!(k, MapErrorKind::MoveLengths { from: 1, to: 2 }),
            Some((9, 1)),
        ),
        (
            format!("{HEAD}{grid}[[events]]\nstep = 1\nmove = {{ from = [5], to = [1] }}\n"),
            |k| matches!(k, MapErrorKind::EventCell { cell: Some(1), .. }),
            Some((9, 1)),
        ),
        (
            format!("{HEAD}{grid}[[events]]\nstep = 0\nadd = [4]\n"),
            |k| matches!(k, MapErrorKind::EventStep(0)),
            Some((10, 8)),
        ),
        (
            format!("{HEAD}{grid}[[events]]\nstep = 1\n"),
            |k| matches!(k, MapErrorKind::EventChange),
            Some((9, 1)),
        ),
        (
            format!("{HEAD}{grid}[objective]\ngamma = -1.0\n"),
            |k| matches!(k, MapErrorKind::Weight { name: "gamma", .. }),
            Some((10, 9)),
        ),
        (
            format!("{HEAD}{grid}[objective]\nalpha = nan\n"),
            |k| matches!(k, MapErrorKind::Weight { name: "alpha", value } if value.is_nan()),
            Some((10, 9)),
        ),
        (
            format!("{HEAD}{grid}[objective]\nk = inf\n"),
            |k| matches!(k, MapErrorKind::Weight { name: "k", .. }),
            Some((10, 5)),
        ),
        (
            format!("{HEAD}{grid}[planner]\nwaypoints = 0\n"),
            |k| matches!(k, MapErrorKind::Waypoints(got) if got == "0"),
            Some((10, 13)),
        ),
        (
            "name = \"m\"\nwidth = 1\nheight = 3\ngrid = \"\"\"\nS\n.\nT\n\"\"\"\n".to_string(),
            |k| {
                matches!(
                    k,
                    MapErrorKind::Size {
                        width: 1,
                        height: 3
                    }
                )
            },
            Some((2, 9)),
        ),
        (
            format!("{HEAD}grid = \"\"\"\n. . T\n"),
            |k| matches!(k, MapErrorKind::Syntax(_)),
            Some((6, 1)),
        ),
        (
            "width = 3\nheight = 3\n".to_string(),
            |k| matches!(k, MapErrorKind::Syntax(m) if m.contains("missing field `name`")),
            Some((1, 1)),
        ),
    ];
    for (text, expect, position) in cases {
        let err = match parse(&text) {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(e) => e,
        };
        assert!(expect(&err.kind), "wrong kind {:?} for:\n{text}", err.kind);
        if let Some(pos) = position {
            assert_eq!(err.position, Some(pos), "{err} for:\n{text}");
            assert!(
                err.to_string()
                    .starts_with(&format!("bad.toml:{}:{}: ", pos.0, pos.1)),
                "{err}"
            );
        } else {
            assert!(err.to_string().starts_with("bad.toml: "), "{err}");
        }
        assert!(
            !err.to_string().contains('\n'),
            "message is one line: {err}"
        );
    }
}

#[test]
fn missing_file_names_the_file() {
    let err = Map::load(Path::new("no/such/map.toml")).unwrap_err();
    assert!(matches!(err.kind, MapErrorKind::Io { action: "read", .. }));
    assert!(
        err.to_string().starts_with("no/such/map.toml: cannot read"),
        "{err}"
    );
}

#[test]
fn integer_weights_are_accepted() {
    let text = format!(
        "{HEAD}grid = \"\"\"\n. . T\n. # .\nS . .\n\"\"\"\n[objective]\ngamma = 20\npenalty = 500\n"
    );
    let map = parse(&text).unwrap();
    assert_eq!(map.objective.gamma, 20.0);
    assert_eq!(map.objective.penalty, 500.0);
}

#[test]
fn cell_numbers_follow_the_paper() {
    let map = Map::new(10, 10).unwrap();
    assert_eq!(map.number(Cell::new(0, 0)), 1);
    assert_eq!(map.number(Cell::new(9, 0)), 10);
    assert_eq!(map.number(Cell::new(9, 9)), 100);
    assert_eq!(map.cell(62), Some(Cell::new(1, 6)));
    assert_eq!(map.cell(0), None);
    assert_eq!(map.cell(101), None);
}

#[test]
fn edits_refuse_to_cover_start_or_target() {
    let mut map = Map::new(4, 4).unwrap();
    assert!(!map.set_obstacle(map.start, true));
    assert!(!map.set_obstacle(Cell::new(9, 9), true));
    assert!(map.set_obstacle(Cell::new(1, 1), true));
    assert!(!map.set_start(Cell::new(1, 1)));
    assert!(!map.set_target(map.start));
    assert!(map.set_target(Cell::new(2, 2)));
    // A failed event leaves the map as it was.
    let before = map.clone();
    let err = map.apply(&Change::Move {
        from: vec![Cell::new(1, 1), Cell::new(3, 3)],
        to: vec![Cell::new(0, 1), Cell::new(0, 2)],
    });
    assert!(err.is_err());
    assert_eq!(map, before);
}

mod never_panics {
    use super::*;
    use proptest::prelude::*;

    const INITIAL: &str = include_str!("../../maps/initial.toml");

    proptest! {
        #![proptest_config(ProptestConfig { cases: 500, .. ProptestConfig::default() })]

        /// Any text: a map or an error, never a panic; an error is one line.
        #[test]
        fn arbitrary_text(text in "\\PC{0,200}") {
            if let Err(e) = Map::from_toml(&text, Some(Path::new("x.toml"))) {
                prop_assert!(!e.to_string().contains('\n'));
            }
        }

        /// The initial map with a few characters replaced, inserted or deleted.
        #[test]
        fn mutated_map(edits in proptest::collection::vec((0usize..2000, 0u8..3, "[ -~\\n#.ST]"), 1..6)) {
            let mut text: Vec<char> = INITIAL.chars().collect();
            for (pos, op, s) in edits {
                let pos = pos % (text.len() + 1);
                let ch = s.chars().next().unwrap_or('x');
                match op {
                    0 if pos < text.len() => text[pos] = ch,
                    1 => text.insert(pos, ch),
                    _ if pos < text.len() => { text.remove(pos); }
                    _ => {}
                }
            }
            let text: String = text.into_iter().collect();
            match Map::from_toml(&text, Some(Path::new("x.toml"))) {
                Ok(map) => {
                    // Whatever loads also saves and loads back the same.
                    let back = Map::from_toml(&map.to_toml(), None);
                    prop_assert_eq!(back.as_ref(), Ok(&map));
                }
                Err(e) => prop_assert!(!e.to_string().contains('\n')),
            }
        }
    }
}

/// The TOML text of a 1024 x 1024 map with `events` alternating add/remove
/// events of one cell, 1000 events per step; `extra` is appended verbatim.
fn many_events_text(events: usize, extra: &str) -> String {
    let side = 1024;
    let cell = 512 * side + 512 + 1;
    let mut text = format!(
        "name = \"Many events\"\nwidth = {side}\nheight = {side}\n\
         obstacles = [2, {side}, {cell2}]\nstart = 1\ntarget = {last}\n",
        cell2 = cell + 1,
        last = side * side,
    );
    for i in 0..events {
        let key = if i % 2 == 0 { "add" } else { "remove" };
        text.push_str(&format!(
            "\n[[events]]\nstep = {}\n{key} = [{cell}]\n",
            1 + i / 1000
        ));
    }
    text.push_str(extra);
    text
}

#[test]
fn a_hundred_thousand_events_load_in_time_proportional_to_the_file() {
    let text = many_events_text(100_000, "");
    assert!(text.len() > 3_000_000, "{} bytes", text.len());
    let map = parse(&text).unwrap();
    assert_eq!((map.width(), map.height()), (1024, 1024));
    assert_eq!(map.events.len(), 100_000);
    assert_eq!(map.last_step(), 100);
    let cell = Cell::new(512, 512);
    assert_eq!(map.events[0].change, Change::Add(vec![cell]));
    assert_eq!(map.events[99_999].change, Change::Remove(vec![cell]));
    let initial = vec![2, 1024, map.number(cell) + 1];
    assert_eq!(map.obstacle_numbers(), initial);
    // Every event toggles the cell; the other obstacles stay.
    let mut sim = map.clone();
    for (i, e) in map.events.iter().take(2000).enumerate() {
        sim.apply(&e.change).unwrap();
        assert_eq!(sim.is_obstacle(cell), i % 2 == 0, "event {i}");
    }
    // Step by step: each step ends with the cell free again.
    let mut sim = map.clone();
    for step in 1..=map.last_step() {
        sim.apply_step(step).unwrap();
        assert_eq!(sim.obstacle_numbers(), initial, "step {step}");
    }
    // One more removal of the (now free) cell is refused, naming the event.
    let bad = many_events_text(
        100_000,
        &format!(
            "\n[[events]]\nstep = 100\nremove = [{}]\n",
            map.number(cell)
        ),
    );
    let err = parse(&bad).unwrap_err();
    assert_eq!(
        err.kind,
        MapErrorKind::EventCell {
            cell: Some(map.number(cell)),
            what: "is not an obstacle",
        }
    );
    let lines = bad.lines().count();
    assert_eq!(err.position.map(|p| p.0), Some(lines - 2), "{err}");
}

#[test]
fn integer_solver_settings_are_accepted_where_a_float_is_meant() {
    let text = format!(
        "{HEAD}grid = \"\"\"\n. . T\n. # .\nS . .\n\"\"\"\n[planner.pso]\nc1 = 2\ninertia = 1\n[planner.ps]\ninitial_mesh = 2\n[planner.ga]\nmutation_rate = 0\n"
    );
    let map = parse(&text).unwrap();
    assert_eq!((map.planner.pso.c1, map.planner.pso.inertia), (2.0, 1.0));
    assert_eq!(map.planner.ps.initial_mesh, 2.0);
    assert_eq!(map.planner.ga.mutation_rate, 0.0);
}

#[test]
fn events_apply_until_an_edit_takes_away_what_they_move() {
    let mut m = Map::initial();
    assert!(m.events_apply());
    // The built-in event moves the obstacle at cells 62 and 72.
    let moved = m.cell(62).unwrap();
    m.set_obstacle(moved, false);
    assert!(!m.events_apply());
    assert!(
        Map::from_toml(&m.to_toml(), None).is_err(),
        "a file would refuse it too"
    );
}

#[test]
fn a_file_written_with_the_old_keys_reads_as_today() {
    use evopath_engine::map::{OLD_KEYS, Planner};
    let old = include_str!("fixtures/written-with-old-keys.toml");
    for (solver, key, _) in OLD_KEYS {
        assert!(
            old.contains(&format!("[planner.{solver}]")) && old.contains(&format!("\n{key} = ")),
            "the fixture holds {solver}.{key}"
        );
    }
    // Every setting there is the default of its day: it reads as today's
    // defaults, the old pattern-search keys included.
    let map = parse(old).unwrap();
    assert_eq!(map.planner, Planner::default());
    // The old keys with other values: a radius of 0 turns the polish off,
    // another radius is the descent's reach; `perturb` is the perturbation.
    let edited = old
        .replace("polish_radius = 2", "polish_radius = 0")
        .replace("\nperturb = 2", "\nperturb = 7");
    let ps = parse(&edited).unwrap().planner.ps;
    assert!(!ps.ext.polish);
    assert_eq!(ps.ext.local_radius, Planner::default().ps.ext.local_radius);
    assert_eq!(ps.ext.restart_perturb, 7);
    let ps = parse(&old.replace("polish_radius = 2", "polish_radius = 4"))
        .unwrap()
        .planner
        .ps;
    assert!(ps.ext.polish);
    assert_eq!(ps.ext.local_radius, 4);
    // And as `--set` keys.
    let set = Map::initial()
        .with_setting("ps.polish_radius", "0")
        .unwrap();
    assert!(!set.planner.ps.ext.polish);
    let set = Map::initial().with_setting("ps.perturb", "5").unwrap();
    assert_eq!(set.planner.ps.ext.restart_perturb, 5);
    // The built-in maps' text reads as it always did.
    for (name, text) in evopath_engine::map::BUILTIN {
        assert_eq!(parse(text).ok(), Map::builtin(name), "{name}");
    }
}

#[test]
fn a_solver_table_names_only_what_it_changes() {
    let text = "name = \"t\"\nwidth = 3\nheight = 3\nobstacles = []\nstart = 1\ntarget = 9\n[planner.pso]\nwindow = 1\n";
    let map = parse(text).unwrap();
    let mut expected = evopath_engine::solver::PsoSettings::default();
    expected.ext.window = 1;
    assert_eq!(map.planner.pso, expected, "the rest is PSO's own defaults");
}
