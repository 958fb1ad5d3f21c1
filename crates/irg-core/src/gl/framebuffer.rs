//! The offscreen framebuffer that stands in for the window in headless runs.
use glow::HasContext;

use super::{GlError, GlObject};

/// The colour (RGBA8) + depth 24 / stencil 8 framebuffer that stands in for the window in headless
/// runs. Exercises never bind it by name: they call `Ctx::bind_screen`, which binds this or the window.
pub struct OffscreenTarget {
    fbo: glow::Framebuffer,
    color: glow::Renderbuffer,
    depth: glow::Renderbuffer,
    size: (u32, u32),
}

impl OffscreenTarget {
    /// Creates the framebuffer with attachments of `size` physical pixels.
    pub fn new(gl: &glow::Context, size: (u32, u32)) -> Result<Self, GlError> {
        // SAFETY: objects are created and attached on the current context; completeness is checked,
        // and whatever was created is deleted again when a later step fails.
        unsafe {
            let fbo = gl
                .create_framebuffer()
                .map_err(GlError::creating(GlObject::Framebuffer))?;
            let color = match gl.create_renderbuffer() {
                Ok(color) => color,
                Err(reason) => {
                    gl.delete_framebuffer(fbo);
                    return Err(GlError::creating(GlObject::Renderbuffer)(reason));
                }
            };
            let depth = match gl.create_renderbuffer() {
                Ok(depth) => depth,
                Err(reason) => {
                    gl.delete_renderbuffer(color);
                    gl.delete_framebuffer(fbo);
                    return Err(GlError::creating(GlObject::Renderbuffer)(reason));
                }
            };
            let target = OffscreenTarget {
                fbo,
                color,
                depth,
                size: (0, 0),
            };
            if let Err(e) = target.allocate(gl, size) {
                target.destroy(gl);
                return Err(e);
            }
            Ok(OffscreenTarget { size, ..target })
        }
    }

    unsafe fn allocate(&self, gl: &glow::Context, (w, h): (u32, u32)) -> Result<(), GlError> {
        let (w, h) = (w.max(1) as i32, h.max(1) as i32);
        gl.bind_renderbuffer(glow::RENDERBUFFER, Some(self.color));
        gl.renderbuffer_storage(glow::RENDERBUFFER, glow::RGBA8, w, h);
        gl.bind_renderbuffer(glow::RENDERBUFFER, Some(self.depth));
        gl.renderbuffer_storage(glow::RENDERBUFFER, glow::DEPTH24_STENCIL8, w, h);
        gl.bind_renderbuffer(glow::RENDERBUFFER, None);
        gl.bind_framebuffer(glow::FRAMEBUFFER, Some(self.fbo));
        gl.framebuffer_renderbuffer(
            glow::FRAMEBUFFER,
            glow::COLOR_ATTACHMENT0,
            glow::RENDERBUFFER,
            Some(self.color),
        );
        gl.framebuffer_renderbuffer(
            glow::FRAMEBUFFER,
            glow::DEPTH_STENCIL_ATTACHMENT,
            glow::RENDERBUFFER,
            Some(self.depth),
        );
        let status = gl.check_framebuffer_status(glow::FRAMEBUFFER);
        if status != glow::FRAMEBUFFER_COMPLETE {
            return Err(GlError::IncompleteFramebuffer {
                framebuffer: "offscreen",
                status,
            });
        }
        Ok(())
    }

    /// Reallocates the attachments for a new size (a scripted `resize`).
    pub fn resize(&mut self, gl: &glow::Context, size: (u32, u32)) -> Result<(), GlError> {
        // SAFETY: the objects belong to this context.
        unsafe { self.allocate(gl, size)? };
        self.size = size;
        Ok(())
    }

    /// The framebuffer object, for binding.
    pub fn framebuffer(&self) -> glow::Framebuffer {
        self.fbo
    }

    /// Current size in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Deletes the GL objects; the context must be current.
    pub fn destroy(self, gl: &glow::Context) {
        // SAFETY: the objects belong to this context and are not used afterwards.
        unsafe {
            gl.delete_framebuffer(self.fbo);
            gl.delete_renderbuffer(self.color);
            gl.delete_renderbuffer(self.depth);
        }
    }
}
