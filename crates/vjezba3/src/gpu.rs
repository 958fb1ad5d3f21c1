//! The GPU copy of the drawing: buffers re-sent only when the drawing changes, and the draw calls.
//!
//! The vertex buffers hold one slot more than there are clicks: the last slot is the mouse
//! pointer, the third vertex of the rubber-band triangle, rewritten alone with `glBufferSubData`.
//! The element buffer holds, one after the other: the triangle indices (`GL_TRIANGLES`), the strip
//! indices (`GL_TRIANGLE_STRIP`) and the rubber-band triangle (the last two clicks and the pointer).

use std::rc::Rc;

use anyhow::Context as _;
use irg_core::gl::{GlError, GlObject};
use irg_core::glam::{Vec2, Vec3};
use irg_core::glow::{self, HasContext};

use crate::drawing::Drawing;

/// How the triangles are drawn (key S cycles).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DrawMode {
    /// `glDrawElements` + `GL_TRIANGLES`: what the lab asks for.
    Triangles,
    /// Extra: `glDrawElements` + `GL_TRIANGLE_STRIP`.
    ElementStrip,
    /// Extra: `glDrawArrays` + `GL_TRIANGLE_STRIP`.
    ArrayStrip,
}

impl DrawMode {
    /// The next mode of the cycle.
    pub fn next(self) -> DrawMode {
        match self {
            DrawMode::Triangles => DrawMode::ElementStrip,
            DrawMode::ElementStrip => DrawMode::ArrayStrip,
            DrawMode::ArrayStrip => DrawMode::Triangles,
        }
    }

    /// The GL calls this mode makes.
    pub fn describe(self) -> &'static str {
        match self {
            DrawMode::Triangles => "glDrawElements + GL_TRIANGLES",
            DrawMode::ElementStrip => "glDrawElements + GL_TRIANGLE_STRIP",
            DrawMode::ArrayStrip => "glDrawArrays + GL_TRIANGLE_STRIP",
        }
    }
}

/// One draw call of the triangles as it was made: what `glDrawElements` / `glDrawArrays` got.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DrawCall {
    /// `glDrawElements` (`true`) or `glDrawArrays` (`false`).
    pub elements: bool,
    /// The primitive, `glow::TRIANGLES` or `glow::TRIANGLE_STRIP`.
    pub primitive: u32,
    /// How many indices (or, for `glDrawArrays`, vertices) it takes.
    pub count: i32,
    /// Byte offset into the element buffer, or the first vertex for `glDrawArrays`.
    pub offset: i32,
}

const VEC2_BYTES: usize = std::mem::size_of::<Vec2>();
const INDEX_BYTES: usize = std::mem::size_of::<u32>();

/// GL objects of the exercise and counters of what was sent to them.
pub struct Gpu {
    gl: Rc<glow::Context>,
    vao: glow::VertexArray,
    positions: glow::Buffer,
    colors: glow::Buffer,
    elements: glow::Buffer,
    square_vao: glow::VertexArray,
    square_vbo: glow::Buffer,
    /// Clicks in the buffers now (the pointer slot comes after them).
    vertices: usize,
    uploads: u32,
    pointer_uploads: u32,
    last_draw: Option<DrawCall>,
    last_square_draw: Option<DrawCall>,
}

