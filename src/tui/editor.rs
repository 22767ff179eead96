//! The editor: the cursor and its keys, the pointer's gestures on the grids
//! (`editor/gesture.rs`), a block carried with `m` and the cell under the
//! mouse. Its edits go to the [`Document`]. How the grids are shown is the
//! viewport's (`viewport.rs`); the cursor is one cell at every zoom.

use evopath_engine::map::{Cell, Map};

use super::action::{Action, Pointer};
use super::component::{EventState, Part, Queue, Request};
use super::document::Document;
use super::edit::{self, Snapshot};
use super::keys::{self, Binding};
use super::ui::layout::Window;

mod gesture;

/// The most cells a block may have to be moved (by mouse or `m`): moving
/// it checks and draws every cell, and a larger one is a wall of the map
/// more likely painted than carried.
pub const MAX_BLOCK: usize = 4096;

/// A pointer gesture in progress.
#[derive(Clone, Debug, PartialEq)]
pub enum Drag {
    /// Painting (or erasing) obstacles; `last` is the previous cell on the grid.
    Paint {
        pane: usize,
        erase: bool,
        last: Option<Cell>,
        before: Box<Snapshot>,
    },
    /// Moving a connected block, picked up at `anchor`, now over `at`.
    Block {
        pane: usize,
        block: Vec<Cell>,
        anchor: Cell,
        at: Option<Cell>,
    },
    Start {
        pane: usize,
        at: Option<Cell>,
    },
    Target {
        pane: usize,
        at: Option<Cell>,
    },
}

/// A block picked up with `m`, following the cursor.
#[derive(Clone, Debug, PartialEq)]
pub struct Carry {
    pub block: Vec<Cell>,
    pub anchor: Cell,
}

pub struct Editor {
    cursor: Cell,
    carry: Option<Carry>,
    drag: Option<Drag>,
    /// The grid cell under the mouse pointer, if any.
    hover: Option<Cell>,
}

impl Default for Editor {
    fn default() -> Self {
        Editor {
            cursor: Cell::new(0, 0),
            carry: None,
            drag: None,
            hover: None,
        }
    }
}

impl Editor {
    pub fn cursor(&self) -> Cell {
        self.cursor
    }

    pub fn carry(&self) -> Option<&Carry> {
        self.carry.as_ref()
    }

    pub fn drag(&self) -> Option<&Drag> {
        self.drag.as_ref()
    }

    pub fn hover(&self) -> Option<Cell> {
        self.hover
    }

