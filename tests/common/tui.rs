//! The TUI's test harness: the real loop on a `TestBackend`, fed by a
//! script of keys, clicks and ticks, with the worker's jobs run in the loop
//! (`Threading::Sync`) so that every frame is reproducible. Each session
//! has a scratch folder of its own (removed with it), where its pictures of
//! the screen (`x`) go, never the working folder.

use std::time::Duration;

use evopath::tui::clock::Clock;
use evopath::tui::worker::Threading;
use evopath::tui::{self, App, Options, Script};
use evopath_engine::map::{Cell, Map, Source};
use evopath_engine::solver::RunConfig;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{
    Event, KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};
use ratatui::layout::Rect;
use tempfile::TempDir;

/// A fresh folder for one test, removed when it is dropped.
pub fn scratch() -> TempDir {
    match tempfile::Builder::new().prefix("evopath-test-").tempdir() {
        Ok(dir) => dir,
        Err(e) => panic!("a temporary folder: {e}"),
    }
}

/// Reproducible frames: fixed seed, synchronous work, a small fixed budget
/// (the solvers' quality is tested in solvers.rs), a fixed run time, no
/// colours, and every tick of the script one tick of a drive or one frame
/// of the animation, never the wall clock. A recovery file left in the
/// working folder must not change a frame: none is offered.
pub fn options() -> Options {
    Options {
        ascii: false,
        color: false,
        threading: Threading::Sync,
        fixed_elapsed: Some(Duration::from_micros(1234)),
        limits: RunConfig {
            max_evaluations: Some(2000),
            ..RunConfig::default()
        },
        seed: 1,
        offer_recovery: false,
        clock: Clock::Ticks,
        ..Options::default()
    }
}

/// A key without modifiers.
pub fn key(c: char) -> Event {
    code(KeyCode::Char(c))
}

pub fn code(c: KeyCode) -> Event {
    Event::Key(KeyEvent::new(c, KeyModifiers::NONE))
}

pub fn mouse(kind: MouseEventKind, column: u16, row: u16) -> Event {
    Event::Mouse(MouseEvent {
        kind,
        column,
        row,
        modifiers: KeyModifiers::NONE,
    })
}

/// An app on a test terminal, fed by a script.
pub struct Session {
    pub app: App,
    pub script: Script,
    pub terminal: Terminal<TestBackend>,
    /// The session's scratch folder; its pictures go to `export/` in it.
    pub dir: TempDir,
}

impl Session {
    /// Open `map` from `source` on a `width` x `height` terminal and draw
    /// the first frame (the worker's first answers in).
    pub fn start(map: Map, source: Source, options: Options, (width, height): (u16, u16)) -> Self {
        let dir = scratch();
        let options = Options {
            export_dir: dir.path().join("export"),
            ..options
        };
        let (app, script) = tui::scripted(map, source, options);
        let terminal = match Terminal::new(TestBackend::new(width, height)) {
            Ok(t) => t,
            Err(e) => match e {},
        };
        let mut s = Session {
            app,
            script,
            terminal,
            dir,
        };
        s.run();
        s
    }

    /// A built-in map (the initial one if there is none of that name),
    /// with [`options`]. Its source is always `initial`: frames show the
    /// map's own name, and no recovery file is offered.
    pub fn builtin(name: &str, size: (u16, u16)) -> Self {
        let map = Map::builtin(name).unwrap_or_else(Map::initial);
        Session::start(map, Source::Builtin("initial".into()), options(), size)
    }

    /// Run the loop until the script and the worker's answers are done.
    pub fn run(&mut self) -> &mut Self {
        if let Err(e) = tui::run_loop(&mut self.terminal, &mut self.app, &mut self.script) {
            match e {}
        }
        self
    }

    /// Push `events`, then run.
    pub fn events(&mut self, events: Vec<Event>) -> &mut Self {
        for e in events {
            self.script.push(e);
        }
        self.run()
    }

    pub fn push(&mut self, e: Event) -> &mut Self {
        self.script.push(e);
        self
    }

    /// One tick of the loop's clock.
    pub fn tick(&mut self) -> &mut Self {
        self.script.tick();
        self
    }

    pub fn key(&mut self, code: KeyCode, modifiers: KeyModifiers) -> &mut Self {
        self.push(Event::Key(KeyEvent::new(code, modifiers)))
    }

    pub fn ch(&mut self, c: char) -> &mut Self {
        self.push(key(c))
    }

    pub fn mouse(&mut self, kind: MouseEventKind, (column, row): (u16, u16)) -> &mut Self {
        self.push(mouse(kind, column, row))
    }

    pub fn down(&mut self, at: (u16, u16)) -> &mut Self {
        self.mouse(MouseEventKind::Down(MouseButton::Left), at)
    }

    pub fn drag(&mut self, at: (u16, u16)) -> &mut Self {
        self.mouse(MouseEventKind::Drag(MouseButton::Left), at)
    }

    pub fn up(&mut self, at: (u16, u16)) -> &mut Self {
        self.mouse(MouseEventKind::Up(MouseButton::Left), at)
    }

    /// The screen position of a cell of the first pane.
    pub fn cell(&self, col: usize, row: usize) -> (u16, u16) {
        let g = self.app.screen().grids[0];
        let r = g.rect(Cell::new(col, row));
        (r.x, r.y)
    }

