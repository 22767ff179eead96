//! Mouse gestures on the grid: click, paint, erase, move a block, move the
//! start or target. A gesture is locked to the pane it started in; leaving
//! the grid pauses it and releasing off the grid ends it cleanly.

use evopath_engine::map::Cell;

use super::super::action::{Button, Hit, Pointer};
use super::super::edit;
use super::{App, Drag};

impl App {
    pub(super) fn pointer(&mut self, p: Pointer) {
        match p {
            Pointer::Down(button, at) => {
                // A drag whose release never arrived ends here.
                if self.drag.is_some() {
                    self.release(None);
                }
                if let Some(hit) = at {
                    self.press(button, hit);
                }
            }
            Pointer::Drag(_, at) => self.drag_to(self.on_drag_pane(at)),
            Pointer::Up(_, at) => {
                let cell = self.on_drag_pane(at);
                self.release(cell);
            }
        }
    }

    /// The cell under the pointer if it is in the pane the gesture began in.
    fn on_drag_pane(&self, at: Option<Hit>) -> Option<Cell> {
        let pane = match self.drag.as_ref()? {
            Drag::Paint { pane, .. }
            | Drag::Block { pane, .. }
            | Drag::Start { pane, .. }
            | Drag::Target { pane, .. } => *pane,
        };
        at.filter(|h| h.pane == pane).map(|h| h.cell)
    }

    fn press(&mut self, button: Button, Hit { pane, cell }: Hit) {
        self.cursor = cell;
        self.status = None;
        let map = &self.map;
        self.drag = Some(match button {
            Button::Left if cell == map.start => Drag::Start {
                pane,
                at: Some(cell),
            },
            Button::Left if cell == map.target => Drag::Target {
                pane,
                at: Some(cell),
            },
            Button::Left if map.is_obstacle(cell) => Drag::Block {
                pane,
                block: edit::block_at(map, cell),
                anchor: cell,
                at: Some(cell),
            },
            _ => {
                let before = Box::new(self.snapshot());
                let erase = button == Button::Right;
                self.paint(&[cell], erase);
                Drag::Paint {
                    pane,
                    erase,
                    last: Some(cell),
                    before,
                }
            }
        });
    }

    fn drag_to(&mut self, cell: Option<Cell>) {
        let Some(drag) = self.drag.as_mut() else {
            return;
        };
        match drag {
            Drag::Paint { erase, last, .. } => {
                let erase = *erase;
                let cells = match (*last, cell) {
                    (Some(a), Some(b)) => edit::line(a, b),
                    (None, Some(b)) => vec![b],
                    _ => Vec::new(),
                };
                *last = cell;
                if let Some(c) = cell {
                    self.cursor = c;
                }
                self.paint(&cells, erase);
            }
            Drag::Block { at, .. } | Drag::Start { at, .. } | Drag::Target { at, .. } => {
                if cell.is_some() {
                    *at = cell;
                    if let Some(c) = cell {
                        self.cursor = c;
                    }
                }
            }
        }
    }

    /// Paint or erase cells live (no undo entry of its own: the gesture
    /// makes one on release), rerunning with the newest map.
    fn paint(&mut self, cells: &[Cell], erase: bool) {
        let mut changed = false;
        for c in cells {
            if self.map.is_obstacle(*c) == erase && self.map.set_obstacle(*c, !erase) {
                changed = true;
            }
        }
        if changed {
            self.replan(false);
        }
    }

    fn release(&mut self, cell: Option<Cell>) {
        let Some(drag) = self.drag.take() else {
            return;
        };
        match drag {
            Drag::Paint { before, .. } => {
                if self.map != before.map {
                    self.history.push(*before);
                }
            }
            Drag::Block { block, anchor, .. } => match cell {
                // A click on an obstacle removes that cell.
                Some(c) if c == anchor => {
                    self.edit(|m| m.set_obstacle(c, false));
                }
                Some(c) => match edit::landing(&self.map, &block, edit::shift(anchor, c)) {
                    Some(to) => {
                        self.edit(|m| {
                            edit::move_block(m, &block, &to);
                            true
                        });
                    }
                    None => self.status = Some("the block does not fit there: snapped back".into()),
                },
                None => self.status = Some("dropped off the grid: snapped back".into()),
            },
            Drag::Start { .. } => {
                if let Some(c) = cell.filter(|c| *c != self.map.start)
                    && !self.edit(|m| m.set_start(c))
                {
                    self.status = Some("the start goes on a free cell: snapped back".into());
                }
            }
            Drag::Target { .. } => {
                if let Some(c) = cell.filter(|c| *c != self.map.target)
                    && !self.edit(|m| m.set_target(c))
                {
                    self.status = Some("the target goes on a free cell: snapped back".into());
                }
            }
        }
    }

    /// The block being moved (by mouse or `m`), where it would land, and
    /// whether it fits there.
    pub fn ghost(&self) -> Option<(Vec<Cell>, bool)> {
        let (block, anchor, at) = match (&self.drag, &self.carry) {
            (
                Some(Drag::Block {
                    block, anchor, at, ..
                }),
                _,
            ) => (block, *anchor, (*at)?),
            (_, Some(carry)) => (&carry.block, carry.anchor, self.cursor),
            _ => return None,
        };
        let shift = edit::shift(anchor, at);
        let fits = edit::landing(&self.map, block, shift).is_some();
        Some((edit::ghost(&self.map, block, shift), fits))
    }

    /// Where a dragged start (`true`) or target (`false`) is being carried.
    pub fn endpoint_ghost(&self) -> Option<(bool, Cell)> {
        match &self.drag {
            Some(Drag::Start { at: Some(c), .. }) if *c != self.map.start => Some((true, *c)),
            Some(Drag::Target { at: Some(c), .. }) if *c != self.map.target => Some((false, *c)),
            _ => None,
        }
    }
}
