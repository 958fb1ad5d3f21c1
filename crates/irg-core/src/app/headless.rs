//! The headless runner: an OpenGL 3.3 core context that shows nothing, an offscreen framebuffer,
//! and a fixed time step. The context comes from a windowless API (a surfaceless context on an
//! EGL device, Mesa's llvmpipe on a machine without a GPU; CGL on macOS) or, where that fails,
//! from an invisible window (`window::hidden`: WGL, GLX or EGL); `IRG_HEADLESS` forces one path.
//! Every path renders into the same offscreen framebuffer, so pictures do not depend on it.

#[cfg(target_os = "macos")]
mod cgl;

use std::ffi::{c_void, CStr, OsStr};
use std::path::Path;
use std::rc::Rc;

use glutin::context::PossiblyCurrentContext;
use glutin::display::{Display, GlDisplay};

use super::ctx::Ctx;
use super::player::{deliver, draw_frame, render_still, Next, Player, Stage, StageView};
use super::script::Step;
use super::window::hidden::{self, HiddenWindow};
use super::{Exercise, RunOptions, StartError};
use crate::assets::Assets;
use crate::gl::{read_pixels_rgba, GlError, GlErrorCounter, GlInfo, OffscreenTarget, Screen};
use crate::input::Input;

/// The fixed time step of headless runs, so animations and camera flights are reproducible.
pub const HEADLESS_DT: f32 = 1.0 / 60.0;

/// The environment variable that forces a headless path: `egl`, `cgl` or `window`; unset (or
/// empty) tries [`HeadlessPath::DEFAULT`].
pub const HEADLESS_ENV: &str = "IRG_HEADLESS";

/// Where a headless context comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeadlessPath {
    /// A surfaceless context on an EGL device (Linux, and Windows where a driver has EGL).
    Egl,
    /// A CGL context without a drawable (macOS).
    Cgl,
    /// A context current on an invisible window.
    Window,
}

impl HeadlessPath {
    /// The paths tried when [`HEADLESS_ENV`] is unset, in order. macOS has no EGL, and there the
    /// invisible window cannot serve tests (winit's event loop is the main thread's alone), so
    /// CGL is its only path.
    pub const DEFAULT: &'static [HeadlessPath] = if cfg!(target_os = "macos") {
        &[HeadlessPath::Cgl]
    } else {
        &[HeadlessPath::Egl, HeadlessPath::Window]
    };

    /// The paths a value of [`HEADLESS_ENV`] asks for, in the order they are tried.
    pub fn requested(value: Option<&OsStr>) -> Result<&'static [HeadlessPath], StartError> {
        match value.map(OsStr::to_str) {
            None | Some(Some("")) => Ok(Self::DEFAULT),
            Some(Some("egl")) => Ok(&[HeadlessPath::Egl]),
            Some(Some("cgl")) => Ok(&[HeadlessPath::Cgl]),
            Some(Some("window")) => Ok(&[HeadlessPath::Window]),
            Some(_) => Err(StartError::Environment {
                name: HEADLESS_ENV,
                value: value
                    .map(|v| v.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                expected: "`egl`, `cgl` (macOS), `window`, or unset (CGL on macOS; elsewhere \
                           the EGL device, then an invisible window)",
            }),
        }
    }

    /// The value of [`HEADLESS_ENV`] that forces this path.
    pub fn name(self) -> &'static str {
        match self {
            HeadlessPath::Egl => "egl",
            HeadlessPath::Cgl => "cgl",
            HeadlessPath::Window => "window",
        }
    }

    /// How the log and error messages name the path.
    pub fn describe(self) -> &'static str {
        match self {
            HeadlessPath::Egl => "EGL device",
            HeadlessPath::Cgl => "CGL context",
            HeadlessPath::Window => "invisible window",
        }
    }
}

