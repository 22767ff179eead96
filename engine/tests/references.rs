//! The reference planners of the model contract's section 10,
//! "References where the exact search cannot run": A* and any-angle on
//! every problem of every shipped Moving AI scenario file
//! (maps/movingai/), and both against brute force on small random maps.
//!
//! The shipped problems are planned once, in parallel, and each test checks
//! its own property of the results.

use std::sync::OnceLock;

use evopath_engine::geometry::Point;
use evopath_engine::map::movingai::{apply_problem, parse_map, parse_scen};
use evopath_engine::map::{Cell, Map};
use evopath_engine::objective::Evaluator;
use evopath_engine::reference::ReferencePath;
use evopath_engine::reference::anyangle::{self, Sight};
use evopath_engine::reference::astar;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use rayon::prelude::*;

/// Every shipped map with its scenario file.
const SHIPPED: [(&str, &str); 8] = [
    ("small.map", "small.map.scen"),
    ("maze-32-32-2.map", "maze-32-32-2-even-1.scen"),
    ("random-32-32-10.map", "random-32-32-10-even-1.scen"),
    ("room-32-32-4.map", "room-32-32-4-even-1.scen"),
    ("arena.map", "arena.map.scen"),
    ("den312d.map", "den312d.map.scen"),
    ("Berlin_0_256.map", "Berlin_0_256.map.scen"),
    ("maze512-1-0.map", "maze512-1-0-every-100th.map.scen"),
];

/// A full breakdown measures every segment against every obstacle cell
/// (its clearance), O(segments x obstacles): it is taken on every problem
/// of the maps of at most `SMALL_MAP` cells and on the first three and
/// every 25th problem of the others, where that is at most
/// `BREAKDOWN_PAIRS` pairs. Every segment of every path is checked on its
/// own (O(cells it crosses)) everywhere.
const SMALL_MAP: usize = 6000;
const BREAKDOWN_PAIRS: usize = 600_000;

