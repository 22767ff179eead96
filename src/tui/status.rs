//! The status line's message: what the last action said, until it expires
//! (drawn by `ui/status.rs` beside the cell under the mouse or cursor),
//! and the log of the last [`LOG_KEPT`] messages (`M` shows it).

use std::collections::VecDeque;
use std::time::{Duration, Instant};

/// Messages the log keeps.
pub const LOG_KEPT: usize = 50;

#[derive(Default)]
pub struct Status {
    message: Option<String>,
    /// The last messages said, the newest last.
    log: VecDeque<String>,
    /// The message on the status line and when it appeared (it expires).
    shown: Option<(String, Instant)>,
    /// The message that replaces the current one once every solver has
    /// answered (an event step's "replanning" becomes "replanned").
    when_planned: Option<String>,
}

impl Status {
    pub fn message(&self) -> Option<&str> {
        self.message.as_deref()
    }

    /// Say `message` (escaped: a name quoted in it cannot break the line
    /// or reorder it).
    pub fn say(&mut self, message: String) {
        let message = evopath_engine::text::escape_display(&message);
        // A message said again in a row (a tick's news) is logged once.
        if self.log.back() != Some(&message) {
            if self.log.len() >= LOG_KEPT {
                self.log.pop_front();
            }
            self.log.push_back(message.clone());
        }
        self.message = Some(message);
    }

    /// The last messages, the newest last.
    pub fn log(&self) -> Vec<String> {
        self.log.iter().cloned().collect()
    }

    pub fn hush(&mut self) {
        self.message = None;
    }

    /// Say `message` instead once every solver has answered.
    pub fn when_planned(&mut self, message: String) {
        self.when_planned = Some(message);
    }

    /// Every solver has answered: an event step's "replanning" message, if
    /// it is still up, says it is done.
    pub fn planned(&mut self) {
        if let Some(done) = self.when_planned.take()
            && self
                .message
                .as_deref()
                .is_some_and(|m| m.ends_with("replanning from the last paths"))
        {
            self.say(done);
        }
    }

    /// Note when the message changed, so that it expires `after` it
    /// appeared (called after every event).
    pub fn stamp(&mut self) {
        if self.message.as_deref() != self.shown.as_ref().map(|(s, _)| s.as_str()) {
            self.shown = self.message.clone().map(|s| (s, Instant::now()));
        }
    }

    /// How long the message has left, if there is one.
    pub fn wait(&self, after: Duration) -> Option<Duration> {
        self.shown
            .as_ref()
            .map(|(_, at)| after.saturating_sub(at.elapsed()))
    }

    /// Drop the message once it has been up `after`; true if it went.
    pub fn expire(&mut self, after: Duration) -> bool {
        let due = self
            .shown
            .as_ref()
            .is_some_and(|(_, at)| at.elapsed() >= after);
        if due {
            self.message = None;
            self.shown = None;
        }
        due
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn what_is_said_is_one_line_with_nothing_raw() {
        let mut s = Status::default();
        s.say("opened fake\nerror: planted\u{202e}\u{1b}[2J".into());
        let m = s.message().unwrap();
        assert!(
            !m.chars().any(evopath_engine::text::is_unprintable),
            "{m:?}"
        );
        assert_eq!(m, "opened fake\\u{a}error: planted\\u{202e}\\u{1b}[2J");
        assert_eq!(s.log(), vec![m.to_string()]);
    }
}
