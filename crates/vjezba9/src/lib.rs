//! Lab 9: textures. The robot head is lit per fragment by the Phong model (as in vjezba8c), with
//! its UVs as a vertex attribute; the fragment shader takes the diffuse colour from the `map_Kd`
//! texture (`sampler2D`, `texture()`) instead of Kd.
//!
//! Extras on keys, each reading one more map the `.mtl` names: ambient occlusion (`map_Ka`,
//! `_Ao.png`) darkens the ambient term in creases; glossiness (`map_Ns`) sets the specular exponent
//! per texel; normal mapping (`norm`, `_Normal.png`) bends the normal in the tangent frame the
//! import computed; parallax mapping (`map_bump`, `_Height.png`) shifts the UVs toward the viewer
//! where the surface is high. `V` shows the unmapped head beside the mapped one.

use std::path::Path;
use std::rc::Rc;

use anyhow::Context as _;
use irg_core::app::{join_controls, Control, Ctx, Exercise, Input, Key};
use irg_core::assets::import::{MaterialData, TextureKind};
use irg_core::gl::{Shader, Texture, Viewport};
use irg_core::glam::Vec3;
use irg_core::glow::{self, HasContext};
use irg_core::scene::{Camera, FpsControls, Light, LightUniforms, Material, Mesh, Transform};

/// The clear colour.
pub const CLEAR: [f32; 3] = [0.1, 0.1, 0.12];
/// Radians per second the arrows turn the head.
pub const TURN_SPEED: f32 = 1.5;

/// Which maps are in use; every field is one key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Maps {
    /// The diffuse texture replaces Kd (the lab's task; `T`).
    pub diffuse: bool,
    /// Ambient occlusion multiplies the ambient term (`1`).
    pub ao: bool,
    /// Glossiness sets the specular exponent (`2`).
    pub gloss: bool,
    /// The normal map replaces the interpolated normal (`3`).
    pub normal: bool,
    /// Parallax mapping offsets the UVs by the height map (`4`).
    pub parallax: bool,
}

impl Maps {
    /// Only the diffuse texture: the lab's base task.
    pub const BASE: Maps = Maps {
        diffuse: true,
        ao: false,
        gloss: false,
        normal: false,
        parallax: false,
    };
    /// Nothing: Phong with the material's Kd, as in vjezba8c.
    pub const NONE: Maps = Maps {
        diffuse: false,
        ao: false,
        gloss: false,
        normal: false,
        parallax: false,
    };
    /// Every map.
    pub const ALL: Maps = Maps {
        diffuse: true,
        ao: true,
        gloss: true,
        normal: true,
        parallax: true,
    };
}

/// The textures of the head's material, one per kind; a map the material does not name (or whose
/// file is missing) is a 1x1 neutral stand-in, so its switch changes nothing instead of breaking.
struct Textures {
    diffuse: Texture,
    ao: Texture,
    gloss: Texture,
    normal: Texture,
    height: Texture,
}

/// Texture units, one per map, and the sampler names set to them.
const UNITS: [(u32, &str); 5] = [
    (0, "u_diffuse_map"),
    (1, "u_ao_map"),
    (2, "u_gloss_map"),
    (3, "u_normal_map"),
    (4, "u_height_map"),
];

impl Textures {
    fn load(gl: &Rc<glow::Context>, material: &MaterialData) -> anyhow::Result<Textures> {
        let map = |kind: TextureKind, neutral: [u8; 4]| -> anyhow::Result<Texture> {
            Ok(match material.texture(kind) {
                Some(path) => Texture::load_or_fallback(gl, path),
                None => Texture::solid(gl, neutral)?,
            })
        };
        Ok(Textures {
            // White times nothing: with no map_Kd the switch leaves Kd (see the shader).
            diffuse: map(TextureKind::Diffuse, [255; 4])?,
            ao: map(TextureKind::Ambient, [255; 4])?,
            gloss: map(TextureKind::Shininess, [128, 128, 128, 255])?,
            // The tangent-space "straight up" normal (0, 0, 1) encoded as 0.5 * n + 0.5.
            normal: map(TextureKind::Normals, [128, 128, 255, 255])?,
            height: map(TextureKind::Height, [128, 128, 128, 255])?,
        })
    }