fn read(file: &str) -> String {
    let path = format!("{}/../maps/movingai/{file}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// What one shipped problem gave.
struct Outcome {
    at: String,
    map: Map,
    optimal: f64,
    /// How close A* must come to `optimal`: 1e-6, or a unit of the
    /// file's last printed digit where it prints fewer decimals (the older
    /// files print six significant digits).
    precision: f64,
    astar: Option<ReferencePath>,
    anyangle: Option<ReferencePath>,
    /// Per path (A*, any-angle): every segment crosses no obstacle and is
    /// not closer than k, by the evaluator.
    segments_allowed: [bool; 2],
    /// Per path, where it was affordable: feasible and safety 0 in the
    /// paper's breakdown.
    breakdown_clear: [Option<bool>; 2],
}

fn plan_all() -> Vec<Outcome> {
    let mut jobs = Vec::new();
    for (map_file, scen_file) in SHIPPED {
        let base =
            parse_map(&read(map_file), map_file).unwrap_or_else(|e| panic!("{map_file}: {e}"));
        let text = read(scen_file);
        let lines: Vec<String> = text.lines().map(str::to_string).collect();
        let problems = parse_scen(&text).unwrap_or_else(|e| panic!("{scen_file}: {e}"));
        assert!(!problems.is_empty(), "{scen_file}");
        for (n, p) in problems.into_iter().enumerate() {
            let mut map = base.clone();
            apply_problem(&mut map, map_file, &p).unwrap_or_else(|e| panic!("{scen_file}: {e}"));
            let printed = lines[p.line - 1]
                .split('\t')
                .nth(8)
                .unwrap_or("")
                .trim()
                .to_string();
            let decimals = printed.split('.').nth(1).map_or(0, str::len);
            let precision = 10f64.powi(-(decimals as i32)).max(1e-6);
            let sampled = map.cells() <= SMALL_MAP || n < 3 || n % 25 == 0;
            jobs.push((
                format!("{scen_file} line {}", p.line),
                map,
                p.optimal_length,
                precision,
                sampled,
            ));
        }
    }
    // The big maps' problems first, so that both threads stay busy to the
    // end; the tests find them by name, not by position.
    jobs.sort_by_key(|job| std::cmp::Reverse(job.1.cells()));
    jobs.into_par_iter()
        .map(|(at, map, optimal, precision, sampled)| {
            let a = astar::plan(&map);
            // The same as `anyangle::plan` (the brute-force tests below
            // check it), without a second A* search.
            let b = match &a {
                Some(a) => anyangle::plan_after_astar(&map, a),
                None => anyangle::plan(&map),
            };
            let mut ev = Evaluator::new(&map);
            let obstacles = map.obstacles().count();
            let mut segments_allowed = [true; 2];
            let mut breakdown_clear = [None; 2];
            for (i, path) in [&a, &b].into_iter().enumerate() {
                let Some(path) = path else { continue };
                segments_allowed[i] = path.points.windows(2).all(|s| {
                    let info = ev.segment_info(&s[0], &s[1]);
                    !info.crosses && !info.close
                });
                if sampled && obstacles * (path.points.len() - 1) <= BREAKDOWN_PAIRS {
                    let bd = ev.breakdown_of_points(path.points.clone());
                    breakdown_clear[i] = Some(bd.feasible && bd.safety == 0.0);
                }
            }
            Outcome {
                at,
                map,
                optimal,
                precision,
                astar: a,
                anyangle: b,
                segments_allowed,
                breakdown_clear,
            }
        })
        .collect()
}

fn outcomes() -> &'static [Outcome] {
    static ALL: OnceLock<Vec<Outcome>> = OnceLock::new();
    ALL.get_or_init(plan_all)
}

/// True if `a` to `b` is a move of the benchmark: to a neighbour of the 8,
/// both free, a diagonal only with both cells beside it free.
fn benchmark_move(map: &Map, a: Cell, b: Cell) -> bool {
    let (dc, dr) = (a.col.abs_diff(b.col), a.row.abs_diff(b.row));
    let beside = [Cell::new(b.col, a.row), Cell::new(a.col, b.row)];
    map.is_free(a)
        && map.is_free(b)
        && dc <= 1
        && dr <= 1
        && dc + dr > 0
        && (dc + dr == 1 || beside.iter().all(|&c| map.is_free(c)))
}

fn ends_right(map: &Map, path: &ReferencePath) -> bool {
    path.points.first() == Some(&map.center(map.start))
        && path.points.last() == Some(&map.center(map.target))
        && path.cells.first() == Some(&map.start)
        && path.cells.last() == Some(&map.target)
}

#[test]
fn every_shipped_file_has_its_problems() {
    let all = outcomes();
    for (_, scen_file) in SHIPPED {
        let n = all
            .iter()
            .filter(|o| o.at.starts_with(&format!("{scen_file} ")))
            .count();
        assert!(n > 0, "{scen_file}");
    }
    // The every-100th file keeps the first problem of every tenth of the
    // 1196 buckets.
    let maze = all.iter().filter(|o| o.at.starts_with("maze512")).count();
    assert_eq!(maze, 120);
    assert_eq!(all.len(), 1 + 230 + 90 + 130 + 160 + 320 + 930 + 120);
}

#[test]
fn astar_length_is_the_benchmark_optimal_length() {
    for o in outcomes() {
        let a = o
            .astar
            .as_ref()
            .unwrap_or_else(|| panic!("{}: no A* path", o.at));
        assert!(
            (a.length - o.optimal).abs() <= o.precision,
            "{}: A* {} against {}",
            o.at,
            a.length,
            o.optimal
        );
        // A path of benchmark moves whose length is the one reported.
        assert!(ends_right(&o.map, a), "{}", o.at);
        let diagonal = a
            .cells
            .windows(2)
            .filter(|w| w[0].col != w[1].col && w[0].row != w[1].row)
            .count();
        assert!(
            a.cells
                .windows(2)
                .all(|w| benchmark_move(&o.map, w[0], w[1])),
            "{}",
            o.at
        );
        let straight = a.cells.len() - 1 - diagonal;
        assert_eq!(
            a.length,
            straight as f64 + diagonal as f64 * std::f64::consts::SQRT_2
        );
        // Its points are the cells where it turns.
        let turns = a.cells.windows(3).filter(|w| {
            let d = |p: Cell, q: Cell| (q.col as i64 - p.col as i64, q.row as i64 - p.row as i64);
            d(w[0], w[1]) != d(w[1], w[2])
        });
        assert_eq!(a.points.len(), 2 + turns.count(), "{}", o.at);
        // With k = 0.5 (the import's default) it keeps clear of every
        // obstacle: MODEL section 10.
        assert!(
            o.segments_allowed[0],
            "{}: an A* segment is not allowed",
            o.at
        );
        assert_ne!(o.breakdown_clear[0], Some(false), "{}", o.at);
    }
}

#[test]
fn anyangle_is_never_above_astar() {
    let (mut below, mut equal, mut above, mut worst) = (0, 0, 0, 1.0f64);
    for o in outcomes() {
        let (Some(a), Some(b)) = (&o.astar, &o.anyangle) else {
            panic!("{}: a planner found no path", o.at);
        };
        let tolerance = 1e-9 * a.length;
        if b.length < a.length - tolerance {
            below += 1;
        } else if b.length <= a.length + tolerance {
            equal += 1;
        } else {
            above += 1;
        }
        worst = worst.max(b.length / a.length);
        assert!(
            b.length <= a.length * 1.005,
            "{}: {} against A* {}",
            o.at,
            b.length,
            a.length
        );
    }
    let n = below + equal + above;
    eprintln!(
        "any-angle against A*: {below} shorter, {equal} equal, {above} longer of {n}; worst ratio {worst}"
    );
    assert!(above * 100 <= n, "{above} of {n} above A*");
    // The planner keeps the shorter of Theta* and the pulled A* path.
    assert_eq!(above, 0);
    // Off the mazes of corridors one cell wide, shortcuts exist.
    assert!(below > n / 3, "{below} of {n}");
}

#[test]
fn anyangle_segments_are_allowed() {
    for o in outcomes() {
        let b = o
            .anyangle
            .as_ref()
            .unwrap_or_else(|| panic!("{}: no any-angle path", o.at));
        assert!(ends_right(&o.map, b), "{}", o.at);
        assert!(
            o.segments_allowed[1],
            "{}: an any-angle segment is not allowed",
            o.at
        );
        assert_ne!(
            o.breakdown_clear[1],
            Some(false),
            "{}: infeasible or unsafe",
            o.at
        );
        let sum: f64 = b.points.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        assert_eq!(b.length, sum, "{}", o.at);
        assert_eq!(anyangle::turning_points(b), b.points.len() - 2);
        assert_eq!(b.cells.len(), b.points.len());
    }
    // The paper's breakdown ran on every problem of the small maps and on
    // some of each big one.
    for (_, scen_file) in SHIPPED {
        let of_file: Vec<&Outcome> = outcomes()
            .iter()
            .filter(|o| o.at.starts_with(&format!("{scen_file} ")))
            .collect();
        let full = of_file
            .iter()
            .filter(|o| o.breakdown_clear[1].is_some())
            .count();
        if of_file[0].map.cells() <= SMALL_MAP {
            assert_eq!(full, of_file.len(), "{scen_file}");
        } else {
            assert!(full >= of_file.len() / 100, "{scen_file}: {full}");
        }
    }
}

// ---- brute force on small random maps ----

/// A w x h map with obstacles where `bits` says (row by row), start and
/// target still to be placed.
fn with_obstacles(w: usize, h: usize, bits: &[bool]) -> Map {
    let mut map = Map::new(w, h).expect("sides in range");
    // `set_obstacle` keeps obstacles off the start and the target: move
    // them off the map while the obstacles go in.
    map.start = Cell::new(usize::MAX, 0);
    map.target = Cell::new(usize::MAX, 0);
    for (i, _) in bits.iter().enumerate().take(w * h).filter(|(_, b)| **b) {
        map.set_obstacle(map.cell_at(i), true);
    }
    map
}

/// A random map with start and target two of its free cells, chosen by
/// `ends`; None with fewer than two free cells.
fn random_map(w: usize, h: usize, bits: &[bool], ends: (usize, usize), k: f64) -> Option<Map> {
    let mut map = with_obstacles(w, h, bits);
    let free: Vec<Cell> = (0..w * h)
        .map(|i| map.cell_at(i))
        .filter(|&c| map.is_free(c))
        .collect();
    if free.len() < 2 {
        return None;
    }
    let s = ends.0 % free.len();
    let t = (s + 1 + ends.1 % (free.len() - 1)) % free.len();
    map.start = free[s];
    map.target = free[t];
    map.objective.k = k;
    Some(map)
}

/// Dijkstra over `n` nodes with edge lengths `edge(u, v)` (None: no edge),
/// from `s` to `t`.
fn dijkstra(
    n: usize,
    s: usize,
    t: usize,
    edge: impl Fn(usize, usize) -> Option<f64>,
) -> Option<f64> {
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    dist[s] = 0.0;
    loop {
        let u = (0..n)
            .filter(|&u| !done[u] && dist[u].is_finite())
            .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))?;
        if u == t {
            return Some(dist[t]);
        }
        done[u] = true;
        for v in 0..n {
            if let Some(l) = edge(u, v) {
                dist[v] = dist[v].min(dist[u] + l);
            }
        }
    }
}

