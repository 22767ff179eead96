//! From a terminal event and the last drawn layout to an [`Action`]: a pure
//! function, so every key and every click is testable without a terminal.

use ratatui::crossterm::event::{
    Event, KeyCode, KeyEvent, KeyEventKind, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};

use super::action::{Action, Button, Focus, Hit, Pointer};
use super::keys;
use super::ui::layout::Screen;

/// The action an event asks for.
pub fn action(event: &Event, screen: &Screen, focus: Focus) -> Action {
    match event {
        Event::Key(key) => key_action(key, focus),
        Event::Mouse(mouse) if focus == Focus::Main => mouse_action(mouse, screen),
        _ => Action::Nothing,
    }
}

fn key_action(key: &KeyEvent, focus: Focus) -> Action {
    let repeatable = match key.kind {
        KeyEventKind::Press => false,
        KeyEventKind::Repeat => true,
        KeyEventKind::Release => return Action::Nothing,
    };
    let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
    let action = match focus {
        Focus::Main => keys::lookup(key),
        Focus::Help => match key.code {
            KeyCode::Up | KeyCode::Char('k') => Action::Up,
            KeyCode::Down | KeyCode::Char('j') => Action::Down,
            _ => Action::Close,
        },
        Focus::Params | Focus::Picker => match key.code {
            KeyCode::Up | KeyCode::Char('k') => Action::Up,
            KeyCode::Down | KeyCode::Char('j') => Action::Down,
            KeyCode::Left | KeyCode::Char('h') | KeyCode::Char('-') => Action::Left,
            KeyCode::Right | KeyCode::Char('l') | KeyCode::Char('+') | KeyCode::Char('=') => {
                Action::Right
            }
            KeyCode::Enter | KeyCode::Char(' ') => Action::Select,
            KeyCode::Esc | KeyCode::Char('q') | KeyCode::Char('p') | KeyCode::Char('o') => {
                Action::Close
            }
            KeyCode::Char('c') if ctrl => Action::Close,
            _ => Action::Nothing,
        },
        Focus::Question => Action::Answer(key.code == KeyCode::Char('y') && !ctrl),
        Focus::Text => match key.code {
            KeyCode::Enter => Action::Select,
            KeyCode::Esc => Action::Close,
            KeyCode::Backspace => Action::Backspace,
            KeyCode::Char('c') if ctrl => Action::Close,
            KeyCode::Char(c) if !ctrl && !c.is_control() => Action::Type(c),
            _ => Action::Nothing,
        },
    };
    if repeatable && !matches!(action, Action::Cursor(..) | Action::Up | Action::Down) {
        return Action::Nothing;
    }
    action
}

fn mouse_action(mouse: &MouseEvent, screen: &Screen) -> Action {
    let button = |b: &MouseButton| match b {
        MouseButton::Left => Some(Button::Left),
        MouseButton::Right => Some(Button::Right),
        MouseButton::Middle => None,
    };
    let at = hit(screen, mouse.column, mouse.row);
    let pointer = match &mouse.kind {
        MouseEventKind::Down(b) => button(b).map(|b| Pointer::Down(b, at)),
        MouseEventKind::Drag(b) => button(b).map(|b| Pointer::Drag(b, at)),
        MouseEventKind::Up(b) => button(b).map(|b| Pointer::Up(b, at)),
        _ => None,
    };
    pointer.map_or(Action::Nothing, Action::Pointer)
}

/// The grid cell at a screen position, if any.
pub fn hit(screen: &Screen, x: u16, y: u16) -> Option<Hit> {
    screen
        .grids
        .iter()
        .enumerate()
        .find_map(|(pane, g)| g.cell_at(x, y).map(|cell| Hit { pane, cell }))
}
