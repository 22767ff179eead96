//! The exact optimum (docs/model.md, exact optimum) against the
//! straightforward layered search: every step's segment from the
//! evaluator's segment info, sources taken in order (flag 0, then flag 1,
//! each in cell order), the first of equal candidates kept. The exact search
//! takes its steps from a table of two bits per pair of cells and from
//! lengths by offset, and walks sources cell by cell; it must return the
//! same waypoints and the same objective to the bit.

mod support;

use evopath_engine::geometry::Point;
use evopath_engine::map::{Cell, Map};
use evopath_engine::objective::{Evaluator, Segments};
use evopath_engine::optimum::{self, Optimum};
use evopath_engine::suite::{Family, generate};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The layered search over (cell, close flag) as the model states it, from
/// the point `from`: the waypoint cells of the first best path and its
/// objective, or None without a feasible path.
fn reference(map: &Map, from: Point) -> Option<(Vec<Cell>, f64)> {
    let mut ev = Evaluator::new(map);
    ev.set_start(from);
    let w = map.objective;
    let n = map.cells();
    let m = map.planner.waypoints;
    let index = |c: Cell| c.row * map.width() + c.col;
    let free: Vec<usize> = (0..n).filter(|&i| map.is_free(map.cell_at(i))).collect();
    let start = index(map.cell_of_point(&from));
    let target = index(map.target);
    let mut cost = [vec![f64::INFINITY; n], vec![f64::INFINITY; n]];
    cost[0][start] = 0.0;
    let mut sources = vec![(start, 0usize)];
    let mut parents = Vec::new();
    for layer in 0..m {
        let mut next = [vec![f64::INFINITY; n], vec![f64::INFINITY; n]];
        let mut parent = [vec![(usize::MAX, 0); n], vec![(usize::MAX, 0); n]];
        for &(a, fa) in &sources {
            for &b in &free {
                let seg = if layer == 0 {
                    ev.start_segment(b)
                } else {
                    ev.cell_segment(a, b)
                };
                if seg.crosses {
                    continue;
                }
                let f = fa | usize::from(seg.close);
                let c = cost[fa][a] + w.alpha * seg.length + w.beta * seg.heading;
                if c < next[f][b] {
                    next[f][b] = c;
                    parent[f][b] = (a, fa);
                }
            }
        }
        sources = (0..2)
            .flat_map(|f| free.iter().map(move |&b| (b, f)))
            .filter(|&(b, f)| next[f][b].is_finite())
            .collect();
        cost = next;
        parents.push(parent);
    }
    let mut best: Option<(f64, usize, usize)> = None;
    for &(a, fa) in &sources {
        let seg = ev.cell_segment(a, target);
        if seg.crosses {
            continue;
        }
        let f = fa | usize::from(seg.close);
        let total = cost[fa][a]
            + w.alpha * seg.length
            + w.beta * seg.heading
            + if f == 1 { w.gamma * w.c } else { 0.0 };
        if best.is_none_or(|(b, _, _)| total < b) {
            best = Some((total, a, fa));
        }
    }
    let (total, mut cell, mut flag) = best?;
    let mut waypoints = vec![Cell::new(0, 0); m];
    for layer in (0..m).rev() {
        waypoints[layer] = map.cell_at(cell);
        (cell, flag) = parents[layer][flag][cell];
    }
    Some((waypoints, total))
}

/// The exact search from `from` agrees with the reference: a feasible
/// path exactly when the reference has one, and then the same waypoints
/// (so the same breakdown, to the bit). True if there was a path.
fn check(map: &Map, from: Point, what: &str) -> bool {
    let got = optimum::exact_from(
        map,
        Segments::of(map),
        from,
        &evopath_engine::solver::RunConfig::default(),
    )
    .unwrap();
    let want = reference(map, from);
    match (got, want) {
        (None, None) => false,
        (
            Some(Optimum {
                waypoints,
                z,
                breakdown,
            }),
            Some((cells, total)),
        ) => {
            assert_eq!(waypoints, cells, "{what}: other waypoints");
            let mut ev = Evaluator::new(map);
            ev.set_start(from);
            assert_eq!(breakdown, ev.breakdown(&z), "{what}");
            // The breakdown sums the terms in another order.
            assert!(
                (total - breakdown.objective).abs() < 1e-9,
                "{what}: search total {total} vs breakdown {}",
                breakdown.objective
            );
            assert!(breakdown.feasible, "{what}");
            true
        }
        (got, want) => panic!("{what}: exact {got:?} vs reference {want:?}"),
    }
}

/// A random map of `w` x `h` with about `density` of its cells blocked and
/// the start at a random free cell.
fn random_map(rng: &mut ChaCha8Rng, w: usize, h: usize, density: f64) -> Map {
    let mut map = support::random_map(rng, w, h, density);
    let s = map.cell_at(rng.random_range(0..map.cells()));
    map.set_start(s);
    map
}

