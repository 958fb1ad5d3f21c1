//! Shadow maps of lab 10: the depth texture a spotlight "sees" (pass 1) and the matrices that take
//! a world point into it (formula 10.1, V'1 = pIzvor * vIzvor * mObjekt * V).

use std::rc::Rc;

use glam::{Mat4, Vec3};
use glow::HasContext;

use crate::gl::{framebuffer_status_name, GlError, GlObject};

/// Why a shadow map could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ShadowMapError {
    /// A resolution of zero or above `GL_MAX_TEXTURE_SIZE`.
    #[error(
        "shadow map resolution {resolution} is not in 1..={max}; choose a smaller power of two"
    )]
    Resolution {
        /// What was asked for.
        resolution: u32,
        /// `GL_MAX_TEXTURE_SIZE` of this driver.
        max: u32,
    },
    /// GL refused to create the texture or the framebuffer.
    #[error(transparent)]
    Gl(#[from] GlError),
    /// `glCheckFramebufferStatus` did not say complete.
    #[error(
        "the shadow map framebuffer is incomplete ({}, 0x{status:04X}); the driver may not render into DEPTH_COMPONENT24 textures",
        framebuffer_status_name(*.status)
    )]
    Incomplete {
        /// What `glCheckFramebufferStatus` returned.
        status: u32,
    },
}

/// A depth texture attached to its own framebuffer: pass 1 of lab 10 renders the scene from the
/// light into it, pass 2 samples it to decide whether a fragment is lit.
///
/// The framebuffer has no colour attachment (`glDrawBuffer(GL_NONE)`, `glReadBuffer(GL_NONE)`):
/// only the z-buffer is wanted. Filtering is `NEAREST` and the compare mode `NONE`, so the fragment
/// shader reads the stored depth itself, compares it (the lab's test) and, for PCF, averages the
/// comparisons of neighbouring texels; the same sampler shows the map on screen (figure 10.2b).
/// Outside the map the border depth is 1 (the far plane), so nothing there counts as shadowed.
pub struct ShadowMap {
    gl: Rc<glow::Context>,
    fbo: glow::Framebuffer,
    depth: glow::Texture,
    resolution: u32,
}

impl std::fmt::Debug for ShadowMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ShadowMap")
            .field("depth", &self.depth)
            .field("resolution", &self.resolution)
            .finish()
    }
}

