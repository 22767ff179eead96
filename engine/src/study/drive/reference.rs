//! A reference planner (A*, any-angle) driving: it searches between cell
//! centres, so it replans from the cell holding the robot (the one rule,
//! `Map::cell_of_point`), and the plan is the robot's point, then the
//! reference's path from that cell's centre to the target (docs/model.md,
//! drives). When the robot stands at the centre the two first points are
//! one; off the centre the plan's first segment leads back to it, inside
//! the robot's free cell.

use std::time::{Duration, Instant};

use crate::geometry::Point;
use crate::map::Map;
use crate::objective::{Breakdown, Evaluator};
use crate::reference::{self, ReferencePlanner};

/// `planner`'s plan on `world` from `robot`, scored by `ev` (an evaluator
/// of `world`), and the search's time; no points when the reference finds
/// no path.
pub(super) fn replan(
    world: &Map,
    robot: Point,
    planner: ReferencePlanner,
    ev: &mut Evaluator,
) -> (Option<Vec<Point>>, Breakdown, Duration) {
    let cell = world.cell_of_point(&robot);
    let target = world.center(world.target);
    // A drive keeps the robot's cell as its world's start; a copy only
    // when it does not.
    let moved;
    let from = if world.start == cell {
        world
    } else {
        let mut m = world.clone();
        m.start = cell;
        moved = m;
        &moved
    };
    let began = Instant::now();
    let found = if cell == world.target {
        Some(vec![target])
    } else {
        planner.plan(from).map(|p| p.points)
    };
    let time = began.elapsed();
    let Some(path) = found else {
        return (None, reference::no_path(), time);
    };
    let mut points = Vec::with_capacity(path.len() + 1);
    for p in std::iter::once(robot).chain(path) {
        if points.last() != Some(&p) {
            points.push(p);
        }
    }
    if points.len() == 1 {
        points.push(target);
    }
    let breakdown = ev.breakdown_of_points(points.clone());
    (Some(points), breakdown, time)
}
