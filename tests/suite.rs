//! The benchmark suite: generated maps are deterministic and well formed,
//! the larger families get an m that admits a feasible path, the solvers
//! keep their success floors on a small fixed sub-suite, and `evopath
//! suite` prints, saves and refuses as it should.

mod common;

use common::{assert_refused, evopath, scratch, small_suite, stdout};

use evopath_engine::map::Map;
use evopath_engine::optimum;
use evopath_engine::solver::Algorithm;
use evopath_engine::suite::{self, Family};

#[test]
fn maps_are_the_same_for_a_seed_and_independent_of_the_count() {
    for family in Family::SMALL {
        let count = if family == Family::Paper { 6 } else { 2 };
        let all = suite::generate_all(family, 7, count);
        for (i, g) in all.iter().enumerate() {
            let again = suite::generate(family, 7, i);
            assert_eq!(g.map, again.map, "{family} {i}");
            assert_eq!(g.map.to_toml(), again.map.to_toml(), "{family} {i}");
        }
        let other = suite::generate(family, 8, 0);
        assert_ne!(other.map, all[0].map, "{family}: another seed, another map");
        assert_ne!(all[0].map, all[1].map, "{family}: maps differ");
    }
}

#[test]
fn maps_are_well_formed_and_load_back() {
    for family in Family::SMALL {
        let count = if family == Family::Paper { 40 } else { 3 };
        for g in suite::generate_all(family, 1, count) {
            let map = &g.map;
            let (w, h) = (map.width(), map.height());
            let sides = if family == Family::Paper {
                6..=12
            } else {
                16..=32
            };
            assert!(
                sides.contains(&w) && sides.contains(&h),
                "{}: {w}x{h}",
                map.name
            );
            assert!(
                map.is_free(map.start) && map.is_free(map.target),
                "{}",
                map.name
            );
            assert_ne!(map.start, map.target, "{}", map.name);
            assert!((1..=16).contains(&map.planner.waypoints), "{}", map.name);
            if family == Family::Paper {
                assert!((2..=4).contains(&map.planner.waypoints), "{}", map.name);
                let density = map.obstacles().count() as f64 / map.cells() as f64;
                assert!((0.05..=0.40).contains(&density), "{}: {density}", map.name);
            }
            let back = Map::from_toml(&map.to_toml(), None).unwrap();
            assert_eq!(&back, map, "{}", map.name);
        }
    }
}

#[test]
fn fewest_links_is_where_a_feasible_path_begins() {
    // With m = links - 1 waypoints a feasible path exists, with one fewer
    // none does: the exact optimum is the judge.
    let mut checked = 0;
    for g in suite::generate_all(Family::Paper, 3, 30) {
        let Some(links) = evopath_engine::planning::fewest_links(&g.map, &g.segments) else {
            assert_eq!(optimum::exact(&g.map).unwrap(), None, "{}", g.map.name);
            continue;
        };
        for m in [links.saturating_sub(2), links - 1] {
            if m == 0 {
                continue;
            }
            let mut map = g.map.clone();
            map.planner.waypoints = m;
            let found = optimum::exact(&map).unwrap();
            assert_eq!(found.is_some(), m == links - 1, "{} m = {m}", map.name);
            checked += 1;
        }
    }
    assert!(checked >= 20, "{checked}");
}

#[test]
fn the_larger_families_admit_a_feasible_path() {
    for family in [Family::Mazes, Family::Rooms] {
        let g = suite::generate(family, 1, 0);
        let links = evopath_engine::planning::fewest_links(&g.map, &g.segments).expect("connected");
        assert_eq!(g.map.planner.waypoints, links.clamp(2, 16), "{family}");
        let found = optimum::exact_with(
            &g.map,
            g.segments.clone(),
            &evopath_engine::solver::RunConfig::default(),
        )
        .unwrap();
        assert!(found.is_some_and(|o| o.breakdown.feasible), "{family}");
    }
}

