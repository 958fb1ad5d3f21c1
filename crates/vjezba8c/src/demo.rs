//! The exercise of lab 8 that all three shading methods share: the scene (the robot head or any
//! model from the command line, and the cube), the camera of lab 5, the light(s), and the keys. The
//! three binaries differ only in their shaders, given by a [`Method`].

use std::marker::PhantomData;

use anyhow::Context as _;
use irg_core::app::{join_controls, on_off, Control, Ctx, Exercise, Input, Key};
use irg_core::gl::{Shader, ShaderSource};
use irg_core::glam::{Mat4, Vec3};
use irg_core::glow::{self, HasContext};
use irg_core::scene::{Camera, FpsControls, Light, Lines, Mesh, Object, Renderer, Transform};

use crate::lighting::{Components, LightArrayUniforms, LightingOptions};

/// Where a shading method evaluates the Phong model (what the tests expect of a pixel).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Evaluation {
    /// Once per triangle, at its centre, with the plane's normal (constant shading).
    PerTriangle,
    /// Once per vertex, colours interpolated (Gouraud shading).
    PerVertex,
    /// Once per fragment with the interpolated normal (Phong shading).
    PerFragment,
}

/// One shading method: the window title, its shader files and where it lights.
pub trait Method: 'static {
    /// Window title of the binary.
    const TITLE: &'static str;
    /// Shader files under `shaders/`: the method's own, whose extensions name their stages, and
    /// the shared Phong model [`LIGHTING`](crate::LIGHTING) in the stage that lights.
    const SHADERS: &'static [ShaderSource<'static>];
    /// Where the model is evaluated.
    const EVALUATION: Evaluation;
}

/// The model shown unless one is given on the command line.
pub const DEFAULT_MODEL: &str = "glava/glava.obj";
/// The second model (key M).
pub const CUBE_MODEL: &str = "kocka.obj";
/// Background colour.
pub const CLEAR: [f32; 3] = [0.05, 0.05, 0.08];
/// Units per second the light moves while an arrow key is held.
pub const LIGHT_SPEED: f32 = 2.0;
/// Roughness change per press of + or -.
pub const ROUGHNESS_STEP: f32 = 0.1;

/// The lab's own keys; [`CONTROLS`] puts the camera's first.
const OWN_CONTROLS: &[Control] = &[
    Control {
        keys: "arrows",
        action: "move the light left/right, up/down (Shift+Up/Down: nearer/farther)",
    },
    Control {
        keys: "Z",
        action: "z-buffer on/off (figures 8.1b and 8.3)",
    },
    Control {
        keys: "B",
        action: "back-face culling on/off",
    },
    Control {
        keys: "R",
        action: "faces in random colours (figure 8.1)",
    },
    Control {
        keys: "0 1 2 3",
        action: "full Phong model / ambient / diffuse / specular only (figure 8.4)",
    },
    Control {
        keys: "N",
        action: "vertex normals: from the file / recomputed by formula 8.1",
    },
    Control {
        keys: "M",
        action: "the model (head or command line) / the cube",
    },
    Control {
        keys: "T",
        action: "toon shading (figure 8.7)",
    },
    Control {
        keys: "+ / -",
        action: "roughness up/down (0: the chapter's model)",
    },
    Control {
        keys: "L",
        action: "one white light / three coloured lights",
    },
    Control {
        keys: "X",
        action: "sums above 1: clamp / scale by the largest channel / Reinhard",
    },
];

/// The controls of all three binaries: the camera of lab 5, then the lab's own.
pub const CONTROLS: [Control; FpsControls::HELP.len() + OWN_CONTROLS.len()] =
    join_controls(&[FpsControls::HELP, OWN_CONTROLS]);

/// The white light of the exercise, in front of the model, above and to the right of the eye.
pub fn white_light() -> Light {
    Light {
        transform: Transform::at(Vec3::new(1.5, 1.5, 3.0)),
        ..Light::default()
    }
}