    fn bind(&self, shader: &Shader) {
        for (texture, (unit, name)) in [
            &self.diffuse,
            &self.ao,
            &self.gloss,
            &self.normal,
            &self.height,
        ]
        .into_iter()
        .zip(UNITS)
        {
            texture.bind(unit);
            shader.set_i32(name, unit as i32);
        }
    }
}

/// The exercise: the head, its maps, a light, the camera.
pub struct Vjezba9 {
    mesh: Mesh,
    /// The head's material from the `.mtl`.
    pub material: Material,
    /// Whether the material names a `map_Kd` (without one, `T` has nothing to show).
    pub has_diffuse_map: bool,
    textures: Textures,
    /// Maps in use on the (right-hand) head.
    pub maps: Maps,
    /// The unmapped head on the left, the mapped one on the right (`V`).
    pub side_by_side: bool,
    /// How far parallax mapping shifts the UVs at full height, in UV units.
    pub parallax_scale: f32,
    /// The head's placement (the arrows turn it).
    pub head: Transform,
    /// The viewer.
    pub camera: Camera,
    controls: FpsControls,
    /// The point light (chapter 8's Ia, Id, Is).
    pub light: Light,
    light_names: LightUniforms,
    shader: Shader,
}

impl Vjezba9 {
    /// Imports the model, normalises it into [-1, 1]^3 (lab 4) and loads its maps.
    fn load_head(ctx: &Ctx, path: &Path) -> anyhow::Result<(Mesh, Material, Textures, bool)> {
        // A missing texture is only a warning; the head keeps its material colour.
        let (mut mesh, material) = Mesh::load_with_material(ctx.gl_rc(), path)?;
        mesh.normalize()?;
        let textures = Textures::load(ctx.gl_rc(), &material)?;
        let has_diffuse = material.texture(TextureKind::Diffuse).is_some();
        Ok((mesh, Material::from(&material), textures, has_diffuse))
    }

    fn draw_head(&self, viewport: Viewport, maps: Maps, ctx: &Ctx) {
        viewport.apply(ctx.gl());
        let s = &self.shader;
        let projection = self
            .camera
            .perspective_matrix(viewport.width as u32, viewport.height as u32);
        s.set_mat4("u_projection", &projection);
        s.set_bool("u_use_diffuse_map", maps.diffuse && self.has_diffuse_map);
        s.set_bool("u_use_ao", maps.ao);
        s.set_bool("u_use_gloss", maps.gloss);
        s.set_bool("u_use_normal_map", maps.normal);
        s.set_bool("u_use_parallax", maps.parallax);
        self.mesh.draw();
    }
}

/// The lab's own keys, after the camera's.
const OWN_CONTROLS: &[Control] = &[
    Control {
        keys: "Left/Right",
        action: "turn the head",
    },
    Control {
        keys: "T",
        action: "diffuse texture (map_Kd) on/off: off is Kd, as in vjezba8c",
    },
    Control {
        keys: "1",
        action: "ambient occlusion map (_Ao.png) on/off",
    },
    Control {
        keys: "2",
        action: "glossiness map (_Glossiness.png) on/off",
    },
    Control {
        keys: "3",
        action: "normal map (_Normal.png) on/off",
    },
    Control {
        keys: "4",
        action: "parallax mapping (_Height.png) on/off",
    },
    Control {
        keys: "V",
        action: "side by side: unmapped left, mapped right",
    },
];

/// The camera of lab 5, then the lab's own keys.
const CONTROLS: [Control; FpsControls::HELP.len() + OWN_CONTROLS.len()] =
    join_controls(&[FpsControls::HELP, OWN_CONTROLS]);

