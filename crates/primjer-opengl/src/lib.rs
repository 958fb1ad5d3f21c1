//! primjerOpenGL of the course template: five ways of getting triangles onto the screen, each in
//! its own viewport, plus the "Priprema" of lab 5 (figure 5.1): a tiling in which every viewport is
//! square, whatever the window's shape.

use anyhow::Context as _;
use irg_core::app::{Control, Ctx, Exercise, Input, Key};
use irg_core::gl::{as_bytes, GlError, GlObject, Shader, Viewport};
use irg_core::glam::{Mat4, Vec3};
use irg_core::glow::{self, HasContext};

/// The clear colour of the template.
pub const CLEAR: [f32; 3] = [0.15, 0.1, 0.1];
/// The colour uniform of panel 1.
pub const PANEL1_COLOR: [f32; 3] = [0.5, 1.0, 1.0];
/// Number of panels drawn.
pub const PANELS: usize = 5;

/// The template's layout: a 2 x 3 grid of w/3 x h/2 viewports filled top-left, top-middle,
/// top-right, bottom-left, bottom-middle; the sixth cell (bottom-right) stays empty.
pub fn grid_layout(width: u32, height: u32) -> [Viewport; PANELS] {
    let (w, h) = ((width / 3) as i32, (height / 2) as i32);
    let cell = |col: i32, row_from_top: i32| Viewport {
        x: col * w,
        y: (1 - row_from_top) * h,
        width: w,
        height: h,
    };
    [cell(0, 0), cell(1, 0), cell(2, 0), cell(0, 1), cell(1, 1)]
}

/// Lab 5's tiling: `n` square viewports (height / width equal for every one, so nothing is
/// stretched) in the rows x columns that make them largest for this window, centred, filled row by
/// row from the top-left.
pub fn square_tiling(n: usize, width: u32, height: u32) -> Vec<Viewport> {
    // BEGIN SOLUTION
    // task: tile the window with n viewports of one aspect ratio, as figure 5.1 shows (lab 5, 5.2 Priprema)
    // starter: missing!();
    // starter: let _ = n;
    // starter: grid_layout(width, height).to_vec()
    let n = n.max(1) as u32;
    let (cols, side) = (1..=n)
        .map(|cols| {
            let rows = n.div_ceil(cols);
            (cols, (width / cols).min(height / rows))
        })
        // Largest side; on a tie the fewer columns (max_by_key keeps the last maximum, so reverse).
        .rev()
        .max_by_key(|&(_, side)| side)
        .unwrap_or((1, width.min(height)));
    let rows = n.div_ceil(cols);
    let (x0, y0) = ((width - cols * side) / 2, (height - rows * side) / 2);
    (0..n)
        .map(|i| {
            let (col, row_from_top) = (i % cols, i / cols);
            Viewport {
                x: (x0 + col * side) as i32,
                y: (y0 + (rows - 1 - row_from_top) * side) as i32,
                width: side as i32,
                height: side as i32,
            }
        })
        .collect()
    // END SOLUTION
}

/// The 16 model matrices of panels 4a and 4b: translate(j + 0.25, i + 0.25, 0) * scale(0.25) for
/// i, j in {-1, -0.5, 0, 0.5}: a 4 x 4 grid of quarter-size copies filling the panel.
pub fn instance_matrices() -> [Mat4; 16] {
    let steps = [-1.0f32, -0.5, 0.0, 0.5];
    std::array::from_fn(|k| {
        let (i, j) = (steps[k / 4], steps[k % 4]);
        Mat4::from_translation(Vec3::new(j + 0.25, i + 0.25, 0.0))
            * Mat4::from_scale(Vec3::splat(0.25))
    })
}

