//! The input vocabulary: our own events, keys, held-key state and control lines. A leaf module
//! that every layer may use: exercises, [`scene`](crate::scene)'s camera controls and both
//! runners speak it, and only the windowed runner knows winit's types.

use std::collections::HashSet;

use glam::Vec2;

/// A mouse button.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MouseButton {
    /// Left button.
    Left,
    /// Right button.
    Right,
    /// Middle button.
    Middle,
}

/// A key, by what it means rather than where it sits: `Char('+')` is plus on any keyboard layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Key {
    /// A letter (always lower case) or digit.
    Char(char),
    /// Space bar.
    Space,
    /// `+` (also keypad plus).
    Plus,
    /// `-` (also keypad minus).
    Minus,
    /// Enter / Return.
    Enter,
    /// Escape (quits a windowed run).
    Escape,
    /// Tab.
    Tab,
    /// Backspace.
    Backspace,
    /// Function keys F1..F12.
    F(u8),
    /// Arrow left.
    Left,
    /// Arrow right.
    Right,
    /// Arrow up.
    Up,
    /// Arrow down.
    Down,
    /// Shift (either).
    Shift,
}

impl Key {
    /// Parses a key name of the input-script grammar: letters, digits, `space`, `plus`, `minus`,
    /// `enter`, `escape`, `tab`, `backspace`, `shift`, `f1`..`f12`, `left`, `right`, `up`, `down`.
    pub fn parse(name: &str) -> Option<Key> {
        let lower = name.to_ascii_lowercase();
        let key = match lower.as_str() {
            "space" => Key::Space,
            "plus" | "+" => Key::Plus,
            "minus" | "-" => Key::Minus,
            "enter" | "return" => Key::Enter,
            "escape" | "esc" => Key::Escape,
            "tab" => Key::Tab,
            "backspace" => Key::Backspace,
            "shift" => Key::Shift,
            "left" => Key::Left,
            "right" => Key::Right,
            "up" => Key::Up,
            "down" => Key::Down,
            _ => {
                let mut chars = lower.chars();
                match (chars.next(), chars.next()) {
                    (Some(c), None) if c.is_ascii_alphanumeric() => Key::Char(c),
                    (Some('f'), Some(_)) => {
                        let n: u8 = lower[1..].parse().ok()?;
                        if !(1..=12).contains(&n) {
                            return None;
                        }
                        Key::F(n)
                    }
                    _ => return None,
                }
            }
        };
        Some(key)
    }
}

/// One input event. Positions are physical window pixels with the origin at the top-left, as the
/// window system gives them; `Ctx` has helpers to turn them into NDC or raster fragments.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// A button went down at a position.
    MousePress {
        /// Which button.
        button: MouseButton,
        /// Physical pixels from the left edge.
        x: f64,
        /// Physical pixels from the top edge.
        y: f64,
    },
    /// A button went up at a position.
    MouseRelease {
        /// Which button.
        button: MouseButton,
        /// Physical pixels from the left edge.
        x: f64,
        /// Physical pixels from the top edge.
        y: f64,
    },
    /// The cursor moved to a position inside the window.
    CursorMoved {
        /// Physical pixels from the left edge.
        x: f64,
        /// Physical pixels from the top edge.
        y: f64,
    },
    /// Relative mouse motion (unclamped by the window edges): what camera steering uses.
    MouseMotion {
        /// Horizontal motion, right positive.
        dx: f64,
        /// Vertical motion, down positive.
        dy: f64,
    },
    /// A key went down (repeats are not reported).
    KeyPress(Key),
    /// A key went up.
    KeyRelease(Key),
    /// Wheel motion in lines, up positive.
    Scroll {
        /// Vertical lines.
        dy: f32,
    },
    /// The drawable area changed to this many physical pixels (never 0x0: a minimised window is not
    /// reported until it is restored).
    Resized {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
}

impl Input {
    /// The event with its window positions multiplied by `factor`: a script's logical pixels made
    /// physical, so a script clicks the same spot at every scale factor. Relative motion (a
    /// device's raw units, what camera steering is tuned to) and sizes stay as they are.
    pub(crate) fn at_scale(self, factor: f64) -> Input {
        match self {
            Input::MousePress { button, x, y } => Input::MousePress {
                button,
                x: x * factor,
                y: y * factor,
            },
            Input::MouseRelease { button, x, y } => Input::MouseRelease {
                button,
                x: x * factor,
                y: y * factor,
            },
            Input::CursorMoved { x, y } => Input::CursorMoved {
                x: x * factor,
                y: y * factor,
            },
            other => other,
        }
    }
}

/// One line of an exercise's controls, as F1 and `--help` print them.
#[derive(Debug, Clone, Copy)]
pub struct Control {
    /// The key or mouse action, e.g. "T" or "right click".
    pub keys: &'static str,
    /// What it does.
    pub action: &'static str,
}

/// Joins lists of controls into one array at compile time, so an exercise's `CONTROLS` can start
/// with shared lines (for example [`crate::scene::FpsControls::HELP`]) without copying them:
/// `const CONTROLS: [Control; N] = join_controls(&[FpsControls::HELP, OWN]);`
pub const fn join_controls<const N: usize>(parts: &[&[Control]]) -> [Control; N] {
    let mut out = [Control {
        keys: "",
        action: "",
    }; N];
    let (mut i, mut k) = (0, 0);
    while i < parts.len() {
        let mut j = 0;
        while j < parts[i].len() {
            assert!(
                k < N,
                "join_controls: N is smaller than the number of controls"
            );
            out[k] = parts[i][j];
            k += 1;
            j += 1;
        }
        i += 1;
    }
    assert!(
        k == N,
        "join_controls: N must be the total number of controls"
    );
    out
}