    /// The keys of the editor, from the key table.
    pub fn commands() -> impl Iterator<Item = &'static Binding> {
        keys::commands_of(Part::Editor)
    }

    /// The cursor's keys, the edits at the cursor and the pointer.
    pub fn event(&mut self, action: Action, doc: &mut Document, q: &mut Queue) -> EventState {
        // The status line names the cell of the last input: a key at the
        // cursor makes it the cursor's, until the mouse moves again.
        if matches!(
            action,
            Action::Cursor(..)
                | Action::ToggleObstacle
                | Action::Carry
                | Action::PutStart
                | Action::PutTarget
        ) {
            self.hover = None;
        }
        match action {
            Action::Hover(at) => self.hover = at.map(|h| self.aim(h, doc.map())),
            Action::Cursor(dc, dr) => {
                if let Some(c) = edit::offset(doc.map(), self.cursor, dc.into(), dr.into()) {
                    self.cursor = c;
                }
            }
            Action::ToggleObstacle => {
                let c = self.cursor;
                let wall = !doc.map().is_obstacle(c);
                if !doc.edit_cells(q, &[c], |m| m.set_obstacle(c, wall)) {
                    q.push(Request::Say("start and target stay free".into()));
                }
            }
            Action::Carry => self.carry_or_drop(doc, q),
            Action::PutStart => {
                let c = self.cursor;
                if !doc.edit_cells(q, &[], |m| m.set_start(c)) && doc.map().start != c {
                    q.push(Request::Say(
                        "the start goes on a free cell other than the target".into(),
                    ));
                }
            }
            Action::PutTarget => {
                let c = self.cursor;
                if !doc.edit_cells(q, &[], |m| m.set_target(c)) && doc.map().target != c {
                    q.push(Request::Say(
                        "the target goes on a free cell other than the start".into(),
                    ));
                }
            }
            Action::Pointer(p) => {
                let (Pointer::Down(_, at) | Pointer::Drag(_, at) | Pointer::Up(_, at)) = p;
                self.hover = at.map(|h| self.aim(h, doc.map()));
                self.pointer(p, doc, q);
            }
            _ => return EventState::NotConsumed,
        }
        EventState::Consumed
    }

    /// `m`: pick up the block at the cursor, or drop the carried one.
    fn carry_or_drop(&mut self, doc: &mut Document, q: &mut Queue) {
        match self.carry.take() {
            Some(carry) => {
                let shift = edit::shift(carry.anchor, self.cursor);
                match edit::landing(doc.map(), &carry.block, shift) {
                    Some(to) => {
                        let touched = [carry.block.as_slice(), &to].concat();
                        doc.edit_cells(q, &touched, |m| {
                            edit::move_block(m, &carry.block, &to);
                            true
                        });
                    }
                    None => {
                        q.push(Request::Say("the block does not fit here".into()));
                        self.carry = Some(carry);
                    }
                }
            }
            None => {
                let block = edit::block_at(doc.map(), self.cursor, MAX_BLOCK + 1);
                if block.is_empty() {
                    q.push(Request::Say("no obstacle at the cursor to pick up".into()));
                } else if block.len() > MAX_BLOCK {
                    q.push(Request::Say(too_large()));
                } else {
                    self.carry = Some(Carry {
                        block,
                        anchor: self.cursor,
                    });
                    q.push(Request::Say(
                        "carrying: move, then m to drop (Esc puts back)".into(),
                    ));
                }
            }
        }
    }

    /// The cursor goes where it is in view: the nearest cell of `w` on a
    /// map of `width` x `height`.
    pub fn keep_in(&mut self, w: Window, (width, height): (usize, usize)) {
        let (last_col, last_row) = w.last(width, height);
        self.cursor.col = self.cursor.col.clamp(w.col.min(last_col), last_col);
        self.cursor.row = self.cursor.row.clamp(w.row.min(last_row), last_row);
    }

    /// The map moved under the pointer (a zoom, a pan): the cell under it
    /// is no longer known until it moves.
    pub fn unhover(&mut self) {
        self.hover = None;
    }

    /// Esc: put a carried block back and cancel a drag; what was stopped.
    pub fn cancel(&mut self) -> Vec<&'static str> {
        let mut done = Vec::new();
        if self.carry.take().is_some() {
            done.push("block put back");
        }
        if self.drag.take().is_some() {
            done.push("drag cancelled");
        }
        done
    }

    /// Another map is open: nothing is carried or dragged.
    pub fn reset(&mut self) {
        self.carry = None;
        self.drag = None;
    }

    /// Keep the cursor on the map (after a change of its size).
    pub fn clamp_to(&mut self, map: &Map) {
        self.cursor.col = self.cursor.col.min(map.width() - 1);
        self.cursor.row = self.cursor.row.min(map.height() - 1);
    }

    /// The block being moved (by mouse or `m`), where it would land, and
    /// whether it fits there.
    pub fn ghost(&self, map: &Map) -> Option<(Vec<Cell>, bool)> {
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
        let fits = edit::landing(map, block, shift).is_some();
        Some((edit::ghost(map, block, shift), fits))
    }

    /// Where a dragged start (`true`) or target (`false`) is being carried.
    pub fn endpoint_ghost(&self, map: &Map) -> Option<(bool, Cell)> {
        match &self.drag {
            Some(Drag::Start { at: Some(c), .. }) if *c != map.start => Some((true, *c)),
            Some(Drag::Target { at: Some(c), .. }) if *c != map.target => Some((false, *c)),
            _ => None,
        }
    }
}

/// Why a block is not moved.
pub fn too_large() -> String {
    format!(
        "this block has more than {MAX_BLOCK} cells: too large to move (a drag erases, as a right-drag does)"
    )
}
