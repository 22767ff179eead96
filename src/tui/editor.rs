//! The editor: the cursor and its keys, the pointer's gestures on the grids
//! (`editor/gesture.rs`), a block carried with `m`, the cell under the
//! mouse, and how the grids are shown (three panes or one overlaid, cell
//! numbers). Its edits go to the [`Document`].

use evopath_engine::map::{Cell, Map};

use super::action::{Action, Pointer};
use super::component::{EventState, Part, Queue, Request};
use super::document::Document;
use super::edit::{self, Snapshot};
use super::keys::{self, Binding};
use super::ui::layout::{Screen, View};

mod gesture;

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
    /// The paper's cell numbers are shown.
    numbers: bool,
    view: View,
}

impl Default for Editor {
    fn default() -> Self {
        Editor {
            cursor: Cell::new(0, 0),
            carry: None,
            drag: None,
            hover: None,
            numbers: false,
            view: View::Panes,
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

    pub fn numbers(&self) -> bool {
        self.numbers
    }

    pub fn view(&self) -> View {
        self.view
    }

    /// The keys of the editor, from the key table.
    pub fn commands() -> impl Iterator<Item = &'static Binding> {
        keys::commands_of(Part::Editor)
    }

    /// The cursor's keys, the edits at the cursor, the view's toggles and
    /// the pointer. `screen` is the last frame's layout.
    pub fn event(
        &mut self,
        action: Action,
        doc: &mut Document,
        screen: &Screen,
        q: &mut Queue,
    ) -> EventState {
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
            Action::Hover(at) => self.hover = at.map(|h| h.cell),
            Action::ToggleOverlay => {
                self.view = match self.view {
                    View::Panes => View::Overlay,
                    View::Overlay => View::Panes,
                };
                self.drag = None;
            }
            Action::ToggleNumbers => self.toggle_numbers(doc.map(), screen, q),
            Action::Cursor(dc, dr) => {
                if let Some(c) = edit::offset(doc.map(), self.cursor, dc.into(), dr.into()) {
                    self.cursor = c;
                }
            }
            Action::ToggleObstacle => {
                let c = self.cursor;
                let wall = !doc.map().is_obstacle(c);
                if !doc.edit(q, |m| m.set_obstacle(c, wall)) {
                    q.push(Request::Say("start and target stay free".into()));
                }
            }
            Action::Carry => self.carry_or_drop(doc, q),
            Action::PutStart => {
                let c = self.cursor;
                if !doc.edit(q, |m| m.set_start(c)) && doc.map().start != c {
                    q.push(Request::Say(
                        "the start goes on a free cell other than the target".into(),
                    ));
                }
            }
            Action::PutTarget => {
                let c = self.cursor;
                if !doc.edit(q, |m| m.set_target(c)) && doc.map().target != c {
                    q.push(Request::Say(
                        "the target goes on a free cell other than the start".into(),
                    ));
                }
            }
            Action::Pointer(p) => {
                let (Pointer::Down(_, at) | Pointer::Drag(_, at) | Pointer::Up(_, at)) = p;
                self.hover = at.map(|h| h.cell);
                self.pointer(p, doc, q);
            }
            _ => return EventState::NotConsumed,
        }
        EventState::Consumed
    }

    /// `n`: cell numbers on or off, and a word when the cells are too
    /// narrow to show them.
    fn toggle_numbers(&mut self, map: &Map, screen: &Screen, q: &mut Queue) {
        self.numbers = !self.numbers;
        let digits = map.cells().to_string().len();
        let narrow = screen
            .grids
            .first()
            .is_some_and(|g| usize::from(g.cw) < digits);
        if self.numbers && narrow {
            q.push(Request::Say(format!(
                "cell numbers need cells {digits} columns wide: widen the terminal or press v"
            )));
        }
    }

    /// `m`: pick up the block at the cursor, or drop the carried one.
    fn carry_or_drop(&mut self, doc: &mut Document, q: &mut Queue) {
        match self.carry.take() {
            Some(carry) => {
                let shift = edit::shift(carry.anchor, self.cursor);
                match edit::landing(doc.map(), &carry.block, shift) {
                    Some(to) => {
                        doc.edit(q, |m| {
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
                let block = edit::block_at(doc.map(), self.cursor);
                if block.is_empty() {
                    q.push(Request::Say("no obstacle at the cursor to pick up".into()));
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
