//! The key tables themselves: the main screen's (each line names the part
//! that answers it, in the order the help page lists them), the mouse's
//! and the key bar's order; `panels.rs` has one table a popup.

use ratatui::crossterm::event::KeyCode;

use super::super::action::Action;
use super::super::component::Part;
use super::{Binding, Chord};

pub(super) const fn ch(c: char) -> Chord {
    Chord {
        code: KeyCode::Char(c),
        ctrl: false,
    }
}

pub(super) const fn ctrl(c: char) -> Chord {
    Chord {
        code: KeyCode::Char(c),
        ctrl: true,
    }
}

pub(super) const fn code(code: KeyCode) -> Chord {
    Chord { code, ctrl: false }
}

/// A line of a popup's table.
pub(super) const fn bind(
    chords: &'static [Chord],
    keys: &'static str,
    action: Action,
    help: &'static str,
    bar: &'static str,
) -> Binding {
    Binding {
        chords,
        keys,
        action,
        help,
        bar,
        part: Part::Popups,
    }
}

/// A line of the main screen's table, answered by `part`.
const fn on(part: Part, b: Binding) -> Binding {
    Binding { part, ..b }
}

/// The keys of the main screen, in the order the help page lists them.
pub const KEYS: &[Binding] = &[
    on(
        Part::Popups,
        bind(&[ch('?')], "?", Action::Help, "help: this page", "help"),
    ),
    on(
        Part::Shell,
        bind(
            &[ch('q'), ctrl('c')],
            "q Ctrl-c",
            Action::Quit,
            "quit (asks first when there are unsaved changes: y quits)",
            "quit",
        ),
    ),
    on(
        Part::Shell,
        bind(
            &[ctrl('z')],
            "Ctrl-z",
            Action::Suspend,
            "suspend to the shell (fg comes back)",
            "",
        ),
    ),
    on(
        Part::Shell,
        bind(
            &[code(KeyCode::Esc)],
            "Esc",
            Action::Cancel,
            "stop the animation or the drive, put a carried block back (never quits)",
            "",
        ),
    ),
    on(
        Part::Editor,
        bind(
            &[code(KeyCode::Left), ch('h')],
            "← h",
            Action::Cursor(-1, 0),
            "move the cursor left",
            "",
        ),
    ),
    on(
        Part::Editor,
        bind(
            &[code(KeyCode::Down), ch('j')],
            "↓ j",
            Action::Cursor(0, -1),
            "move the cursor down",
            "",
        ),
    ),
    on(
        Part::Editor,
        bind(
            &[code(KeyCode::Up), ch('k')],
            "↑ k",
            Action::Cursor(0, 1),
            "move the cursor up",
            "",
        ),
    ),
    on(
        Part::Editor,
        bind(
            &[code(KeyCode::Right), ch('l')],
            "→ l",
            Action::Cursor(1, 0),
            "move the cursor right",
            "",
        ),
    ),
    on(
        Part::Editor,
        bind(
            &[ch(' ')],
            "space",
            Action::ToggleObstacle,
            "toggle an obstacle at the cursor",
            "obstacle",
        ),
    ),
    on(
        Part::Editor,
        bind(
            &[ch('m')],
            "m",
            Action::Carry,
            "pick up the obstacle block at the cursor / drop it",
            "move",
        ),
    ),
    on(
        Part::Editor,
        bind(
            &[ch('s')],
            "s",
            Action::PutStart,
            "put the start at the cursor",
            "",
        ),
    ),
    on(
        Part::Editor,
        bind(
            &[ch('t')],
            "t",
            Action::PutTarget,
            "put the target at the cursor",
            "",
        ),
    ),
    on(
        Part::Document,
        bind(&[ch('u')], "u", Action::Undo, "undo the last edit", "undo"),
    ),
    on(
        Part::Document,
        bind(&[ctrl('r')], "Ctrl-r", Action::Redo, "redo", ""),
    ),
    on(
        Part::Document,
        bind(&[ch('c')], "c", Action::Clear, "clear all obstacles", ""),
    ),
    on(
        Part::Planning,
        bind(
            &[ch('r')],
            "r",
            Action::Rerun,
            "rerun all solvers with a new seed",
            "rerun",
        ),
    ),
    on(
        Part::Planning,
        bind(&[ch('[')], "[", Action::SeedDown, "previous seed", ""),
    ),
    on(
        Part::Planning,
        bind(&[ch(']')], "]", Action::SeedUp, "next seed", ""),
    ),
    on(
        Part::Viewport,
        bind(
            &[ch('v')],
            "v",
            Action::ToggleOverlay,
            "toggle the overlay view (all paths on one grid)",
            "overlay",
        ),
    ),
    on(
        Part::Viewport,
        bind(
            &[ch('n')],
            "n",
            Action::ToggleNumbers,
            "show the paper's cell numbers (when cells are wide enough)",
            "",
        ),
    ),
    on(
        Part::Viewport,
        bind(
            &[ch('R')],
            "R",
            Action::ToggleReference,
            "show / hide the better reference path (A* or any-angle) in the overlay view, on maps too large for the exact search",
            "",
        ),
    ),
    on(
        Part::Viewport,
        bind(
            &[ch('z')],
            "z",
            Action::ZoomIn,
            "zoom in at the cursor, down to a cell of 2 x 1 characters (a map larger than the panes)",
            "zoom",
        ),
    ),
    on(
        Part::Viewport,
        bind(
            &[ch('Z')],
            "Z",
            Action::ZoomOut,
            "zoom out, up to the whole map",
            "",
        ),
    ),
    on(
        Part::Viewport,
        bind(
            &[ch('f')],
            "f",
            Action::Fit,
            "fit the whole map in the panes",
            "fit",
        ),
    ),
    on(
        Part::Viewport,
        bind(
            &[ch('H'), code(KeyCode::Home)],
            "H Home",
            Action::Pan(-1, 0),
            "pan left by most of a pane (the cursor comes along)",
            "",
        ),
    ),
    on(
        Part::Viewport,
        bind(
            &[ch('J'), code(KeyCode::PageDown)],
            "J PgDn",
            Action::Pan(0, -1),
            "pan down by most of a pane",
            "",
        ),
    ),
    on(
        Part::Viewport,
        bind(
            &[ch('K'), code(KeyCode::PageUp)],
            "K PgUp",
            Action::Pan(0, 1),
            "pan up by most of a pane",
            "",
        ),
    ),
    on(
        Part::Viewport,
        bind(
            &[ch('L'), code(KeyCode::End)],
            "L End",
            Action::Pan(1, 0),
            "pan right by most of a pane",
            "",
        ),
    ),
    on(
        Part::Viewport,
        bind(
            &[ch('F')],
            "F",
            Action::Follow,
            "the window follows a robot during a drive: PS, GA, PSO, none in turn",
            "",
        ),
    ),
    on(
        Part::Animation,
        bind(
            &[ch('a')],
            "a",
            Action::Animate,
            "animate the searches (replay of the recorded runs; g . + - control it)",
            "animate",
        ),
    ),
    on(
        Part::Document,
        bind(
            &[ch('e')],
            "e",
            Action::PlayEvents,
            "play the next event step of the dynamic map and replan warm-started",
            "events",
        ),
    ),
    on(
        Part::Drive,
        bind(
            &[ch('g')],
            "g",
            Action::Play,
            "drive: start / pause; each pane's robot follows its plan while obstacles move, and replans (pauses the animation while it plays)",
            "drive",
        ),
    ),
    on(
        Part::Drive,
        bind(
            &[ch('.')],
            ".",
            Action::Step,
            "one tick of the drive (one iteration of the animation while it plays)",
            "",
        ),
    ),
    on(
        Part::Drive,
        bind(
            &[ch('+'), ch('=')],
            "+ =",
            Action::Faster,
            "faster: more ticks (or animation frames) per second",
            "",
        ),
    ),
    on(
        Part::Drive,
        bind(
            &[ch('-')],
            "-",
            Action::Slower,
            "slower: fewer ticks (or animation frames) per second",
            "",
        ),
    ),
    on(
        Part::Drive,
        bind(
            &[ch('G')],
            "G",
            Action::ResetDrive,
            "the drive back to the start, before tick 0 (paused)",
            "",
        ),
    ),
    on(
        Part::Popups,
        bind(
            &[ch('p')],
            "p",
            Action::Params,
            "parameters: weights, waypoints, mode, ranking, solver settings",
            "params",
        ),
    ),
    on(
        Part::Popups,
        bind(&[ch('o')], "o", Action::Open, "open another map", "open"),
    ),
    on(
        Part::Shell,
        bind(
            &[ch('x')],
            "x",
            Action::Export,
            "export the screen as an SVG picture (MAP-screen-N.svg, never over a file)",
            "",
        ),
    ),
    on(
        Part::Shell,
        bind(
            &[ch('X')],
            "X",
            Action::ExportGif,
            "export a GIF of the drive (once started) or the search, never over a file",
            "",
        ),
    ),
    on(
        Part::Document,
        bind(
            &[ch('w')],
            "w",
            Action::Save,
            "save the map (asks for a name for a built-in or new map)",
            "save",
        ),
    ),
    on(
        Part::Document,
        bind(
            &[ch('W')],
            "W",
            Action::SaveAs,
            "save under another name (the name prompt, on the current name)",
            "save as",
        ),
    ),
    on(
        Part::Popups,
        bind(
            &[ch('N')],
            "N",
            Action::NewMap,
            "a new map: size, kind (empty, random obstacles, maze, rooms), seed",
            "new",
        ),
    ),
    on(
        Part::Popups,
        bind(
            &[ch('M')],
            "M",
            Action::Messages,
            "the last 50 messages, whole",
            "",
        ),
    ),
];

