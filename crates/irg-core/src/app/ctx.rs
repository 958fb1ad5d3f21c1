//! What an exercise sees of the runtime: [`Ctx`].

use std::path::{Path, PathBuf};
use std::rc::Rc;

use glam::Vec2;

use crate::assets::{AssetError, Assets};
use crate::gl::{GlErrorCounter, Screen, Shader, ShaderError, ShaderLibrary, ShaderSource};
use crate::input::{self, HeldKeys, Input, Key};
use crate::scene::{FpsControls, Steer, Transform};

/// Lines kept by the console recorder; older ones are dropped so a long run does not grow.
const CONSOLE_LINES: usize = 1000;

/// What an exercise sees of the runtime: the GL context, the asset folders, the screen, held keys
/// and the cursor, time, the console, and a few requests back to the runner (quit, grab the
/// mouse).
pub struct Ctx {
    shaders: ShaderLibrary,
    model: Option<PathBuf>,
    screen: Screen,
    time: f32,
    keys: HeldKeys,
    errors: GlErrorCounter,
    console: Vec<String>,
    pub(crate) quit_requested: bool,
    pub(crate) grab_requested: Option<bool>,
    pub(crate) animating: bool,
}

impl Ctx {
    pub(crate) fn new(
        gl: Rc<glow::Context>,
        assets: Assets,
        model: Option<PathBuf>,
        screen: Screen,
        errors: GlErrorCounter,
    ) -> Self {
        Ctx {
            shaders: ShaderLibrary::new(gl, assets),
            model,
            screen,
            time: 0.0,
            keys: HeldKeys::default(),
            errors,
            console: Vec::new(),
            quit_requested: false,
            grab_requested: None,
            animating: false,
        }
    }

    /// The OpenGL context (glow). Call `unsafe { ctx.gl().draw_arrays(..) }` as the labs do.
    pub fn gl(&self) -> &glow::Context {
        self.shaders.gl()
    }

    /// A shared handle to the context, for objects that outlive one call (buffers, shaders).
    pub fn gl_rc(&self) -> &Rc<glow::Context> {
        self.shaders.gl()
    }

    /// Where shaders and resources are found.
    pub fn assets(&self) -> &Assets {
        self.shaders.assets()
    }

    /// The model given on the command line, else `resources/<default>`.
    pub fn model_path(&self, default: &str) -> Result<PathBuf, AssetError> {
        match &self.model {
            Some(p) => Ok(p.clone()),
            None => self.assets().resource(default),
        }
    }

    /// Whether a model was given on the command line.
    pub fn model_override(&self) -> Option<&Path> {
        self.model.as_deref()
    }

    /// Loads a shader program from files under `shaders/` and registers it for hot reload:
    /// `&["vjezba4/wire.vert", "vjezba4/wire.frag"]` (stages from the extensions), or
    /// [`ShaderSource`]s where a file names its stage
    /// (`ShaderStage::Fragment.file("vjezba8c/lighting.glsl")`).
    pub fn load_shader<'a, S>(&mut self, files: &[S]) -> Result<Shader, ShaderError>
    where
        S: Into<ShaderSource<'a>> + Copy,
    {
        self.shaders.load(files)
    }

    /// The loaded programs, for objects of lower layers that load their own (a `RasterView`).
    pub fn shaders_mut(&mut self) -> &mut ShaderLibrary {
        &mut self.shaders
    }

    /// Rebuilds every loaded program that uses one of `changed` (see [`ShaderLibrary::reload`]):
    /// a broken edit is printed with file:line and keeps the old program; a rebuilt one starts
    /// with default uniforms. Returns how many were rebuilt.
    pub fn reload_shaders(&mut self, changed: &[PathBuf]) -> usize {
        self.shaders.reload(changed)
    }

    /// The drawable: its framebuffer, size and scale factor, for lower layers that draw into it.
    pub fn screen(&self) -> &Screen {
        &self.screen
    }

    /// Drawable size in physical pixels.
    pub fn size(&self) -> (u32, u32) {
        self.screen.size()
    }

    /// Physical pixels per logical pixel: 2 on a Retina display or at 200 % in Windows, 1 headless.
    /// Window sizes and raster fragments are logical, so the labs look the same size on every
    /// screen; [`size`](Self::size), input positions and screenshots are physical.
    pub fn scale_factor(&self) -> f64 {
        self.screen.scale_factor()
    }

    /// Width / height of the drawable.
    pub fn aspect(&self) -> f32 {
        self.screen.aspect()
    }

    /// Whether this run is headless (offscreen, fixed time step).
    pub fn is_headless(&self) -> bool {
        self.screen.is_offscreen()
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
        self.keys.is_down(key)
    }

    /// The held keys and the cursor, for controls that steer while a key is down
    /// (`FpsControls::update`, [`HeldKeys::axis`]).
    pub fn keys(&self) -> &HeldKeys {
        &self.keys
    }

    /// Last cursor position in physical window pixels (origin top-left), if it was ever inside.
    pub fn cursor(&self) -> Option<(f64, f64)> {
        self.keys.cursor()
    }

    /// Converts a window position (physical pixels, origin top-left) to normalised device
    /// coordinates of the drawable ([`input::window_to_ndc`]).
    pub fn window_to_ndc(&self, x: f64, y: f64) -> Vec2 {
        input::window_to_ndc(x, y, self.size())
    }

    /// Binds the screen (the window, or the offscreen target of a headless run) and sets the
    /// viewport to all of it. Use this, never framebuffer 0, after drawing into your own framebuffer.
    pub fn bind_screen(&self) {
        self.screen.bind(self.gl());
    }

    /// Prints one line for the user and records it, so tests can read what a lab said
    /// ([`console`](Self::console)).
    pub fn say(&mut self, line: impl Into<String>) {
        let line = line.into();
        println!("{line}");
        if self.console.len() >= CONSOLE_LINES {
            self.console.drain(..CONSOLE_LINES / 2);
        }
        self.console.push(line);
    }

    /// The lines printed with [`say`](Self::say), oldest first (the last thousand at most).
    pub fn console(&self) -> &[String] {
        &self.console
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

    /// Lets `controls` steer `target` with `event` (chapter 5.2.3) and passes a capture toggle on
    /// to the window. Returns whether the controls used the event.
    pub fn steer(
        &mut self,
        controls: &mut FpsControls,
        event: &Input,
        target: &mut Transform,
    ) -> bool {
        let steer = controls.input(event, target);
        if let Steer::Capture(on) = steer {
            self.set_cursor_grab(on);
        }
        steer.used()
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
        self.screen.set_scale_factor(factor);
    }

    pub(crate) fn set_size(&mut self, size: (u32, u32)) {
        self.screen.set_size(size);
    }

    /// Keeps the held keys, cursor and size up to date; the runner calls this before the exercise
    /// sees the event.
    pub(crate) fn track(&mut self, event: &Input) {
        self.keys.track(event);
        if let Input::Resized { width, height } = event {
            self.screen.set_size((*width, *height));
        }
    }

    /// Forgets held keys (the window lost focus: no key-up will come).
    pub(crate) fn release_all_keys(&mut self) {
        self.keys.release_all();
    }

    /// Drains `glGetError` into the counter.
    pub(crate) fn poll_errors(&self) {
        self.errors.poll(self.gl());
    }

    /// Makes the context's state what a fresh frame expects (the runner calls this each frame).
    pub(crate) fn begin_frame(&self) {
        self.bind_screen();
    }
}