#[test]
fn exact_search_agrees_with_the_reference_on_random_maps() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let mut found = 0;
    for case in 0..120 {
        let (w, h) = (rng.random_range(3..=14), rng.random_range(3..=14));
        let density = rng.random_range(0.0..0.4);
        let mut map = random_map(&mut rng, w, h, density);
        map.planner.waypoints = rng.random_range(1..=4);
        map.objective.k = [0.0, 0.3, 0.5, 0.75, 1.0, 1.5, 3.0, 25.0][case % 8];
        // Weights that make many paths tie (no length, no smoothness, no
        // safety) as well as the defaults.
        match case % 5 {
            1 => map.objective.beta = 0.0,
            2 => map.objective.alpha = 0.0,
            3 => {
                map.objective.gamma = 0.0;
                map.objective.beta = 2.5;
            }
            _ => {}
        }
        let from = map.center(map.start);
        if check(&map, from, &format!("case {case}")) {
            found += 1;
        }
    }
    assert!(found >= 60, "only {found} maps had a feasible path");
}

#[test]
fn exact_search_agrees_from_points_off_the_cell_centres() {
    // A drive replans from wherever the robot is.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut found = 0;
    for case in 0..40 {
        let mut map = random_map(&mut rng, 9, 8, 0.2);
        map.planner.waypoints = 1 + case % 3;
        map.objective.k = [0.0, 0.5, 1.2][case % 3];
        let c = map.start;
        let from = Point::new(
            c.col as f64 + rng.random_range(0.0..1.0),
            c.row as f64 + rng.random_range(0.0..1.0),
        );
        if check(&map, from, &format!("case {case} from {from:?}")) {
            found += 1;
        }
    }
    assert!(found >= 20, "only {found} maps had a feasible path");
}

#[test]
fn exact_search_agrees_on_an_open_map_where_everything_ties() {
    // No obstacles and no length or smoothness weight: every path costs 0.
    let mut map = Map::new(8, 6).unwrap();
    map.objective.alpha = 0.0;
    map.objective.beta = 0.0;
    assert!(check(&map, map.center(map.start), "open"));
}

#[test]
fn exact_search_agrees_on_generated_mazes_and_rooms() {
    for family in [Family::Mazes, Family::Rooms] {
        for index in 0..3 {
            let g = generate(family, 1, index);
            let from = g.map.center(g.map.start);
            assert!(check(&g.map, from, &format!("{family} {index}")));
        }
    }
}

#[test]
fn layered_search_agrees_with_brute_force() {
    let mut compared = 0;
    for seed in 1..=12 {
        for m in [1, 2] {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut map = support::random_map(&mut rng, 5 + (seed as usize % 2), 5, 0.25);
            map.planner.waypoints = m;
            // Vary the safety margin so both flag states matter.
            map.objective.k = [0.0, 0.5, 1.2][seed as usize % 3];
            let (bf, bf_feasible) = support::brute_force(&map, None);
            match optimum::exact(&map).unwrap() {
                Some(opt) => {
                    assert!(
                        bf_feasible,
                        "seed {seed} m {m}: brute force found no feasible path"
                    );
                    assert!(
                        (opt.breakdown.objective - bf).abs() < 1e-9,
                        "seed {seed} m {m}: layered {} vs brute {bf}",
                        opt.breakdown.objective
                    );
                    assert!(opt.breakdown.feasible);
                    compared += 1;
                }
                None => assert!(!bf_feasible, "seed {seed} m {m}: layered found nothing"),
            }
        }
    }
    assert!(compared >= 12, "only {compared} maps had a feasible path");
}

#[test]
fn turn_search_agrees_with_brute_force() {
    use evopath_engine::map::Smoothness;
    let mut compared = 0;
    for seed in 1..=10 {
        for m in [1, 2] {
            let mut rng = ChaCha8Rng::seed_from_u64(100 + seed);
            let mut map = support::random_map(&mut rng, 4 + (seed as usize % 2), 4, 0.25);
            map.planner.waypoints = m;
            map.objective.smoothness = Smoothness::Turn;
            map.objective.k = [0.0, 0.5, 0.8][seed as usize % 3];
            let (bf, bf_feasible) = support::brute_force(&map, None);
            match optimum::exact(&map).unwrap() {
                Some(opt) => {
                    assert!(bf_feasible);
                    assert!(
                        (opt.breakdown.objective - bf).abs() < 1e-9,
                        "seed {seed} m {m}: turn search {} vs brute {bf}",
                        opt.breakdown.objective
                    );
                    compared += 1;
                }
                None => assert!(!bf_feasible),
            }
        }
    }
    assert!(compared >= 10, "only {compared} maps had a feasible path");
}
