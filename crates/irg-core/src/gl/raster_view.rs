//! Shows a [`Grafika`] on the screen: the raster labs' bridge from the CPU raster to OpenGL.
//!
//! The lab's hints describe the template's way (the raster is a texture on a quad covering the
//! window, refreshed with `glTexImage2D`, drawn with `glDrawArrays`); this does the same, except
//! that an unchanged raster is not re-sent and a changed one goes into the existing texture with
//! `glTexSubImage2D`.

use std::rc::Rc;

use glam::IVec2;
use glow::HasContext;

use super::{GlError, GlObject, Screen, Shader, ShaderError, ShaderLibrary, Viewport};
use crate::input::{Input, MouseButton};
use crate::raster::{fragment_from_window, raster_size_for_window, Grafika};

/// The shader files of the textured quad, under `shaders/`.
const SHADER_FILES: [&str; 2] = ["common/raster.vert", "common/raster.frag"];

/// Draws a [`Grafika`] as an RGBA8 texture with NEAREST filtering, so each fragment is a sharp
/// square of `fragment_px x fragment_px` logical window pixels (`fragment_px` times the scale
/// factor physical ones, so a HiDPI screen shows the course's size), and converts mouse positions
/// to fragments.
///
/// The raster follows the window: [`fit`](Self::fit) resizes it to `drawable size / fragment`,
/// which is also the one place where a window position becomes a fragment
/// ([`fragment_at`](Self::fragment_at)), so no exercise flips y by hand.
pub struct RasterView {
    gl: Rc<glow::Context>,
    shader: Shader,
    vao: glow::VertexArray,
    texture: glow::Texture,
    fragment_px: u32,
    /// Size of the texture's storage; `(0, 0)` until the first upload.
    texture_size: (u32, u32),
    /// [`Grafika::generation`] of the last upload; 0 (never a generation) before the first one.
    uploaded_generation: u64,
    uploads: u64,
    /// The exercise's scene changed since the raster was last drawn from it.
    stale: bool,
}

impl RasterView {
    /// Loads the quad's shader and creates the (still empty) texture. `fragment_px` is the edge of
    /// one fragment in logical window pixels ([`DEFAULT_FRAGMENT_PX`](crate::raster::DEFAULT_FRAGMENT_PX)
    /// in the labs); 0 is treated as 1.
    pub fn new(shaders: &mut ShaderLibrary, fragment_px: u32) -> Result<Self, ShaderError> {
        let shader = shaders.load(&SHADER_FILES)?;
        let gl = Rc::clone(shaders.gl());
        // SAFETY: objects are created on the current context and configured before use.
        let (vao, texture) = unsafe {
            // The quad's corners come from gl_VertexID, but core profile still needs a VAO bound.
            let vao = gl
                .create_vertex_array()
                .map_err(GlError::creating(GlObject::VertexArray))?;
            let texture = gl
                .create_texture()
                .map_err(GlError::creating(GlObject::Texture))?;
            gl.bind_texture(glow::TEXTURE_2D, Some(texture));
            for (parameter, value) in [
                (glow::TEXTURE_MIN_FILTER, glow::NEAREST),
                (glow::TEXTURE_MAG_FILTER, glow::NEAREST),
                (glow::TEXTURE_WRAP_S, glow::CLAMP_TO_EDGE),
                (glow::TEXTURE_WRAP_T, glow::CLAMP_TO_EDGE),
            ] {
                gl.tex_parameter_i32(glow::TEXTURE_2D, parameter, value as i32);
            }
            gl.bind_texture(glow::TEXTURE_2D, None);
            (vao, texture)
        };
        Ok(RasterView {
            gl,
            shader,
            vao,
            texture,
            fragment_px: fragment_px.max(1),
            texture_size: (0, 0),
            uploaded_generation: 0,
            uploads: 0,
            stale: true,
        })
    }

    /// Edge of one fragment in logical window pixels.
    pub fn fragment_px(&self) -> u32 {
        self.fragment_px
    }

