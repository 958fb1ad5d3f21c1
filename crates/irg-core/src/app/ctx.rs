use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use glam::Vec2;
use glow::HasContext;

use super::input::{Input, Key};
use crate::assets::{AssetError, Assets};
use crate::gl::{GlErrorCounter, Shader, ShaderError, WeakShader};

/// What an exercise sees of the runtime: the GL context, the asset folders, the drawable size, held
/// keys and the cursor, time, and a few requests back to the runner (quit, grab the mouse).
pub struct Ctx {
    gl: Rc<glow::Context>,
    assets: Assets,
    model: Option<PathBuf>,
    size: (u32, u32),
    scale_factor: f64,
    screen: Option<glow::Framebuffer>,
    headless: bool,
    time: f32,
    keys_down: HashSet<Key>,
    cursor: Option<(f64, f64)>,
    errors: GlErrorCounter,
    shaders: Vec<WeakShader>,
    pub(crate) quit_requested: bool,
    pub(crate) grab_requested: Option<bool>,
    pub(crate) animating: bool,
}

impl Ctx {
    pub(crate) fn new(
        gl: Rc<glow::Context>,
        assets: Assets,
        model: Option<PathBuf>,
        size: (u32, u32),
        screen: Option<glow::Framebuffer>,
        errors: GlErrorCounter,
    ) -> Self {
        Ctx {
            gl,
            assets,
            model,
            size,
            scale_factor: 1.0,
            screen,
            headless: screen.is_some(),
            time: 0.0,
            keys_down: HashSet::new(),
            cursor: None,
            errors,
            shaders: Vec::new(),
            quit_requested: false,
            grab_requested: None,
            animating: false,
        }
    }

    /// The OpenGL context (glow). Call `unsafe { ctx.gl().draw_arrays(..) }` as the labs do.
    pub fn gl(&self) -> &glow::Context {
        &self.gl
    }

    /// A shared handle to the context, for objects that outlive one call (buffers, shaders).
    pub fn gl_rc(&self) -> &Rc<glow::Context> {
        &self.gl
    }

    /// Where shaders and resources are found.
    pub fn assets(&self) -> &Assets {
        &self.assets
    }

    /// The model given on the command line, else `resources/<default>`.
    pub fn model_path(&self, default: &str) -> Result<PathBuf, AssetError> {
        match &self.model {
            Some(p) => Ok(p.clone()),
            None => self.assets.resource(default),
        }
    }

    /// Whether a model was given on the command line.
    pub fn model_override(&self) -> Option<&Path> {
        self.model.as_deref()
    }

    /// Loads a shader program from files under `shaders/` and registers it for hot reload.
    pub fn load_shader(&mut self, files: &[&str]) -> Result<Shader, ShaderError> {
        let shader = Shader::from_files(&self.gl, &self.assets, files)?;
        self.shaders.push(shader.downgrade());
        Ok(shader)
    }

    /// Rebuilds every registered shader that uses `changed`; failures are printed with file:line
    /// and leave the old program in use. Returns how many were rebuilt.
    pub fn reload_shaders(&mut self, changed: &[PathBuf]) -> usize {
        let mut rebuilt = 0;
        // Programs the exercise dropped are forgotten here.
        self.shaders.retain(|w| w.upgrade().is_some());
        for shader in self.shaders.iter().filter_map(WeakShader::upgrade) {
            if !changed.iter().any(|c| shader.uses_file(c)) {
                continue;
            }
            match shader.reload() {
                Ok(()) => {
                    rebuilt += 1;
                    eprintln!("reloaded {shader:?}");
                }
                Err(e) => eprintln!("shader reload failed, keeping the previous program:\n{e}"),
            }
        }
        rebuilt
    }

    /// Drawable size in physical pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Physical pixels per logical pixel: 2 on a Retina display or at 200 % in Windows, 1 headless.
    /// Window sizes and raster fragments are logical, so the labs look the same size on every
    /// screen; [`size`](Self::size), input positions and screenshots are physical.
    pub fn scale_factor(&self) -> f64 {
        self.scale_factor
    }

    /// Width / height of the drawable.
    pub fn aspect(&self) -> f32 {
        self.size.0 as f32 / self.size.1.max(1) as f32
    }

    /// Whether this run is headless (offscreen, fixed time step).
    pub fn is_headless(&self) -> bool {
        self.headless
    }

