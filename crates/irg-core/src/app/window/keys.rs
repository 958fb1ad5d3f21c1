//! winit's keys, buttons and wheel deltas in our input vocabulary: the one place that knows
//! both, so exercises and scripts only ever see [`Key`] and [`MouseButton`].

use winit::event::MouseScrollDelta;
use winit::keyboard::{Key as WinitKey, NamedKey};

use crate::input::{Key, MouseButton};

/// Pixels of a touchpad's smooth scrolling that count as one wheel line.
const PIXELS_PER_LINE: f64 = 20.0;

/// The key a winit key event means, by its logical meaning on the user's layout (so `+` is plus
/// on a Croatian keyboard, where it has a key of its own); `None` for keys the labs do not use.
pub(super) fn translate_key(key: &WinitKey) -> Option<Key> {
    Some(match key {
        WinitKey::Named(n) => match n {
            NamedKey::Space => Key::Space,
            NamedKey::Enter => Key::Enter,
            NamedKey::Escape => Key::Escape,
            NamedKey::Tab => Key::Tab,
            NamedKey::Backspace => Key::Backspace,
            NamedKey::Shift => Key::Shift,
            NamedKey::ArrowLeft => Key::Left,
            NamedKey::ArrowRight => Key::Right,
            NamedKey::ArrowUp => Key::Up,
            NamedKey::ArrowDown => Key::Down,
            NamedKey::F1 => Key::F(1),
            NamedKey::F2 => Key::F(2),
            NamedKey::F3 => Key::F(3),
            NamedKey::F4 => Key::F(4),
            NamedKey::F5 => Key::F(5),
            NamedKey::F6 => Key::F(6),
            NamedKey::F7 => Key::F(7),
            NamedKey::F8 => Key::F(8),
            NamedKey::F9 => Key::F(9),
            NamedKey::F10 => Key::F(10),
            NamedKey::F11 => Key::F(11),
            NamedKey::F12 => Key::F(12),
            _ => return None,
        },
        WinitKey::Character(s) => {
            let mut chars = s.chars();
            let c = chars.next()?;
            if chars.next().is_some() {
                // A dead key's composition or an IME string is not one key.
                return None;
            }
            match c {
                // '=' shares the key with '+' on US layouts; Croatian layouts have '+' unshifted.
                '+' | '=' => Key::Plus,
                '-' | '_' => Key::Minus,
                ' ' => Key::Space,
                c if c.is_alphanumeric() => Key::Char(c.to_lowercase().next().unwrap_or(c)),
                _ => return None,
            }
        }
        _ => return None,
    })
}

/// The mouse button of a winit button; `None` for back/forward and other extra buttons.
pub(super) fn translate_button(button: winit::event::MouseButton) -> Option<MouseButton> {
    match button {
        winit::event::MouseButton::Left => Some(MouseButton::Left),
        winit::event::MouseButton::Right => Some(MouseButton::Right),
        winit::event::MouseButton::Middle => Some(MouseButton::Middle),
        _ => None,
    }
}

/// Wheel motion in lines, up positive, for a mouse wheel's lines or a touchpad's pixels.
pub(super) fn scroll_lines(delta: MouseScrollDelta) -> f32 {
    match delta {
        MouseScrollDelta::LineDelta(_, y) => y,
        MouseScrollDelta::PixelDelta(p) => (p.y / PIXELS_PER_LINE) as f32,
    }
}

#[cfg(test)]
mod tests {
    use winit::dpi::PhysicalPosition;
    use winit::keyboard::SmolStr;

    use super::*;

    fn character(s: &str) -> Option<Key> {
        translate_key(&WinitKey::Character(SmolStr::new(s)))
    }

    #[test]
    fn letters_are_lower_case_whatever_the_shift() {
        assert_eq!(character("a"), Some(Key::Char('a')));
        assert_eq!(character("A"), Some(Key::Char('a')));
        assert_eq!(character("7"), Some(Key::Char('7')));
        // Croatian letters are letters too.
        assert_eq!(character("Č"), Some(Key::Char('č')));
    }

    #[test]
    fn plus_and_minus_on_every_layout() {
        // US: '=' is the unshifted plus key; HR: '+' has its own key; keypad sends '+' and '-'.
        for s in ["+", "="] {
            assert_eq!(character(s), Some(Key::Plus), "{s}");
        }
        for s in ["-", "_"] {
            assert_eq!(character(s), Some(Key::Minus), "{s}");
        }
        assert_eq!(character(" "), Some(Key::Space));
    }

    #[test]
    fn keys_the_labs_do_not_use_are_dropped() {
        assert_eq!(character("."), None);
        assert_eq!(character(""), None);
        assert_eq!(character("ab"), None, "a composed string is not a key");
        assert_eq!(translate_key(&WinitKey::Named(NamedKey::CapsLock)), None);
        assert_eq!(translate_key(&WinitKey::Dead(Some('^'))), None);
    }

    #[test]
    fn named_keys() {
        let cases = [
            (NamedKey::Escape, Key::Escape),
            (NamedKey::Tab, Key::Tab),
            (NamedKey::Shift, Key::Shift),
            (NamedKey::ArrowLeft, Key::Left),
            (NamedKey::ArrowDown, Key::Down),
            (NamedKey::F1, Key::F(1)),
            (NamedKey::F12, Key::F(12)),
            (NamedKey::Space, Key::Space),
        ];
        for (named, key) in cases {
            assert_eq!(
                translate_key(&WinitKey::Named(named)),
                Some(key),
                "{named:?}"
            );
        }
    }

    #[test]
    fn buttons_and_wheel() {
        use winit::event::MouseButton as W;
        assert_eq!(translate_button(W::Left), Some(MouseButton::Left));
        assert_eq!(translate_button(W::Middle), Some(MouseButton::Middle));
        assert_eq!(translate_button(W::Back), None);
        assert_eq!(scroll_lines(MouseScrollDelta::LineDelta(0.0, -2.0)), -2.0);
        let pixels = MouseScrollDelta::PixelDelta(PhysicalPosition::new(0.0, 40.0));
        assert_eq!(scroll_lines(pixels), 2.0);
    }
}
