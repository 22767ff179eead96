//! The map picker: the built-in maps, the map files of the current folder
//! and of the maps folder and the recent files (`tui/picker.rs` finds
//! them), filtered by what is typed; Enter or a second click opens the
//! chosen one (asking first when there are unsaved edits; for a Moving AI
//! `.map` with scenarios beside it, which problem).

use ratatui::Frame;
use ratatui::layout::Rect;

use evopath_engine::map::Source;

use super::super::action::Action;
use super::super::app::Options;
use super::super::component::{Queue, Request};
use super::super::document::{Document, Opening};
use super::super::picker;
use super::super::theme::Theme;
use super::super::ui::picker::{self as view, PickerView};
use super::PopupState;
use super::Question;
use crate::benchmark;

#[derive(Clone, Debug, PartialEq)]
pub struct MapPicker {
    entries: Vec<Source>,
    /// The chosen line of the entries that match `text`.
    selected: usize,
    /// A typed path, or part of a name that filters the list.
    text: String,
}

impl MapPicker {
    /// The picker on what `options` say to list, the open map chosen.
    pub fn new(options: &Options, doc: &Document) -> Self {
        let recent = options
            .recent
            .as_deref()
            .map(picker::load_recent)
            .unwrap_or_default();
        let entries = picker::entries(&options.maps_dir, &recent);
        // The open map is chosen first (and marked in the list).
        let selected = entries.iter().position(|e| doc.is_open(e)).unwrap_or(0);
        MapPicker {
            entries,
            selected,
            text: String::new(),
        }
    }

    pub fn entries(&self) -> &[Source] {
        &self.entries
    }

    pub fn selected(&self) -> usize {
        self.selected
    }

    pub fn text(&self) -> &str {
        &self.text
    }

    pub fn event(&mut self, action: Action, doc: &Document, q: &mut Queue) -> PopupState {
        let shown = picker::matching(&self.entries, &self.text);
        let n = shown.len().max(1);
        self.selected = self.selected.min(n - 1);
        match action {
            Action::Up => self.selected = (self.selected + n - 1) % n,
            Action::Down => self.selected = (self.selected + 1) % n,
            Action::Type(c) => {
                self.text.push(c);
                self.selected = 0;
            }
            Action::Backspace => {
                self.text.pop();
                self.selected = 0;
            }
            Action::Complete => {
                let (text, candidates) = picker::complete(&self.text);
                self.text = text;
                self.selected = 0;
                // An ambiguous start: which names it could go on to.
                if !candidates.is_empty() {
                    q.push(Request::Say(format!(
                        "Tab: {} names go on from here: {}",
                        candidates.len(),
                        candidates.join("  ")
                    )));
                }
            }
            Action::Pick(i) if i < shown.len() && i != self.selected => self.selected = i,
            Action::Pick(i) if i < shown.len() => {
                return choose(self.entries[shown[i]].clone(), doc, q);
            }
            Action::Select => {
                let chosen = match shown.get(self.selected) {
                    Some(i) => self.entries.get(*i).cloned(),
                    None => picker::typed(&self.text),
                };
                match chosen {
                    // A folder opens in the picker: its map files listed.
                    Some(Source::File(dir)) if dir.is_dir() => self.enter(&dir, q),
                    Some(source) => return choose(source, doc, q),
                    None => q.push(Request::Say("no map matches: type a path".into())),
                }
            }
            Action::Close => return PopupState::Closed,
            _ => {}
        }
        PopupState::Open
    }

    /// Show the map files of the folder `dir` (typed as `dir/`, which
    /// filters the list to them).
    fn enter(&mut self, dir: &std::path::Path, q: &mut Queue) {
        let mut text = dir.display().to_string();
        if !text.ends_with('/') {
            text.push('/');
        }
        let files = picker::maps_in(dir);
        if files.is_empty() {
            q.push(Request::Say(format!("{text} holds no map files (*.toml)")));
        }
        for f in files {
            let known = (self.entries.iter()).any(|e| matches!(e, Source::File(p) if *p == f));
            if !known {
                self.entries.push(Source::File(f));
            }
        }
        self.text = text;
        self.selected = 0;
    }

    /// The picker's box in `body`.
    fn area(&self, body: Rect) -> Rect {
        view::area(body, self.entries.len())
    }

    /// The list's rows and the first entry shown in them.
    pub fn list(&self, body: Rect) -> (Rect, usize) {
        view::list(self.area(body), &self.entries, &self.text, self.selected)
    }

    pub fn draw(&self, f: &mut Frame, body: Rect, theme: Theme, doc: &Document) {
        let view = PickerView {
            picker: self,
            open: self.entries.iter().position(|e| doc.is_open(e)),
            theme,
        };
        f.render_widget(&view, self.area(body));
    }
}

/// A map chosen in the picker: a `.map` file with scenarios beside it
/// asks which problem first; any other opens.
fn choose(source: Source, doc: &Document, q: &mut Queue) -> PopupState {
    match &source {
        Source::File(p)
            if benchmark::is_benchmark(p) && benchmark::scenarios_beside(p).is_file() =>
        {
            q.push(Request::AskProblem(source.into()));
            PopupState::Closed
        }
        _ => pick(source.into(), doc, q),
    }
}

/// Open a map (asking first if edits are unsaved).
pub(super) fn pick(opening: Opening, doc: &Document, q: &mut Queue) -> PopupState {
    q.push(if doc.dirty() {
        Request::Ask(Question::Open(opening))
    } else {
        Request::Open(opening)
    });
    PopupState::Closed
}