/// What the input so far leaves behind: the keys held now and the last cursor position. The
/// runner updates it before an exercise sees each event, so `update` can move a camera for as
/// long as a key is down.
#[derive(Debug, Clone, Default)]
pub struct HeldKeys {
    down: HashSet<Key>,
    cursor: Option<(f64, f64)>,
}

impl HeldKeys {
    /// Whether `key` is held now.
    pub fn is_down(&self, key: Key) -> bool {
        self.down.contains(&key)
    }

    /// Whether any key is held (the windowed runner keeps drawing while one is).
    pub fn any_down(&self) -> bool {
        !self.down.is_empty()
    }

    /// +1 while only `plus` is held, -1 while only `minus` is, 0 for neither or both: one axis of
    /// movement (`d`/`a` for x, arrows for a light's angle).
    pub fn axis(&self, plus: Key, minus: Key) -> f32 {
        f32::from(u8::from(self.is_down(plus))) - f32::from(u8::from(self.is_down(minus)))
    }

    /// Last cursor position in physical window pixels (origin top-left), if it was ever inside.
    pub fn cursor(&self) -> Option<(f64, f64)> {
        self.cursor
    }

    /// Takes one event into account.
    pub fn track(&mut self, event: &Input) {
        match event {
            Input::KeyPress(k) => {
                self.down.insert(*k);
            }
            Input::KeyRelease(k) => {
                self.down.remove(k);
            }
            Input::CursorMoved { x, y }
            | Input::MousePress { x, y, .. }
            | Input::MouseRelease { x, y, .. } => self.cursor = Some((*x, *y)),
            Input::Resized { .. } | Input::MouseMotion { .. } | Input::Scroll { .. } => {}
        }
    }

    /// Forgets every held key: the window lost focus, so no key-up will come.
    pub fn release_all(&mut self) {
        self.down.clear();
    }
}

/// Converts a window position (physical pixels, origin top-left) to normalised device
/// coordinates of a drawable of `size` physical pixels: x right, y up, both in [-1, 1]. A pixel
/// `(x, y)` as input reports it means its centre.
pub fn window_to_ndc(x: f64, y: f64, size: (u32, u32)) -> Vec2 {
    window_edge_to_ndc(x + 0.5, y + 0.5, size)
}

/// Converts a point on the window's pixel grid (pixel edges, e.g. a rectangle's corner; (0, 0) is
/// the window's top-left corner, `size` its bottom-right) to normalised device coordinates: the
/// one place where window y is flipped for OpenGL.
pub fn window_edge_to_ndc(x: f64, y: f64, size: (u32, u32)) -> Vec2 {
    let (w, h) = (f64::from(size.0.max(1)), f64::from(size.1.max(1)));
    Vec2::new((2.0 * x / w - 1.0) as f32, (1.0 - 2.0 * y / h) as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_axis_is_the_difference_of_two_keys() {
        let mut keys = HeldKeys::default();
        let (d, a) = (Key::Char('d'), Key::Char('a'));
        assert_eq!(keys.axis(d, a), 0.0);
        keys.track(&Input::KeyPress(d));
        assert_eq!(keys.axis(d, a), 1.0);
        keys.track(&Input::KeyPress(a));
        assert_eq!(keys.axis(d, a), 0.0, "both held cancel");
        keys.track(&Input::KeyRelease(d));
        assert_eq!(keys.axis(d, a), -1.0);
        keys.release_all();
        assert!(!keys.any_down());
    }

    #[test]
    fn window_corners_map_to_ndc_corners() {
        let size = (200, 100);
        let top_left = window_to_ndc(-0.5, -0.5, size);
        let bottom_right = window_to_ndc(199.5, 99.5, size);
        assert_eq!(top_left, Vec2::new(-1.0, 1.0));
        assert_eq!(bottom_right, Vec2::new(1.0, -1.0));
        assert_eq!(window_to_ndc(99.5, 49.5, size), Vec2::ZERO);
        assert_eq!(window_edge_to_ndc(0.0, 0.0, size), Vec2::new(-1.0, 1.0));
        assert_eq!(window_edge_to_ndc(200.0, 100.0, size), Vec2::new(1.0, -1.0));
        assert_eq!(window_edge_to_ndc(50.0, 75.0, size), Vec2::new(-0.5, -0.5));
    }

    #[test]
    fn scripts_scale_positions_not_motion() {
        let press = Input::MousePress {
            button: MouseButton::Left,
            x: 10.5,
            y: 3.0,
        };
        assert_eq!(
            press.at_scale(2.0),
            Input::MousePress {
                button: MouseButton::Left,
                x: 21.0,
                y: 6.0
            }
        );
        let motion = Input::MouseMotion { dx: 5.0, dy: -2.0 };
        assert_eq!(motion.clone().at_scale(2.0), motion);
        assert_eq!(
            Input::KeyPress(Key::Tab).at_scale(2.0),
            Input::KeyPress(Key::Tab)
        );
    }
}
