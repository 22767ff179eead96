//! The objective (docs/model.md, paths and the decision vector, objective): hand-checked values, geometry edge
//! cases through the whole objective, and properties over random maps.

use evopath_engine::geometry::{Point, Square};
use evopath_engine::map::{Cell, Map, Mode, Smoothness};
use evopath_engine::objective::Evaluator;
use proptest::prelude::*;

fn eval(map: &Map, points: &[(f64, f64)]) -> evopath_engine::objective::Breakdown {
    let mut map = map.clone();
    map.planner.waypoints = points.len();
    let z: Vec<f64> = points.iter().flat_map(|&(x, y)| [x, y]).collect();
    Evaluator::new(&map).breakdown(&z)
}

#[test]
fn ztype_optimum_by_hand() {
    let map = Map::builtin("ztype").unwrap();
    let b = eval(&map, &[(3.5, 0.5), (7.5, 3.5), (3.5, 6.5), (7.5, 9.5)]);
    // Segments of length 3, 5, 5, 5, 2; three of slope 3/4; clearance 0.5 = k.
    assert!((b.length - 20.0).abs() < 1e-12);
    assert!((b.smoothness - 3.0 * 0.75f64.atan()).abs() < 1e-12);
    assert!((b.clearance - 0.5).abs() < 1e-12);
    assert_eq!(b.safety, 0.0);
    assert!(b.feasible);
    assert!((b.objective - (20.0 + 3.0 * 0.75f64.atan())).abs() < 1e-12);
    assert_eq!(b.cells, Some(vec![1, 4, 38, 64, 98, 100]));
}

#[test]
fn infeasible_path_pays_the_penalty_and_safety() {
    let map = Map::initial();
    // Straight diagonal: crosses obstacles 34/45 and 67/78 region.
    let b = eval(&map, &[(5.5, 5.5)]);
    assert!(!b.feasible);
    assert_eq!(b.clearance, 0.0);
    assert_eq!(b.safety, 10.0);
    let expected = 9.0 * 2f64.sqrt() + 2.0 * std::f64::consts::FRAC_PI_4 + 10.0 + 1000.0;
    assert!((b.objective - expected).abs() < 1e-9, "{}", b.objective);
}

#[test]
fn waypoint_inside_an_obstacle_is_infeasible() {
    let map = Map::initial();
    // Cell 45 (col 4, row 4) is an obstacle; its centre is inside it.
    let b = eval(&map, &[(4.5, 4.5)]);
    assert!(!b.feasible);
    // In continuous mode a waypoint on the obstacle's edge is not inside.
    let mut cont = map.clone();
    cont.planner.mode = Mode::Continuous;
    let mut ev = Evaluator::new(&cont);
    assert!(ev.inside_obstacle(&Point::new(4.5, 4.5)));
    assert!(!ev.inside_obstacle(&Point::new(5.0, 4.5)));
    assert!(!ev.inside_obstacle(&Point::new(3.0, 3.0)));
    // The waypoint inside counts towards the violation, and the penalty is added.
    let inside = ev.cost(&[4.5, 4.5]);
    assert!(!inside.feasible() && inside.violation >= 1.0, "{inside:?}");
    assert!(inside.objective >= cont.objective.penalty);
}

#[test]
fn path_along_an_obstacle_edge_is_feasible_but_unsafe() {
    let mut map = Map::new(4, 3).unwrap();
    map.set_obstacle(Cell::new(1, 1), true);
    map.set_obstacle(Cell::new(2, 1), true);
    map.planner.mode = Mode::Continuous;
    map.start = Cell::new(0, 0);
    map.target = Cell::new(3, 0);
    // Waypoints on the bottom edge of the obstacle row, y = 1.
    let b = eval(&map, &[(1.0, 1.0), (3.0, 1.0)]);
    assert!(b.feasible, "running along an edge is no crossing");
    assert_eq!(b.clearance, 0.0);
    assert_eq!(b.safety, 10.0);
}

