//! Lab 5a (chapter 5.2.1): a model loaded and normalised, two instances with their own model
//! matrices drawn as wireframes, and a camera steered with the mouse and the keyboard (5.2.3).
//! glam builds every matrix; lab 5b (crate vjezba5b: [`Lab5`] with another [`Variant`]) is the same
//! program with its own functions, handed in as [`MatrixSource::Own`].
//!
//! [`scene`] holds what vjezba5b and vjezba6 reuse; [`check`] the CPU projection the tests of all
//! three compare the pictures with.

pub mod check;
pub mod scene;

use std::marker::PhantomData;

use irg_core::app::{Control, Ctx, Exercise, Input, Key};
use irg_core::glam::{Mat4, Vec3};
use irg_core::glow::{self, HasContext};
use irg_core::scene::{FpsControls, Transform};

pub use scene::{glam_look_at, Builders, Instance, Lab5Scene, MatrixSource, Selection, SCENE_KEYS};

/// Background colour.
pub const CLEAR: [f32; 3] = [0.08, 0.08, 0.1];
/// Wire colour of object 1 (the figure 5.2c cube at the origin).
pub const COLOR_1: Vec3 = Vec3::new(1.0, 0.85, 0.3);
/// Wire colour of object 2 (moved and rotated).
pub const COLOR_2: Vec3 = Vec3::new(0.35, 0.8, 1.0);
/// The default model: the manual's cube, whose picture figure 5.2c shows.
pub const DEFAULT_MODEL: &str = "kocka.obj";

/// The projection of figure 5.2b: `P = diag(1, 1, 0, 1)` drops z after the view matrix, which is
/// what lab 5b's wire shader does itself with `u_drop_z`; the axes' shader gets this matrix instead.
pub const DROP_Z: Mat4 = Mat4::from_diagonal(irg_core::glam::Vec4::new(1.0, 1.0, 0.0, 1.0));

/// The placements of lab 5's two instances: object 1 unmoved (so the default camera gives
/// figure 5.2c exactly), object 2 moved to its left, turned about two axes and halved (figure 5.2d).
pub fn lab5_placements() -> [(Transform, Vec3); 2] {
    // BEGIN SOLUTION
    // task: lab 5a (5.2.1, step 3): move, turn and scale the second instance of the model (figure 5.2d)
    // starter: missing!();
    // starter: [(Transform::default(), COLOR_1), (Transform::default(), COLOR_2)]
    let mut moved = Transform::at(Vec3::new(-1.0, -1.5, 2.8));
    moved.set_orientation(irg_core::glam::Quat::from_euler(
        irg_core::glam::EulerRot::YXZ,
        35f32.to_radians(),
        20f32.to_radians(),
        0.0,
    ));
    moved.set_scale(Vec3::splat(0.5));
    [(Transform::default(), COLOR_1), (moved, COLOR_2)]
    // END SOLUTION
}

/// What tells lab 5a and lab 5b apart.
pub trait Variant: 'static {
    /// Window title.
    const TITLE: &'static str;
    /// Every control, for F1.
    const CONTROLS: &'static [Control];
    /// Who builds the matrices.
    const MATRICES: MatrixSource;
    /// The wire program's vertex shader (with `u_model`, `u_view`, `u_projection`).
    const WIRE_VERTEX_SHADER: &'static str;
    /// Whether key Z switches to figure 5.2b (view matrix only, z dropped in the vertex shader by
    /// `u_drop_z`).
    const DROP_Z_KEY: bool;
}

/// Lab 5a: glam builds the matrices.
pub struct GlamMatrices;

const CONTROLS_5A: [Control; FpsControls::HELP.len() + SCENE_KEYS.len()] =
    irg_core::app::join_controls(&[FpsControls::HELP, SCENE_KEYS]);

