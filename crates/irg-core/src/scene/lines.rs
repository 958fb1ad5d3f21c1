//! Coloured lines on the GPU (axes, control polygons, curves), uploaded only when they change.
use std::rc::Rc;

use glam::Vec3;
use glow::HasContext;

use crate::gl::{as_bytes, GlError, GlObject};

/// Coloured line vertices on the GPU: coordinate axes, control polygons, curves. Interleaved
/// position + colour at attribute locations 0 and 1 (shaders/common/lines.vert). The buffer is
/// re-sent only by [`Lines::set`], never per frame.
pub struct Lines {
    gl: Rc<glow::Context>,
    vao: glow::VertexArray,
    vbo: glow::Buffer,
    count: usize,
    capacity: usize,
    uploads: u32,
}

impl Lines {
    /// An empty set of lines.
    pub fn new(gl: &Rc<glow::Context>) -> Result<Self, GlError> {
        // SAFETY: objects created and configured on the current context; the array is deleted
        // again when the buffer cannot be made.
        unsafe {
            let vao = gl
                .create_vertex_array()
                .map_err(GlError::creating(GlObject::VertexArray))?;
            let vbo = match gl.create_buffer() {
                Ok(vbo) => vbo,
                Err(reason) => {
                    gl.delete_vertex_array(vao);
                    return Err(GlError::creating(GlObject::Buffer)(reason));
                }
            };
            gl.bind_vertex_array(Some(vao));
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(vbo));
            gl.enable_vertex_attrib_array(0);
            gl.vertex_attrib_pointer_f32(0, 3, glow::FLOAT, false, 24, 0);
            gl.enable_vertex_attrib_array(1);
            gl.vertex_attrib_pointer_f32(1, 3, glow::FLOAT, false, 24, 12);
            gl.bind_vertex_array(None);
            Ok(Lines {
                gl: Rc::clone(gl),
                vao,
                vbo,
                count: 0,
                capacity: 0,
                uploads: 0,
            })
        }
    }

    /// The global coordinate axes from the origin, `length` long: x red, y green, z blue.
    pub fn axes(gl: &Rc<glow::Context>, length: f32) -> Result<Self, GlError> {
        let mut lines = Lines::new(gl)?;
        let (r, g, b) = (Vec3::X, Vec3::Y, Vec3::Z);
        lines.set(
            &[
                Vec3::ZERO,
                Vec3::X * length,
                Vec3::ZERO,
                Vec3::Y * length,
                Vec3::ZERO,
                Vec3::Z * length,
            ],
            &[r, r, g, g, b, b],
        );
        Ok(lines)
    }

    /// Replaces the vertices; `colors` gives one colour per point (the last one repeats when it is
    /// shorter, white when empty).
    pub fn set(&mut self, points: &[Vec3], colors: &[Vec3]) {
        let mut data = Vec::with_capacity(points.len() * 6);
        for (i, p) in points.iter().enumerate() {
            let c = colors
                .get(i)
                .or(colors.last())
                .copied()
                .unwrap_or(Vec3::ONE);
            data.extend_from_slice(&[p.x, p.y, p.z, c.x, c.y, c.z]);
        }
        // SAFETY: the VBO belongs to these lines; sub-data stays within the allocated size.
        unsafe {
            self.gl.bind_buffer(glow::ARRAY_BUFFER, Some(self.vbo));
            if points.len() > self.capacity {
                self.gl.buffer_data_u8_slice(
                    glow::ARRAY_BUFFER,
                    as_bytes(&data),
                    glow::DYNAMIC_DRAW,
                );
                self.capacity = points.len();
            } else {
                self.gl
                    .buffer_sub_data_u8_slice(glow::ARRAY_BUFFER, 0, as_bytes(&data));
            }
            self.gl.bind_buffer(glow::ARRAY_BUFFER, None);
        }
        self.count = points.len();
        self.uploads += 1;
    }

    /// Draws the vertices with `mode` (`glow::LINES`, `glow::LINE_STRIP`, `glow::POINTS`).
    pub fn draw(&self, mode: u32) {
        if self.count == 0 {
            return;
        }
        // SAFETY: `count` vertices are in the buffer.
        unsafe {
            self.gl.bind_vertex_array(Some(self.vao));
            self.gl.draw_arrays(mode, 0, self.count as i32);
        }
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether there is nothing to draw.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// How many times the buffer was sent.
    pub fn uploads(&self) -> u32 {
        self.uploads
    }
}

impl Drop for Lines {
    fn drop(&mut self) {
        // SAFETY: the objects belong to these lines.
        unsafe {
            self.gl.delete_vertex_array(self.vao);
            self.gl.delete_buffer(self.vbo);
        }
    }
}
