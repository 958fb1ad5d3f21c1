//! Lab 10: shadow maps. Pass 1 renders the scene from each spotlight into its [`ShadowMap`] (depth
//! only, never shown); pass 2 renders from the camera, and the fragment shader compares the depth of
//! V'1 = pIzvor * vIzvor * mObjekt * V (formula 10.1) with the stored depth: a fragment farther from
//! the light than what the light saw is in shadow and gets the ambient term only.
//!
//! Extras on keys: the artefact fixes (constant depth bias, slope-scaled bias through
//! `glPolygonOffset`, front-face culling in the depth pass, 3x3 PCF), three spotlights in red,
//! green and blue, the shadow map shown in a corner (figure 10.2b), the map's resolution.

mod scene;

use std::rc::Rc;

use anyhow::Context as _;
use irg_core::app::{join_controls, Control, Ctx, Exercise, Input, Key};
use irg_core::gl::{GlError, GlObject, Shader};
use irg_core::glam::Vec3;
use irg_core::glow::{self, HasContext};
use irg_core::scene::{Camera, FpsControls, ShadowMap};

pub use scene::{rgb_spots, white_spot, Body, Scene, Spot};

/// Resolutions the `R` key cycles through.
pub const RESOLUTIONS: [u32; 4] = [256, 512, 1024, 2048];
/// The shadow map's default resolution.
pub const DEFAULT_RESOLUTION: u32 = 1024;
/// The clear colour: the dark of a theatre.
pub const CLEAR: [f32; 3] = [0.02, 0.02, 0.03];
/// The scene's ambient intensity Ia (one for the scene, so coloured spotlights do not tint the
/// shadows); ambient = Ia * ka, the texture replacing only kd (lab 9). White at full intensity:
/// the chapter's model keeps intensities in [0, 1], and the materials' own ka (0.1) make the
/// shadows dark, as in a theatre.
pub const AMBIENT: Vec3 = Vec3::splat(1.0);
/// Texture unit of the diffuse map; shadow map `i` uses unit `SHADOW_UNIT + i`.
const DIFFUSE_UNIT: u32 = 0;
const SHADOW_UNIT: u32 = 1;
/// Units per second of the light's movement.
pub const LIGHT_SPEED: f32 = 3.0;

/// The fixes of shadow-map artefacts the lectures name, each on a key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fixes {
    /// A constant depth bias in the comparison: removes acne, but too much detaches shadows from
    /// their casters (peter-panning).
    pub bias: bool,
    /// Slope-scaled bias in pass 1 (`glPolygonOffset`): more offset where a surface is steep to the
    /// light, where acne is worst.
    pub slope_bias: bool,
    /// Pass 1 draws only back faces: the stored depth is the far side of each closed body, so lit
    /// faces never compare against themselves.
    pub cull_front: bool,
    /// Percentage-closer filtering: the mean of 3x3 comparisons softens the texel staircase.
    pub pcf: bool,
}

impl Default for Fixes {
    fn default() -> Self {
        Fixes {
            bias: true,
            slope_bias: false,
            cull_front: false,
            pcf: true,
        }
    }
}

/// The exercise: scene, camera, spotlights and their shadow maps.
pub struct Vjezba10 {
    /// Meshes, textures and bodies.
    pub scene: Scene,
    /// The viewer (steered as in vjezba5a).
    pub camera: Camera,
    controls: FpsControls,
    /// The white spotlight of the base task.
    pub white: [Spot; 1],
    /// The red, green and blue spotlights of the extra task.
    pub rgb: [Spot; 3],
    /// Whether the three coloured spotlights light the scene instead of the white one (`L`).
    pub three_lights: bool,
    /// Whether pass 1 runs and pass 2 tests against it (`X`); off, every point in a cone is lit.
    pub shadows: bool,
    /// Whether the first active light's shadow map is shown in the top-right corner (`M`).
    pub show_map: bool,
    /// The artefact fixes.
    pub fixes: Fixes,
    /// The constant bias in window depth (0..1) used when [`Fixes::bias`] is on.
    pub bias: f32,
    /// The shadow maps' resolution; a change takes effect (reallocates) at the next frame.
    pub resolution: u32,
    maps: Vec<ShadowMap>,
    scene_shader: Shader,
    depth_shader: Shader,
    overlay_shader: Shader,
    empty_vao: glow::VertexArray,
    gl: Rc<glow::Context>,
}

impl Vjezba10 {
    /// The spotlights lighting the scene now.
    pub fn active_spots(&self) -> &[Spot] {
        if self.three_lights {
            &self.rgb
        } else {
            &self.white
        }
    }

    /// The shadow maps, one per active light.
    pub fn maps(&self) -> &[ShadowMap] {
        &self.maps
    }

