//! `evopath suite --movingai DIR` on a scratch folder of shipped maps: JSON
//! and markdown, a sample spread over the buckets, shards that `--merge`
//! joins into the unsharded run's report (times aside), and every refusal
//! as one line.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::{assert_refused, evopath, scratch, stderr, stdout};

/// A scratch folder with `files` copied from maps/movingai.
fn folder(tag: &str, files: &[&str]) -> PathBuf {
    let dir = scratch(tag);
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/movingai");
    for f in files {
        std::fs::copy(shipped.join(f), dir.join(f)).expect("a shipped file");
    }
    dir
}

const SMALL: [&str; 6] = [
    "arena.map",
    "arena.map.scen",
    "small.map",
    "small.map.scen",
    "random-32-32-10.map",
    "random-32-32-10-even-1.scen",
];

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "failed: {}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("valid JSON")
}

/// Every `*time*` field set to 0: what two runs of the same problems agree
/// on.
fn timeless(v: &serde_json::Value) -> serde_json::Value {
    match v {
        serde_json::Value::Object(m) => m
            .iter()
            .map(|(k, x)| {
                let x = if k.contains("time") {
                    serde_json::json!(0)
                } else {
                    timeless(x)
                };
                (k.clone(), x)
            })
            .collect(),
        serde_json::Value::Array(a) => a.iter().map(timeless).collect(),
        x => x.clone(),
    }
}

fn runner(dir: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "suite",
        "--movingai",
        dir.to_str().unwrap(),
        "--seeds",
        "1",
        "--algo",
        "ps",
    ];
    args.extend_from_slice(extra);
    evopath(&args)
}

