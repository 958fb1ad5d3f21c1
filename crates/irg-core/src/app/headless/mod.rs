//! The headless runner: an OpenGL 3.3 core context that shows nothing, an offscreen framebuffer,
//! and a fixed time step. The context comes from a windowless API (a surfaceless context on an
//! EGL device, Mesa's llvmpipe on a machine without a GPU; CGL on macOS) or, where that fails,
//! from an invisible window (`window::hidden`: WGL, GLX or EGL); `IRG_HEADLESS` forces one path.
//! Every path renders into the same offscreen framebuffer, so pictures do not depend on it.
//!
//! Its parts, one file per path so a fix for one system touches one file: `choice` picks the path
//! (`IRG_HEADLESS`, the defaults, the error naming each path tried) and holds what keeps a context
//! alive; `egl` is the EGL device (not on macOS), `cgl` macOS' windowless context, `window` the
//! hand-off of an invisible window's context; `framebuffer` is the offscreen target every path
//! renders into, fitted to the driver's limits. This file runs an exercise on them.

mod choice;
mod framebuffer;
mod window;

// Each platform's path is compiled only where its API exists; `choice` says why it is missing
// elsewhere.
#[cfg(target_os = "macos")]
mod cgl;
#[cfg(not(target_vendor = "apple"))]
mod egl;

use std::path::Path;
use std::rc::Rc;

use self::choice::{HeadlessGl, KeepAlive};
use self::framebuffer::Framebuffer;
use super::ctx::Ctx;
use super::player::{deliver, draw_frame, render_still, Next, Player, Stage, StageView};
use super::script::Step;
use super::{Exercise, RunOptions, StartError};
use crate::assets::Assets;
use crate::gl::{GlError, GlErrorCounter, Screen};
use crate::input::Input;

pub use self::choice::{HeadlessPath, HEADLESS_ENV};

/// The fixed time step of headless runs, so animations and camera flights are reproducible.
pub const HEADLESS_DT: f32 = 1.0 / 60.0;

/// One headless run of an exercise: the context, the offscreen target, the exercise and its `Ctx`.
/// Tests drive it step by step; `--headless` runs a script through it.
pub struct HeadlessRun<E: Exercise> {
    // Field order is drop order: the exercise and the context's users go before the context.
    exercise: Option<E>,
    ctx: Ctx,
    target: Framebuffer,
    frames: u64,
    gl_holder: Rc<glow::Context>,
    keep: KeepAlive,
}

impl<E: Exercise> HeadlessRun<E> {
    /// Creates the context and the exercise at `size` (the exercise's default when `None`).
    pub fn new(size: Option<(u32, u32)>, model: Option<&Path>) -> Result<Self, StartError> {
        let size = size.unwrap_or(E::SIZE);
        let HeadlessGl { mut gl, keep, .. } = HeadlessGl::new()?;
        let errors = GlErrorCounter::default();
        errors.install(&mut gl);
        let gl = Rc::new(gl);
        let (target, size) = Framebuffer::new(&gl, size)?;
        let assets = Assets::locate().map_err(|e| StartError::Exercise(e.into()))?;
        let mut ctx = Ctx::new(
            Rc::clone(&gl),
            assets,
            model.map(Path::to_path_buf),
            Screen::new(target.framebuffer(), size),
            errors,
        );
        ctx.begin_frame();
        let exercise = E::new(&mut ctx).map_err(StartError::Exercise)?;
        Ok(HeadlessRun {
            exercise: Some(exercise),
            ctx,
            target,
            frames: 0,
            gl_holder: gl,
            keep,
        })
    }

    /// The exercise, to inspect its state in a test.
    pub fn exercise(&self) -> &E {
        self.exercise.as_ref().expect("exercise exists until drop")
    }

    /// The exercise, mutably.
    pub fn exercise_mut(&mut self) -> &mut E {
        self.exercise.as_mut().expect("exercise exists until drop")
    }

    /// The runtime context.
    pub fn ctx(&self) -> &Ctx {
        &self.ctx
    }

