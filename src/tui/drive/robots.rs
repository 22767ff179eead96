//! The robots of the panes (docs/model.md, drives): one drive a solver on
//! the open map, and the exact planner's drive as a reference where the
//! exact search is defined, all stepped together a tick at a time. Edits of
//! the map during a drive reach every drive's world as a change at its next
//! tick.

use std::sync::Arc;

use evopath_engine::drive::{Drive, End, Method};
use evopath_engine::map::Map;
use evopath_engine::solver::{Algorithm, RunConfig};

use super::super::occupancy::Occupancy;
use super::SPEEDS;

/// The three drives of the panes (PS, GA, PSO), the exact planner's drive
/// as a reference (where the exact search is defined), and how they play.
#[derive(Clone, Debug)]
pub struct Robots {
    drives: Vec<Drive>,
    /// The obstacles of each drive's world at every zoom, made when the
    /// worlds change (in the drive lane after a tick).
    overviews: Vec<Arc<Occupancy>>,
    /// Ticks run so far (a drive that has ended stops counting its own).
    pub ticks: u32,
    pub playing: bool,
    /// An index into [`SPEEDS`].
    pub speed: usize,
    /// A tick is being computed by the worker.
    pub stepping: bool,
    /// The map as the drives have it: the one they started on, with the
    /// edits made since.
    base: Map,
    seed: u64,
}

/// What [`Robots::follow`] did with a changed map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Follow {
    /// Nothing the drives see changed.
    Same,
    /// Obstacles were edited; false if one was refused on a robot or a
    /// target.
    Edited(bool),
    /// Something other than obstacles changed (size, start, target,
    /// settings, seed): the drives start again at tick 0.
    Restarted,
}

impl Robots {
    /// Drives of PS, GA and PSO on `map` at tick 0 (paused), and of the
    /// exact planner where it is defined (cell mode, small enough maps).
    pub fn new(map: &Map, seed: u64, speed: usize) -> Robots {
        let drives = Algorithm::ALL
            .iter()
            .map(|a| Method::Solver(*a))
            .chain([Method::Exact])
            .filter_map(|m| Drive::new(map, m, RunConfig::seeded(seed)).ok())
            .collect::<Vec<_>>();
        Robots {
            overviews: overviews(&drives),
            drives,
            ticks: 0,
            playing: false,
            speed: speed.min(SPEEDS.len() - 1),
            stepping: false,
            base: map.clone(),
            seed,
        }
    }

    /// The drive of `a`'s pane.
    pub fn drive(&self, a: Algorithm) -> Option<&Drive> {
        self.drives.iter().find(|d| d.method() == Method::Solver(a))
    }

    /// The exact planner's drive, where the exact search is defined.
    pub fn exact(&self) -> Option<&Drive> {
        self.drives.iter().find(|d| d.method() == Method::Exact)
    }

    pub fn drives(&self) -> &[Drive] {
        &self.drives
    }

    /// The obstacles of `a`'s world at every zoom.
    pub fn overview(&self, a: Algorithm) -> Option<&Occupancy> {
        let i = self
            .drives
            .iter()
            .position(|d| d.method() == Method::Solver(a))?;
        self.overviews.get(i).map(|o| &**o)
    }

    /// Every drive has ended.
    pub fn ended(&self) -> bool {
        self.drives.iter().all(|d| d.end().is_some())
    }

    pub fn ticks_per_second(&self) -> u32 {
        SPEEDS[self.speed.min(SPEEDS.len() - 1)]
    }

    /// One step faster (`up`) or slower; false at the end of the range.
    pub fn change_speed(&mut self, up: bool) -> bool {
        let next = if up {
            (self.speed + 1).min(SPEEDS.len() - 1)
        } else {
            self.speed.saturating_sub(1)
        };
        let changed = next != self.speed;
        self.speed = next;
        changed
    }

    /// Run one tick of every drive that has not ended, here.
    pub fn step(&mut self) {
        step_all(&mut self.drives);
        self.overviews = overviews(&self.drives);
        self.ticks += 1;
    }

    /// The drives, for a tick computed elsewhere ([`step_all`]); hand the
    /// answer to [`Robots::stepped`].
    pub fn detach(&mut self) -> Vec<Drive> {
        self.stepping = true;
        self.drives.clone()
    }