impl Variant for GlamMatrices {
    const TITLE: &'static str = "vjezba5a: matrices by glam";
    const CONTROLS: &'static [Control] = &CONTROLS_5A;
    const MATRICES: MatrixSource = MatrixSource::Glam;
    const WIRE_VERTEX_SHADER: &'static str = "vjezba5a/wire.vert";
    const DROP_Z_KEY: bool = false;
}

/// The key of lab 5b that switches figure 5.2b on and off.
pub const DROP_Z_CONTROL: Control = Control {
    keys: "Z",
    action:
        "view matrix only, z dropped in the vertex shader (figure 5.2b) / full projection (5.2c)",
};

/// The program of lab 5, for either [`Variant`].
pub struct Lab5<V: Variant> {
    /// Objects, camera, selection and switches.
    pub scene: Lab5Scene,
    /// Figure 5.2b: no projection, z set to 0 after the view matrix.
    pub drop_z: bool,
    _variant: PhantomData<V>,
}

/// Lab 5a.
pub type Vjezba5a = Lab5<GlamMatrices>;

impl<V: Variant> Lab5<V> {
    /// The view and projection matrices the frame is drawn with: in figure 5.2b's mode the
    /// projection that drops z ([`DROP_Z`]), which lab 5b's wire shader applies itself.
    pub fn view_projection(&self, size: (u32, u32)) -> (Mat4, Mat4) {
        let projection = if self.drop_z {
            DROP_Z
        } else {
            self.scene.projection_matrix(size)
        };
        (self.scene.view_matrix(), projection)
    }
}

impl<V: Variant> Exercise for Lab5<V> {
    const TITLE: &'static str = V::TITLE;
    const CONTROLS: &'static [Control] = V::CONTROLS;

    fn new(ctx: &mut Ctx) -> anyhow::Result<Self> {
        let wire = ctx.load_shader(&[V::WIRE_VERTEX_SHADER, "vjezba5a/wire.frag"])?;
        let instances = lab5_placements()
            .into_iter()
            .map(|(transform, color)| Instance {
                shader: wire.clone(),
                transform,
                color,
            })
            .collect();
        let scene = Lab5Scene::new(ctx, V::MATRICES, DEFAULT_MODEL, instances)?;
        Ok(Lab5 {
            scene,
            drop_z: false,
            _variant: PhantomData,
        })
    }

    fn input(&mut self, ctx: &mut Ctx, event: &Input) {
        if self.scene.input(ctx, event) {
            return;
        }
        if V::DROP_Z_KEY && *event == Input::KeyPress(Key::Char('z')) {
            self.drop_z = !self.drop_z;
        }
    }

    fn update(&mut self, ctx: &mut Ctx, dt: f32) {
        self.scene.update(ctx, dt);
    }

    fn render(&mut self, ctx: &mut Ctx) {
        let gl = ctx.gl();
        // SAFETY: plain state calls on the current context.
        unsafe {
            gl.clear_color(CLEAR[0], CLEAR[1], CLEAR[2], 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
            gl.disable(glow::DEPTH_TEST);
            // Wireframes, as lab 5.2 says: rasterise the triangles' edges only.
            gl.polygon_mode(glow::FRONT_AND_BACK, glow::LINE);
        }
        self.scene.apply_viewport(gl, ctx.size());
        let (view, projection) = self.view_projection(ctx.size());
        let drop_z = self.drop_z;
        // The wire shader gets the camera's projection even in figure 5.2b's mode: there it must
        // leave it out and drop z itself (lab 5.2.2, first step). The axes' shader gets DROP_Z.
        let camera_projection = self.scene.projection_matrix(ctx.size());
        self.scene.draw_objects(&view, &camera_projection, |s| {
            s.set_bool("u_drop_z", drop_z)
        });
        // SAFETY: as above.
        unsafe { gl.polygon_mode(glow::FRONT_AND_BACK, glow::FILL) };
        self.scene.draw_axes(&view, &projection);
    }
}
