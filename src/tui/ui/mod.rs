//! Drawing: the layout, then one widget a file.

use ratatui::Frame;
use ratatui::layout::Rect;

use evopath_engine::solver::Algorithm;

use super::app::{App, Modal, Question};
use layout::View;

pub mod chart;
pub mod dialog;
pub mod drives;
pub mod grid;
pub mod help;
pub mod keybar;
pub mod layout;
pub mod legend;
pub mod pane;
pub mod params;
pub mod picker;
pub mod readout;
pub mod status;
pub mod title;
pub mod too_small;

use layout::Screen;

/// A box of at most `w` x `h` centred in `area`.
pub fn centred(area: Rect, w: u16, h: u16) -> Rect {
    let w = w.min(area.width);
    let h = h.min(area.height);
    Rect::new(
        area.x + (area.width - w) / 2,
        area.y + (area.height - h) / 2,
        w,
        h,
    )
}

/// A box of at most `w` x `h` at the right edge of `area`, centred
/// vertically.
fn right(area: Rect, w: u16, h: u16) -> Rect {
    let c = centred(area, w, h);
    Rect::new(area.right() - c.width, c.y, c.width, c.height)
}

/// The help page's box in `body`.
pub fn help_area(body: Rect) -> Rect {
    centred(body, 100, 60)
}

/// The body under the title and over the status line and key bar.
pub fn body(area: Rect) -> Rect {
    Rect::new(
        area.x,
        area.y + 1,
        area.width,
        area.height.saturating_sub(3),
    )
}

/// The picker's list rows and first entry shown, when the picker is open
/// (for the mouse).
pub fn picker_list(area: Rect, app: &App) -> Option<(Rect, usize)> {
    match &app.modal {
        Modal::Picker {
            entries,
            selected,
            text,
        } => Some(picker::list(
            picker::area(body(area), entries.len()),
            entries,
            text,
            *selected,
        )),
        _ => None,
    }
}

/// Draw the whole screen as laid out in `screen`.
pub fn render(frame: &mut Frame, app: &App, screen: &Screen) {
    let area = frame.area();
    if let Some(need) = screen.too_small {
        frame.render_widget(
            &too_small::TooSmall {
                need,
                overlay: Some(layout::min_size_in(&app.map, View::Overlay)).filter(|(w, h)| {
                    app.view == View::Panes && area.width >= *w && area.height >= *h
                }),
                theme: app.theme,
            },
            area,
        );
        // The help page and questions (quit?) still show there.
        if matches!(app.modal, Modal::Help { .. } | Modal::Question(_)) {
            modal(frame, app, area, area);
        }
        return;
    }
    frame.render_widget(&title::TitleBar { app }, screen.title);
    match app.view {
        View::Panes => {
            for ((pane, grid), a) in screen.panes.iter().zip(&screen.grids).zip(&Algorithm::ALL) {
                let algorithms = std::slice::from_ref(a);
                frame.render_widget(
                    &pane::Pane {
                        app,
                        grid: *grid,
                        algorithms,
                    },
                    *pane,
                );
            }
        }
        View::Overlay => {
            if let (Some(pane), Some(grid)) = (screen.panes.first(), screen.grids.first()) {
                frame.render_widget(
                    &pane::Pane {
                        app,
                        grid: *grid,
                        algorithms: &Algorithm::ALL,
                    },
                    *pane,
                );
            }
        }
    }
    if app.drive.is_some() {
        frame.render_widget(&drives::DriveReadout { app }, screen.readout);
    } else {
        frame.render_widget(&readout::Readout { app }, screen.readout);
    }
    if let Some(chart) = screen.chart {
        frame.render_widget(&chart::Convergence { app }, chart);
    } else if let Some(spare) = screen.spare {
        frame.render_widget(
            ratatui::widgets::Paragraph::new(
                "the convergence chart needs a taller terminal, or press v for the overlay view",
            )
            .style(app.theme.key_text())
            .centered()
            .wrap(ratatui::widgets::Wrap { trim: true }),
            Rect::new(spare.x, spare.y + spare.height / 2, spare.width, 1),
        );
    }
    let infeasible = match &app.drive {
        Some(d) => d.drives().iter().any(|x| x.waiting()),
        None => app
            .slots
            .iter()
            .filter_map(|s| s.run.as_ref())
            .any(|r| !r.breakdown.feasible),
    };
    frame.render_widget(
        &legend::Legend {
            theme: app.theme,
            candidates: app.animation.is_some(),
            infeasible,
            drive: app.drive.as_ref().map(|_| !app.map.movers.is_empty()),
        },
        screen.legend,
    );
    frame.render_widget(&status::StatusLine { app }, screen.status);
    frame.render_widget(&keybar::KeyBar { app }, screen.keybar);
    let body = body(area);
    // The parameters panel leaves the results in view where it can.
    let above_results = Rect::new(
        body.x,
        body.y,
        body.width,
        screen.readout.y.saturating_sub(body.y),
    );
    let panel = if above_results.height >= 8 {
        above_results
    } else {
        body
    };
    modal(frame, app, body, panel);
}

