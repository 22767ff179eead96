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

/// The keys of one panel or question: one table feeds its key handling,
/// its key bar and its part of the help page.
pub struct Panel {
    pub focus: Focus,
    /// The heading of its part of the help page.
    pub name: &'static str,
    pub keys: &'static [Binding],
}

mod panels;
mod tables;

pub use panels::{HELP, MESSAGES, NEW_MAP, PANELS, PARAMS, PICKER, QUESTION, TEXT};
use tables::{BAR, ZOOM_BAR};
pub use tables::{KEYS, MOUSE};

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
        Focus::NewMap => NEW_MAP,
        Focus::Messages => MESSAGES,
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

/// The key bar entries of the main screen: (keys, short name); with the
/// zoom's after the obstacle's when the map is `zoomable` (larger than the
/// panes).
pub fn bar(zoomable: bool) -> impl Iterator<Item = (&'static str, &'static str)> {
    let zoom: &[Action] = if zoomable { ZOOM_BAR } else { &[] };
    let (front, back) = BAR.split_at(3.min(BAR.len()));
    front
        .iter()
        .chain(zoom)
        .chain(back)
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