    /// One map per active light: the single white light does not pay for three.
    fn allocate_maps(&mut self, ctx: &Ctx) -> anyhow::Result<()> {
        self.maps = (0..self.active_spots().len())
            .map(|_| ShadowMap::new(ctx.gl_rc(), self.resolution))
            .collect::<Result<_, _>>()?;
        Ok(())
    }

    /// Pass 1: the scene from each light, depth only, into its map.
    fn depth_pass(&self, ctx: &Ctx) {
        let gl = ctx.gl();
        // BEGIN SOLUTION
        // task: against acne in pass 1: with fixes.cull_front only back faces are drawn (glCullFace(GL_FRONT)), with fixes.slope_bias glPolygonOffset adds a slope-scaled offset (10.2, extra task: the artefacts, 1.0 point)
        // starter: missing!();
        // SAFETY: plain state changes; undone below.
        unsafe {
            if self.fixes.cull_front {
                gl.enable(glow::CULL_FACE);
                gl.cull_face(glow::FRONT);
            }
            if self.fixes.slope_bias {
                // factor scales with the depth slope of the polygon, units adds a few depth steps.
                gl.enable(glow::POLYGON_OFFSET_FILL);
                gl.polygon_offset(2.0, 4.0);
            }
        }
        // END SOLUTION
        self.depth_shader.bind();
        for (spot, map) in self.active_spots().iter().zip(&self.maps) {
            map.begin(gl);
            // BEGIN SOLUTION
            // task: pass 1 into the light's map (bound by begin): the light's view and projection matrices vIzvor, pIzvor, then every body with its model matrix (10.2, "Prvo iscrtavanje", formula 10.1)
            // starter: missing!();
            // starter: let _ = spot;
            self.depth_shader
                .set_mat4("u_light_view", &spot.view.view_matrix());
            self.depth_shader
                .set_mat4("u_light_projection", &spot.view.projection_matrix());
            for body in &self.scene.bodies {
                self.depth_shader
                    .set_mat4("u_model", &body.transform.model_matrix());
                self.scene.meshes[body.mesh].draw();
            }
            // END SOLUTION
        }
        // SAFETY: restores the defaults pass 2 expects.
        unsafe {
            gl.disable(glow::CULL_FACE);
            gl.cull_face(glow::BACK);
            gl.disable(glow::POLYGON_OFFSET_FILL);
        }
    }

    /// Pass 2: the scene from the camera, each fragment tested against every active light's map.
    fn camera_pass(&self, ctx: &Ctx) {
        let (w, h) = ctx.size();
        let s = &self.scene_shader;
        s.bind();
        s.set_mat4("u_view", &self.camera.view_matrix());
        s.set_mat4("u_projection", &self.camera.perspective_matrix(w, h));
        s.set_vec3("u_eye", self.camera.transform.position);
        s.set_vec3("u_ambient", AMBIENT);
        s.set_bool("u_shadows", self.shadows);
        s.set_bool("u_pcf", self.fixes.pcf);
        s.set_f32("u_bias", if self.fixes.bias { self.bias } else { 0.0 });
        s.set_i32("u_diffuse_map", DIFFUSE_UNIT as i32);
        let spots = self.active_spots();
        s.set_i32("u_spot_count", spots.len() as i32);
        for (i, (spot, map)) in spots.iter().zip(&self.maps).enumerate() {
            let [light_view, light_projection, position, direction, cos_cutoff, diffuse, specular, sampler] =
                SPOT_UNIFORMS[i];
            // BEGIN SOLUTION
            // task: pass 2 also gets each light's view and projection matrices (vIzvor, pIzvor of formula 10.1) and its shadow map on texture unit SHADOW_UNIT + i (glActiveTexture) for the sampler (10.2, "Drugo iscrtavanje")
            // starter: missing!();
            // starter: let _ = (light_view, light_projection, sampler, map);
            s.set_mat4(light_view, &spot.view.view_matrix());
            s.set_mat4(light_projection, &spot.view.projection_matrix());
            s.set_i32(sampler, (SHADOW_UNIT + i as u32) as i32);
            map.bind_depth(SHADOW_UNIT + i as u32);
            // END SOLUTION
            s.set_vec3(position, spot.view.position);
            s.set_vec3(direction, spot.view.axis());
            s.set_f32(cos_cutoff, spot.view.cutoff.cos());
            s.set_vec3(diffuse, spot.diffuse);
            s.set_vec3(specular, spot.specular);
        }
        for body in &self.scene.bodies {
            let model = body.transform.model_matrix();
            s.set_mat4("u_model", &model);
            s.set_mat3("u_normal_matrix", &irg_core::math::normal_matrix(&model));
            body.material.apply(s);
            s.set_bool("u_textured", body.texture.is_some());
            if let Some(t) = body.texture {
                self.scene.textures[t].bind(DIFFUSE_UNIT);
            }
            self.scene.meshes[body.mesh].draw();
        }
    }

