//! The windowed runner: winit 0.30's `ApplicationHandler` around an exercise. It redraws on
//! demand (after input) unless something animates or the script plays, caps the frame rate,
//! survives a window minimised to 0x0, and in debug builds reloads shaders edited while it runs.
//!
//! Its parts: `context` makes the window and its OpenGL context, `keys` translates winit's input,
//! `reload` watches shader files, `hidden` makes the invisible window of headless runs that have
//! no EGL device; scripts are played by the same player as headless runs.

mod context;
pub(super) mod hidden;
mod keys;
mod reload;

use std::rc::Rc;
use std::time::{Duration, Instant};

use anyhow::Context as _;
use image::RgbaImage;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{DeviceEvent, DeviceId, ElementState, KeyEvent, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::window::WindowId;

use self::context::{close_display, GlWindowContext};
use self::reload::{FilesChanged, ShaderWatcher};
use super::ctx::Ctx;
use super::fps::FpsCounter;
use super::player::{deliver, draw_frame, render_still, Next, Player, Stage, StageView};
use super::{controls_text, save_png, Exercise, RunOptions, StartError};
use crate::assets::Assets;
use crate::gl::{GlErrorCounter, Screen};
use crate::input::{Input, Key};

/// Frames per second the runner aims at while something animates.
pub const TARGET_FPS: u32 = 60;

/// Everything that lives only while the window exists. Field order is drop order: the exercise
/// deletes its GL objects first, the window and its context go last.
struct Live<E> {
    exercise: E,
    ctx: Ctx,
    gl: GlWindowContext,
}

/// A script's view of the window ([`Stage`]).
impl<E: Exercise> Stage for Live<E> {
    fn view(&self) -> StageView {
        self.ctx.stage_view()
    }

    fn send(&mut self, event: &Input) {
        deliver(&mut self.exercise, &mut self.ctx, event);
        self.gl.window.request_redraw();
    }

    fn request_size(&mut self, (width, height): (u32, u32)) -> anyhow::Result<()> {
        // Granted later with a Resized event (X11, Wayland), or at once where the platform can.
        if let Some(size) = self
            .gl
            .window
            .request_inner_size(PhysicalSize::new(width, height))
        {
            self.resized(size);
        }
        Ok(())
    }

    fn still(&mut self) -> RgbaImage {
        render_still(&mut self.exercise, &mut self.ctx)
    }
}

impl<E: Exercise> Live<E> {
    /// The window has a new size: the surface follows, and the exercise hears of it once.
    fn resized(&mut self, size: PhysicalSize<u32>) {
        if (size.width, size.height) == self.ctx.size() {
            return;
        }
        self.gl.resize_surface();
        Stage::send(
            self,
            &Input::Resized {
                width: size.width,
                height: size.height,
            },
        );
    }
}

struct App<E: Exercise> {
    options: RunOptions,
    proxy: EventLoopProxy<FilesChanged>,
    live: Option<Live<E>>,
    result: anyhow::Result<()>,
    player: Player,
    fps: FpsCounter,
    /// When the program started: [`Ctx::time`] counts from here.
    started: Instant,
    last_frame: Instant,
    next_frame: Instant,
    minimized: bool,
    focused: bool,
    grabbed: bool,
    watcher: Option<ShaderWatcher>,
}

/// Opens the window and runs the exercise until it is closed (or the run's `--frames` and
/// `--screenshot` are done); `started` is when the program started, what [`Ctx::time`] counts
/// from.
pub(crate) fn run<E: Exercise>(options: RunOptions, started: Instant) -> anyhow::Result<()> {
    let event_loop = EventLoop::<FilesChanged>::with_user_event()
        .build()
        .map_err(|e| StartError::NoOpenGl {
            what: "cannot open a window".into(),
            detail: e.to_string(),
            how: "is a display running? On a machine without one, use --headless or xvfb-run",
        })?;
    let mut app = App::<E> {
        player: Player::for_run(&options, false),
        options,
        proxy: event_loop.create_proxy(),
        live: None,
        result: Ok(()),
        fps: FpsCounter::new(),
        started,
        last_frame: Instant::now(),
        next_frame: Instant::now(),
        minimized: false,
        focused: true,
        grabbed: false,
        watcher: None,
    };
    event_loop.run_app(&mut app).context("event loop")?;
    app.result
}

impl<E: Exercise> App<E> {
    fn open(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<Live<E>> {
        let size = self.options.size.unwrap_or(E::SIZE);
        let (gl, mut glow) = GlWindowContext::open(event_loop, E::TITLE, size)?;
        let errors = GlErrorCounter::default();
        if cfg!(debug_assertions) {
            errors.install(&mut glow);
        }
        let assets = Assets::locate()?;
        if cfg!(debug_assertions) {
            self.watcher = ShaderWatcher::new(&assets, self.proxy.clone());
        }
        let inner = gl.window.inner_size();
        let mut screen = Screen::new(None, (inner.width.max(1), inner.height.max(1)));
        screen.set_scale_factor(gl.window.scale_factor());
        let mut ctx = Ctx::new(
            Rc::new(glow),
            assets,
            self.options.model.clone(),
            screen,
            errors,
        );
        ctx.begin_frame();
        let exercise = E::new(&mut ctx).map_err(StartError::Exercise)?;
        Ok(Live { exercise, ctx, gl })
    }

    fn send(&mut self, event: Input) {
        if let Some(live) = self.live.as_mut() {
            Stage::send(live, &event);
        }
    }

    /// Whether frames must keep coming without input.
    fn continuous(&self) -> bool {
        let Some(live) = &self.live else { return false };
        live.ctx.animating
            || self.player.busy()
            // Held keys move cameras and lights; they need frames while held.
            || live.ctx.keys().any_down()
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        if self.result.is_ok() {
            self.result = Err(e);
        }
        event_loop.exit();
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let Some(live) = self.live.as_mut() else {
            return;
        };
        if self.minimized || !live.gl.is_current() {
            return;
        }
        match self.player.next(live) {
            Ok(Next::End) => return event_loop.exit(),
            Ok(Next::Frame | Next::Idle) => {}
            Err(e) => return self.fail(event_loop, e),
        }
        let start = Instant::now();
        // Real time, clamped so a stall (a dragged window, a breakpoint) does not fling the camera.
        let dt = start.duration_since(self.last_frame).as_secs_f32().min(0.1);
        self.last_frame = start;
        live.ctx
            .set_time(start.duration_since(self.started).as_secs_f32());
        draw_frame(&mut live.exercise, &mut live.ctx, dt);
        if let Err(e) = live.gl.swap() {
            return self.fail(event_loop, anyhow::anyhow!("swap buffers: {e}"));
        }
        self.player.drawn();
        if let Some((fps, ms)) = self.fps.frame(Instant::now(), start.elapsed()) {
            live.gl
                .window
                .set_title(&format!("{} — {fps:.0} FPS, {ms:.2} ms/frame", E::TITLE));
        }
        if live.ctx.quit_requested {
            event_loop.exit();
        }
        if let Some(grab) = live.ctx.grab_requested.take() {
            live.gl.set_grab(grab);
            self.grabbed = grab;
        }
    }

    fn key(&mut self, event_loop: &ActiveEventLoop, event: &KeyEvent) {
        let Some(key) = keys::translate_key(&event.logical_key) else {
            return;
        };
        if event.state == ElementState::Released {
            return self.send(Input::KeyRelease(key));
        }
        if event.repeat {
            return;
        }
        match key {
            Key::Escape => return event_loop.exit(),
            Key::F(1) => print!("{}", controls_text::<E>()),
            Key::F(12) => self.save_screenshot(),
            _ => {}
        }
        self.send(Input::KeyPress(key));
    }

    /// F12: the picture as it is now, into the working directory, named by title and time.
    fn save_screenshot(&mut self) {
        let Some(live) = self.live.as_mut() else {
            return;
        };
        let stamp = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_millis())
            .unwrap_or(0);
        let name = format!("screenshot-{}-{stamp}.png", E::TITLE.replace(' ', "_"));
        let path = std::env::current_dir()
            .map(|d| d.join(&name))
            .unwrap_or_else(|_| name.into());
        match save_png(&live.still(), &path) {
            Ok(()) => println!("screenshot: {}", path.display()),
            Err(e) => eprintln!("error: {e:#}"),
        }
    }
}

impl<E: Exercise> ApplicationHandler<FilesChanged> for App<E> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(live) = self.live.as_mut() {
            // Back from a suspension (Android, iOS): a new surface for the same context.
            if let Err(e) = live.gl.resume() {
                return self.fail(event_loop, e.into());
            }
            live.gl.window.request_redraw();
            return;
        }
        match self.open(event_loop) {
            Ok(live) => {
                live.gl.window.request_redraw();
                self.live = Some(live);
                self.last_frame = Instant::now();
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn suspended(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(live) = self.live.as_mut() {
            live.gl.suspend();
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                // A minimised window reports 0x0: keep the old surface and draw nothing until restored.
                self.minimized = size.width == 0 || size.height == 0;
                if let (false, Some(live)) = (self.minimized, self.live.as_mut()) {
                    live.resized(size);
                }
            }
            // Moved to a screen with another scale factor: winit resizes the window to keep its
            // logical size (a Resized event follows); fragments follow the new factor.
            WindowEvent::ScaleFactorChanged { scale_factor, .. } => {
                if let Some(live) = self.live.as_mut() {
                    live.ctx.set_scale_factor(scale_factor);
                    live.gl.window.request_redraw();
                }
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            WindowEvent::KeyboardInput { event, .. } => self.key(event_loop, &event),
            WindowEvent::CursorMoved { position, .. } => self.send(Input::CursorMoved {
                x: position.x,
                y: position.y,
            }),
            WindowEvent::MouseInput { state, button, .. } => {
                let Some(button) = keys::translate_button(button) else {
                    return;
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
            WindowEvent::MouseWheel { delta, .. } => self.send(Input::Scroll {
                dy: keys::scroll_lines(delta),
            }),
            WindowEvent::Focused(focused) => {
                self.focused = focused;
                if let (false, Some(live)) = (focused, self.live.as_mut()) {
                    live.ctx.release_all_keys();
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

    fn user_event(&mut self, _event_loop: &ActiveEventLoop, FilesChanged(files): FilesChanged) {
        if let Some(watcher) = self.watcher.as_mut() {
            watcher.changed(files, Instant::now());
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let now = Instant::now();
        let due = self.watcher.as_mut().and_then(|w| w.take_due(now));
        if let (Some(changed), Some(live)) = (due, self.live.as_mut()) {
            if live.ctx.reload_shaders(&changed) > 0 {
                live.gl.window.request_redraw();
            }
        }
        let mut wake = self.watcher.as_ref().and_then(ShaderWatcher::due);
        if self.continuous() && !self.minimized {
            if now >= self.next_frame {
                if let Some(live) = &self.live {
                    live.gl.window.request_redraw();
                }
                self.next_frame = now + Duration::from_secs_f64(1.0 / f64::from(TARGET_FPS));
            }
            wake = Some(wake.map_or(self.next_frame, |w| w.min(self.next_frame)));
        }
        event_loop.set_control_flow(match wake {
            Some(t) => ControlFlow::WaitUntil(t),
            None => ControlFlow::Wait,
        });
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        let Some(live) = self.live.take() else {
            return;
        };
        if self.grabbed {
            live.gl.set_grab(false);
        }
        // The exercise deletes its GL objects while the context is current, then the context,
        // surface and window go, and last the display they lived on.
        let display = live.gl.display();
        drop(live);
        close_display(display);
    }
}