#[test]
fn diagonal_through_a_corner_between_two_obstacles_is_feasible() {
    let mut map = Map::new(3, 3).unwrap();
    map.set_obstacle(Cell::new(1, 0), true);
    map.set_obstacle(Cell::new(0, 1), true);
    map.planner.mode = Mode::Continuous;
    let b = eval(&map, &[(1.0, 1.0)]);
    assert!(b.feasible);
    assert_eq!(b.clearance, 0.0);
}

#[test]
fn repeated_waypoints_make_zero_length_segments() {
    let map = Map::initial();
    let b = eval(&map, &[(0.5, 0.5), (0.5, 0.5), (3.5, 0.5)]);
    assert_eq!(b.points[0], b.points[1]);
    // Two zero-length segments add nothing; the rest is 0.5->3.5 then to target.
    let direct = eval(&map, &[(3.5, 0.5)]);
    assert!((b.length - direct.length).abs() < 1e-12);
    assert!((b.smoothness - direct.smoothness).abs() < 1e-12);
}

#[test]
fn turn_smoothness_counts_changes_of_direction() {
    let mut map = Map::new(10, 10).unwrap();
    map.objective.smoothness = Smoothness::Turn;
    // Right along the bottom, then straight up: one right angle.
    let b = eval(&map, &[(9.5, 0.5)]);
    assert!((b.smoothness - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    // A straight diagonal through collinear waypoints: no turn at all.
    let b = eval(&map, &[(3.5, 3.5), (3.5, 3.5), (6.5, 6.5)]);
    assert!(b.smoothness.abs() < 1e-12);
    // Heading sums |slope angle|: pi/4 per diagonal segment.
    map.objective.smoothness = Smoothness::Heading;
    let b = eval(&map, &[(3.5, 3.5), (6.5, 6.5)]);
    assert!((b.smoothness - 3.0 * std::f64::consts::FRAC_PI_4).abs() < 1e-12);
}

#[test]
fn no_obstacles_means_infinite_clearance_and_no_safety_term() {
    let map = Map::new(5, 5).unwrap();
    let b = eval(&map, &[(2.5, 2.5)]);
    assert_eq!(b.clearance, f64::INFINITY);
    assert_eq!(b.safety, 0.0);
    let json = serde_json::to_value(&b).unwrap();
    assert!(json["clearance"].is_null());
}

/// A random map: sides 2..8, obstacles from a bit pattern, start and target
/// distinct free cells.
fn arb_map() -> impl Strategy<Value = Map> {
    (
        2usize..8,
        2usize..8,
        any::<u64>(),
        any::<u64>(),
        0.0f64..1.5,
        any::<bool>(),
        any::<bool>(),
        1usize..4,
    )
        .prop_map(|(w, h, bits, pick, k, cont, turn, m)| {
            let mut map = Map::new(w, h).unwrap();
            map.start = Cell::new(0, 0);
            map.target = Cell::new(w - 1, h - 1);
            for i in 0..map.cells() {
                if bits >> (i % 64) & 1 == 1 && (i * 7 + 3) % 3 == 0 {
                    map.set_obstacle(map.cell_at(i), true);
                }
            }
            // Move start somewhere else now and then.
            let s = map.cell_at((pick as usize) % map.cells());
            map.set_start(s);
            map.objective.k = k;
            map.planner.mode = if cont { Mode::Continuous } else { Mode::Cell };
            map.objective.smoothness = if turn {
                Smoothness::Turn
            } else {
                Smoothness::Heading
            };
            map.planner.waypoints = m;
            map
        })
}

fn arb_case() -> impl Strategy<Value = (Map, Vec<f64>)> {
    arb_map().prop_flat_map(|map| {
        let (w, h) = (map.width() as f64, map.height() as f64);
        let m = map.planner.waypoints;
        let coords = proptest::collection::vec((0.0..=w, 0.0..=h), m)
            .prop_map(|v| v.into_iter().flat_map(|(x, y)| [x, y]).collect::<Vec<_>>());
        (Just(map), coords)
    })
}

/// Independent touch test: the segment meets the closed square if their
/// bounding boxes overlap and the square's corners are not all strictly on
/// one side of the segment's line.
fn touches(a: &Point, b: &Point, sq: &Square) -> bool {
    if a.x.max(b.x) < sq.min.x
        || a.x.min(b.x) > sq.max.x
        || a.y.max(b.y) < sq.min.y
        || a.y.min(b.y) > sq.max.y
    {
        return false;
    }
    let side = |c: &Point| (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    let s: Vec<f64> = sq.corners().iter().map(side).collect();
    !(s.iter().all(|v| *v > 0.0) || s.iter().all(|v| *v < 0.0))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, .. ProptestConfig::default() })]

    #[test]
    fn objective_is_finite_and_non_negative((map, z) in arb_case()) {
        let mut ev = Evaluator::new(&map);
        let cost = ev.cost(&z);
        let b = ev.breakdown(&z);
        prop_assert!(cost.objective.is_finite() && cost.objective >= 0.0);
        prop_assert_eq!(cost.objective, b.objective);
        prop_assert_eq!(cost.feasible(), b.feasible);
        prop_assert!(cost.violation >= 0.0);
        for v in [b.length, b.smoothness, b.safety] {
            prop_assert!(v.is_finite() && v >= 0.0);
        }
        // eq. 2: the safety term is there exactly when clearance < k.
        let w = map.objective;
        let expected = if b.clearance < w.k { w.gamma * w.c } else { 0.0 };
        prop_assert_eq!(b.safety, expected, "clearance {} k {}", b.clearance, w.k);
    }

    #[test]
    fn reversing_the_path_changes_no_term((map, z) in arb_case()) {
        let mut rev = map.clone();
        std::mem::swap(&mut rev.start, &mut rev.target);
        let zr: Vec<f64> = z.chunks(2).rev().flat_map(|p| [p[0], p[1]]).collect();
        let a = Evaluator::new(&map).breakdown(&z);
        let b = Evaluator::new(&rev).breakdown(&zr);
        prop_assert!((a.objective - b.objective).abs() < 1e-9);
        prop_assert!((a.length - b.length).abs() < 1e-9);
        prop_assert!((a.smoothness - b.smoothness).abs() < 1e-9);
        prop_assert_eq!(a.safety, b.safety);
        prop_assert_eq!(a.feasible, b.feasible);
        prop_assert!(a.clearance == b.clearance || (a.clearance - b.clearance).abs() < 1e-9);
    }

    #[test]
    fn clearance_is_zero_exactly_when_a_segment_touches_an_obstacle((map, z) in arb_case()) {
        let b = Evaluator::new(&map).breakdown(&z);
        let touch = b.points.windows(2).any(|s| {
            map.obstacles().any(|c| touches(&s[0], &s[1], &Square::cell(c.col, c.row)))
        });
        prop_assert_eq!(b.clearance == 0.0, touch, "clearance {}", b.clearance);
    }

    #[test]
    fn cached_cell_mode_agrees_with_continuous_at_cell_centres((map, z) in arb_case()) {
        let mut cell = map.clone();
        cell.planner.mode = Mode::Cell;
        let centres: Vec<f64> = z.iter().enumerate().map(|(i, v)| {
            let n = if i % 2 == 0 { map.width() } else { map.height() } as f64;
            v.floor().clamp(0.0, n - 1.0) + 0.5
        }).collect();
        let mut cont = map.clone();
        cont.planner.mode = Mode::Continuous;
        let mut ev = Evaluator::new(&cell);
        // Evaluate twice so the second comes from the pair cache.
        let first = ev.cost(&z);
        let second = ev.cost(&z);
        let direct = Evaluator::new(&cont).cost(&centres);
        prop_assert_eq!(first, second);
        prop_assert_eq!(first, direct);
    }
}