/// Why no path gave a context: each tried path with its reason, and what to install or run for
/// those paths.
fn no_context(forced: bool, failures: &[(HeadlessPath, String)]) -> StartError {
    let tried: Vec<HeadlessPath> = failures.iter().map(|(p, _)| *p).collect();
    let how = match tried[..] {
        [HeadlessPath::Egl] => {
            "the EGL path needs libEGL and Mesa: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri"
        }
        [HeadlessPath::Cgl] if cfg!(target_os = "macos") => {
            "CGL comes with macOS (OpenGL 4.1 core); a virtual machine may have no OpenGL renderer"
        }
        [HeadlessPath::Cgl] => "CGL is macOS' only: unset IRG_HEADLESS, or set it to egl or window",
        [HeadlessPath::Window] => {
            "the window path needs a display: run it in a desktop session or under `xvfb-run -a`"
        }
        _ => {
            "headless runs need libEGL and Mesa (apt-get install libegl1 libegl-mesa0 \
             libgl1-mesa-dri) or a display for an invisible window (a desktop session, or \
             `xvfb-run -a`)"
        }
    };
    let what = if forced {
        format!(
            "cannot create a headless OpenGL 3.3 core context ({HEADLESS_ENV}={})",
            tried[0].name()
        )
    } else {
        "cannot create a headless OpenGL 3.3 core context".to_string()
    };
    StartError::NoOpenGl {
        what,
        detail: failures
            .iter()
            .map(|(path, reason)| format!("{}: {reason}", path.describe()))
            .collect::<Vec<_>>()
            .join("; "),
        how,
    }
}

/// An OpenGL 3.3 core context current on this thread that shows nothing.
pub struct HeadlessGl {
    /// The glow context.
    pub gl: glow::Context,
    keep: KeepAlive,
}

/// What the glow context needs alive.
// One per headless run, so the size of the glutin variant beside CGL's pointer costs nothing.
#[allow(clippy::large_enum_variant)]
enum KeepAlive {
    /// A glutin context. Field order is drop order: the context goes before the hidden window's
    /// surface and window, the display last.
    Glutin {
        _context: PossiblyCurrentContext,
        _window: Option<HiddenWindow>,
        display: Display,
    },
    /// A CGL context of its own.
    #[cfg(target_os = "macos")]
    Cgl(cgl::Context),
}

impl KeepAlive {
    fn get_proc_address(&self, name: &CStr) -> *const c_void {
        match self {
            KeepAlive::Glutin { display, .. } => display.get_proc_address(name),
            #[cfg(target_os = "macos")]
            KeepAlive::Cgl(context) => context.get_proc_address(name),
        }
    }

    /// The API and its version, for the log.
    fn version_string(&self) -> String {
        match self {
            KeepAlive::Glutin { display, .. } => display.version_string(),
            #[cfg(target_os = "macos")]
            KeepAlive::Cgl(_) => "Apple CGL".to_string(),
        }
    }
}

/// A made context that is current on this thread, with GL loaded and what it offers.
type Made = (KeepAlive, glow::Context, GlInfo);

/// Loads GL for the context current on this thread and checks that it is OpenGL 3.3 core; `Err`
/// says what it is instead.
fn checked_gl(keep: KeepAlive) -> Result<Made, String> {
    // SAFETY: the context is current on this thread; symbols come from its own API.
    let gl = unsafe { glow::Context::from_loader_function_cstr(|s| keep.get_proc_address(s)) };
    let info = GlInfo::query(&gl);
    if !info.meets_requirement() {
        return Err(format!(
            "it offers OpenGL {} ({}), 3.3 is needed",
            info.version, info.renderer
        ));
    }
    Ok((keep, gl, info))
}

