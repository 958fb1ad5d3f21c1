//! The window and its OpenGL 3.3 core context (glutin-winit), including what winit's
//! `suspended`/`resumed` ask of them: the surface goes away while the context and every GL
//! object in it stay, and comes back on the same window.

use std::num::NonZeroU32;

use glutin::config::{Config, ConfigTemplateBuilder, GlConfig};
use glutin::context::{
    ContextApi, ContextAttributesBuilder, GlProfile, NotCurrentContext, PossiblyCurrentContext,
    Version,
};
use glutin::display::{Display, GetGlDisplay, GlDisplay};
use glutin::prelude::*;
use glutin::surface::{Surface, SwapInterval, WindowSurface};
use glutin_winit::{DisplayBuilder, GlWindow};
use winit::dpi::LogicalSize;
use winit::event_loop::ActiveEventLoop;
use winit::window::{CursorGrabMode, Window};

use crate::app::StartError;
use crate::gl::GlInfo;

/// The context's state between winit's `resumed` and `suspended`.
enum Current {
    /// Drawing is possible: the context is current on the window's surface.
    Yes {
        surface: Surface<WindowSurface>,
        context: PossiblyCurrentContext,
    },
    /// Suspended (Android, iOS): no surface; the context keeps its objects.
    Suspended(NotCurrentContext),
    /// Only while switching between the two.
    Switching,
}

/// A window with a current OpenGL 3.3 core context.
pub(super) struct GlWindowContext {
    current: Current,
    config: Config,
    // Declared after the context and surface: a window outlives what draws into it.
    pub(super) window: Window,
}

fn no_gl(what: &str, detail: impl std::fmt::Display) -> StartError {
    StartError::NoOpenGl {
        what: what.to_string(),
        detail: detail.to_string(),
        how: "update the graphics driver; on Linux check `glxinfo -B`",
    }
}

impl GlWindowContext {
    /// Opens a window of `size` logical pixels and makes an OpenGL 3.3 core context current on
    /// it (debug output in debug builds, vsync where offered). Returns it with the glow context.
    pub(super) fn open(
        event_loop: &ActiveEventLoop,
        title: &str,
        size: (u32, u32),
    ) -> Result<(Self, glow::Context), StartError> {
        // Logical pixels: on a HiDPI screen the window keeps the size the course shows.
        let attributes = Window::default_attributes()
            .with_title(title)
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
        let handle = raw_window_handle::HasWindowHandle::window_handle(&window)
            .map_err(|e| no_gl("window handle", e))?
            .as_raw();
        let context_attributes = ContextAttributesBuilder::new()
            .with_profile(GlProfile::Core)
            .with_context_api(ContextApi::OpenGl(Some(Version::new(3, 3))))
            .with_debug(cfg!(debug_assertions))
            .build(Some(handle));
        // SAFETY: the config and the window handle belong to this display.
        let not_current = unsafe {
            config
                .display()
                .create_context(&config, &context_attributes)
        }
        .map_err(|e| no_gl("cannot create an OpenGL 3.3 core context", e))?;
        let mut this = GlWindowContext {
            current: Current::Suspended(not_current),
            config,
            window,
        };
        this.resume()?;
        let display = this.config.display();
        // SAFETY: the context is current; symbols come from its display.
        let gl =
            unsafe { glow::Context::from_loader_function_cstr(|s| display.get_proc_address(s)) };
        let info = GlInfo::query(&gl);
        if !info.meets_requirement() {
            return Err(no_gl(
                "the driver offers too old an OpenGL",
                format!("{} on {}", info.version, info.renderer),
            ));
        }
        log::info!("OpenGL {} on {}", info.version, info.renderer);
        Ok((this, gl))
    }

    /// Makes a surface for the window and the context current on it (after a suspension).
    pub(super) fn resume(&mut self) -> Result<(), StartError> {
        let Current::Suspended(not_current) =
            std::mem::replace(&mut self.current, Current::Switching)
        else {
            return Ok(());
        };
        let surface_attributes = self
            .window
            .build_surface_attributes(Default::default())
            .map_err(|e| no_gl("window handle", e))?;
        let display = self.config.display();
        // SAFETY: the config belongs to this display and the window is alive.
        let surface = unsafe { display.create_window_surface(&self.config, &surface_attributes) }
            .map_err(|e| no_gl("cannot create the window surface", e))?;
        let context = not_current
            .make_current(&surface)
            .map_err(|e| no_gl("make current", e))?;
        if let Err(e) = surface.set_swap_interval(&context, SwapInterval::Wait(NonZeroU32::MIN)) {
            log::debug!("vsync not available: {e}");
        }
        self.current = Current::Yes { surface, context };
        Ok(())
    }

    /// Drops the surface and makes the context not current, keeping it and its objects: what
    /// Android and iOS ask when the app goes to the background.
    pub(super) fn suspend(&mut self) {
        if let Current::Yes { context, .. } =
            std::mem::replace(&mut self.current, Current::Switching)
        {
            match context.make_not_current() {
                Ok(not_current) => self.current = Current::Suspended(not_current),
                Err(e) => log::warn!("cannot release the OpenGL context: {e}"),
            }
        }
    }

    /// Whether frames can be drawn (not suspended).
    pub(super) fn is_current(&self) -> bool {
        matches!(self.current, Current::Yes { .. })
    }

    /// Resizes the surface to the window (a no-op on X11, needed on Wayland and macOS).
    pub(super) fn resize_surface(&self) {
        if let Current::Yes { surface, context } = &self.current {
            self.window.resize_surface(surface, context);
        }
    }

    /// Shows the frame just drawn.
    pub(super) fn swap(&self) -> Result<(), glutin::error::Error> {
        match &self.current {
            Current::Yes { surface, context } => surface.swap_buffers(context),
            _ => Ok(()),
        }
    }

    /// The display the context lives on, for the end of the run.
    pub(super) fn display(&self) -> Display {
        self.config.display()
    }

    /// Hides and holds the cursor (camera steering) or gives it back.
    pub(super) fn set_grab(&self, grab: bool) {
        let window = &self.window;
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
}

/// Terminates an EGL display once nothing uses it, as glutin's own example ends; other
/// platforms need nothing.
pub(super) fn close_display(display: Display) {
    #[cfg(all(any(windows, unix), not(target_vendor = "apple")))]
    if let Display::Egl(egl) = display {
        // SAFETY: called after every context and surface of the display was dropped.
        unsafe { egl.terminate() };
    }
    // CGL's display needs no call: it goes when this function returns. (`drop` would be
    // clippy's drop_non_drop, as glutin's Display has no Drop of its own there.)
    #[cfg(not(all(any(windows, unix), not(target_vendor = "apple"))))]
    let _ = display;
}

/// The config a window's context uses: also the hidden window's of headless runs.
pub(super) fn pick_config(configs: Box<dyn Iterator<Item = Config> + '_>) -> Config {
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