fn centre_of(map: &Map, i: usize) -> Point {
    map.center(map.cell_at(i))
}

/// The benchmark's shortest 8-connected length, by brute force.
fn brute_grid(map: &Map) -> Option<f64> {
    let idx = |c: Cell| c.row * map.width() + c.col;
    dijkstra(map.cells(), idx(map.start), idx(map.target), |u, v| {
        let (a, b) = (map.cell_at(u), map.cell_at(v));
        benchmark_move(map, a, b).then(|| (centre_of(map, v) - centre_of(map, u)).norm())
    })
}

/// The shortest path over free centres whose segments the evaluator allows
/// (no crossing, not closer than k), by brute force over all pairs.
fn brute_visibility(map: &Map) -> Option<f64> {
    let ev = Evaluator::new(map);
    let idx = |c: Cell| c.row * map.width() + c.col;
    dijkstra(map.cells(), idx(map.start), idx(map.target), |u, v| {
        if u == v || !map.is_free(map.cell_at(u)) || !map.is_free(map.cell_at(v)) {
            return None;
        }
        let (a, b) = (centre_of(map, u), centre_of(map, v));
        let info = ev.segment_info(&a, &b);
        (!info.crosses && !info.close).then(|| (b - a).norm())
    })
}

fn config(cases: u32, seed: u64) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn small_map() -> impl Strategy<Value = Option<Map>> {
    (
        3usize..=8,
        3usize..=8,
        prop::collection::vec(prop::bool::weighted(0.3), 64),
        (0usize..64, 0usize..64),
        prop::sample::select(vec![0.5, 0.5, 0.25, 0.0, 0.7, 1.0]),
    )
        .prop_map(|(w, h, bits, ends, k)| random_map(w, h, &bits, ends, k))
}

