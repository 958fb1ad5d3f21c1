//! The drawn picture read back from GL, right side up, for screenshots and tests.
use glow::HasContext;

use super::flip_rows;

/// Reads the currently bound read framebuffer into an image that is right side up: `glReadPixels`
/// starts at the bottom row, PNG at the top, so rows are flipped here, once, for every caller.
pub fn read_pixels_rgba(gl: &glow::Context, (w, h): (u32, u32)) -> image::RgbaImage {
    let row = w as usize * 4;
    let mut data = vec![0u8; row * h as usize];
    // SAFETY: the buffer holds exactly w*h RGBA8 pixels; PACK_ALIGNMENT 1 means no row padding.
    // The caller's alignment is restored afterwards.
    unsafe {
        let alignment = gl.get_parameter_i32(glow::PACK_ALIGNMENT);
        gl.pixel_store_i32(glow::PACK_ALIGNMENT, 1);
        gl.read_pixels(
            0,
            0,
            w as i32,
            h as i32,
            glow::RGBA,
            glow::UNSIGNED_BYTE,
            glow::PixelPackData::Slice(Some(&mut data)),
        );
        gl.pixel_store_i32(glow::PACK_ALIGNMENT, alignment);
    }
    image::RgbaImage::from_raw(w, h, flip_rows(&data, row))
        .unwrap_or_else(|| image::RgbaImage::new(w, h))
}
