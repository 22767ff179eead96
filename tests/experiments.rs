//! Experiments, scenarios and the `run`, `compare` and `scenario` commands.

use std::process::Command;

use evopath_engine::experiment::{self, Stats};
use evopath_engine::map::Map;
use evopath_engine::scenario;
use evopath_engine::solver::Algorithm;

fn map(name: &str) -> Map {
    Map::builtin(name).expect("built-in map")
}

#[test]
fn compare_summarizes_every_solver_against_the_optimum() {
    let e = experiment::compare(&map("initial"), &Algorithm::ALL, 4);
    let opt = e.optimum.expect("cell mode has an optimum");
    assert!((opt - 15.751136).abs() < 1e-6);
    assert_eq!(e.summaries.len(), 3);
    for s in &e.summaries {
        assert_eq!(s.runs, 4);
        let o: Stats = s.objective;
        assert!(o.best <= o.median && o.median <= o.worst);
        assert!(
            o.best >= opt - 1e-9,
            "{}: below the exact optimum",
            s.algorithm
        );
        let k = s.successes.expect("cell mode");
        assert!(k <= 4 && s.success_rate == Some(k as f64 / 4.0));
        assert!(s.time_p10_ms <= s.time_median_ms && s.time_median_ms <= s.time_p90_ms);
        assert!(s.evaluations_median >= 1.0);
    }
    let md = e.markdown();
    let header = md.lines().next().unwrap_or_default();
    assert!(
        header.starts_with("| Algorithms | Objective function | Time (sec) |"),
        "{header}"
    );
    assert!(md.contains("| Pattern Search |") && md.contains("| Particle Swarm Optimization |"));
}

#[test]
fn continuous_mode_has_no_success_rate_but_a_reference() {
    let mut m = map("initial");
    m.planner.mode = evopath_engine::map::Mode::Continuous;
    let e = experiment::compare(&m, &[Algorithm::Pso], 2);
    assert_eq!(e.optimum, None);
    assert_eq!(e.summaries[0].successes, None);
    assert!(e.reference.is_some());
    assert!(
        e.markdown()
            .contains("not defined (continuous mode); cell-mode optimum")
    );
}

#[test]
fn scenario_on_the_initial_map_ends_on_the_modified_obstacles() {
    let sc = scenario::run(&map("initial"), &Algorithm::ALL, 1, false).expect("events apply");
    assert_eq!(sc.steps, vec![0, 1]);
    assert_eq!(sc.obstacles.len(), 2);
    assert_eq!(sc.obstacles[0], map("initial").obstacle_numbers());
    assert_eq!(sc.obstacles[1], map("modified").obstacle_numbers());
    assert_ne!(sc.obstacles[0], sc.obstacles[1]);
    assert_eq!(sc.results.len(), 6);
    for a in Algorithm::ALL {
        let first = sc.result(a, 0).expect("step 0");
        let second = sc.result(a, 1).expect("step 1");
        assert!(!first.warm && second.warm, "{a}");
        assert!(second.breakdown.feasible, "{a}");
        // The replanned path is judged on the modified map.
        let again = evopath_engine::objective::Evaluator::new(&map("modified"))
            .breakdown_of_points(second.breakdown.points.clone());
        assert_eq!(again.objective, second.objective, "{a}");
    }
    let md = sc.markdown();
    assert!(md.contains("Objective function at initial environment"));
    assert!(md.contains("Time for modified environment (sec)"));
}

#[test]
fn cold_scenario_does_not_warm_start() {
    let sc = scenario::run(&map("initial"), &[Algorithm::Ps], 2, true).expect("events apply");
    assert!(sc.results.iter().all(|r| !r.warm));
    // Cold replanning at step 1 is the same as planning on the modified map.
    let direct = evopath_engine::planning::plan(
        &map("modified"),
        Algorithm::Ps,
        &evopath_engine::solver::RunConfig {
            seed: 2,
            ..Default::default()
        },
        &mut evopath_engine::solver::NoObserver,
    );
    assert_eq!(
        sc.result(Algorithm::Ps, 1).map(|r| r.objective),
        Some(direct.breakdown.objective)
    );
}

fn evopath(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_evopath"))
        .args(args)
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text.trim()).unwrap_or_else(|e| panic!("not JSON ({e}): {text}"))
}