/// Three coloured lights (extra task): a warm key light, a cool fill light and a green rim light
/// behind. Their colours overlap, so where two reach a surface the sums exceed 1 (tone mapping).
pub fn coloured_lights() -> [Light; 3] {
    let light = |p: Vec3, c: Vec3| Light {
        transform: Transform::at(p),
        ambient: c / 3.0,
        diffuse: c,
        specular: c,
    };
    [
        light(Vec3::new(-2.5, 1.5, 2.5), Vec3::new(1.0, 0.6, 0.3)),
        light(Vec3::new(2.5, 0.5, 2.0), Vec3::new(0.3, 0.6, 1.0)),
        light(Vec3::new(0.0, 3.0, -2.5), Vec3::new(0.4, 1.0, 0.4)),
    ]
}

/// The camera of the exercise: in front of the normalised model, a little above, looking at it.
pub fn default_camera() -> Camera {
    Camera::looking_at(Vec3::new(0.0, 0.3, 2.8), Vec3::ZERO, Vec3::Y)
}

/// Lab 8 for the shading method `M`: state the tests read and set is public.
pub struct ShadingDemo<M: Method> {
    /// The eye (lab 5's camera).
    pub camera: Camera,
    /// Steering of the camera.
    pub controls: FpsControls,
    /// The one light of the exercise.
    pub light: Light,
    /// The three coloured lights of the extra task.
    pub coloured: [Light; 3],
    /// Whether the three coloured lights are used instead of the white one (key L).
    pub several_lights: bool,
    /// Components, toon, roughness, tone map.
    pub options: LightingOptions,
    /// Depth test (key Z).
    pub z_buffer: bool,
    /// Back-face culling (key B).
    pub culling: bool,
    /// A random colour per triangle instead of lighting (key R).
    pub random_colors: bool,
    /// Whether the cube is shown instead of the model (key M).
    pub show_cube: bool,
    renderer: Renderer,
    model: usize,
    cube: usize,
    light_uniforms: LightArrayUniforms<3>,
    marker: Lines,
    marker_shader: Shader,
    method: PhantomData<M>,
}

impl<M: Method> ShadingDemo<M> {
    /// The lights in use now.
    pub fn lights(&self) -> &[Light] {
        if self.several_lights {
            &self.coloured
        } else {
            std::slice::from_ref(&self.light)
        }
    }

    /// The light the arrow keys move: the white one, or the first coloured one.
    pub fn moved_light(&mut self) -> &mut Light {
        if self.several_lights {
            &mut self.coloured[0]
        } else {
            &mut self.light
        }
    }

    /// The object shown now (model or cube): its transform and material.
    pub fn shown(&self) -> &Object {
        &self.renderer.objects[self.shown_index()]
    }

    /// The object shown now, to change its material or transform.
    pub fn shown_mut(&mut self) -> &mut Object {
        let i = self.shown_index();
        &mut self.renderer.objects[i]
    }

    /// The mesh of the object shown now.
    pub fn shown_mesh(&self) -> &Mesh {
        self.renderer.mesh(self.shown().mesh)
    }

    /// Whether the meshes use normals recomputed by formula 8.1 (the cube always does: its file
    /// has none).
    pub fn recomputed_normals(&self) -> bool {
        self.renderer
            .mesh(self.renderer.objects[self.model].mesh)
            .computed_normals()
    }

    /// Switches every mesh between the file's normals and formula 8.1's (key N).
    pub fn set_recomputed_normals(&mut self, computed: bool) {
        for mesh in self.renderer.meshes_mut() {
            mesh.use_computed_normals(computed);
        }
    }

    fn shown_index(&self) -> usize {
        if self.show_cube {
            self.cube
        } else {
            self.model
        }
    }

