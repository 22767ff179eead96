//! The interactive view: three panes (PS | GA | PSO) over the same map, the
//! readout table, the convergence chart, live replanning while you edit.
//!
//! A thin shell over the engine (STYLE.md): `app` holds the state and
//! `update(Action)`, `input` turns terminal events into actions, `ui` draws,
//! `worker` plans in background threads. The loop is generic over the
//! ratatui `Backend`, so tests run it on a `TestBackend` with a scripted
//! event source and synchronous planning.

use std::collections::VecDeque;
use std::io::{self, stdout};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::thread;
use std::time::Duration;

use ratatui::Terminal;
use ratatui::backend::{Backend, TestBackend};
use ratatui::crossterm::event::{self, DisableMouseCapture, EnableMouseCapture, Event};
use ratatui::crossterm::execute;

use crate::map::{Map, Source};

pub mod action;
pub mod app;
pub mod edit;
pub mod input;
pub mod keys;
pub mod params;
pub mod theme;
pub mod ui;
pub mod worker;

pub use app::{App, Options};

/// Everything the loop reacts to, on one channel (ratatui demo2, bottom).
#[derive(Debug)]
pub enum LoopEvent {
    Input(Event),
    Planned(Box<worker::Planned>),
    Tick,
}

/// Where the loop's events come from: the terminal, or a script in tests.
pub trait EventSource<B: Backend> {
    /// The next event; wait at most `tick` (then `Tick`), or forever.
    /// `None` ends the loop.
    fn next(&mut self, tick: Option<Duration>) -> Option<LoopEvent>;
    /// An event that is already waiting, if any (drained before drawing).
    fn try_next(&mut self) -> Option<LoopEvent> {
        None
    }
    /// The terminal was resized (a real terminal needs nothing).
    fn resized(&mut self, _terminal: &mut Terminal<B>, _width: u16, _height: u16) {}
}

fn draw<B: Backend>(terminal: &mut Terminal<B>, app: &mut App) -> Result<(), B::Error> {
    let mut screen = None;
    terminal.draw(|f| {
        let s = ui::layout::compute(f.area(), &app.map, app.view);
        ui::render(f, app, &s);
        screen = Some(s);
    })?;
    if let Some(s) = screen {
        app.screen = s;
    }
    Ok(())
}

fn handle<B: Backend, S: EventSource<B>>(
    terminal: &mut Terminal<B>,
    app: &mut App,
    source: &mut S,
    ev: LoopEvent,
) -> bool {
    match ev {
        LoopEvent::Input(e) => {
            if let Event::Resize(w, h) = e {
                source.resized(terminal, w, h);
                return true;
            }
            let action = input::action(&e, &app.screen, app.focus());
            app.update(action);
            action != action::Action::Nothing
        }
        LoopEvent::Planned(p) => {
            app.planned(*p);
            true
        }
        LoopEvent::Tick => app.on_tick(),
    }
}

/// The main loop: draw, wait for an event, update; until quit or the
/// source ends.
pub fn run_loop<B: Backend, S: EventSource<B>>(
    terminal: &mut Terminal<B>,
    app: &mut App,
    source: &mut S,
) -> Result<(), B::Error> {
    let mut redraw = true;
    loop {
        if redraw {
            draw(terminal, app)?;
            redraw = false;
        }
        if app.should_quit() {
            return Ok(());
        }
        let Some(ev) = source.next(app.tick()) else {
            return Ok(());
        };
        redraw |= handle(terminal, app, source, ev);
        while !app.should_quit() {
            let Some(ev) = source.try_next() else { break };
            redraw |= handle(terminal, app, source, ev);
        }
    }
}

/// Events from the terminal (an input thread) and the planner.
struct Live {
    rx: Receiver<LoopEvent>,
}

impl<B: Backend> EventSource<B> for Live {
    fn next(&mut self, tick: Option<Duration>) -> Option<LoopEvent> {
        match tick {
            Some(t) => match self.rx.recv_timeout(t) {
                Ok(e) => Some(e),
                Err(RecvTimeoutError::Timeout) => Some(LoopEvent::Tick),
                Err(RecvTimeoutError::Disconnected) => None,
            },
            None => self.rx.recv().ok(),
        }
    }

    fn try_next(&mut self) -> Option<LoopEvent> {
        self.rx.try_recv().ok()
    }
}

fn spawn_input(tx: Sender<LoopEvent>, stop: Arc<AtomicBool>) -> io::Result<()> {
    thread::Builder::new().name("input".into()).spawn(move || {
        while !stop.load(Ordering::Relaxed) {
            match event::poll(Duration::from_millis(100)) {
                Ok(true) => match event::read() {
                    Ok(ev) => {
                        if tx.send(LoopEvent::Input(ev)).is_err() {
                            return;
                        }
                    }
                    Err(_) => return,
                },
                Ok(false) => {}
                Err(_) => return,
            }
        }
    })?;
    Ok(())
}

/// Mouse capture is ours to undo (ratatui's restore does not): on panic
/// too, before ratatui's own hook restores the screen. Panics in the
/// planner threads are caught there and shown in their pane, so they leave
/// the terminal alone.
fn install_panic_hook() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if thread::current()
            .name()
            .is_some_and(|n| n.starts_with("plan-"))
        {
            return;
        }
        let _ = execute!(stdout(), DisableMouseCapture);
        previous(info);
    }));
}

/// Open the TUI on a real terminal until the user quits.
pub fn run(map: Map, source: Source, options: Options) -> io::Result<()> {
    let mut terminal = ratatui::try_init()?;
    install_panic_hook();
    let result = (|| {
        execute!(stdout(), EnableMouseCapture)?;
        let (tx, rx) = mpsc::channel();
        let stop = Arc::new(AtomicBool::new(false));
        spawn_input(tx.clone(), stop.clone())?;
        let mut app = App::new(map, source, options, tx);
        let result = run_loop(&mut terminal, &mut app, &mut Live { rx });
        stop.store(true, Ordering::Relaxed);
        result
    })();
    let _ = execute!(stdout(), DisableMouseCapture);
    ratatui::restore();
    result
}

/// A scripted event source for tests: planner answers first, then the
/// script, then the end.
pub struct Script {
    rx: Receiver<LoopEvent>,
    pub events: VecDeque<LoopEvent>,
}

impl Script {
    pub fn push(&mut self, e: Event) {
        self.events.push_back(LoopEvent::Input(e));
    }

    pub fn tick(&mut self) {
        self.events.push_back(LoopEvent::Tick);
    }
}

impl EventSource<TestBackend> for Script {
    fn next(&mut self, _tick: Option<Duration>) -> Option<LoopEvent> {
        self.rx.try_recv().ok().or_else(|| self.events.pop_front())
    }

    fn resized(&mut self, terminal: &mut Terminal<TestBackend>, width: u16, height: u16) {
        terminal.backend_mut().resize(width, height);
    }
}

/// An app and a script that feeds it (tests, benchmarks).
pub fn scripted(map: Map, source: Source, options: Options) -> (App, Script) {
    let (tx, rx) = mpsc::channel();
    let app = App::new(map, source, options, tx);
    (
        app,
        Script {
            rx,
            events: VecDeque::new(),
        },
    )
}
