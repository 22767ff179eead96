//! The parameters panel: a row a setting of the parameter table
//! (`tui/params.rs`); left and right step the chosen one (presses in a row
//! on one row are one undo step), Enter types a value, read as the map file
//! reads that key.

use ratatui::Frame;
use ratatui::layout::Rect;

use evopath_engine::map::Map;

use super::super::action::Action;
use super::super::component::{Queue, Request};
use super::super::document::Document;
use super::super::params::params;
use super::super::theme::Theme;
use super::super::ui::{self, params::ParamsView};
use super::PopupState;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamsPanel {
    selected: usize,
    /// A value being typed for the selected row.
    entry: Option<String>,
    /// The entry still holds the old value, shown selected: the first key
    /// replaces it (as in every form), Backspace clears it.
    fresh: bool,
    /// The row whose last change is the newest undo step, and the
    /// history's count at that time: further presses on the row join it.
    coalesce: Option<(usize, u64)>,
}

impl ParamsPanel {
    /// The panel open on row `selected`.
    pub fn at(selected: usize) -> Self {
        ParamsPanel {
            selected,
            entry: None,
            fresh: false,
            coalesce: None,
        }
    }

    pub fn selected(&self) -> usize {
        self.selected
    }

    /// The value being typed, if one is.
    pub fn entry(&self) -> Option<&str> {
        self.entry.as_deref()
    }

    /// The entry holds the old value, selected: the first key replaces it.
    pub fn fresh(&self) -> bool {
        self.fresh
    }

    /// A click on row `row`: it is chosen.
    pub fn choose(&mut self, row: usize) {
        if self.entry.is_none() && row < params().len() {
            self.go(row);
        }
    }

    pub fn event(&mut self, action: Action, doc: &mut Document, q: &mut Queue) -> PopupState {
        match self.entry.take() {
            Some(text) => {
                self.entry_event(action, text, doc, q);
                PopupState::Open
            }
            None => self.row_event(action, doc, q),
        }
    }

    /// Keys on the rows: choose a row, step its value, type one, close.
    fn row_event(&mut self, action: Action, doc: &mut Document, q: &mut Queue) -> PopupState {
        let n = params().len();
        self.selected = self.selected.min(n.saturating_sub(1));
        match action {
            Action::Up => self.go((self.selected + n - 1) % n),
            Action::Down => self.go((self.selected + 1) % n),
            Action::Left => self.step(-1, doc, q),
            Action::Right => self.step(1, doc, q),
            Action::Select => {
                self.entry = params().get(self.selected).map(|p| p.show(doc.map()));
                self.fresh = true;
            }
            Action::Pick(row) => self.choose(row),
            Action::Close => return PopupState::Closed,
            _ => {}
        }
        PopupState::Open
    }

    fn go(&mut self, row: usize) {
        self.selected = row;
        self.coalesce = None;
    }

    /// Step the setting of the selected row; presses in a row on one row
    /// are one undo step.
    fn step(&mut self, dir: i32, doc: &mut Document, q: &mut Queue) {
        let Some(p) = params().get(self.selected) else {
            return;
        };
        q.push(Request::Hush);
        let mut refused = None;
        let step = |m: &mut Map| {
            if !p.step(m, dir) {
                return false;
            }
            match p.check(m) {
                Ok(()) => true,
                Err(e) => {
                    refused = Some(e);
                    false
                }
            }
        };
        let joins = self.coalesce == Some((self.selected, doc.history_count()));
        let changed = if joins {
            doc.edit_joined(q, step)
        } else {
            doc.edit_cells(q, &[], step)
        };
        if changed {
            self.coalesce = Some((self.selected, doc.history_count()));
        }
        if let Some(e) = refused {
            q.push(Request::Say(named(p.key, &e)));
        }
    }

    /// Typing a value for the selected row: Enter sets it through the map
    /// file's own reading of the key (so the panel refuses what a file
    /// refuses); Esc goes back to the rows.
    fn entry_event(&mut self, action: Action, mut text: String, doc: &mut Document, q: &mut Queue) {
        let fresh = std::mem::take(&mut self.fresh);
        match action {
            Action::Type(c) if fresh => text = c.to_string(),
            Action::Type(c) => text.push(c),
            Action::Backspace if fresh => text.clear(),
            Action::Backspace => {
                text.pop();
            }
            Action::Close => return,
            Action::Select => {
                let Some(p) = params().get(self.selected) else {
                    return;
                };
                let value = text.trim();
                // A word (a mode, an encoding) is a TOML string.
                let map = doc.map();
                let set = map
                    .with_setting(p.key, value)
                    .or_else(|e| {
                        map.with_setting(p.key, &format!("{value:?}"))
                            .map_err(|_| e)
                    })
                    .map_err(|e| e.to_string())
                    .and_then(|m| p.check(&m).map(|()| m));
                match set {
                    Ok(map) => {
                        self.coalesce = None;
                        // A corrected value clears the error of the last.
                        q.push(Request::Hush);
                        if !doc.edit_cells(q, &[], |m| {
                            *m = map;
                            true
                        }) {
                            q.push(Request::Say(format!("{} is already {value}", p.key)));
                        }
                        return;
                    }
                    Err(e) => q.push(Request::Say(named(p.key, &e))),
                }
            }
            _ => self.fresh = fresh,
        }
        self.entry = Some(text);
    }

    /// The panel's box: on the right of `panel`, so the panes' left parts
    /// stay in view too.
    fn area(panel: Rect) -> Rect {
        let rows = u16::try_from(params().len()).unwrap_or(20) + 2;
        ui::right(panel, 102, rows)
    }

    /// The rows of settings on screen and the first shown, for the mouse.
    pub fn rows(&self, panel: Rect) -> (Rect, usize) {
        let a = Self::area(panel);
        let inner = Rect::new(
            a.x + 1,
            a.y + 1,
            a.width.saturating_sub(2),
            a.height.saturating_sub(2),
        );
        let first =
            ui::params::first_shown(self.selected, usize::from(inner.height), params().len());
        (inner, first)
    }

    pub fn draw(&self, f: &mut Frame, panel: Rect, theme: Theme, map: &Map) {
        let view = ParamsView {
            panel: self,
            map,
            theme,
        };
        f.render_widget(&view, Self::area(panel));
    }
}

/// An error about setting `key`, naming the key once: the map file's
/// messages name it already ("alpha must be a number, got \"three\"").
fn named(key: &str, error: &str) -> String {
    let last = key.rsplit('.').next().unwrap_or(key);
    if error.starts_with(key) || error.starts_with(&format!("{last} ")) {
        error.to_string()
    } else {
        format!("{key}: {error}")
    }
}