#[test]
fn a_suite_is_deterministic_and_keeps_its_success_floors() {
    let (a, b) = (small_suite(|_| {}), small_suite(|_| {}));
    type Runs = Vec<(f64, usize)>;
    let strip = |s: &suite::Suite| -> Vec<(String, Option<f64>, Runs)> {
        s.cases
            .iter()
            .map(|c| {
                let runs = c
                    .runs
                    .iter()
                    .map(|r| (r.objective, r.evaluations))
                    .collect();
                (c.name.clone(), c.optimum, runs)
            })
            .collect()
    };
    assert_eq!(
        strip(&a),
        strip(&b),
        "same maps, seeds and settings, same runs"
    );
    assert_eq!(a.maps, 12);
    assert!(a.solvable >= 10, "{}", a.solvable);
    // Floors a little under what the defaults reach on these 12 maps
    // (`evopath suite --maps 12 --seeds 2`).
    for s in &a.summaries {
        let floor = 0.95;
        assert!(
            s.success_rate >= floor,
            "{}: success {} below {floor}",
            s.algorithm,
            s.success_rate
        );
        assert!(
            s.feasible_rate >= 0.95,
            "{}: {}",
            s.algorithm,
            s.feasible_rate
        );
        assert_eq!(s.runs, 2 * a.solvable);
        let successes = a
            .cases
            .iter()
            .flat_map(|c| &c.runs)
            .filter(|r| r.algorithm == s.algorithm && r.success == Some(true))
            .count();
        assert_eq!(s.successes, successes, "{}", s.algorithm);
    }
}

#[test]
fn the_command_prints_json_and_markdown() {
    let o = evopath(&["suite", "--maps", "3", "--seeds", "1", "--json"]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["family"], "paper");
    assert_eq!(v["maps"], 3);
    assert_eq!(v["cases"].as_array().unwrap().len(), 3);
    assert_eq!(v["summaries"].as_array().unwrap().len(), 3);
    assert_eq!(v["cases"][0]["runs"].as_array().unwrap().len(), 3);
    let o = evopath(&[
        "suite",
        "--maps",
        "2",
        "--seeds",
        "1",
        "--algo",
        "ga",
        "--markdown",
    ]);
    assert!(o.status.success());
    let text = stdout(&o);
    assert!(text.contains("| solver | runs | success |"), "{text}");
    assert!(text.contains("| Genetic Algorithm |"), "{text}");
    assert!(!text.contains("Pattern Search"), "{text}");
}

