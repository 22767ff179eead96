//! The Moving AI importer on the benchmark maps in ../shared/data/movingai/
//! (the team's shared data, beside the repository). Where that folder is
//! absent the test says so on stderr and checks the importer on a map it
//! writes itself instead.

use std::path::{Path, PathBuf};

use evopath::map::Map;
use evopath::map::movingai::{apply_problem, parse_map, parse_scen};
use evopath::objective::Evaluator;

fn data_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/movingai");
    dir.is_dir().then_some(dir)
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
            apply_problem(&mut m, p).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        apply_problem(&mut map, &problems[0]).unwrap();
    }
    // The TOML written for it loads back to the same map.
    let back = Map::from_toml(&map.to_toml(), None).unwrap();
    assert_eq!(back, map, "{name}");
    // The objective runs on it.
    let mut ev = Evaluator::new(&map);
    let z = evopath::solver::straight_line(&map);
    assert!(ev.cost(&z).objective.is_finite());
    map
}

#[test]
fn benchmark_maps_import_with_their_scenarios() {
    let Some(dir) = data_dir() else {
        eprintln!("../shared/data/movingai not found: checking a generated map only");
        let text = "type octile\nheight 4\nwidth 5\nmap\n.....\n.@@@.\n.....\nT...G\n";
        let map = check_map(text, "generated", None);
        assert_eq!(map.obstacle_numbers(), vec![2, 12, 13, 14]);
        return;
    };
    let pairs = [
        ("empty-8-8.map", None),
        ("maze-32-32-2.map", Some("maze-32-32-2-even-1.scen")),
        ("random-32-32-10.map", Some("random-32-32-10-even-1.scen")),
        ("room-32-32-4.map", Some("room-32-32-4-even-1.scen")),
        ("arena.map", Some("arena.map.scen")),
        ("den312d.map", Some("den312d.map.scen")),
        ("Berlin_0_256.map", Some("Berlin_0_256.map.scen")),
        ("maze512-1-0.map", Some("maze512-1-0.map.scen")),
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