    /// The exercise and the context together, for a test that calls an exercise's method taking
    /// `&mut Ctx`.
    pub fn exercise_and_ctx(&mut self) -> (&mut E, &mut Ctx) {
        (
            self.exercise.as_mut().expect("exercise exists until drop"),
            &mut self.ctx,
        )
    }

    /// The runtime context, mutably (tests reload shaders through it).
    pub fn ctx_mut(&mut self) -> &mut Ctx {
        &mut self.ctx
    }

    /// The address of the GL function `name` on this run's context (null when the driver lacks
    /// it), for tests that need an entry point glow does not wrap, such as `glIsVertexArray`.
    pub fn gl_proc_address(&self, name: &std::ffi::CStr) -> *const std::ffi::c_void {
        self.keep.get_proc_address(name)
    }

    /// Frames rendered so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Delivers one input event.
    pub fn send(&mut self, event: &Input) {
        if let Some(ex) = self.exercise.as_mut() {
            deliver(ex, &mut self.ctx, event);
        }
    }

    /// Renders one frame: update by the fixed step, then render.
    pub fn frame(&mut self) {
        self.ctx.advance_time(HEADLESS_DT);
        if let Some(ex) = self.exercise.as_mut() {
            draw_frame(ex, &mut self.ctx, HEADLESS_DT);
        }
        self.frames += 1;
    }

    /// Changes the drawable size, as a window resize would. A size beyond the driver's limits is
    /// clamped to them with a warning, as at the start.
    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), GlError> {
        let (width, height) = self.target.resize(&self.gl_holder, (width, height))?;
        self.ctx.set_size((width, height));
        self.send(&Input::Resized { width, height });
        Ok(())
    }

    /// Reads back the last frame, right side up.
    pub fn screenshot(&self) -> image::RgbaImage {
        self.target.read(&self.gl_holder, self.ctx.size())
    }

    /// Plays script steps as a window would, with the same script player: events, `frames N`,
    /// resizes, and `screenshot` steps, which write the exercise as it is after the steps before
    /// them.
    pub fn play(&mut self, steps: &[Step]) -> anyhow::Result<()> {
        let mut player = Player::new(steps.to_vec(), Some(0), None);
        if self.frames > 0 {
            player.already_drawn();
        }
        while player.next(self)? == Next::Frame {
            self.frame();
            player.drawn();
        }
        Ok(())
    }

    /// Plays one script step ([`play`](Self::play)).
    pub fn apply(&mut self, step: &Step) -> anyhow::Result<()> {
        self.play(std::slice::from_ref(step))
    }
}

impl<E: Exercise> Stage for HeadlessRun<E> {
    fn view(&self) -> StageView {
        self.ctx.stage_view()
    }

    fn send(&mut self, event: &Input) {
        HeadlessRun::send(self, event);
    }

    fn request_size(&mut self, (width, height): (u32, u32)) -> anyhow::Result<()> {
        Ok(self.resize(width, height)?)
    }

    fn still(&mut self) -> image::RgbaImage {
        match self.exercise.as_mut() {
            Some(ex) => render_still(ex, &mut self.ctx),
            None => self.screenshot(),
        }
    }
}

impl<E: Exercise> Drop for HeadlessRun<E> {
    fn drop(&mut self) {
        // The exercise deletes its GL objects while the context is still current.
        self.exercise = None;
        self.target.destroy(&self.gl_holder);
    }
}

/// `--headless`: the script, then `--frames` frames (default 1), then the screenshot, all by the
/// same [`Player`] as a window.
pub(crate) fn run_to_end<E: Exercise>(options: RunOptions) -> anyhow::Result<()> {
    let mut run = HeadlessRun::<E>::new(options.size, options.model.as_deref())?;
    let mut player = Player::for_run(&options, true);
    while player.next(&mut run)? == Next::Frame {
        run.frame();
        player.drawn();
    }
    let errors = run.ctx.errors().count();
    if errors > 0 {
        log::warn!("{errors} OpenGL error(s) during the run (RUST_LOG=debug shows them)");
    }
    Ok(())
}
