//! A bordered pane around one map: one solver's path, or all three. Its
//! title names the solvers (and an infeasible path); the right of the
//! title says what goes on (planning, the drive's tick, the animation's
//! iteration, a failure). A solver whose run failed has its message and
//! place ("PS failed: <message> at <file:line>") written across the bottom
//! of the map.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget};

use evopath_engine::solver::Algorithm;

use super::super::drive::{Robots, short_state, state};
use super::Scene;
use super::grid::MapView;
use super::layout::Grid;

pub struct Pane<'a> {
    pub scene: Scene<'a>,
    pub grid: Grid,
    pub algorithms: &'a [Algorithm],
}

impl Pane<'_> {
    /// The solvers' names, each with "infeasible" when its path is.
    fn title(&self) -> Vec<Span<'static>> {
        let scene = &self.scene;
        let theme = &scene.theme;
        let mut title = vec![Span::raw(" ")];
        let infeasible = |a: &Algorithm| {
            !scene.animation.is_on()
                && scene.robots.is_none()
                && (scene.answer(*a).run.as_ref()).is_some_and(|r| !r.breakdown.feasible)
        };
        for a in self.algorithms {
            title.push(Span::styled(
                format!("{} {} ", theme.glyph(*a), a.name().to_uppercase()),
                theme.solver(*a),
            ));
            if infeasible(a) {
                let text = if self.algorithms.len() > 1 {
                    "infeasible "
                } else {
                    "INFEASIBLE: crosses obstacles "
                };
                title.push(Span::styled(text, theme.warning()));
            }
        }
        if self.algorithms.len() > 1 {
            title.push(Span::styled("overlay ", theme.title()));
        }
        title
    }

    /// The right of the title: what goes on in the pane.
    fn status(&self, room: usize) -> Span<'static> {
        let scene = &self.scene;
        let theme = &scene.theme;
        let planning = (self.algorithms.iter()).any(|a| scene.answer(*a).planning);
        let failed = (self.algorithms.iter()).find(|a| scene.answer(**a).error.is_some());
        if let Some(robots) = scene.robots {
            self.drive_status(robots, room)
        } else if let Some(a) = failed {
            // The message itself is written in the pane (a title cuts it).
            let text = match self.algorithms {
                [_] => " failed ".to_string(),
                _ => format!(" {} failed ", a.name().to_uppercase()),
            };
            Span::styled(text, theme.warning())
        } else if planning {
            Span::styled(format!(" planning{} ", theme.ellipsis()), theme.planning())
        } else if scene.animation.is_on() {
            Span::styled(self.animation_status(), theme.planning())
        } else {
            Span::raw("")
        }
    }

    /// The drive's clock, and where a single solver's robot stands; as
    /// much of it as fits in `room` beside the solver's name.
    fn drive_status(&self, robots: &Robots, room: usize) -> Span<'static> {
        let theme = &self.scene.theme;
        let tick = robots.clock();
        let wait = if robots.stepping {
            theme.ellipsis()
        } else {
            ""
        };
        let mut style = theme.planning();
        let mut texts = Vec::new();
        if let [a] = self.algorithms
            && let Some(d) = robots.drive(*a)
        {
            let state = state(d);
            if robots.last_tick().is_some() {
                texts.push(format!(" {tick} · {state}{wait} "));
            }
            texts.push(format!(" {state}{wait} "));
            texts.push(format!(" {}{wait} ", short_state(d)));
            if d.waiting() {
                style = theme.warning();
            }
        }
        texts.push(format!(" {tick}{wait} "));
        let text = texts
            .iter()
            .find(|t| t.chars().count() <= room)
            .or(texts.last())
            .cloned()
            .unwrap_or_default();
        Span::styled(text, style)
    }

    /// One solver: which of its iterations is on screen, and its best so
    /// far at that frame (the chart's curve up to the frame's evaluations).
    fn animation_status(&self) -> String {
        let scene = &self.scene;
        let [a] = self.algorithms else {
            return match scene.animation.frame() {
                Some(k) => format!(" iteration {k} "),
                None => " animating ".to_string(),
            };
        };
        let answer = scene.answer(*a);
        let (Some(f), Some(i)) = (
            scene.frame_of(*a),
            scene.animation.iteration_of(scene.planning, *a),
        ) else {
            return " animating ".to_string();
        };
        let best = (answer.curve.iter())
            .take_while(|b| b.evaluations <= f.evaluations)
            .last()
            .map(|b| format!(" · best {:.3}", b.objective))
            .unwrap_or_default();
        format!(" iteration {i}{best} ")
    }

    /// The failures of this pane's solvers, whole, across the bottom rows
    /// of the map (a title would cut them).
    fn failures(&self, buf: &mut Buffer) {
        let scene = &self.scene;
        let area = self.grid.area.intersection(buf.area);
        let lines: Vec<Line> = (self.algorithms.iter())
            .filter_map(|a| scene.answer(*a).error.as_deref())
            .flat_map(|e| wrap(e, usize::from(area.width)))
            .map(|l| Line::styled(l, scene.theme.warning()))
            .collect();
        if lines.is_empty() || area.is_empty() {
            return;
        }
        let rows = u16::try_from(lines.len())
            .unwrap_or(u16::MAX)
            .min(area.height);
        let at = Rect::new(area.x, area.bottom() - rows, area.width, rows);
        Clear.render(at, buf);
        Paragraph::new(lines).render(at, buf);
    }
}

/// `text` in lines of at most `width` characters, broken between words
/// (a word longer than a line is cut).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let width = width.max(1);
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let mut word: Vec<char> = word.chars().collect();
        loop {
            let used = line.chars().count();
            let gap = usize::from(used > 0);
            if used + gap + word.len() <= width {
                if gap == 1 {
                    line.push(' ');
                }
                line.extend(word.iter());
                break;
            }
            if used > 0 {
                lines.push(std::mem::take(&mut line));
                continue;
            }
            let rest = word.split_off(width);
            lines.push(word.into_iter().collect());
            word = rest;
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

impl Widget for &Pane<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let title = self.title();
        let used: usize = title.iter().map(|s| s.content.chars().count()).sum();
        let room = usize::from(area.width).saturating_sub(used + 3);
        Block::bordered()
            .border_style(self.scene.theme.border())
            .title(Line::from(title))
            .title_top(Line::from(self.status(room)).right_aligned())
            .render(area, buf);
        let view = MapView {
            scene: self.scene,
            grid: self.grid,
            algorithms: self.algorithms,
        };
        (&view).render(self.grid.area, buf);
        self.failures(buf);
    }
}

#[cfg(test)]
mod tests {
    use super::wrap;

    #[test]
    fn wrapped_lines_keep_every_word_within_the_width() {
        let text = "PS failed: injected panic at src/tui/worker.rs:123";
        let lines = wrap(text, 24);
        assert!(lines.iter().all(|l| l.chars().count() <= 24), "{lines:?}");
        assert_eq!(lines.join(" "), text);
        assert_eq!(wrap("abcdefgh", 3), ["abc", "def", "gh"]);
        assert!(wrap("", 5).is_empty());
    }
}
