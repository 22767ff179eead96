//! Drives (docs/model.md, drives): a robot moves along its plan in ticks
//! while obstacles move, and replans from wherever it is. The dynamic
//! environment of the paper ("re-planning and updating are expected in a
//! short time (such as every iteration)", section I), as a step-wise,
//! deterministic simulation over any of the planners.
//!
//! The file is longer than most (about 650 lines) for a reason: the drive's
//! state and its tick are one state machine (the robot's move, the world's
//! events and movers, the rule for replanning and for taking a plan), and
//! a tick reads in order from top to bottom here. Its report is in
//! `drive/report.rs`, the references' replanning in `drive/reference.rs`.

use std::sync::Arc;

use std::time::Instant;

use serde::Serialize;

mod reference;
mod report;
use report::option_finite;
pub use report::{DriveReport, Drives, describe, run_all};

use crate::geometry::{self, Point, Square};
use crate::map::{Cell, Change, Map, Replan};
use crate::objective::{Evaluator, Segments};
use crate::optimum::{self, OptimumError};
use crate::planning;
use crate::solver::{NoObserver, RunConfig, Stop};

/// What plans a drive: one of the paper's solvers, the exact optimum
/// (cell mode) as the reference, or a reference planner (A*, any-angle)
/// from the cell holding the robot (docs/model.md, drives).
pub use crate::method::Method;

/// Why a drive cannot start.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DriveError {
    #[error("the exact reference cannot drive on this map: {0}")]
    Exact(#[from] OptimumError),
}

/// How a drive ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum End {
    /// The robot reached the target's centre.
    Arrived,
    /// `max_ticks` ticks ran without arriving.
    MaxTicks,
    /// The cancel flag was set.
    Cancelled,
    /// The deadline passed.
    TimeLimit,
}

impl End {
    pub fn name(self) -> &'static str {
        match self {
            End::Arrived => "arrived",
            End::MaxTicks => "max-ticks",
            End::Cancelled => "cancelled",
            End::TimeLimit => "time-limit",
        }
    }
}

/// One search of a drive.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Replanning {
    pub tick: u32,
    /// The rest of the current plan was blocked (always false at tick 0).
    pub blocked: bool,
    /// The new plan was taken.
    pub adopted: bool,
    /// Section 5 objective of the new plan, from the robot's position.
    pub objective: f64,
    /// Objective of the rest of the current plan (None at tick 0).
    #[serde(serialize_with = "option_finite")]
    pub current: Option<f64>,
    pub feasible: bool,
    /// The planner's time (not part of what is deterministic).
    pub time_ms: f64,
}

/// What happened in one tick.
#[derive(Clone, Debug, PartialEq)]
pub struct TickReport {
    pub tick: u32,
    /// An event or a mover changed the obstacles.
    pub changed: bool,
    /// The search run at this tick, if one was due.
    pub replanning: Option<Replanning>,
    /// The plan was infeasible, so the robot waited.
    pub waited: bool,
    /// Where the robot is after the tick.
    pub robot: Point,
    pub arrived: bool,
}

/// A mover's block at the current tick.
#[derive(Clone, Debug)]
struct MoverState {
    cells: Vec<Cell>,
    /// Moves made so far (the index of the next offset).
    moves: usize,
}

/// A drive in progress: call [`Drive::step`] for each tick.
#[derive(Clone, Debug)]
pub struct Drive {
    method: Method,
    /// The drive's seed, deadline and cancel flag (each replan runs with
    /// them, its seed mixed with the tick).
    config: RunConfig,
    world: Map,
    ev: Evaluator,
    /// Recent segment geometries, reused when a block returns to where it
    /// was (a patrol revisits the same few obstacle sets).
    geometries: Vec<Arc<Segments>>,
    movers: Vec<MoverState>,
    /// Indices of events whose tick has come and that have not applied.
    pending: Vec<usize>,
    /// Index of the first event not yet due.
    next_event: usize,
    /// Events in the order of their ticks (file order within a tick).
    event_order: Vec<usize>,
    tick: u32,
    robot: Point,
    plan: Vec<Point>,
    /// Index in `plan` of the next point to reach.
    next: usize,
    plan_feasible: bool,
    /// A planner has given a plan (the exact reference gives none while
    /// no feasible path exists).
    has_plan: bool,
    previous: Option<Vec<Point>>,
    travelled: Vec<Point>,
    length: f64,
    replannings: Vec<Replanning>,
    blocked_ticks: u32,
    first_blocked: Option<u32>,
    clearance: f64,
    end: Option<End>,
    /// The obstacles were edited between ticks: the next tick counts it as
    /// a change of the world.
    edited: bool,
    /// Changes of the last tick that had to wait (an event or a mover's
    /// move onto the robot's cell, the target or another obstacle).
    held_back: usize,
}

