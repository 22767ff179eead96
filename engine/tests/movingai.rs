//! The Moving AI importer on the benchmark maps the repository ships in
//! maps/movingai/ (see its README).

use std::path::{Path, PathBuf};

use evopath_engine::map::Map;
use evopath_engine::map::movingai::{apply_problem, parse_map, parse_scen};
use evopath_engine::objective::Evaluator;

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../maps/movingai")
}

fn check_map(text: &str, name: &str, scen: Option<&str>) -> Map {
    let mut map = parse_map(text, name).unwrap_or_else(|e| panic!("{name}: {e}"));
    let free = map.cells() - map.obstacles().count();
    assert!(free >= 2);
    // The penalty is above any feasible path: longer than any path that
    // visits m + 1 segments each at most width + height long.
    let bound = (map.width() + map.height()) as f64 * (map.planner.waypoints + 1) as f64;
    assert!(map.objective.penalty > bound + 10.0 + 16.0 * std::f64::consts::FRAC_PI_2);
    if let Some(scen) = scen {
        let problems = parse_scen(scen).unwrap_or_else(|e| panic!("{name}.scen: {e}"));
        assert!(!problems.is_empty());
        // Every problem's start and goal is free on the map.
        for p in problems.iter().take(200) {
            let mut m = map.clone();
            apply_problem(&mut m, name, p).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        apply_problem(&mut map, name, &problems[0]).unwrap();
    }
    // The TOML written for it loads back to the same map.
    let back = Map::from_toml(&map.to_toml(), None).unwrap();
    assert_eq!(back, map, "{name}");
    // The objective runs on it.
    let mut ev = Evaluator::new(&map);
    let z = evopath_engine::planning::straight_line(&map);
    assert!(ev.cost(&z).objective.is_finite());
    map
}

#[test]
fn benchmark_maps_import_with_their_scenarios() {
    let dir = data_dir();
    // A map written here, besides the shipped ones.
    let text = "type octile\nheight 4\nwidth 5\nmap\n.....\n.@@@.\n.....\nT...G\n";
    let map = check_map(text, "generated", None);
    assert_eq!(map.obstacle_numbers(), vec![1, 12, 13, 14]);
    let pairs = [
        ("empty-8-8.map", None),
        ("maze-32-32-2.map", Some("maze-32-32-2-even-1.scen")),
        ("random-32-32-10.map", Some("random-32-32-10-even-1.scen")),
        ("room-32-32-4.map", Some("room-32-32-4-even-1.scen")),
        ("arena.map", Some("arena.map.scen")),
        ("den312d.map", Some("den312d.map.scen")),
        ("Berlin_0_256.map", Some("Berlin_0_256.map.scen")),
        ("maze512-1-0.map", Some("maze512-1-0-every-100th.map.scen")),
        ("small.map", Some("small.map.scen")),
    ];
    for (file, scen) in pairs {
        let text = std::fs::read_to_string(dir.join(file)).unwrap();
        let scen = scen.map(|s| std::fs::read_to_string(dir.join(s)).unwrap());
        let map = check_map(&text, file, scen.as_deref());
        let header: Vec<&str> = text.lines().take(3).collect();
        assert_eq!(header[1], format!("height {}", map.height()));
        assert_eq!(header[2], format!("width {}", map.width()));
    }
    let empty = parse_map(
        &std::fs::read_to_string(dir.join("empty-8-8.map")).unwrap(),
        "e",
    )
    .unwrap();
    assert_eq!(empty.obstacles().count(), 0);
}

#[test]
fn benchmark_scenarios_are_refused_on_another_map() {
    let small = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n";
    let mut map = parse_map(small, "random").unwrap();
    let before = map.clone();
    let scen = std::fs::read_to_string(data_dir().join("Berlin_0_256.map.scen")).unwrap();
    let problems = parse_scen(&scen).unwrap();
    assert_eq!(problems[0].map_file, "Berlin_0_256.map");
    assert_eq!((problems[0].width, problems[0].height), (256, 256));
    for (i, p) in problems.iter().take(3).enumerate() {
        let err = apply_problem(&mut map, "data/random.map", p).unwrap_err();
        assert_eq!(err.line, Some(i + 2));
        assert_eq!(
            err.to_string(),
            format!(
                "line {}: this problem is for Berlin_0_256.map (256 x 256), not random.map (4 x 3)",
                i + 2
            )
        );
    }
    // The right name with the wrong size is refused too.
    let mut wrong_size = problems[0].clone();
    wrong_size.map_file = "maps/random.map".into();
    let err = apply_problem(&mut map, "random.map", &wrong_size).unwrap_err();
    assert_eq!(
        err.to_string(),
        "line 2: this problem gives random.map as 256 x 256, but the map is 4 x 3"
    );
    assert_eq!(map, before);
    // A problem for this map (folders in its map field aside) applies.
    let ok = parse_scen("version 1.0\n0\tmaps/street/random.map\t4\t3\t0\t2\t3\t0\t3.8\n").unwrap();
    apply_problem(&mut map, "random.map", &ok[0]).unwrap();
    assert_eq!((map.number(map.start), map.number(map.target)), (1, 12));
}

#[test]
fn map_headers_and_scenario_lines_are_checked() {
    let map_cases = [
        (
            "type hex\nheight 2\nwidth 2\nmap\n..\n..\n",
            "line 1: map type \"hex\" is not supported: the first line must be `type octile`",
        ),
        (
            "type octile\nheight 3 7\nwidth 2\nmap\n..\n..\n",
            "line 2: `height` needs exactly one whole number, got \"3 7\"",
        ),
        (
            "type octile\nheight 2\nwidth 2.5\nmap\n..\n..\n",
            "line 3: `width` needs exactly one whole number, got \"2.5\"",
        ),
        (
            "type octile\nheight 2\nwidth -2\nmap\n..\n..\n",
            "line 3: `width` needs exactly one whole number, got \"-2\"",
        ),
        (
            "type octile\nwidth 2\nheight 2\nmap\n..\n..\n",
            "line 2: expected `height`, found \"width 2\"",
        ),
    ];
    for (text, message) in map_cases {
        assert_eq!(parse_map(text, "x").unwrap_err().to_string(), message);
    }
    let good = "0\tx.map\t2\t2\t0\t0\t1\t1\t1.41421356";
    let scen_cases = [
        ("x.map\n".to_string(), "line 1: not a scenario file"),
        (format!("{good}\n"), "line 1: not a scenario file"),
        ("version 2\n".to_string(), "line 1: scenario version \"2\""),
        (
            format!("version 1\n{}\n", good.replace("x.map\t2", "x.map\ttwo")),
            "line 2: field 3 is not a whole number: \"two\"",
        ),
        (
            format!("version 1\n{good}\n{}\n", good.replace("1.41421356", "far")),
            "line 3: field 9 is not a non-negative number: \"far\"",
        ),
        (
            format!("version 1\n{}\n", good.replacen('\t', " ", 1)),
            "line 2: expected 9 tab-separated fields, found 8",
        ),
    ];
    for (text, needle) in scen_cases {
        let err = parse_scen(&text).unwrap_err().to_string();
        assert!(err.contains(needle), "{err:?} lacks {needle:?}");
    }
}