    pub fn map(&self) -> &Map {
        self.app.document().map()
    }

    pub fn status(&self) -> Option<&str> {
        self.app.status()
    }

    pub fn dirty(&self) -> bool {
        self.app.document().dirty()
    }

    /// The whole screen as text.
    pub fn screen(&self) -> String {
        self.terminal.backend().to_string()
    }

    /// The screen's rows, one string of cells each.
    pub fn rows(&self) -> Vec<Vec<String>> {
        let buf = self.terminal.backend().buffer();
        let a = buf.area;
        (a.top()..a.bottom())
            .map(|y| {
                (a.left()..a.right())
                    .map(|x| buf[(x, y)].symbol().to_string())
                    .collect()
            })
            .collect()
    }

    /// The rows of `r`, each quoted (trailing spaces stay visible).
    pub fn region(&self, r: Rect) -> String {
        show(&self.rows(), r)
    }

    /// The cells of `r` with their colours and modifiers: each row's
    /// symbols quoted, then its runs of one style as `[from..to] style`
    /// (the style's colours and modifiers, `-` for none).
    pub fn styles(&self, r: Rect) -> String {
        let buf = self.terminal.backend().buffer();
        let mut out = String::new();
        for y in r.top()..r.bottom() {
            let cells: Vec<&ratatui::buffer::Cell> =
                (r.left()..r.right()).map(|x| &buf[(x, y)]).collect();
            let text: String = cells.iter().map(|c| c.symbol()).collect();
            out.push_str(&format!("\"{text}\"\n"));
            let mut from = 0;
            for i in 1..=cells.len() {
                if i == cells.len() || style_of(cells[i]) != style_of(cells[from]) {
                    let style = style_of(cells[from]);
                    if style != "-" {
                        out.push_str(&format!("  [{from}..{i}] {style}\n"));
                    }
                    from = i;
                }
            }
        }
        out
    }
}

/// A cell's style in words: `fg=Red bg=DarkGray BOLD | REVERSED`, or `-`.
fn style_of(cell: &ratatui::buffer::Cell) -> String {
    use ratatui::style::{Color, Modifier};
    let mut parts = Vec::new();
    if cell.fg != Color::Reset {
        parts.push(format!("fg={:?}", cell.fg));
    }
    if cell.bg != Color::Reset {
        parts.push(format!("bg={:?}", cell.bg));
    }
    if cell.modifier != Modifier::empty() {
        parts.push(format!("{:?}", cell.modifier));
    }
    if parts.is_empty() {
        "-".into()
    } else {
        parts.join(" ")
    }
}

/// The rows of `r` of a screen, each quoted.
pub fn show(rows: &[Vec<String>], r: Rect) -> String {
    rows.iter()
        .skip(usize::from(r.y))
        .take(usize::from(r.height))
        .map(|row| {
            let line: String = row
                .iter()
                .skip(usize::from(r.x))
                .take(usize::from(r.width))
                .map(String::as_str)
                .collect();
            format!("\"{line}\"\n")
        })
        .collect()
}

/// Whole screens without what a change of solver tuning alone would
/// change: the counts of evaluations and iterations, the chart's plot.
pub trait Masked {
    /// The whole screen with the counts of evaluations and iterations in
    /// the results table masked, and the chart's inside left out.
    fn masked(&self) -> String;
    /// [`Masked::masked`], but what is drawn over the chart in `keep` (a
    /// panel) stays.
    fn masked_around(&self, keep: Option<Rect>) -> String;
}

impl Masked for Session {
    fn masked(&self) -> String {
        self.masked_around(None)
    }

    fn masked_around(&self, keep: Option<Rect>) -> String {
        let mut rows = self.rows();
        let s = self.app.screen();
        if s.too_small.is_none() {
            let header = usize::from(s.readout.y) + 1;
            let text: String = rows[header].concat();
            for name in ["evals", "iters"] {
                let Some(byte) = text.find(name) else {
                    continue;
                };
                let col = text[..byte].chars().count();
                for row in rows.iter_mut().skip(header + 1).take(4) {
                    for cell in row.iter_mut().skip(col).take(7) {
                        if cell.chars().all(|c| c.is_ascii_digit()) && !cell.trim().is_empty() {
                            *cell = "#".into();
                        }
                    }
                }
            }
            if let Some(c) = s.chart {
                let note = "(the plot: see the chart tests)";
                let mid = usize::from(c.y + c.height / 2);
                let kept = |x: u16, y: u16| {
                    keep.is_some_and(|k| k.contains(ratatui::layout::Position::new(x, y)))
                };
                for y in c.y + 1..c.bottom() - 1 {
                    for x in c.x + 1..c.right() - 1 {
                        if !kept(x, y) {
                            rows[usize::from(y)][usize::from(x)] = " ".into();
                        }
                    }
                }
                for (i, ch) in note.chars().enumerate() {
                    let x = c.x + 2 + u16::try_from(i).unwrap_or(u16::MAX);
                    if x + 1 < c.right() && !kept(x, c.y + c.height / 2) {
                        rows[mid][usize::from(x)] = ch.to_string();
                    }
                }
            }
        }
        show(&rows, s.area)
    }
}
