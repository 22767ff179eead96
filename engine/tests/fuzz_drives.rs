//! A bounded fuzz run of drive maps: `[drive]`, `[[movers]]` and event
//! ticks with valid and strange values, and names full of control and
//! bidi characters, go to `Map::from_toml`, and what loads is driven.
//! Properties: every error is one line with nothing unprintable in it;
//! every text output (the drive's table, the map in words) escapes what
//! the name smuggles in; a drive never puts the robot inside an obstacle
//! nor moves it across one, and a drive that arrives ends at the target.
//!
//! Seeded and bounded (a fixed number of cases, drives of at most 40
//! ticks on maps of at most 8 x 8 cells), so it takes a few seconds.

use evopath_engine::drive::{self, Drive, End, Method};
use evopath_engine::geometry::{Point, Square};
use evopath_engine::map::Map;
use evopath_engine::objective::Evaluator;
use evopath_engine::solver::{Algorithm, RunConfig};
use evopath_engine::text::is_unprintable;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestRng};

const CASES: u32 = 192;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: CASES,
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        ..Config::default()
    }
}

/// `s` as a TOML basic string with every character written as an escape.
fn escaped(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        out.push_str(&format!("\\U{:08X}", c as u32));
    }
    out.push('"');
    out
}

/// A value: mostly sane ones for the key, sometimes one of every kind a
/// reader trips on.
fn value(sane: Vec<&'static str>) -> impl Strategy<Value = String> {
    let odd = prop::sample::select(vec![
        "0",
        "-1",
        "1e400",
        "-9223372036854775808",
        "9223372036854775807",
        "4294967296",
        "1000001",
        "5e-324",
        "nan",
        "1.5",
        "\"x\"",
        "\"a\\nb\\u202e\"",
        "[]",
        "{ a = 1 }",
        "1979-05-27T07:32:00Z",
        "true",
    ]);
    prop_oneof![
        12 => prop::sample::select(sane).prop_map(str::to_string),
        1 => odd.prop_map(str::to_string),
    ]
}

fn name() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<String>(),
        prop::sample::select(vec![
            "fake\nerror: planted",
            "\u{202e}evil\u{2066}",
            "a\rb\u{2028}c\u{2029}",
            "\u{1b}]0;title\u{7}",
            "plain",
        ])
        .prop_map(str::to_string),
    ]
}

/// A mover's table: cells mostly from the map's obstacles, offsets.
fn mover(obstacles: Vec<usize>, cells: usize) -> impl Strategy<Value = String> {
    let cell = prop_oneof![
        16 => prop::sample::select(obstacles).prop_map(|c| c.to_string()),
        1 => (1..=cells).prop_map(|c| c.to_string()),
        1 => Just("0".to_string()),
        1 => Just("-9223372036854775808".to_string()),
    ];
    let offset = prop_oneof![
        20 => (-2i64..=2, -2i64..=2).prop_map(|(x, y)| format!("[{x}, {y}]")),
        1 => Just("[-9223372036854775808, 0]".to_string()),
        1 => Just("[1025, 0]".to_string()),
        1 => Just("[1]".to_string()),
    ];
    (
        prop::collection::vec(cell, 1..3),
        prop::collection::vec(offset, 1..4),
        value(vec!["1", "2", "3"]),
        value(vec!["1", "2", "5"]),
        value(vec!["\"once\"", "\"loop\"", "\"bounce\""]),
    )
        .prop_map(|(cells, steps, every, first, repeat)| {
            format!(
                "\n[[movers]]\ncells = [{}]\nsteps = [{}]\nevery = {every}\nfirst = {first}\nrepeat = {repeat}\n",
                cells.join(", "),
                steps.join(", ")
            )
        })
}

