//! Lab 3 (chapter 3.2): the user clicks filled triangles that lean on each other, each vertex in
//! the colour current when it was clicked; the current colour is shown as a square in the top-left
//! corner. Extra tasks on keys: thick black lines through the points, a rubber-band triangle to the
//! mouse pointer, triangle strips, and colours that change with time and with `gl_FragCoord`.
//!
//! The data model ([`Drawing`], [`ColorPicker`]) is separate from the GPU side ([`Gpu`]), as the
//! lab's hints ask: events change the model, and the GPU buffers follow only when it changed.

mod drawing;
mod gpu;
mod picker;

use irg_core::app::{on_off, toggle, Control, Ctx, Exercise, Input, Key, MouseButton};
use irg_core::gl::Shader;
use irg_core::glam::{Vec2, Vec3, Vec4};
use irg_core::glow::{self, HasContext};
use irg_core::input::window_edge_to_ndc;

pub use drawing::Drawing;
pub use gpu::{DrawCall, DrawMode, Gpu};
pub use picker::{ColorPicker, INITIAL_COLOR, PALETTE, STEP};

/// Background colour.
pub const CLEAR: [f32; 3] = [0.9, 0.9, 0.88];
/// Distance of the colour square from the top-left corner, in logical pixels (as are the sizes
/// below: on a HiDPI screen they are multiplied by the scale factor).
pub const SQUARE_MARGIN: u32 = 10;
/// Side of the colour square.
pub const SQUARE_SIDE: u32 = 40;
/// Black frame around the square, so that every colour (also the background's) stands out.
pub const SQUARE_FRAME: u32 = 2;
/// Height of the bar under the square (inside its frame) that shows which component `+`/`-`
/// change.
pub const BAR_HEIGHT: u32 = 5;
/// Width of the thick lines, in logical pixels.
pub const LINE_WIDTH: f32 = 6.0;

/// The exercise: the model, the switches of the extra tasks, and the GL side.
pub struct Vjezba3 {
    drawing: Drawing,
    /// The current colour and the selected component.
    pub picker: ColorPicker,
    /// How the triangles are drawn (key S).
    pub mode: DrawMode,
    /// Thick black lines through the points in click order (key L).
    pub lines: bool,
    /// The rubber-band triangle from the last two clicks to the pointer (key E).
    pub rubber_band: bool,
    /// Vertex colours change with time (key T).
    pub animate: bool,
    /// Fragment colours depend on `gl_FragCoord` (key F).
    pub frag_coord: bool,
    pointer: Vec2,
    /// The drawing changed since the last upload.
    dirty: bool,
    /// The pointer vertex (position or colour) changed since it was last written.
    pointer_dirty: bool,
    triangles: Shader,
    flat: Shader,
    thick_lines: Shader,
    gpu: Gpu,
}

/// A rectangle in window pixels (origin top-left, `x1`/`y1` exclusive) as `u_rect` of square.vert:
/// (x0, y0, x1, y1) in NDC.
fn ndc_rect(size: (u32, u32), x0: u32, y0: u32, x1: u32, y1: u32) -> Vec4 {
    let corner = |x: u32, y: u32| window_edge_to_ndc(f64::from(x), f64::from(y), size);
    let (a, b) = (corner(x0, y0), corner(x1, y1));
    Vec4::new(a.x, a.y, b.x, b.y)
}

impl Vjezba3 {
    /// The clicked vertices and triangles.
    pub fn drawing(&self) -> &Drawing {
        &self.drawing
    }

    /// The GPU buffers (upload counters, read-back for tests).
    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// The program of the colour square (for tests: the colour is its uniform `u_color`).
    pub fn square_shader(&self) -> &Shader {
        &self.flat
    }

    /// The centre of the colour square in logical window pixels (origin top-left).
    pub fn square_centre() -> (u32, u32) {
        let c = SQUARE_MARGIN + SQUARE_SIDE / 2;
        (c, c)
    }

