//! A tiny exercise for the window test of `Ctx::time` (tests/tests/window_clock.rs): each update
//! prints the runtime's clock beside the wall-clock seconds since `main` started, and the third
//! update stalls for a quarter of a second, as a dragged window or a breakpoint would.

use std::sync::OnceLock;
use std::time::{Duration, Instant};

use irg_core::app::{Ctx, Exercise};
use irg_core::glow::{self, HasContext};

static STARTED: OnceLock<Instant> = OnceLock::new();

/// How long the third update stalls.
const STALL: Duration = Duration::from_millis(250);

struct Clock {
    updates: u32,
}

impl Exercise for Clock {
    const TITLE: &'static str = "clock";
    const SIZE: (u32, u32) = (64, 48);

    fn new(_ctx: &mut Ctx) -> anyhow::Result<Self> {
        Ok(Clock { updates: 0 })
    }

    fn update(&mut self, ctx: &mut Ctx, _dt: f32) {
        self.updates += 1;
        let wall = STARTED.get().map_or(0.0, |s| s.elapsed().as_secs_f64());
        println!(
            "update {} time {:.4} wall {wall:.4}",
            self.updates,
            ctx.time()
        );
        if self.updates == 3 {
            std::thread::sleep(STALL);
        }
    }

    fn render(&mut self, ctx: &mut Ctx) {
        // SAFETY: a plain clear of the bound screen.
        unsafe {
            ctx.gl().clear_color(0.0, 0.0, 0.0, 1.0);
            ctx.gl().clear(glow::COLOR_BUFFER_BIT);
        }
    }
}

fn main() -> std::process::ExitCode {
    STARTED.get_or_init(Instant::now);
    irg_core::run::<Clock>()
}
