//! Input that is too large or too strange, and output that cannot be
//! forged (issue 22), through the real binary: the size cap on map files,
//! `--replan` in one range, names with newlines and bidi controls in every
//! command's output, SVG that parses whatever the name, help into a full
//! disk, drives cut by the time limit, the exact reference where it is not
//! defined, and messages in the user's words.

mod common;

use std::time::{Duration, Instant};

use common::{assert_one_line, assert_refused, bin, evopath, scratch, stderr, stdout, write};
use evopath_engine::text::is_unprintable;

/// A map file whose name (and description) is `name`, written with TOML
/// escapes.
fn named_map(dir: &std::path::Path, file: &str, name: &str, extra: &str) -> String {
    let esc = |s: &str| -> String { s.chars().map(|c| format!("\\U{:08X}", c as u32)).collect() };
    write(
        dir,
        file,
        &format!(
            "name = \"{}\"\ndescription = \"{}\"\nwidth = 6\nheight = 6\nobstacles = [15, 16]\nstart = 1\ntarget = 36\n{extra}",
            esc(name),
            esc(name)
        ),
    )
}

/// Nothing on stdout or stderr a terminal would act on, and no line that
/// the name started.
fn assert_unforged(what: &str, o: &std::process::Output) {
    for (stream, text) in [("stdout", stdout(o)), ("stderr", stderr(o))] {
        let raw: Vec<char> = text
            .chars()
            .filter(|&c| c != '\n' && is_unprintable(c))
            .collect();
        assert!(raw.is_empty(), "{what}: {stream} has {raw:?} raw: {text:?}");
        assert!(
            !text.lines().any(|l| l.starts_with("error: planted")),
            "{what}: {stream} has a forged line: {text}"
        );
    }
}

#[test]
fn map_files_over_the_size_cap_are_refused_quickly() {
    let dir = scratch("cap");
    // A sparse file one byte over the cap: refused by its size, unread.
    let big = dir.join("big.toml");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(evopath_engine::map::MAX_MAP_FILE_BYTES + 1)
        .unwrap();
    for (path, why) in [
        (big.to_str().unwrap(), "larger than 64 MB"),
        ("/dev/zero", "a character device, not a regular file"),
    ] {
        let clock = Instant::now();
        let o = evopath(&["show", "--map", path]);
        assert_refused(&o, why);
        assert!(
            clock.elapsed() < Duration::from_secs(10),
            "{path}: {:?}",
            clock.elapsed()
        );
    }
}