#[test]
fn prepared_pairs_change_no_cost() {
    use rand::{RngExt, SeedableRng};
    for name in ["initial", "modified", "ztype"] {
        let map = Map::builtin(name).unwrap();
        let mut lazy = Evaluator::new(&map);
        let mut prepared = Evaluator::new(&map);
        prepared.prepare_cell_pairs();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..500 {
            let z: Vec<f64> = (0..2 * map.planner.waypoints)
                .map(|_| rng.random::<f64>() * 10.0)
                .collect();
            assert_eq!(lazy.cost(&z), prepared.cost(&z), "{name} {z:?}");
        }
    }
}

/// A map case in cell mode (where single-waypoint moves are offered) with
/// either smoothness, a starting vector and a sequence of moves.
/// Moves of one waypoint: (waypoint, x, y, commit afterwards).
type Moves = Vec<(usize, f64, f64, bool)>;

fn arb_moves() -> impl Strategy<Value = (Map, Vec<f64>, Moves)> {
    (arb_case(), any::<bool>()).prop_flat_map(|((mut map, z), turn)| {
        map.planner.mode = Mode::Cell;
        map.objective.smoothness = if turn {
            Smoothness::Turn
        } else {
            Smoothness::Heading
        };
        let (w, h) = (map.width() as f64, map.height() as f64);
        let m = map.planner.waypoints;
        let moves = proptest::collection::vec((0..m, 0.0..=w, 0.0..=h, any::<bool>()), 1..12);
        (Just(map), Just(z), moves)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Every probe costs exactly what evaluating the moved vector costs,
    /// through any sequence of probes and commits, with either smoothness
    /// (the turn smoothness changes the angles at the moved waypoint and
    /// its neighbours).
    #[test]
    fn waypoint_probes_equal_full_evaluation((map, z, moves) in arb_moves()) {
        use evopath_engine::solver::Problem;
        let mut ev = Evaluator::new(&map);
        let mut full = Evaluator::new(&map);
        let mut current = z.clone();
        let loaded = ev.waypoint_moves().expect("cell mode offers moves").load(&z);
        prop_assert_eq!(loaded, full.cost(&z));
        let key = |ev: &mut Evaluator| ev.waypoint_moves().unwrap().key();
        let start_key = key(&mut ev);
        for (j, x, y, commit) in moves {
            let (col, row) = ((x as usize).min(map.width() - 1), (y as usize).min(map.height() - 1));
            let inside = map.is_obstacle(Cell::new(col, row));
            let free = ev.waypoint_moves().unwrap().probe(j, x, y, true);
            prop_assert_eq!(free.is_none(), inside);
            let probed = ev.waypoint_moves().unwrap().probe(j, x, y, false);
            let mut moved = current.clone();
            moved[2 * j] = x;
            moved[2 * j + 1] = y;
            prop_assert_eq!(probed, Some(full.cost(&moved)), "move {} to ({}, {})", j, x, y);
            if let Some(c) = free {
                prop_assert_eq!(Some(c), probed);
            }
            if commit {
                ev.waypoint_moves().unwrap().commit();
                current = moved;
            }
        }
        // The key names the cells of the current point.
        let mut fresh = Evaluator::new(&map);
        fresh.waypoint_moves().unwrap().load(&current);
        prop_assert_eq!(key(&mut ev), key(&mut fresh));
        // ... and changes with them: the key of the start point is the same
        // as the current one exactly when every waypoint is in its cell.
        let cells = |v: &[f64]| -> Vec<(usize, usize)> {
            v.chunks_exact(2)
                .map(|p| ((p[0] as usize).min(map.width() - 1), (p[1] as usize).min(map.height() - 1)))
                .collect()
        };
        prop_assert_eq!(key(&mut ev) == start_key, cells(&current) == cells(&z));
    }
}

#[test]
fn moves_are_offered_in_cell_mode_on_every_size() {
    use evopath_engine::solver::Problem;
    for (w, h) in [(32, 32), (33, 32), (2, 2), (300, 200)] {
        let mut map = Map::new(w, h).unwrap();
        map.start = Cell::new(0, 0);
        map.target = Cell::new(w - 1, h - 1);
        assert!(Evaluator::new(&map).waypoint_moves().is_some(), "{w} x {h}");
        map.planner.mode = Mode::Continuous;
        assert!(
            Evaluator::new(&map).waypoint_moves().is_none(),
            "{w} x {h} continuous"
        );
    }
}

/// A map over 1024 cells (no segment table: every segment is computed and
/// kept by the evaluator), a start that may lie off the cell centres, a
/// starting vector and moves.
fn arb_large_moves() -> impl Strategy<Value = (Map, Option<Point>, Vec<f64>, Moves)> {
    (
        33usize..60,
        32usize..48,
        any::<u64>(),
        0.0f64..0.35,
        0.0f64..1.2,
        1usize..6,
        any::<bool>(),
        any::<bool>(),
    )
        .prop_flat_map(|(w, h, seed, density, k, m, turn, off)| {
            let mut map = seeded_map(seed, w, h, density, k);
            map.planner.waypoints = m;
            map.objective.smoothness = if turn {
                Smoothness::Turn
            } else {
                Smoothness::Heading
            };
            let (wf, hf) = (w as f64, h as f64);
            let from = if off {
                Just(Some(Point::new(0.3, 0.7))).boxed()
            } else {
                Just(None).boxed()
            };
            let z = proptest::collection::vec((0.0..wf, 0.0..hf), m)
                .prop_map(|v| v.into_iter().flat_map(|(x, y)| [x, y]).collect::<Vec<_>>());
            let moves = proptest::collection::vec((0..m, 0.0..wf, 0.0..hf, any::<bool>()), 1..12);
            (Just(map), from, z, moves)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(120))]

    /// On a map without a segment table, a probe still costs exactly what
    /// evaluating the moved vector costs, and what its full breakdown
    /// gives.
    #[test]
    fn probes_equal_full_evaluation_on_large_maps((map, from, z, moves) in arb_large_moves()) {
        use evopath_engine::solver::Problem;
        prop_assert!(map.cells() > 1024);
        let mut ev = Evaluator::new(&map);
        let mut full = Evaluator::new(&map);
        if let Some(p) = from {
            ev.set_start(p);
            full.set_start(p);
        }
        let mut current = z.clone();
        let loaded = ev.waypoint_moves().expect("cell mode offers moves").load(&z);
        prop_assert_eq!(loaded, full.cost(&z));
        prop_assert_eq!(loaded.objective, full.breakdown(&z).objective);
        for (j, x, y, commit) in moves {
            let probed = ev.waypoint_moves().unwrap().probe(j, x, y, false);
            let mut moved = current.clone();
            moved[2 * j] = x;
            moved[2 * j + 1] = y;
            prop_assert_eq!(probed, Some(full.cost(&moved)), "move {} to ({}, {})", j, x, y);
            prop_assert_eq!(probed.map(|c| c.objective), Some(full.breakdown(&moved).objective));
            if commit {
                ev.waypoint_moves().unwrap().commit();
                current = moved;
            }
        }
    }
}

#[test]
fn moves_are_offered_only_where_they_are_exact() {
    use evopath_engine::solver::Problem;
    let mut map = Map::builtin("initial").unwrap();
    assert!(Evaluator::new(&map).waypoint_moves().is_some());
    map.objective.smoothness = Smoothness::Turn;
    assert!(Evaluator::new(&map).waypoint_moves().is_some());
    map.planner.mode = Mode::Continuous;
    assert!(Evaluator::new(&map).waypoint_moves().is_none());
    map.objective.smoothness = Smoothness::Heading;
    assert!(Evaluator::new(&map).waypoint_moves().is_none());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(150))]

    /// The window move's dynamic programme finds the best feasible point of
    /// its window: the same objective as trying every tuple of free cells
    /// within `radius` of the current waypoints, and none when no tuple is
    /// feasible. Only with the heading smoothness.
    #[test]
    fn the_window_move_is_the_best_of_its_window((map, z) in arb_case(), radius in 0usize..3) {
        use evopath_engine::solver::Problem;
        let mut map = map;
        map.planner.mode = Mode::Cell;
        let turn = map.objective.smoothness == Smoothness::Turn;
        let mut ev = Evaluator::new(&map);
        let mut full = Evaluator::new(&map);
        let moves = ev.waypoint_moves().expect("cell mode offers moves");
        moves.load(&z);
        let found = moves.best_within(radius, usize::MAX);
        if turn {
            prop_assert!(found.is_none(), "no window move with the turn smoothness");
            return Ok(());
        }
        // Every tuple of free cells in the windows, by brute force.
        let (w, h) = (map.width(), map.height());
        let windows: Vec<Vec<(usize, usize)>> = z
            .chunks_exact(2)
            .map(|p| {
                let (col, row) = ((p[0] as usize).min(w - 1), (p[1] as usize).min(h - 1));
                let mut cells = Vec::new();
                for y in row.saturating_sub(radius)..=(row + radius).min(h - 1) {
                    for x in col.saturating_sub(radius)..=(col + radius).min(w - 1) {
                        if !map.is_obstacle(Cell::new(x, y)) {
                            cells.push((x, y));
                        }
                    }
                }
                cells
            })
            .collect();
        let mut best: Option<f64> = None;
        let mut index = vec![0usize; windows.len()];
        if windows.iter().all(|c| !c.is_empty()) {
            loop {
                let v: Vec<f64> = index
                    .iter()
                    .zip(&windows)
                    .flat_map(|(&i, c)| [c[i].0 as f64 + 0.5, c[i].1 as f64 + 0.5])
                    .collect();
                let b = full.breakdown(&v);
                if b.feasible && best.is_none_or(|f| b.objective < f) {
                    best = Some(b.objective);
                }
                // The next tuple (an odometer over the windows).
                let mut j = 0;
                while j < index.len() {
                    index[j] += 1;
                    if index[j] < windows[j].len() {
                        break;
                    }
                    index[j] = 0;
                    j += 1;
                }
                if j == index.len() {
                    break;
                }
            }
        }
        match (found.expect("offered with the heading smoothness"), best) {
            ((None, _), None) => {}
            ((Some(v), lookups), Some(f)) => {
                let b = full.breakdown(&v);
                prop_assert!(b.feasible);
                prop_assert!((b.objective - f).abs() <= 1e-9, "{} against {}", b.objective, f);
                prop_assert!(lookups > 0);
            }
            (found, best) => prop_assert!(false, "window move {:?}, brute force {:?}", found, best),
        }
    }
}

