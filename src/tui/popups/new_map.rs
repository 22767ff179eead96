//! The new-map form of `N`: a size, what the map holds (empty, random
//! obstacles at a density, a maze, rooms: the suite's generators) and a
//! seed; Enter makes it, with start and target where a path joins them.

use ratatui::Frame;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget};

use evopath_engine::map::Map;
use evopath_engine::suite::{self, Layout, NEW_MAP_SIDES};

use super::super::action::Action;
use super::super::component::{Queue, Request};
use super::super::theme::Theme;
use super::super::ui::centred;
use super::PopupState;
use super::Question;

/// The kinds of map the form makes, in the order ←→ steps through them.
const KINDS: [&str; 4] = ["empty", "random", "maze", "rooms"];

/// The form's rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Row {
    Width,
    Height,
    Kind,
    Density,
    Seed,
}

const ROWS: [Row; 5] = [Row::Width, Row::Height, Row::Kind, Row::Density, Row::Seed];

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NewMapForm {
    row: usize,
    width: usize,
    height: usize,
    /// An index into [`KINDS`].
    kind: usize,
    /// Obstacle density of a random map, in percent.
    density: usize,
    seed: u64,
    /// Digits typed for the chosen row, not yet taken.
    typed: Option<String>,
    /// The largest size that this screen shows (in the overlay view).
    max: (usize, usize),
}

/// The largest map a `width` x `height` terminal shows in the overlay
/// view (one grid of 2 x 1 character cells), within the engine's sides.
pub fn largest_for(width: u16, height: u16) -> (usize, usize) {
    let (lo, hi) = (*NEW_MAP_SIDES.start(), *NEW_MAP_SIDES.end());
    let w = (usize::from(width).saturating_sub(2) / 2).clamp(lo, hi);
    let h = usize::from(height).saturating_sub(12).clamp(lo, hi);
    (w, h)
}

impl NewMapForm {
    /// The form with the open map's size (within what the screen shows)
    /// and a maze, seed 1.
    pub fn new(map: &Map, max: (usize, usize)) -> Self {
        let lo = *NEW_MAP_SIDES.start();
        NewMapForm {
            row: 2,
            width: map.width().clamp(lo, max.0),
            height: map.height().clamp(lo, max.1),
            kind: 2,
            density: 25,
            seed: 1,
            typed: None,
            max,
        }
    }

    /// The layout chosen.
    pub fn layout(&self) -> Layout {
        match self.kind {
            0 => Layout::Empty,
            1 => Layout::Random(self.density as f64 / 100.0),
            2 => Layout::Maze,
            _ => Layout::Rooms,
        }
    }

    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// ↑↓ choose a row, ←→ change it, digits type a number, Enter makes
    /// the map (asking first if the open one has unsaved edits), Esc
    /// cancels.
    pub fn event(&mut self, action: Action, dirty: bool, q: &mut Queue) -> PopupState {
        match action {
            Action::Up => self.go(self.row + ROWS.len() - 1, q),
            Action::Down => self.go(self.row + 1, q),
            Action::Left => self.step(-1),
            Action::Right => self.step(1),
            Action::Type(c) if c.is_ascii_digit() && ROWS[self.row] != Row::Kind => {
                self.typed.get_or_insert_with(String::new).push(c);
            }
            Action::Type(_) => q.push(Request::Say(
                "type digits for a number; ←→ change the kind".into(),
            )),
            Action::Backspace => {
                if let Some(t) = &mut self.typed {
                    t.pop();
                }
            }
            Action::Select => {
                self.take_typed(q);
                return self.make(dirty, q);
            }
            Action::Close => {
                q.push(Request::Say("no new map".into()));
                return PopupState::Closed;
            }
            _ => {}
        }
        PopupState::Open
    }

    /// Another row: the digits typed for this one are taken first.
    fn go(&mut self, row: usize, q: &mut Queue) {
        self.take_typed(q);
        self.row = row % ROWS.len();
    }

    /// Take the digits typed for the chosen row, within its range.
    fn take_typed(&mut self, q: &mut Queue) {
        let Some(text) = self.typed.take() else {
            return;
        };
        let Ok(n) = text.parse::<u64>() else {
            return;
        };
        let lo = *NEW_MAP_SIDES.start() as u64;
        let side = |n: u64, max: usize| -> usize {
            usize::try_from(n.clamp(lo, max as u64)).unwrap_or(max)
        };
        let said = match ROWS[self.row] {
            Row::Width => {
                self.width = side(n, self.max.0);
                (self.width as u64 != n).then(|| {
                    format!(
                        "width {}: {lo} to {} on this screen",
                        self.width, self.max.0
                    )
                })
            }
            Row::Height => {
                self.height = side(n, self.max.1);
                (self.height as u64 != n).then(|| {
                    format!(
                        "height {}: {lo} to {} on this screen",
                        self.height, self.max.1
                    )
                })
            }
            Row::Density => {
                self.density = usize::try_from(n.min(60)).unwrap_or(60);
                (n > 60).then(|| "density 60%: at most 60% of the cells".to_string())
            }
            Row::Seed => {
                self.seed = n;
                None
            }
            Row::Kind => None,
        };
        if let Some(s) = said {
            q.push(Request::Say(s));
        }
    }

