//! A bordered pane around one map: one solver's path, or all three.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Widget};

use evopath_engine::solver::Algorithm;

use super::super::app::App;
use super::grid::MapView;
use super::layout::Grid;

pub struct Pane<'a> {
    pub app: &'a App,
    pub grid: Grid,
    pub algorithms: &'a [Algorithm],
}

impl Widget for &Pane<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.app;
        let theme = &app.theme;
        let mut title = vec![Span::raw(" ")];
        let infeasible = |a: &Algorithm| {
            app.animation.is_none()
                && app.drive.is_none()
                && app.slots[*a as usize]
                    .run
                    .as_ref()
                    .is_some_and(|r| !r.breakdown.feasible)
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
        let planning = self
            .algorithms
            .iter()
            .any(|a| app.slots[*a as usize].planning);
        let failed = self
            .algorithms
            .iter()
            .find_map(|a| app.slots[*a as usize].error.as_deref());
        let right = if let Some(drives) = &app.drive {
            // The drive's clock, and where a single solver's robot stands;
            // as much of it as fits beside the solver's name.
            let tick = format!("tick {}", drives.ticks);
            let wait = if drives.stepping {
                theme.ellipsis()
            } else {
                ""
            };
            let mut style = theme.planning();
            let mut texts = Vec::new();
            if let [a] = self.algorithms
                && let Some(d) = drives.drive(*a)
            {
                let state = super::super::drive::state(d);
                texts.push(format!(" {tick} · {state}{wait} "));
                texts.push(format!(" {state}{wait} "));
                texts.push(format!(" {}{wait} ", super::super::drive::short_state(d)));
                if d.waiting() {
                    style = theme.warning();
                }
            }
            texts.push(format!(" {tick}{wait} "));
            let used: usize = title.iter().map(|s| s.content.chars().count()).sum();
            let room = usize::from(area.width).saturating_sub(used + 3);
            let text = texts
                .iter()
                .find(|t| t.chars().count() <= room)
                .or(texts.last())
                .cloned()
                .unwrap_or_default();
            Span::styled(text, style)
        } else if let Some(e) = failed {
            Span::styled(format!(" {e} "), theme.warning())
        } else if planning {
            Span::styled(format!(" planning{} ", theme.ellipsis()), theme.planning())
        } else if let Some(i) = app.animation {
            // One solver: which of its iterations is on screen.
            let frame = match self.algorithms {
                [a] => {
                    let frames = &app.slots[*a as usize].frames;
                    frames.get(i.min(frames.len().saturating_sub(1)))
                }
                _ => None,
            };
            let text = match (frame, self.algorithms) {
                (Some(f), [a]) => {
                    // The best so far at this frame: the chart's curve up to
                    // the frame's evaluations.
                    let best = app.slots[*a as usize]
                        .curve
                        .iter()
                        .take_while(|b| b.evaluations <= f.evaluations)
                        .last()
                        .map(|b| format!(" · best {:.3}", b.objective))
                        .unwrap_or_default();
                    format!(" iteration {}{best} ", f.iteration)
                }
                _ => " animating ".to_string(),
            };
            Span::styled(text, theme.planning())
        } else {
            Span::raw("")
        };
        Block::bordered()
            .border_style(theme.border())
            .title(Line::from(title))
            .title_top(Line::from(right).right_aligned())
            .render(area, buf);
        let view = MapView {
            app,
            grid: self.grid,
            algorithms: self.algorithms,
        };
        (&view).render(self.grid.area, buf);
    }
}
