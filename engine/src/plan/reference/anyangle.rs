//! Any-angle, the second reference of the model contract's section 10,
//! "References where the exact search cannot run": short paths whose
//! segments run at any angle between cell centres, where a segment is
//! allowed exactly when the model's own geometry says it crosses no
//! obstacle and comes no closer than k to any ([`Sight`]). A path of allowed segments is feasible and its
//! safety term is 0, so its objective is its length and smoothness alone.
//!
//! [`plan`] runs two searches on the grid of moves and keeps the shorter
//! result:
//!
//! - Lazy Theta* (`theta`), which finds most shortcuts itself;
//! - A* on the same moves with its path string-pulled: from each point
//!   the path goes straight to the farthest later cell of the grid path it
//!   can see. Each shortcut replaces a stretch of allowed moves by one
//!   allowed segment, never longer (triangle inequality).
//!
//! Both paths are string-pulled once more over their own points, and the
//! shorter is then tightened: each turning point moves to a neighbouring
//! cell while that shortens the path and keeps its segments allowed
//! (`tighten`), which closes most of the gap a search tree leaves to the
//! optimum. Every step only shortens the path. What that guarantees:
//!
//! - With k <= 0.5 (the default, and every imported map's) the grid is the
//!   benchmark's own ([`crate::reference::astar`]): each of its moves is allowed (a
//!   straight move keeps 0.5 from every obstacle, a diagonal one without
//!   corner cutting sqrt 0.5). So the any-angle path is never longer than
//!   the A* path but for rounding of the sums, and it exists exactly when an
//!   A* path does if k > 0 (an allowed segment passes only free cells, and
//!   through a grid corner only where both cells beside it are free, since
//!   touching an obstacle is closer than k). With k = 0 a segment may pass
//!   between two obstacles that meet at a corner, which no grid move does:
//!   the planner may then miss a path that [`optimal`] finds.
//! - With k > 0.5 not every benchmark move is allowed, and the grid keeps
//!   only the moves that are. The path is then never longer than the
//!   shortest path of allowed moves; a problem that only longer segments
//!   can solve (a diagonal through a gap that no move of the grid keeps
//!   clear) gets no path, where [`optimal`] may find one.
//!
//! [`optimal`] is the exact minimum over all paths through free centres,
//! for maps of a few thousand cells (see `visibility`).

mod sight;
mod theta;
mod visibility;

pub use sight::Sight;
pub use visibility::TooLarge;

use crate::geometry::Point;
use crate::map::Map;
use crate::reference::astar;
use crate::reference::{Grid, ReferencePath, centres};

/// The planner's path on `map` from its start to its target, with
/// k = `map.objective.k`, or None when it finds none (see the module doc
/// for when that is exactly when no path exists).
pub fn plan(map: &Map) -> Option<ReferencePath> {
    let grid = Grid::of(map);
    let sight = Sight::new(map);
    plan_on(map, &grid, &sight, None)
}

/// [`plan`] for a caller that has the map's A* path already (what
/// [`astar::plan`] returned for this map): with k <= 0.5 the planner's own
/// A* search would find that path's length again, so it takes the path
/// instead, and `expanded` counts only Theta*'s expansions. With k > 0.5,
/// or a path that does not run from the map's start to its target, it
/// searches as [`plan`] does.
pub fn plan_after_astar(map: &Map, astar: &ReferencePath) -> Option<ReferencePath> {
    let grid = Grid::of(map);
    let sight = Sight::new(map);
    plan_on(map, &grid, &sight, Some(astar))
}

/// The exact shortest any-angle path over free cell centres on `map` (k =
/// `map.objective.k`), or Ok(None) when there is none. [`plan`]'s length
/// bounds the search; it refuses to run when more than `limit` free
/// centres could lie on a path no longer than that.
pub fn optimal(map: &Map, limit: usize) -> Result<Option<ReferencePath>, TooLarge> {
    let grid = Grid::of(map);
    let sight = Sight::new(map);
    let (s, t) = (grid.index(map.start), grid.index(map.target));
    if !grid.is_free(s) || !grid.is_free(t) {
        return Ok(None);
    }
    let planned = plan_on(map, &grid, &sight, None);
    let bound = planned.as_ref().map_or(f64::INFINITY, |p| p.length);
    let Some((vertices, _, expanded)) = visibility::optimal(&grid, &sight, s, t, bound, limit)?
    else {
        return Ok(None);
    };
    let vertices = pull(&grid, &sight, &vertices);
    Ok(Some(path_of(&grid, &vertices, expanded)))
}

