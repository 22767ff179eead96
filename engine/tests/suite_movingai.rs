//! The Moving AI runner (`suite::movingai`) on the shipped maps: a sample
//! spreads over the buckets, shards are disjoint and make up the run, the
//! shards' reports merge into the whole run's (times aside, through JSON
//! too), merges of different runs are refused with the reason, and the
//! references agree with the benchmark (A* at the scenario's optimal
//! length, any-angle never worse than A*).

use std::path::Path;

use evopath_engine::map::movingai;
use evopath_engine::method::Method;
use evopath_engine::solver::{Algorithm, RunConfig};
use evopath_engine::suite::movingai::{
    BenchmarkMap, BenchmarkReport, BenchmarkRun, Shard, merge, run, select,
};

fn shipped(map: &str, scen: &str) -> BenchmarkMap {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../maps/movingai");
    let text = |f: &str| std::fs::read_to_string(dir.join(f)).expect("shipped file");
    let stem = map.trim_end_matches(".map");
    BenchmarkMap {
        file: map.to_string(),
        map: movingai::parse_map(&text(map), stem).unwrap(),
        problems: movingai::parse_scen(&text(scen)).unwrap(),
    }
}

fn small_set() -> Vec<BenchmarkMap> {
    vec![
        shipped("arena.map", "arena.map.scen"),
        shipped("small.map", "small.map.scen"),
    ]
}

fn spec(seeds: u64, sample: Option<usize>, shard: Option<Shard>) -> BenchmarkRun<'static> {
    BenchmarkRun {
        algorithms: &[Algorithm::Ps],
        seeds,
        sample,
        shard,
        settings: vec![],
        config: RunConfig::default(),
    }
}

/// The report with every time set to 0: what runs of the same problems
/// agree on.
fn timeless(mut r: BenchmarkReport) -> BenchmarkReport {
    for p in &mut r.results {
        p.runs.iter_mut().for_each(|m| m.time_ms = 0.0);
    }
    let clear = |s: &mut evopath_engine::suite::movingai::MethodSummary| {
        s.time_median_ms = None;
        s.time_worst_ms = None;
    };
    r.summaries.iter_mut().for_each(clear);
    r.maps
        .iter_mut()
        .for_each(|m| m.summaries.iter_mut().for_each(clear));
    r
}

#[test]
fn a_sample_spreads_over_the_buckets() {
    let maps = vec![shipped("Berlin_0_256.map", "Berlin_0_256.map.scen")];
    let all = select(&maps, None);
    assert_eq!(all.len(), 930);
    let buckets = |sel: &[(usize, usize)]| -> Vec<usize> {
        sel.iter()
            .map(|&(m, p)| maps[m].problems[p].bucket)
            .collect()
    };
    let b = buckets(&all);
    assert!(b.windows(2).all(|w| w[0] <= w[1]), "ordered by bucket");
    let ten = buckets(&select(&maps, Some(10)));
    assert_eq!(ten.len(), 10);
    let mut distinct = ten.clone();
    distinct.dedup();
    assert_eq!(
        distinct.len(),
        10,
        "one problem from each of 10 buckets: {ten:?}"
    );
    let (lo, hi) = (b[0], b[b.len() - 1]);
    assert!(ten[0] <= lo + (hi - lo) / 10, "{ten:?}");
    assert!(ten[9] >= hi - (hi - lo) / 10, "{ten:?}");
    assert_eq!(
        select(&maps, Some(5000)),
        all,
        "a sample over the count is all"
    );
}

#[test]
fn shards_are_disjoint_and_make_up_the_run() {
    for n in 1..=4 {
        let mut count = vec![0; 50];
        for k in 1..=n {
            let s = Shard { index: k, count: n };
            (0..50).filter(|&i| s.holds(i)).for_each(|i| count[i] += 1);
        }
        assert!(count.iter().all(|&c| c == 1), "{n} shards: {count:?}");
    }
    assert_eq!("2/3".parse(), Ok(Shard { index: 2, count: 3 }));
    for bad in ["0/3", "4/3", "3", "1/0", "a/b", "-1/3", ""] {
        assert!(bad.parse::<Shard>().is_err(), "{bad:?}");
    }
}

