//! The drawable an exercise draws into: the window's default framebuffer or the headless run's
//! offscreen target, with its size and scale factor.

/// Where a frame goes and how big it is. The runners own it (through `Ctx`) and keep it up to date
/// on resizes; lower layers such as [`RasterView`](super::RasterView) take it instead of the whole
/// runtime context.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Screen {
    /// `None`: the window's framebuffer 0; `Some`: the headless target.
    framebuffer: Option<glow::Framebuffer>,
    size: (u32, u32),
    scale_factor: f64,
}

impl Screen {
    /// A screen of `size` physical pixels at scale factor 1. `framebuffer` is `None` for a
    /// window's default framebuffer.
    pub fn new(framebuffer: Option<glow::Framebuffer>, size: (u32, u32)) -> Self {
        Screen {
            framebuffer,
            size,
            scale_factor: 1.0,
        }
    }

    /// Drawable size in physical pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Physical pixels per logical pixel: 2 on a Retina display or at 200 % in Windows, 1 headless.
    pub fn scale_factor(&self) -> f64 {
        self.scale_factor
    }

    /// Width / height of the drawable.
    pub fn aspect(&self) -> f32 {
        self.size.0 as f32 / self.size.1.max(1) as f32
    }

    /// Whether this is an offscreen target (a headless run) rather than a window.
    pub fn is_offscreen(&self) -> bool {
        self.framebuffer.is_some()
    }

    /// Binds the screen's framebuffer and sets the viewport to all of it.
    pub fn bind(&self, gl: &glow::Context) {
        use glow::HasContext;
        // SAFETY: binds either the default framebuffer or the runner's live offscreen target.
        unsafe {
            gl.bind_framebuffer(glow::FRAMEBUFFER, self.framebuffer);
            gl.viewport(0, 0, self.size.0 as i32, self.size.1 as i32);
        }
    }

    /// Records a new drawable size (the runner calls this on a resize).
    pub fn set_size(&mut self, size: (u32, u32)) {
        self.size = size;
    }

    /// Records a new scale factor; anything not finite and positive counts as 1.
    pub fn set_scale_factor(&mut self, factor: f64) {
        self.scale_factor = if factor.is_finite() && factor > 0.0 {
            factor
        } else {
            1.0
        };
    }
}
