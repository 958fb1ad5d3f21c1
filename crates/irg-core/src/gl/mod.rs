//! Thin wrappers over glow: just enough to keep the exercises free of boilerplate, never so much that
//! they hide what the lab teaches (an exercise that must call `glDrawElements` still does).
mod debug;
mod error;
mod framebuffer;
mod raster_view;
mod readback;
mod screen;
mod shader;
mod shaders;
mod texture;

pub use debug::GlErrorCounter;
pub use error::{framebuffer_status_name, GlError, GlObject};
pub use framebuffer::OffscreenTarget;
pub use raster_view::*;
pub use readback::read_pixels_rgba;
pub use screen::Screen;
pub use shader::{Shader, ShaderError, ShaderSource, ShaderStage, WeakShader};
pub use shaders::ShaderLibrary;
pub use texture::*;

/// The OpenGL version every exercise needs (core profile).
pub const REQUIRED_GL: (u32, u32) = (3, 3);

/// Version, renderer and GLSL version of the current context, for `doctor` and error messages.
#[derive(Debug, Clone)]
pub struct GlInfo {
    /// `GL_VERSION` as the driver reports it.
    pub version: String,
    /// `GL_RENDERER`, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
    pub renderer: String,
    /// `GL_SHADING_LANGUAGE_VERSION`.
    pub glsl: String,
    /// Major and minor version as parsed by glow.
    pub major_minor: (u32, u32),
}

impl GlInfo {
    /// Queries the current context.
    pub fn query(gl: &glow::Context) -> Self {
        use glow::HasContext;
        // SAFETY: plain queries on the current context.
        unsafe {
            let v = gl.version();
            GlInfo {
                version: gl.get_parameter_string(glow::VERSION),
                renderer: gl.get_parameter_string(glow::RENDERER),
                glsl: gl.get_parameter_string(glow::SHADING_LANGUAGE_VERSION),
                major_minor: (v.major, v.minor),
            }
        }
    }

    /// Whether the context meets [`REQUIRED_GL`].
    pub fn meets_requirement(&self) -> bool {
        self.major_minor >= REQUIRED_GL
    }
}

/// Views a slice of plain vertex data (f32, u32, glam vectors and matrices) as the bytes GL wants.
pub fn as_bytes<T: bytemuck::Pod>(data: &[T]) -> &[u8] {
    bytemuck::cast_slice(data)
}

/// A rectangle of the drawable in GL's convention: `x`, `y` from the bottom-left corner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Viewport {
    /// Left edge in pixels.
    pub x: i32,
    /// Bottom edge in pixels.
    pub y: i32,
    /// Width in pixels.
    pub width: i32,
    /// Height in pixels.
    pub height: i32,
}

impl Viewport {
    /// `glViewport` with this rectangle.
    pub fn apply(&self, gl: &glow::Context) {
        use glow::HasContext;
        // SAFETY: plain state change.
        unsafe { gl.viewport(self.x, self.y, self.width, self.height) }
    }

    /// The centre in image coordinates (origin top-left, as screenshots are stored), for tests
    /// that look at a pixel of the panel.
    pub fn centre_in_image(&self, image_height: u32) -> (u32, u32) {
        let cx = self.x + self.width / 2;
        let cy = image_height as i32 - 1 - (self.y + self.height / 2);
        (cx.max(0) as u32, cy.max(0) as u32)
    }

    /// Whether an image pixel (origin top-left) lies inside.
    pub fn contains_image_pixel(&self, px: u32, py: u32, image_height: u32) -> bool {
        let gy = image_height as i32 - 1 - py as i32;
        (px as i32) >= self.x
            && (px as i32) < self.x + self.width
            && gy >= self.y
            && gy < self.y + self.height
    }
}

/// The rows of an image in reverse order. GL's pixel transfers start at the bottom row, image
/// files at the top, so every upload and read-back flips once, here.
pub(crate) fn flip_rows(bytes: &[u8], row_len: usize) -> Vec<u8> {
    let mut flipped = Vec::with_capacity(bytes.len());
    for row in bytes.chunks_exact(row_len.max(1)).rev() {
        flipped.extend_from_slice(row);
    }
    flipped
}
