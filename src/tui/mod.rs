//! The interactive view: three panes (PS | GA | PSO) over the same map, the
//! readout table, the convergence chart, live replanning while you edit.
//!
//! A thin shell over the engine, in parts that each own their state, keys
//! and drawing (gitui's components, `component.rs`): the `document` (the
//! map, its file and undo history), `planning` (the solvers' answers and
//! the optimum), the `animation`, the `drive` control, the `editor` (cursor,
//! gestures), the `viewport` (panes or overlay, zoom, window), the `status`
//! line and the `popups` (help, parameters, picker, file name, questions). `app` routes actions between them;
//! `input` turns terminal events into actions (through the one key table of
//! `keys`), `ui` holds the widgets, and `worker` runs all background work in
//! single-slot lanes. The loop is generic over the ratatui `Backend`, so
//! tests run it on a `TestBackend` with a scripted event source and
//! synchronous work.

use std::collections::VecDeque;
use std::io::{self, stdout};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::thread;
use std::time::Duration;

use ratatui::Terminal;
use ratatui::backend::{Backend, CrosstermBackend, TestBackend};
use ratatui::crossterm::event::{self, DisableMouseCapture, EnableMouseCapture, Event};
use ratatui::crossterm::execute;

use evopath_engine::map::{Map, Source};

pub mod action;
pub mod animation;
pub mod app;
pub mod clock;
pub mod component;
pub mod document;
pub mod drive;
pub mod edit;
pub mod editor;
pub mod events;
pub mod export;
pub mod gif;
pub mod input;
pub mod keys;
pub mod occupancy;
pub mod params;
pub mod picker;
pub mod planning;
pub mod popups;
pub mod record;
pub mod recovery;
pub mod status;
pub mod theme;
pub mod ui;
pub mod viewport;
pub mod worker;

pub use app::{App, Options};
pub use events::LoopEvent;

/// How the TUI ended.
#[derive(Debug)]
pub enum Exit {
    /// The user quit.
    Quit,
    /// A signal ended it; unsaved edits went to a recovery file (its path,
    /// or why it could not be written), if there were any.
    Signal {
        signal: i32,
        recovery: Option<Result<std::path::PathBuf, String>>,
    },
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
    /// Stop until continued, the terminal the shell's meanwhile (Ctrl-z);
    /// a script has no shell to go back to.
    fn suspend(&mut self, _terminal: &mut Terminal<B>) {}
    /// Set the terminal up again and make the next frame whole (after
    /// SIGCONT).
    fn continued(&mut self, _terminal: &mut Terminal<B>) {}
}

fn draw<B: Backend>(terminal: &mut Terminal<B>, app: &mut App) -> Result<(), B::Error> {
    let mut screen = None;
    let frame = terminal.draw(|f| {
        let s = app.layout(f.area());
        app.draw(f, &s);
        screen = Some(s);
    })?;
    let export = app.take_export().then(|| export::buffer_svg(frame.buffer));
    if let Some(s) = screen {
        app.set_screen(s);
    }
    if let Some(svg) = export {
        // The picture is of the frame just drawn; the next says where it went.
        app.exported(svg);
        app.stamp_status();
        return draw(terminal, app);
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
            let action = input::action(&e, app.screen(), app.focus());
            app.update(action);
            if app.take_suspend() {
                source.suspend(terminal);
            }
            action != action::Action::Nothing
        }
        LoopEvent::Answer(answer) => app.answered(*answer),
        LoopEvent::Tick => app.on_tick(),
        LoopEvent::Signal(s) => {
            app.signal(s);
            true
        }
        LoopEvent::Suspend => {
            source.suspend(terminal);
            true
        }
        LoopEvent::Continued => {
            source.continued(terminal);
            true
        }
        LoopEvent::Exported(message) => {
            app.exported_gif(message);
            true
        }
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
        app.stamp_status();
    }
}

/// Events from the terminal (an input thread) and the planner.
struct Live {
    rx: Receiver<LoopEvent>,
    resizes: Option<record::Resizes>,
}

/// The terminal of the TUI: crossterm on standard output, through the
/// writer that records it (`--record`).
type LiveBackend = CrosstermBackend<record::Screen<io::Stdout>>;

impl EventSource<LiveBackend> for Live {
    fn resized(&mut self, _terminal: &mut Terminal<LiveBackend>, width: u16, height: u16) {
        if let Some(r) = &self.resizes {
            r.resized(width, height);
        }
    }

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

    fn suspend(&mut self, terminal: &mut Terminal<LiveBackend>) {
        restore_terminal();
        // Stopped here (SIGSTOP, as SIGTSTP's default does) until `fg`.
        let _ = signal_hook::low_level::emulate_default_handler(signal_hook::consts::SIGTSTP);
        self.continued(terminal);
    }

    fn continued(&mut self, terminal: &mut Terminal<LiveBackend>) {
        use ratatui::crossterm::terminal::{EnterAlternateScreen, enable_raw_mode};
        let _ = enable_raw_mode();
        let _ = execute!(stdout(), EnterAlternateScreen, EnableMouseCapture);
        // The screen the shell left is not the last frame: draw it whole.
        let _ = terminal.clear();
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

/// Put the terminal back as the shell had it: mouse reporting off, the main
/// screen, the cursor shown, cooked mode. Safe to call more than once.
pub fn restore_terminal() {
    use ratatui::crossterm::cursor::Show;
    use ratatui::crossterm::terminal::{LeaveAlternateScreen, disable_raw_mode};
    let _ = execute!(stdout(), DisableMouseCapture, LeaveAlternateScreen, Show);
    let _ = disable_raw_mode();
}

/// A panic restores the terminal before its message is printed. A panic
/// in a job of the worker is caught there and shown in its pane
/// (`worker::guard` notes its place here too), so it leaves the terminal
/// alone.
fn install_panic_hook() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if worker::guard::record(info) {
            return;
        }
        restore_terminal();
        previous(info);
    }));
}

