//! The dynamic environment's changes applied to a map: one change, or the
//! events of a scenario step (docs/model.md, map files: events).

use super::{Cell, Change, Map, MapErrorKind};

impl Map {
    /// Apply one change. Fails, leaving the map as it was, if a moved or
    /// removed cell is not an obstacle, or an obstacle would land off the map
    /// or on start or target.
    ///
    /// The whole change is checked against the current state first (for a
    /// move: the lengths, then every `from`, then every `to`), then the map
    /// is changed in place: the cost is proportional to the change, not to
    /// the map. A `to` cell may be one of the `from` cells.
    pub fn apply(&mut self, change: &Change) -> Result<(), MapErrorKind> {
        let check_free_target = |c: &Cell| -> Result<(), MapErrorKind> {
            if !self.contains(*c) {
                return Err(MapErrorKind::EventCell {
                    cell: None,
                    what: "lies off the map",
                });
            }
            if *c == self.start || *c == self.target {
                return Err(MapErrorKind::EventCell {
                    cell: Some(self.number(*c)),
                    what: "is the start or the target",
                });
            }
            Ok(())
        };
        let check_obstacle = |c: &Cell| -> Result<(), MapErrorKind> {
            if !self.is_obstacle(*c) {
                return Err(MapErrorKind::EventCell {
                    cell: self.contains(*c).then(|| self.number(*c)),
                    what: "is not an obstacle",
                });
            }
            Ok(())
        };
        let (free, occupy): (&[Cell], &[Cell]) = match change {
            Change::Move { from, to } => {
                if from.len() != to.len() {
                    return Err(MapErrorKind::MoveLengths {
                        from: from.len(),
                        to: to.len(),
                    });
                }
                from.iter().try_for_each(check_obstacle)?;
                to.iter().try_for_each(check_free_target)?;
                (from, to)
            }
            Change::Add(cells) => {
                cells.iter().try_for_each(check_free_target)?;
                (&[], cells)
            }
            Change::Remove(cells) => {
                cells.iter().try_for_each(check_obstacle)?;
                (cells, &[])
            }
        };
        // Every cell is on the map now. Free first, then occupy, so a cell
        // that is both a `from` and a `to` ends up an obstacle.
        let width = self.width;
        for c in free {
            self.obstacles[c.row * width + c.col] = false;
        }
        for c in occupy {
            self.obstacles[c.row * width + c.col] = true;
        }
        Ok(())
    }

    /// Whether every event still applies, in order, to this map (what a
    /// map file needs to load): an edit can take away an obstacle an event
    /// moves, or put the start where an event adds one.
    pub fn events_apply(&self) -> bool {
        let mut sim = self.clone();
        sim.events.clear();
        self.events.iter().all(|e| sim.apply(&e.change).is_ok())
    }

    /// The last event step (0 when the map is static).
    pub fn last_step(&self) -> u32 {
        self.events.iter().map(|e| e.step).max().unwrap_or(0)
    }

    /// Apply every event of `step`, in order. Fails, leaving the map as it
    /// was, at the first change that does not apply: the changes before it
    /// are undone through a log of the cells they touched.
    pub fn apply_step(&mut self, step: u32) -> Result<(), MapErrorKind> {
        // The events are set aside while their changes alter the obstacles
        // (`apply` does not read them), so none is cloned.
        let events = std::mem::take(&mut self.events);
        let mut undo: Vec<(usize, bool)> = Vec::new();
        let mut result = Ok(());
        for e in events.iter().filter(|e| e.step == step) {
            let touched: &[&[Cell]] = match &e.change {
                Change::Move { from, to } => &[from, to],
                Change::Add(cells) | Change::Remove(cells) => &[cells],
            };
            // Old values of the cells this change may write; a failed
            // `apply` writes nothing, so logging before it is safe.
            for c in touched.iter().flat_map(|cells| cells.iter()) {
                if self.contains(*c) {
                    let i = c.row * self.width + c.col;
                    undo.push((i, self.obstacles[i]));
                }
            }
            if let Err(err) = self.apply(&e.change) {
                // Newest first, so a cell touched twice gets its oldest value.
                for &(i, old) in undo.iter().rev() {
                    self.obstacles[i] = old;
                }
                result = Err(err);
                break;
            }
        }
        self.events = events;
        result
    }
}