#[test]
fn replan_has_one_range_on_the_command_line_in_files_and_in_set() {
    let dir = scratch("replan");
    for n in ["0", "1000001", "4294967295", "99999999999999999999"] {
        let cli = evopath(&["drive", "--map", "patrol", "--replan", n]);
        let set = evopath(&["drive", "--map", "patrol", "--set", &format!("replan={n}")]);
        let file = named_map(&dir, "r.toml", "r", &format!("[drive]\nreplan = {n}\n"));
        let file = evopath(&["drive", "--map", &file]);
        for o in [&cli, &set, &file] {
            assert_refused(
                o,
                "replan must be \"blocked\", \"every\" or a number of ticks 1..=1000000",
            );
        }
    }
    // The top of the range drives everywhere.
    let o = evopath(&[
        "drive", "--map", "patrol", "--algo", "astar", "--replan", "1000000",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for bad in ["1.5", "{ a = 1 }", "[1]"] {
        let file = named_map(&dir, "r.toml", "r", &format!("[drive]\nreplan = {bad}\n"));
        let o = evopath(&["drive", "--map", &file]);
        assert_refused(&o, "replan must be");
        assert!(!stderr(&o).contains("untagged"), "{}", stderr(&o));
    }
}

#[test]
fn names_with_newlines_and_bidi_controls_are_escaped_in_every_output() {
    let dir = scratch("names");
    let name = "x\nerror: planted\r\u{202e}gnp.exe\u{2066}\u{2028}\u{2029}\u{1b}[2J\u{85}";
    let map = named_map(&dir, "n.toml", name, "");
    let commands: Vec<Vec<&str>> = vec![
        vec!["show"],
        vec!["run"],
        vec!["run", "--json"],
        vec!["compare", "--seeds", "1"],
        vec!["compare", "--seeds", "1", "--markdown"],
        vec!["compare", "--seeds", "1", "--json"],
        vec!["scenario"],
        vec!["scenario", "--markdown"],
        vec!["drive", "--algo", "astar"],
        vec!["drive", "--algo", "astar", "--markdown"],
        vec!["drive", "--algo", "astar", "--json"],
        vec!["optimum"],
        vec![],
    ];
    for args in commands {
        let mut full = args.clone();
        full.extend(["--map", map.as_str()]);
        let o = evopath(&full);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
        assert_unforged(&format!("{args:?}"), &o);
        if args.contains(&"--json") {
            let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
            let shown = v["map"].as_str().unwrap_or_default();
            assert!(
                shown == name || shown.ends_with("n.toml"),
                "{args:?}: {shown:?}"
            );
        }
    }
    // A file name quoted in an error.
    let o = evopath(&["show", "--map", "no\nerror: planted\u{202e}.toml"]);
    assert_one_line(&o, 2, &["cannot read"]);
    assert_unforged("a missing file", &o);
}

#[test]
fn svg_figures_are_well_formed_whatever_the_name() {
    let dir = scratch("svg");
    let name = "a\u{0}b\u{1}c\u{1b}d\u{7f}<&>\"'\u{fffe}\u{ffff}\u{202e}\n";
    let map = named_map(&dir, "s.toml", name, "");
    let out = dir.join("s.svg");
    let o = evopath(&[
        "plot",
        "--map",
        &map,
        "--algo",
        "ps",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&out).unwrap();
    if let Err(e) = roxmltree::Document::parse(&svg) {
        panic!("not XML: {e}");
    }
    assert!(svg.contains("&lt;&amp;&gt;"), "{svg}");
}

#[test]
fn help_and_version_into_a_full_disk_fail_with_one_line() {
    for args in [
        vec!["--help"],
        vec!["--version"],
        vec!["help"],
        vec!["run", "--help"],
    ] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = bin().args(&args).stdout(full).output().unwrap();
        assert_one_line(&o, 1, &["cannot write the output"]);
    }
    let o = evopath(&["--version"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stdout(&o).starts_with("evopath "));
}

#[test]
fn a_drive_cut_by_the_time_limit_keeps_its_ticks() {
    // Replanning every tick for a million ticks with the target walled
    // off: only the time limit ends it.
    let dir = scratch("drive-limit");
    let map = write(
        &dir,
        "walled.toml",
        "name = \"walled\"\nwidth = 6\nheight = 6\nobstacles = [29, 30, 35]\nstart = 1\ntarget = 36\n[drive]\nreplan = \"every\"\nmax_ticks = 1000000\n",
    );
    let o = evopath(&[
        "drive",
        "--map",
        &map,
        "--algo",
        "ps,ga",
        "--time-limit",
        "1",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_one_line(
        &o,
        0,
        &["time limit of 1 s", "ps drive after", "not driven: ga"],
    );
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let report = &v["reports"][0];
    assert_eq!(report["end"], "time-limit", "{v}");
    assert!(report["ticks"].as_u64().unwrap() > 0, "{v}");
}

#[test]
fn drive_all_where_the_exact_reference_is_not_defined_drives_the_solvers() {
    let dir = scratch("drive-all");
    let mut big = String::from(
        "name = \"big\"\nwidth = 40\nheight = 30\nobstacles = []\nstart = 1\ntarget = 1200\n[planner]\nwaypoints = 2\n[drive]\nmax_ticks = 3\n",
    );
    big.push_str("[planner.ga]\npopulation = 10\ngenerations = 5\n[planner.pso]\nswarm = 10\niterations = 5\n[planner.ps]\nrestarts = 1\n");
    let big = write(&dir, "big.toml", &big);
    for (args, why) in [
        (
            vec![
                "drive",
                "--map",
                "initial",
                "--mode",
                "continuous",
                "--set",
                "max_ticks=3",
            ],
            "cell mode only",
        ),
        (
            vec!["drive", "--map", big.as_str()],
            "at most 1024 cells; this one has 1200",
        ),
    ] {
        let o = evopath(&args);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
        let out = stdout(&o);
        assert!(out.contains("exact reference not driven"), "{out}");
        assert!(out.contains(why), "{out}");
        for planner in ["ps ", "ga ", "pso "] {
            assert!(out.lines().any(|l| l.starts_with(planner)), "{out}");
        }
        let mut json = args.clone();
        json.push("--json");
        let v: serde_json::Value = serde_json::from_str(&stdout(&evopath(&json))).unwrap();
        assert_eq!(v["reports"].as_array().unwrap().len(), 3, "{v}");
        assert!(v["exact_absent"].as_str().unwrap().contains(why), "{v}");
    }
    // Asked for by name, it is still refused with the reason.
    let o = evopath(&["drive", "--map", &big, "--algo", "exact"]);
    assert_refused(&o, "1024 cells");
}

#[test]
fn compare_on_a_large_cell_map_names_its_size() {
    let dir = scratch("compare-big");
    // Walled off: no reference finds a path, so no gap is measured either.
    let mut text = String::from(
        "name = \"big\"\nwidth = 40\nheight = 30\nstart = 1\ntarget = 1200\n[planner]\nwaypoints = 2\n[planner.ga]\npopulation = 10\ngenerations = 5\n[planner.pso]\nswarm = 10\niterations = 5\n",
    );
    let wall: Vec<String> = (1..=30)
        .map(|row| ((row - 1) * 40 + 20).to_string())
        .collect();
    text.insert_str(0, &format!("obstacles = [{}]\n", wall.join(", ")));
    let map = write(&dir, "big.toml", &text);
    for extra in [vec![], vec!["--markdown"]] {
        let mut args = vec!["compare", "--map", &map, "--seeds", "1", "--algo", "ps"];
        args.extend(extra);
        let o = evopath(&args);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let out = stdout(&o);
        assert!(
            out.contains("at most 1024 cells; this one has 1200"),
            "{out}"
        );
        assert!(!out.contains("continuous mode"), "{out}");
    }
}

#[test]
fn messages_use_the_users_words_short_numbers_and_bounded_length() {
    let dir = scratch("words");
    let cases = [
        (
            "[objective]\nalpha = { a = 1 }\n",
            "alpha must be a number, got a table",
        ),
        (
            "[objective.alpha]\na = 1\n",
            "alpha must be a number, got a table",
        ),
        ("[objective]\nalpha = 1979-05-27T07:32:00Z\n", "date-time"),
        (
            "[drive]\nspeed = [1]\n",
            "drive.speed must be a number, got a list",
        ),
        ("[drive]\nspeed = 1e300\n", "got 1e300"),
        ("[drive]\nmargin = -5e-324\n", "got -5e-324"),
        (
            "[drive]\nreplan = 99999999999999999999\n",
            "number of ticks 1..=1000000, got 99999999999999999999",
        ),
        (
            "[planner]\nwaypoints = 99999999999999999999\n",
            "waypoints must be a whole number in 1..=2048",
        ),
    ];
    for (extra, needle) in cases {
        let map = named_map(&dir, "w.toml", "w", extra);
        let o = evopath(&["show", "--map", &map]);
        assert_refused(&o, needle);
        let err = stderr(&o);
        for internal in [
            "invalid type",
            "expected f64",
            "untagged",
            "RawReplan",
            "$__toml",
        ] {
            assert!(!err.contains(internal), "{extra:?}: {err}");
        }
    }
    let long = "x".repeat(5000);
    for args in [
        vec![
            "run".to_string(),
            "--set".into(),
            format!("ga.encoding={long}"),
        ],
        vec!["drive".to_string(), "--replan".into(), long.clone()],
        vec![
            "run".to_string(),
            "--set".into(),
            format!("alpha=\"{long}\""),
        ],
        vec!["run".to_string(), "--set".into(), format!("{long}=1")],
        vec!["run".to_string(), "--waypoints".into(), long.clone()],
        vec![
            "run".to_string(),
            "--time-limit".into(),
            format!("1{}", "0".repeat(400)),
        ],
        vec![
            "run".to_string(),
            "--set".into(),
            "ga.mutation_rate=-1e-320".into(),
        ],
    ] {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = evopath(&args);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.chars().count() <= 240,
            "{} chars: {err}",
            err.chars().count()
        );
    }
}

#[test]
fn a_suite_cut_by_the_time_limit_counts_the_runs_it_did() {
    let o = evopath(&[
        "suite",
        "--family",
        "paper",
        "--maps",
        "2",
        "--seeds",
        "5000",
        "--algo",
        "ps",
        "--time-limit",
        "1",
    ]);
    assert_one_line(&o, 1, &["time limit", "runs"]);
    let err = stderr(&o);
    let done: usize = err
        .split("after ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{err}"));
    assert!(done > 0, "{err}");
}

#[test]
fn loading_counts_against_the_time_limit() {
    // 100,000 single-cell movers on a 400 x 400 map: loading takes about
    // a second in this build, more than the whole limit, so the drive
    // ends at once with what it did (nothing) and says so.
    let dir = scratch("load-limit");
    let cells: Vec<String> = (2..100_002).map(|c| c.to_string()).collect();
    let mut text = format!(
        "name = \"movers\"\nwidth = 400\nheight = 400\nobstacles = [{}]\nstart = 1\ntarget = 160000\n",
        cells.join(",")
    );
    for c in &cells {
        text.push_str(&format!("[[movers]]\ncells = [{c}]\nsteps = [[0, 1]]\n"));
    }
    let map = write(&dir, "movers.toml", &text);
    let clock = Instant::now();
    let o = evopath(&[
        "drive",
        "--map",
        &map,
        "--algo",
        "astar",
        "--time-limit",
        "0.05",
        "--json",
    ]);
    assert!(
        clock.elapsed() < Duration::from_secs(20),
        "{:?}",
        clock.elapsed()
    );
    assert_one_line(
        &o,
        0,
        &["time limit of 0.05 s", "astar drive after 0 ticks"],
    );
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["reports"][0]["end"], "time-limit", "{v}");
}
