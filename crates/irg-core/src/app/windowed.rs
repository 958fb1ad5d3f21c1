//! The windowed runner: winit 0.30's `ApplicationHandler` with a glutin OpenGL 3.3 core context.
//! It redraws on demand (after input) unless something animates, caps the frame rate, survives a
//! window minimised to 0x0, and in debug builds reloads shaders edited while it runs.

use std::collections::VecDeque;
use std::num::NonZeroU32;
use std::path::PathBuf;
use std::rc::Rc;
use std::time::{Duration, Instant};

use anyhow::Context as _;
use glutin::config::{Config, ConfigTemplateBuilder, GlConfig};
use glutin::context::{
    ContextApi, ContextAttributesBuilder, GlProfile, PossiblyCurrentContext, Version,
};
use glutin::display::{GetGlDisplay, GlDisplay};
use glutin::prelude::*;
use glutin::surface::{Surface, SwapInterval, WindowSurface};
use glutin_winit::{DisplayBuilder, GlWindow};
use winit::application::ApplicationHandler;
use winit::dpi::LogicalSize;
use winit::event::{DeviceEvent, DeviceId, ElementState, KeyEvent, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::keyboard::{Key as WinitKey, NamedKey};
use winit::window::{CursorGrabMode, Window, WindowId};

use super::ctx::Ctx;
use super::fps::FpsCounter;
use super::input::{Input, Key, MouseButton};
use super::script::Step;
use super::{controls_text, save_png, Exercise, RunOptions, StartError};
use crate::assets::Assets;
use crate::gl::{read_pixels_rgba, GlErrorCounter, GlInfo};

/// Frames per second the runner aims at while something animates.
pub const TARGET_FPS: u32 = 60;
/// How long a burst of file events must be quiet before shaders are rebuilt (editors write twice).
const RELOAD_DEBOUNCE: Duration = Duration::from_millis(150);

/// Events sent into the loop from other threads.
#[derive(Debug)]
enum UserEvent {
    ShaderFilesChanged(Vec<PathBuf>),
}

/// Everything that lives only while the window exists. Field order is drop order: the exercise
/// deletes its GL objects first, the window goes last.
struct Live<E> {
    exercise: E,
    ctx: Ctx,
    surface: Surface<WindowSurface>,
    context: PossiblyCurrentContext,
    window: Window,
}

struct App<E: Exercise> {
    options: RunOptions,
    proxy: EventLoopProxy<UserEvent>,
    live: Option<Live<E>>,
    result: anyhow::Result<()>,
    script: VecDeque<Step>,
    wait_frames: u32,
    frames_left: Option<u32>,
    fps: FpsCounter,
    /// When the program started: [`Ctx::time`] counts from here.
    started: Instant,
    last_frame: Instant,
    next_frame: Instant,
    minimized: bool,
    focused: bool,
    grabbed: bool,
    _watcher: Option<notify::RecommendedWatcher>,
    pending_reload: Vec<PathBuf>,
    reload_at: Option<Instant>,
}

/// Opens the window and runs the exercise until it is closed (or `--frames` are drawn);
/// `started` is when the program started, what [`Ctx::time`] counts from.
pub(crate) fn run<E: Exercise>(options: RunOptions, started: Instant) -> anyhow::Result<()> {
    let event_loop = EventLoop::<UserEvent>::with_user_event()
        .build()
        .map_err(|e| StartError::NoOpenGl {
            what: "cannot open a window".into(),
            detail: e.to_string(),
            how: "is a display running? On a machine without one, use --headless or xvfb-run",
        })?;
    let mut app = App::<E> {
        script: options.steps.iter().cloned().collect(),
        frames_left: options.frames,
        options,
        proxy: event_loop.create_proxy(),
        live: None,
        result: Ok(()),
        wait_frames: 0,
        fps: FpsCounter::new(),
        started,
        last_frame: Instant::now(),
        next_frame: Instant::now(),
        minimized: false,
        focused: true,
        grabbed: false,
        _watcher: None,
        pending_reload: Vec::new(),
        reload_at: None,
    };
    event_loop.run_app(&mut app).context("event loop")?;
    app.result
}

fn no_gl(what: &str, detail: impl std::fmt::Display) -> StartError {
    StartError::NoOpenGl {
        what: what.to_string(),
        detail: detail.to_string(),
        how: "update the graphics driver; on Linux check `glxinfo -B`",
    }
}

impl<E: Exercise> App<E> {
    fn open(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<Live<E>> {
        // Logical pixels: on a HiDPI screen the window keeps the size the course shows.
        let size = self.options.size.unwrap_or(E::SIZE);
        let attributes = Window::default_attributes()
            .with_title(E::TITLE)
            .with_inner_size(LogicalSize::new(size.0, size.1))
            .with_resizable(true);
        let template = ConfigTemplateBuilder::new()
            .with_depth_size(24)
            .with_stencil_size(8);
        let (window, config) = DisplayBuilder::new()
            .with_window_attributes(Some(attributes))
            .build(event_loop, template, pick_config)
            .map_err(|e| no_gl("no OpenGL configuration with a depth buffer", e))?;
        let window =
            window.ok_or_else(|| no_gl("cannot create the window", "no window returned"))?;
        let display = config.display();
        let context_attributes = ContextAttributesBuilder::new()
            .with_profile(GlProfile::Core)
            .with_context_api(ContextApi::OpenGl(Some(Version::new(3, 3))))
            .with_debug(cfg!(debug_assertions))
            .build(Some(
                raw_window_handle::HasWindowHandle::window_handle(&window)?.as_raw(),
            ));
        // SAFETY: the config and the window handle belong to this display.
        let not_current = unsafe { display.create_context(&config, &context_attributes) }
            .map_err(|e| no_gl("cannot create an OpenGL 3.3 core context", e))?;
        let surface_attributes = window
            .build_surface_attributes(Default::default())
            .map_err(|e| no_gl("window handle", e))?;
        // SAFETY: as above.
        let surface = unsafe { display.create_window_surface(&config, &surface_attributes) }
            .map_err(|e| no_gl("cannot create the window surface", e))?;
        let context = not_current
            .make_current(&surface)
            .map_err(|e| no_gl("make current", e))?;
        if let Err(e) = surface.set_swap_interval(&context, SwapInterval::Wait(NonZeroU32::MIN)) {
            log::debug!("vsync not available: {e}");
        }
        // SAFETY: the context is current; symbols come from its display.
        let mut gl =
            unsafe { glow::Context::from_loader_function_cstr(|s| display.get_proc_address(s)) };
        let info = GlInfo::query(&gl);
        if !info.meets_requirement() {
            return Err(no_gl(
                "the driver offers too old an OpenGL",
                format!("{} on {}", info.version, info.renderer),
            )
            .into());
        }
        log::info!("OpenGL {} on {}", info.version, info.renderer);
        let errors = GlErrorCounter::default();
        if cfg!(debug_assertions) {
            errors.install(&mut gl);
        }
        let gl = Rc::new(gl);
        let assets = Assets::locate()?;
        if cfg!(debug_assertions) {
            self._watcher = watch_shaders(&assets, self.proxy.clone());
        }
        let inner = window.inner_size();
        let mut ctx = Ctx::new(
            gl,
            assets,
            self.options.model.clone(),
            (inner.width.max(1), inner.height.max(1)),
            None,
            errors,
        );
        ctx.set_scale_factor(window.scale_factor());
        ctx.begin_frame();
        let exercise = E::new(&mut ctx).map_err(StartError::Exercise)?;
        Ok(Live {
            exercise,
            ctx,
            surface,
            context,
            window,
        })
    }

    fn send(&mut self, event: Input) {
        if let Some(live) = self.live.as_mut() {
            live.ctx.track(&event);
            live.exercise.input(&mut live.ctx, &event);
            live.window.request_redraw();
        }
    }

    /// Whether frames must keep coming without input.
    fn continuous(&self) -> bool {
        let Some(live) = &self.live else { return false };
        live.ctx.animating
            || self.frames_left.is_some()
            || !self.script.is_empty()
            || self.wait_frames > 0
            // Held keys move cameras and lights; they need frames while held.
            || live.ctx.any_key_down()
    }

    /// Feeds script steps up to the next `frames N`.
    fn run_script(&mut self, event_loop: &ActiveEventLoop) {
        while self.wait_frames == 0 {
            let Some(step) = self.script.pop_front() else {
                break;
            };
            // A script's positions and sizes are logical pixels, as the window's size is.
            let factor = self.live.as_ref().map_or(1.0, |l| l.window.scale_factor());
            match step {
                Step::Event(e) => self.send(e.at_scale(factor)),
                Step::Frames(n) => self.wait_frames = n,
                Step::Resize(w, h) => {
                    if let Some(live) = &self.live {
                        let _ = live.window.request_inner_size(LogicalSize::new(w, h));
                    }
                }
                Step::Screenshot(p) => {
                    if let Err(e) = self.capture(&p) {
                        self.fail(event_loop, e);
                    }
                }
            }
        }
    }

    fn capture(&mut self, path: &std::path::Path) -> anyhow::Result<()> {
        let Some(live) = self.live.as_mut() else {
            return Ok(());
        };
        live.ctx.begin_frame();
        live.exercise.render(&mut live.ctx);
        // The exercise may have left its own framebuffer bound (a shadow map).
        live.ctx.bind_screen();
        let image = read_pixels_rgba(live.ctx.gl(), live.ctx.size());
        save_png(&image, path)?;
        println!("screenshot: {}", path.display());
        Ok(())
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        if self.result.is_ok() {
            self.result = Err(e);
        }
        event_loop.exit();
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        if self.minimized {
            return;
        }
        self.run_script(event_loop);
        let Some(live) = self.live.as_mut() else {
            return;
        };
        let start = Instant::now();
        // Real time, clamped so a stall (a dragged window, a breakpoint) does not fling the camera.
        let dt = start.duration_since(self.last_frame).as_secs_f32().min(0.1);
        self.last_frame = start;
        live.ctx
            .set_time(start.duration_since(self.started).as_secs_f32());
        live.exercise.update(&mut live.ctx, dt);
        live.ctx.begin_frame();
        live.exercise.render(&mut live.ctx);
        if cfg!(debug_assertions) {
            live.ctx.poll_errors();
        }
        let last = self.frames_left == Some(1) && self.script.is_empty() && self.wait_frames == 0;
        if last {
            if let Some(path) = self.options.screenshot.clone() {
                live.ctx.bind_screen();
                let image = read_pixels_rgba(live.ctx.gl(), live.ctx.size());
                if let Err(e) = save_png(&image, &path) {
                    return self.fail(event_loop, e);
                }
                println!("screenshot: {}", path.display());
            }
        }
        if let Err(e) = live.surface.swap_buffers(&live.context) {
            return self.fail(event_loop, anyhow::anyhow!("swap buffers: {e}"));
        }
        if let Some((fps, ms)) = self.fps.frame(Instant::now(), start.elapsed()) {
            live.window
                .set_title(&format!("{} — {fps:.0} FPS, {ms:.2} ms/frame", E::TITLE));
        }
        if live.ctx.quit_requested {
            event_loop.exit();
        }
        if let Some(grab) = live.ctx.grab_requested.take() {
            set_grab(&live.window, grab);
            self.grabbed = grab;
        }
        if self.wait_frames > 0 {
            self.wait_frames -= 1;
        } else if let Some(n) = self.frames_left.as_mut() {
            if self.script.is_empty() {
                *n -= 1;
                if *n == 0 {
                    event_loop.exit();
                }
            }
        }
    }

    fn key(&mut self, event_loop: &ActiveEventLoop, event: &KeyEvent) {
        let Some(key) = translate_key(&event.logical_key) else {
            return;
        };
        if event.state == ElementState::Pressed {
            if event.repeat {
                return;
            }
            match key {
                Key::Escape => {
                    event_loop.exit();
                    return;
                }
                Key::F(1) => print!("{}", controls_text::<E>()),
                Key::F(12) => {
                    let stamp = std::time::SystemTime::now()
                        .duration_since(std::time::UNIX_EPOCH)
                        .map(|d| d.as_millis())
                        .unwrap_or(0);
                    let name = format!("screenshot-{}-{stamp}.png", E::TITLE.replace(' ', "_"));
                    let path = std::env::current_dir()
                        .map(|d| d.join(&name))
                        .unwrap_or_else(|_| name.into());
                    if let Err(e) = self.capture(&path) {
                        eprintln!("error: {e:#}");
                    }
                }
                _ => {}
            }
            self.send(Input::KeyPress(key));
        } else {
            self.send(Input::KeyRelease(key));
        }
    }
}

fn pick_config(configs: Box<dyn Iterator<Item = Config> + '_>) -> Config {
    // Prefer no multisampling (the raster labs show single fragments) and a real depth buffer.
    configs
        .reduce(|best, c| {
            let score = |c: &Config| {
                (
                    c.depth_size() >= 24,
                    c.stencil_size() >= 8,
                    std::cmp::Reverse(c.num_samples()),
                )
            };
            if score(&c) > score(&best) {
                c
            } else {
                best
            }
        })
        .expect("glutin-winit returns at least one config or an error")
}

fn set_grab(window: &Window, grab: bool) {
    if grab {
        let ok = window
            .set_cursor_grab(CursorGrabMode::Locked)
            .or_else(|_| window.set_cursor_grab(CursorGrabMode::Confined));
        if let Err(e) = ok {
            log::warn!("cannot grab the cursor: {e}");
        }
    } else {
        let _ = window.set_cursor_grab(CursorGrabMode::None);
    }
    window.set_cursor_visible(!grab);
}

fn translate_key(key: &WinitKey) -> Option<Key> {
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
            let c = s.chars().next()?;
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

fn watch_shaders(
    assets: &Assets,
    proxy: EventLoopProxy<UserEvent>,
) -> Option<notify::RecommendedWatcher> {
    use notify::{EventKind, RecursiveMode, Watcher};
    let mut watcher = notify::recommended_watcher(move |res: notify::Result<notify::Event>| {
        if let Ok(event) = res {
            if matches!(event.kind, EventKind::Modify(_) | EventKind::Create(_)) {
                let _ = proxy.send_event(UserEvent::ShaderFilesChanged(event.paths));
            }
        }
    })
    .map_err(|e| log::warn!("shader hot reload disabled: {e}"))
    .ok()?;
    for dir in assets.shader_dirs() {
        if let Err(e) = watcher.watch(&dir, RecursiveMode::Recursive) {
            log::warn!("cannot watch {}: {e}", dir.display());
        }
    }
    Some(watcher)
}

impl<E: Exercise> ApplicationHandler<UserEvent> for App<E> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.live.is_some() {
            return;
        }
        match self.open(event_loop) {
            Ok(live) => {
                live.window.request_redraw();
                self.live = Some(live);
                self.last_frame = Instant::now();
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                // A minimised window reports 0x0: keep the old surface and draw nothing until restored.
                self.minimized = size.width == 0 || size.height == 0;
                if self.minimized {
                    return;
                }
                if let Some(live) = &self.live {
                    live.window.resize_surface(&live.surface, &live.context);
                }
                self.send(Input::Resized {
                    width: size.width,
                    height: size.height,
                });
            }
            // Moved to a screen with another scale factor: winit resizes the window to keep its
            // logical size (a Resized event follows); fragments follow the new factor.
            WindowEvent::ScaleFactorChanged { scale_factor, .. } => {
                if let Some(live) = self.live.as_mut() {
                    live.ctx.set_scale_factor(scale_factor);
                    live.window.request_redraw();
                }
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            WindowEvent::KeyboardInput { event, .. } => self.key(event_loop, &event),
            WindowEvent::CursorMoved { position, .. } => self.send(Input::CursorMoved {
                x: position.x,
                y: position.y,
            }),
            WindowEvent::MouseInput { state, button, .. } => {
                let button = match button {
                    winit::event::MouseButton::Left => MouseButton::Left,
                    winit::event::MouseButton::Right => MouseButton::Right,
                    winit::event::MouseButton::Middle => MouseButton::Middle,
                    _ => return,
                };
                // A press before the cursor was ever seen has no position: drop it rather than
                // report a click in the corner.
                let Some((x, y)) = self.live.as_ref().and_then(|l| l.ctx.cursor()) else {
                    return;
                };
                self.send(match state {
                    ElementState::Pressed => Input::MousePress { button, x, y },
                    ElementState::Released => Input::MouseRelease { button, x, y },
                });
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let dy = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => (p.y / 20.0) as f32,
                };
                self.send(Input::Scroll { dy });
            }
            WindowEvent::Focused(focused) => {
                self.focused = focused;
                if !focused {
                    if let Some(live) = self.live.as_mut() {
                        live.ctx.release_all_keys();
                    }
                }
            }
            _ => {}
        }
    }

    fn device_event(&mut self, _event_loop: &ActiveEventLoop, _id: DeviceId, event: DeviceEvent) {
        if let DeviceEvent::MouseMotion { delta: (dx, dy) } = event {
            if self.focused {
                self.send(Input::MouseMotion { dx, dy });
            }
        }
    }

    fn user_event(&mut self, _event_loop: &ActiveEventLoop, event: UserEvent) {
        let UserEvent::ShaderFilesChanged(paths) = event;
        self.pending_reload.extend(paths);
        self.reload_at = Some(Instant::now() + RELOAD_DEBOUNCE);
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let now = Instant::now();
        if self.reload_at.is_some_and(|t| t <= now) {
            self.reload_at = None;
            let changed = std::mem::take(&mut self.pending_reload);
            if let Some(live) = self.live.as_mut() {
                if live.ctx.reload_shaders(&changed) > 0 {
                    live.window.request_redraw();
                }
            }
        }
        let mut wake = self.reload_at;
        if self.continuous() && !self.minimized {
            if now >= self.next_frame {
                if let Some(live) = &self.live {
                    live.window.request_redraw();
                }
                self.next_frame = now + Duration::from_secs_f64(1.0 / TARGET_FPS as f64);
            }
            wake = Some(wake.map_or(self.next_frame, |w| w.min(self.next_frame)));
        }
        event_loop.set_control_flow(match wake {
            Some(t) => ControlFlow::WaitUntil(t),
            None => ControlFlow::Wait,
        });
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(live) = self.live.as_ref() {
            if self.grabbed {
                set_grab(&live.window, false);
            }
        }
        // Drop in order while the context is still current.
        self.live = None;
    }
}