/// Geometries kept for reuse by one drive, on maps of at most
/// [`GEOMETRIES_KEPT_CELLS`] cells (a table there is at most 2 MB); larger
/// maps keep only the current one.
const GEOMETRIES_KEPT: usize = 8;
const GEOMETRIES_KEPT_CELLS: usize = 256;

/// The seed of the replan at tick `t`: the drive's seed at tick 0 (so the
/// first plan is the plan of `run` with that seed), mixed with t after.
pub fn tick_seed(seed: u64, t: u32) -> u64 {
    if t == 0 {
        return seed;
    }
    // splitmix64 of (seed, t): nearby ticks get unrelated streams.
    let mut z = seed ^ u64::from(t).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Drive {
    /// A drive on `map` with its `[drive]` settings, movers and events,
    /// planned by `method` with the randomness of `config.seed`, ending at
    /// its deadline or when its cancel flag is set (at the next tick, and
    /// within a solver iteration). Nothing runs until the first
    /// [`Drive::step`].
    pub fn new(map: &Map, method: Method, config: RunConfig) -> Result<Drive, DriveError> {
        if method == Method::Exact {
            optimum::defined_for(map)?;
        }
        let world = map.clone();
        let ev = Evaluator::new(&world);
        let robot = world.center(world.start);
        let mut event_order: Vec<usize> = (0..world.events.len()).collect();
        event_order.sort_by_key(|&i| world.events[i].drive_tick(&world.drive));
        Ok(Drive {
            method,
            config,
            geometries: vec![ev.segments().clone()],
            ev,
            movers: world
                .movers
                .iter()
                .map(|m| MoverState {
                    cells: m.cells.clone(),
                    moves: 0,
                })
                .collect(),
            pending: Vec::new(),
            next_event: 0,
            event_order,
            tick: 0,
            robot,
            // Before the first plan: the straight line, not to be followed.
            plan: vec![robot, world.center(world.target)],
            next: 1,
            plan_feasible: false,
            has_plan: false,
            previous: None,
            travelled: vec![robot],
            length: 0.0,
            replannings: Vec::new(),
            blocked_ticks: 0,
            first_blocked: None,
            clearance: f64::INFINITY,
            end: None,
            edited: false,
            held_back: 0,
            world,
        })
    }

    pub fn method(&self) -> Method {
        self.method
    }

    /// The next tick to run (the number of ticks run so far).
    pub fn tick(&self) -> u32 {
        self.tick
    }

    /// The map at the current tick: obstacles moved by events and movers.
    pub fn world(&self) -> &Map {
        &self.world
    }

    pub fn robot(&self) -> Point {
        self.robot
    }

    /// The current plan: the robot's position when it was made, its
    /// waypoints, the target.
    pub fn plan(&self) -> &[Point] {
        &self.plan
    }

    /// The rest of the current plan: the robot's position, the waypoints
    /// not yet passed, the target.
    pub fn rest(&self) -> Vec<Point> {
        let mut pts = vec![self.robot];
        pts.extend_from_slice(&self.plan[self.next.min(self.plan.len())..]);
        pts
    }

    /// The plan before the current one.
    pub fn previous_plan(&self) -> Option<&[Point]> {
        self.previous.as_deref()
    }

    /// Every point the robot has been at the end of a tick or passed as a
    /// waypoint, from the start.
    pub fn travelled(&self) -> &[Point] {
        &self.travelled
    }

    /// Every search so far.
    pub fn replannings(&self) -> &[Replanning] {
        &self.replannings
    }

    /// Ticks the robot waited because its plan was infeasible.
    pub fn blocked_ticks(&self) -> u32 {
        self.blocked_ticks
    }

    /// Length of the path travelled so far.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The robot waited in the last tick: its plan is infeasible.
    pub fn waiting(&self) -> bool {
        self.tick > 0 && !self.plan_feasible
    }

    /// How many changes of the world due in the last tick had to wait (an
    /// event or a mover's move onto the robot's cell, the target or an
    /// obstacle); they are tried again at the next due tick.
    pub fn held_back(&self) -> usize {
        self.held_back
    }

    /// How the drive ended, once it has.
    pub fn end(&self) -> Option<End> {
        self.end
    }

    /// Take the obstacles of `edited` (a map of the same size) between
    /// ticks, as an edit during a drive: the next tick counts it as a change
    /// of the world, so the rest of the plan is checked and replanned per
    /// the policy. The cell holding the robot and the target stay free
    /// (nothing is put on the robot); false if that refused an obstacle of
    /// `edited`, or if the sizes differ (then nothing changes).
    pub fn edit_obstacles(&mut self, edited: &Map) -> bool {
        if (edited.width(), edited.height()) != (self.world.width(), self.world.height()) {
            return false;
        }
        let robot = self.robot_cell();
        let mut all = true;
        for i in 0..self.world.cells() {
            let c = self.world.cell_at(i);
            let want = edited.is_obstacle(c);
            if want && (c == robot || c == self.world.target) {
                all = false;
                continue;
            }
            if want != self.world.is_obstacle(c) {
                // The robot's cell stands in for the start (see
                // `change_world`); it is never made an obstacle here.
                let start = std::mem::replace(&mut self.world.start, robot);
                self.world.set_obstacle(c, want);
                self.world.start = start;
                self.edited = true;
            }
        }
        if self.edited {
            self.refresh_geometry();
        }
        all
    }

    /// The cells of each mover's block at the current tick.
    pub fn mover_cells(&self) -> impl Iterator<Item = &[Cell]> {
        self.movers.iter().map(|m| m.cells.as_slice())
    }

    /// The cell holding the robot (the one rule, `geometry::cell_of`).
    fn robot_cell(&self) -> Cell {
        self.world.cell_of_point(&self.robot)
    }

    /// Run one tick: the world changes, a replan if due, the move
    /// (docs/model.md, drives). None once the drive has ended.
    pub fn step(&mut self) -> Option<TickReport> {
        if self.end.is_some() {
            return None;
        }
        if self.config.cancelled() {
            self.end = Some(End::Cancelled);
            return None;
        }
        if self.config.deadline.is_some_and(|d| Instant::now() >= d) {
            self.end = Some(End::TimeLimit);
            return None;
        }
        if self.tick >= self.world.drive.max_ticks {
            self.end = Some(End::MaxTicks);
            return None;
        }
        let t = self.tick;
        let changed = self.change_world(t) | std::mem::take(&mut self.edited);
        if changed {
            self.refresh_geometry();
        }
        let rest = self.rest();
        let blocked = t > 0 && !(self.has_plan && self.feasible(&rest));
        if t > 0 {
            // A blocked plan that the world clears again is followed again.
            self.plan_feasible = !blocked;
        }
        if blocked && self.first_blocked.is_none() {
            self.first_blocked = Some(t);
        }
        let due = match self.world.drive.replan {
            _ if t == 0 || blocked => true,
            Replan::Blocked => false,
            Replan::Every => true,
            Replan::Ticks(n) => t.is_multiple_of(n),
        };
        let replanning = if due {
            let r = self.replan(t, blocked, &rest);
            if self.end.is_some() {
                return None;
            }
            Some(r)
        } else {
            None
        };
        let waited = !self.plan_feasible;
        if waited {
            self.blocked_ticks += 1;
            let here = self.robot;
            self.note_clearance(&here, &here);
        } else {
            self.advance();
        }
        let arrived = self.next >= self.plan.len();
        self.tick += 1;
        if arrived {
            self.end = Some(End::Arrived);
        }
        Some(TickReport {
            tick: t,
            changed,
            replanning,
            waited,
            robot: self.robot,
            arrived,
        })
    }

    /// Step 1 of a tick: the events due, then the movers due, in file
    /// order. A change that would put an obstacle off the grid, onto
    /// another obstacle (movers), the target or the robot's cell waits and
    /// is tried again at the next due tick. True if the obstacles changed.
    fn change_world(&mut self, t: u32) -> bool {
        let mut changed = false;
        self.held_back = 0;
        // The robot's cell stands in for the start: `Map::apply` keeps
        // obstacles off start and target.
        self.world.start = self.robot_cell();
        while let Some(&i) = self.event_order.get(self.next_event) {
            if self.world.events[i].drive_tick(&self.world.drive) > u64::from(t) {
                break;
            }
            self.pending.push(i);
            self.next_event += 1;
        }
        self.pending.sort_unstable();
        let pending = std::mem::take(&mut self.pending);
        for i in pending {
            let change = self.world.events[i].change.clone();
            if self.world.apply(&change).is_ok() {
                changed = true;
            } else {
                self.pending.push(i);
            }
        }
        for k in 0..self.movers.len() {
            let spec = &self.world.movers[k];
            if !spec.due(t) {
                continue;
            }
            let Some((dx, dy)) = spec.offset(self.movers[k].moves) else {
                continue;
            };
            let from = self.movers[k].cells.clone();
            let to: Option<Vec<Cell>> = from
                .iter()
                .map(|c| {
                    let col = usize::try_from(c.col as i64 + i64::from(dx)).ok()?;
                    let row = usize::try_from(c.row as i64 + i64::from(dy)).ok()?;
                    let cell = Cell::new(col, row);
                    let ok = self.world.contains(cell)
                        && (!self.world.is_obstacle(cell) || from.contains(&cell));
                    ok.then_some(cell)
                })
                .collect();
            let Some(to) = to else {
                self.held_back += 1;
                continue;
            };
            if self
                .world
                .apply(&Change::Move {
                    from,
                    to: to.clone(),
                })
                .is_ok()
            {
                self.movers[k].cells = to;
                self.movers[k].moves += 1;
                changed |= dx != 0 || dy != 0;
            } else {
                self.held_back += 1;
            }
        }
        self.held_back += self.pending.len();
        changed
    }

    /// A new evaluator for the changed world, on a geometry seen before
    /// when there is one.
    fn refresh_geometry(&mut self) {
        let segments = match self.geometries.iter().position(|g| g.fits(&self.world)) {
            Some(i) => {
                let g = self.geometries.remove(i);
                self.geometries.push(g.clone());
                g
            }
            None => {
                let g = Segments::of(&self.world);
                let keep = if self.world.cells() <= GEOMETRIES_KEPT_CELLS {
                    GEOMETRIES_KEPT
                } else {
                    1
                };
                while self.geometries.len() >= keep {
                    self.geometries.remove(0);
                }
                self.geometries.push(g.clone());
                g
            }
        };
        self.ev = Evaluator::with_segments(&self.world, segments);
    }

    /// Section 4 feasibility of a polyline on the current world: no point
    /// inside an obstacle and no segment crossing one.
    fn feasible(&self, pts: &[Point]) -> bool {
        pts.iter().all(|p| !self.ev.inside_obstacle(p))
            && pts
                .windows(2)
                .all(|s| !self.ev.segment_info(&s[0], &s[1]).crosses)
    }

    /// The rest of the plan as a decision vector of m waypoints: the
    /// waypoints not yet passed, then the target repeated (zero-length
    /// segments add nothing, so its objective is the rest's).
    fn warm_start(&self, rest: &[Point]) -> Vec<f64> {
        let m = self.world.planner.waypoints;
        let target = self.world.center(self.world.target);
        let inner = rest.get(1..rest.len().saturating_sub(1)).unwrap_or(&[]);
        inner
            .iter()
            .copied()
            .chain(std::iter::repeat(target))
            .take(m)
            .flat_map(|p| [p.x, p.y])
            .collect()
    }

    /// Step 2 of a tick: search from the robot's position, warm-started
    /// from the rest of the plan, and take the new plan when the rest is
    /// blocked or when it is better by more than the margin.
    fn replan(&mut self, t: u32, blocked: bool, rest: &[Point]) -> Replanning {
        let current = (t > 0).then(|| self.ev.breakdown_of_points(rest.to_vec()).objective);
        let world = &self.world;
        let (points, objective, feasible, time) = match self.method {
            Method::Solver(algorithm) => {
                let options = self.config.for_run(
                    tick_seed(self.config.seed, t),
                    (t > 0).then(|| self.warm_start(rest)),
                );
                let run = planning::plan_from(
                    &mut self.ev,
                    world,
                    self.robot,
                    algorithm,
                    &options,
                    &mut NoObserver,
                );
                match run.stop {
                    Stop::Cancelled => self.end = Some(End::Cancelled),
                    Stop::TimeLimit => self.end = Some(End::TimeLimit),
                    _ => {}
                }
                let b = run.breakdown;
                (Some(b.points), b.objective, b.feasible, run.elapsed)
            }
            Method::Exact => {
                let began = Instant::now();
                let found = optimum::exact_from(
                    world,
                    self.ev.segments().clone(),
                    self.robot,
                    &self.config,
                );
                let time = began.elapsed();
                match found {
                    Ok(Some(opt)) => {
                        let b = opt.breakdown;
                        (Some(b.points), b.objective, b.feasible, time)
                    }
                    Ok(None) => (None, f64::INFINITY, false, time),
                    Err(e) => {
                        self.end = Some(match e {
                            OptimumError::Cancelled => End::Cancelled,
                            _ => End::TimeLimit,
                        });
                        (None, f64::INFINITY, false, time)
                    }
                }
            }
            Method::Reference(planner) => {
                let (points, b, time) = reference::replan(world, self.robot, planner, &mut self.ev);
                (points, b.objective, b.feasible, time)
            }
        };
        let margin = self.world.drive.margin;
        let better = |cur: f64| cur - objective > margin * cur.abs();
        let adopted = points.is_some() && (t == 0 || blocked || current.is_some_and(better));
        if adopted && let Some(points) = points {
            let old = std::mem::replace(&mut self.plan, points);
            if t > 0 {
                self.previous = Some(old);
            }
            self.next = 1;
            self.plan_feasible = feasible;
            self.has_plan = true;
        } else if blocked {
            self.plan_feasible = false;
        }
        let r = Replanning {
            tick: t,
            blocked,
            adopted,
            objective,
            current,
            feasible,
            time_ms: time.as_secs_f64() * 1e3,
        };
        self.replannings.push(r.clone());
        r
    }

    /// Step 3 of a tick: travel `speed` along the plan, passing waypoints.
    fn advance(&mut self) {
        let mut budget = self.world.drive.speed;
        while self.next < self.plan.len() {
            let goal = self.plan[self.next];
            let from = self.robot;
            let d = (goal - from).norm();
            if d <= budget {
                budget -= d;
                self.robot = goal;
                self.next += 1;
                self.length += d;
                self.note_clearance(&from, &goal);
                if d > 0.0 {
                    self.travelled.push(goal);
                }
            } else {
                if budget <= 0.0 {
                    return;
                }
                let to = from + (goal - from) * (budget / d);
                self.robot = to;
                self.length += budget;
                self.note_clearance(&from, &to);
                self.travelled.push(to);
                return;
            }
        }
    }

    /// Fold the clearance of one piece of travel on the current world into
    /// the least clearance.
    fn note_clearance(&mut self, a: &Point, b: &Point) {
        for c in self.world.obstacles() {
            let d = geometry::segment_square_distance(a, b, &Square::cell(c.col, c.row));
            self.clearance = self.clearance.min(d);
        }
    }

    /// Run every remaining tick.
    pub fn run(&mut self) {
        while self.step().is_some() {}
    }
}
