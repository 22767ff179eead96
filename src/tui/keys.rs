//! The key table: one source for the key bar, the help page, the README
//! section and the key handling itself (as gitui's `commands()` does). Each
//! line of the main screen's table names the part that answers it; each
//! popup has a table of its own.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use super::action::{Action, Focus};
use super::component::Part;

/// A key with or without Ctrl.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Chord {
    pub code: KeyCode,
    pub ctrl: bool,
}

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

/// One line of the key table.
#[derive(Clone, Copy, Debug)]
pub struct Binding {
    /// The keys that trigger it.
    pub chords: &'static [Chord],
    /// How the keys are written in the help page.
    pub keys: &'static str,
    pub action: Action,
    /// What it does, for the help page.
    pub help: &'static str,
    /// Its short name in the key bar; empty when it is not in the bar.
    pub bar: &'static str,
    /// The part that answers it (the popups for the keys inside them).
    pub part: Part,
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
            "the drive back to tick 0 (paused)",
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
            "save the map (asks for a name for a built-in map)",
            "save",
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
const BAR: &[Action] = &[
    Action::Help,
    Action::Quit,
    Action::ToggleObstacle,
    Action::Undo,
    Action::Rerun,
    Action::PlayEvents,
    Action::Play,
    Action::Params,
    Action::Open,
    Action::Save,
    Action::ToggleOverlay,
    Action::Animate,
    Action::Carry,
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

/// The keys of one panel or question: one table feeds its key handling,
/// its key bar and its part of the help page.
pub struct Panel {
    pub focus: Focus,
    /// The heading of its part of the help page.
    pub name: &'static str,
    pub keys: &'static [Binding],
}

/// The help page.
pub const HELP: &[Binding] = &[
    bind(
        &[code(KeyCode::Up), ch('k')],
        "↑ k",
        Action::Up,
        "scroll up",
        "scroll",
    ),
    bind(
        &[code(KeyCode::Down), ch('j')],
        "↓ j",
        Action::Down,
        "scroll down",
        "",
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
];

/// The lines of the main screen's table that `part` answers.
pub fn commands_of(part: Part) -> impl Iterator<Item = &'static Binding> {
    KEYS.iter().filter(move |b| b.part == part)
}

/// The key table of what has the focus.
pub fn table(focus: Focus) -> &'static [Binding] {
    match focus {
        Focus::Main => KEYS,
        Focus::Help => HELP,
        Focus::Params => PARAMS,
        Focus::Picker => PICKER,
        Focus::Question => QUESTION,
        Focus::Text => TEXT,
    }
}

impl Chord {
    fn matches(&self, key: &KeyEvent) -> bool {
        let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
        let code = match key.code {
            // Shifted letters arrive as upper case; the table is lower case.
            KeyCode::Char(c) if ctrl => KeyCode::Char(c.to_ascii_lowercase()),
            c => c,
        };
        self.ctrl == ctrl && self.code == code
    }
}

/// The action of a key on the main screen.
pub fn lookup(key: &KeyEvent) -> Action {
    lookup_in(KEYS, key)
}

/// The action of a key in a table: its binding, else the table's binding
/// for every other key (with `Action::Type`, the key's character), else
/// nothing.
pub fn lookup_in(table: &[Binding], key: &KeyEvent) -> Action {
    let found = table
        .iter()
        .find(|b| b.chords.iter().any(|c| c.matches(key)));
    match found {
        Some(b) => b.action,
        None => match table.iter().find(|b| b.chords.is_empty()).map(|b| b.action) {
            Some(Action::Type(_)) => match key.code {
                KeyCode::Char(c)
                    if !key.modifiers.contains(KeyModifiers::CONTROL) && !c.is_control() =>
                {
                    Action::Type(c)
                }
                _ => Action::Nothing,
            },
            Some(action) => action,
            None => Action::Nothing,
        },
    }
}

/// The key bar entries of the main screen: (keys, short name).
pub fn bar() -> impl Iterator<Item = (&'static str, &'static str)> {
    BAR.iter()
        .filter_map(|a| KEYS.iter().find(|b| b.action == *a && !b.bar.is_empty()))
        .map(short)
}

/// The key bar entries of a table, in its order.
/// An up binding followed by a down one shows as `↑↓`, left and right as
/// `←→`.
pub fn bar_of(table: &'static [Binding]) -> impl Iterator<Item = (&'static str, &'static str)> {
    table
        .iter()
        .enumerate()
        .filter(|(_, b)| !b.bar.is_empty())
        .map(|(i, b)| {
            let next = table.get(i + 1).map(|n| n.action);
            match (b.action, next) {
                (Action::Up, Some(Action::Down)) => ("↑↓", b.bar),
                (Action::Left, Some(Action::Right)) => ("←→", b.bar),
                _ => short(b),
            }
        })
}

fn short(b: &Binding) -> (&'static str, &'static str) {
    let keys = if b.chords.is_empty() {
        b.keys
    } else {
        b.keys.split(' ').next().unwrap_or(b.keys)
    };
    (keys, b.bar)
}

/// The key and mouse map as Markdown, for the README.
pub fn markdown() -> String {
    let mut s = String::from("| Key | Action |\n|---|---|\n");
    for b in KEYS {
        s.push_str(&format!(
            "| `{}` | {} |\n",
            b.keys.replace(' ', "` `"),
            b.help
        ));
    }
    for p in PANELS {
        s.push_str(&format!("\n| {} | Action |\n|---|---|\n", p.name));
        for b in p.keys {
            let keys = if b.chords.is_empty() {
                b.keys.to_string()
            } else {
                format!("`{}`", b.keys.replace(' ', "` `"))
            };
            s.push_str(&format!("| {keys} | {} |\n", b.help));
        }
    }
    s.push_str("\n| Mouse | Action |\n|---|---|\n");
    for (m, h) in MOUSE {
        s.push_str(&format!("| {m} | {h} |\n"));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use ratatui::crossterm::event::KeyEvent;

    #[test]
    fn every_key_is_bound_once_in_each_table() {
        for table in std::iter::once(KEYS).chain(PANELS.iter().map(|p| p.keys)) {
            let mut seen = Vec::new();
            for b in table {
                for c in b.chords {
                    assert!(!seen.contains(c), "{c:?} bound twice");
                    seen.push(*c);
                }
            }
        }
    }

    #[test]
    fn esc_never_quits() {
        let esc = KeyEvent::new(KeyCode::Esc, KeyModifiers::NONE);
        assert_eq!(lookup(&esc), Action::Cancel);
        for p in PANELS {
            assert_ne!(lookup_in(p.keys, &esc), Action::Quit, "{}", p.name);
        }
    }

    #[test]
    fn panel_tables_answer_their_keys() {
        let k = |c| KeyEvent::new(c, KeyModifiers::NONE);
        assert_eq!(lookup_in(PARAMS, &k(KeyCode::Char('j'))), Action::Down);
        assert_eq!(lookup_in(PARAMS, &k(KeyCode::Up)), Action::Up);
        assert_eq!(lookup_in(PICKER, &k(KeyCode::Char('o'))), Action::Type('o'));
        assert_eq!(lookup_in(PICKER, &k(KeyCode::Tab)), Action::Complete);
        assert_eq!(lookup_in(TEXT, &k(KeyCode::Char('q'))), Action::Type('q'));
        assert_eq!(lookup_in(HELP, &k(KeyCode::Char('x'))), Action::Close);
        assert_eq!(
            lookup_in(QUESTION, &k(KeyCode::Char('n'))),
            Action::Answer(false)
        );
    }

    #[test]
    fn ctrl_r_is_redo_and_r_is_rerun() {
        let r = KeyEvent::new(KeyCode::Char('r'), KeyModifiers::NONE);
        let cr = KeyEvent::new(KeyCode::Char('r'), KeyModifiers::CONTROL);
        assert_eq!(lookup(&r), Action::Rerun);
        assert_eq!(lookup(&cr), Action::Redo);
    }
}
