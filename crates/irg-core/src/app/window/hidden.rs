//! Headless OpenGL through an invisible window: for a machine whose EGL gives no surfaceless
//! context (Windows' WGL, a Linux with GLX only), the headless runner makes a window that is
//! never shown and a context on it (glutin-winit picks the platform's API), and renders into its
//! offscreen framebuffer exactly as on an EGL device. Not on macOS: there winit's event loop
//! must be the main thread's, which tests never are, and CGL needs no window.
//!
//! winit allows one event loop per process and creates windows only inside it, while tests ask
//! for contexts from many threads. So one thread, started by the first request, owns the event
//! loop and runs it for the rest of the process (it also keeps the windows' events drained); a
//! request is a user event answered with a window and the display's config. The asking thread
//! then makes the context and the surface itself, so the context is current where it draws.

use std::sync::{mpsc, Mutex, OnceLock};

use glutin::config::{Config, ConfigTemplateBuilder};
use glutin::context::{ContextApi, ContextAttributesBuilder, GlProfile, Version};
use glutin::context::{NotCurrentGlContext, PossiblyCurrentContext};
use glutin::display::{Display, GetGlDisplay, GlDisplay};
use glutin::surface::{Surface, WindowSurface};
use glutin_winit::{DisplayBuilder, GlWindow};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop, EventLoopProxy};
use winit::window::{Window, WindowId};

use super::context::pick_config;

/// A hidden window and the surface its context is current on. Field order is drop order: the
/// surface before its window.
pub(crate) struct HiddenWindow {
    _surface: Surface<WindowSurface>,
    _window: Window,
}

/// A window asked of the event-loop thread, answered on `reply`.
struct Request {
    reply: mpsc::Sender<Result<(Window, Config), String>>,
}

/// The event loop's proxy, or why the event loop could not start (then it never will: winit
/// refuses a second event loop).
static EVENT_LOOP: OnceLock<Result<Mutex<EventLoopProxy<Request>>, String>> = OnceLock::new();

/// Makes an invisible window and an OpenGL 3.3 core context current on it on this thread, and
/// returns them with the display they live on. The context must go before the window.
/// `Err` is the one-line reason.
pub(crate) fn open() -> Result<(HiddenWindow, PossiblyCurrentContext, Display), String> {
    let (window, config) = hidden_window()?;
    let handle = raw_window_handle::HasWindowHandle::window_handle(&window)
        .map_err(|e| format!("no handle for the hidden window: {e}"))?
        .as_raw();
    let attributes = ContextAttributesBuilder::new()
        .with_profile(GlProfile::Core)
        .with_context_api(ContextApi::OpenGl(Some(Version::new(3, 3))))
        .with_debug(true)
        .build(Some(handle));
    let display = config.display();
    // SAFETY: the config belongs to this display, the handle to a live window of it.
    let not_current = unsafe { display.create_context(&config, &attributes) }
        .map_err(|e| format!("cannot create an OpenGL 3.3 core context: {e}"))?;
    let surface_attributes = window
        .build_surface_attributes(Default::default())
        .map_err(|e| format!("no handle for the hidden window: {e}"))?;
    // SAFETY: as above; the window outlives the surface (`HiddenWindow`'s field order).
    let surface = unsafe { display.create_window_surface(&config, &surface_attributes) }
        .map_err(|e| format!("cannot create the hidden window's surface: {e}"))?;
    let context = not_current
        .make_current(&surface)
        .map_err(|e| format!("cannot make the context current: {e}"))?;
    Ok((
        HiddenWindow {
            _surface: surface,
            _window: window,
        },
        context,
        display,
    ))
}

/// A new invisible window from the event-loop thread, started on the first call.
fn hidden_window() -> Result<(Window, Config), String> {
    let proxy = EVENT_LOOP
        .get_or_init(start_event_loop)
        .as_ref()
        .map_err(Clone::clone)?;
    let (reply, answer) = mpsc::channel();
    proxy
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
        .send_event(Request { reply })
        .map_err(|_| "the window thread's event loop has ended".to_string())?;
    answer
        .recv()
        .map_err(|_| "the window thread ended without an answer".to_string())?
}

