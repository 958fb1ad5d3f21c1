//! The offscreen framebuffer of headless runs: every path's context renders into it, so a picture
//! is the same whichever path made the context. Sizes are fitted to the driver's limits first.

use crate::app::StartError;
use crate::gl::{read_pixels_rgba, GlError, OffscreenTarget};

/// The colour+depth target a headless run draws into, until [`destroy`](Self::destroy).
pub(super) struct Framebuffer {
    target: Option<OffscreenTarget>,
}

impl Framebuffer {
    /// A target of `size`, clamped to what the driver can render; returns the size it got.
    pub(super) fn new(
        gl: &glow::Context,
        size: (u32, u32),
    ) -> Result<(Self, (u32, u32)), StartError> {
        let size = fit_to_driver("--size", size, max_drawable(gl));
        let target = OffscreenTarget::new(gl, size).map_err(|source| StartError::Size {
            width: size.0,
            height: size.1,
            source,
        })?;
        Ok((
            Framebuffer {
                target: Some(target),
            },
            size,
        ))
    }

    /// The framebuffer to draw into (`None` once destroyed: the default one, which a headless
    /// context does not have, so nothing is drawn).
    pub(super) fn framebuffer(&self) -> Option<glow::Framebuffer> {
        self.target.as_ref().map(OffscreenTarget::framebuffer)
    }

    /// Resizes to `size`, clamped as at the start (with a warning); returns the size it got.
    pub(super) fn resize(
        &mut self,
        gl: &glow::Context,
        size: (u32, u32),
    ) -> Result<(u32, u32), GlError> {
        let size = fit_to_driver("resize", size, max_drawable(gl));
        if let Some(t) = self.target.as_mut() {
            t.resize(gl, size)?;
        }
        Ok(size)
    }

    /// The pixels of `size` drawn last, right side up.
    pub(super) fn read(&self, gl: &glow::Context, size: (u32, u32)) -> image::RgbaImage {
        // SAFETY: binds our own live target (or none) for reading.
        unsafe {
            use glow::HasContext;
            gl.bind_framebuffer(glow::READ_FRAMEBUFFER, self.framebuffer());
        }
        read_pixels_rgba(gl, size)
    }

    /// Deletes the target; the context must still be current.
    pub(super) fn destroy(&mut self, gl: &glow::Context) {
        if let Some(t) = self.target.take() {
            t.destroy(gl);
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

#[cfg(test)]
mod tests {
    use super::*;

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
