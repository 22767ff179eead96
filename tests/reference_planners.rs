//! The references (A*, any-angle) as planners of the command line: an
//! entry per reference in `run`, `compare` and `drive` JSON with a solver's
//! fields, A* at the scenario's optimal length, any-angle never worse than
//! A*, the better of the two as what gaps measure against where the exact
//! search cannot run, and drives replanning from the robot's cell.

mod common;

use std::process::Output;

use common::{evopath, stderr, stdout};

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "failed: {}", stderr(o));
    serde_json::from_str(&stdout(o)).expect("valid JSON")
}

/// Problem `n` of a shipped Moving AI map imported to TOML in `dir` (as a
/// user would), with the scenario's optimal length.
fn imported(dir: &std::path::Path, map: &str, n: usize) -> (String, f64) {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/maps/movingai/");
    let out = dir.join(format!("{map}-{n}.toml"));
    let scen = format!("{root}{map}.map.scen");
    let o = evopath(&[
        "import",
        &format!("{root}{map}.map"),
        "--scen",
        &scen,
        "--problem",
        &n.to_string(),
        "--out",
        out.to_str().unwrap(),
        "--force",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let line = std::fs::read_to_string(&scen).unwrap();
    let line = line.lines().nth(n).unwrap();
    let optimal = line.split('\t').nth(8).unwrap().trim().parse().unwrap();
    (out.display().to_string(), optimal)
}

#[test]
fn run_json_has_an_entry_per_reference_with_a_solver_s_fields() {
    let dir = common::scratch("run-refs");
    let (map, optimal) = imported(&dir, "arena", 120);
    let v = json(&evopath(&[
        "run",
        "--map",
        &map,
        "--algo",
        "ps,astar,anyangle",
        "--json",
    ]));
    let results = v["results"].as_array().unwrap();
    let names: Vec<&str> = results
        .iter()
        .map(|r| r["algorithm"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["ps", "astar", "anyangle"]);
    let keys = |r: &serde_json::Value| -> Vec<String> {
        let mut k: Vec<String> = r.as_object().unwrap().keys().cloned().collect();
        k.retain(|k| k != "expanded");
        k.sort();
        k
    };
    for r in &results[1..] {
        assert_eq!(
            keys(r),
            keys(&results[0]),
            "a reference has a solver's fields"
        );
        assert_eq!(r["stop"], "found");
        assert_eq!(
            (r["iterations"].as_u64(), r["evaluations"].as_u64()),
            (Some(0), Some(0))
        );
        assert!(r["expanded"].as_u64().unwrap() > 0);
        assert_eq!(r["feasible"], true);
        assert_eq!(r["safety"], 0.0);
    }
    // A*'s length is the scenario's optimal length (printed to six digits).
    let astar = results[1]["length"].as_f64().unwrap();
    assert!(
        (astar - optimal).abs() / optimal < 1e-5,
        "{astar} vs {optimal}"
    );
    let (fa, fb) = (
        results[1]["objective"].as_f64().unwrap(),
        results[2]["objective"].as_f64().unwrap(),
    );
    assert!(fb <= fa, "any-angle {fb} above A* {fa}");
    // Deterministic whatever the seed.
    let other = json(&evopath(&[
        "run", "--map", &map, "--algo", "anyangle", "--seed", "9", "--json",
    ]));
    assert_eq!(other["results"][0]["points"], results[2]["points"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn compare_measures_against_the_better_reference_where_the_exact_search_cannot_run() {
    let dir = common::scratch("compare-refs");
    let (map, _) = imported(&dir, "arena", 60);
    let v = json(&evopath(&[
        "compare",
        "--map",
        &map,
        "--seeds",
        "2",
        "--algo",
        "pso,astar,anyangle",
        "--json",
    ]));
    assert_eq!(
        v["optimum"],
        serde_json::Value::Null,
        "49 x 49 is out of reach"
    );
    let s = v["summaries"].as_array().unwrap();
    let names: Vec<&str> = s.iter().map(|e| e["algorithm"].as_str().unwrap()).collect();
    assert_eq!(names, ["pso", "astar", "anyangle"]);
    let median = |e: &serde_json::Value| e["objective"]["median"].as_f64().unwrap();
    let best = median(&s[1]).min(median(&s[2]));
    assert_eq!(v["reference_objective"].as_f64(), Some(best));
    assert_eq!(v["reference_method"], "anyangle");
    assert_eq!(
        (s[0]["runs"].as_u64(), s[1]["runs"].as_u64()),
        (Some(2), Some(1))
    );
    for e in s {
        for key in [
            "gap_to_reference_median",
            "gap_to_reference_worst",
            "success_rate",
        ] {
            assert!(e.get(key).is_some(), "{key} missing: {e}");
        }
        let gap = e["gap_to_reference_median"].as_f64().unwrap();
        // The median of the gaps is the gap of the median (two runs: the
        // mean of both either way).
        assert!((gap - (median(e) - best) / best).abs() < 1e-9, "{e}");
    }
    assert_eq!(s[2]["gap_to_reference_median"].as_f64(), Some(0.0));
    // Where the exact optimum runs, no reference stands in for it.
    let v = json(&evopath(&[
        "compare", "--map", "initial", "--seeds", "1", "--algo", "astar", "--json",
    ]));
    assert_eq!(v["reference_objective"], serde_json::Value::Null);
    assert_eq!(
        v["summaries"][0]["successes"], 0,
        "A* is not the paper's optimum"
    );
    let md = stdout(&evopath(&[
        "compare",
        "--map",
        &map,
        "--seeds",
        "1",
        "--algo",
        "ps,anyangle",
        "--markdown",
    ]));
    assert!(md.contains("| Any-angle (reference) |"), "{md}");
    assert!(md.contains("gaps are against it"), "{md}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn drive_json_has_the_references_replanning_from_the_robot_s_cell() {
    let v = json(&evopath(&[
        "drive",
        "--map",
        "initial",
        "--algo",
        "astar,anyangle",
        "--json",
    ]));
    let reports = v["reports"].as_array().unwrap();
    let methods: Vec<&str> = reports
        .iter()
        .map(|r| r["method"].as_str().unwrap())
        .collect();
    assert_eq!(methods, ["astar", "anyangle"]);
    let run = json(&evopath(&[
        "run",
        "--map",
        "initial",
        "--algo",
        "astar,anyangle",
        "--json",
    ]));
    for (r, planned) in reports.iter().zip(run["results"].as_array().unwrap()) {
        assert_eq!(r["end"], "arrived", "{r}");
        // The first plan is the reference's path from the start.
        assert_eq!(r["first_objective"], planned["objective"]);
        let path = r["travelled"].as_array().unwrap();
        assert_eq!(*path.last().unwrap(), serde_json::json!([9.5, 9.5]));
    }
    // The event at tick 10 blocks the any-angle path; A*'s runs clear of it.
    assert_eq!(reports[1]["first_blocked"], 10);
    assert_eq!(reports[1]["adopted"], 1);
    let md = stdout(&evopath(&["drive", "--algo", "astar", "--markdown"]));
    assert!(md.contains("| A* (reference) |"), "{md}");
}