impl Gpu {
    /// Creates the VAOs and buffers; the drawing's buffers stay empty until [`Gpu::upload`].
    pub fn new(gl: &Rc<glow::Context>) -> anyhow::Result<Gpu> {
        // SAFETY: objects are created on the current context and configured before any draw.
        unsafe {
            let vao = gl
                .create_vertex_array()
                .map_err(GlError::creating(GlObject::VertexArray))?;
            gl.bind_vertex_array(Some(vao));
            // BEGIN SOLUTION
            // task: the VAO of the clicked triangles: a VBO of positions (attribute 0, vec2) and one of colours (attribute 1, vec3), as in example 3 of primjer-opengl (lab 3, 3.2)
            // starter: let positions = gl
            // starter:     .create_buffer()
            // starter:     .map_err(GlError::creating(GlObject::Buffer))?;
            // starter: let colors = gl
            // starter:     .create_buffer()
            // starter:     .map_err(GlError::creating(GlObject::Buffer))?;
            let positions = gl
                .create_buffer()
                .map_err(GlError::creating(GlObject::Buffer))?;
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(positions));
            gl.enable_vertex_attrib_array(0);
            gl.vertex_attrib_pointer_f32(0, 2, glow::FLOAT, false, VEC2_BYTES as i32, 0);
            let colors = gl
                .create_buffer()
                .map_err(GlError::creating(GlObject::Buffer))?;
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(colors));
            gl.enable_vertex_attrib_array(1);
            gl.vertex_attrib_pointer_f32(
                1,
                3,
                glow::FLOAT,
                false,
                std::mem::size_of::<Vec3>() as i32,
                0,
            );
            // END SOLUTION
            // The element buffer binding is VAO state: bind it while the VAO is bound.
            let elements = gl
                .create_buffer()
                .map_err(GlError::creating(GlObject::Buffer))?;
            gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(elements));

            let square_vao = gl
                .create_vertex_array()
                .map_err(GlError::creating(GlObject::VertexArray))?;
            gl.bind_vertex_array(Some(square_vao));
            let square_vbo = gl
                .create_buffer()
                .map_err(GlError::creating(GlObject::Buffer))?;
            // BEGIN SOLUTION
            // task: the colour square's vertices: two triangles of the unit square in a VBO, attribute 0 (lab 3, 3.2, as in example 1 of primjer-opengl)
            /// Two triangles covering the unit square, for the colour square (`glDrawArrays`).
            const UNIT_SQUARE: [f32; 12] =
                [0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0];
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(square_vbo));
            gl.buffer_data_u8_slice(
                glow::ARRAY_BUFFER,
                irg_core::gl::as_bytes(&UNIT_SQUARE),
                glow::STATIC_DRAW,
            );
            gl.enable_vertex_attrib_array(0);
            gl.vertex_attrib_pointer_f32(0, 2, glow::FLOAT, false, 2 * 4, 0);
            // END SOLUTION
            gl.bind_vertex_array(None);
            Ok::<_, anyhow::Error>(Gpu {
                gl: Rc::clone(gl),
                vao,
                positions,
                colors,
                elements,
                square_vao,
                square_vbo,
                vertices: 0,
                uploads: 0,
                pointer_uploads: 0,
                last_draw: None,
                last_square_draw: None,
            })
        }
        .context("creating the buffers of vjezba3")
    }

    /// How many times the drawing was sent with `glBufferData` (once per change, not per frame).
    pub fn uploads(&self) -> u32 {
        self.uploads
    }

    /// How many times the pointer vertex alone was rewritten with `glBufferSubData`.
    pub fn pointer_uploads(&self) -> u32 {
        self.pointer_uploads
    }

    /// The last draw call of [`Gpu::draw_triangles`]; `None` before the first, or when it had
    /// fewer than three vertices to draw.
    pub fn last_draw(&self) -> Option<DrawCall> {
        self.last_draw
    }

    /// Byte offset of the strip indices in the element buffer.
    fn strip_offset(&self) -> i32 {
        (3 * self.vertices.saturating_sub(2) * INDEX_BYTES) as i32
    }

    /// Sends the whole drawing (`glBufferData`), leaving room for the pointer vertex, which it
    /// then writes with [`Gpu::update_pointer`].
    pub fn upload(&mut self, drawing: &Drawing, pointer: Vec2, pointer_color: Vec3) {
        let n = drawing.len();
        let mut elements: Vec<u32> = drawing.indices().to_vec();
        // BEGIN SOLUTION
        // task: extra (0.3 points): the strip's indices after the triangles' in the element buffer, for glDrawElements with GL_TRIANGLE_STRIP (lab 3, extra tasks)
        // starter: let _ = &mut elements;
        elements.extend(drawing.strip_indices());
        // END SOLUTION
        // BEGIN SOLUTION
        // task: extra (0.5 points): the rubber-band triangle's indices at the end of the element buffer: the last two clicks and the pointer's slot n (lab 3, extra tasks)
        // starter: let _ = &mut elements;
        if n >= 2 {
            elements.extend_from_slice(&[n as u32 - 2, n as u32 - 1, n as u32]);
        }
        // END SOLUTION
        // BEGIN SOLUTION
        // task: send the drawing to the GPU with glBufferData: positions and colours (with room for one more vertex, the pointer) and the element buffer (lab 3, 3.2 and 3.3)
        // starter: missing!();
        // starter: let _ = (n, elements, pointer, pointer_color);
        let gl = &self.gl;
        // SAFETY: buffers of this context; sizes match the slices written into them.
        unsafe {
            gl.bind_vertex_array(Some(self.vao));
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(self.positions));
            gl.buffer_data_size(
                glow::ARRAY_BUFFER,
                ((n + 1) * VEC2_BYTES) as i32,
                glow::DYNAMIC_DRAW,
            );
            gl.buffer_sub_data_u8_slice(
                glow::ARRAY_BUFFER,
                0,
                irg_core::gl::as_bytes(drawing.positions()),
            );
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(self.colors));
            gl.buffer_data_size(
                glow::ARRAY_BUFFER,
                ((n + 1) * std::mem::size_of::<Vec3>()) as i32,
                glow::DYNAMIC_DRAW,
            );
            gl.buffer_sub_data_u8_slice(
                glow::ARRAY_BUFFER,
                0,
                irg_core::gl::as_bytes(drawing.colors()),
            );
            gl.buffer_data_u8_slice(
                glow::ELEMENT_ARRAY_BUFFER,
                irg_core::gl::as_bytes(&elements),
                glow::DYNAMIC_DRAW,
            );
            gl.bind_vertex_array(None);
        }
        self.vertices = n;
        self.uploads += 1;
        self.update_pointer(pointer, pointer_color);
        // END SOLUTION
    }

    /// Rewrites only the pointer vertex (position and colour) with `glBufferSubData`.
    pub fn update_pointer(&mut self, pointer: Vec2, color: Vec3) {
        // BEGIN SOLUTION
        // task: extra (0.5 points): rewrite only the pointer's vertex, position and colour, with glBufferSubData (lab 3, extra tasks)
        // starter: missing!();
        // starter: let _ = (pointer, color);
        let gl = &self.gl;
        // SAFETY: the slot after the clicks exists since `upload` sized the buffers for it.
        unsafe {
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(self.positions));
            gl.buffer_sub_data_u8_slice(
                glow::ARRAY_BUFFER,
                (self.vertices * VEC2_BYTES) as i32,
                irg_core::gl::as_bytes(&[pointer]),
            );
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(self.colors));
            gl.buffer_sub_data_u8_slice(
                glow::ARRAY_BUFFER,
                (self.vertices * std::mem::size_of::<Vec3>()) as i32,
                irg_core::gl::as_bytes(&[color]),
            );
        }
        self.pointer_uploads += 1;
        // END SOLUTION
    }

    /// The draw call of [`DrawMode::Triangles`] for `n` clicked vertices (`n >= 3`).
    fn triangles_call(n: i32) -> DrawCall {
        // BEGIN SOLUTION
        // task: the draw call of the triangles: glDrawElements with GL_TRIANGLES over every index (lab 3, 3.2)
        // starter: missing!();
        // starter: let _ = n;
        // starter: DrawCall {
        // starter:     elements: true,
        // starter:     primitive: glow::TRIANGLES,
        // starter:     count: 0,
        // starter:     offset: 0,
        // starter: }
        DrawCall {
            elements: true,
            primitive: glow::TRIANGLES,
            count: 3 * (n - 2),
            offset: 0,
        }
        // END SOLUTION
    }

    /// The draw call of the strip modes for `n` clicked vertices (`n >= 3`).
    fn strip_call(&self, mode: DrawMode, n: i32) -> DrawCall {
        // BEGIN SOLUTION
        // task: extra (0.3 points): the strip draw calls: glDrawElements and glDrawArrays with GL_TRIANGLE_STRIP (lab 3, extra tasks)
        // starter: missing!();
        // starter: let _ = (mode, n);
        // starter: DrawCall {
        // starter:     elements: true,
        // starter:     primitive: glow::TRIANGLE_STRIP,
        // starter:     count: 0,
        // starter:     offset: 0,
        // starter: }
        if mode == DrawMode::ElementStrip {
            DrawCall {
                elements: true,
                primitive: glow::TRIANGLE_STRIP,
                count: n,
                offset: self.strip_offset(),
            }
        } else {
            DrawCall {
                elements: false,
                primitive: glow::TRIANGLE_STRIP,
                count: n,
                offset: 0,
            }
        }
        // END SOLUTION
    }

    /// Draws the triangles in `mode` with the bound program.
    pub fn draw_triangles(&mut self, mode: DrawMode) {
        let n = self.vertices as i32;
        self.last_draw = None;
        if n < 3 {
            return;
        }
        let call = match mode {
            DrawMode::Triangles => Self::triangles_call(n),
            DrawMode::ElementStrip | DrawMode::ArrayStrip => self.strip_call(mode, n),
        };
        let gl = &self.gl;
        // SAFETY: counts and offsets stay inside the buffers written by `upload`.
        unsafe {
            gl.bind_vertex_array(Some(self.vao));
            if call.elements {
                gl.draw_elements(call.primitive, call.count, glow::UNSIGNED_INT, call.offset);
            } else {
                gl.draw_arrays(call.primitive, call.offset, call.count);
            }
        }
        self.last_draw = Some(call);
    }

    /// Draws the rubber-band triangle (last two clicks and the pointer) with the bound program.
    pub fn draw_rubber_band(&self) {
        // BEGIN SOLUTION
        // task: extra (0.5 points): draw the rubber-band triangle from the last three elements (lab 3, extra tasks)
        // starter: missing!();
        if self.vertices < 2 {
            return;
        }
        // The rubber-band triangle comes after the strip indices.
        let offset = self.strip_offset() + (self.vertices * INDEX_BYTES) as i32;
        // SAFETY: the last three elements exist once there are two clicks.
        unsafe {
            self.gl.bind_vertex_array(Some(self.vao));
            self.gl
                .draw_elements(glow::TRIANGLES, 3, glow::UNSIGNED_INT, offset);
        }
        // END SOLUTION
    }

    /// Draws the clicks as a `GL_LINE_STRIP` (`glDrawArrays`) with the bound program.
    pub fn draw_line_strip(&self) {
        // BEGIN SOLUTION
        // task: extra (0.3 points): the lines through the clicks in order, glDrawArrays with GL_LINE_STRIP (lab 3, extra tasks)
        // starter: missing!();
        if self.vertices < 2 {
            return;
        }
        // SAFETY: the first `vertices` slots hold the clicks.
        unsafe {
            self.gl.bind_vertex_array(Some(self.vao));
            self.gl
                .draw_arrays(glow::LINE_STRIP, 0, self.vertices as i32);
        }
        // END SOLUTION
    }

    /// The draw call of the colour square: its six vertices (two triangles) in `square_vao`.
    fn square_call() -> Option<DrawCall> {
        // BEGIN SOLUTION
        // task: the draw call of the colour square: glDrawArrays with GL_TRIANGLES, its six vertices (lab 3, 3.2)
        // starter: missing!();
        // starter: None
        Some(DrawCall {
            elements: false,
            primitive: glow::TRIANGLES,
            count: 6,
            offset: 0,
        })
        // END SOLUTION
    }

    /// Draws the unit square with the bound program (its colour a uniform of that program), as
    /// [`Gpu::square_call`] says, and records the call ([`Gpu::last_square_draw`]).
    pub fn draw_square(&mut self) {
        self.last_square_draw = Self::square_call();
        let Some(call) = self.last_square_draw else {
            return;
        };
        // SAFETY: the square's VAO holds six vertices, written in `new`, and no element buffer,
        // so only `glDrawArrays` over those six can draw (anything else is a GL error, not UB).
        unsafe {
            self.gl.bind_vertex_array(Some(self.square_vao));
            if call.elements {
                self.gl
                    .draw_elements(call.primitive, call.count, glow::UNSIGNED_INT, call.offset);
            } else {
                self.gl
                    .draw_arrays(call.primitive, call.offset, call.count.clamp(0, 6));
            }
            self.gl.bind_vertex_array(None);
        }
    }

    /// The last draw call of [`Gpu::draw_square`]; `None` before the first.
    pub fn last_square_draw(&self) -> Option<DrawCall> {
        self.last_square_draw
    }

    /// The colour square's VAO (for tests: which attributes it feeds).
    pub fn square_vao(&self) -> glow::VertexArray {
        self.square_vao
    }

    /// Reads the element buffer back from the GPU (for tests: what is really there).
    pub fn read_elements(&self) -> Vec<u32> {
        let len = self.strip_offset() as usize / INDEX_BYTES
            + self.vertices
            + if self.vertices >= 2 { 3 } else { 0 };
        let mut bytes = vec![0u8; len * INDEX_BYTES];
        // SAFETY: reads exactly the bytes `upload` wrote.
        unsafe {
            self.gl.bind_vertex_array(Some(self.vao));
            self.gl
                .get_buffer_sub_data(glow::ELEMENT_ARRAY_BUFFER, 0, &mut bytes);
            self.gl.bind_vertex_array(None);
        }
        bytes
            .chunks_exact(INDEX_BYTES)
            .map(|c| u32::from_ne_bytes([c[0], c[1], c[2], c[3]]))
            .collect()
    }

    /// Reads the position buffer back from the GPU, pointer slot included (for tests).
    pub fn read_positions(&self) -> Vec<Vec2> {
        let mut bytes = vec![0u8; (self.vertices + 1) * VEC2_BYTES];
        // SAFETY: reads exactly the bytes `upload` sized.
        unsafe {
            self.gl
                .bind_buffer(glow::ARRAY_BUFFER, Some(self.positions));
            self.gl
                .get_buffer_sub_data(glow::ARRAY_BUFFER, 0, &mut bytes);
        }
        bytes
            .chunks_exact(VEC2_BYTES)
            .map(|c| {
                let f = |i: usize| f32::from_ne_bytes([c[i], c[i + 1], c[i + 2], c[i + 3]]);
                Vec2::new(f(0), f(4))
            })
            .collect()
    }
}

impl Drop for Gpu {
    fn drop(&mut self) {
        // SAFETY: the runner drops the exercise while its context is still current.
        unsafe {
            self.gl.delete_vertex_array(self.vao);
            self.gl.delete_vertex_array(self.square_vao);
            for b in [self.positions, self.colors, self.elements, self.square_vbo] {
                self.gl.delete_buffer(b);
            }
        }
    }
}