impl HeadlessGl {
    /// Creates the context by the paths [`HEADLESS_ENV`] asks for, the first that works.
    pub fn new() -> Result<Self, StartError> {
        let value = std::env::var_os(HEADLESS_ENV);
        let paths = HeadlessPath::requested(value.as_deref())?;
        let mut failures = Vec::new();
        for &path in paths {
            let made = match path {
                HeadlessPath::Egl => egl_device::context(),
                HeadlessPath::Cgl => cgl_context(),
                HeadlessPath::Window => hidden::open().and_then(|(window, context, display)| {
                    checked_gl(KeepAlive::Glutin {
                        _context: context,
                        _window: Some(window),
                        display,
                    })
                }),
            };
            match made {
                Ok((keep, gl, info)) => {
                    log::info!(
                        "OpenGL {} on {} (headless: {}, {})",
                        info.version,
                        info.renderer,
                        path.describe(),
                        keep.version_string()
                    );
                    return Ok(HeadlessGl { gl, keep });
                }
                Err(reason) => {
                    log::debug!("headless path {}: {reason}", path.describe());
                    failures.push((path, reason));
                }
            }
        }
        Err(no_context(paths.len() == 1, &failures))
    }
}

/// The EGL path: the first EGL device that gives a surfaceless OpenGL context. (macOS has no EGL.)
#[cfg(not(target_vendor = "apple"))]
mod egl_device {
    use glutin::api::egl::{device::Device, display::Display};
    use glutin::config::{Api, ConfigSurfaceTypes, ConfigTemplateBuilder};
    use glutin::context::{ContextApi, ContextAttributesBuilder, GlProfile, Version};
    use glutin::display::GlDisplay;

    use super::{checked_gl, KeepAlive, Made, PossiblyCurrentContext};

    /// Why one EGL device gave no context.
    #[derive(Debug, thiserror::Error)]
    enum DeviceError {
        #[error("no EGL device found")]
        NoDevice,
        #[error(transparent)]
        Egl(#[from] glutin::error::Error),
        #[error("no OpenGL config on this EGL device")]
        NoConfig,
        #[error("{0}")]
        TooOld(String),
    }

    /// A context current on this thread on the first device that gives OpenGL 3.3 core.
    pub(super) fn context() -> Result<Made, String> {
        let devices: Vec<Device> = Device::query_devices()
            .map_err(|e| format!("no EGL device could be listed: {e}"))?
            .collect();
        let mut last_error = DeviceError::NoDevice;
        for device in &devices {
            match on_device(device) {
                Ok(keep) => match checked_gl(keep) {
                    Ok(made) => return Ok(made),
                    Err(reason) => {
                        log::debug!("EGL device {:?}: {reason}", device.name());
                        last_error = DeviceError::TooOld(reason);
                    }
                },
                Err(e) => {
                    log::debug!("EGL device {:?} unusable: {e}", device.name());
                    last_error = e;
                }
            }
        }
        Err(last_error.to_string())
    }

