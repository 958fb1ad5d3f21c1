//! A tiny exercise for the test that plays one script in a window and headless
//! (tests/tests/window_player.rs): every kind of input leaves a mark at an exact pixel, drawn
//! with scissored clears, so the two pictures must be equal, not merely alike.

use irg_core::app::{Ctx, Exercise, Input, Key, MouseButton};
use irg_core::glow::{self, HasContext};

/// Edge of the square a click leaves, in physical pixels.
const STAMP: i32 = 9;

struct Stamps {
    /// Clicks: where (physical window pixels, origin top-left) and which button.
    clicks: Vec<(f64, f64, MouseButton)>,
    /// `key c` switches the background.
    blue: bool,
    /// Wheel lines so far: one tick each along the top edge.
    lines: f32,
    /// Horizontal mouse motion so far: moves a marker along the bottom edge.
    motion: f64,
}

impl Exercise for Stamps {
    const TITLE: &'static str = "stamps";
    const SIZE: (u32, u32) = (120, 80);

    fn new(_ctx: &mut Ctx) -> anyhow::Result<Self> {
        Ok(Stamps {
            clicks: Vec::new(),
            blue: false,
            lines: 0.0,
            motion: 0.0,
        })
    }

    fn input(&mut self, _ctx: &mut Ctx, event: &Input) {
        match *event {
            Input::MousePress { button, x, y } => self.clicks.push((x, y, button)),
            Input::KeyPress(Key::Char('c')) => self.blue = !self.blue,
            Input::Scroll { dy } => self.lines += dy,
            Input::MouseMotion { dx, .. } => self.motion += dx,
            _ => {}
        }
    }

    fn render(&mut self, ctx: &mut Ctx) {
        let (_, h) = ctx.size();
        let h = h as i32;
        let gl = ctx.gl();
        // SAFETY: scissored clears of the bound screen.
        unsafe {
            let fill = |x: i32, y_from_top: i32, w: i32, hh: i32, c: [f32; 3]| {
                gl.scissor(x, h - y_from_top - hh, w, hh);
                gl.clear_color(c[0], c[1], c[2], 1.0);
                gl.clear(glow::COLOR_BUFFER_BIT);
            };
            gl.disable(glow::SCISSOR_TEST);
            let background = if self.blue { [0.0, 0.0, 0.4] } else { [0.0; 3] };
            gl.clear_color(background[0], background[1], background[2], 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT);
            gl.enable(glow::SCISSOR_TEST);
            for &(x, y, button) in &self.clicks {
                let colour = match button {
                    MouseButton::Left => [1.0, 0.0, 0.0],
                    MouseButton::Right => [0.0, 1.0, 0.0],
                    MouseButton::Middle => [1.0, 1.0, 0.0],
                };
                fill(
                    x as i32 - STAMP / 2,
                    y as i32 - STAMP / 2,
                    STAMP,
                    STAMP,
                    colour,
                );
            }
            for i in 0..self.lines.max(0.0) as i32 {
                fill(2 + 6 * i, 0, 4, 4, [1.0, 1.0, 1.0]);
            }
            if ctx.is_key_down(Key::Char('w')) {
                fill(0, h - 6, 30, 6, [1.0, 1.0, 1.0]);
            }
            fill(40 + self.motion as i32, h - 6, 6, 6, [1.0, 0.0, 1.0]);
            gl.disable(glow::SCISSOR_TEST);
        }
    }
}

fn main() -> std::process::ExitCode {
    irg_core::run::<Stamps>()
}