    /// Figure 10.2b: the first active light's map in the top-right corner, linearised.
    fn draw_overlay(&self, ctx: &Ctx) {
        let (w, h) = ctx.size();
        let side = (h / 3).min(w / 3) as i32;
        let gl = ctx.gl();
        let (Some(spot), Some(map)) = (self.active_spots().first(), self.maps.first()) else {
            return;
        };
        self.overlay_shader.bind();
        self.overlay_shader.set_i32("u_depth", SHADOW_UNIT as i32);
        self.overlay_shader.set_f32("u_near", spot.view.near);
        self.overlay_shader.set_f32("u_far", spot.view.far);
        // Twice the distance to the aim point: the floor around it stays grey, not black.
        let shown_far = 2.0 * (spot.target - spot.view.position).length();
        self.overlay_shader
            .set_f32("u_shown_far", shown_far.min(spot.view.far));
        map.bind_depth(SHADOW_UNIT);
        // SAFETY: draws 4 vertices generated from gl_VertexID with an empty VAO (core profile
        // needs one bound); the viewport and depth test are restored.
        unsafe {
            gl.viewport(w as i32 - side, h as i32 - side, side, side);
            gl.disable(glow::DEPTH_TEST);
            gl.bind_vertex_array(Some(self.empty_vao));
            gl.draw_arrays(glow::TRIANGLE_STRIP, 0, 4);
            gl.enable(glow::DEPTH_TEST);
        }
        ctx.bind_screen();
    }
}

/// Uniform names of each light, built once (no formatting per frame): view, projection, position,
/// direction, cos of the cutoff, diffuse, specular, shadow sampler.
const SPOT_UNIFORMS: [[&str; 8]; 3] = [
    [
        "u_light_view[0]",
        "u_light_projection[0]",
        "u_spots[0].position",
        "u_spots[0].direction",
        "u_spots[0].cos_cutoff",
        "u_spots[0].diffuse",
        "u_spots[0].specular",
        "u_shadow_map0",
    ],
    [
        "u_light_view[1]",
        "u_light_projection[1]",
        "u_spots[1].position",
        "u_spots[1].direction",
        "u_spots[1].cos_cutoff",
        "u_spots[1].diffuse",
        "u_spots[1].specular",
        "u_shadow_map1",
    ],
    [
        "u_light_view[2]",
        "u_light_projection[2]",
        "u_spots[2].position",
        "u_spots[2].direction",
        "u_spots[2].cos_cutoff",
        "u_spots[2].diffuse",
        "u_spots[2].specular",
        "u_shadow_map2",
    ],
];

/// The lab's own keys, after the camera's.
const OWN_CONTROLS: &[Control] = &[
    Control {
        keys: "arrows, +/-",
        action: "move the light(s): x/z, up/down (they stay aimed)",
    },
    Control {
        keys: "L",
        action: "one white spotlight / three red, green, blue ones",
    },
    Control {
        keys: "X",
        action: "shadows on/off (off: pass 1 skipped)",
    },
    Control {
        keys: "M",
        action: "show the shadow map in the top-right corner",
    },
    Control {
        keys: "B",
        action: "constant depth bias on/off (acne vs peter-panning)",
    },
    Control {
        keys: "O",
        action: "slope-scaled bias (glPolygonOffset) in pass 1 on/off",
    },
    Control {
        keys: "C",
        action: "cull front faces in pass 1 on/off",
    },
    Control {
        keys: "P",
        action: "PCF 3x3 filtering on/off",
    },
    Control {
        keys: "R",
        action: "shadow map resolution 256/512/1024/2048",
    },
];

/// The camera of lab 5, then the lab's own keys.
const CONTROLS: [Control; FpsControls::HELP.len() + OWN_CONTROLS.len()] =
    join_controls(&[FpsControls::HELP, OWN_CONTROLS]);

impl Exercise for Vjezba10 {
    const TITLE: &'static str = "vjezba10: shadow maps";
    const SIZE: (u32, u32) = (1280, 720);
    const CONTROLS: &'static [Control] = &CONTROLS;

