//! From a terminal event and the last drawn layout to an [`Action`]: a pure
//! function, so every key and every click is testable without a terminal.

use ratatui::crossterm::event::{
    Event, KeyEvent, KeyEventKind, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};
use ratatui::layout::{Position, Rect};

use super::action::{Action, Button, Focus, Grab, Hit, Pointer};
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
    if repeatable
        && !matches!(
            action,
            Action::Cursor(..) | Action::Up | Action::Down | Action::Pan(..)
        )
    {
        return Action::Nothing;
    }
    action
}

/// The grid's own gestures (click, paint, move), then the view's: the
/// wheel zooms at the pointer, a drag with the middle button or with Ctrl
/// pans, a click on the minimap (which lies over the grid) moves the
/// window there.
fn mouse_action(mouse: &MouseEvent, screen: &Screen) -> Action {
    let (x, y) = (mouse.column, mouse.row);
    if let Some(action) = minimap_action(mouse, screen) {
        return action;
    }
    let button = |b: &MouseButton| match b {
        MouseButton::Left => Some(Button::Left),
        MouseButton::Right => Some(Button::Right),
        MouseButton::Middle => None,
    };
    let grabbing = |b: &MouseButton| {
        *b == MouseButton::Middle
            || (*b == MouseButton::Left && mouse.modifiers.contains(KeyModifiers::CONTROL))
    };
    let at = hit(screen, x, y);
    let pointer = match &mouse.kind {
        MouseEventKind::Down(b) if grabbing(b) => {
            return at.map_or(Action::Nothing, |_| Action::Grab(Grab::At(x, y)));
        }
        MouseEventKind::Drag(b) if grabbing(b) => return Action::Grab(Grab::To(x, y)),
        MouseEventKind::Up(b) if grabbing(b) => return Action::Grab(Grab::Release),
        MouseEventKind::ScrollUp | MouseEventKind::ScrollDown => {
            let inward = mouse.kind == MouseEventKind::ScrollUp;
            return at.map_or(Action::Nothing, |h| Action::ZoomAt(h.cell, inward));
        }
        MouseEventKind::Down(b) => button(b).map(|b| Pointer::Down(b, at)),
        MouseEventKind::Drag(b) => button(b).map(|b| Pointer::Drag(b, at)),
        MouseEventKind::Up(b) => button(b).map(|b| Pointer::Up(b, at)),
        MouseEventKind::Moved => return Action::Hover(at),
        _ => None,
    };
    pointer.map_or(Action::Nothing, Action::Pointer)
}

/// The minimap's box (its border too), where it is on screen.
fn minimap_box(screen: &Screen) -> Option<Rect> {
    let m = screen.minimap.as_ref()?;
    let a = m.area;
    Some(Rect::new(
        a.x.saturating_sub(1),
        a.y.saturating_sub(1),
        a.width + 2,
        a.height + 2,
    ))
}

/// Over the minimap: a press moves the window there; the rest does
/// nothing there (a gesture on the grid pauses, as off the grid).
fn minimap_action(mouse: &MouseEvent, screen: &Screen) -> Option<Action> {
    let (m, outer) = (screen.minimap.as_ref()?, minimap_box(screen)?);
    if !outer.contains(Position::new(mouse.column, mouse.row)) {
        return None;
    }
    Some(match mouse.kind {
        MouseEventKind::Down(MouseButton::Left) => {
            let a = m.area;
            let x = mouse.column.clamp(a.x, a.right().saturating_sub(1));
            let y = mouse.row.clamp(a.y, a.bottom().saturating_sub(1));
            m.cell_at(x, y).map_or(Action::Nothing, Action::Look)
        }
        MouseEventKind::Drag(b) if b != MouseButton::Middle => {
            let b = if b == MouseButton::Right {
                Button::Right
            } else {
                Button::Left
            };
            Action::Pointer(Pointer::Drag(b, None))
        }
        MouseEventKind::Moved => Action::Hover(None),
        _ => Action::Nothing,
    })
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

/// The grid cell at a screen position, if any (none under the minimap).
pub fn hit(screen: &Screen, x: u16, y: u16) -> Option<Hit> {
    if minimap_box(screen).is_some_and(|b| b.contains(Position::new(x, y))) {
        return None;
    }
    screen.grids.iter().enumerate().find_map(|(pane, g)| {
        let span = g.span_at(x, y)?;
        let cell = g.cell_at(x, y)?;
        Some(Hit { pane, cell, span })
    })
}
