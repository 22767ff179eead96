//! What the user asked for: the vocabulary between input and app.

use evopath_engine::map::Cell;

/// A mouse button that edits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Button {
    Left,
    Right,
}

/// A grid cell under the pointer, and which pane's grid it is in. Where
/// a character holds several cells, `cell` is the one at its centre and
/// `span` the lowest and highest of them (else both are `cell`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Hit {
    pub pane: usize,
    pub cell: Cell,
    pub span: (Cell, Cell),
}

impl Hit {
    /// Whether `c` is one of the cells under the pointer's character.
    pub fn holds(&self, c: Cell) -> bool {
        let (low, high) = self.span;
        (low.col..=high.col).contains(&c.col) && (low.row..=high.row).contains(&c.row)
    }
}

/// A pan by dragging (the middle button, or the left with Ctrl): pressed
/// at, moved to, released (screen positions).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Grab {
    At(u16, u16),
    To(u16, u16),
    Release,
}

/// A pointer event on (or off, `at == None`) a grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pointer {
    Down(Button, Option<Hit>),
    Drag(Button, Option<Hit>),
    Up(Button, Option<Hit>),
}

/// One thing to do, from a key, a click or a drag.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    Nothing,
    Quit,
    /// Esc on the main screen: stop what is going on, never quit.
    Cancel,
    /// The pointer moved (no button) over a grid cell or off the grids.
    Hover(Option<Hit>),
    Help,
    ToggleOverlay,
    ToggleNumbers,
    /// Show or hide the better reference path in the overlay view.
    ToggleReference,
    /// One zoom level closer at the cursor / farther.
    ZoomIn,
    ZoomOut,
    /// The whole map in view.
    Fit,
    /// Pan by most of a pane: (-1, 0) left, (0, 1) up.
    Pan(i8, i8),
    /// The wheel: one level closer (`true`) or farther, at this cell.
    ZoomAt(Cell, bool),
    /// A pan by dragging.
    Grab(Grab),
    /// A click on the minimap: the window's centre there.
    Look(Cell),
    /// The window follows the next robot (PS, GA, PSO, none).
    Follow,
    Animate,
    /// Start or pause the drive (or the animation while it plays).
    Play,
    /// One tick of the drive (or one frame of the animation).
    Step,
    /// Faster / slower: ticks (or frames) per second.
    Faster,
    Slower,
    /// The drive back to tick 0.
    ResetDrive,
    PlayEvents,
    Params,
    Open,
    Save,
    /// Save under another name (the name prompt, on the current name).
    SaveAs,
    /// The new-map form.
    NewMap,
    /// The message log.
    Messages,
    /// Filter the help page's lines by a typed word.
    Filter,
    /// Write the screen as an SVG picture.
    Export,
    /// Write the drive or the search animation as a GIF.
    ExportGif,
    Undo,
    Redo,
    Clear,
    Rerun,
    SeedDown,
    SeedUp,
    Cursor(i8, i8),
    ToggleObstacle,
    Carry,
    PutStart,
    PutTarget,
    Pointer(Pointer),
    /// In a menu or panel: previous / next item, smaller / larger value,
    /// choose, close.
    Up,
    Down,
    Left,
    Right,
    Select,
    Close,
    /// Stop the program as the shell's job control does (Ctrl-z): the
    /// terminal is the shell's until `fg`.
    Suspend,
    /// In a yes/no question.
    Answer(bool),
    /// In the question about a file changed on disk: read it again.
    Reload,
    /// In a text field.
    Type(char),
    Backspace,
    /// Complete the typed path (Tab in the picker).
    Complete,
    /// A click on the entry at this index of the open list (the picker's
    /// maps, the parameters panel's rows).
    Pick(usize),
}

/// What currently receives input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Focus {
    Main,
    Help,
    Params,
    Picker,
    /// The new-map form.
    NewMap,
    /// The message log.
    Messages,
    /// A yes/no question.
    Question,
    /// A text field (a file name to save to, a value in the parameters
    /// panel).
    Text,
}
