//! The parameters panel and the map picker: their keys, typed values and
//! clicks, as changes of the app's state.

use std::path::Path;

use evopath_engine::map::{Map, Source};

use super::super::action::Action;
use super::super::params::PARAMS;
use super::super::picker;
use super::{App, Modal, Question};

impl App {
    pub(super) fn update_params(&mut self, action: Action, selected: usize) {
        let n = PARAMS.len();
        let selected = selected.min(n.saturating_sub(1));
        match action {
            Action::Up => self.params_go((selected + n - 1) % n),
            Action::Down => self.params_go((selected + 1) % n),
            Action::Left => self.params_step(selected, -1),
            Action::Right => self.params_step(selected, 1),
            Action::Select => {
                if let Some(p) = PARAMS.get(selected) {
                    self.modal = Modal::Params {
                        selected,
                        entry: Some((p.show)(&self.map)),
                    };
                }
            }
            Action::Close => {
                self.coalesce = None;
                self.modal = Modal::None
            }
            _ => {}
        }
    }

    fn params_go(&mut self, row: usize) {
        self.params_row = row;
        self.coalesce = None;
        self.modal = Modal::Params {
            selected: row,
            entry: None,
        };
    }

    /// Step the setting of panel row `selected`; presses in a row on one
    /// row are one undo step.
    fn params_step(&mut self, selected: usize, dir: i32) {
        let Some(p) = PARAMS.get(selected) else {
            return;
        };
        self.status = None;
        let mut refused = None;
        let step = |m: &mut Map| {
            if !(p.step)(m, dir) {
                return false;
            }
            match (p.check)(m) {
                Ok(()) => true,
                Err(e) => {
                    refused = Some(e);
                    false
                }
            }
        };
        let joins = self.coalesce == Some((selected, self.history.count()));
        let changed = if joins {
            self.edit_joined(step)
        } else {
            self.edit(step)
        };
        if changed {
            self.coalesce = Some((selected, self.history.count()));
        }
        if let Some(e) = refused {
            self.status = Some(format!("{}: {e}", p.key));
        }
    }

    /// Typing a value for a panel row: Enter sets it through the map file's
    /// own reading of the key (so the panel refuses what a file refuses).
    pub(super) fn update_entry(&mut self, action: Action, selected: usize, mut text: String) {
        let keep = |text| Modal::Params {
            selected,
            entry: Some(text),
        };
        match action {
            Action::Type(c) => {
                text.push(c);
                self.modal = keep(text);
            }
            Action::Backspace => {
                text.pop();
                self.modal = keep(text);
            }
            Action::Close => {
                self.modal = Modal::Params {
                    selected,
                    entry: None,
                }
            }
            Action::Select => {
                let Some(p) = PARAMS.get(selected) else {
                    return;
                };
                let value = text.trim();
                // A word (a mode, an encoding) is a TOML string.
                let set = self
                    .map
                    .with_setting(p.key, value)
                    .or_else(|e| {
                        self.map
                            .with_setting(p.key, &format!("{value:?}"))
                            .map_err(|_| e)
                    })
                    .map_err(|e| e.to_string())
                    .and_then(|m| (p.check)(&m).map(|()| m));
                match set {
                    Ok(map) => {
                        self.coalesce = None;
                        if !self.edit(|m| {
                            *m = map;
                            true
                        }) {
                            self.status = Some(format!("{} is already {value}", p.key));
                        }
                        self.modal = Modal::Params {
                            selected,
                            entry: None,
                        };
                    }
                    Err(e) => {
                        self.status = Some(format!("{}: {e}", p.key));
                        self.modal = keep(text);
                    }
                }
            }
            _ => self.modal = keep(text),
        }
    }

    pub(super) fn update_picker(
        &mut self,
        action: Action,
        entries: Vec<Source>,
        selected: usize,
        mut text: String,
    ) {
        let view = picker::matching(&entries, &text);
        let n = view.len().max(1);
        let mut selected = selected.min(n - 1);
        match action {
            Action::Up => selected = (selected + n - 1) % n,
            Action::Down => selected = (selected + 1) % n,
            Action::Type(c) => {
                text.push(c);
                selected = 0;
            }
            Action::Backspace => {
                text.pop();
                selected = 0;
            }
            Action::Complete => {
                text = picker::complete(&text);
                selected = 0;
            }
            Action::Pick(i) if i < view.len() && i != selected => selected = i,
            Action::Pick(i) if i < view.len() => return self.pick(entries[view[i]].clone()),
            Action::Select => {
                let chosen = match view.get(selected) {
                    Some(i) => entries.get(*i).cloned(),
                    None => picker::typed(&text),
                };
                match chosen {
                    Some(source) => return self.pick(source),
                    None => self.status = Some("no map matches: type a path".into()),
                }
            }
            Action::Close => {
                self.modal = Modal::None;
                return;
            }
            _ => {}
        }
        self.modal = Modal::Picker {
            entries,
            selected,
            text,
        };
    }

    /// Open a map chosen in the picker (asking first if edits are unsaved).
    fn pick(&mut self, source: Source) {
        self.modal = Modal::None;
        if self.dirty() {
            self.modal = Modal::Question(Question::Open(source));
        } else {
            self.open(source);
        }
    }

    /// Whether `source` is the map that is open.
    pub fn is_open(&self, source: &Source) -> bool {
        match source {
            Source::Builtin(_) => *source == self.source,
            Source::File(p) => self.is_source(p),
        }
    }

    pub(super) fn remember(&self, path: &Path) {
        if let Some(file) = &self.options.recent {
            picker::remember(file, path);
        }
    }
}
