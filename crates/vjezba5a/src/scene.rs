//! The scene of lab 5, shared by vjezba5a, vjezba5b and vjezba6: a normalised model placed several
//! times, a camera steered by the controls of chapter 5.2.3, the keys for the extras (axes,
//! selecting what is steered, the robot head), and the three matrices built either by glam (lab
//! 5a) or by the builders lab 5b writes, which vjezba5b hands in ([`MatrixSource::Own`]).

use std::path::Path;

use anyhow::Context as _;
use irg_core::app::{Control, Ctx, Input, Key};
use irg_core::gl::Shader;
use irg_core::glam::{Mat4, Vec3};
use irg_core::glow::{self, HasContext};
use irg_core::scene::{
    Camera, FpsControls, Lines, Material, Mesh, MeshId, Object, Renderer, Transform,
};

/// The robot head, which a key swaps in for the loaded model.
pub const HEAD: &str = "glava/glava.obj";

/// Who builds the matrices: lab 5a lets glam do it, lab 5b uses its own functions.
#[derive(Debug, Clone, Copy)]
pub enum MatrixSource {
    /// `Mat4::look_at_rh` ([`glam_look_at`]), `Mat4::frustum_rh_gl` ([`Lab5Scene::projection_matrix`])
    /// and the renderer's `Transform::model_matrix` (lab 5.2.1).
    Glam,
    /// Lab 5b's `look_at`, `frustum` and `translate3d * rotate3d * scale3d` (lab 5.2.2).
    Own(Builders),
}

impl MatrixSource {
    /// Whether lab 5b's own builders are used.
    pub fn is_own(&self) -> bool {
        matches!(self, MatrixSource::Own(_))
    }
}

/// The matrix builders of lab 5b ("MyGLM", 5.2.2). vjezba5b writes them and hands them in as
/// [`MatrixSource::Own`]; this crate only calls them, so lab 5a's program never needs lab 5b's code.
#[derive(Debug, Clone, Copy)]
pub struct Builders {
    /// The view matrix `lookAtMatrix(eye, centre, view_up)` (book 6.4).
    pub look_at: fn(Vec3, Vec3, Vec3) -> Mat4,
    /// The projection `frustum(l, r, b, t, n, f)` (book 6.5.6) of `[l, r, b, t, n, f]`; `None`
    /// where those bounds describe no view volume.
    pub frustum: fn([f32; 6]) -> Option<Mat4>,
    /// The model matrix `translate3D * rotate3D * scale3D` of a transform.
    pub model: fn(&Transform) -> Mat4,
}

/// Lab 5a's view matrix: glam's lookAt from the eye, the centre looked at and the view-up vector.
pub fn glam_look_at(eye: Vec3, centre: Vec3, up: Vec3) -> Mat4 {
    // BEGIN SOLUTION
    // task: lab 5a (5.2.1, step 4): the view matrix of the camera with glam's lookAt (Mat4::look_at_rh)
    // starter: missing!();
    // starter: let _ = (eye, centre, up);
    // starter: Mat4::IDENTITY
    Mat4::look_at_rh(eye, centre, up)
    // END SOLUTION
}

/// `(l, r, b, t, n, f)` of the manual's `frustum(-0.5, 0.5, -0.5, 0.5, 1, 100)` (lab 5.2.2).
pub const MANUAL_FRUSTUM: [f32; 6] = [-0.5, 0.5, -0.5, 0.5, 1.0, 100.0];

/// One placed copy of the model: where it is and the colour of its wires.
#[derive(Debug, Clone)]
pub struct Instance {
    /// The shader it is drawn with.
    pub shader: Shader,
    /// Its model transform.
    pub transform: Transform,
    /// Wire colour (the material's diffuse colour, which the wire shaders read).
    pub color: Vec3,
}

/// The keys [`Lab5Scene::input`] handles, after the steering of [`FpsControls::HELP`].
pub const SCENE_KEYS: &[Control] = &[
    Control {
        keys: "0 / 1 / 2",
        action: "steer the camera / object 1 / object 2 with the same controls",
    },
    Control {
        keys: "R",
        action: "reset the camera; the manual's check of figure 5.2c on/off: exactly lookAt((3,4,1), 0, y) and frustum(-0.5, 0.5, -0.5, 0.5, 1, 100) in the largest centred square",
    },
    Control {
        keys: "H",
        action: "switch between the loaded model and the robot head",
    },
    Control {
        keys: "X",
        action: "global coordinate axes on/off (x red, y green, z blue)",
    },
    Control {
        keys: "L",
        action: "local axes of every object on/off",
    },
];

