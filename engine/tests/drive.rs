//! Drives (docs/model.md, drives): the robot reaches the target on the
//! built-in drive maps, never enters an obstacle, movers and events follow
//! their rules, warm starts are never worse than the rest of the plan, and
//! planning from an off-centre point agrees with brute force.

use std::path::Path;

use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

mod support;

use support::{brute_force, random_map};

use evopath_engine::drive::{self, Drive, End, Method};
use evopath_engine::geometry::{Point, Square};
use evopath_engine::map::{Cell, Map, Mode, Mover, Repeat, Replan, Smoothness};
use evopath_engine::objective::Evaluator;
use evopath_engine::optimum;
use evopath_engine::solver::{Algorithm, Problem, RunConfig};

/// True if `p` lies in the open interior of an obstacle cell of `map`.
fn inside(map: &Map, p: &Point) -> bool {
    map.obstacles()
        .any(|c| Square::cell(c.col, c.row).interior_contains(p))
}

/// Drive to the end, checking after every tick that the robot is not
/// inside an obstacle of the world as it is then.
fn drive_checked(map: &Map, method: Method, seed: u64) -> Drive {
    let mut d = Drive::new(map, method, RunConfig::seeded(seed)).unwrap();
    while let Some(tick) = d.step() {
        assert!(
            !inside(d.world(), &tick.robot),
            "{method} seed {seed}: robot inside an obstacle at tick {} at {:?}",
            tick.tick,
            tick.robot
        );
    }
    d
}

#[test]
fn every_planner_reaches_the_target_on_each_built_in_drive_map() {
    for name in ["initial", "patrol", "gates"] {
        let map = Map::builtin(name).unwrap();
        for method in Method::ALL {
            for seed in 1..=2 {
                let d = drive_checked(&map, method, seed);
                let r = d.report();
                assert_eq!(r.end, Some(End::Arrived), "{name} {method} seed {seed}");
                let target = map.center(map.target);
                assert_eq!(*r.travelled.last().unwrap(), target);
                assert!(r.length >= (target - map.center(map.start)).norm());
            }
        }
    }
}

#[test]
fn the_paper_map_event_blocks_the_first_plans_at_tick_10() {
    let map = Map::initial();
    assert_eq!(map.events[0].drive_tick(&map.drive), 10);
    for method in Method::ALL {
        let r = drive_checked(&map, method, 1).report();
        assert_eq!(r.first_blocked, Some(10), "{method}");
        let replan = r.replannings.iter().find(|p| p.tick == 10).unwrap();
        assert!(replan.blocked && replan.adopted && replan.feasible);
    }
}

#[test]
fn the_gates_map_makes_every_planner_wait_for_the_gate() {
    let map = Map::builtin("gates").unwrap();
    for method in Method::ALL {
        let r = drive_checked(&map, method, 1).report();
        // The gate lifts at tick 6: ticks 0..=5 have no feasible path.
        assert_eq!(r.blocked_ticks, 6, "{method}");
        let first_feasible = r.replannings.iter().find(|p| p.feasible).unwrap();
        assert_eq!(first_feasible.tick, 6, "{method}");
    }
}

#[test]
fn a_drive_is_deterministic_for_map_settings_and_seed() {
    for name in ["patrol", "gates"] {
        let mut map = Map::builtin(name).unwrap();
        map.drive.replan = Replan::Ticks(4);
        for method in [
            Method::Solver(Algorithm::Ga),
            Method::Solver(Algorithm::Pso),
        ] {
            let a = drive_checked(&map, method, 7).report().without_times();
            let b = drive_checked(&map, method, 7).report().without_times();
            assert_eq!(a, b, "{name} {method}");
        }
    }
}

#[test]
fn the_first_plan_is_the_plan_of_the_same_seed() {
    let map = Map::builtin("patrol").unwrap();
    for a in Algorithm::ALL {
        let mut d = Drive::new(&map, Method::Solver(a), RunConfig::seeded(5)).unwrap();
        d.step().unwrap();
        let run = evopath_engine::planning::plan(
            &map,
            a,
            &evopath_engine::solver::RunConfig {
                seed: 5,
                ..Default::default()
            },
            &mut evopath_engine::solver::NoObserver,
        );
        assert_eq!(d.previous_plan(), None);
        assert_eq!(d.plan(), &run.breakdown.points[..], "{a}");
    }
}

