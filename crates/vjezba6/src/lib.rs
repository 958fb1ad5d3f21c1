//! Lab 6: wireframes of two bodies without their back faces. Both are drawn as `GL_TRIANGLES` and
//! a geometry shader emits a `line_strip` outline for front faces only: body 1 decides in the scene
//! (algorithm 1, the eye position as a uniform), body 2 after projection (algorithm 3, the winding
//! after dividing by w). For comparison a key lets OpenGL cull (`glCullFace(GL_BACK)`), another
//! shows every edge. The camera, the object selection and the extras are lab 5's ([`Lab5Scene`]).
//!
//! [`culling`] holds the same three algorithms on the CPU, which the tests hold the GPU's faces to.

pub mod culling;

use irg_core::app::join_controls;
use irg_core::app::{Control, Ctx, Exercise, Input, Key};
use irg_core::gl::Shader;
use irg_core::glam::{Quat, Vec3};
use irg_core::glow::{self, HasContext};
use irg_core::scene::{FpsControls, Transform};
use vjezba5a::{Instance, Lab5Scene, MatrixSource, CLEAR, COLOR_1, COLOR_2, SCENE_KEYS};

pub use culling::{front_faces, is_front_facing_clip, is_front_facing_scene, FrontFaces};

/// How back faces are removed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Culling {
    /// In the geometry shaders: body 1 in scene space, body 2 in projection space.
    Shaders,
    /// By OpenGL: `glEnable(GL_CULL_FACE)`, `glCullFace(GL_BACK)`, wires by `glPolygonMode(GL_LINE)`.
    OpenGl,
    /// Not at all: every edge, as in lab 5.
    Off,
}

/// The keys of lab 6, after lab 5's.
pub const CULLING_KEYS: &[Control] = &[
    Control {
        keys: "G",
        action: "OpenGL's own culling (GL_CULL_FACE + glCullFace(GL_BACK)) / the geometry shaders",
    },
    Control {
        keys: "B",
        action: "show all edges (no culling) / the geometry shaders",
    },
];

const CONTROLS_6: [Control; FpsControls::HELP.len() + SCENE_KEYS.len() + CULLING_KEYS.len()] =
    join_controls(&[FpsControls::HELP, SCENE_KEYS, CULLING_KEYS]);

/// Where the two bodies stand: body 1 (scene-space culling) left of the origin as the default
/// camera sees it, body 2 (projection-space culling) right of it and turned, both at 0.7 scale.
pub fn body_placements() -> [Transform; 2] {
    let mut left = Transform::at(Vec3::new(0.0, 0.0, 1.2));
    left.set_scale(Vec3::splat(0.7));
    let mut right = Transform::at(Vec3::new(0.0, 0.0, -1.2));
    right.set_orientation(Quat::from_rotation_y(25f32.to_radians()));
    right.set_scale(Vec3::splat(0.7));
    [left, right]
}

/// Lab 6.
pub struct Vjezba6 {
    /// The two bodies, the camera, the selection (lab 5).
    pub scene: Lab5Scene,
    /// How back faces are removed now.
    pub culling: Culling,
    /// Body 1's and body 2's programs (scene-space and projection-space culling).
    body_shaders: [Shader; 2],
    /// Lab 5's plain wire program, for OpenGL's culling.
    wire: Shader,
}

impl Vjezba6 {
    /// Switches to `culling`, giving the bodies the programs it needs.
    pub fn set_culling(&mut self, culling: Culling) {
        self.culling = culling;
        for (i, object) in self.scene.renderer.objects.iter_mut().enumerate() {
            object.shader = match culling {
                Culling::OpenGl => self.wire.clone(),
                Culling::Shaders | Culling::Off => self.body_shaders[i % 2].clone(),
            };
        }
    }
}

impl Exercise for Vjezba6 {
    const TITLE: &'static str = "vjezba6: back faces removed";
    const CONTROLS: &'static [Control] = &CONTROLS_6;

    fn new(ctx: &mut Ctx) -> anyhow::Result<Self> {
        let frag = "vjezba5a/wire.frag";
        let body_shaders = [
            ctx.load_shader(&["vjezba6/cull_scene.vert", "vjezba6/cull_scene.geom", frag])?,
            ctx.load_shader(&["vjezba6/cull_clip.vert", "vjezba6/cull_clip.geom", frag])?,
        ];
        let wire = ctx.load_shader(&["vjezba5a/wire.vert", frag])?;
        let instances = body_placements()
            .into_iter()
            .zip([COLOR_1, COLOR_2])
            .zip(body_shaders.iter().cloned())
            .map(|((transform, color), shader)| Instance {
                shader,
                transform,
                color,
            })
            .collect();
        let scene = Lab5Scene::new(ctx, MatrixSource::Glam, vjezba5a::DEFAULT_MODEL, instances)?;
        Ok(Vjezba6 {
            scene,
            culling: Culling::Shaders,
            body_shaders,
            wire,
        })
    }

    fn input(&mut self, ctx: &mut Ctx, event: &Input) {
        if self.scene.input(ctx, event) {
            return;
        }
        let toggle = |this: Culling, other| {
            if this == other {
                Culling::Shaders
            } else {
                other
            }
        };
        match event {
            Input::KeyPress(Key::Char('g')) => {
                self.set_culling(toggle(self.culling, Culling::OpenGl))
            }
            Input::KeyPress(Key::Char('b')) => self.set_culling(toggle(self.culling, Culling::Off)),
            _ => {}
        }
    }

    fn update(&mut self, ctx: &mut Ctx, dt: f32) {
        self.scene.update(ctx, dt);
    }

    fn render(&mut self, ctx: &mut Ctx) {
        let gl = ctx.gl();
        let opengl = self.culling == Culling::OpenGl;
        // SAFETY: plain state calls on the current context.
        unsafe {
            gl.clear_color(CLEAR[0], CLEAR[1], CLEAR[2], 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
            gl.disable(glow::DEPTH_TEST);
            if opengl {
                // OpenGL culls by the winding in window space (algorithm 3) before rasterising;
                // polygon mode LINE then draws the outlines of the faces that are left.
                gl.enable(glow::CULL_FACE);
                gl.cull_face(glow::BACK);
                gl.front_face(glow::CCW);
                gl.polygon_mode(glow::FRONT_AND_BACK, glow::LINE);
            }
        }
        self.scene.apply_viewport(gl, ctx.size());
        let view = self.scene.view_matrix();
        let projection = self.scene.projection_matrix(ctx.size());
        let eye = self.scene.camera.transform.position;
        let cull = self.culling == Culling::Shaders;
        self.scene.draw_objects(&view, &projection, |s| {
            // BEGIN SOLUTION
            // task: lab 6 (6.3, hints): give the scene-space geometry shader the eye position as the uniform u_eye
            // starter: missing!();
            // starter: let _ = eye;
            s.set_vec3("u_eye", eye);
            // END SOLUTION
            s.set_bool("u_cull", cull);
        });
        // SAFETY: as above.
        unsafe {
            gl.disable(glow::CULL_FACE);
            gl.polygon_mode(glow::FRONT_AND_BACK, glow::FILL);
        }
        self.scene.draw_axes(&view, &projection);
    }
}