/// What is steered: the camera or one of the objects (the extra task "any object can be
/// registered for the user's commands").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Selection {
    /// The camera (key 0).
    Camera,
    /// Object `i` of [`Renderer::objects`] (keys 1, 2, ... select objects 0, 1, ...).
    Object(usize),
}

/// The scene of lab 5 and everything the three programs share.
pub struct Lab5Scene {
    /// The meshes and the placed objects.
    pub renderer: Renderer,
    /// The camera; `Camera::default()` is the check of figure 5.2c.
    pub camera: Camera,
    /// Steering of chapter 5.2.3 (per second and per pixel, so frame-rate independent).
    pub controls: FpsControls,
    /// What the controls move.
    pub selected: Selection,
    /// Who builds the matrices.
    pub matrices: MatrixSource,
    /// Global axes drawn.
    pub show_axes: bool,
    /// Local axes of each object drawn.
    pub show_local_axes: bool,
    /// Key R: the manual's exact matrices of figure 5.2c in a square viewport, while the camera
    /// stays where R put it (see [`Lab5Scene::manual_check`]).
    pub manual_check_on: bool,
    model: MeshId,
    head: Option<MeshId>,
    showing_head: bool,
    lines_shader: Shader,
    axes: Lines,
    local_axes: Lines,
}

impl Lab5Scene {
    /// Loads and normalises the command-line model (else `resources/<default_model>`) and places
    /// one object per instance.
    pub fn new(
        ctx: &mut Ctx,
        matrices: MatrixSource,
        default_model: &str,
        instances: Vec<Instance>,
    ) -> anyhow::Result<Self> {
        let path = ctx.model_path(default_model)?;
        let mut renderer = Renderer::new();
        let model = renderer.add_mesh(load_normalised(ctx, &path)?);
        for i in instances {
            let material = Material {
                diffuse: i.color,
                ..Material::default()
            };
            renderer.add(Object {
                mesh: model,
                shader: i.shader,
                transform: i.transform,
                material,
                visible: true,
            });
        }
        let lines_shader = ctx.load_shader(&["common/lines.vert", "common/lines.frag"])?;
        let axes = Lines::axes(ctx.gl_rc(), 2.5)?;
        let local_axes = Lines::axes(ctx.gl_rc(), 1.5)?;
        Ok(Lab5Scene {
            renderer,
            camera: Camera::default(),
            controls: FpsControls::default(),
            selected: Selection::Camera,
            matrices,
            show_axes: false,
            show_local_axes: false,
            manual_check_on: false,
            model,
            head: None,
            showing_head: false,
            lines_shader,
            axes,
            local_axes,
        })
    }

    /// Whether the robot head is shown instead of the loaded model.
    pub fn showing_head(&self) -> bool {
        self.showing_head
    }

    /// The mesh the objects use now.
    pub fn mesh(&self) -> &Mesh {
        self.renderer.mesh(self.current_mesh())
    }

    fn current_mesh(&self) -> MeshId {
        match (self.showing_head, self.head) {
            (true, Some(h)) => h,
            _ => self.model,
        }
    }

    /// Swaps the loaded model for the robot head or back; the head is loaded on first use. A
    /// missing head is reported and the model stays.
    pub fn toggle_head(&mut self, ctx: &Ctx) {
        if self.head.is_none() {
            let loaded = ctx
                .assets()
                .resource(HEAD)
                .map_err(anyhow::Error::from)
                .and_then(|p| load_normalised(ctx, &p));
            match loaded {
                Ok(mesh) => self.head = Some(self.renderer.add_mesh(mesh)),
                Err(e) => {
                    eprintln!("cannot show the robot head: {e:#}");
                    return;
                }
            }
        }
        self.showing_head = !self.showing_head;
        let mesh = self.current_mesh();
        self.renderer.objects.iter_mut().for_each(|o| o.mesh = mesh);
    }

    /// Adds another copy of object 0 at `transform` (the performance check uses 1,000).
    pub fn add_instance(&mut self, transform: Transform) -> usize {
        let mut object = self.renderer.objects[0].clone();
        object.transform = transform;
        self.renderer.add(object)
    }

    /// The transform the controls act on now.
    pub fn target_mut(&mut self) -> &mut Transform {
        // BEGIN SOLUTION
        // task: lab 5 extra (0.5 points): steer the selected object (keys 1, 2, ...) instead of the camera
        // starter: missing!();
        // starter: &mut self.camera.transform
        match self.selected {
            Selection::Object(i) if i < self.renderer.objects.len() => {
                &mut self.renderer.objects[i].transform
            }
            _ => &mut self.camera.transform,
        }
        // END SOLUTION
    }