    fn print_color(&self, ctx: &mut Ctx) {
        let c = self.picker.color;
        ctx.say(format!(
            "colour ({:.1}, {:.1}, {:.1}), +/- change {}",
            c.x,
            c.y,
            c.z,
            self.picker.component_name()
        ));
    }

    fn switch(ctx: &mut Ctx, flag: &mut bool, what: &str) {
        ctx.say(format!("{what}: {}", on_off(toggle(flag))));
    }

    fn key(&mut self, ctx: &mut Ctx, key: Key) {
        if self.picker.key(key) {
            // The pointer vertex takes the current colour; it matters only while it is drawn.
            self.pointer_dirty |= self.rubber_band;
            self.print_color(ctx);
            return;
        }
        match key {
            Key::Char('l') => Self::switch(
                ctx,
                &mut self.lines,
                "thick lines (GL_LINE_STRIP widened to quads)",
            ),
            Key::Char('e') => {
                Self::switch(ctx, &mut self.rubber_band, "rubber-band triangle");
                self.pointer_dirty |= self.rubber_band;
            }
            Key::Char('t') => Self::switch(ctx, &mut self.animate, "vertex colours over time"),
            Key::Char('f') => Self::switch(ctx, &mut self.frag_coord, "colours by gl_FragCoord"),
            Key::Char('s') => {
                self.mode = self.mode.next();
                ctx.say(format!("drawing with {}", self.mode.describe()));
            }
            Key::Backspace => self.dirty |= self.drawing.undo(),
            Key::Char('c') => {
                self.dirty |= !self.drawing.is_empty();
                self.drawing.clear();
            }
            _ => {}
        }
    }

    /// Draws the colour square: a black frame, the colour, and under it a bar in the selected
    /// component's primary colour, each with `glDrawArrays` + `GL_TRIANGLES` and a uniform colour.
    fn draw_square(&mut self, size: (u32, u32), scale_factor: f64) {
        let px = |logical: u32| (f64::from(logical) * scale_factor).round() as u32;
        let (m, s, f, bar) = (
            px(SQUARE_MARGIN),
            px(SQUARE_SIDE),
            px(SQUARE_FRAME),
            px(BAR_HEIGHT),
        );
        let mut component = Vec3::ZERO;
        component[self.picker.component] = 1.0;
        let parts = [
            (
                ndc_rect(size, m - f, m - f, m + s + f, m + s + bar + 2 * f),
                Vec3::ZERO,
            ),
            (ndc_rect(size, m, m, m + s, m + s), self.picker.color),
            (
                ndc_rect(size, m, m + s + f, m + s, m + s + f + bar),
                component,
            ),
        ];
        self.flat.bind();
        for (rect, color) in parts {
            self.flat.set_vec4("u_rect", rect);
            self.flat.set_vec3("u_color", color);
            self.gpu.draw_square();
        }
    }
}