// The segment geometry between cell centres is found by walking the grid
// and measuring only the obstacles near the walk; everything else by
// scanning a band around the segment. Both must give what testing every
// obstacle cell gives, to the bit.

/// The segment info of a-b from every obstacle cell, in cell-number order:
/// crossing and the length inside from clipping, close when some cell's
/// distance is below k (0 for one it meets).
fn brute_segment(map: &Map, a: &Point, b: &Point) -> evopath_engine::objective::SegmentInfo {
    use evopath_engine::geometry::{self, Contact};
    let k = map.objective.k;
    let mut info = evopath_engine::objective::SegmentInfo {
        length: (b - a).norm(),
        heading: geometry::heading(a, b),
        ..Default::default()
    };
    for i in 0..map.cells() {
        let c = map.cell_at(i);
        if !map.is_obstacle(c) {
            continue;
        }
        let sq = Square::cell(c.col, c.row);
        if let Contact::Crosses(inside) = geometry::contact(a, b, &sq) {
            info.crosses = true;
            info.inside_length += inside;
        }
        info.close |= geometry::segment_square_distance(a, b, &sq) < k;
    }
    info
}

/// The two infos agree to the bit.
fn same_info(
    x: &evopath_engine::objective::SegmentInfo,
    y: &evopath_engine::objective::SegmentInfo,
) -> bool {
    x.length.to_bits() == y.length.to_bits()
        && x.heading.to_bits() == y.heading.to_bits()
        && x.inside_length.to_bits() == y.inside_length.to_bits()
        && x.close == y.close
        && x.crosses == y.crosses
}

