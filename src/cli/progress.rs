//! A progress bar on stderr for work that may take over a second: shown
//! only when stderr is a terminal, and only once a second has passed, so
//! quick commands and scripts see nothing of it.

use std::io::IsTerminal;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How long work runs before its bar appears.
const SHOW_AFTER: Duration = Duration::from_secs(1);

pub struct StatusBar {
    bar: ProgressBar,
    done: Arc<AtomicBool>,
}

impl StatusBar {
    /// A bar for `total` steps (a spinner when `total` is None) labelled
    /// `what`; hidden until a second has passed.
    pub fn start(what: &str, total: Option<u64>) -> StatusBar {
        let bar = ProgressBar::with_draw_target(total, ProgressDrawTarget::hidden());
        let template = if total.is_some() {
            "{spinner} {prefix} [{bar:30}] {pos}/{len} {elapsed}"
        } else {
            "{spinner} {prefix} {msg} {elapsed}"
        };
        if let Ok(style) = ProgressStyle::with_template(template) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_prefix(what.to_string());
        let done = Arc::new(AtomicBool::new(false));
        if std::io::stderr().is_terminal() {
            let (bar, done) = (bar.clone(), done.clone());
            let _ = std::thread::Builder::new()
                .name("progress".into())
                .spawn(move || {
                    std::thread::sleep(SHOW_AFTER);
                    if !done.load(Ordering::Relaxed) {
                        bar.set_draw_target(ProgressDrawTarget::stderr());
                        bar.enable_steady_tick(Duration::from_millis(120));
                    }
                });
        }
        StatusBar { bar, done }
    }

    /// A step of the bar for each run of a study (the engine calls it).
    pub fn hook(&self) -> evopath_engine::solver::Progress {
        let bar = self.bar.clone();
        evopath_engine::solver::Progress(Arc::new(move || bar.inc(1)))
    }

    /// A short note beside the spinner.
    pub fn message(&self, text: String) {
        self.bar.set_message(text);
    }
}

impl Drop for StatusBar {
    fn drop(&mut self) {
        self.done.store(true, Ordering::Relaxed);
        self.bar.finish_and_clear();
    }
}