/// Vertices of panel 3 (and 4): a big triangle split into four around an inner one.
const POSITIONS_3: [f32; 18] = [
    -1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 0.0, 1.0, 0.0, -0.4, -0.1, 0.0, 0.4, -0.1, 0.0, 0.0, -0.9, 0.0,
];
/// Red, green, blue, cyan, magenta, yellow.
const COLORS_3: [f32; 18] = [
    1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 1.0, 0.0, 1.0, 1.0, 1.0, 0.0,
];
const INDICES_3: [u32; 12] = [0, 5, 3, 3, 5, 4, 5, 1, 4, 3, 4, 2];

/// The example's GL objects and the layout switch.
pub struct PrimjerOpenGl {
    uniform_color: Shader,
    vertex_color: Shader,
    uniform_matrix: Shader,
    instanced: Shader,
    vao_triangle: glow::VertexArray,
    vao_interleaved: glow::VertexArray,
    vao_indexed: glow::VertexArray,
    vao_instanced: glow::VertexArray,
    /// Whether lab 5's square tiling is on (key T).
    pub tiled: bool,
}

impl PrimjerOpenGl {
    /// The viewports of the five panels for a drawable of this size, in the current layout.
    pub fn viewports(&self, (w, h): (u32, u32)) -> Vec<Viewport> {
        if self.tiled {
            square_tiling(PANELS, w, h)
        } else {
            grid_layout(w, h).to_vec()
        }
    }
}

/// Creates a buffer, fills it once (STATIC_DRAW: the data never changes) and leaves it bound.
unsafe fn static_buffer(
    gl: &glow::Context,
    target: u32,
    bytes: &[u8],
) -> anyhow::Result<glow::Buffer> {
    let buffer = gl
        .create_buffer()
        .map_err(GlError::creating(GlObject::Buffer))?;
    gl.bind_buffer(target, Some(buffer));
    gl.buffer_data_u8_slice(target, bytes, glow::STATIC_DRAW);
    Ok(buffer)
}

/// Attribute `index` of `size` floats with the given stride and offset (both in floats).
unsafe fn float_attribute(gl: &glow::Context, index: u32, size: i32, stride: i32, offset: i32) {
    gl.enable_vertex_attrib_array(index);
    gl.vertex_attrib_pointer_f32(index, size, glow::FLOAT, false, stride * 4, offset * 4);
}