    /// The tick computed elsewhere, with its worlds' [`overviews`]; what
    /// it did to the world, in words ([`world_news`]).
    pub fn stepped(
        &mut self,
        drives: Vec<Drive>,
        overviews: Vec<Arc<Occupancy>>,
    ) -> Option<String> {
        self.stepping = false;
        let news = world_news(self.ticks, &self.drives, &drives);
        self.drives = drives;
        self.overviews = overviews;
        self.ticks += 1;
        news
    }

    /// The last tick run, as docs/model.md and `drive --json` number ticks
    /// (0, 1, 2, ...: the world changes, the replan, the move); none
    /// before tick 0 has run.
    pub fn last_tick(&self) -> Option<u32> {
        self.ticks.checked_sub(1)
    }

    /// The drive's clock in words: "tick 10", or "start" before tick 0.
    pub fn clock(&self) -> String {
        match self.last_tick() {
            Some(t) => format!("tick {t}"),
            None => "start".into(),
        }
    }

    /// Follow the open map after a change: obstacle edits go to every
    /// drive's world (a world change at its next tick); any other change
    /// starts the drives again at tick 0 on the new map.
    pub fn follow(&mut self, map: &Map, seed: u64) -> Follow {
        if *map == self.base && seed == self.seed {
            return Follow::Same;
        }
        let mut obstacles_only = self.base.clone();
        let changed: Vec<_> = (0..map.cells())
            .map(|i| map.cell_at(i))
            .filter(|c| {
                map.width() == self.base.width()
                    && map.height() == self.base.height()
                    && map.is_obstacle(*c) != self.base.is_obstacle(*c)
            })
            .collect();
        for c in &changed {
            obstacles_only.set_obstacle(*c, map.is_obstacle(*c));
        }
        let restart = seed != self.seed || obstacles_only != *map || self.ticks == 0;
        self.stepping = false;
        if restart {
            let (playing, speed) = (self.playing && self.ticks == 0, self.speed);
            *self = Robots::new(map, seed, speed);
            self.playing = playing;
            return Follow::Restarted;
        }
        let mut all = true;
        for d in &mut self.drives {
            let mut world = d.world().clone();
            for c in &changed {
                world.set_obstacle(*c, map.is_obstacle(*c));
            }
            all &= d.edit_obstacles(&world);
        }
        self.overviews = overviews(&self.drives);
        self.base = map.clone();
        Follow::Edited(all)
    }

    /// One line on how the drives stand, for the status line once they end.
    pub fn summary(&self) -> String {
        let parts: Vec<String> = self
            .drives
            .iter()
            .map(|d| format!("{} {}", method_name(d), state(d)))
            .collect();
        parts.join(", ")
    }
}

/// The obstacles of each drive's world at every zoom (a world the same as
/// the one before shares its pyramid).
pub fn overviews(drives: &[Drive]) -> Vec<Arc<Occupancy>> {
    let mut out: Vec<Arc<Occupancy>> = Vec::with_capacity(drives.len());
    for (i, d) in drives.iter().enumerate() {
        let same = i
            .checked_sub(1)
            .and_then(|p| drives.get(p))
            .filter(|p| p.world() == d.world());
        match (same, out.last()) {
            (Some(_), Some(last)) => out.push(last.clone()),
            _ => out.push(Arc::new(Occupancy::of(d.world()))),
        }
    }
    out
}