/// A random map of `w` x `h` with about `density` of its cells blocked and
/// safety margin `k`, in cell mode.
fn seeded_map(seed: u64, w: usize, h: usize, density: f64, k: f64) -> Map {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut map = Map::new(w, h).unwrap();
    map.start = Cell::new(0, 0);
    map.target = Cell::new(w - 1, h - 1);
    for i in 1..map.cells() - 1 {
        if rng.random::<f64>() < density {
            map.set_obstacle(map.cell_at(i), true);
        }
    }
    map.objective.k = k;
    map
}

/// Margins that matter: none, below, at and above half a cell (the
/// distance from a centre to its cell's edge), a cell and more, and one
/// beyond the reach of the per-cell table (scanned instead).
const MARGINS: [f64; 8] = [
    0.0,
    0.25,
    0.5,
    std::f64::consts::FRAC_1_SQRT_2,
    1.0,
    1.5,
    2.5,
    20.0,
];

fn centre(map: &Map, i: usize) -> Point {
    map.center(map.cell_at(i))
}

/// Every pair of centres of one map: the walk, the table and the exact
/// search's flags against every obstacle.
fn check_every_pair(map: &Map) {
    check_pairs_from(map, 1);
}

/// [`check_every_pair`] from every `step`-th cell to every cell.
fn check_pairs_from(map: &Map, step: usize) {
    let ev = Evaluator::new(map);
    let n = map.cells();
    for a in (0..n).step_by(step) {
        for b in 0..n {
            let (pa, pb) = (centre(map, a), centre(map, b));
            let want = brute_segment(map, &pa, &pb);
            let got = ev.segment_info(&pa, &pb);
            assert!(
                same_info(&got, &want),
                "{pa:?}-{pb:?} k {}: {got:?} vs {want:?}",
                map.objective.k
            );
            let cached = ev.cell_segment(a, b);
            assert!(same_info(&cached, &want), "{pa:?}-{pb:?}: table {cached:?}");
            let once = ev.cell_segment_once(a, b);
            assert!(same_info(&once, &want), "{pa:?}-{pb:?}: once {once:?}");
            let flags = ev.centre_pair_flags(a, b);
            let back = brute_segment(map, &pb, &pa);
            assert_eq!(
                (flags.crosses, flags.close_ab, flags.close_ba),
                (want.crosses, want.close, back.close),
                "{pa:?}-{pb:?} k {}",
                map.objective.k
            );
        }
    }
}