/// The signals that end the TUI: each is passed to the loop, which quits
/// and restores the terminal. Should the loop not answer within
/// [`SIGNAL_GRACE`] (or a second signal come), this thread restores the
/// terminal itself and exits with 128 + the signal.
const ENDING_SIGNALS: [i32; 4] = [
    signal_hook::consts::SIGTERM,
    signal_hook::consts::SIGINT,
    signal_hook::consts::SIGHUP,
    signal_hook::consts::SIGQUIT,
];

const SIGNAL_GRACE: Duration = Duration::from_secs(3);

/// The signals of job control: SIGTSTP stops the TUI as Ctrl-z does, and
/// SIGCONT sets the terminal up again.
const JOB_SIGNALS: [i32; 2] = [signal_hook::consts::SIGTSTP, signal_hook::consts::SIGCONT];

fn spawn_signals(tx: Sender<LoopEvent>) -> io::Result<signal_hook::iterator::Handle> {
    let mut signals =
        signal_hook::iterator::Signals::new(ENDING_SIGNALS.iter().chain(&JOB_SIGNALS))?;
    let handle = signals.handle();
    thread::Builder::new()
        .name("signals".into())
        .spawn(move || {
            // Closed: the loop ended without a signal.
            while let Some(sig) = signals.forever().next() {
                let job = match sig {
                    signal_hook::consts::SIGTSTP => LoopEvent::Suspend,
                    signal_hook::consts::SIGCONT => LoopEvent::Continued,
                    _ => ended_by(sig, &tx, &mut signals),
                };
                if tx.send(job).is_err() {
                    return;
                }
            }
        })?;
    Ok(handle)
}

/// An ending signal: passed to the loop, which restores the terminal and
/// exits; should it not within the grace time, or should a second ending
/// signal come, this restores the terminal and exits here.
fn ended_by(sig: i32, tx: &Sender<LoopEvent>, signals: &mut signal_hook::iterator::Signals) -> ! {
    if tx.send(LoopEvent::Signal(sig)).is_err() {
        force_exit(sig);
    }
    let until = std::time::Instant::now() + SIGNAL_GRACE;
    while std::time::Instant::now() < until {
        if let Some(again) = signals.pending().find(|s| ENDING_SIGNALS.contains(s)) {
            force_exit(again);
        }
        thread::sleep(Duration::from_millis(50));
    }
    force_exit(sig)
}

fn force_exit(sig: i32) -> ! {
    restore_terminal();
    std::process::exit(128 + sig)
}

/// The terminal in raw mode on the alternate screen, written through the
/// recording's writer.
fn init_terminal(recording: Option<&record::Recording>) -> io::Result<Terminal<LiveBackend>> {
    use ratatui::crossterm::terminal::{EnterAlternateScreen, enable_raw_mode};
    enable_raw_mode()?;
    let mut screen = record::Screen::new(stdout(), recording);
    execute!(screen, EnterAlternateScreen)?;
    Terminal::new(CrosstermBackend::new(screen))
}

/// Open the TUI on a real terminal until the user quits or a signal ends
/// it, recording it to `cast` if given (what became of the recording is
/// the second value: the file's path, or why it was not saved).
pub fn run(
    map: Map,
    source: Source,
    mut options: Options,
    cast: Option<record::Cast>,
) -> io::Result<(Exit, Option<io::Result<std::path::PathBuf>>)> {
    if options.recent.is_none() {
        options.recent = picker::recent_file();
    }
    let size = ratatui::crossterm::terminal::size()?;
    let recording = cast.map(|c| c.start(size)).transpose()?;
    install_panic_hook();
    let mut terminal = match init_terminal(recording.as_ref()) {
        Ok(t) => t,
        Err(e) => {
            restore_terminal();
            return Err(e);
        }
    };
    let result = (|| {
        execute!(stdout(), EnableMouseCapture)?;
        let (tx, rx) = mpsc::channel();
        let stop = Arc::new(AtomicBool::new(false));
        spawn_input(tx.clone(), stop.clone())?;
        let signals = spawn_signals(tx.clone())?;
        let mut app = App::new(map, source, options, tx);
        let mut live = Live {
            rx,
            resizes: recording.as_ref().map(record::Recording::resizes),
        };
        let result = run_loop(&mut terminal, &mut app, &mut live);
        drop(live);
        stop.store(true, Ordering::Relaxed);
        if app.signalled().is_none() {
            signals.close();
        }
        result.map(|()| app)
    })();
    drop(terminal);
    restore_terminal();
    // The terminal's writer is gone: the recording has all there is.
    let recorded = recording.map(record::Recording::finish);
    let app = result?;
    let exit = match app.signalled() {
        None => Exit::Quit,
        Some(signal) => Exit::Signal {
            signal,
            recovery: (app.document().dirty())
                .then(|| recovery::write(app.document().map(), app.document().source())),
        },
    };
    Ok((exit, recorded))
}

/// A scripted event source for tests: the worker's answers first, then
/// the script, then the end.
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

/// An app and a script that feeds it (the tests' harness).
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
