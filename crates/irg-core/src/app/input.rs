//! Our own input events. Exercises match on these, never on winit's types, so the same code is
//! driven by a window, by a scripted headless run or by a test.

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

#[cfg(test)]
mod tests {
    use super::*;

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