    fn set_shown(&mut self, cube: bool) {
        self.show_cube = cube;
        let (model, cube_index) = (self.model, self.cube);
        self.renderer.objects[model].visible = !cube;
        self.renderer.objects[cube_index].visible = cube;
    }

    /// A one-line summary of the switches, printed after each key.
    pub fn status(&self) -> String {
        format!(
            "z-buffer {}, culling {}, random colours {}, components {:?}, normals {}, toon {}, roughness {:.1}, lights {}, sums {:?}",
            on_off(self.z_buffer),
            on_off(self.culling),
            on_off(self.random_colors),
            self.options.components,
            if self.recomputed_normals() { "formula 8.1" } else { "file" },
            on_off(self.options.toon),
            self.options.roughness,
            self.lights().len(),
            self.options.tone_map,
        )
    }

    /// Reacts to a key of [`CONTROLS`]; returns whether it was one.
    fn key(&mut self, key: Key) -> bool {
        match key {
            Key::Char('z') => self.z_buffer = !self.z_buffer,
            Key::Char('b') => self.culling = !self.culling,
            Key::Char('r') => self.random_colors = !self.random_colors,
            Key::Char('0') => self.options.components = Components::All,
            Key::Char('1') => self.options.components = Components::Ambient,
            Key::Char('2') => self.options.components = Components::Diffuse,
            Key::Char('3') => self.options.components = Components::Specular,
            Key::Char('n') => {
                let computed = !self.recomputed_normals();
                self.set_recomputed_normals(computed);
            }
            Key::Char('m') => self.set_shown(!self.show_cube),
            Key::Char('t') => self.options.toon = !self.options.toon,
            Key::Plus => {
                self.options.roughness = (self.options.roughness + ROUGHNESS_STEP).min(1.0)
            }
            Key::Minus => {
                self.options.roughness = (self.options.roughness - ROUGHNESS_STEP).max(0.0)
            }
            Key::Char('l') => self.several_lights = !self.several_lights,
            Key::Char('x') => self.options.tone_map = self.options.tone_map.next(),
            _ => return false,
        }
        true
    }
}

/// Loads a model, normalises it into [-1, 1]^3 (lab 4) and adds it as an object.
fn add_model(
    ctx: &Ctx,
    renderer: &mut Renderer,
    shader: &Shader,
    path: &std::path::Path,
) -> anyhow::Result<usize> {
    // Formula 8.1 for a model without normals (the cube), and for key N.
    let (mut mesh, material) = crate::normals::load_model(ctx, path)
        .with_context(|| format!("cannot load the model {}", path.display()))?;
    vjezba4::normalize(&mut mesh)
        .with_context(|| format!("the model {} has no extent", path.display()))?;
    let id = renderer.add_mesh(mesh);
    Ok(renderer.add(Object {
        material,
        ..Object::new(id, shader.clone())
    }))
}

/// A small cross of three lines, drawn at each light's position.
fn light_marker(ctx: &Ctx) -> anyhow::Result<Lines> {
    let mut lines = Lines::new(ctx.gl_rc())?;
    let s = 0.08;
    lines.set(
        &[
            Vec3::X * -s,
            Vec3::X * s,
            Vec3::Y * -s,
            Vec3::Y * s,
            Vec3::Z * -s,
            Vec3::Z * s,
        ],
        &[Vec3::ONE],
    );
    Ok(lines)
}

impl<M: Method> Exercise for ShadingDemo<M> {
    const TITLE: &'static str = M::TITLE;
    const CONTROLS: &'static [Control] = &CONTROLS;

