//! primjerOpenGL of the course template: five ways of getting triangles onto the screen, each in
//! its own viewport, plus the "Priprema" of lab 5 (figure 5.1): a tiling that fills the window, every
//! viewport with the same aspect ratio, whatever the window's shape.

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

/// Lab 5's tiling (5.2, "Priprema", figure 5.1): the `n` panels fill the whole window, no empty
/// place left, every viewport with the same aspect ratio.
///
/// The panels go in lines: all `n` in one line, or the template's two lines of ceil(n / 2) and
/// floor(n / 2) (three and two), the lines being rows or columns. Along a line of k panels each
/// gets 1 / k of it; across, each line's share is proportional to 1 / k, which is what makes every
/// viewport's ratio the same: (W / H) * sum(1 / k) for rows, (W / H) / sum(1 / k) for columns. Of
/// these four layouts the one whose ratio is closest to 1 is taken (the panels draw in NDC, so a
/// square viewport shows their triangles undistorted); on a tie the earlier of two rows, one row,
/// two columns, one column. Rows fill from the top-left, columns from the top. Boundaries are
/// rounded to whole pixels once, so the viewports cover every pixel exactly once and their ratios
/// agree up to that rounding.
pub fn tiling(n: usize, width: u32, height: u32) -> Vec<Viewport> {
    // BEGIN SOLUTION
    // task: tile the window with the n panels, no empty place, every viewport of one aspect ratio, as figure 5.1 shows (lab 5, 5.2 Priprema)
    // starter: missing!();
    // starter: let _ = n;
    // starter: grid_layout(width, height).to_vec()
    let n = n.max(1) as u32;
    let two = vec![n.div_ceil(2), n / 2];
    let one = vec![n];
    let window = f64::from(width.max(1)) / f64::from(height.max(1));
    let share = |lines: &[u32]| lines.iter().map(|&k| 1.0 / f64::from(k)).sum::<f64>();
    let layouts = [(true, &two), (true, &one), (false, &two), (false, &one)];
    let distortion = |&(rows, lines): &(bool, &Vec<u32>)| {
        // A line of zero panels (n = 1) is no layout.
        if lines.contains(&0) {
            return f64::INFINITY;
        }
        let ratio = if rows {
            window * share(lines)
        } else {
            window / share(lines)
        };
        ratio.ln().abs()
    };
    let mut best = layouts[0];
    for layout in layouts {
        if distortion(&layout) < distortion(&best) - 1e-9 {
            best = layout;
        }
    }
    let (rows, lines) = best;
    let (stacked, along) = if rows {
        (height, width)
    } else {
        (width, height)
    };
    let total = share(lines);
    let mut edge = 0.0;
    let mut out = Vec::new();
    for &k in lines {
        let start = (edge / total * f64::from(stacked)).round() as i32;
        edge += 1.0 / f64::from(k);
        let end = (edge / total * f64::from(stacked)).round() as i32;
        for j in 0..k {
            let from = (u64::from(along) * u64::from(j) / u64::from(k)) as i32;
            let to = (u64::from(along) * u64::from(j + 1) / u64::from(k)) as i32;
            // Lines and panels are counted from the top; GL's y from the bottom.
            out.push(if rows {
                Viewport {
                    x: from,
                    y: height as i32 - end,
                    width: to - from,
                    height: end - start,
                }
            } else {
                Viewport {
                    x: start,
                    y: height as i32 - to,
                    width: end - start,
                    height: to - from,
                }
            });
        }
    }
    out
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
    /// Whether lab 5's tiling is on (key T).
    pub tiled: bool,
}

