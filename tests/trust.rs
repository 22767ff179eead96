//! What evopath promises on the command line, through the real binary:
//! closed pipes, full disks, control characters, bounds, time limits and
//! messages that say what the user wrote.

mod common;

use common::{assert_one_line, bin, evopath, scratch, stderr, stdout, write};

use std::io::Read;
use std::process::{Output, Stdio};

/// Run with stdout a pipe whose reader is already gone, as in `| head -0`.
fn into_closed_pipe(args: &[&str]) -> Output {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    let mut child = bin()
        .args(args)
        .env("RUST_BACKTRACE", "1")
        .stdout(writer)
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    let mut err = Vec::new();
    if let Some(mut e) = child.stderr.take() {
        let _ = e.read_to_end(&mut err);
    }
    let status = child.wait().expect("wait");
    Output {
        status,
        stdout: Vec::new(),
        stderr: err,
    }
}

#[test]
fn a_closed_pipe_ends_quietly_with_the_sigpipe_status() {
    let dir = scratch("pipe");
    let mapfile = write(
        &dir,
        "tiny.map",
        "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n",
    );
    for args in [
        vec!["compare", "--seeds", "2"],
        vec!["run"],
        vec!["show", "--map", "ztype"],
        vec!["scenario", "--json"],
        vec!["import", &mapfile],
        vec!["optimum"],
    ] {
        let o = into_closed_pipe(&args);
        assert_eq!(o.status.code(), Some(141), "{args:?}: {}", stderr(&o));
        assert!(o.stderr.is_empty(), "{args:?} printed {:?}", stderr(&o));
    }
}

#[test]
fn a_full_disk_is_one_error_line() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        panic!("/dev/full is missing on this machine");
    };
    let o = bin()
        .args(["run", "--algo", "pso"])
        .stdout(full)
        .output()
        .expect("runs");
    assert_one_line(&o, 1, &["cannot write the output", "No space left"]);
}