/// What tick `t` did to the world of the first drive (PS's, which the
/// status line reads): "tick 10: 62, 72 moved to 58, 68", cells that
/// became obstacles or free; and changes that had to wait, naming the
/// drives whose world held them back. None when nothing happened.
pub fn world_news(t: u32, before: &[Drive], after: &[Drive]) -> Option<String> {
    let (Some(old), Some(new)) = (before.first(), after.first()) else {
        return None;
    };
    let (old, new) = (old.world(), new.world());
    let numbers = |cells: Vec<usize>| {
        let words: Vec<String> = cells.iter().map(usize::to_string).collect();
        words.join(", ")
    };
    let differ = |now: bool| -> Vec<usize> {
        let mut cells: Vec<usize> = (0..new.cells())
            .map(|i| new.cell_at(i))
            .filter(|c| new.is_obstacle(*c) == now && old.is_obstacle(*c) != now)
            .map(|c| new.number(c))
            .collect();
        cells.sort_unstable();
        cells
    };
    let (freed, taken) = (differ(false), differ(true));
    let mut parts = Vec::new();
    match (freed.is_empty(), taken.is_empty()) {
        (false, false) => parts.push(format!("{} moved to {}", numbers(freed), numbers(taken))),
        (true, false) => parts.push(format!("{} became obstacles", numbers(taken))),
        (false, true) => parts.push(format!("{} became free", numbers(freed))),
        (true, true) => {}
    }
    let held: Vec<String> = after
        .iter()
        .filter(|d| d.end().is_none() || d.tick() == t + 1)
        .filter(|d| d.held_back() > 0)
        .map(method_name)
        .collect();
    if !held.is_empty() {
        parts.push(format!(
            "a move waits in the world of {}: its cells are not free (a robot, the target or an obstacle is in the way)",
            held.join(", ")
        ));
    }
    (!parts.is_empty()).then(|| format!("tick {t}: {}", parts.join("; ")))
}

/// A drive's planner as the tables name it: PS, GA, PSO, exact.
fn method_name(d: &Drive) -> String {
    match d.method() {
        Method::Exact => "exact".into(),
        m => m.name().to_uppercase(),
    }
}

/// Run one tick of every drive that has not ended.
pub fn step_all(drives: &mut [Drive]) {
    for d in drives {
        d.step();
    }
}

/// Where a drive stands: "arrived at tick N", "blocked: waiting", ...
pub fn state(d: &Drive) -> String {
    match d.end() {
        Some(End::Arrived) => format!("arrived at tick {}", d.tick().saturating_sub(1)),
        Some(End::MaxTicks) => format!("stopped at {} ticks", d.tick()),
        Some(e) => e.name().to_string(),
        None if d.waiting() => "blocked: waiting".into(),
        None if d.tick() == 0 => "at the start".into(),
        None => "driving".into(),
    }
}

/// [`state`] in a word or two, for a narrow pane.
pub fn short_state(d: &Drive) -> String {
    match d.end() {
        Some(End::Arrived) => format!("arrived {}", d.tick().saturating_sub(1)),
        Some(End::MaxTicks) => "stopped".into(),
        Some(e) => e.name().to_string(),
        None if d.waiting() => "waiting".into(),
        None => format!("tick {}", d.tick()),
    }
}

#[cfg(test)]
mod tests {
    use super::super::DEFAULT_SPEED;
    use super::*;

    #[test]
    fn edits_reach_every_drive_and_other_changes_restart() {
        let map = Map::builtin("patrol").expect("built-in");
        let mut d = Robots::new(&map, 1, DEFAULT_SPEED);
        assert_eq!(d.drives().len(), 4, "PS, GA, PSO and the exact planner");
        assert!(d.exact().is_some());
        let mut continuous = map.clone();
        continuous.planner.mode = evopath_engine::map::Mode::Continuous;
        let c = Robots::new(&continuous, 1, DEFAULT_SPEED);
        assert_eq!(c.drives().len(), 3, "no exact planner in continuous mode");
        d.step();
        d.step();
        let mut edited = map.clone();
        let c = edited.cell_at(55);
        assert!(!edited.is_obstacle(c));
        edited.set_obstacle(c, true);
        assert_eq!(d.follow(&edited, 1), Follow::Edited(true));
        assert!(d.drives().iter().all(|x| x.world().is_obstacle(c)));
        assert_eq!(d.ticks, 2);
        assert_eq!(d.follow(&edited, 1), Follow::Same);
        assert_eq!(d.follow(&edited, 2), Follow::Restarted);
        assert_eq!(d.ticks, 0);
    }

    #[test]
    fn speed_stays_in_range() {
        let mut d = Robots::new(&Map::initial(), 1, 0);
        assert!(!d.change_speed(false));
        for _ in 0..20 {
            d.change_speed(true);
        }
        assert_eq!(d.ticks_per_second(), *SPEEDS.last().unwrap_or(&0));
    }
}
