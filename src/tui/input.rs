//! From a terminal event and the last drawn layout to an [`Action`]: a pure
//! function, so every key and every click is testable without a terminal.

use ratatui::crossterm::event::{
    Event, KeyEvent, KeyEventKind, MouseButton, MouseEvent, MouseEventKind,
};

use super::action::{Action, Button, Focus, Hit, Pointer};
use super::keys;
use super::ui::layout::Screen;

/// The action an event asks for.
/// Below the minimum size only `v`, `?` and quitting act on the main
/// screen (and resizing, which the loop handles): nothing edits a map that
/// cannot be seen.
pub fn action(event: &Event, screen: &Screen, focus: Focus) -> Action {
    let action = match event {
        Event::Key(key) => key_action(key, focus),
        Event::Mouse(mouse) if focus == Focus::Main => mouse_action(mouse, screen),
        Event::Mouse(mouse) if matches!(focus, Focus::Picker | Focus::Params) => {
            list_action(mouse, screen)
        }
        Event::Mouse(mouse) if matches!(focus, Focus::Help | Focus::Messages) => match mouse.kind {
            MouseEventKind::ScrollUp => Action::Up,
            MouseEventKind::ScrollDown => Action::Down,
            _ => Action::Nothing,
        },
        _ => Action::Nothing,
    };
    match action {
        Action::Quit | Action::Help | Action::ToggleOverlay => action,
        _ if screen.too_small.is_some() && focus == Focus::Main => Action::Nothing,
        _ => action,
    }
}

fn key_action(key: &KeyEvent, focus: Focus) -> Action {
    let repeatable = match key.kind {
        KeyEventKind::Press => false,
        KeyEventKind::Repeat => true,
        KeyEventKind::Release => return Action::Nothing,
    };
    let action = keys::lookup_in(keys::table(focus), key);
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
        MouseEventKind::Moved => return Action::Hover(at),
        _ => None,
    };
    pointer.map_or(Action::Nothing, Action::Pointer)
}

/// A click on a list's entry picks it (in the picker a second click opens
/// it); the wheel moves the choice.
fn list_action(mouse: &MouseEvent, screen: &Screen) -> Action {
    let Some((rows, first)) = screen.list else {
        return Action::Nothing;
    };
    match mouse.kind {
        MouseEventKind::Down(MouseButton::Left)
            if rows.contains(ratatui::layout::Position::new(mouse.column, mouse.row)) =>
        {
            Action::Pick(first + usize::from(mouse.row - rows.y))
        }
        MouseEventKind::ScrollUp => Action::Up,
        MouseEventKind::ScrollDown => Action::Down,
        _ => Action::Nothing,
    }
}

/// The grid cell at a screen position, if any.
pub fn hit(screen: &Screen, x: u16, y: u16) -> Option<Hit> {
    screen
        .grids
        .iter()
        .enumerate()
        .find_map(|(pane, g)| g.cell_at(x, y).map(|cell| Hit { pane, cell }))
}