/// The interior points of an any-angle path: its turning points, the
/// waypoints the paper's path needs to follow it (`waypoints = "auto"` adds
/// a slack to this: model section 10).
pub fn turning_points(path: &ReferencePath) -> usize {
    path.points.len().saturating_sub(2)
}

fn plan_on(
    map: &Map,
    grid: &Grid,
    sight: &Sight,
    known: Option<&ReferencePath>,
) -> Option<ReferencePath> {
    let (s, t) = (grid.index(map.start), grid.index(map.target));
    if !grid.is_free(s) || !grid.is_free(t) {
        return None;
    }
    // With k <= 0.5 every benchmark move is allowed (module doc); NaN
    // never triggers the safety term.
    let check_moves = map.objective.k > 0.5;
    // A path given by the caller is used if its points run from start to
    // target and its pulled segments are all allowed.
    let given = known
        .filter(|p| {
            !check_moves
                && p.cells.first() == Some(&map.start)
                && p.cells.last() == Some(&map.target)
        })
        .map(|p| {
            let cells: Vec<usize> = p.cells.iter().map(|&c| grid.index(c)).collect();
            pull(grid, sight, &cells)
        })
        .filter(|pulled| allowed(sight, pulled));
    let (mut best, mut expanded) = match given {
        Some(pulled) => (pulled, 0),
        None => {
            let found = astar::search(grid, s, t, |a, b| !check_moves || sight.allowed(a, b))?;
            (pull(grid, sight, &found.cells), found.expanded)
        }
    };
    // Every segment of the pulled A* path is allowed: each is a move of the
    // grid or a shortcut that was tested.
    debug_assert!(allowed(sight, &best));
    if let Some((vertices, theta_expanded)) = theta::lazy_theta(grid, sight, check_moves, s, t) {
        expanded += theta_expanded;
        let vertices = pull(grid, sight, &vertices);
        let (a, b) = (length(grid, &vertices), length(grid, &best));
        // Theta* skips the test along straight runs (`theta`): its path
        // is taken only if the exact rule allows every segment.
        if (a < b || (a == b && vertices.len() < best.len())) && allowed(sight, &vertices) {
            best = vertices;
        }
    }
    let best = tighten(grid, sight, best);
    Some(path_of(grid, &best, expanded))
}

/// The most passes [`tighten`] makes.
const TIGHTEN_PASSES: usize = 16;

/// A local improvement of a path of allowed segments: each turning point
/// moves to the neighbouring free cell (of the 8 around it) that shortens its two
/// segments most while both stay allowed, pass after pass until none
/// moves; then the path is pulled again. Each step shortens the path, so
/// it is never longer than it was, and every segment stays allowed. It
/// closes much of the gap a search tree leaves (Theta* can only turn at
/// cells its parents reached) at the cost of a few tests per point.
fn tighten(grid: &Grid, sight: &Sight, mut path: Vec<usize>) -> Vec<usize> {
    let d = |a: usize, b: usize| theta::distance(grid, a, b);
    let w = grid.width;
    // Only a point next to one that moved can move in the next pass.
    let mut dirty = vec![true; path.len()];
    for _ in 0..TIGHTEN_PASSES {
        let mut moved = false;
        let mut next = vec![false; path.len()];
        for i in 1..path.len().saturating_sub(1) {
            if !dirty[i] {
                continue;
            }
            let (a, v, b) = (path[i - 1], path[i], path[i + 1]);
            let here = d(a, v) + d(v, b);
            let (c, r) = (v % w, v / w);
            // The shorter neighbours, shortest first: the first whose two
            // segments are allowed is the best, and most tests are saved.
            let mut shorter: Vec<(f64, usize)> = (0..9usize)
                .filter(|&j| j != 4)
                .filter_map(|j| {
                    let col = (c + j % 3).checked_sub(1)?;
                    let row = (r + j / 3).checked_sub(1)?;
                    (col < w && row < grid.height).then_some(row * w + col)
                })
                .filter(|&u| grid.is_free(u))
                .map(|u| (d(a, u) + d(u, b), u))
                .filter(|&(l, _)| l < here)
                .collect();
            shorter.sort_by(|x, y| x.0.total_cmp(&y.0));
            if let Some(&(_, u)) = shorter
                .iter()
                .find(|&&(_, u)| sight.allowed(a, u) && sight.allowed(u, b))
            {
                path[i] = u;
                moved = true;
                next[i - 1..=i + 1].iter_mut().for_each(|d| *d = true);
            }
        }
        if !moved {
            break;
        }
        dirty = next;
    }
    pull(grid, sight, &path)
}

/// True if every segment of the path through `vertices` is allowed.
fn allowed(sight: &Sight, vertices: &[usize]) -> bool {
    vertices.windows(2).all(|w| sight.allowed(w[0], w[1]))
}