impl PrimjerOpenGl {
    /// The viewports of the five panels for a drawable of this size, in the current layout.
    pub fn viewports(&self, (w, h): (u32, u32)) -> Vec<Viewport> {
        if self.tiled {
            tiling(PANELS, w, h)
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
        action: "switch between the template's 2 x 3 grid and lab 5's tiling (no empty place, one aspect ratio)",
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
                    "tiling, every viewport of one aspect ratio (lab 5)"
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
        assert_eq!(
            run.console(),
            ["layout: tiling, every viewport of one aspect ratio (lab 5)"]
        );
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

    fn vp(x: i32, y: i32, width: i32, height: i32) -> Viewport {
        Viewport {
            x,
            y,
            width,
            height,
        }
    }

    /// The tilings worked out by hand: at the program's 900 x 600 the template's two rows, three
    /// panels of 300 x 240 over two of 450 x 360 (all 5:4); a tall window the same in columns; a
    /// very wide or tall one a single line of squares; a square window two rows (the tie with two
    /// columns goes to rows).
    #[test]
    fn tiling_of_known_windows() {
        assert_eq!(
            tiling(5, 900, 600),
            [
                vp(0, 360, 300, 240),
                vp(300, 360, 300, 240),
                vp(600, 360, 300, 240),
                vp(0, 0, 450, 360),
                vp(450, 0, 450, 360),
            ]
        );
        assert_eq!(
            tiling(5, 600, 900),
            [
                vp(0, 600, 240, 300),
                vp(0, 300, 240, 300),
                vp(0, 0, 240, 300),
                vp(240, 450, 360, 450),
                vp(240, 0, 360, 450),
            ]
        );
        assert_eq!(
            tiling(5, 1500, 300),
            (0..5).map(|i| vp(300 * i, 0, 300, 300)).collect::<Vec<_>>()
        );
        assert_eq!(
            tiling(5, 300, 1500),
            (0..5)
                .map(|i| vp(0, 1200 - 300 * i, 300, 300))
                .collect::<Vec<_>>()
        );
        assert_eq!(
            tiling(5, 1000, 1000),
            [
                vp(0, 600, 333, 400),
                vp(333, 600, 333, 400),
                vp(666, 600, 334, 400),
                vp(0, 0, 500, 600),
                vp(500, 0, 500, 600),
            ]
        );
    }

    /// For any window: five viewports that cover every pixel exactly once (no empty place, no
    /// overlap), one aspect ratio up to the rounding to whole pixels, and of the four layouts
    /// (two rows, one row, two columns, one column) the one closest to square.
    #[test]
    fn tiling_fills_any_window_with_one_aspect_ratio() {
        for (w, h) in [
            (900, 600),
            (600, 900),
            (640, 240),
            (1200, 300),
            (300, 1500),
            (1000, 1000),
            (37, 999),
            (999, 37),
            (7, 3),
            (1, 1),
        ] {
            let t = tiling(5, w, h);
            assert_eq!(t.len(), 5, "{w}x{h}");
            let mut covered = vec![0u8; (w * h) as usize];
            for v in &t {
                assert!(
                    v.x >= 0 && v.y >= 0 && v.x + v.width <= w as i32 && v.y + v.height <= h as i32,
                    "{w}x{h}: {v:?} leaves the window"
                );
                for y in v.y..v.y + v.height {
                    for x in v.x..v.x + v.width {
                        covered[(y as u32 * w + x as u32) as usize] += 1;
                    }
                }
            }
            assert!(
                covered.iter().all(|&c| c == 1),
                "{w}x{h}: not every pixel in exactly one viewport: {t:?}"
            );
            // Each side is rounded by at most a pixel: the ratios agree within that.
            let ratio = |v: &Viewport| f64::from(v.width) / f64::from(v.height);
            if t.iter().all(|v| v.width >= 20 && v.height >= 20) {
                let min_side = t.iter().map(|v| v.width.min(v.height)).min().unwrap_or(1);
                for v in &t {
                    let off = (ratio(v) / ratio(&t[0]) - 1.0).abs();
                    assert!(off <= 2.5 / f64::from(min_side), "{w}x{h}: {t:?}");
                }
                // The ratio of the four layouts, from the share of each line.
                let r = f64::from(w) / f64::from(h);
                let candidates = [
                    r * (1.0 / 3.0 + 0.5),
                    r * 0.2,
                    r / (1.0 / 3.0 + 0.5),
                    r / 0.2,
                ];
                let best = candidates
                    .iter()
                    .map(|c: &f64| c.ln().abs())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    (ratio(&t[0]).ln().abs() - best).abs() < 0.05,
                    "{w}x{h}: {t:?} is not the layout closest to square"
                );
            }
        }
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
