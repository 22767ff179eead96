//! Mouse gestures on the grid: click, paint, erase, move a block, move the
//! start or target. A gesture is locked to the pane it started in; leaving
//! the grid pauses it and releasing off the grid ends it cleanly. Where a
//! character holds several cells, the pointer aims at one of them
//! ([`Editor::aim`]): a click acts on one cell, a drag paints the cells on
//! the line between the ones it passes.

use evopath_engine::map::{Cell, Map};

use super::super::action::{Button, Hit, Pointer};
use super::super::component::{Queue, Request};
use super::super::document::Document;
use super::super::edit;
use super::{Drag, Editor, MAX_BLOCK, too_large};

impl Editor {
    /// The cell the pointer aims at: the one under it, or where its
    /// character holds several, the cursor if it is one of them, else the
    /// start or target if one is, else the centre one.
    pub(super) fn aim(&self, hit: Hit, map: &Map) -> Cell {
        [self.cursor, map.start, map.target]
            .into_iter()
            .find(|c| hit.holds(*c))
            .unwrap_or(hit.cell)
    }

    pub(super) fn pointer(&mut self, p: Pointer, doc: &mut Document, q: &mut Queue) {
        match p {
            Pointer::Down(button, at) => {
                // A drag whose release never arrived ends here.
                if self.drag.is_some() {
                    self.release(None, doc, q);
                }
                if let Some(hit) = at {
                    self.press(button, hit, doc, q);
                }
            }
            Pointer::Drag(_, at) => self.drag_to(self.on_drag_pane(at), doc, q),
            Pointer::Up(_, at) => {
                let cell = self.on_drag_pane(at);
                self.release(cell, doc, q);
            }
        }
    }

    /// The cell under the pointer if it is in the pane the gesture began
    /// in; where a character holds several, the last one aimed at while
    /// the pointer stays on its character.
    fn on_drag_pane(&self, at: Option<Hit>) -> Option<Cell> {
        let (pane, last) = match self.drag.as_ref()? {
            Drag::Paint { pane, last, .. } => (*pane, *last),
            Drag::Block { pane, at, .. } | Drag::Start { pane, at } | Drag::Target { pane, at } => {
                (*pane, *at)
            }
        };
        let hit = at.filter(|h| h.pane == pane)?;
        Some(last.filter(|c| hit.holds(*c)).unwrap_or(hit.cell))
    }

    fn press(&mut self, button: Button, hit: Hit, doc: &mut Document, q: &mut Queue) {
        let cell = self.aim(hit, doc.map());
        let pane = hit.pane;
        self.cursor = cell;
        q.push(Request::Hush);
        let map = doc.map();
        let block = (button == Button::Left && map.is_obstacle(cell))
            .then(|| edit::block_at(map, cell, MAX_BLOCK + 1));
        let huge = block.as_ref().is_some_and(|b| b.len() > MAX_BLOCK);
        if huge {
            q.push(Request::Say(too_large()));
        }
        self.drag = Some(match (button, block) {
            (Button::Left, _) if cell == map.start => Drag::Start {
                pane,
                at: Some(cell),
            },
            (Button::Left, _) if cell == map.target => Drag::Target {
                pane,
                at: Some(cell),
            },
            (Button::Left, Some(block)) if !huge => Drag::Block {
                pane,
                block,
                anchor: cell,
                at: Some(cell),
            },
            _ => {
                let before = Box::new(doc.before_gesture());
                let erase = button == Button::Right || huge;
                doc.paint(&[cell], erase, q);
                Drag::Paint {
                    pane,
                    erase,
                    last: Some(cell),
                    before,
                }
            }
        });
    }

    fn drag_to(&mut self, cell: Option<Cell>, doc: &mut Document, q: &mut Queue) {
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
                doc.paint(&cells, erase, q);
            }
            Drag::Block { at, .. } | Drag::Start { at, .. } | Drag::Target { at, .. } => {
                if let Some(c) = cell {
                    *at = Some(c);
                    self.cursor = c;
                }
            }
        }
    }

    fn release(&mut self, cell: Option<Cell>, doc: &mut Document, q: &mut Queue) {
        let Some(drag) = self.drag.take() else {
            return;
        };
        let say = |q: &mut Queue, s: &str| q.push(Request::Say(s.into()));
        match drag {
            Drag::Paint { before, .. } => doc.end_gesture(*before),
            Drag::Block { block, anchor, .. } => match cell {
                // A click on an obstacle removes that cell.
                Some(c) if c == anchor => {
                    doc.edit_cells(q, &[c], |m| m.set_obstacle(c, false));
                }
                Some(c) => match edit::landing(doc.map(), &block, edit::shift(anchor, c)) {
                    Some(to) => {
                        let touched = [block.as_slice(), &to].concat();
                        doc.edit_cells(q, &touched, |m| {
                            edit::move_block(m, &block, &to);
                            true
                        });
                    }
                    None => say(q, "the block does not fit there: snapped back"),
                },
                None => say(q, "dropped off the grid: snapped back"),
            },
            Drag::Start { .. } => {
                if let Some(c) = cell.filter(|c| *c != doc.map().start)
                    && !doc.edit_cells(q, &[], |m| m.set_start(c))
                {
                    say(q, "the start goes on a free cell: snapped back");
                }
            }
            Drag::Target { .. } => {
                if let Some(c) = cell.filter(|c| *c != doc.map().target)
                    && !doc.edit_cells(q, &[], |m| m.set_target(c))
                {
                    say(q, "the target goes on a free cell: snapped back");
                }
            }
        }
    }
}