    fn new(ctx: &mut Ctx) -> anyhow::Result<Self> {
        let head = ctx.model_path("glava/glava.obj")?;
        let scene = Scene::load(ctx, &head)
            .with_context(|| format!("loading the scene with {}", head.display()))?;
        // The head is the one model a user may swap; the rest of figure 10.1 is generated.
        ctx.say(format!("head: {}", head.display()));
        let scene_shader = ctx.load_shader(&["vjezba10/scene.vert", "vjezba10/scene.frag"])?;
        let depth_shader = ctx.load_shader(&["vjezba10/depth.vert", "vjezba10/depth.frag"])?;
        let overlay_shader =
            ctx.load_shader(&["vjezba10/overlay.vert", "vjezba10/overlay.frag"])?;
        // SAFETY: creates an empty VAO on the current context.
        let empty_vao = unsafe { ctx.gl().create_vertex_array() }
            .map_err(GlError::creating(GlObject::VertexArray))?;
        let mut exercise = Vjezba10 {
            scene,
            camera: Camera::looking_at(
                Vec3::new(0.0, 6.5, 10.0),
                Vec3::new(0.0, 0.5, 0.0),
                Vec3::Y,
            ),
            controls: FpsControls {
                speed: 4.0,
                ..FpsControls::default()
            },
            white: [white_spot()],
            rgb: rgb_spots(),
            three_lights: false,
            shadows: true,
            show_map: false,
            fixes: Fixes::default(),
            bias: 0.0015,
            resolution: DEFAULT_RESOLUTION,
            maps: Vec::new(),
            scene_shader,
            depth_shader,
            overlay_shader,
            empty_vao,
            gl: Rc::clone(ctx.gl_rc()),
        };
        exercise.allocate_maps(ctx)?;
        Ok(exercise)
    }

    fn input(&mut self, ctx: &mut Ctx, event: &Input) {
        if ctx.steer(&mut self.controls, event, &mut self.camera.transform) {
            return;
        }
        let Input::KeyPress(key) = event else { return };
        match key {
            Key::Char('l') => self.three_lights = !self.three_lights,
            Key::Char('x') => self.shadows = !self.shadows,
            Key::Char('m') => self.show_map = !self.show_map,
            Key::Char('b') => self.fixes.bias = !self.fixes.bias,
            Key::Char('o') => self.fixes.slope_bias = !self.fixes.slope_bias,
            Key::Char('c') => self.fixes.cull_front = !self.fixes.cull_front,
            Key::Char('p') => self.fixes.pcf = !self.fixes.pcf,
            Key::Char('r') => {
                let next = RESOLUTIONS
                    .iter()
                    .position(|&r| r == self.resolution)
                    .map_or(0, |i| i + 1);
                self.resolution = RESOLUTIONS[next % RESOLUTIONS.len()];
            }
            _ => {}
        }
    }

    fn update(&mut self, ctx: &mut Ctx, dt: f32) {
        let camera_moved = self
            .controls
            .update(ctx.keys(), dt, &mut self.camera.transform);
        let axis = |plus, minus| ctx.keys().axis(plus, minus);
        let delta = Vec3::new(
            axis(Key::Right, Key::Left),
            axis(Key::Plus, Key::Minus),
            axis(Key::Down, Key::Up),
        ) * LIGHT_SPEED
            * dt;
        let light_moved = delta != Vec3::ZERO;
        if light_moved {
            for spot in self.white.iter_mut().chain(self.rgb.iter_mut()) {
                spot.move_by(delta);
            }
        }
        ctx.set_animating(camera_moved || light_moved);
    }

    fn render(&mut self, ctx: &mut Ctx) {
        let stale = self.maps.len() != self.active_spots().len()
            || self
                .maps
                .first()
                .is_some_and(|m| m.resolution() != self.resolution);
        if stale {
            if let Err(e) = self.allocate_maps(ctx) {
                eprintln!("error: {e:#}; keeping the old shadow maps");
                // The old maps are still there: a failed allocation replaces nothing.
                self.resolution = self
                    .maps
                    .first()
                    .map_or(DEFAULT_RESOLUTION, ShadowMap::resolution);
            }
        }
        let gl = ctx.gl();
        // SAFETY: plain state changes.
        unsafe { gl.enable(glow::DEPTH_TEST) };
        if self.shadows || self.show_map {
            self.depth_pass(ctx);
        }
        ctx.bind_screen();
        // SAFETY: clears the screen bound just above.
        unsafe {
            gl.clear_color(CLEAR[0], CLEAR[1], CLEAR[2], 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
        self.camera_pass(ctx);
        if self.show_map {
            self.draw_overlay(ctx);
        }
    }
}

impl Drop for Vjezba10 {
    fn drop(&mut self) {
        // The meshes, textures and maps delete themselves; the VAO is ours.
        // SAFETY: the VAO belongs to this exercise and is not used afterwards.
        unsafe { self.gl.delete_vertex_array(self.empty_vao) };
    }
}