proptest! {
    #![proptest_config(config(1000, 20261217))]

    #[test]
    fn astar_is_dijkstra_on_the_benchmark_grid(map in small_map()) {
        let Some(map) = map else { return Ok(()) };
        let a = astar::plan(&map);
        match (brute_grid(&map), &a) {
            (None, None) => {}
            (Some(l), Some(a)) => prop_assert!((a.length - l).abs() < 1e-9, "{} against {l}", a.length),
            (l, a) => prop_assert!(false, "brute force {l:?}, A* {:?}", a.as_ref().map(|a| a.length)),
        }
    }

    #[test]
    fn anyangle_is_never_below_the_optimum_and_optimal_is_it(map in small_map()) {
        let Some(map) = map else { return Ok(()) };
        let k = map.objective.k;
        let best = brute_visibility(&map);
        let b = anyangle::plan(&map);
        let o = anyangle::optimal(&map, 10_000).expect("a small map");
        match (&best, &o) {
            (None, None) => {}
            (Some(l), Some(o)) => prop_assert!((o.length - l).abs() < 1e-9, "optimal {} against {l}", o.length),
            _ => prop_assert!(false, "brute force {best:?}, optimal {:?}", o.as_ref().map(|o| o.length)),
        }
        if let Some(a) = astar::plan(&map) {
            let after = anyangle::plan_after_astar(&map, &a);
            prop_assert_eq!(after.as_ref().map(|p| &p.points), b.as_ref().map(|p| &p.points));
        }
        if let Some(b) = &b {
            let l = best.expect("a planned path is a visibility path");
            prop_assert!(b.length >= l - 1e-9, "any-angle {} below the optimum {l}", b.length);
        }
        if k > 0.0 && k <= 0.5 {
            // Then any-angle finds a path exactly when A* does, and no
            // longer one.
            let a = astar::plan(&map);
            prop_assert_eq!(a.is_some(), b.is_some());
            prop_assert_eq!(best.is_some(), b.is_some());
            if let (Some(a), Some(b)) = (a, &b) {
                prop_assert!(b.length <= a.length * (1.0 + 1e-12), "{} above A* {}", b.length, a.length);
            }
        }
        for p in [&b, &o].into_iter().flatten() {
            prop_assert!(ends_right(&map, p));
            let mut ev = Evaluator::new(&map);
            let bd = ev.breakdown_of_points(p.points.clone());
            prop_assert!(bd.feasible && bd.safety == 0.0, "{bd:?}");
        }
    }
}

