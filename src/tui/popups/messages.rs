//! The message log of `M`: the last 50 messages of the status line, whole
//! and wrapped, the newest at the bottom.

use std::cell::Cell;

use ratatui::Frame;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, Paragraph, Widget, Wrap};

use super::super::action::Action;
use super::super::theme::Theme;
use super::super::ui;
use super::PopupState;

#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MessageLog {
    messages: Vec<String>,
    /// Rows scrolled up from the newest.
    back: u16,
    /// The largest scroll of the last frame drawn.
    most: Cell<u16>,
}

impl MessageLog {
    pub fn new(messages: Vec<String>) -> Self {
        MessageLog {
            messages,
            ..MessageLog::default()
        }
    }

    pub fn messages(&self) -> &[String] {
        &self.messages
    }

    /// Up and down scroll; any other key closes the log.
    pub fn event(&mut self, action: Action) -> PopupState {
        match action {
            Action::Up => self.back = self.back.saturating_add(1).min(self.most.get()),
            Action::Down => self.back = self.back.min(self.most.get()).saturating_sub(1),
            _ => return PopupState::Closed,
        }
        PopupState::Open
    }

    pub fn draw(&self, f: &mut Frame, body: Rect, theme: Theme) {
        f.render_widget(&LogView { log: self, theme }, ui::help_area(body));
    }
}

struct LogView<'a> {
    log: &'a MessageLog,
    theme: Theme,
}

impl Widget for &LogView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        Clear.render(area, buf);
        let log = self.log;
        let lines: Vec<Line> = if log.messages.is_empty() {
            vec![Line::raw("no messages yet")]
        } else {
            log.messages
                .iter()
                .map(|m| Line::raw(format!("· {m}")))
                .collect()
        };
        let paragraph = Paragraph::new(lines).wrap(Wrap { trim: false });
        let visible = area.height.saturating_sub(2);
        let total = paragraph.line_count(area.width.saturating_sub(2));
        let most = u16::try_from(total)
            .unwrap_or(u16::MAX)
            .saturating_sub(visible);
        log.most.set(most);
        // The newest at the bottom, in view when the log opens.
        let scroll = most - log.back.min(most);
        let title = format!(
            " messages: the last {} (↑↓ scroll, any other key closes) ",
            log.messages.len()
        );
        paragraph
            .scroll((scroll, 0))
            .style(self.theme.dialog())
            .block(
                Block::bordered()
                    .border_style(self.theme.border())
                    .title(title),
            )
            .render(area, buf);
    }
}