    fn step(&mut self, by: i64) {
        self.typed = None;
        let lo = *NEW_MAP_SIDES.start();
        let add = |v: usize, lo: usize, hi: usize| -> usize {
            let v = i64::try_from(v).unwrap_or(0) + by;
            usize::try_from(v.max(0)).unwrap_or(0).clamp(lo, hi)
        };
        match ROWS[self.row] {
            Row::Width => self.width = add(self.width, lo, self.max.0),
            Row::Height => self.height = add(self.height, lo, self.max.1),
            Row::Kind => {
                let n = KINDS.len() as i64;
                let k = (i64::try_from(self.kind).unwrap_or(0) + by).rem_euclid(n);
                self.kind = usize::try_from(k).unwrap_or(0);
            }
            // Density in steps of 5%.
            Row::Density => {
                let d = i64::try_from(self.density).unwrap_or(0) + 5 * by;
                self.density = usize::try_from(d.clamp(0, 60)).unwrap_or(0);
            }
            Row::Seed => self.seed = self.seed.saturating_add_signed(by),
        }
    }

    /// Make the map and hand it to the app.
    fn make(&self, dirty: bool, q: &mut Queue) -> PopupState {
        match suite::new_map(self.width, self.height, self.layout(), self.seed) {
            Ok(map) => {
                let map = Box::new(map);
                q.push(if dirty {
                    Request::Ask(Question::New(map))
                } else {
                    Request::Create(map)
                });
                PopupState::Closed
            }
            Err(e) => {
                q.push(Request::Say(e));
                PopupState::Open
            }
        }
    }

    /// The value of a row, as shown.
    fn value(&self, row: Row) -> String {
        match row {
            Row::Width => self.width.to_string(),
            Row::Height => self.height.to_string(),
            Row::Kind => KINDS[self.kind].to_string(),
            Row::Density => format!("{}%", self.density),
            Row::Seed => self.seed.to_string(),
        }
    }

    fn note(&self, row: Row) -> String {
        let lo = NEW_MAP_SIDES.start();
        match row {
            Row::Width => format!("{lo} to {} on this screen", self.max.0),
            Row::Height => format!("{lo} to {} on this screen", self.max.1),
            Row::Kind => KINDS.join(", "),
            Row::Density if self.kind == 1 => "of the cells, in blocks of 1-4 (0 to 60)".into(),
            Row::Density => "random maps only".into(),
            Row::Seed => "the same seed makes the same map".into(),
        }
    }

    pub fn draw(&self, f: &mut Frame, body: Rect, theme: Theme) {
        let view = NewMapView { form: self, theme };
        f.render_widget(&view, centred(body, 64, 9));
    }
}

struct NewMapView<'a> {
    form: &'a NewMapForm,
    theme: Theme,
}

impl Widget for &NewMapView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        Clear.render(area, buf);
        let (form, t) = (self.form, &self.theme);
        let names = ["width", "height", "kind", "density", "seed"];
        let mut lines: Vec<Line> = ROWS
            .iter()
            .zip(names)
            .enumerate()
            .map(|(i, (row, name))| {
                let chosen = i == form.row;
                let style = if chosen { t.selected() } else { t.dialog() };
                let value = match &form.typed {
                    Some(text) if chosen => format!("{text}_"),
                    _ => form.value(*row),
                };
                Line::from(vec![
                    Span::styled(format!(" {name:<8}"), style),
                    Span::styled(format!("{value:>8} "), style),
                    Span::styled(format!(" {}", form.note(*row)), t.key_text()),
                ])
            })
            .collect();
        lines.push(Line::raw(""));
        lines.push(Line::styled(
            " Enter makes the map (start and target joined by a path)",
            t.key_text(),
        ));
        Paragraph::new(lines)
            .block(
                Block::bordered()
                    .border_style(t.border())
                    .title(" new map (↑↓ choose, ←→ change, digits type, Esc cancels) "),
            )
            .render(area, buf);
    }
}
