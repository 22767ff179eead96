//! The command line as a script sees it: JSON shapes, exit codes, messages.

mod common;

use common::{assert_refused, evopath, stderr, stdout};

use std::process::Output;

use evopath_engine::map::Map;

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "failed: {}", stderr(o));
    serde_json::from_str(&stdout(o)).expect("valid JSON")
}

#[test]
fn eval_prints_the_path_keys() {
    let v = json(&evopath(&[
        "eval",
        "--map",
        "ztype",
        "--points",
        "3.5,0.5 7.5,3.5 3.5,6.5 7.5,9.5",
        "--json",
    ]));
    for key in [
        "objective",
        "length",
        "smoothness",
        "safety",
        "clearance",
        "feasible",
        "points",
        "cells",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    assert_eq!(v["feasible"], true);
    assert_eq!(v["points"].as_array().unwrap().len(), 6);
    assert_eq!(v["points"][0], serde_json::json!([0.5, 0.5]));
    assert_eq!(v["cells"], serde_json::json!([1, 4, 38, 64, 98, 100]));
    assert!((v["length"].as_f64().unwrap() - 20.0).abs() < 1e-12);
}

#[test]
fn eval_in_continuous_mode_has_no_cells_and_keeps_points() {
    let v = json(&evopath(&[
        "eval",
        "--map",
        "initial",
        "--points",
        "2.25,0.75",
        "--mode",
        "continuous",
        "--json",
    ]));
    assert!(v.get("cells").is_none());
    assert_eq!(v["points"][1], serde_json::json!([2.25, 0.75]));
}

#[test]
fn optimum_matches_the_engine() {
    for name in ["initial", "modified", "ztype"] {
        let v = json(&evopath(&["optimum", "--map", name, "--json"]));
        let map = Map::builtin(name).unwrap();
        let opt = evopath_engine::optimum::exact(&map).unwrap().unwrap();
        assert_eq!(v["objective"].as_f64().unwrap(), opt.breakdown.objective);
        assert_eq!(v["feasible"], true);
        assert_eq!(
            v["cells"].as_array().unwrap().len(),
            map.planner.waypoints + 2
        );
    }
    let v = json(&evopath(&[
        "optimum",
        "--map",
        "initial",
        "--waypoints",
        "1",
        "--json",
    ]));
    assert_eq!(v["cells"].as_array().unwrap().len(), 3);
}

#[test]
fn optimum_says_when_no_feasible_path_exists() {
    let dir = std::env::temp_dir().join(format!("evopath-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("walled.toml");
    std::fs::write(
        &path,
        "name = \"walled\"\nwidth = 3\nheight = 3\ngrid = \"\"\"\n. . T\n# # #\nS . .\n\"\"\"\n",
    )
    .unwrap();
    let v = json(&evopath(&[
        "optimum",
        "--map",
        path.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(v["feasible"], false);
    assert!(v["message"].as_str().unwrap().contains("no feasible path"));
    let o = evopath(&["optimum", "--map", path.to_str().unwrap()]);
    assert!(stdout(&o).contains("no feasible path"));
}

#[test]
fn show_prints_the_picture_and_numbers() {
    let o = evopath(&["show", "--map", "initial"]);
    assert!(o.status.success());
    let text = stdout(&o);
    assert!(text.contains(&Map::initial().picture()));
    let o = evopath(&["show", "--map", "initial", "--numbers"]);
    let text = stdout(&o);
    assert!(text.lines().nth(1).unwrap().trim_start().starts_with("91"));
    assert!(text.contains("###"));
}

#[test]
fn bad_input_is_refused_with_one_line_and_exit_2() {
    let dir = std::env::temp_dir().join(format!("evopath-cli-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let broken = dir.join("broken.toml");
    std::fs::write(
        &broken,
        "name = \"b\"\nwidth = 3\nheight = 3\nobstacles = [5]\nstart = 5\ntarget = 9\n",
    )
    .unwrap();
    let b = broken.to_str().unwrap();
    assert_refused(
        &evopath(&["show", "--map", b]),
        "broken.toml:5:9: start cell 5 is an obstacle",
    );
    assert_refused(
        &evopath(&["optimum", "--map", b]),
        "start cell 5 is an obstacle",
    );
    assert_refused(
        &evopath(&["show", "--map", "nosuch"]),
        "built-in maps: initial, modified, ztype",
    );
    assert_refused(
        &evopath(&["eval", "--points", "1,nan"]),
        "not a finite point",
    );
    assert_refused(&evopath(&["eval", "--points", "1;2"]), "item 1");
    assert_refused(&evopath(&["eval", "--points", "11,2"]), "off the map");
    assert_refused(&evopath(&["eval", "--points", ""]), "give 1..=16 waypoints");
    assert_refused(
        &evopath(&["optimum", "--waypoints", "0"]),
        "--waypoints must be 1..=16",
    );
    assert_refused(
        &evopath(&["optimum", "--map", "initial", "--waypoints", "17"]),
        "--waypoints",
    );
    let cont = dir.join("cont.toml");
    std::fs::write(
        &cont,
        "name = \"c\"\nwidth = 3\nheight = 3\nobstacles = []\nstart = 1\ntarget = 9\n[planner]\nmode = \"continuous\"\n",
    )
    .unwrap();
    assert_refused(
        &evopath(&["optimum", "--map", cont.to_str().unwrap()]),
        "cell mode only",
    );
}

#[test]
fn import_writes_a_map_that_loads() {
    let dir = std::env::temp_dir().join(format!("evopath-cli-import-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let src = dir.join("tiny.map");
    std::fs::write(
        &src,
        "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n",
    )
    .unwrap();
    let scen = dir.join("tiny.map.scen");
    std::fs::write(&scen, "version 1\n0\ttiny.map\t4\t3\t0\t2\t3\t0\t3.8\n").unwrap();
    let out = dir.join("tiny.toml");
    let o = evopath(&[
        "import",
        src.to_str().unwrap(),
        "--scen",
        scen.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let map = Map::load(&out).unwrap();
    assert_eq!(map.obstacle_numbers(), vec![6, 7]);
    assert_eq!(map.number(map.start), 1);
    assert_eq!(map.number(map.target), 12);
    // A broken file names the line; nothing is written.
    std::fs::write(
        &src,
        "type octile\nheight 3\nwidth 4\nmap\n....\n.@@\n....\n",
    )
    .unwrap();
    let out2 = dir.join("never.toml");
    assert_refused(
        &evopath(&[
            "import",
            src.to_str().unwrap(),
            "--out",
            out2.to_str().unwrap(),
        ]),
        "tiny.map:6: row has 3 cells",
    );
    assert!(!out2.exists());
    assert_refused(
        &evopath(&[
            "import",
            src.to_str().unwrap(),
            "--scen",
            scen.to_str().unwrap(),
            "--problem",
            "0",
        ]),
        "tiny.map:6",
    );
}

#[test]
fn without_a_terminal_the_default_view_prints_the_map_and_its_optimum() {
    let o = evopath(&["--map", "ztype"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.starts_with(&Map::builtin("ztype").unwrap().picture()));
    assert!(text.contains("exact optimum with m = 4"));
    assert_refused(&evopath(&["--map", "nosuch.toml"]), "nosuch.toml");
}

/// Every `cargo run --release -- ...` command in the README runs and exits 0
/// (the README must stay true). `\` continuations are joined; "..." quotes
/// group words.
#[test]
fn readme_commands_work_as_shown() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let mut joined = Vec::new();
    let mut pending = String::new();
    for line in readme.lines() {
        let line = line.trim();
        if let Some(head) = line.strip_suffix('\\') {
            pending.push_str(head);
            pending.push(' ');
            continue;
        }
        pending.push_str(line);
        joined.push(std::mem::take(&mut pending));
    }
    let mut ran = 0;
    for line in joined {
        let Some(rest) = line.strip_prefix("cargo run --release -- ") else {
            continue;
        };
        let rest = rest.split(" #").next().unwrap_or(rest);
        let mut args = Vec::new();
        let mut quoted = false;
        let mut word = String::new();
        for ch in rest.chars() {
            match ch {
                '"' => quoted = !quoted,
                c if c.is_whitespace() && !quoted => {
                    if !word.is_empty() {
                        args.push(std::mem::take(&mut word));
                    }
                }
                c => word.push(c),
            }
        }
        if !word.is_empty() {
            args.push(word);
        }
        assert!(
            !args.iter().any(|a| a.starts_with("..")),
            "a README command reaches outside the repository: {line}"
        );
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = evopath(&refs);
        assert!(
            o.status.success(),
            "README command failed: {line}\n{}",
            stderr(&o)
        );
        ran += 1;
    }
    assert!(ran >= 12, "only {ran} README commands found");
}

#[test]
fn drive_json_has_every_figure_and_the_path_travelled() {
    let v = json(&evopath(&[
        "drive", "--map", "initial", "--algo", "all", "--json",
    ]));
    assert_eq!(v["map"], "Initial environment");
    assert_eq!(v["replan"], "blocked");
    let reports = v["reports"].as_array().unwrap();
    let methods: Vec<&str> = reports
        .iter()
        .map(|r| r["method"].as_str().unwrap())
        .collect();
    assert_eq!(methods, ["ps", "ga", "pso", "exact"]);
    for r in reports {
        for key in [
            "end",
            "arrived",
            "ticks",
            "length",
            "replans",
            "adopted",
            "plan_time_median_us",
            "plan_time_worst_us",
            "blocked_ticks",
            "first_blocked",
            "clearance",
            "travelled",
            "replannings",
        ] {
            assert!(r.get(key).is_some(), "missing {key}: {r}");
        }
        assert_eq!(r["end"], "arrived");
        assert_eq!(r["first_blocked"], 10);
        let path = r["travelled"].as_array().unwrap();
        assert_eq!(path[0], serde_json::json!([0.5, 0.5]));
        assert_eq!(*path.last().unwrap(), serde_json::json!([9.5, 9.5]));
        // The length travelled is the length of the points given.
        let pts: Vec<(f64, f64)> = path
            .iter()
            .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
            .collect();
        let sum: f64 = pts
            .windows(2)
            .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
            .sum();
        assert!((sum - r["length"].as_f64().unwrap()).abs() < 1e-9);
    }
    // The same seed gives the same drive.
    let again = json(&evopath(&[
        "drive", "--map", "initial", "--algo", "pso", "--json",
    ]));
    assert_eq!(again["reports"][0]["travelled"], reports[2]["travelled"]);
}

#[test]
fn drive_markdown_is_table_1_extended_with_the_drive_figures() {
    let o = evopath(&["drive", "--map", "gates", "--algo", "exact", "--markdown"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    for col in [
        "| Algorithms |",
        "Objective function of the first plan",
        "Arrived (tick)",
        "Length travelled",
        "Replans (taken)",
        "Plan time median (sec)",
        "Plan time worst (sec)",
        "Blocked ticks",
        "Least clearance",
    ] {
        assert!(header.contains(col), "{col} missing: {header}");
    }
    assert!(lines.next().unwrap().starts_with("|---|"));
    let row = lines.next().unwrap();
    assert!(row.starts_with("| Exact optimum (reference) |"), "{row}");
    // The gate is shut for ticks 0..=5.
    assert_eq!(row.split('|').nth(11).unwrap().trim(), "6", "{row}");
    assert!(text.contains("Map: Gates; seed 1;"));
}

#[test]
fn drive_refuses_bad_tables_and_options_with_one_line() {
    let dir = std::env::temp_dir().join(format!("evopath-cli-drive-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = "name = \"d\"\nwidth = 4\nheight = 4\nobstacles = [6]\nstart = 1\ntarget = 16\n";
    let cases = [
        (
            "speed.toml",
            "[drive]\nspeed = -1\n",
            "speed.toml:8:9: [drive]: speed",
        ),
        (
            "replan.toml",
            "[drive]\nreplan = \"never\"\n",
            "replan.toml:8:10: [drive]: replan",
        ),
        (
            "mover.toml",
            "[[movers]]\ncells = [6, 9]\nsteps = [[1, 0]]\n",
            "mover.toml:8:13: [[movers]]: cell 9 is not an obstacle",
        ),
        (
            "repeat.toml",
            "[[movers]]\ncells = [6]\nsteps = [[1, 0]]\nrepeat = \"sometimes\"\n",
            "repeat.toml:10:10: [[movers]]: repeat",
        ),
        (
            "unknown.toml",
            "[[movers]]\ncells = [6]\nsteps = [[1, 0]]\nspeed = 2\n",
            "unknown.toml:10:1:",
        ),
    ];
    for (name, table, needle) in cases {
        let path = dir.join(name);
        std::fs::write(&path, format!("{base}{table}")).unwrap();
        assert_refused(
            &evopath(&["drive", "--map", path.to_str().unwrap()]),
            needle,
        );
    }
    assert_refused(
        &evopath(&["drive", "--replan", "0"]),
        "--replan: replan must be",
    );
    assert_refused(
        &evopath(&["drive", "--algo", "exact", "--mode", "continuous"]),
        "cell mode",
    );
    assert_refused(
        &evopath(&["drive", "--set", "drive.margin=-1"]),
        "margin must be a fraction",
    );
}

#[test]
fn scenario_and_show_speak_of_drives() {
    let o = evopath(&["scenario", "--map", "initial", "--algo", "ps"]);
    assert!(stdout(&o).contains("`evopath drive` moves it along its plan"));
    let o = evopath(&["show", "--map", "patrol"]);
    let text = stdout(&o);
    assert!(text.contains("mover 1: cells 41, 42, 51, 52"), "{text}");
    assert!(text.contains("drive: 0.5 cells per tick"), "{text}");
    let o = evopath(&["show", "--map", "initial"]);
    assert!(stdout(&o).contains("event at tick 10 (scenario step 1): 62, 72 move to 58, 68"));
}