#[test]
fn merged_shards_are_the_whole_run_times_aside() {
    let maps = small_set();
    let whole = run(&maps, &spec(1, Some(4), None)).unwrap();
    assert_eq!((whole.problems, whole.run.problems), (5, 5));
    assert_eq!(whole.maps.len(), 2);
    assert_eq!(whole.summaries.len(), 3, "ps, astar, anyangle");
    let parts: Vec<(String, BenchmarkReport)> = (1..=3)
        .map(|k| {
            let shard = Shard { index: k, count: 3 };
            let r = run(&maps, &spec(1, Some(4), Some(shard))).unwrap();
            assert_eq!(r.shard, Some(shard));
            // Through JSON, as the files go between machines.
            let text = serde_json::to_string(&r).unwrap();
            (
                format!("part{k}.json"),
                serde_json::from_str(&text).unwrap(),
            )
        })
        .collect();
    let sizes: Vec<usize> = parts.iter().map(|(_, p)| p.problems).collect();
    assert_eq!(sizes, vec![2, 2, 1]);
    let merged = merge(parts.clone()).unwrap();
    assert_eq!(merged.shard, None);
    assert_eq!(timeless(merged), timeless(whole.clone()));
    // In any order.
    let mut reversed = parts.clone();
    reversed.reverse();
    assert_eq!(timeless(merge(reversed).unwrap()), timeless(whole));

    let missing = merge(parts[..2].to_vec()).unwrap_err();
    assert!(missing.contains("shard 3/3 is missing"), "{missing}");
    let twice = merge(vec![parts[0].clone(), parts[0].clone()]).unwrap_err();
    assert!(twice.contains("shard 1/3 is in both"), "{twice}");
}

#[test]
fn merges_of_different_runs_are_refused_with_the_reason() {
    let maps = small_set();
    let half = |seeds, sample, k| {
        let shard = Some(Shard { index: k, count: 2 });
        run(&maps, &spec(seeds, sample, shard)).unwrap()
    };
    let a = ("a.json".to_string(), half(1, Some(2), 1));
    let refused = |b: BenchmarkReport| merge(vec![a.clone(), ("b.json".into(), b)]).unwrap_err();
    let e = refused(half(2, Some(2), 2));
    assert!(
        e.contains("different runs: seeds 1 in a.json, 2 in b.json"),
        "{e}"
    );
    let e = refused(half(1, Some(3), 2));
    assert!(e.contains("sample 2 in a.json, 3 in b.json"), "{e}");
    let mut other = half(1, Some(2), 2);
    other.run.settings = vec!["--set ps.restarts=60".into()];
    let e = refused(other);
    assert!(e.contains("settings"), "{e}");
    let changed = {
        let mut m = small_set();
        m[0].problems.pop();
        let shard = Some(Shard { index: 2, count: 2 });
        run(&m, &spec(1, Some(2), shard)).unwrap()
    };
    let e = refused(changed);
    assert!(
        e.contains("arena.map is not the same map or problems"),
        "{e}"
    );
    let whole = run(&maps, &spec(1, Some(2), None)).unwrap();
    let e = refused(whole);
    assert!(e.contains("shard"), "{e}");
}

#[test]
fn the_references_agree_with_the_benchmark() {
    let maps = vec![
        shipped("den312d.map", "den312d.map.scen"),
        shipped("room-32-32-4.map", "room-32-32-4-even-1.scen"),
    ];
    let spec = BenchmarkRun {
        algorithms: &[],
        ..spec(1, Some(6), None)
    };
    let r = run(&maps, &spec).unwrap();
    assert_eq!(r.problems, 12);
    for p in &r.results {
        let of = |m: Method| p.runs.iter().find(|r| r.method == m).unwrap();
        let (a, b) = (of(Method::REFERENCES[0]), of(Method::REFERENCES[1]));
        assert!(
            p.solvable && a.feasible && b.feasible,
            "{} line {}",
            p.map,
            p.line
        );
        // The older files print six significant digits.
        let ratio = a.length_ratio.unwrap();
        assert!(
            (ratio - 1.0).abs() < 1e-5,
            "{} line {}: {ratio}",
            p.map,
            p.line
        );
        let (fa, fb) = (a.objective.unwrap(), b.objective.unwrap());
        assert!(fb <= fa + 1e-9, "{} line {}: {fb} > {fa}", p.map, p.line);
        assert_eq!(p.reference_objective, Some(fb.min(fa)));
        assert!(b.gap_to_reference.unwrap().abs() < 1e-12 || fa < fb);
    }
    let astar = &r.summaries[0];
    assert_eq!(astar.method, Method::REFERENCES[0]);
    assert_eq!(astar.feasible_share, Some(1.0));
}