/// The path through `vertices` (cell indices) as a reference path.
fn path_of(grid: &Grid, vertices: &[usize], expanded: usize) -> ReferencePath {
    ReferencePath {
        points: centres(grid, vertices),
        cells: vertices.iter().map(|&c| grid.cell(c)).collect(),
        length: length(grid, vertices),
        expanded,
    }
}

/// The length of the path through the centres of `vertices`, summed in
/// order as the objective sums its segments.
fn length(grid: &Grid, vertices: &[usize]) -> f64 {
    let points: Vec<Point> = vertices.iter().map(|&c| grid.centre(c)).collect();
    points.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

/// String pulling, twice over (the second pass over the first's points):
/// from each kept point, go straight to the farthest point of `path`
/// after it that one allowed segment reaches (greedily: the first point
/// that cannot be seen ends the stretch). Each segment of `path` must be
/// allowed; then so is each of the result, which is never longer, and keeps
/// the first and last point.
///
/// A point that continues the current segment in a straight line is
/// first taken without a test: the longer segment is the tested one and an
/// allowed one, so allowed in exact arithmetic, and a corridor is not
/// walked again from its start at every cell. The result is then checked
/// with the exact rule, and pulled again testing every point where that
/// fails (rounding could, in principle, tell the longer segment apart).
fn pull(grid: &Grid, sight: &Sight, path: &[usize]) -> Vec<usize> {
    let fast = pull_once(grid, sight, &pull_once(grid, sight, path, true), true);
    if allowed(sight, &fast) {
        return fast;
    }
    pull_once(grid, sight, &pull_once(grid, sight, path, false), false)
}

/// One pass of [`pull`]; with `trust_straight`, straight continuations are
/// not tested.
fn pull_once(grid: &Grid, sight: &Sight, path: &[usize], trust_straight: bool) -> Vec<usize> {
    let Some((&first, rest)) = path.split_first() else {
        return Vec::new();
    };
    let mut out = vec![first];
    for (j, &next) in rest.iter().enumerate() {
        // `path[j]` is the point before `next`.
        let (anchor, before) = (out[out.len() - 1], path[j]);
        if before == anchor || (trust_straight && grid.continues(anchor, before, next)) {
            continue;
        }
        if !sight.allowed(anchor, next) {
            out.push(before);
        }
    }
    if rest.last().is_some_and(|&last| out[out.len() - 1] != last) {
        out.push(path[path.len() - 1]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Cell;

    #[test]
    fn an_open_map_is_one_segment() {
        let map = Map::new(20, 9).unwrap();
        let path = plan(&map).unwrap();
        assert_eq!(path.points.len(), 2);
        assert_eq!(turning_points(&path), 0);
        assert!((path.length - (19.0f64.powi(2) + 64.0).sqrt()).abs() < 1e-12);
        let best = optimal(&map, 1000).unwrap().unwrap();
        assert_eq!(best.points, path.points);
    }

    #[test]
    fn a_wall_is_passed_at_its_end() {
        // A wall across most of the map; the path goes past its top end.
        let mut map = Map::new(12, 10).unwrap();
        for row in 0..8 {
            map.set_obstacle(Cell::new(6, row), true);
        }
        map.start = Cell::new(0, 0);
        map.target = Cell::new(11, 0);
        let a = astar::plan(&map).unwrap();
        let path = plan(&map).unwrap();
        assert!(path.length < a.length - 1.0);
        assert!(turning_points(&path) >= 1);
        let sight = Sight::new(&map);
        let grid = Grid::of(&map);
        let idx: Vec<usize> = path.cells.iter().map(|&c| grid.index(c)).collect();
        assert!(idx.windows(2).all(|w| sight.allowed(w[0], w[1])));
        let best = optimal(&map, 1000).unwrap().unwrap();
        assert!(best.length <= path.length + 1e-9);
        assert!(matches!(
            optimal(&map, 10),
            Err(TooLarge { candidates, limit: 10 }) if candidates > 10
        ));
    }

    #[test]
    fn pulling_keeps_the_ends_and_cuts_corners() {
        let map = Map::new(6, 6).unwrap();
        let (grid, sight) = (Grid::of(&map), Sight::new(&map));
        // Right along the bottom, then up the right side: one diagonal.
        let path = [0, 1, 2, 3, 4, 5, 11, 17, 23];
        assert_eq!(pull(&grid, &sight, &path), vec![0, 23]);
        assert_eq!(pull(&grid, &sight, &[7]), vec![7]);
        assert!(pull(&grid, &sight, &[]).is_empty());
        for trust in [false, true] {
            assert_eq!(pull_once(&grid, &sight, &path, trust), vec![0, 23]);
        }
    }
}