#[test]
fn the_runner_reports_per_map_and_overall_in_json_and_markdown() {
    let dir = folder("runner", &SMALL);
    let v = json(&runner(&dir, &["--sample", "3", "--json"]));
    assert_eq!(v["benchmark"], "movingai");
    assert_eq!(v["problems"], 7, "3 + 3 + the one of small.map");
    assert_eq!(v["shard"], serde_json::Value::Null);
    let maps: Vec<&str> = v["maps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["map"].as_str().unwrap())
        .collect();
    assert_eq!(maps, ["arena.map", "random-32-32-10.map", "small.map"]);
    let names: Vec<&str> = v["summaries"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["method"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["ps", "astar", "anyangle"]);
    for s in v["summaries"].as_array().unwrap() {
        for key in [
            "runs",
            "feasible_share",
            "length_ratio_median",
            "length_ratio_worst",
            "gap_to_reference_median",
            "gap_to_reference_worst",
            "time_median_ms",
            "time_worst_ms",
        ] {
            assert!(s.get(key).is_some(), "{key} missing: {s}");
        }
    }
    let astar = &v["summaries"][1];
    assert_eq!(astar["feasible_share"], 1.0);
    for key in ["length_ratio_median", "length_ratio_worst"] {
        let r = astar[key].as_f64().unwrap();
        assert!(
            (r - 1.0).abs() < 1e-5,
            "A* at the scenario's length: {key} {r}"
        );
    }
    // Three problems of arena, one from each third of its buckets.
    let buckets: Vec<u64> = v["results"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["map"] == "arena.map")
        .map(|p| p["bucket"].as_u64().unwrap())
        .collect();
    assert_eq!(buckets.len(), 3);
    assert!(buckets[0] < 6 && buckets[2] > 10, "{buckets:?}");
    for p in v["results"].as_array().unwrap() {
        let runs = p["runs"].as_array().unwrap();
        assert_eq!(runs.len(), 3, "{p}");
        let (fa, fb) = (
            runs[1]["objective"].as_f64().unwrap(),
            runs[2]["objective"].as_f64().unwrap(),
        );
        assert!(fb <= fa + 1e-9, "any-angle {fb} above A* {fa}");
        assert_eq!(p["reference_objective"].as_f64(), Some(fa.min(fb)));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_runner_prints_markdown_and_plain_tables() {
    let dir = folder("runner-text", &SMALL);
    let md = stdout(&runner(&dir, &["--sample", "2", "--markdown"]));
    assert!(
        md.starts_with("Moving AI benchmark: 3 maps, 5 problems"),
        "{md}"
    );
    for needle in [
        "### All maps",
        "### arena.map (49 x 49, 2 problems, 2 with a path)",
        "| Pattern Search |",
        "| A* (reference) |",
        "| planner | runs | feasible | length / optimal median |",
    ] {
        assert!(md.contains(needle), "{needle} missing: {md}");
    }
    let plain = stdout(&runner(&dir, &["--sample", "1"]));
    assert!(plain.contains("all maps"), "{plain}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shards_merge_into_the_unsharded_run() {
    let dir = folder("shards", &SMALL);
    let whole = json(&runner(&dir, &["--sample", "2", "--json"]));
    let mut files = Vec::new();
    for k in 1..=3 {
        let o = runner(
            &dir,
            &["--sample", "2", "--shard", &format!("{k}/3"), "--json"],
        );
        let part = json(&o);
        assert_eq!(part["shard"], serde_json::json!({"index": k, "count": 3}));
        let file = dir.join(format!("part-{k}.json"));
        std::fs::write(&file, &o.stdout).unwrap();
        files.push(file.display().to_string());
    }
    let mut args = vec!["suite", "--merge"];
    args.extend(files.iter().map(String::as_str));
    let mut with_json = args.clone();
    with_json.push("--json");
    let merged = json(&evopath(&with_json));
    assert_eq!(timeless(&merged), timeless(&whole));
    let mut md = args.clone();
    md.push("--markdown");
    let text = stdout(&evopath(&md));
    assert!(text.contains("### random-32-32-10.map"), "{text}");

    let _ = std::fs::remove_dir_all(&dir);
}

/// The JSON of shards K/3 (K = 1, 2) of the run with `--sample 2` on
/// `dir`, as files in `dir`.
fn two_shards(dir: &Path) -> Vec<String> {
    (1..=2)
        .map(|k| {
            let o = runner(
                dir,
                &["--sample", "2", "--shard", &format!("{k}/3"), "--json"],
            );
            assert!(o.status.success(), "{}", stderr(&o));
            let file = dir.join(format!("part-{k}.json"));
            std::fs::write(&file, &o.stdout).unwrap();
            file.display().to_string()
        })
        .collect()
}

#[test]
fn merges_of_parts_of_other_runs_are_refused_with_the_reason() {
    let dir = folder("merge-refused", &SMALL);
    let files = two_shards(&dir);
    let merge = |extra: &[&str]| {
        let mut args = vec!["suite", "--merge"];
        args.extend_from_slice(extra);
        evopath(&args)
    };
    assert_refused(&merge(&[&files[0], &files[1]]), "shard 3/3 is missing");
    assert_refused(
        &merge(&[&files[0], &files[0], &files[1]]),
        "shard 1/3 is in both",
    );
    // Shard 3/3 of another run beside the two.
    let odd = dir.join("other.json");
    let with_third = |run: Output| {
        assert!(run.status.success(), "{}", stderr(&run));
        std::fs::write(&odd, &run.stdout).unwrap();
        merge(&[&files[0], &files[1], odd.to_str().unwrap()])
    };
    let d = dir.to_str().unwrap();
    let seeds = evopath(&[
        "suite",
        "--movingai",
        d,
        "--seeds",
        "2",
        "--algo",
        "ps",
        "--sample",
        "2",
        "--shard",
        "3/3",
        "--json",
    ]);
    assert_refused(
        &with_third(seeds),
        "are parts of different runs: seeds 1 in",
    );
    let sample = runner(&dir, &["--sample", "3", "--shard", "3/3", "--json"]);
    assert_refused(&with_third(sample), "sample 2 in");
    let set = [
        "--sample",
        "2",
        "--shard",
        "3/3",
        "--set",
        "ps.restarts=5",
        "--json",
    ];
    assert_refused(&with_third(runner(&dir, &set)), "settings");
    std::fs::write(&odd, "{\"maps\": 3}").unwrap();
    assert_refused(
        &merge(&[odd.to_str().unwrap()]),
        "not the --json output of `evopath suite --movingai`",
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_folders_and_options_are_refused_with_one_line() {
    let empty = folder("runner-empty", &["arena.map"]);
    assert_refused(
        &runner(&empty, &[]),
        "no .map file with a .scen file for it",
    );
    let orphan = folder("runner-orphan", &["small.map.scen"]);
    assert_refused(
        &runner(&orphan, &[]),
        "its problems are for small.map, which is not in",
    );
    let mixed = folder(
        "runner-mixed",
        &["arena.map", "small.map", "small.map.scen"],
    );
    let scen = std::fs::read_to_string(mixed.join("small.map.scen")).unwrap();
    let arena_line = "1\tmaps/dao/arena.map\t49\t49\t1\t11\t1\t12\t1";
    std::fs::write(
        mixed.join("small.map.scen"),
        format!("{scen}{arena_line}\n"),
    )
    .unwrap();
    assert_refused(
        &runner(&mixed, &[]),
        "small.map.scen:3: this problem is for arena.map (49 x 49), not small.map (8 x 8)",
    );
    let dir = folder("runner-options", &["small.map", "small.map.scen"]);
    for (shard, needle) in [("0/3", "not \"0/3\""), ("4/3", "not \"4/3\""), ("3", "K/N")] {
        assert_refused(&runner(&dir, &["--shard", shard]), needle);
    }
    assert_refused(
        &runner(&dir, &["--sample", "0"]),
        "--sample must be at least 1",
    );
    assert_refused(
        &runner(Path::new("/nonexistent-evopath"), &[]),
        "cannot read the folder",
    );
    for d in [empty, orphan, mixed, dir] {
        let _ = std::fs::remove_dir_all(&d);
    }
}