#[test]
fn run_json_has_the_eval_keys_and_run_facts() {
    let (code, out, err) = evopath(&["run", "--map", "ztype", "--seed", "3", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert_eq!(v["map"], "ztype");
    assert_eq!(v["seed"], 3);
    let results = v["results"].as_array().expect("results");
    let names: Vec<&str> = results
        .iter()
        .filter_map(|r| r["algorithm"].as_str())
        .collect();
    assert_eq!(names, ["ps", "ga", "pso"]);
    for r in results {
        for key in [
            "objective",
            "length",
            "smoothness",
            "safety",
            "clearance",
            "feasible",
            "points",
            "cells",
            "iterations",
            "evaluations",
            "time_ms",
            "stop",
        ] {
            assert!(r.get(key).is_some(), "missing {key} in {r}");
        }
        assert_eq!(r["points"].as_array().map(Vec::len), Some(6));
        assert!(
            r["stop"]
                .as_str()
                .is_some_and(|s| s.contains('-') || s == "stall")
        );
    }
}

#[test]
fn run_with_one_algorithm_and_overrides() {
    let (code, out, err) = evopath(&[
        "run",
        "--algo",
        "ga",
        "--waypoints",
        "2",
        "--set",
        "ga.population=12",
        "--set",
        "ga.local_search=2",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let r = &v["results"][0];
    assert_eq!(r["algorithm"], "ga");
    assert_eq!(r["points"].as_array().map(Vec::len), Some(4));
    let (code, out, _) = evopath(&["run", "--algo", "pso", "--mode", "continuous", "--json"]);
    assert_eq!(code, 0);
    assert!(json(&out)["results"][0].get("cells").is_none());
}

#[test]
fn compare_json_and_markdown() {
    let (code, out, err) = evopath(&["compare", "--map", "modified", "--seeds", "2", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert_eq!(v["seeds"], 2);
    let s = v["summaries"].as_array().expect("summaries");
    assert_eq!(s.len(), 3);
    for key in [
        "objective",
        "successes",
        "success_rate",
        "time_median_ms",
        "time_p10_ms",
        "time_p90_ms",
        "evaluations_median",
    ] {
        assert!(s[0].get(key).is_some(), "missing {key}");
    }
    for key in ["best", "median", "mean", "std", "worst"] {
        assert!(
            s[0]["objective"].get(key).is_some(),
            "missing objective.{key}"
        );
    }
    let (code, out, _) = evopath(&["compare", "--seeds", "1", "--algo", "ps", "--markdown"]);
    assert_eq!(code, 0);
    assert!(
        out.starts_with("| Algorithms | Objective function | Time (sec) |"),
        "{out}"
    );
}

#[test]
fn scenario_json_and_markdown() {
    let (code, out, err) = evopath(&["scenario", "--map", "initial", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert_eq!(v["steps"], serde_json::json!([0, 1]));
    assert_eq!(v["results"].as_array().map(Vec::len), Some(6));
    let (code, out, _) = evopath(&["scenario", "--cold", "--markdown"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("Objective function at modified environment"),
        "{out}"
    );
}

#[test]
fn bad_parameters_exit_2_with_one_line() {
    for (args, needle) in [
        (vec!["run", "--set", "ga.population=0"], "population"),
        (vec!["run", "--set", "ga.bits=0"], "bits"),
        (vec!["run", "--set", "ga.bits=53"], "bits"),
        (vec!["run", "--set", "pso.inertia=nan"], "inertia"),
        (vec!["run", "--set", "pso.swarm=0"], "swarm"),
        (vec!["compare", "--seeds", "0"], "seeds"),
        (vec!["run", "--waypoints", "0"], "waypoints"),
        (vec!["scenario", "--map", "no-such-map"], "no-such-map"),
    ] {
        let (code, out, err) = evopath(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?} printed {out}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(needle),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn unknown_or_bad_solver_keys_in_a_map_are_refused() {
    let dir = std::env::temp_dir().join(format!("evopath-exp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let base = "name = \"t\"\nwidth = 4\nheight = 4\nobstacles = [6]\nstart = 1\ntarget = 16\n";
    let good = dir.join("good.toml");
    std::fs::write(
        &good,
        format!("{base}[planner.pso]\nswarm = 12\nc1 = 2\n[planner.ga]\nencoding = \"gray\"\n"),
    )
    .expect("write");
    let (code, out, err) = evopath(&["run", "--map", good.to_str().unwrap_or_default(), "--json"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(json(&out)["results"].as_array().map(Vec::len), Some(3));
    for (name, table) in [
        ("unknown.toml", "[planner.pso]\nswarms = 12\n"),
        ("zero.toml", "[planner.ga]\npopulation = 0\n"),
        ("bits.toml", "[planner.ga]\nbits = 60\n"),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, format!("{base}{table}")).expect("write");
        let (code, _, err) = evopath(&["run", "--map", path.to_str().unwrap_or_default()]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(
            err.contains(name) && err.trim().lines().count() == 1,
            "{name}: {err}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