    /// Edge of one fragment in physical pixels at the context's scale factor (at least 1).
    pub fn physical_fragment_px(&self, screen: &Screen) -> u32 {
        let px = (f64::from(self.fragment_px) * screen.scale_factor()).round();
        if px >= 1.0 && px <= f64::from(u32::MAX) {
            px as u32
        } else {
            1
        }
    }

    /// The raster size that fills the current drawable: `size / fragment`, rounded down.
    pub fn raster_size(&self, screen: &Screen) -> (u32, u32) {
        let (w, h) = screen.size();
        raster_size_for_window(w, h, self.physical_fragment_px(screen))
    }

    /// A new, cleared raster of [`raster_size`](Self::raster_size): what an exercise starts with.
    pub fn new_raster(&self, screen: &Screen) -> Grafika {
        let (w, h) = self.raster_size(screen);
        Grafika::new(w, h)
    }

    /// Resizes `raster` to [`raster_size`](Self::raster_size) if it differs (a new window size, a
    /// headless `--size`, a window moved to a screen of another scale factor). Returns `true` when it did: the raster is then cleared
    /// and the caller redraws its scene, which it keeps in fragment coordinates.
    pub fn fit(&self, screen: &Screen, raster: &mut Grafika) -> bool {
        let (w, h) = self.raster_size(screen);
        if (raster.width(), raster.height()) == (w, h) {
            return false;
        }
        raster.resize(w, h);
        true
    }

    /// Marks the exercise's scene as changed, so the next [`prepare`](Self::prepare) asks for a
    /// redraw. Exercises redraw the raster only then: an idle frame changes nothing, and so
    /// uploads nothing.
    pub fn invalidate(&mut self) {
        self.stale = true;
    }

    /// Call at the start of `render`: fits `raster` to the window ([`fit`](Self::fit)) and says
    /// whether the caller must redraw it from its scene, because the size changed or
    /// [`invalidate`](Self::invalidate) was called (it is `true` on the first frame).
    pub fn prepare(&mut self, screen: &Screen, raster: &mut Grafika) -> bool {
        let resized = self.fit(screen, raster);
        std::mem::take(&mut self.stale) || resized
    }

    /// The fragment under a window position (physical pixels, origin top-left, as in
    /// [`Input`](crate::input::Input)); outside the raster when the position is.
    pub fn fragment_at(&self, screen: &Screen, x: f64, y: f64) -> IVec2 {
        let (fx, fy) =
            fragment_from_window(x, y, screen.size().1, self.physical_fragment_px(screen));
        IVec2::new(fx, fy)
    }

    /// The button and the fragment of a mouse press (`None` for any other event): what a raster
    /// lab's clicks mean.
    pub fn pressed(&self, screen: &Screen, event: &Input) -> Option<(MouseButton, IVec2)> {
        match *event {
            Input::MousePress { button, x, y } => Some((button, self.fragment_at(screen, x, y))),
            _ => None,
        }
    }

    /// How many times the texture was sent to the GPU. Tests use it to check that a frame whose
    /// raster did not change uploads nothing.
    pub fn uploads(&self) -> u64 {
        self.uploads
    }

    /// Draws `raster` into the screen: re-sends the texture if `raster` changed since the last
    /// call, then draws the quad over the `width x height` fragments' physical pixels at
    /// the bottom-left, the area [`fragment_at`](Self::fragment_at) maps; the strip narrower than
    /// a fragment at the top or right stays black.
    pub fn draw(&mut self, screen: &Screen, raster: &Grafika) {
        self.upload(raster);
        let gl = &self.gl;
        screen.bind(gl);
        let fragment = self.physical_fragment_px(screen);
        let area = Viewport {
            x: 0,
            y: 0,
            width: pixels(raster.width(), fragment),
            height: pixels(raster.height(), fragment),
        };
        // SAFETY: draws with objects created in `new` on this context.
        unsafe {
            gl.clear_color(0.0, 0.0, 0.0, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT);
            if area.width == 0 || area.height == 0 {
                return;
            }
            area.apply(gl);
            self.shader.bind();
            self.shader.set_i32("raster", 0);
            gl.active_texture(glow::TEXTURE0);
            gl.bind_texture(glow::TEXTURE_2D, Some(self.texture));
            gl.bind_vertex_array(Some(self.vao));
            gl.draw_arrays(glow::TRIANGLE_STRIP, 0, 4);
            gl.bind_vertex_array(None);
            gl.bind_texture(glow::TEXTURE_2D, None);
        }
        screen.bind(gl);
    }