impl ShadowMap {
    /// A square depth map of `resolution` x `resolution` texels (a setting: 2048 looks crisp, tests
    /// use a few hundred). The texture and framebuffer bindings are restored afterwards.
    pub fn new(gl: &Rc<glow::Context>, resolution: u32) -> Result<Self, ShadowMapError> {
        // SAFETY: objects are created and configured on the current context; the previous
        // bindings are put back so the caller's state is untouched.
        unsafe {
            let max = gl.get_parameter_i32(glow::MAX_TEXTURE_SIZE).max(1) as u32;
            if resolution == 0 || resolution > max {
                return Err(ShadowMapError::Resolution { resolution, max });
            }
            let previous_texture = gl.get_parameter_texture(glow::TEXTURE_BINDING_2D);
            let previous_fbo = gl.get_parameter_framebuffer(glow::FRAMEBUFFER_BINDING);
            let depth = gl
                .create_texture()
                .map_err(GlError::creating(GlObject::Texture))?;
            gl.bind_texture(glow::TEXTURE_2D, Some(depth));
            let size = resolution as i32;
            gl.tex_image_2d(
                glow::TEXTURE_2D,
                0,
                glow::DEPTH_COMPONENT24 as i32,
                size,
                size,
                0,
                glow::DEPTH_COMPONENT,
                glow::UNSIGNED_INT,
                glow::PixelUnpackData::Slice(None),
            );
            for (name, value) in [
                (glow::TEXTURE_MIN_FILTER, glow::NEAREST),
                (glow::TEXTURE_MAG_FILTER, glow::NEAREST),
                (glow::TEXTURE_WRAP_S, glow::CLAMP_TO_BORDER),
                (glow::TEXTURE_WRAP_T, glow::CLAMP_TO_BORDER),
                (glow::TEXTURE_COMPARE_MODE, glow::NONE),
            ] {
                gl.tex_parameter_i32(glow::TEXTURE_2D, name, value as i32);
            }
            gl.tex_parameter_f32_slice(glow::TEXTURE_2D, glow::TEXTURE_BORDER_COLOR, &[1.0; 4]);
            gl.bind_texture(glow::TEXTURE_2D, previous_texture);

            let fbo = match gl.create_framebuffer() {
                Ok(fbo) => fbo,
                Err(reason) => {
                    gl.delete_texture(depth);
                    return Err(GlError::creating(GlObject::Framebuffer)(reason).into());
                }
            };
            // From here on Drop cleans up both objects on an early return.
            let map = ShadowMap {
                gl: Rc::clone(gl),
                fbo,
                depth,
                resolution,
            };
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(fbo));
            gl.framebuffer_texture_2d(
                glow::FRAMEBUFFER,
                glow::DEPTH_ATTACHMENT,
                glow::TEXTURE_2D,
                Some(depth),
                0,
            );
            gl.draw_buffer(glow::NONE);
            gl.read_buffer(glow::NONE);
            let status = gl.check_framebuffer_status(glow::FRAMEBUFFER);
            gl.bind_framebuffer(glow::FRAMEBUFFER, previous_fbo);
            if status != glow::FRAMEBUFFER_COMPLETE {
                return Err(ShadowMapError::Incomplete { status });
            }
            Ok(map)
        }
    }

    /// Width and height in texels.
    pub fn resolution(&self) -> u32 {
        self.resolution
    }

    /// Starts pass 1: binds the map's framebuffer, sets the viewport to the whole map and clears
    /// the depth to 1. Afterwards the exercise calls `Ctx::bind_screen` for pass 2.
    pub fn begin(&self, gl: &glow::Context) {
        // SAFETY: binds this map's live framebuffer.
        unsafe {
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(self.fbo));
            gl.viewport(0, 0, self.resolution as i32, self.resolution as i32);
            gl.clear(glow::DEPTH_BUFFER_BIT);
        }
    }

    /// Binds the depth texture to texture unit `unit` (`glActiveTexture(GL_TEXTURE0 + unit)`); give
    /// every map its own unit, apart from the material's textures, and set the sampler to it.
    pub fn bind_depth(&self, unit: u32) {
        // SAFETY: binds a live texture of this context.
        unsafe {
            self.gl.active_texture(glow::TEXTURE0 + unit);
            self.gl.bind_texture(glow::TEXTURE_2D, Some(self.depth));
        }
    }

    /// The depth texture, for calls this wrapper does not offer (hardware compare mode).
    pub fn depth_texture(&self) -> glow::Texture {
        self.depth
    }
}

impl Drop for ShadowMap {
    fn drop(&mut self) {
        // SAFETY: the objects belong to this map and are not used after it.
        unsafe {
            self.gl.delete_framebuffer(self.fbo);
            self.gl.delete_texture(self.depth);
        }
    }
}

/// Where a spotlight is, where it points and how wide its cone is: everything its shadow map's
/// view and projection matrices (pIzvor, vIzvor of formula 10.1) depend on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpotlightView {
    /// Position of the light.
    pub position: Vec3,
    /// Direction of the cone's axis (need not be normalised).
    pub direction: Vec3,
    /// Half the opening angle of the cone, radians (0 < cutoff < pi/2).
    pub cutoff: f32,
    /// Near plane of the light's frustum: the depth map's precision is spent between near and far,
    /// so near as large as the scene allows.
    pub near: f32,
    /// Far plane of the light's frustum.
    pub far: f32,
}

impl SpotlightView {
    /// The axis, normalised (-y when `direction` is zero).
    pub fn axis(&self) -> Vec3 {
        self.direction.try_normalize().unwrap_or(Vec3::NEG_Y)
    }