#[test]
fn the_window_move_stays_within_its_lookup_limit() {
    use evopath_engine::solver::Problem;
    let map = Map::builtin("ztype").unwrap();
    let mut ev = Evaluator::new(&map);
    let z = [6.5, 2.5, 6.5, 4.5, 4.5, 5.5, 4.5, 7.5];
    let moves = ev.waypoint_moves().unwrap();
    moves.load(&z);
    let (Some(v), lookups) = moves.best_within(3, usize::MAX).unwrap() else {
        panic!("the Z-type map's window holds feasible points")
    };
    assert!(moves.best_within(3, lookups - 1).is_none());
    assert_eq!(moves.best_within(3, lookups).map(|r| r.1), Some(lookups));
    // From the trap 1 27 47 55 75 100 the window reaches the optimum.
    let cells = Evaluator::new(&map).breakdown(&v).cells;
    assert_eq!(cells, Some(vec![1, 4, 38, 64, 98, 100]));
}

#[test]
fn every_segment_between_centres_agrees_with_testing_every_obstacle() {
    let mut seed = 0;
    for (w, h) in [(12, 9), (16, 16)] {
        for density in [0.05, 0.2, 0.45] {
            for k in MARGINS {
                seed += 1;
                check_every_pair(&seeded_map(seed, w, h, density, k));
            }
        }
    }
}

