//! The current colour: a selected component changed by `+`/`-`, or a palette on the digit keys.

use irg_core::glam::Vec3;
use irg_core::Key;

/// How much one `+` or `-` changes the selected component.
pub const STEP: f32 = 0.1;

/// The colour of the first clicks, before any key is pressed.
pub const INITIAL_COLOR: Vec3 = Vec3::new(0.2, 0.6, 1.0);

/// Digit keys 1..9 and 0, in that order: red, green, blue, yellow, cyan, magenta, orange, purple,
/// white, black.
pub const PALETTE: [Vec3; 10] = [
    Vec3::new(1.0, 0.0, 0.0),
    Vec3::new(0.0, 1.0, 0.0),
    Vec3::new(0.0, 0.0, 1.0),
    Vec3::new(1.0, 1.0, 0.0),
    Vec3::new(0.0, 1.0, 1.0),
    Vec3::new(1.0, 0.0, 1.0),
    Vec3::new(1.0, 0.5, 0.0),
    Vec3::new(0.5, 0.0, 1.0),
    Vec3::new(1.0, 1.0, 1.0),
    Vec3::new(0.0, 0.0, 0.0),
];

/// The current colour and which of its components `+`/`-` change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColorPicker {
    /// The colour new vertices get.
    pub color: Vec3,
    /// 0 = red, 1 = green, 2 = blue.
    pub component: usize,
}

impl Default for ColorPicker {
    fn default() -> Self {
        ColorPicker {
            color: INITIAL_COLOR,
            component: 0,
        }
    }
}

impl ColorPicker {
    // BEGIN SOLUTION
    // task: change the current colour from the keyboard: r, g, b select a component, + and - change it (or a palette) (lab 3, 3.2)
    // starter: /// Applies a key; `true` when it was one of the picker's keys.
    // starter: pub fn key(&mut self, key: Key) -> bool {
    // starter:     missing!();
    // starter:     let _ = key;
    // starter:     false
    // starter: }
    /// Applies a key; `true` when it was one of the picker's keys (r, g, b, +, -, digits).
    pub fn key(&mut self, key: Key) -> bool {
        match key {
            Key::Char('r') => self.component = 0,
            Key::Char('g') => self.component = 1,
            Key::Char('b') => self.component = 2,
            Key::Plus => self.change(STEP),
            Key::Minus => self.change(-STEP),
            Key::Char(d) if d.is_ascii_digit() => {
                // '1' is the first entry, '0' the last, as on the keyboard.
                let slot = (d as usize - '0' as usize + 9) % 10;
                self.color = PALETTE[slot];
            }
            _ => return false,
        }
        true
    }

    fn change(&mut self, delta: f32) {
        let c = &mut self.color[self.component];
        // Rounded to the step so that ten presses land exactly on 0 or 1.
        *c = (((*c + delta) / STEP).round() * STEP).clamp(0.0, 1.0);
    }
    // END SOLUTION

    /// Name of the selected component, for the console.
    pub fn component_name(&self) -> &'static str {
        ["red", "green", "blue"][self.component]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plus_and_minus_change_the_selected_component_within_0_1() {
        let mut p = ColorPicker::default();
        assert!(p.key(Key::Char('r')) && p.key(Key::Plus));
        assert!((p.color - Vec3::new(0.3, 0.6, 1.0)).abs().max_element() < 1e-6);
        p.key(Key::Char('b'));
        p.key(Key::Plus);
        assert_eq!(p.color.z, 1.0);
        p.key(Key::Char('g'));
        for _ in 0..20 {
            p.key(Key::Minus);
        }
        assert_eq!(p.color.y, 0.0);
        assert!(!p.key(Key::Char('x')));
    }

    #[test]
    fn digits_pick_the_palette() {
        let mut p = ColorPicker::default();
        p.key(Key::Char('1'));
        assert_eq!(p.color, PALETTE[0]);
        p.key(Key::Char('0'));
        assert_eq!(p.color, Vec3::ZERO);
        p.key(Key::Char('3'));
        assert_eq!(p.color, Vec3::new(0.0, 0.0, 1.0));
    }
}