    fn on_device(device: &Device) -> Result<KeepAlive, DeviceError> {
        // SAFETY: no native display is passed, which `with_device` allows.
        let display = unsafe { Display::with_device(device, None) }?;
        let template = ConfigTemplateBuilder::new()
            .with_api(Api::OPENGL)
            .with_surface_type(ConfigSurfaceTypes::empty())
            .build();
        // SAFETY: the template is valid for this display.
        let config = unsafe { display.find_configs(template) }?
            .next()
            .ok_or(DeviceError::NoConfig)?;
        let attributes = ContextAttributesBuilder::new()
            .with_profile(GlProfile::Core)
            .with_context_api(ContextApi::OpenGl(Some(Version::new(3, 3))))
            .with_debug(true)
            .build(None);
        // SAFETY: the config belongs to the display.
        let context =
            unsafe { display.create_context(&config, &attributes) }?.make_current_surfaceless()?;
        Ok(KeepAlive::Glutin {
            _context: PossiblyCurrentContext::Egl(context),
            _window: None,
            display: glutin::display::Display::Egl(display),
        })
    }
}

/// The EGL path on macOS, which has no EGL.
#[cfg(target_vendor = "apple")]
mod egl_device {
    pub(super) fn context() -> Result<super::Made, String> {
        Err("macOS has no EGL: its windowless path is CGL (IRG_HEADLESS=cgl)".into())
    }
}

/// The CGL path: macOS' own windowless context.
#[cfg(target_os = "macos")]
fn cgl_context() -> Result<Made, String> {
    checked_gl(KeepAlive::Cgl(cgl::Context::new()?))
}

/// The CGL path elsewhere: CGL is macOS'.
#[cfg(not(target_os = "macos"))]
fn cgl_context() -> Result<Made, String> {
    Err("CGL is macOS' OpenGL API; here the windowless path is the EGL device".into())
}

/// One headless run of an exercise: the context, the offscreen target, the exercise and its `Ctx`.
/// Tests drive it step by step; `--headless` runs a script through it.
pub struct HeadlessRun<E: Exercise> {
    // Field order is drop order: the exercise and the context's users go before the context.
    exercise: Option<E>,
    ctx: Ctx,
    target: Option<OffscreenTarget>,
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
        let size = fit_to_driver("--size", size, max_drawable(&gl));
        let target = OffscreenTarget::new(&gl, size).map_err(|source| StartError::Size {
            width: size.0,
            height: size.1,
            source,
        })?;
        let assets = Assets::locate().map_err(|e| StartError::Exercise(e.into()))?;
        let mut ctx = Ctx::new(
            Rc::clone(&gl),
            assets,
            model.map(Path::to_path_buf),
            Screen::new(Some(target.framebuffer()), size),
            errors,
        );
        ctx.begin_frame();
        let exercise = E::new(&mut ctx).map_err(StartError::Exercise)?;
        Ok(HeadlessRun {
            exercise: Some(exercise),
            ctx,
            target: Some(target),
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
        let (width, height) =
            fit_to_driver("resize", (width, height), max_drawable(&self.gl_holder));
        if let Some(t) = self.target.as_mut() {
            t.resize(&self.gl_holder, (width, height))?;
        }
        self.ctx.set_size((width, height));
        self.send(&Input::Resized { width, height });
        Ok(())
    }

    /// Reads back the last frame, right side up.
    pub fn screenshot(&self) -> image::RgbaImage {
        // SAFETY: binds our own live target for reading.
        unsafe {
            use glow::HasContext;
            self.gl_holder.bind_framebuffer(
                glow::READ_FRAMEBUFFER,
                self.target.as_ref().map(|t| t.framebuffer()),
            );
        }
        read_pixels_rgba(&self.gl_holder, self.ctx.size())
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
        if let Some(t) = self.target.take() {
            t.destroy(&self.gl_holder);
        }
    }
}

/// The largest drawable the context can render into: per side the smaller of
/// `GL_MAX_RENDERBUFFER_SIZE` (the offscreen target) and `GL_MAX_VIEWPORT_DIMS` (what a frame can
/// cover).
fn max_drawable(gl: &glow::Context) -> (u32, u32) {
    use glow::HasContext;
    let mut viewport = [0i32; 2];
    // SAFETY: plain queries; MAX_VIEWPORT_DIMS writes two integers.
    let renderbuffer = unsafe {
        gl.get_parameter_i32_slice(glow::MAX_VIEWPORT_DIMS, &mut viewport);
        gl.get_parameter_i32(glow::MAX_RENDERBUFFER_SIZE)
    };
    // A driver that reports nothing must not turn every size into 0x0.
    let side = |v: i32| u32::try_from(v.min(renderbuffer)).unwrap_or(0).max(1);
    (side(viewport[0]), side(viewport[1]))
}

/// `size` clamped to `max` (and to at least 1x1), with a one-line warning naming `what` asked
/// for it when it changed: a picture the driver cannot make is better made smaller than not at all.
fn fit_to_driver(
    what: &str,
    (width, height): (u32, u32),
    (max_w, max_h): (u32, u32),
) -> (u32, u32) {
    let fitted = (width.clamp(1, max_w), height.clamp(1, max_h));
    if fitted != (width, height) {
        let problem = if width == 0 || height == 0 {
            "has no pixels".to_owned()
        } else {
            format!("is larger than this driver's {max_w}x{max_h}")
        };
        log::warn!(
            "{what} {width}x{height} {problem}; using {}x{}",
            fitted.0,
            fitted.1
        );
    }
    fitted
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

#[cfg(test)]
mod tests {
    use super::*;
    use HeadlessPath::{Cgl, Egl, Window};

    #[test]
    fn irg_headless_picks_the_paths_and_a_typo_is_an_error() {
        let paths = |v: Option<&str>| HeadlessPath::requested(v.map(OsStr::new));
        let default: &[HeadlessPath] = if cfg!(target_os = "macos") {
            &[Cgl]
        } else {
            &[Egl, Window]
        };
        assert_eq!(paths(None).ok(), Some(default));
        assert_eq!(paths(Some("")).ok(), Some(default));
        assert_eq!(paths(Some("egl")).ok(), Some(&[Egl][..]));
        assert_eq!(paths(Some("cgl")).ok(), Some(&[Cgl][..]));
        assert_eq!(paths(Some("window")).ok(), Some(&[Window][..]));
        for path in [Egl, Cgl, Window] {
            assert_eq!(paths(Some(path.name())).ok(), Some(&[path][..]));
        }
        for typo in ["EGL", "windows", "glx"] {
            let err = paths(Some(typo)).map(|_| ()).unwrap_err().to_string();
            assert!(
                err.contains(&format!("IRG_HEADLESS=\"{typo}\""))
                    && err.contains("`egl`, `cgl` (macOS), `window`"),
                "{err}"
            );
        }
    }

    /// Off macOS, asking for CGL fails with a reason instead of trying anything.
    #[cfg(not(target_os = "macos"))]
    #[test]
    fn cgl_off_macos_is_a_clear_error() {
        let err = cgl_context().map(|_| ()).unwrap_err();
        assert!(err.contains("CGL is macOS'"), "{err}");
        let forced = no_context(true, &[(Cgl, err)]).to_string();
        assert!(
            forced.contains("(IRG_HEADLESS=cgl): CGL context: CGL is macOS'")
                && forced.contains("unset IRG_HEADLESS, or set it to egl or window"),
            "{forced}"
        );
    }

    #[test]
    fn without_a_context_the_error_names_each_path_tried_and_the_doctor() {
        let both = no_context(
            false,
            &[
                (Egl, "no EGL device found".into()),
                (Window, "cannot start winit's event loop: no display".into()),
            ],
        )
        .to_string();
        assert!(
            both.starts_with(
                "cannot create a headless OpenGL 3.3 core context: EGL device: no EGL device \
                 found; invisible window: cannot start winit's event loop: no display\n"
            ),
            "{both}"
        );
        for needed in ["libegl1", "xvfb-run -a", "cargo xtask doctor"] {
            assert!(both.contains(needed), "{needed} missing: {both}");
        }
        let window = no_context(true, &[(Window, "no display".into())]).to_string();
        assert!(
            window.contains("(IRG_HEADLESS=window): invisible window: no display"),
            "{window}"
        );
        assert!(
            window.contains("xvfb-run -a") && !window.contains("libegl1"),
            "{window}"
        );
        let egl = no_context(true, &[(Egl, "no EGL device found".into())]).to_string();
        assert!(egl.contains("(IRG_HEADLESS=egl): EGL device:"), "{egl}");
        assert!(egl.contains("libegl1") && !egl.contains("xvfb"), "{egl}");
    }

    #[test]
    fn sizes_beyond_the_driver_are_clamped_per_side() {
        let max = (16384, 8192);
        assert_eq!(fit_to_driver("--size", (20000, 100), max), (16384, 100));
        assert_eq!(fit_to_driver("--size", (100, 20000), max), (100, 8192));
        assert_eq!(fit_to_driver("--size", (16384, 8192), max), max);
        assert_eq!(fit_to_driver("--size", (1, 1), max), (1, 1));
        assert_eq!(fit_to_driver("--size", (0, 5), max), (1, 5));
    }
}
