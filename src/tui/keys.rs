//! The key table: one source for the key bar, the help page, the README
//! section and the key handling itself (as gitui's `commands()` does).

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use super::action::Action;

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
}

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
    }
}

/// The keys of the main screen, in the order the help page lists them.
pub const KEYS: &[Binding] = &[
    bind(&[ch('?')], "?", Action::Help, "help: this page", "help"),
    bind(
        &[ch('q'), code(KeyCode::Esc), ctrl('c')],
        "q Esc",
        Action::Quit,
        "quit (asks first when there are unsaved changes: y quits)",
        "quit",
    ),
    bind(
        &[code(KeyCode::Left), ch('h')],
        "← h",
        Action::Cursor(-1, 0),
        "move the cursor left",
        "",
    ),
    bind(
        &[code(KeyCode::Down), ch('j')],
        "↓ j",
        Action::Cursor(0, -1),
        "move the cursor down",
        "",
    ),
    bind(
        &[code(KeyCode::Up), ch('k')],
        "↑ k",
        Action::Cursor(0, 1),
        "move the cursor up",
        "",
    ),
    bind(
        &[code(KeyCode::Right), ch('l')],
        "→ l",
        Action::Cursor(1, 0),
        "move the cursor right",
        "",
    ),
    bind(
        &[ch(' ')],
        "space",
        Action::ToggleObstacle,
        "toggle an obstacle at the cursor",
        "obstacle",
    ),
    bind(
        &[ch('m')],
        "m",
        Action::Carry,
        "pick up the obstacle block at the cursor / drop it",
        "move",
    ),
    bind(
        &[ch('s')],
        "s",
        Action::PutStart,
        "put the start at the cursor",
        "",
    ),
    bind(
        &[ch('t')],
        "t",
        Action::PutTarget,
        "put the target at the cursor",
        "",
    ),
    bind(&[ch('u')], "u", Action::Undo, "undo the last edit", "undo"),
    bind(&[ctrl('r')], "Ctrl-r", Action::Redo, "redo", ""),
    bind(&[ch('c')], "c", Action::Clear, "clear all obstacles", ""),
    bind(
        &[ch('r')],
        "r",
        Action::Rerun,
        "rerun all solvers with a new seed",
        "rerun",
    ),
    bind(&[ch('[')], "[", Action::SeedDown, "previous seed", ""),
    bind(&[ch(']')], "]", Action::SeedUp, "next seed", ""),
    bind(
        &[ch('v')],
        "v",
        Action::ToggleOverlay,
        "toggle the overlay view (all paths on one grid)",
        "overlay",
    ),
    bind(
        &[ch('n')],
        "n",
        Action::ToggleNumbers,
        "show the paper's cell numbers (when cells are wide enough)",
        "",
    ),
    bind(
        &[ch('a')],
        "a",
        Action::Animate,
        "animate the searches (replay of the recorded runs)",
        "animate",
    ),
    bind(
        &[ch('e')],
        "e",
        Action::PlayEvents,
        "play the next event step of the dynamic map and replan warm-started",
        "events",
    ),
    bind(
        &[ch('p')],
        "p",
        Action::Params,
        "parameters: weights, waypoints, mode, ranking, solver settings",
        "params",
    ),
    bind(&[ch('o')], "o", Action::Open, "open another map", "open"),
    bind(
        &[ch('w')],
        "w",
        Action::Save,
        "save the map (asks for a name for a built-in map)",
        "save",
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

/// Keys inside the panels and questions.
pub const PANEL_KEYS: &[(&str, &str)] = &[
    ("↑ ↓ j k", "panel, picker: choose a line"),
    ("← → h l - +", "parameters: change the value"),
    ("Enter", "picker: open the map; name: save"),
    ("Esc", "close the panel, cancel a carried block"),
    ("y", "confirm a question (any other key says no)"),
];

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
    KEYS.iter()
        .find(|b| b.chords.iter().any(|c| c.matches(key)))
        .map_or(Action::Nothing, |b| b.action)
}

/// The key bar entries: (keys, short name).
pub fn bar() -> impl Iterator<Item = (&'static str, &'static str)> {
    KEYS.iter()
        .filter(|b| !b.bar.is_empty())
        .map(|b| (b.keys.split(' ').next().unwrap_or(b.keys), b.bar))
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
    for (k, h) in PANEL_KEYS {
        s.push_str(&format!("| `{}` | {} |\n", k.replace(' ', "` `"), h));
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
    fn every_key_is_bound_once() {
        let mut seen = Vec::new();
        for b in KEYS {
            for c in b.chords {
                assert!(!seen.contains(c), "{c:?} bound twice");
                seen.push(*c);
            }
        }
    }

    #[test]
    fn ctrl_r_is_redo_and_r_is_rerun() {
        let r = KeyEvent::new(KeyCode::Char('r'), KeyModifiers::NONE);
        let cr = KeyEvent::new(KeyCode::Char('r'), KeyModifiers::CONTROL);
        assert_eq!(lookup(&r), Action::Rerun);
        assert_eq!(lookup(&cr), Action::Redo);
    }
}
