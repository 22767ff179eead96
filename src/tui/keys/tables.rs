//! The key tables themselves: the main screen's (each line names the part
//! that answers it, in the order the help page lists them), the mouse's,
//! the key bar's order, and one table a popup.

use ratatui::crossterm::event::KeyCode;

use super::super::action::{Action, Focus};
use super::super::component::Part;
use super::{Binding, Chord, Panel};

const fn ch(c: char) -> Chord {
    Chord {
        code: KeyCode::Char(c),
        ctrl: false,
    }
}

const fn ctrl(c: char) -> Chord {
    Chord {
        code: KeyCode::Char(c),
        ctrl: true,
    }
}

const fn code(code: KeyCode) -> Chord {
    Chord { code, ctrl: false }
}

/// A line of a popup's table.
const fn bind(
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
        Part::Editor,
        bind(
            &[ch('v')],
            "v",
            Action::ToggleOverlay,
            "toggle the overlay view (all paths on one grid)",
            "overlay",
        ),
    ),
    on(
        Part::Editor,
        bind(
            &[ch('n')],
            "n",
            Action::ToggleNumbers,
            "show the paper's cell numbers (when cells are wide enough)",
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
        "move its whole block (dropped where it fits, else snapped back)",
    ),
    ("drag S / T", "move the start / target"),
];

/// The key bar's entries, most useful first: a narrow bar keeps the front.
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

/// A binding with no chords is what every other key does in that panel;
/// `Action::Type` there types the key's character.
const fn other(
    keys: &'static str,
    action: Action,
    help: &'static str,
    bar: &'static str,
) -> Binding {
    bind(&[], keys, action, help, bar)
}

/// The help page.
pub const HELP: &[Binding] = &[
    bind(
        &[code(KeyCode::Up), ch('k')],
        "↑ k",
        Action::Up,
        "scroll up (or the mouse wheel)",
        "scroll",
    ),
    bind(
        &[code(KeyCode::Down), ch('j')],
        "↓ j",
        Action::Down,
        "scroll down (or the mouse wheel)",
        "",
    ),
    bind(
        &[ch('/')],
        "/",
        Action::Filter,
        "show only the lines with a typed word (Enter keeps them, Esc shows all)",
        "filter",
    ),
    other("any other key", Action::Close, "close the help", "close"),
];

/// The parameters panel.
pub const PARAMS: &[Binding] = &[
    bind(
        &[code(KeyCode::Up), ch('k')],
        "↑ k",
        Action::Up,
        "previous setting",
        "choose",
    ),
    bind(
        &[code(KeyCode::Down), ch('j')],
        "↓ j",
        Action::Down,
        "next setting",
        "",
    ),
    bind(
        &[code(KeyCode::Left), ch('h'), ch('-')],
        "← h -",
        Action::Left,
        "smaller value (presses in a row are one undo step)",
        "change",
    ),
    bind(
        &[code(KeyCode::Right), ch('l'), ch('+'), ch('=')],
        "→ l +",
        Action::Right,
        "larger value, or the next choice",
        "",
    ),
    bind(
        &[code(KeyCode::Enter), ch(' ')],
        "Enter space",
        Action::Select,
        "type a value (Enter sets it, Esc cancels)",
        "type",
    ),
    bind(
        &[code(KeyCode::Esc), ch('q'), ch('p'), ctrl('c')],
        "Esc q p Ctrl-c",
        Action::Close,
        "close the panel",
        "close",
    ),
];