#[test]
fn every_segment_between_centres_of_a_32_x_32_map_agrees() {
    // The size the exact search is timed on, with its default margin: the
    // segments from every third cell.
    check_pairs_from(&seeded_map(99, 32, 32, 0.1, 0.5), 3);
}

/// A random map (sides 2..=24) with any margin, and two cells on it.
fn arb_centre_pair() -> impl Strategy<Value = (Map, usize, usize)> {
    (
        2usize..=24,
        2usize..=24,
        any::<u64>(),
        0.0f64..0.6,
        prop_oneof![proptest::sample::select(MARGINS.to_vec()), 0.0f64..4.0],
    )
        .prop_flat_map(|(w, h, seed, density, k)| {
            let map = seeded_map(seed, w, h, density, k);
            let n = map.cells();
            (Just(map), 0..n, 0..n)
        })
}

/// A random map and two points on a quarter-cell lattice (cell corners,
/// edge midpoints, centres and between) or anywhere.
fn arb_point_pair() -> impl Strategy<Value = (Map, Point, Point)> {
    (
        2usize..=12,
        2usize..=12,
        any::<u64>(),
        0.0f64..0.6,
        prop_oneof![proptest::sample::select(MARGINS.to_vec()), 0.0f64..3.0],
    )
        .prop_flat_map(|(w, h, seed, density, k)| {
            let map = seeded_map(seed, w, h, density, k);
            let (wf, hf) = (w as f64, h as f64);
            let point = prop_oneof![
                (0..=4 * w, 0..=4 * h)
                    .prop_map(|(x, y)| Point::new(x as f64 / 4.0, y as f64 / 4.0)),
                (0.0..=wf, 0.0..=hf).prop_map(|(x, y)| Point::new(x, y)),
            ];
            (Just(map), point.clone(), point)
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, .. ProptestConfig::default() })]

    #[test]
    fn a_segment_between_centres_agrees_with_testing_every_obstacle((map, a, b) in arb_centre_pair()) {
        let ev = Evaluator::new(&map);
        let (pa, pb) = (centre(&map, a), centre(&map, b));
        let want = brute_segment(&map, &pa, &pb);
        let got = ev.segment_info(&pa, &pb);
        prop_assert!(same_info(&got, &want), "{:?} vs {:?}", got, want);
        prop_assert!(same_info(&ev.cell_segment(a, b), &want));
        let flags = ev.centre_pair_flags(a, b);
        let back = brute_segment(&map, &pb, &pa);
        prop_assert_eq!(
            (flags.crosses, flags.close_ab, flags.close_ba),
            (want.crosses, want.close, back.close)
        );
    }

    #[test]
    fn a_segment_between_any_points_agrees_with_testing_every_obstacle((map, a, b) in arb_point_pair()) {
        let ev = Evaluator::new(&map);
        let want = brute_segment(&map, &a, &b);
        let got = ev.segment_info(&a, &b);
        prop_assert!(same_info(&got, &want), "{:?}-{:?}: {:?} vs {:?}", a, b, got, want);
        prop_assert!(same_info(&ev.scanned_segment_info(&a, &b), &want));
    }
}