    fn new(ctx: &mut Ctx) -> anyhow::Result<Self> {
        // Compiled once; only uniforms change per frame.
        let shader = ctx.load_shader(M::SHADERS)?;
        let marker_shader = ctx.load_shader(&["common/lines.vert", "common/lines.frag"])?;
        let mut renderer = Renderer::new();
        let model_path = ctx.model_path(DEFAULT_MODEL)?;
        let model = add_model(ctx, &mut renderer, &shader, &model_path)?;
        let cube_path = ctx.assets().resource(CUBE_MODEL)?;
        let cube = add_model(ctx, &mut renderer, &shader, &cube_path)?;
        let mut demo = ShadingDemo {
            camera: default_camera(),
            controls: FpsControls::default(),
            light: white_light(),
            coloured: coloured_lights(),
            several_lights: false,
            options: LightingOptions::default(),
            z_buffer: true,
            culling: true,
            random_colors: false,
            show_cube: false,
            renderer,
            model,
            cube,
            light_uniforms: LightArrayUniforms::default(),
            marker: light_marker(ctx)?,
            marker_shader,
            method: PhantomData,
        };
        demo.set_shown(false);
        Ok(demo)
    }

    fn input(&mut self, ctx: &mut Ctx, event: &Input) {
        if ctx.steer(&mut self.controls, event, &mut self.camera.transform) {
            return;
        }
        if let Input::KeyPress(key) = event {
            if self.key(*key) {
                ctx.say(self.status());
            }
        }
    }

    fn update(&mut self, ctx: &mut Ctx, dt: f32) {
        let moved_camera = self
            .controls
            .update(ctx.keys(), dt, &mut self.camera.transform);
        let axis = |plus, minus| ctx.keys().axis(plus, minus);
        let vertical = axis(Key::Up, Key::Down);
        let delta = if ctx.is_key_down(Key::Shift) {
            Vec3::new(axis(Key::Right, Key::Left), 0.0, -vertical)
        } else {
            Vec3::new(axis(Key::Right, Key::Left), vertical, 0.0)
        };
        if delta != Vec3::ZERO {
            self.moved_light()
                .transform
                .move_by(delta * LIGHT_SPEED * dt);
        }
        ctx.set_animating(moved_camera || delta != Vec3::ZERO);
    }

    fn render(&mut self, ctx: &mut Ctx) {
        let gl = ctx.gl();
        let (w, h) = ctx.size();
        // SAFETY: plain state changes and a clear on the current context.
        unsafe {
            gl.clear_color(CLEAR[0], CLEAR[1], CLEAR[2], 1.0);
            // BEGIN SOLUTION
            // task: the z-buffer: the depth test on while z_buffer is (key Z), so nearer triangles hide farther ones whatever their order in the file (chapter 8, z-spremnik)
            // starter: missing!();
            // starter: gl.disable(glow::DEPTH_TEST);
            if self.z_buffer {
                gl.enable(glow::DEPTH_TEST);
            } else {
                gl.disable(glow::DEPTH_TEST);
            }
            // END SOLUTION
            if self.culling {
                gl.enable(glow::CULL_FACE);
                gl.cull_face(glow::BACK);
            } else {
                gl.disable(glow::CULL_FACE);
            }
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
        let view = self.camera.view_matrix();
        let projection = self.camera.perspective_matrix(w, h);
        let eye = self.camera.transform.position;
        let lights: &[Light] = if self.several_lights {
            &self.coloured
        } else {
            std::slice::from_ref(&self.light)
        };
        let (names, options, random) = (&self.light_uniforms, &self.options, self.random_colors);
        // Lights, eye and switches once per frame per shader group; matrices and material once
        // per object (inside Renderer::draw).
        self.renderer.draw(&view, &projection, |shader| {
            names.apply(shader, lights);
            options.apply(shader);
            shader.set_vec3("u_eye", eye);
            shader.set_bool("u_random_colors", random);
        });
        self.marker_shader.bind();
        self.marker_shader.set_mat4("u_view", &view);
        self.marker_shader.set_mat4("u_projection", &projection);
        for light in lights {
            self.marker_shader
                .set_mat4("u_model", &Mat4::from_translation(light.transform.position));
            self.marker.draw(glow::LINES);
        }
    }
}