    /// vIzvor: the view matrix of a camera at the light looking along the axis. The up vector is
    /// world y unless the light points (nearly) straight up or down, where y is degenerate.
    pub fn view_matrix(&self) -> Mat4 {
        let axis = self.axis();
        let up = if axis.y.abs() > 0.99 {
            Vec3::Z
        } else {
            Vec3::Y
        };
        Mat4::look_at_rh(self.position, self.position + axis, up)
    }

    /// pIzvor: a square perspective whose field of view is the whole cone (2 * cutoff), so every
    /// lit point lands inside the map.
    pub fn projection_matrix(&self) -> Mat4 {
        let fov = (2.0 * self.cutoff).clamp(1e-3, std::f32::consts::PI - 1e-3);
        Mat4::perspective_rh_gl(fov, 1.0, self.near, self.far)
    }

    /// pIzvor * vIzvor: a world point to the light's clip space (V'1 without the model matrix).
    pub fn clip_matrix(&self) -> Mat4 {
        self.projection_matrix() * self.view_matrix()
    }

    /// Whether a world point lies inside the cone (the lab lights points outside with ambient only).
    pub fn in_cone(&self, point: Vec3) -> bool {
        let to_point = (point - self.position).normalize_or_zero();
        to_point.dot(self.axis()) >= self.cutoff.cos()
    }

    /// The window-space depth in [0, 1] a perspective depth buffer stores for a point at view
    /// distance `z` (along the axis) — the inverse of what the fragment shader linearises for
    /// figure 10.2b.
    pub fn stored_depth(&self, z: f32) -> f32 {
        let (n, f) = (self.near, self.far);
        let ndc = (f + n) / (f - n) - 2.0 * f * n / ((f - n) * z);
        0.5 * ndc + 0.5
    }

    /// The view distance along the axis of a stored depth in [0, 1] (linearisation).
    pub fn linear_depth(&self, depth: f32) -> f32 {
        let (n, f) = (self.near, self.far);
        let ndc = 2.0 * depth - 1.0;
        2.0 * n * f / (f + n - ndc * (f - n))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spot() -> SpotlightView {
        SpotlightView {
            position: Vec3::new(1.0, 6.0, 2.0),
            direction: Vec3::new(-1.0, -6.0, -2.0),
            cutoff: 0.5,
            near: 0.5,
            far: 30.0,
        }
    }

    #[test]
    fn the_axis_maps_to_the_centre_of_the_map() {
        let s = spot();
        let p = s.clip_matrix() * (s.position + s.axis() * 4.0).extend(1.0);
        let ndc = p.truncate() / p.w;
        assert!(ndc.x.abs() < 1e-5 && ndc.y.abs() < 1e-5, "{ndc}");
        assert!((0.5 * ndc.z + 0.5 - s.stored_depth(4.0)).abs() < 1e-5);
    }

    #[test]
    fn the_cone_edge_lies_inside_the_map() {
        let s = spot();
        // A point just inside the cone, tilted about the view's x axis.
        let view_inv = s.view_matrix().inverse();
        let dir_view = Vec3::new(0.0, (s.cutoff - 0.01).sin(), -(s.cutoff - 0.01).cos());
        let point = view_inv.transform_point3(dir_view * 5.0);
        assert!(s.in_cone(point));
        let p = s.clip_matrix() * point.extend(1.0);
        let ndc = p.truncate() / p.w;
        assert!(ndc.y < 1.0 && ndc.y > 0.9, "{ndc}");
        let outside = view_inv.transform_point3(Vec3::new(0.0, 0.6f32.sin(), -0.6f32.cos()) * 5.0);
        assert!(!s.in_cone(outside));
    }

    #[test]
    fn linearisation_inverts_the_stored_depth() {
        let s = spot();
        for z in [0.5, 1.0, 3.0, 17.0, 30.0] {
            assert!(
                (s.linear_depth(s.stored_depth(z)) - z).abs() < 1e-3 * z,
                "{z}"
            );
        }
        assert!(s.stored_depth(0.5).abs() < 1e-6 && (s.stored_depth(30.0) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn straight_down_has_a_valid_view() {
        let s = SpotlightView {
            direction: Vec3::NEG_Y,
            ..spot()
        };
        assert!(s.view_matrix().is_finite());
    }
}