/// The mouse actions, for the help page and the README.
pub const MOUSE: &[(&str, &str)] = &[
    ("click free cell", "place an obstacle"),
    ("click obstacle", "remove it"),
    ("drag from free cell", "paint obstacles along the way"),
    ("right-drag", "erase obstacles along the way"),
    (
        "drag obstacle",
        "move its whole block (dropped where it fits, else snapped back; up to 4096 cells)",
    ),
    ("drag S / T", "move the start / target"),
    (
        "zoomed out",
        "a click or drag acts on single cells: the cursor's if it is under the pointer",
    ),
    ("wheel", "zoom in / out at the pointer"),
    ("middle-drag, Ctrl-drag", "pan: the map follows the pointer"),
    ("click the minimap", "move the window there"),
];

/// The key bar's entries, most useful first: a narrow bar keeps the front.
/// The view's entries ([`ZOOM_BAR`]) come after the obstacle's on a map
/// larger than the panes.
pub(super) const BAR: &[Action] = &[
    Action::Help,
    Action::Quit,
    Action::ToggleObstacle,
    Action::Undo,
    Action::Open,
    Action::Save,
    Action::Rerun,
    Action::Params,
    Action::Play,
    Action::PlayEvents,
    Action::NewMap,
    Action::ToggleOverlay,
    Action::Animate,
    Action::Carry,
    Action::SaveAs,
];

/// The key bar's entries of the zoom, shown on a map larger than the panes.
pub(super) const ZOOM_BAR: &[Action] = &[Action::ZoomIn, Action::Fit];
