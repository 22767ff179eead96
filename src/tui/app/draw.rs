//! The screen, drawn from the parts: the layout first, then each part's
//! widget in its area, then the open popup over them.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::widgets::{Paragraph, Wrap};

use evopath_engine::solver::Algorithm;

use super::super::action::Focus;
use super::super::keys;
use super::super::planning::refined_reference;
use super::super::ui::layout::{self, Screen, View};
use super::super::ui::{
    self, Scene, chart, drives, keybar, legend, minimap, pane, readout, status,
};
use super::super::ui::{title, too_small};
use super::App;

impl App {
    /// Where everything goes on a screen of `area`.
    pub fn layout(&self, area: Rect) -> Screen {
        let mut s = layout::compute(area, self.document.map(), self.viewport.look());
        let body = ui::body(area);
        s.list = (self.popups).picker_list((body, panel_area(body, s.readout)));
        s
    }

    fn scene(&self) -> Scene<'_> {
        Scene {
            map: self.document.map(),
            planning: &self.planning,
            animation: &self.animation,
            robots: self.drive.robots(),
            editor: &self.editor,
            viewport: &self.viewport,
            overview: self.document.overview(),
            theme: self.theme(),
        }
    }

    /// Draw the whole screen as laid out in `screen`.
    pub fn draw(&self, f: &mut Frame, screen: &Screen) {
        let area = f.area();
        if let Some(need) = screen.too_small {
            return self.draw_too_small(f, need);
        }
        let theme = self.theme();
        let title = title::TitleBar {
            document: &self.document,
            seed: self.planning.seed(),
            planned_m: self.planning.planned_m(),
            theme,
        };
        f.render_widget(&title, screen.title);
        self.draw_panes(f, screen);
        self.draw_results(f, screen);
        self.draw_legend(f, screen);
        let line = status::StatusLine {
            scene: self.scene(),
            message: self.status.message(),
            view: screen
                .zooms
                .zoomable()
                .then(|| screen.grids.first().copied())
                .flatten(),
        };
        // A long message goes on over the key bar's row while it is up.
        let wraps = self.focus() == Focus::Main && line.rows(screen.status.width) > 1;
        if wraps && screen.keybar.y == screen.status.bottom() {
            f.render_widget(&line, screen.status.union(screen.keybar));
        } else {
            f.render_widget(&line, screen.status);
            let entries = match self.focus() {
                Focus::Main => keys::bar(screen.zooms.zoomable()).collect(),
                _ => keys::bar_of(self.popups.commands()).collect(),
            };
            f.render_widget(&keybar::KeyBar { entries, theme }, screen.keybar);
        }
        let body = ui::body(area);
        let panel = panel_area(body, screen.readout);
        self.popups.draw(f, (body, panel), theme, &self.document);
    }

    /// Below the minimum size: what it needs, and the help page and
    /// questions (quit?) still.
    fn draw_too_small(&self, f: &mut Frame, need: (u16, u16)) {
        let area = f.area();
        let map = self.document.map();
        let overlay = Some(layout::min_size_in(map, View::Overlay)).filter(|(w, h)| {
            self.viewport.view() == View::Panes && area.width >= *w && area.height >= *h
        });
        let theme = self.theme();
        let widget = too_small::TooSmall {
            need,
            overlay,
            theme,
        };
        f.render_widget(&widget, area);
        if self.popups.shows_when_too_small() {
            self.popups.draw(f, (area, area), theme, &self.document);
        }
    }

    /// A pane a solver, or all three on one grid.
    fn draw_panes(&self, f: &mut Frame, screen: &Screen) {
        let scene = self.scene();
        let panes = screen.panes.iter().zip(&screen.grids);
        match self.viewport.view() {
            View::Panes => {
                for ((area, grid), a) in panes.zip(&Algorithm::ALL) {
                    let algorithms = std::slice::from_ref(a);
                    let pane = pane::Pane {
                        scene,
                        grid: *grid,
                        algorithms,
                    };
                    f.render_widget(&pane, *area);
                }
            }
            View::Overlay => {
                if let Some((area, grid)) = panes.into_iter().next() {
                    let pane = pane::Pane {
                        scene,
                        grid: *grid,
                        algorithms: &Algorithm::ALL,
                    };
                    f.render_widget(&pane, *area);
                }
            }
        }
        if let (Some(grid), Some(last)) = (screen.minimap, screen.grids.last()) {
            let map = minimap::Minimap {
                scene,
                grid,
                window: last.window,
            };
            f.render_widget(&map, grid.area);
        }
    }

    /// The results table (the drive's while it is on) and the chart, or a
    /// word where the chart does not fit.
    fn draw_results(&self, f: &mut Frame, screen: &Screen) {
        let theme = self.theme();
        let fixed_elapsed = self.options.fixed_elapsed;
        let refined = refined_reference(self.document.map());
        if let Some(robots) = self.drive.robots() {
            let table = drives::DriveReadout {
                robots,
                theme,
                fixed_elapsed,
            };
            f.render_widget(&table, screen.readout);
        } else {
            let table = readout::Readout {
                planning: &self.planning,
                animation: &self.animation,
                theme,
                fixed_elapsed,
                refined,
            };
            f.render_widget(&table, screen.readout);
        }
        if let Some(area) = screen.chart {
            let chart = chart::Convergence {
                planning: &self.planning,
                animation: &self.animation,
                theme,
                refined,
            };
            f.render_widget(&chart, area);
        } else if let Some(spare) = screen.spare {
            f.render_widget(
                Paragraph::new(
                    "the convergence chart needs a taller terminal, or press v for the overlay view",
                )
                .style(theme.key_text())
                .centered()
                .wrap(Wrap { trim: true }),
                Rect::new(spare.x, spare.y + spare.height / 2, spare.width, 1),
            );
        }
    }

    fn draw_legend(&self, f: &mut Frame, screen: &Screen) {
        let robots = self.drive.robots();
        let infeasible = match robots {
            Some(d) => d.drives().iter().any(|x| x.waiting()),
            None => self.planning.any_infeasible(),
        };
        let map = self.document.map();
        let on_end = |p: &evopath_engine::geometry::Point| {
            let c = map.cell_of_point(p);
            c == map.start || c == map.target
        };
        let under_ends = robots.is_none()
            && (self.planning.answers().iter())
                .filter_map(|s| s.run.as_ref())
                .any(|r| {
                    let pts = &r.breakdown.points;
                    let inner = pts.len().saturating_sub(1);
                    pts.iter().take(inner).skip(1).any(on_end)
                });
        let legend = legend::Legend {
            theme: self.theme(),
            candidates: self.animation.is_on(),
            infeasible,
            drive: robots.map(|_| !self.document.map().movers.is_empty()),
            zoom: screen.grids.first().map_or(0, |g| g.scale.level()),
            under_ends,
        };
        f.render_widget(&legend, screen.legend);
    }
}

/// Where the parameters panel goes: above the results where that leaves
/// it room, so that they stay in view.
fn panel_area(body: Rect, readout: Rect) -> Rect {
    let above_results = Rect::new(body.x, body.y, body.width, readout.y.saturating_sub(body.y));
    if above_results.height >= 8 {
        above_results
    } else {
        body
    }
}