#[test]
fn the_references_drive_from_the_cell_holding_the_robot() {
    let mut off_centre = 0;
    for name in ["initial", "patrol", "gates"] {
        let map = Map::builtin(name).unwrap();
        for method in Method::REFERENCES {
            let mut d = Drive::new(&map, method, RunConfig::seeded(1)).unwrap();
            loop {
                let before = d.robot();
                let Some(tick) = d.step() else { break };
                assert!(!inside(d.world(), &tick.robot), "{name} {method}");
                let Some(r) = tick.replanning.filter(|r| r.adopted) else {
                    continue;
                };
                let (world, plan) = (d.world(), d.plan());
                // The robot's point, then the reference's path from the
                // centre of the robot's cell (one point when it is there).
                assert_eq!(plan[0], before, "{name} {method} tick {}", r.tick);
                let centre = world.center(world.cell_of_point(&before));
                if before != centre {
                    off_centre += 1;
                    assert_eq!(plan[1], centre, "{name} {method} tick {}", r.tick);
                }
                assert_eq!(*plan.last().unwrap(), world.center(world.target));
                let b = Evaluator::new(world).breakdown_of_points(plan.to_vec());
                assert!((b.objective - r.objective).abs() < 1e-9, "{name} {method}");
                assert!(b.feasible && r.feasible, "{name} {method}");
            }
            assert_eq!(d.end(), Some(End::Arrived), "{name} {method}");
            let again = drive_checked(&map, method, 2).report().without_times();
            assert_eq!(
                d.report().without_times().travelled,
                again.travelled,
                "no seed"
            );
        }
    }
    assert!(off_centre > 0, "some replan starts off a centre");
}