/// The clearance of a-b from every obstacle cell: the least distance to a
/// closed square.
fn brute_clearance(map: &Map, a: &Point, b: &Point) -> f64 {
    (0..map.cells())
        .map(|i| map.cell_at(i))
        .filter(|c| map.is_obstacle(*c))
        .map(|c| {
            evopath_engine::geometry::segment_square_distance(a, b, &Square::cell(c.col, c.row))
        })
        .fold(f64::INFINITY, f64::min)
}

/// A random map (up to 80 x 60, from empty to dense, sparse ones with
/// obstacles far from most segments) and two points anywhere on it.
fn arb_far_pair() -> impl Strategy<Value = (Map, Point, Point)> {
    (
        2usize..=80,
        2usize..=60,
        any::<u64>(),
        prop_oneof![Just(0.0), 0.0f64..0.01, 0.0f64..0.5],
    )
        .prop_flat_map(|(w, h, seed, density)| {
            let map = seeded_map(seed, w, h, density, 0.5);
            let (wf, hf) = (w as f64, h as f64);
            let point = (0.0..=wf, 0.0..=hf).prop_map(|(x, y)| Point::new(x, y));
            (Just(map), point.clone(), point)
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1500, .. ProptestConfig::default() })]

    /// The clearance a breakdown reports is the least distance to every
    /// obstacle, to the bit, though it measures only the obstacles the
    /// distance field says can be nearest.
    #[test]
    fn the_clearance_agrees_with_measuring_every_obstacle((map, a, b) in arb_far_pair()) {
        let mut ev = Evaluator::new(&map);
        let want = brute_clearance(&map, &a, &b);
        let got = ev.breakdown_of_points(vec![a, b]).clearance;
        prop_assert_eq!(got.to_bits(), want.to_bits(), "{:?}-{:?}: {} vs {}", a, b, got, want);
    }
}