    fn upload(&mut self, raster: &Grafika) {
        if raster.generation() == self.uploaded_generation {
            return;
        }
        let size = (raster.width(), raster.height());
        let (w, h) = (size.0 as i32, size.1 as i32);
        let gl = &self.gl;
        // SAFETY: the texture is ours; `as_bytes` holds exactly w * h RGBA8 texels, bottom row
        // first as GL expects, and RGBA8 rows are always 4-byte aligned (GL's default unpacking).
        unsafe {
            gl.bind_texture(glow::TEXTURE_2D, Some(self.texture));
            let pixels = glow::PixelUnpackData::Slice(Some(raster.as_bytes()));
            if size != self.texture_size {
                // A new size needs new storage; every other change reuses it.
                if w > 0 && h > 0 {
                    let format = glow::RGBA8 as i32;
                    gl.tex_image_2d(
                        glow::TEXTURE_2D,
                        0,
                        format,
                        w,
                        h,
                        0,
                        glow::RGBA,
                        glow::UNSIGNED_BYTE,
                        pixels,
                    );
                }
                self.texture_size = size;
            } else if w > 0 && h > 0 {
                gl.tex_sub_image_2d(
                    glow::TEXTURE_2D,
                    0,
                    0,
                    0,
                    w,
                    h,
                    glow::RGBA,
                    glow::UNSIGNED_BYTE,
                    pixels,
                );
            }
            gl.bind_texture(glow::TEXTURE_2D, None);
        }
        self.uploaded_generation = raster.generation();
        self.uploads += 1;
    }
}

impl Drop for RasterView {
    fn drop(&mut self) {
        // SAFETY: the objects belong to this context and are not used afterwards.
        unsafe {
            self.gl.delete_vertex_array(self.vao);
            self.gl.delete_texture(self.texture);
        }
    }
}

/// `fragments * fragment_px` as a GL size, saturating instead of overflowing.
fn pixels(fragments: u32, fragment_px: u32) -> i32 {
    i32::try_from(fragments.saturating_mul(fragment_px)).unwrap_or(i32::MAX)
}

/// The window pixel (physical, origin top-left, as mouse events and screenshots count) at the
/// centre of a fragment of a raster shown by a [`RasterView`]: the inverse of
/// [`RasterView::fragment_at`]. Scripts click there and tests read the screenshot there.
/// Coordinates left of or below the window saturate at 0.
pub fn fragment_centre_in_window(
    fragment: IVec2,
    window_height_px: u32,
    fragment_px: u32,
) -> (u32, u32) {
    let f = i64::from(fragment_px.max(1));
    let x = i64::from(fragment.x) * f + f / 2;
    let row_from_bottom = i64::from(fragment.y) * f + f / 2;
    let y = i64::from(window_height_px) - 1 - row_from_bottom;
    let clamp = |v: i64| v.clamp(0, i64::from(u32::MAX)) as u32;
    (clamp(x), clamp(y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fragment_centres_map_back_to_their_fragment() {
        for (h, f) in [(970, 10), (600, 10), (301, 7), (5, 1)] {
            for fragment in [
                IVec2::new(0, 0),
                IVec2::new(3, 0),
                IVec2::new(0, 2),
                IVec2::new(4, 4),
            ] {
                let (x, y) = fragment_centre_in_window(fragment, h, f);
                let back = fragment_from_window(f64::from(x), f64::from(y), h, f);
                assert_eq!(IVec2::new(back.0, back.1), fragment, "h {h}, f {f}");
            }
        }
        assert_eq!(
            fragment_centre_in_window(IVec2::new(0, 0), 970, 10),
            (5, 964)
        );
        assert_eq!(
            fragment_centre_in_window(IVec2::new(-3, 200), 970, 10),
            (0, 0)
        );
    }
}
