//! The keys of each popup: one table a panel or question, which feeds its
//! key handling, its key bar and its part of the help page.

use ratatui::crossterm::event::KeyCode;

use super::super::action::{Action, Focus};
use super::tables::{bind, ch, code, ctrl};
use super::{Binding, Panel};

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
    bind(
        &[ch('r')],
        "r",
        Action::Reload,
        "reload a file that changed on disk",
        "",
    ),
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