#[test]
fn control_characters_from_a_map_never_reach_the_terminal() {
    let dir = scratch("controls");
    let evil = write(
        &dir,
        "evil.toml",
        "name = \"\\u001b]0;pwned\\u0007\\u001b[2J x\"\nwidth = 3\nheight = 3\nobstacles = []\nstart = 1\ntarget = 9\n",
    );
    for args in [vec!["show", "--map", &evil], vec!["run", "--map", &evil]] {
        let o = evopath(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let out = stdout(&o);
        assert!(!out.contains('\u{1b}') && !out.contains('\u{7}'), "{out:?}");
        assert!(out.contains("\\u{1b}]0;pwned"), "{out}");
    }
    let key = write(
        &dir,
        "key.toml",
        "name = \"k\"\nwidth = 3\nheight = 3\nobstacles = []\nstart = 1\ntarget = 9\n\"a\\u001b[2Jb\" = 1\n",
    );
    let o = evopath(&["show", "--map", &key]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(!err.contains('\u{1b}'), "{err:?}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err:?}");
}

#[test]
fn counts_on_the_command_line_are_bounded() {
    for n in ["18446744073709551615", "4294967296", "0"] {
        let o = evopath(&["compare", "--seeds", n]);
        assert_one_line(&o, 2, &["--seeds must be in 1..=100000"]);
    }
    let o = evopath(&["run", "--time-limit", "-1"]);
    assert_one_line(&o, 2, &["--time-limit"]);
    let o = evopath(&["run", "--time-limit", "nan"]);
    assert_one_line(&o, 2, &["--time-limit"]);
}

#[test]
fn weights_that_could_overflow_are_refused_by_name() {
    let dir = scratch("weights");
    for key in ["alpha", "penalty", "gamma"] {
        let f = write(
            &dir,
            &format!("{key}.toml"),
            &format!(
                "name = \"w\"\nwidth = 3\nheight = 3\nobstacles = []\nstart = 1\ntarget = 9\n[objective]\n{key} = 1e308\n"
            ),
        );
        for cmd in ["run", "optimum", "show"] {
            let o = evopath(&[cmd, "--map", &f]);
            assert_one_line(&o, 2, &[&format!("weight {key}"), "1e308", ":8:"]);
        }
    }
}

#[test]
fn messages_say_what_the_user_wrote() {
    let dir = scratch("messages");
    let dt = write(
        &dir,
        "dt.toml",
        "name = \"d\"\nwidth = 3\nheight = 3\nobstacles = []\nstart = 1\ntarget = 9\nplanner = 1979-05-27\n",
    );
    let o = evopath(&["show", "--map", &dt]);
    assert_one_line(&o, 2, &["date-time", ":7:"]);
    assert!(!stderr(&o).contains("$__toml"), "{}", stderr(&o));

    let o = evopath(&["run", "--set", "ga.mutation_rate=-0.1"]);
    assert_one_line(
        &o,
        2,
        &["--set ga.mutation_rate=-0.1", "mutation_rate", "0..=1"],
    );
    let o = evopath(&["run", "--set", "pso.swarm=1"]);
    assert_one_line(&o, 2, &["swarm = 1", "local_search = 6"]);
    let o = evopath(&["run", "--set", "ga.population=2"]);
    assert_one_line(&o, 2, &["population = 2", "tournament"]);
    let o = evopath(&["run", "--set", "ps.restartz=3"]);
    assert_one_line(
        &o,
        2,
        &[
            "unknown key `restartz` in [planner.ps]",
            "did you mean `restarts`?",
        ],
    );
    let o = evopath(&["run", "--set", "restarts"]);
    assert_one_line(&o, 2, &["KEY=VALUE"]);
    // A value of the wrong type, in the objective, the planner and the
    // drive: the key, what it takes and what was given.
    let o = evopath(&["run", "--set", "alpha=three"]);
    assert_one_line(&o, 2, &["alpha must be a number, got \"three\""]);
    assert!(!stderr(&o).contains("invalid type"), "{}", stderr(&o));
    let o = evopath(&["run", "--set", "waypoints=2.5"]);
    assert_one_line(
        &o,
        2,
        &["waypoints must be a whole number in 1..=2048 or \"auto\", got 2.5"],
    );
    let speed = write(
        &dir,
        "speed.toml",
        "name = \"d\"\nwidth = 3\nheight = 3\nobstacles = []\nstart = 1\ntarget = 9\n[drive]\nspeed = \"fast\"\n",
    );
    let o = evopath(&["show", "--map", &speed]);
    assert_one_line(
        &o,
        2,
        &["drive.speed must be a number, got \"fast\"", ":8:"],
    );
}

#[test]
fn the_top_level_map_is_honoured_or_refused() {
    let o = evopath(&["--map", "ztype", "show"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).starts_with("Z-type environment"),
        "{}",
        stdout(&o)
    );
    let o = evopath(&["--map", "nosuchmap", "show"]);
    assert_one_line(&o, 2, &["nosuchmap"]);
    let o = evopath(&["--map", "ztype", "show", "--map", "initial"]);
    assert_one_line(&o, 2, &["--map is given twice"]);
    let o = evopath(&["--map", "ztype", "import", "x.map"]);
    assert_one_line(&o, 2, &["--map does not apply to import"]);
}

#[test]
fn a_run_cut_by_the_time_limit_says_so() {
    let o = evopath(&[
        "run",
        "--mode",
        "continuous",
        "--smoothness",
        "turn",
        "--waypoints",
        "16",
        "--algo",
        "ps",
        "--set",
        "ps.cells_first=false",
        "--time-limit",
        "0.3",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(v["results"][0]["stop"], "time-limit");
    assert!(v["results"][0]["time_ms"].as_f64().unwrap() < 3000.0);
    assert_one_line(&o, 0, &["time limit of 0.3 s stopped ps early"]);
}

#[test]
fn experiments_and_the_optimum_stop_at_the_time_limit() {
    let o = evopath(&["compare", "--seeds", "100000", "--time-limit", "0.2"]);
    assert_one_line(
        &o,
        1,
        &["compare did not finish within the time limit of 0.2 s"],
    );
    assert!(o.stdout.is_empty());
    // The turn-smoothness optimum on 256 cells with m = 16 takes many seconds.
    let dir = scratch("optimum");
    let big = write(
        &dir,
        "open.toml",
        "name = \"open\"\nwidth = 16\nheight = 16\nobstacles = [40]\nstart = 1\ntarget = 256\n[objective]\nsmoothness = \"turn\"\n[planner]\nwaypoints = 16\n",
    );
    let o = evopath(&["optimum", "--map", &big, "--time-limit", "0.2"]);
    assert_one_line(
        &o,
        1,
        &["exact optimum did not finish within the time limit"],
    );
}

#[test]
fn import_out_does_not_replace_a_file_without_force() {
    let dir = scratch("import");
    let mapfile = write(
        &dir,
        "tiny.map",
        "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n",
    );
    let out = write(&dir, "mine.toml", "# my hand-written map\n");
    let o = evopath(&["import", &mapfile, "--out", &out]);
    assert_one_line(&o, 2, &["exists", "--force"]);
    assert_eq!(
        std::fs::read_to_string(&out).unwrap(),
        "# my hand-written map\n"
    );
    let o = evopath(&["import", &mapfile, "--out", &out, "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&out).unwrap().contains("width = 4"));
}

#[test]
fn counts_in_map_files_are_bounded() {
    let dir = scratch("filecounts");
    for (table, key, value) in [
        ("planner.ps", "perturb", "1000000000"),
        ("planner.ps", "restarts", "1000000000"),
        ("planner.ga", "generations", "100000000000"),
        ("planner.pso", "swarm", "1000000000"),
        ("planner", "waypoints", "2049"),
    ] {
        let f = write(
            &dir,
            "counts.toml",
            &format!(
                "name = \"c\"\nwidth = 3\nheight = 3\nobstacles = []\nstart = 1\ntarget = 9\n[{table}]\n{key} = {value}\n"
            ),
        );
        let o = evopath(&["run", "--map", &f]);
        assert_one_line(&o, 2, &[key, value]);
    }
}