impl Exercise for Vjezba9 {
    const TITLE: &'static str = "vjezba9: textures";
    const CONTROLS: &'static [Control] = &CONTROLS;

    fn new(ctx: &mut Ctx) -> anyhow::Result<Self> {
        let path = ctx.model_path("glava/glava.obj")?;
        let (mesh, material, textures, has_diffuse_map) = Self::load_head(ctx, &path)
            .with_context(|| format!("loading the head {}", path.display()))?;
        let shader = ctx.load_shader(&["vjezba9/textured.vert", "vjezba9/textured.frag"])?;
        // The chapter's model keeps intensities in [0, 1]: a white light of full intensity, and
        // the ambient term Ia * ka with the material's own ka (0.1 in the course's .mtl).
        let light = Light::default();
        Ok(Vjezba9 {
            mesh,
            material,
            has_diffuse_map,
            textures,
            maps: Maps::BASE,
            side_by_side: false,
            parallax_scale: 0.012,
            head: Transform::default(),
            camera: Camera::looking_at(Vec3::new(0.6, 0.6, 3.0), Vec3::ZERO, Vec3::Y),
            controls: FpsControls::default(),
            light,
            light_names: LightUniforms::new("u_light"),
            shader,
        })
    }

    fn input(&mut self, ctx: &mut Ctx, event: &Input) {
        if ctx.steer(&mut self.controls, event, &mut self.camera.transform) {
            return;
        }
        let Input::KeyPress(key) = event else { return };
        let m = &mut self.maps;
        match key {
            Key::Char('t') => m.diffuse = !m.diffuse,
            Key::Char('1') => m.ao = !m.ao,
            Key::Char('2') => m.gloss = !m.gloss,
            Key::Char('3') => m.normal = !m.normal,
            Key::Char('4') => m.parallax = !m.parallax,
            Key::Char('v') => self.side_by_side = !self.side_by_side,
            _ => {}
        }
    }

    fn update(&mut self, ctx: &mut Ctx, dt: f32) {
        let moved = self
            .controls
            .update(ctx.keys(), dt, &mut self.camera.transform);
        let turn = ctx.keys().axis(Key::Right, Key::Left);
        if turn != 0.0 {
            self.head.rotate(Vec3::Y, turn * TURN_SPEED * dt);
        }
        ctx.set_animating(moved || turn != 0.0);
    }

    fn render(&mut self, ctx: &mut Ctx) {
        let gl = ctx.gl();
        // SAFETY: plain state changes on the screen the runner bound.
        unsafe {
            gl.enable(glow::DEPTH_TEST);
            gl.clear_color(CLEAR[0], CLEAR[1], CLEAR[2], 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
        let s = &self.shader;
        s.bind();
        let model = self.head.model_matrix();
        s.set_mat4("u_model", &model);
        s.set_mat3("u_normal_matrix", &irg_core::math::normal_matrix(&model));
        s.set_mat4("u_view", &self.camera.view_matrix());
        s.set_vec3("u_eye", self.camera.transform.position);
        s.set_f32("u_parallax_scale", self.parallax_scale);
        self.material.apply(s);
        self.light.apply(s, &self.light_names);
        self.textures.bind(s);
        let (w, h) = ctx.size();
        let (w, h) = (w as i32, h as i32);
        if self.side_by_side {
            self.draw_head(
                Viewport {
                    x: 0,
                    y: 0,
                    width: w / 2,
                    height: h,
                },
                Maps::NONE,
                ctx,
            );
            self.draw_head(
                Viewport {
                    x: w / 2,
                    y: 0,
                    width: w - w / 2,
                    height: h,
                },
                self.maps,
                ctx,
            );
            ctx.bind_screen();
        } else {
            self.draw_head(
                Viewport {
                    x: 0,
                    y: 0,
                    width: w,
                    height: h,
                },
                self.maps,
                ctx,
            );
        }
    }
}