/// Random maps up to 48 x 40 (past the 1024 cells of the evaluator's pair
/// table), with the obstacles clustered or scattered, and a k from the
/// values that matter (0, the default 0.5, values just around sqrt 0.5,
/// large ones the evaluator scans for) or any in [0, 3].
fn sight_map() -> impl Strategy<Value = Map> {
    (
        2usize..=48,
        2usize..=40,
        prop::collection::vec(prop::bool::weighted(0.25), 48 * 40),
        prop_oneof![
            prop::sample::select(vec![
                0.0,
                0.5,
                0.5 - 1e-12,
                0.5 + 1e-12,
                std::f64::consts::FRAC_1_SQRT_2,
                1.0,
                1.5,
                16.5,
            ]),
            0.0f64..3.0,
        ],
    )
        .prop_map(|(w, h, bits, k)| {
            let mut map = with_obstacles(w, h, &bits);
            map.start = Cell::new(0, 0);
            map.target = Cell::new(w - 1, h - 1);
            map.objective.k = k;
            map
        })
}

proptest! {
    #![proptest_config(config(500, 7))]

    #[test]
    fn sight_is_the_evaluators_rule(
        map in sight_map(),
        pairs in prop::collection::vec((0usize..48 * 40, 0usize..48 * 40), 64),
    ) {
        let sight = Sight::new(&map);
        let ev = Evaluator::new(&map);
        let n = map.cells();
        for (a, b) in pairs {
            let (a, b) = (a % n, b % n);
            let info = ev.cell_segment_once(a, b);
            let by_points = ev.segment_info(&centre_of(&map, a), &centre_of(&map, b));
            prop_assert_eq!(info, by_points);
            prop_assert_eq!(sight.allowed(a, b), !info.crosses && !info.close, "{} to {}, k = {}", a, b, map.objective.k);
        }
    }
}

#[test]
fn sight_agrees_on_every_segment_of_a_shipped_map() {
    // Every pair of cells of the 32 x 32 maze and room maps, k = 0.5 and
    // k = sqrt 0.5: borderline distances (exactly k) abound.
    for (file, k) in [
        ("maze-32-32-2.map", 0.5),
        ("room-32-32-4.map", std::f64::consts::FRAC_1_SQRT_2),
    ] {
        let mut map = parse_map(&read(file), file).expect("shipped map");
        map.objective.k = k;
        let sight = Sight::new(&map);
        let ev = Evaluator::new(&map);
        let n = map.cells();
        let bad: usize = (0..n)
            .into_par_iter()
            .map(|a| {
                (0..n)
                    .filter(|&b| {
                        let info = ev.cell_segment_once(a, b);
                        sight.allowed(a, b) != (!info.crosses && !info.close)
                    })
                    .count()
            })
            .sum();
        assert_eq!(bad, 0, "{file}");
    }
}