/// Starts the thread that owns the event loop and returns its proxy once the loop exists.
fn start_event_loop() -> Result<Mutex<EventLoopProxy<Request>>, String> {
    if cfg!(target_os = "macos") {
        // winit would panic on the spawned thread; say why before it does.
        return Err(
            "on macOS only the main thread may run winit's event loop, and tests run on \
                    threads of their own: the headless path there is CGL (IRG_HEADLESS=cgl)"
                .into(),
        );
    }
    let (started, proxy) = mpsc::channel();
    std::thread::Builder::new()
        .name("irg-hidden-windows".into())
        .spawn(move || {
            // winit panics rather than fails when the thread may not own an event loop.
            let built = std::panic::catch_unwind(|| {
                let mut builder = EventLoop::<Request>::with_user_event();
                allow_any_thread(&mut builder);
                builder.build()
            });
            let event_loop = match built {
                Ok(Ok(event_loop)) => event_loop,
                Ok(Err(e)) => {
                    let _ = started.send(Err(format!("cannot start winit's event loop: {e}")));
                    return;
                }
                Err(panic) => {
                    let why = panic
                        .downcast_ref::<&str>()
                        .map(|s| s.to_string())
                        .or_else(|| panic.downcast_ref::<String>().cloned())
                        .unwrap_or_default();
                    let _ = started.send(Err(format!("winit's event loop panicked: {why}")));
                    return;
                }
            };
            let _ = started.send(Ok(event_loop.create_proxy()));
            if let Err(e) = event_loop.run_app(&mut WindowServer { config: None }) {
                log::warn!("the hidden windows' event loop ended: {e}");
            }
        })
        .map_err(|e| format!("cannot start the window thread: {e}"))?;
    proxy
        .recv()
        .map_err(|_| "the window thread ended before its event loop started".to_string())?
        .map(Mutex::new)
}

/// Lets the event loop live off the main thread (libtest runs each test on its own thread);
/// macOS has no such option (`start_event_loop` refuses it there).
fn allow_any_thread(builder: &mut winit::event_loop::EventLoopBuilder<Request>) {
    #[cfg(all(unix, not(target_vendor = "apple"), not(target_os = "android")))]
    winit::platform::x11::EventLoopBuilderExtX11::with_any_thread(builder, true);
    #[cfg(windows)]
    winit::platform::windows::EventLoopBuilderExtWindows::with_any_thread(builder, true);
    #[cfg(not(any(
        windows,
        all(unix, not(target_vendor = "apple"), not(target_os = "android"))
    )))]
    let _ = builder;
}

/// The event loop's handler: makes a window per request. The first request also picks the
/// display and its config; later windows reuse that config.
struct WindowServer {
    config: Option<Config>,
}

impl WindowServer {
    fn window(&mut self, event_loop: &ActiveEventLoop) -> Result<(Window, Config), String> {
        // Its size does not matter: frames go into the offscreen framebuffer, never to the window.
        let attributes = Window::default_attributes()
            .with_title("irg-core headless")
            .with_visible(false)
            .with_inner_size(PhysicalSize::new(16, 16));
        if let Some(config) = &self.config {
            let window = glutin_winit::finalize_window(event_loop, attributes, config)
                .map_err(|e| format!("cannot create a hidden window: {e}"))?;
            return Ok((window, config.clone()));
        }
        let (window, config) = DisplayBuilder::new()
            .with_window_attributes(Some(attributes))
            .build(event_loop, ConfigTemplateBuilder::new(), pick_config)
            .map_err(|e| format!("no OpenGL configuration for a hidden window: {e}"))?;
        let window = window.ok_or("glutin-winit returned no window")?;
        self.config = Some(config.clone());
        Ok((window, config))
    }
}

impl ApplicationHandler<Request> for WindowServer {
    fn resumed(&mut self, _event_loop: &ActiveEventLoop) {}

    fn window_event(&mut self, _: &ActiveEventLoop, _: WindowId, _: WindowEvent) {}

    fn user_event(&mut self, event_loop: &ActiveEventLoop, request: Request) {
        // The asker may have given up (a panicking test); then the window is simply dropped.
        let _ = request.reply.send(self.window(event_loop));
    }
}