    /// Seconds since the program started (what lab 3's `u_time` is): wall-clock seconds in a
    /// window, so a stall or a dragged window does not hold it back (unlike the `dt` that
    /// `update` gets, which is clamped to 0.1 s); headless, the frames so far times the fixed step
    /// [`HEADLESS_DT`](crate::app::HEADLESS_DT), so runs and screenshots are reproducible.
    pub fn time(&self) -> f32 {
        self.time
    }

    /// Whether a key is held now (for movement that lasts while a key is down).
    pub fn is_key_down(&self, key: Key) -> bool {
        self.keys_down.contains(&key)
    }

    /// Whether any key is held (the windowed runner keeps drawing while one is).
    pub fn any_key_down(&self) -> bool {
        !self.keys_down.is_empty()
    }

    /// Last cursor position in physical window pixels (origin top-left), if it was ever inside.
    pub fn cursor(&self) -> Option<(f64, f64)> {
        self.cursor
    }

    /// Converts a window position (physical pixels, origin top-left) to normalised device
    /// coordinates: x right, y up, both in [-1, 1] across the drawable.
    pub fn window_to_ndc(&self, x: f64, y: f64) -> Vec2 {
        let (w, h) = (self.size.0.max(1) as f64, self.size.1.max(1) as f64);
        Vec2::new(
            (2.0 * (x + 0.5) / w - 1.0) as f32,
            (1.0 - 2.0 * (y + 0.5) / h) as f32,
        )
    }

    /// Binds the screen (the window, or the offscreen target of a headless run) and sets the
    /// viewport to all of it. Use this, never framebuffer 0, after drawing into your own framebuffer.
    pub fn bind_screen(&self) {
        // SAFETY: binds either the default framebuffer or our live offscreen target.
        unsafe {
            self.gl.bind_framebuffer(glow::FRAMEBUFFER, self.screen);
            self.gl
                .viewport(0, 0, self.size.0 as i32, self.size.1 as i32);
        }
    }

    /// GL errors counted so far (debug output and `glGetError`).
    pub fn gl_errors(&self) -> u32 {
        self.errors.count()
    }

    /// Asks the runner to close after this frame.
    pub fn request_quit(&mut self) {
        self.quit_requested = true;
    }

    /// Asks the window to hide and hold the cursor (camera steering) or to release it.
    pub fn set_cursor_grab(&mut self, grab: bool) {
        self.grab_requested = Some(grab);
    }

    /// Tells the windowed runner to keep drawing frames (an animation runs); otherwise it redraws
    /// only after input, which keeps an idle exercise from spinning the CPU.
    pub fn set_animating(&mut self, animating: bool) {
        self.animating = animating;
    }

    pub(crate) fn errors(&self) -> &GlErrorCounter {
        &self.errors
    }

    pub(crate) fn advance_time(&mut self, dt: f32) {
        self.time += dt;
    }

    pub(crate) fn set_time(&mut self, seconds: f32) {
        self.time = seconds;
    }

    pub(crate) fn set_scale_factor(&mut self, factor: f64) {
        self.scale_factor = if factor.is_finite() && factor > 0.0 {
            factor
        } else {
            1.0
        };
    }

    pub(crate) fn set_size(&mut self, size: (u32, u32)) {
        self.size = size;
    }

    /// Keeps the held keys and cursor up to date; the runner calls this before the exercise sees
    /// the event.
    pub(crate) fn track(&mut self, event: &Input) {
        match event {
            Input::KeyPress(k) => {
                self.keys_down.insert(*k);
            }
            Input::KeyRelease(k) => {
                self.keys_down.remove(k);
            }
            Input::CursorMoved { x, y }
            | Input::MousePress { x, y, .. }
            | Input::MouseRelease { x, y, .. } => {
                self.cursor = Some((*x, *y));
            }
            Input::Resized { width, height } => self.size = (*width, *height),
            Input::MouseMotion { .. } | Input::Scroll { .. } => {}
        }
    }

    /// Forgets held keys (the window lost focus: no key-up will come).
    pub(crate) fn release_all_keys(&mut self) {
        self.keys_down.clear();
    }

    /// Drains `glGetError` into the counter.
    pub(crate) fn poll_errors(&self) {
        self.errors.poll(&self.gl);
    }

    /// Makes the context's state what a fresh frame expects (the runner calls this each frame).
    pub(crate) fn begin_frame(&self) {
        self.bind_screen();
    }
}