#[test]
fn warm_start_is_never_worse_than_the_rest_of_a_feasible_plan() {
    let mut checked = 0;
    for name in ["initial", "patrol", "gates"] {
        let mut map = Map::builtin(name).unwrap();
        map.drive.replan = Replan::Ticks(3);
        for mode in [Mode::Cell, Mode::Continuous] {
            map.planner.mode = mode;
            // Pattern search in continuous mode takes a few hundred
            // milliseconds a plan with its 45 restarts; a few show the rule.
            map.planner.ps.restarts = if mode == Mode::Cell { 45 } else { 3 };
            for a in Algorithm::ALL {
                let r = drive_checked(&map, Method::Solver(a), 3).report();
                for p in r.replannings.iter().filter(|p| !p.blocked && p.tick > 0) {
                    let current = p.current.unwrap();
                    assert!(
                        p.objective <= current,
                        "{name} {mode} {a} tick {}: new {} worse than the rest {current}",
                        p.tick,
                        p.objective
                    );
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 60, "only {checked} replans compared");
}

#[test]
fn hysteresis_keeps_a_feasible_plan_unless_the_new_one_is_better_by_the_margin() {
    let mut map = Map::builtin("patrol").unwrap();
    map.drive.replan = Replan::Every;
    map.drive.margin = 0.5;
    let r = drive_checked(&map, Method::Exact, 1).report();
    for p in r.replannings.iter().filter(|p| p.tick > 0 && !p.blocked) {
        let current = p.current.unwrap();
        assert_eq!(
            p.adopted,
            current - p.objective > 0.5 * current,
            "tick {}",
            p.tick
        );
    }
    assert_eq!(r.end, Some(End::Arrived));
}

/// A 6 x 3 strip with a one-cell mover in the middle row.
fn strip(mover: Mover, extra: &[Cell]) -> Map {
    let mut map = Map::new(6, 3).unwrap();
    map.start = Cell::new(0, 1);
    map.target = Cell::new(5, 1);
    for c in mover.cells.iter().chain(extra) {
        map.set_obstacle(*c, true);
    }
    map.movers.push(mover);
    map
}

#[test]
fn movers_follow_their_repeat_rule_and_wait_for_the_robot_target_and_obstacles() {
    // A block on the top row bouncing two cells right and back, alone.
    let mut map = strip(
        Mover {
            cells: vec![Cell::new(1, 2)],
            steps: vec![(1, 0), (1, 0)],
            every: 1,
            first: 1,
            repeat: Repeat::Bounce,
        },
        &[],
    );
    map.drive.speed = 0.1;
    let mut d = Drive::new(&map, Method::Exact, RunConfig::seeded(1)).unwrap();
    let mut cols = Vec::new();
    for _ in 0..7 {
        d.step().unwrap();
        cols.push(d.mover_cells().next().unwrap()[0].col);
    }
    assert_eq!(cols, vec![1, 2, 3, 2, 1, 2, 3]);

    // A block that would move onto another obstacle waits and tries the
    // same offset again.
    let blocked = strip(
        Mover {
            cells: vec![Cell::new(1, 2)],
            steps: vec![(1, 0), (0, -2)],
            every: 1,
            first: 1,
            repeat: Repeat::Once,
        },
        &[Cell::new(2, 2)],
    );
    let mut d = Drive::new(&blocked, Method::Exact, RunConfig::seeded(1)).unwrap();
    for _ in 0..3 {
        d.step().unwrap();
        assert_eq!(d.mover_cells().next().unwrap(), &[Cell::new(1, 2)]);
    }

    // A block next to the target does not move onto it.
    let at_target = strip(
        Mover {
            cells: vec![Cell::new(4, 2)],
            steps: vec![(1, -1)],
            every: 1,
            first: 1,
            repeat: Repeat::Once,
        },
        &[],
    );
    let mut d = Drive::new(&at_target, Method::Exact, RunConfig::seeded(1)).unwrap();
    d.step().unwrap();
    assert_eq!(d.mover_cells().next().unwrap(), &[Cell::new(4, 2)]);

    // A block never moves onto the cell holding the robot: it waits until
    // the robot has left.
    let mut onto_robot = strip(
        Mover {
            cells: vec![Cell::new(0, 2)],
            steps: vec![(0, -1)],
            every: 1,
            first: 1,
            repeat: Repeat::Once,
        },
        &[],
    );
    onto_robot.drive.speed = 0.25;
    let mut d = Drive::new(&onto_robot, Method::Exact, RunConfig::seeded(1)).unwrap();
    let mut waited = 0;
    while d.step().is_some() {
        let robot_cell = d.world().cell_of_point(&d.robot());
        let block = d.mover_cells().next().unwrap()[0];
        if block == Cell::new(0, 2) {
            waited += 1;
        }
        assert_ne!(block, robot_cell);
    }
    assert!(waited >= 1, "the block never had to wait");
    assert_eq!(d.end(), Some(End::Arrived));
}

#[test]
fn events_happen_at_their_tick_or_at_step_times_event_ticks() {
    let mut map = Map::initial();
    map.events[0].tick = None;
    map.drive.event_ticks = 4;
    let mut d = Drive::new(&map, Method::Exact, RunConfig::seeded(1)).unwrap();
    for t in 0..6 {
        let tick = d.step().unwrap();
        assert_eq!(tick.changed, t == 4, "tick {t}");
        let moved = d.world().is_obstacle(map.cell(58).unwrap());
        assert_eq!(moved, t >= 4, "tick {t}");
    }
}

#[test]
fn a_cancelled_drive_stops_before_the_next_tick() {
    let flag = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let config = RunConfig {
        cancel: Some(flag.clone()),
        ..RunConfig::seeded(1)
    };
    let mut d = Drive::new(&Map::initial(), Method::Solver(Algorithm::Ps), config).unwrap();
    d.step().unwrap();
    flag.store(true, std::sync::atomic::Ordering::Relaxed);
    assert!(d.step().is_none());
    assert_eq!(d.end(), Some(End::Cancelled));
    assert_eq!(d.tick(), 1);
}

#[test]
fn the_exact_reference_refuses_continuous_mode() {
    let mut map = Map::initial();
    map.planner.mode = Mode::Continuous;
    assert!(Drive::new(&map, Method::Exact, RunConfig::seeded(1)).is_err());
    assert!(drive::run_all(&map, &[Method::Exact], &RunConfig::seeded(1)).is_err());
}

/// A free point off the cell centres (and off the cell edges).
fn off_centre_point(rng: &mut ChaCha8Rng, map: &Map) -> Point {
    loop {
        let c = map.cell_at(rng.random_range(0..map.cells()));
        if map.is_free(c) && c != map.target {
            return Point::new(
                c.col as f64 + rng.random_range(0.05..0.95),
                c.row as f64 + rng.random_range(0.05..0.95),
            );
        }
    }
}

#[test]
fn planning_from_an_off_centre_point_agrees_with_brute_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut compared = 0;
    for round in 0..16 {
        for smoothness in [Smoothness::Heading, Smoothness::Turn] {
            let mut map = random_map(&mut rng, 5, 4 + round % 2, 0.2);
            map.planner.waypoints = 1 + round % 2;
            map.objective.smoothness = smoothness;
            map.objective.k = [0.0, 0.5, 1.1][round % 3];
            let from = off_centre_point(&mut rng, &map);
            let (bf, bf_feasible) = brute_force(&map, Some(from));
            let segments = evopath_engine::objective::Segments::of(&map);
            match optimum::exact_from(
                &map,
                segments,
                from,
                &evopath_engine::solver::RunConfig::default(),
            )
            .unwrap()
            {
                Some(opt) => {
                    assert!(
                        bf_feasible,
                        "round {round}: brute force found nothing feasible"
                    );
                    assert_eq!(opt.breakdown.points[0], from);
                    assert!(
                        (opt.breakdown.objective - bf).abs() < 1e-9,
                        "round {round} {smoothness}: exact {} vs brute force {bf}",
                        opt.breakdown.objective
                    );
                    compared += 1;
                }
                None => assert!(!bf_feasible, "round {round}: exact found nothing"),
            }
        }
    }
    assert!(compared >= 16, "only {compared} maps had a feasible path");
}

#[test]
fn waypoint_probes_from_an_off_centre_point_equal_full_evaluations() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for round in 0..40 {
        let mut map = random_map(&mut rng, 6, 6, 0.2);
        map.planner.waypoints = 3;
        if round % 2 == 1 {
            map.objective.smoothness = evopath_engine::map::Smoothness::Turn;
        }
        let from = off_centre_point(&mut rng, &map);
        let mut ev = Evaluator::new(&map);
        ev.set_start(from);
        let z: Vec<f64> = (0..6).map(|_| rng.random_range(0.0..6.0)).collect();
        let mut full = ev.clone();
        let moves = ev.waypoint_moves().unwrap();
        assert_eq!(moves.load(&z), full.cost(&z));
        for _ in 0..10 {
            let j = rng.random_range(0..3);
            let (x, y) = (rng.random_range(0.0..6.0), rng.random_range(0.0..6.0));
            let mut moved = z.clone();
            moved[2 * j] = x;
            moved[2 * j + 1] = y;
            assert_eq!(moves.probe(j, x, y, false), Some(full.cost(&moved)));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Random maps with random movers: the robot is never inside an
    /// obstacle, after any tick, whatever the planner.
    #[test]
    fn the_robot_is_never_inside_an_obstacle(seed in 0u64..1_000_000, speed in 0.2f64..1.5) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut map = random_map(&mut rng, 7, 7, 0.15);
        map.planner.waypoints = 2;
        map.drive.speed = speed;
        map.drive.max_ticks = 60;
        map.drive.replan = [Replan::Blocked, Replan::Every, Replan::Ticks(3)][(seed % 3) as usize];
        let obstacles: Vec<Cell> = map.obstacles().collect();
        for c in obstacles.iter().take(3) {
            let steps = (0..rng.random_range(1..4))
                .map(|_| [(1, 0), (-1, 0), (0, 1), (0, -1)][rng.random_range(0..4)])
                .collect();
            map.movers.push(Mover {
                cells: vec![*c],
                steps,
                every: rng.random_range(1..3),
                first: rng.random_range(1..4),
                repeat: [Repeat::Once, Repeat::Loop, Repeat::Bounce][rng.random_range(0..3)],
            });
        }
        let method = [Method::Exact, Method::Solver(Algorithm::Ps)][(seed % 2) as usize];
        let mut d = Drive::new(&map, method, RunConfig::seeded(seed)).unwrap();
        let mut last = d.robot();
        while let Some(tick) = d.step() {
            prop_assert!(!inside(d.world(), &tick.robot), "inside at tick {}", tick.tick);
            // Every piece of travel this tick is clear of the obstacles.
            let ev = Evaluator::new(d.world());
            let travelled = d.travelled();
            let from = travelled.iter().rposition(|p| *p == last).unwrap_or(0);
            for s in travelled[from..].windows(2) {
                prop_assert!(!ev.segment_info(&s[0], &s[1]).crosses, "crossed at tick {}", tick.tick);
            }
            last = tick.robot;
        }
    }
}

#[test]
fn drive_tables_load_save_and_refuse_bad_values_with_a_position() {
    for name in ["initial", "patrol", "gates"] {
        let map = Map::builtin(name).unwrap();
        let back = Map::from_toml(&map.to_toml(), None).unwrap();
        assert_eq!(back, map, "{name}");
    }
    // A mover whose block an edit erased is not saved: the file loads.
    let mut edited = Map::builtin("patrol").unwrap();
    edited.set_obstacle(edited.cell(41).unwrap(), false);
    let back = Map::from_toml(&edited.to_toml(), None).unwrap();
    assert!(back.movers.is_empty());
    let base = "name = \"x\"\nwidth = 4\nheight = 4\nobstacles = [6]\nstart = 1\ntarget = 16\n";
    let cases = [
        ("[drive]\nspeed = 0\n", "speed", (9, 9)),
        ("[drive]\nreplan = \"sometimes\"\n", "replan", (9, 10)),
        ("[drive]\nreplan = 0\n", "replan", (9, 10)),
        ("[drive]\nmargin = -0.1\n", "margin", (9, 10)),
        ("[drive]\nspeeed = 1\n", "unknown field", (9, 1)),
        (
            "[[movers]]\ncells = [7]\nsteps = [[1, 0]]\n",
            "not an obstacle",
            (9, 10),
        ),
        (
            "[[movers]]\ncells = [6]\nsteps = [[1, 0, 2]]\n",
            "pair",
            (10, 10),
        ),
        (
            "[[movers]]\ncells = [6]\nsteps = []\n",
            "at least one offset",
            (10, 9),
        ),
        (
            "[[movers]]\ncells = [6]\nsteps = [[1, 0]]\nrepeat = \"twice\"\n",
            "repeat",
            (11, 10),
        ),
        (
            "[[movers]]\ncells = [6]\nsteps = [[1, 0]]\nevery = 0\n",
            "every",
            (11, 9),
        ),
        (
            "[[events]]\nstep = 1\ntick = 0\nadd = [7]\n",
            "tick",
            (10, 8),
        ),
    ];
    for (table, needle, (line, col)) in cases {
        let text = format!("{base}\n{table}");
        let err = Map::from_toml(&text, Some(Path::new("bad.toml"))).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains(needle), "{table:?}: {msg}");
        assert_eq!(err.position, Some((line, col)), "{table:?}: {msg}");
        assert!(
            msg.starts_with(&format!("bad.toml:{line}:{col}: ")),
            "{msg}"
        );
    }
}

#[test]
fn drive_settings_change_through_set_keys_and_saving_keeps_the_file_layout() {
    let text = evopath_engine::map::builtin_text("patrol").unwrap();
    let map = Map::builtin("patrol").unwrap();
    let faster = map.with_setting("drive.speed", "1.5").unwrap();
    assert_eq!(faster.drive.speed, 1.5);
    let every = map.with_setting("replan", "every").unwrap();
    assert_eq!(every.drive.replan, Replan::Every);
    let n = map.with_setting("drive.replan", "4").unwrap();
    assert_eq!(n.drive.replan, Replan::Ticks(4));
    assert_eq!(n.setting("drive.replan").as_deref(), Some("4"));
    assert!(map.with_setting("drive.speed", "0").is_err());
    let saved = faster.to_toml_over(text);
    assert!(saved.contains("speed = 1.5"), "{saved}");
    // The layout of the file stays: the picture and the movers as written.
    assert!(
        saved.contains("[[movers]]\ncells = [41, 42, 51, 52]"),
        "{saved}"
    );
    assert_eq!(Map::from_toml(&saved, None).unwrap(), faster);
}

#[test]
fn an_edit_during_a_drive_is_a_world_change_at_the_next_tick() {
    let map = Map::initial();
    let mut d = Drive::new(&map, Method::Exact, RunConfig::seeded(1)).unwrap();
    for _ in 0..3 {
        d.step().unwrap();
    }
    // Block the robot's next waypoint and try to put an obstacle on
    // the robot's own cell.
    let next = d.rest()[1];
    let mut edited = d.world().clone();
    let robot_cell = d.world().cell_of_point(&d.robot());
    edited.set_obstacle(d.world().cell_of_point(&next), true);
    edited.set_start(Cell::new(9, 0));
    edited.set_obstacle(robot_cell, true);
    assert!(!d.edit_obstacles(&edited), "the robot's cell was refused");
    assert!(!d.world().is_obstacle(robot_cell));
    assert!(d.world().is_obstacle(d.world().cell_of_point(&next)));
    let tick = d.step().unwrap();
    assert!(tick.changed);
    let replan = tick.replanning.unwrap();
    assert!(replan.blocked && replan.adopted && replan.feasible);
    let other_size = Map::new(5, 5).unwrap();
    assert!(!d.edit_obstacles(&other_size));
    d.run();
    assert_eq!(d.end(), Some(End::Arrived));
    assert!(!inside(d.world(), &d.robot()));
}
