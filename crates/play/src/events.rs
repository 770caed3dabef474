//! The window's events read: window and device events feed the input the
//! controller moves by (keys held, the mouse's look), and what else they
//! ask for (the keys of [`super::keys::KEYS`], clicks, resizes, redraws)
//! comes back as an [`Action`] for the app to carry out.

use winit::dpi::PhysicalSize;
use winit::event::{DeviceEvent, ElementState, KeyEvent, MouseButton, WindowEvent};
use winit::keyboard::{KeyCode, PhysicalKey};

use crate::controller::Input;
use crate::gun::THROW_KEY;

/// What a window event asks of the app beyond the input it feeds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    /// Close or Esc: the window ends.
    Close,
    Resized(PhysicalSize<u32>),
    Redraw,
    /// [`THROW_KEY`]: a ball along the view.
    Throw,
    /// A mouse button for the gun.
    Click(MouseButton),
    /// Capture the cursor (true) or free it: Tab, or focus lost.
    Capture(bool),
    /// A toggle key: F fly/walk, G gravity, H help, R renderer, F1 the HUD.
    Toggle(KeyCode),
}

/// Feeds `event` to `input`; the action it asks for, if any.
pub fn window_event(event: &WindowEvent, input: &mut Input) -> Option<Action> {
    match *event {
        WindowEvent::CloseRequested => Some(Action::Close),
        WindowEvent::Resized(size) => Some(Action::Resized(size)),
        WindowEvent::RedrawRequested => Some(Action::Redraw),
        WindowEvent::KeyboardInput {
            event:
                KeyEvent {
                    physical_key: PhysicalKey::Code(code),
                    state,
                    repeat,
                    ..
                },
            ..
        } => key(code, state, repeat, input),
        WindowEvent::Focused(false) => {
            input.held.clear();
            input.looking = false;
            input.captured.then_some(Action::Capture(false))
        }
        WindowEvent::MouseInput {
            button,
            state: ElementState::Pressed,
            ..
        } if button != MouseButton::Left || input.captured => Some(Action::Click(button)),
        WindowEvent::MouseInput {
            button: MouseButton::Left,
            state,
            ..
        } => {
            input.looking = state == ElementState::Pressed;
            None
        }
        WindowEvent::CursorMoved { position, .. } => {
            let p = (position.x, position.y);
            if let Some(prev) = input.cursor
                && input.looking
                && !input.captured
            {
                input.look.0 += p.0 - prev.0;
                input.look.1 += p.1 - prev.1;
            }
            input.cursor = Some(p);
            None
        }
        _ => None,
    }
}

/// A key pressed or released: an action's key (held down, it repeats
/// nothing but Esc), else one held for the controller.
fn key(code: KeyCode, state: ElementState, repeat: bool, input: &mut Input) -> Option<Action> {
    match (code, state) {
        (KeyCode::Escape, ElementState::Pressed) => Some(Action::Close),
        (THROW_KEY, ElementState::Pressed) if !repeat => Some(Action::Throw),
        (KeyCode::Tab, ElementState::Pressed) if !repeat => Some(Action::Capture(!input.captured)),
        (
            KeyCode::KeyF | KeyCode::KeyG | KeyCode::KeyH | KeyCode::KeyR | KeyCode::F1,
            ElementState::Pressed,
        ) if !repeat => Some(Action::Toggle(code)),
        (code, ElementState::Pressed) => {
            input.held.insert(code);
            None
        }
        (code, ElementState::Released) => {
            input.held.remove(&code);
            None
        }
    }
}

/// Mouse motion turns the view while the cursor is captured.
pub fn device_event(event: &DeviceEvent, input: &mut Input) {
    if let DeviceEvent::MouseMotion { delta } = *event
        && input.captured
    {
        input.look.0 += delta.0;
        input.look.1 += delta.1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pressed(code: KeyCode, repeat: bool, input: &mut Input) -> Option<Action> {
        key(code, ElementState::Pressed, repeat, input)
    }

    #[test]
    fn action_keys_act_once_and_other_keys_are_held() {
        let mut input = Input::default();
        assert_eq!(pressed(THROW_KEY, false, &mut input), Some(Action::Throw));
        assert_eq!(
            pressed(KeyCode::Tab, false, &mut input),
            Some(Action::Capture(true))
        );
        assert_eq!(
            pressed(KeyCode::KeyR, false, &mut input),
            Some(Action::Toggle(KeyCode::KeyR))
        );
        assert!(input.held.is_empty());
        // Held down, an action key is held like any other, except Esc.
        assert_eq!(pressed(KeyCode::KeyR, true, &mut input), None);
        assert!(input.held.contains(&KeyCode::KeyR));
        assert_eq!(
            pressed(KeyCode::Escape, true, &mut input),
            Some(Action::Close)
        );
        assert_eq!(pressed(KeyCode::KeyW, false, &mut input), None);
        key(KeyCode::KeyW, ElementState::Released, false, &mut input);
        assert!(!input.held.contains(&KeyCode::KeyW));
    }

    #[test]
    fn losing_focus_lets_go_of_keys_and_of_a_captured_cursor() {
        let mut input = Input::default();
        input.held.insert(KeyCode::KeyW);
        input.looking = true;
        assert_eq!(window_event(&WindowEvent::Focused(false), &mut input), None);
        assert!(input.held.is_empty() && !input.looking);
        input.captured = true;
        assert_eq!(
            window_event(&WindowEvent::Focused(false), &mut input),
            Some(Action::Capture(false))
        );
    }
}