impl Exercise for Vjezba3 {
    const TITLE: &'static str = "vjezba3";
    const SIZE: (u32, u32) = (800, 600);
    const CONTROLS: &'static [Control] = &[
        Control { keys: "left click", action: "add a vertex; from the third on, each closes a triangle with the previous two" },
        Control { keys: "R / G / B", action: "select the red / green / blue component of the current colour" },
        Control { keys: "+ / -", action: "increase / decrease the selected component by 0.1" },
        Control { keys: "1..9, 0", action: "palette: red, green, blue, yellow, cyan, magenta, orange, purple, white, black" },
        Control { keys: "L", action: "extra: thick black lines through the points (GL_LINE_STRIP widened to quads)" },
        Control { keys: "E", action: "extra: rubber-band triangle from the last two clicks to the pointer" },
        Control { keys: "S", action: "extra: cycle glDrawElements TRIANGLES / glDrawElements TRIANGLE_STRIP / glDrawArrays TRIANGLE_STRIP" },
        Control { keys: "T", action: "extra: vertex colours change with time" },
        Control { keys: "F", action: "extra: fragment colours depend on gl_FragCoord" },
        Control { keys: "Backspace", action: "remove the last vertex" },
        Control { keys: "C", action: "remove every vertex" },
    ];

    fn new(ctx: &mut Ctx) -> anyhow::Result<Self> {
        let triangles = ctx.load_shader(&["vjezba3/triangles.vert", "vjezba3/triangles.frag"])?;
        let flat = ctx.load_shader(&["vjezba3/square.vert", "vjezba3/uniform_color.frag"])?;
        let thick_lines = ctx.load_shader(&[
            "vjezba3/line.vert",
            "vjezba3/thick_line.geom",
            "vjezba3/uniform_color.frag",
        ])?;
        let gpu = Gpu::new(ctx.gl_rc())?;
        Ok(Vjezba3 {
            drawing: Drawing::default(),
            picker: ColorPicker::default(),
            mode: DrawMode::Triangles,
            lines: false,
            rubber_band: false,
            animate: false,
            frag_coord: false,
            pointer: Vec2::ZERO,
            dirty: true,
            pointer_dirty: true,
            triangles,
            flat,
            thick_lines,
            gpu,
        })
    }

    fn input(&mut self, ctx: &mut Ctx, event: &Input) {
        match *event {
            Input::MousePress {
                button: MouseButton::Left,
                x,
                y,
            } => {
                self.drawing.add(ctx.window_to_ndc(x, y), self.picker.color);
                self.dirty = true;
            }
            Input::CursorMoved { x, y } => {
                self.pointer = ctx.window_to_ndc(x, y);
                self.pointer_dirty |= self.rubber_band;
            }
            Input::KeyPress(key) => self.key(ctx, key),
            _ => {}
        }
    }

    fn update(&mut self, ctx: &mut Ctx, _dt: f32) {
        ctx.set_animating(self.animate);
    }

    fn render(&mut self, ctx: &mut Ctx) {
        if self.dirty {
            self.gpu
                .upload(&self.drawing, self.pointer, self.picker.color);
            self.dirty = false;
            self.pointer_dirty = false;
        } else if self.pointer_dirty {
            self.gpu.update_pointer(self.pointer, self.picker.color);
            self.pointer_dirty = false;
        }
        let size = ctx.size();
        let viewport = Vec2::new(size.0 as f32, size.1 as f32);
        // SAFETY: plain state calls on the current context.
        unsafe {
            ctx.gl().clear_color(CLEAR[0], CLEAR[1], CLEAR[2], 1.0);
            ctx.gl().clear(glow::COLOR_BUFFER_BIT);
        }
        self.triangles.bind();
        self.triangles.set_f32("u_time", ctx.time());
        self.triangles.set_bool("u_animate", self.animate);
        self.triangles.set_bool("u_frag_coord", self.frag_coord);
        self.triangles.set_vec2("u_viewport", viewport);
        self.gpu.draw_triangles(self.mode);
        if self.rubber_band {
            self.gpu.draw_rubber_band();
        }
        if self.lines {
            self.thick_lines.bind();
            self.thick_lines.set_vec2("u_viewport", viewport);
            let width = LINE_WIDTH * ctx.scale_factor() as f32;
            self.thick_lines.set_f32("u_width", width);
            self.thick_lines.set_vec3("u_color", Vec3::ZERO);
            self.gpu.draw_line_strip();
        }
        self.draw_square(size, ctx.scale_factor());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rect_maps_window_corners_to_ndc_corners() {
        assert_eq!(
            ndc_rect((800, 600), 0, 0, 800, 600),
            Vec4::new(-1.0, 1.0, 1.0, -1.0)
        );
        assert_eq!(
            ndc_rect((800, 600), 400, 300, 400, 300),
            Vec4::new(0.0, 0.0, 0.0, 0.0)
        );
    }
}