#[test]
fn the_command_saves_the_maps_and_never_replaces_them_unasked() {
    let dir = scratch("suite-save");
    let out = dir.join("maps");
    let path = out.to_str().unwrap();
    let o = evopath(&[
        "suite", "--maps", "2", "--seeds", "1", "--algo", "pso", "--save", path,
    ]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let first = out.join("paper-000.toml");
    let text = std::fs::read_to_string(&first).unwrap();
    let map = Map::from_toml(&text, None).unwrap();
    assert_eq!(map, suite::generate(Family::Paper, 1, 0).map);
    assert!(out.join("paper-001.toml").is_file());
    std::fs::write(&first, "# mine\n").unwrap();
    let o = evopath(&["suite", "--maps", "2", "--seeds", "1", "--save", path]);
    assert_refused(&o, "paper-000.toml exists: pass --force");
    assert_eq!(std::fs::read_to_string(&first).unwrap(), "# mine\n");
    let o = evopath(&[
        "suite", "--maps", "2", "--seeds", "1", "--algo", "pso", "--save", path, "--force",
    ]);
    assert!(o.status.success());
    assert_eq!(std::fs::read_to_string(&first).unwrap(), text);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_counts_are_refused() {
    assert_refused(
        &evopath(&["suite", "--maps", "0"]),
        "--maps must be in 1..=",
    );
    assert_refused(
        &evopath(&["suite", "--seeds", "0"]),
        "--seeds must be in 1..=",
    );
    assert_refused(
        &evopath(&["suite", "--maps", "1", "--set", "ga.population=0"]),
        "--set ga.population=0",
    );
    assert_refused(
        &evopath(&["--map", "ztype", "suite"]),
        "--map does not apply to suite",
    );
}

#[test]
fn a_fewest_links_path_crosses_nothing_and_has_the_fewest_segments() {
    use evopath_engine::objective::Evaluator;
    use evopath_engine::planning::{fewest_links, fewest_links_path};
    for family in [Family::Mazes, Family::Rooms, Family::Paper] {
        for i in 0..4 {
            let g = suite::generate(family, 3, i);
            let Some(path) = fewest_links_path(&g.map, &g.segments) else {
                assert_eq!(fewest_links(&g.map, &g.segments), None);
                continue;
            };
            assert_eq!(path.first(), Some(&g.map.start));
            assert_eq!(path.last(), Some(&g.map.target));
            assert_eq!(Some(path.len() - 1), fewest_links(&g.map, &g.segments));
            let ev = Evaluator::with_segments(&g.map, g.segments.clone());
            for pair in path.windows(2) {
                let (a, b) = (g.map.center(pair[0]), g.map.center(pair[1]));
                assert!(!ev.segment_info(&a, &b).crosses, "{family} {i}: {pair:?}");
                assert!(!g.map.is_obstacle(pair[1]));
            }
        }
    }
}

#[test]
fn without_a_warm_start_every_solver_starts_from_a_fewest_links_path() {
    use evopath_engine::planning::{self, links_start};
    use evopath_engine::solver::{NoObserver, RunConfig};
    // Mazes: without the start, some runs end with no feasible path.
    let g = suite::generate(Family::Mazes, 1, 0);
    let start = g.map.center(g.map.start);
    let z = links_start(&g.map, &g.segments, start).expect("m admits the path");
    assert_eq!(z.len(), 2 * g.map.planner.waypoints);
    let mut ev = evopath_engine::objective::Evaluator::new(&g.map);
    let seeded = ev.breakdown(&z);
    assert!(seeded.feasible);
    for a in Algorithm::ALL {
        for seed in 1..=2 {
            let options = RunConfig {
                seed,
                ..RunConfig::default()
            };
            let run = planning::plan(&g.map, a, &options, &mut NoObserver);
            assert!(run.breakdown.feasible, "{a} seed {seed}");
            assert!(
                run.breakdown.objective <= seeded.objective,
                "{a} seed {seed}"
            );
        }
    }
    // From an off-centre point (a drive's replanning) there is none.
    let off = evopath_engine::geometry::Point::new(start.x + 0.25, start.y);
    assert_eq!(links_start(&g.map, &g.segments, off), None);
}

/// `suite --family city --size 40x36 --maps 2 --seeds 1 --algo
/// pso,astar,anyangle --json` with `extra`.
fn city_suite(extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "suite",
        "--family",
        "city",
        "--size",
        "40x36",
        "--maps",
        "2",
        "--seeds",
        "1",
        "--algo",
        "pso,astar,anyangle",
        "--json",
    ];
    args.extend_from_slice(extra);
    let o = evopath(&args);
    assert!(o.status.success(), "{}", common::stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn big_families_run_against_the_better_reference() {
    let v = city_suite(&[]);
    assert_eq!(v["family"], "city");
    assert_eq!(
        (v["maps"].as_u64(), v["reference_maps"].as_u64()),
        (Some(2), Some(2))
    );
    let names: Vec<&str> = v["summaries"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["algorithm"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["pso", "astar", "anyangle"]);
    for s in v["summaries"].as_array().unwrap() {
        assert!(s["success_rate"].is_null(), "no ground truth: {s}");
        assert!(s.get("gap_to_reference_median").is_some());
    }
    for c in v["cases"].as_array().unwrap() {
        assert_eq!(
            (c["width"].as_u64(), c["height"].as_u64()),
            (Some(40), Some(36))
        );
        assert!(c["optimum"].is_null());
        let refs: Vec<f64> = c["runs"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|r| r["seed"].is_null())
            .map(|r| r["objective"].as_f64().unwrap())
            .collect();
        assert_eq!(refs.len(), 2, "each reference once");
        assert_eq!(
            c["reference_objective"].as_f64(),
            Some(refs[0].min(refs[1]))
        );
    }
}

#[test]
fn big_families_load_back_from_their_files_and_run_the_same_again() {
    let dir = scratch("suite-big");
    let out = dir.join("maps");
    let v = city_suite(&["--save", out.to_str().unwrap()]);
    for i in 0..2 {
        let file = out.join(format!("city-{i:03}.toml"));
        let map = Map::from_toml(&std::fs::read_to_string(&file).unwrap(), None).unwrap();
        assert_eq!(
            map,
            suite::generate_sized(Family::City, 1, i, Some((40, 36))).map
        );
    }
    let objectives = |v: &serde_json::Value| -> Vec<serde_json::Value> {
        v["cases"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|c| c["runs"].as_array().unwrap().clone())
            .map(|r| r["objective"].clone())
            .collect()
    };
    assert_eq!(
        objectives(&city_suite(&[])),
        objectives(&v),
        "the same runs"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_suite_of_big_maps_says_what_it_measures_against() {
    let md = stdout(&evopath(&[
        "suite",
        "--family",
        "doors",
        "--size",
        "40x32",
        "--maps",
        "1",
        "--seeds",
        "1",
        "--algo",
        "ps,anyangle",
        "--markdown",
    ]));
    assert!(md.contains("out of the exact search's reach"), "{md}");
}

#[test]
fn sizes_are_refused_with_one_line() {
    assert_refused(
        &evopath(&["suite", "--family", "caves", "--size", "16x16"]),
        "the caves family takes sides of 32 to 1024 cells",
    );
    assert_refused(
        &evopath(&["suite", "--family", "paper", "--size", "big"]),
        "--size takes WxH",
    );
    assert_refused(
        &evopath(&["suite", "--family", "blocks", "--size", "2000x64"]),
        "not 2000x64",
    );
}