/// The open panel, question or help page, over `body` (the parameters
/// panel over `panel`).
fn modal(frame: &mut Frame, app: &App, body: Rect, panel: Rect) {
    let theme = app.theme;
    match &app.modal {
        Modal::None => {}
        Modal::Help { scroll } => frame.render_widget(
            &help::Help {
                theme,
                scroll: *scroll,
                min_size: layout::min_size(&app.map),
                map: &app.map,
            },
            help_area(body),
        ),
        Modal::Params { selected, entry } => frame.render_widget(
            &params::ParamsPanel {
                map: &app.map,
                selected: *selected,
                entry: entry.as_deref(),
                theme,
            },
            // On the right, so the panes' left parts stay in view too.
            right(
                panel,
                102,
                u16::try_from(super::params::PARAMS.len()).unwrap_or(20) + 2,
            ),
        ),
        Modal::Picker {
            entries,
            selected,
            text,
        } => frame.render_widget(
            &picker::Picker {
                entries,
                selected: *selected,
                text,
                open: entries.iter().position(|e| app.is_open(e)),
                theme,
            },
            picker::area(body, entries.len()),
        ),
        Modal::Question(q) => {
            let (title, line) = match q {
                Question::Quit => ("quit?", "There are unsaved changes. Quit anyway?".into()),
                Question::Open(_) => (
                    "open?",
                    "There are unsaved changes. Open the other map anyway?".into(),
                ),
                Question::Overwrite(path) => (
                    "replace?",
                    format!(
                        "{} exists and is not the file this map came from. Replace it?",
                        path.display()
                    ),
                ),
                Question::DropEvents { path, what } => (
                    "save without events?",
                    format!(
                        "The edited obstacles no longer fit the map's {what}. Save {} without them?",
                        path.display()
                    ),
                ),
                Question::Recover(path) => (
                    "recover?",
                    format!(
                        "Unsaved edits of this map were written to {} when evopath was stopped. Open them? (no keeps the file)",
                        path.display()
                    ),
                ),
            };
            let width: u16 = 60;
            let text_rows =
                u16::try_from(line.chars().count().div_ceil(usize::from(width - 2))).unwrap_or(4);
            frame.render_widget(
                &dialog::Dialog {
                    title,
                    lines: vec![line, String::new(), "y: yes    any other key: no".into()],
                    theme,
                },
                centred(body, width, text_rows + 5),
            );
        }
        Modal::Name { text } => frame.render_widget(
            &dialog::Dialog {
                title: "save as",
                lines: vec![
                    format!("{text}_"),
                    String::new(),
                    "Enter saves (atomically), Esc cancels".into(),
                ],
                theme,
            },
            centred(body, 60, 6),
        ),
    }
}
