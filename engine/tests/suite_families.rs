//! The suite's families for big maps (caves, city, doors, blocks) and
//! sizes given to any family: maps are the same for a seed and an index
//! whatever the count, have a path between ends far apart, take m from the
//! any-angle path, load back from their files; and a suite on them is
//! measured against the better reference.

use evopath_engine::map::{MAX_WAYPOINTS, Map, Planner, movingai};
use evopath_engine::method::Method;
use evopath_engine::planning;
use evopath_engine::reference::{ReferencePlanner, anyangle, astar};
use evopath_engine::solver::{Algorithm, RunConfig};
use evopath_engine::suite::{self, Family, SuiteRun};

const SIZE: (usize, usize) = (48, 40);

#[test]
fn big_families_are_the_same_for_a_seed_and_an_index() {
    for family in Family::LARGE {
        let all = suite::generate_all_sized(family, 7, 3, Some(SIZE));
        for (i, g) in all.iter().enumerate() {
            let again = suite::generate_sized(family, 7, i, Some(SIZE));
            assert_eq!(g.map, again.map, "{family} {i}");
            assert_eq!(g.map.to_toml(), again.map.to_toml(), "{family} {i}");
        }
        let fewer = suite::generate_all_sized(family, 7, 1, Some(SIZE));
        assert_eq!(
            fewer[0].map, all[0].map,
            "{family}: the count changes nothing"
        );
        assert_ne!(all[0].map, all[1].map, "{family}: maps differ");
        let other = suite::generate_sized(family, 8, 0, Some(SIZE));
        assert_ne!(other.map, all[0].map, "{family}: another seed, another map");
    }
}

#[test]
fn big_families_have_a_path_between_far_ends_and_load_back() {
    for family in Family::LARGE {
        for g in suite::generate_all_sized(family, 1, 4, Some(SIZE)) {
            let map = &g.map;
            let name = &map.name;
            assert_eq!((map.width(), map.height()), SIZE, "{name}");
            assert!(map.is_free(map.start) && map.is_free(map.target), "{name}");
            assert_ne!(map.start, map.target, "{name}");
            let path = astar::plan(map).unwrap_or_else(|| panic!("{name}: no path"));
            // The ends of a double sweep: far apart, on any of these maps
            // more than a third of the way across.
            assert!(
                path.length >= (SIZE.0 + SIZE.1) as f64 / 3.0,
                "{name}: ends only {} apart",
                path.length
            );
            let density = map.obstacles().count() as f64 / map.cells() as f64;
            assert!((0.05..0.9).contains(&density), "{name}: {density}");
            // Planned as an imported large map: m chosen from the
            // any-angle path's turning points when a run starts.
            assert_eq!(map.planner, Planner::for_large_maps(), "{name}");
            let turns = anyangle::turning_points(&anyangle::plan(map).expect("a path"));
            assert_eq!(
                planning::resolved(map).planner.waypoints,
                (turns + planning::AUTO_SLACK).clamp(1, MAX_WAYPOINTS),
                "{name}"
            );
            assert_eq!(map.objective.penalty, movingai::large_map_penalty(map));
            let back = Map::from_toml(&map.to_toml(), None).unwrap();
            assert_eq!(&back, map, "{name}");
        }
    }
}

#[test]
fn caves_keep_only_their_largest_cave() {
    let g = suite::generate_sized(Family::Caves, 2, 0, Some((64, 64)));
    let map = &g.map;
    // Every free cell is reached from the start (every 5th, for time).
    let mut probe = map.clone();
    for i in (0..map.cells()).step_by(5) {
        let c = map.cell_at(i);
        if map.is_free(c) && c != map.start && c != map.target {
            probe.target = c;
            assert!(astar::plan(&probe).is_some(), "{c:?} cut off");
        }
    }
}

#[test]
fn sizes_are_checked_and_given_to_the_small_families_too() {
    assert!(Family::Caves.check_size(31, 64).is_err());
    assert!(Family::City.check_size(64, 1025).is_err());
    assert!(Family::Doors.check_size(32, 1024).is_ok());
    assert!(Family::Paper.check_size(6, 6).is_ok());
    assert_eq!(Family::Blocks.default_size(), Some((256, 256)));
    assert_eq!(Family::Paper.default_size(), None);
    // Without a size the small families draw theirs as they always did.
    assert_eq!(
        suite::generate(Family::Mazes, 3, 1).map,
        suite::generate_sized(Family::Mazes, 3, 1, None).map
    );
    for family in [Family::Mazes, Family::Rooms] {
        let g = suite::generate_sized(family, 1, 0, Some((40, 36)));
        assert_eq!((g.map.width(), g.map.height()), (40, 36), "{family}");
        assert!(astar::plan(&g.map).is_some(), "{family}: connected");
        // Over 1024 cells the map plans as large maps do: m from the
        // any-angle path's turning points, plus the slack.
        assert!(g.map.planner.waypoints_auto, "{family}");
        let turns = anyangle::turning_points(&anyangle::plan(&g.map).unwrap());
        let m = (turns + planning::AUTO_SLACK).clamp(1, MAX_WAYPOINTS);
        assert_eq!(planning::resolved(&g.map).planner.waypoints, m, "{family}");
        assert!(g.map.description.contains(&format!("m = auto ({m})")));
    }
    let paper = suite::generate_sized(Family::Paper, 1, 0, Some((40, 40)));
    assert!(paper.map.planner.waypoints_auto);
    assert_eq!(
        paper.map.objective.penalty,
        movingai::large_map_penalty(&paper.map)
    );
}

#[test]
fn a_suite_of_big_maps_is_measured_against_the_better_reference() {
    let maps = suite::generate_all_sized(Family::Blocks, 1, 2, Some(SIZE));
    let spec = SuiteRun {
        family: Family::Blocks,
        suite_seed: 1,
        algorithms: &[Algorithm::Pso],
        references: &ReferencePlanner::ALL,
        seeds: 2,
        config: RunConfig::default(),
    };
    let s = suite::run(&maps, &spec).unwrap();
    assert_eq!((s.solvable, s.reference_maps), (2, 2));
    for c in &s.cases {
        assert_eq!(
            c.optimum, None,
            "{}: out of the exact search's reach",
            c.name
        );
        let of = |m: Method| c.runs.iter().find(|r| r.algorithm == m).unwrap();
        let (a, b) = (of(Method::REFERENCES[0]), of(Method::REFERENCES[1]));
        assert_eq!(c.reference_objective, Some(a.objective.min(b.objective)));
        let best = if a.objective <= b.objective { a } else { b };
        assert_eq!(c.reference_method, Some(best.algorithm));
        assert_eq!(best.gap_to_reference, Some(0.0));
        assert_eq!((a.seed, a.evaluations), (None, 0));
        for r in &c.runs {
            assert_eq!(r.success, None, "no ground truth");
            assert_eq!(r.gap, None);
            assert_eq!(r.gap_to_reference.is_some(), r.feasible);
        }
        assert_eq!(c.runs.len(), 2 + 2, "two seeds of PSO, each reference once");
    }
    let pso = &s.summaries[0];
    assert_eq!(pso.algorithm, Algorithm::Pso);
    assert!(pso.success_rate.is_nan(), "no success without an optimum");
    assert_eq!(pso.runs, 4);
    assert_eq!(s.summaries.len(), 3);
    let md = s.markdown();
    assert!(md.contains("gap to reference median"), "{md}");
    assert!(md.contains("| Any-angle (reference) |"), "{md}");
}