impl Exercise for PrimjerOpenGl {
    const TITLE: &'static str = "primjer-opengl";
    const SIZE: (u32, u32) = (900, 600);
    const CONTROLS: &'static [Control] = &[Control {
        keys: "T",
        action: "switch between the template's 2 x 3 grid and lab 5's square tiling",
    }];

    fn new(ctx: &mut Ctx) -> anyhow::Result<Self> {
        let uniform_color = ctx.load_shader(&[
            "primjer-opengl/uniform_color.vert",
            "primjer-opengl/uniform_color.frag",
        ])?;
        let vertex_color = ctx.load_shader(&[
            "primjer-opengl/vertex_color.vert",
            "primjer-opengl/vertex_color.frag",
        ])?;
        let uniform_matrix = ctx.load_shader(&[
            "primjer-opengl/uniform_matrix.vert",
            "primjer-opengl/vertex_color.frag",
        ])?;
        let instanced = ctx.load_shader(&[
            "primjer-opengl/instanced.vert",
            "primjer-opengl/vertex_color.frag",
        ])?;
        let gl = ctx.gl();
        // SAFETY: every object is created on the current context and configured before use.
        unsafe {
            // Panel 1: positions only.
            let vao_triangle = gl
                .create_vertex_array()
                .map_err(GlError::creating(GlObject::VertexArray))?;
            gl.bind_vertex_array(Some(vao_triangle));
            let triangle: [f32; 9] = [-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 0.0, 1.0, 0.0];
            static_buffer(gl, glow::ARRAY_BUFFER, as_bytes(&triangle))?;
            float_attribute(gl, 0, 3, 3, 0);

            // Panel 2: one interleaved buffer, x y z r g b per vertex.
            let vao_interleaved = gl
                .create_vertex_array()
                .map_err(GlError::creating(GlObject::VertexArray))?;
            gl.bind_vertex_array(Some(vao_interleaved));
            #[rustfmt::skip]
            let interleaved: [f32; 18] = [
                -1.0, -1.0, 0.0,   1.0, 0.0, 0.0,
                 1.0, -1.0, 0.0,   0.0, 1.0, 0.0,
                 0.0,  1.0, 0.0,   0.0, 0.0, 1.0,
            ];
            static_buffer(gl, glow::ARRAY_BUFFER, as_bytes(&interleaved))?;
            float_attribute(gl, 0, 3, 6, 0);
            float_attribute(gl, 1, 3, 6, 3);

            // Panel 3: separate position and colour buffers plus an index buffer. The EBO binding
            // is part of the VAO's state, so it is bound while the VAO is.
            let vao_indexed = gl
                .create_vertex_array()
                .map_err(GlError::creating(GlObject::VertexArray))?;
            gl.bind_vertex_array(Some(vao_indexed));
            let positions = static_buffer(gl, glow::ARRAY_BUFFER, as_bytes(&POSITIONS_3))?;
            float_attribute(gl, 0, 3, 3, 0);
            let colors = static_buffer(gl, glow::ARRAY_BUFFER, as_bytes(&COLORS_3))?;
            float_attribute(gl, 1, 3, 3, 0);
            let indices = static_buffer(gl, glow::ELEMENT_ARRAY_BUFFER, as_bytes(&INDICES_3))?;

            // Panel 4b: the same vertex data plus a per-instance mat4 in locations 2..5.
            let vao_instanced = gl
                .create_vertex_array()
                .map_err(GlError::creating(GlObject::VertexArray))?;
            gl.bind_vertex_array(Some(vao_instanced));
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(positions));
            float_attribute(gl, 0, 3, 3, 0);
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(colors));
            float_attribute(gl, 1, 3, 3, 0);
            gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(indices));
            static_buffer(gl, glow::ARRAY_BUFFER, as_bytes(&instance_matrices()))?;
            for column in 0..4 {
                let location = 2 + column;
                float_attribute(gl, location, 4, 16, 4 * column as i32);
                gl.vertex_attrib_divisor(location, 1);
            }
            gl.bind_vertex_array(None);

            Ok::<_, anyhow::Error>(PrimjerOpenGl {
                uniform_color,
                vertex_color,
                uniform_matrix,
                instanced,
                vao_triangle,
                vao_interleaved,
                vao_indexed,
                vao_instanced,
                tiled: false,
            })
        }
        .context("creating the buffers of primjer-opengl")
    }

    fn input(&mut self, ctx: &mut Ctx, event: &Input) {
        if *event == Input::KeyPress(Key::Char('t')) {
            self.tiled = !self.tiled;
            ctx.say(format!(
                "layout: {}",
                if self.tiled {
                    "square tiling (lab 5)"
                } else {
                    "2 x 3 grid"
                }
            ));
        }
    }

    fn render(&mut self, ctx: &mut Ctx) {
        let gl = ctx.gl();
        let panels = self.viewports(ctx.size());
        // SAFETY: draws with objects created in `new` on this context.
        unsafe {
            gl.clear_color(CLEAR[0], CLEAR[1], CLEAR[2], 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);

            panels[0].apply(gl);
            self.uniform_color.bind();
            self.uniform_color
                .set_vec3("u_color", Vec3::from(PANEL1_COLOR));
            gl.bind_vertex_array(Some(self.vao_triangle));
            gl.draw_arrays(glow::TRIANGLES, 0, 3);

            panels[1].apply(gl);
            self.vertex_color.bind();
            gl.bind_vertex_array(Some(self.vao_interleaved));
            gl.draw_arrays(glow::TRIANGLES, 0, 3);

            panels[2].apply(gl);
            gl.bind_vertex_array(Some(self.vao_indexed));
            gl.draw_elements(
                glow::TRIANGLES,
                INDICES_3.len() as i32,
                glow::UNSIGNED_INT,
                0,
            );

            panels[3].apply(gl);
            self.uniform_matrix.bind();
            gl.bind_vertex_array(Some(self.vao_indexed));
            for m in instance_matrices() {
                self.uniform_matrix.set_mat4("u_model", &m);
                gl.draw_elements(
                    glow::TRIANGLES,
                    INDICES_3.len() as i32,
                    glow::UNSIGNED_INT,
                    0,
                );
            }

            panels[4].apply(gl);
            self.instanced.bind();
            gl.bind_vertex_array(Some(self.vao_instanced));
            gl.draw_elements_instanced(
                glow::TRIANGLES,
                INDICES_3.len() as i32,
                glow::UNSIGNED_INT,
                0,
                16,
            );
            gl.bind_vertex_array(None);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_t_says_which_layout_is_shown() {
        let Some(mut run) = irg_core::testing::run::<PrimjerOpenGl>(Some((900, 600)), "key t")
        else {
            return;
        };
        assert_eq!(run.console(), ["layout: square tiling (lab 5)"]);
        run.script("key t");
        assert_eq!(run.console().last().unwrap(), "layout: 2 x 3 grid");
    }

    #[test]
    fn grid_leaves_the_bottom_right_cell_empty() {
        let g = grid_layout(900, 600);
        assert_eq!(
            g[0],
            Viewport {
                x: 0,
                y: 300,
                width: 300,
                height: 300
            }
        );
        assert_eq!(
            g[2],
            Viewport {
                x: 600,
                y: 300,
                width: 300,
                height: 300
            }
        );
        assert_eq!(
            g[4],
            Viewport {
                x: 300,
                y: 0,
                width: 300,
                height: 300
            }
        );
        assert!(g.iter().all(|v| !(v.x == 600 && v.y == 0)));
    }

    #[test]
    fn tiling_is_square_and_largest_for_the_window() {
        for (w, h) in [
            (900, 600),
            (600, 900),
            (1500, 300),
            (300, 1500),
            (1000, 1000),
            (37, 999),
            (1, 1),
        ] {
            let t = square_tiling(5, w, h);
            assert_eq!(t.len(), 5);
            let side = t[0].width;
            assert!(
                t.iter().all(|v| v.width == side && v.height == side),
                "{w}x{h}: {t:?}"
            );
            // Inside the window and not overlapping.
            for (i, a) in t.iter().enumerate() {
                assert!(
                    a.x >= 0 && a.y >= 0 && a.x + a.width <= w as i32 && a.y + a.height <= h as i32
                );
                for b in &t[i + 1..] {
                    let apart = a.x + a.width <= b.x
                        || b.x + b.width <= a.x
                        || a.y + a.height <= b.y
                        || b.y + b.height <= a.y;
                    assert!(apart || side == 0, "{a:?} overlaps {b:?}");
                }
            }
            // No other arrangement gives bigger squares.
            let best = (1..=5u32)
                .map(|c| (w / c).min(h / 5u32.div_ceil(c)))
                .max()
                .unwrap();
            assert_eq!(side as u32, best, "{w}x{h}");
        }
        // A wide window puts all five in one row, a tall one in one column.
        assert!(square_tiling(5, 1500, 300).iter().all(|v| v.y == 0));
        assert!(square_tiling(5, 300, 1500).iter().all(|v| v.x == 0));
    }

    #[test]
    fn instance_matrices_tile_the_panel() {
        let m = instance_matrices();
        let corner = m[0].transform_point3(Vec3::new(-1.0, -1.0, 0.0));
        assert!((corner - Vec3::new(-1.0, -1.0, 0.0)).length() < 1e-6);
        let corner = m[15].transform_point3(Vec3::new(1.0, 1.0, 0.0));
        assert!((corner - Vec3::new(1.0, 1.0, 0.0)).length() < 1e-6);
    }
}