/// A whole drive map's text.
fn drive_map() -> impl Strategy<Value = String> {
    (3usize..=8, 3usize..=8)
        .prop_flat_map(|(w, h)| {
            let cells = w * h;
            (Just((w, h)), prop::collection::btree_set(2..cells, 1..=cells / 4))
        })
        .prop_flat_map(|((w, h), obstacles)| {
        let cells = w * h;
        let list: Vec<usize> = obstacles.into_iter().collect();
        (
            name(),
            Just(list.clone()),
            value(vec!["0.5", "1", "0.3"]),
            value(vec!["\"blocked\"", "\"every\"", "3"]),
            value(vec!["0", "0.05"]),
            value(vec!["20", "40"]),
            prop::option::of(value(vec!["1", "5", "12"])),
            prop::collection::vec(mover(list, cells), 0..3),
        )
            .prop_map(
                move |(name, obstacles, speed, replan, margin, ticks, event, movers)| {
                    let list: Vec<String> = obstacles.iter().map(|c| c.to_string()).collect();
                    let mut text = format!(
                        "name = {}\nwidth = {w}\nheight = {h}\nobstacles = [{}]\nstart = 1\ntarget = {cells}\n\n[planner]\nwaypoints = 2\n\n[drive]\nspeed = {speed}\nreplan = {replan}\nmargin = {margin}\nmax_ticks = {ticks}\n",
                        escaped(&name),
                        list.join(", ")
                    );
                    if let Some(tick) = event {
                        text.push_str(&format!(
                            "\n[[events]]\nstep = 1\ntick = {tick}\nadd = [{}]\n",
                            cells / 2
                        ));
                    }
                    for m in movers {
                        text.push_str(&m);
                    }
                    text
                },
            )
    })
}

fn inside(map: &Map, p: &Point) -> bool {
    map.obstacles()
        .any(|c| Square::cell(c.col, c.row).interior_contains(p))
}

/// Nothing unprintable but the newlines of a multi-line text.
fn printable(what: &str, text: &str) -> Result<(), TestCaseError> {
    match text.chars().find(|&c| c != '\n' && is_unprintable(c)) {
        Some(c) => Err(TestCaseError::fail(format!(
            "{what} has {c:?} raw: {text:?}"
        ))),
        None => Ok(()),
    }
}

/// Drive `map` with `method`, checking every tick.
fn drive_checked(map: &Map, method: Method, seed: u64) -> Result<(), TestCaseError> {
    let mut d = Drive::new(map, method, RunConfig::seeded(seed))
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let mut last = d.robot();
    while let Some(tick) = d.step() {
        prop_assert!(
            !inside(d.world(), &tick.robot),
            "inside at tick {}",
            tick.tick
        );
        let ev = Evaluator::new(d.world());
        let travelled = d.travelled();
        let from = travelled.iter().rposition(|p| *p == last).unwrap_or(0);
        for s in travelled[from..].windows(2) {
            prop_assert!(
                !ev.segment_info(&s[0], &s[1]).crosses,
                "crossed an obstacle at tick {}",
                tick.tick
            );
        }
        last = tick.robot;
    }
    if d.end() == Some(End::Arrived) {
        let target = d.world().center(d.world().target);
        let at = d.robot();
        prop_assert!(
            (at.x - target.x).abs() < 1e-9 && (at.y - target.y).abs() < 1e-9,
            "arrived at {at:?}, not at the target {target:?}"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn drive_maps_load_or_say_one_line_and_drive_safely(text in drive_map(), seed in 0u64..1000) {
        let mut map = match Map::from_toml(&text, None) {
            Err(e) => {
                let message = e.to_string();
                prop_assert!(!message.trim().is_empty());
                printable("the error", &message)?;
                prop_assert!(!message.contains('\n'));
                prop_assert!(message.chars().count() <= 240, "long: {message}");
                return Ok(());
            }
            Ok(map) => map,
        };
        map.drive.max_ticks = map.drive.max_ticks.min(40);
        for line in drive::describe(&map) {
            printable("the drive in words", &line)?;
        }
        let method = [Method::Exact, Method::Solver(Algorithm::Ps)][(seed % 2) as usize];
        drive_checked(&map, method, seed)?;
        let drives = drive::run_all(&map, &[Method::Exact], &RunConfig::seeded(seed))
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        printable("the drive table", &drives.markdown())?;
    }
}

#[test]
fn a_seeded_run_reaches_every_kind_of_table() {
    // The generator makes maps that load and maps that do not, with
    // movers: one fixed seed shows both.
    let mut runner = proptest::test_runner::TestRunner::new_with_rng(
        config(),
        TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]),
    );
    let (mut loaded, mut refused, mut movers) = (0, 0, 0);
    for _ in 0..200 {
        let text = drive_map().new_tree(&mut runner).unwrap().current();
        match Map::from_toml(&text, None) {
            Ok(map) => {
                loaded += 1;
                movers += map.movers.len();
            }
            Err(_) => refused += 1,
        }
    }
    assert!(
        loaded > 10 && refused > 10 && movers > 5,
        "{loaded} {refused} {movers}"
    );
}