    /// Handles steering and the keys of [`SCENE_KEYS`]; returns whether the event was used.
    pub fn input(&mut self, ctx: &mut Ctx, event: &Input) -> bool {
        // BEGIN SOLUTION
        // task: lab 5 (5.2.3): the mouse turns the steered transform (Tab or the middle button captures it), with FpsControls
        // starter: missing!();
        let mut controls = self.controls;
        let used = ctx.steer(&mut controls, event, self.target_mut());
        self.controls = controls;
        if used {
            return true;
        }
        // END SOLUTION
        let Input::KeyPress(key) = event else {
            return false;
        };
        match key {
            Key::Char('0') => self.selected = Selection::Camera,
            Key::Char(c @ '1'..='9') => {
                let i = *c as usize - '1' as usize;
                if i < self.renderer.objects.len() {
                    self.selected = Selection::Object(i);
                }
            }
            Key::Char('r') => {
                // From the check R goes back to the window-filling view; from anywhere else
                // (steered away included) it goes to the check.
                self.manual_check_on = !self.manual_check();
                self.camera = Camera::default();
            }
            Key::Char('h') => self.toggle_head(ctx),
            Key::Char('x') => self.show_axes = !self.show_axes,
            Key::Char('l') => self.show_local_axes = !self.show_local_axes,
            _ => return false,
        }
        true
    }

    /// Moves the selected transform with the held keys.
    pub fn update(&mut self, ctx: &Ctx, dt: f32) {
        // BEGIN SOLUTION
        // task: lab 5 (5.2.3): the held keys w/s/a/d/e/q move the steered transform along its local axes, with FpsControls
        // starter: missing!();
        // starter: let _ = (ctx, dt);
        // The windowed runner keeps drawing frames while a movement key is held.
        let controls = self.controls;
        controls.update(ctx.keys(), dt, self.target_mut());
        // END SOLUTION
    }

    /// Whether the manual's check of figure 5.2c is shown: switched on by R and the camera not
    /// steered since (steering it returns to the window-filling view).
    pub fn manual_check(&self) -> bool {
        self.manual_check_on && self.camera == Camera::default()
    }

    /// The viewport `(x, y, width, height)` (GL's, from the bottom-left) for a drawable of `size`:
    /// all of it, or in the manual's check the largest centred square, because the manual's view
    /// volume is square (±0.5 both ways) and would be stretched by any other shape.
    pub fn viewport(&self, size: (u32, u32)) -> [u32; 4] {
        if !self.manual_check() {
            return [0, 0, size.0, size.1];
        }
        let side = size.0.min(size.1);
        [(size.0 - side) / 2, (size.1 - side) / 2, side, side]
    }

    /// Sets [`Lab5Scene::viewport`] on the context.
    pub fn apply_viewport(&self, gl: &glow::Context, size: (u32, u32)) {
        let [x, y, w, h] = self.viewport(size).map(|v| v as i32);
        // SAFETY: a plain state call on the current context.
        unsafe { gl.viewport(x, y, w, h) };
    }

    /// The view matrix of the camera, by the chosen builder.
    pub fn view_matrix(&self) -> Mat4 {
        if self.manual_check() {
            // The manual's call, literally (lab 5.2.2, first step).
            let (eye, centre, up) = (Vec3::new(3.0, 4.0, 1.0), Vec3::ZERO, Vec3::Y);
            return match self.matrices {
                MatrixSource::Glam => glam_look_at(eye, centre, up),
                MatrixSource::Own(own) => (own.look_at)(eye, centre, up),
            };
        }
        let t = &self.camera.transform;
        // The camera looks along its local -z with its local +y up; both builders get the same
        // eye, centre and view-up, so the two programs see the same picture.
        let (eye, centre, up) = (t.position, t.position + t.forward(), t.up());
        match self.matrices {
            MatrixSource::Glam => glam_look_at(eye, centre, up),
            MatrixSource::Own(own) => (own.look_at)(eye, centre, up),
        }
    }

    /// The projection for a drawable of `size`: the view volume ±0.5 high at near 1 (figure
    /// 5.2c), its width following the aspect ratio so a resize never stretches the picture.
    /// In the manual's check it is the manual's frustum itself, whatever the size.
    pub fn projection_matrix(&self, size: (u32, u32)) -> Mat4 {
        match self.matrices {
            MatrixSource::Glam => self.glam_projection(size),
            MatrixSource::Own(own) => {
                let bounds = if self.manual_check() {
                    MANUAL_FRUSTUM
                } else {
                    self.camera.frustum_bounds(size.0, size.1)
                };
                // The bounds are valid for any size (the camera clamps it to >= 1), so `None`
                // here means near/far were set wrongly; drawing nothing then beats a panic.
                (own.frustum)(bounds).unwrap_or(Mat4::ZERO)
            }
        }
    }