/// The map picker: letters type a path or a filter.
pub const PICKER: &[Binding] = &[
    bind(
        &[code(KeyCode::Up)],
        "↑",
        Action::Up,
        "previous map",
        "choose",
    ),
    bind(&[code(KeyCode::Down)], "↓", Action::Down, "next map", ""),
    bind(
        &[code(KeyCode::Enter)],
        "Enter",
        Action::Select,
        "open the chosen map (or the typed path when nothing matches)",
        "open",
    ),
    bind(
        &[code(KeyCode::Tab)],
        "Tab",
        Action::Complete,
        "complete the typed path",
        "complete",
    ),
    bind(
        &[code(KeyCode::Esc), ctrl('c')],
        "Esc Ctrl-c",
        Action::Close,
        "close the picker",
        "close",
    ),
    bind(
        &[code(KeyCode::Backspace)],
        "Backspace",
        Action::Backspace,
        "delete the last character",
        "",
    ),
    other(
        "any character",
        Action::Type(' '),
        "type a path, or part of a name to filter the list",
        "",
    ),
];

/// The new-map form.
pub const NEW_MAP: &[Binding] = &[
    bind(
        &[code(KeyCode::Up), ch('k')],
        "↑ k",
        Action::Up,
        "previous field",
        "choose",
    ),
    bind(
        &[code(KeyCode::Down), ch('j'), code(KeyCode::Tab)],
        "↓ j Tab",
        Action::Down,
        "next field",
        "",
    ),
    bind(
        &[code(KeyCode::Left), ch('h'), ch('-')],
        "← h -",
        Action::Left,
        "smaller, or the previous kind",
        "change",
    ),
    bind(
        &[code(KeyCode::Right), ch('l'), ch('+'), ch('=')],
        "→ l +",
        Action::Right,
        "larger, or the next kind",
        "",
    ),
    bind(
        &[code(KeyCode::Enter)],
        "Enter",
        Action::Select,
        "make the map",
        "make",
    ),
    bind(
        &[code(KeyCode::Esc), ch('q'), ctrl('c')],
        "Esc q Ctrl-c",
        Action::Close,
        "cancel",
        "cancel",
    ),
    bind(
        &[code(KeyCode::Backspace)],
        "Backspace",
        Action::Backspace,
        "delete the last digit typed",
        "",
    ),
    other(
        "digits",
        Action::Type(' '),
        "type a number for the field",
        "",
    ),
];

/// The message log.
pub const MESSAGES: &[Binding] = &[
    bind(
        &[code(KeyCode::Up), ch('k')],
        "↑ k",
        Action::Up,
        "scroll up (or the mouse wheel)",
        "scroll",
    ),
    bind(
        &[code(KeyCode::Down), ch('j')],
        "↓ j",
        Action::Down,
        "scroll down",
        "",
    ),
    other("any other key", Action::Close, "close the log", "close"),
];

/// A yes/no question.
pub const QUESTION: &[Binding] = &[
    bind(&[ch('y')], "y", Action::Answer(true), "yes", "yes"),
    other("any other key", Action::Answer(false), "no", "no"),
];

/// A text field (a file name, a value).
pub const TEXT: &[Binding] = &[
    bind(
        &[code(KeyCode::Enter)],
        "Enter",
        Action::Select,
        "accept",
        "accept",
    ),
    bind(
        &[code(KeyCode::Esc), ctrl('c')],
        "Esc Ctrl-c",
        Action::Close,
        "cancel",
        "cancel",
    ),
    bind(
        &[code(KeyCode::Backspace)],
        "Backspace",
        Action::Backspace,
        "delete the last character",
        "",
    ),
    other("any character", Action::Type(' '), "type it", ""),
];

pub const PANELS: &[Panel] = &[
    Panel {
        focus: Focus::Params,
        name: "Parameters panel",
        keys: PARAMS,
    },
    Panel {
        focus: Focus::Picker,
        name: "Map picker",
        keys: PICKER,
    },
    Panel {
        focus: Focus::Text,
        name: "Typing a file name or a value",
        keys: TEXT,
    },
    Panel {
        focus: Focus::Question,
        name: "Questions",
        keys: QUESTION,
    },
    Panel {
        focus: Focus::Help,
        name: "Help page",
        keys: HELP,
    },
    Panel {
        focus: Focus::NewMap,
        name: "New map",
        keys: NEW_MAP,
    },
    Panel {
        focus: Focus::Messages,
        name: "Message log",
        keys: MESSAGES,
    },
];