    /// Lab 5a's projection by glam: the manual's frustum in its check, else the camera's.
    fn glam_projection(&self, size: (u32, u32)) -> Mat4 {
        // BEGIN SOLUTION
        // task: lab 5a (5.2.1, step 5): the perspective projection with glam's frustum (Mat4::frustum_rh_gl): the manual's frustum(-0.5, 0.5, -0.5, 0.5, 1, 100) in the check of key R, else the camera's view volume (Camera::frustum_bounds)
        // starter: missing!();
        // starter: let _ = size;
        // starter: Mat4::IDENTITY
        let [l, r, b, t, n, f] = if self.manual_check() {
            MANUAL_FRUSTUM
        } else {
            self.camera.frustum_bounds(size.0, size.1)
        };
        Mat4::frustum_rh_gl(l, r, b, t, n, f)
        // END SOLUTION
    }

    /// The model matrix of object `i`, by the chosen builder: M = T * R * S.
    pub fn model_matrix(&self, i: usize) -> Mat4 {
        let t = &self.renderer.objects[i].transform;
        match self.matrices {
            MatrixSource::Glam => t.model_matrix(),
            MatrixSource::Own(own) => (own.model)(t),
        }
    }

    /// Draws the visible objects with `u_model`, `u_view`, `u_projection` as three uniforms.
    ///
    /// With glam the renderer does it (objects of one mesh and shader as one group, panel 4a of
    /// primjerOpenGL). The renderer builds M with glam, so with lab 5b's own matrices the same
    /// group loop is written out here with its `translate3d * rotate3d * scale3d` (lab 5.2.2).
    pub fn draw_objects(
        &mut self,
        view: &Mat4,
        projection: &Mat4,
        mut per_shader: impl FnMut(&Shader),
    ) {
        match self.matrices {
            MatrixSource::Glam => {
                self.renderer.draw(view, projection, per_shader);
            }
            MatrixSource::Own(_) => {
                let mut bound: Option<(MeshId, u32)> = None;
                for (i, object) in self
                    .renderer
                    .objects
                    .iter()
                    .enumerate()
                    .filter(|(_, o)| o.visible)
                {
                    let key = (object.mesh, object.shader.program().0.get());
                    let mesh = self.renderer.mesh(object.mesh);
                    if bound != Some(key) {
                        bound = Some(key);
                        object.shader.bind();
                        object.shader.set_mat4("u_view", view);
                        object.shader.set_mat4("u_projection", projection);
                        per_shader(&object.shader);
                        mesh.bind();
                    }
                    object.shader.set_mat4("u_model", &self.model_matrix(i));
                    object.material.apply(&object.shader);
                    mesh.draw_bound();
                }
            }
        }
    }

    /// Draws the global axes and each object's local axes when they are switched on.
    pub fn draw_axes(&self, view: &Mat4, projection: &Mat4) {
        if !self.show_axes && !self.show_local_axes {
            return;
        }
        let s = &self.lines_shader;
        s.bind();
        s.set_mat4("u_view", view);
        s.set_mat4("u_projection", projection);
        // BEGIN SOLUTION
        // task: lab 5 extra (0.3 points): draw the axes of the global coordinate system (key X), x red, y green, z blue
        // starter: missing!();
        // starter: let _ = &self.axes;
        if self.show_axes {
            s.set_mat4("u_model", &Mat4::IDENTITY);
            self.axes.draw(glow::LINES);
        }
        // END SOLUTION
        // BEGIN SOLUTION
        // task: lab 5 extra (0.5 points): draw the local axes of every object (key L) with its model matrix
        // starter: missing!();
        // starter: let _ = &self.local_axes;
        if self.show_local_axes {
            for (i, _) in self
                .renderer
                .objects
                .iter()
                .enumerate()
                .filter(|(_, o)| o.visible)
            {
                s.set_mat4("u_model", &self.model_matrix(i));
                self.local_axes.draw(glow::LINES);
            }
        }
        // END SOLUTION
    }
}

/// Lab 4's step: load the model and normalise it into [-1, 1]^3.
pub fn load_normalised(ctx: &Ctx, path: &Path) -> anyhow::Result<Mesh> {
    let (mut mesh, _) = Mesh::load(ctx.gl_rc(), path)
        .with_context(|| format!("cannot load the model {}", path.display()))?;
    vjezba4::normalize(&mut mesh)
        .with_context(|| format!("cannot normalise {}", path.display()))?;
    Ok(mesh)
}
