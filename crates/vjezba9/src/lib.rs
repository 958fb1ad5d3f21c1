//! Lab 9: textures. The robot head is lit per fragment by the Phong model (as in vjezba8c), with
//! its UVs as a vertex attribute; the fragment shader takes the diffuse colour from the `map_Kd`
//! texture (`sampler2D`, `texture()`) instead of Kd.
//!
//! Extras on keys, each reading one more map the `.mtl` names: ambient occlusion (`map_Ka`,
//! `_Ao.png`) darkens the ambient term in creases; glossiness (`map_Ns`) sets the specular exponent
//! per texel; normal mapping (`norm`, `_Normal.png`) bends the normal in the tangent frame the
//! import computed; parallax mapping (`map_bump`, `_Height.png`) shifts the UVs toward the viewer
//! where the surface is high. `V` shows the unmapped head beside the mapped one. The course's own
//! `.mtl` names none of these: a map the material lacks is taken by the course's file name beside
//! the diffuse texture, or its key says which `.mtl` line would add it.

use std::path::{Path, PathBuf};
use std::rc::Rc;

use anyhow::Context as _;
use irg_core::app::{join_controls, on_off, Control, Ctx, Exercise, Input, Key};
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

/// One extra map of lab 9, in key order `1` to `4`: what it is called, the `.mtl` keyword that
/// names it (the manual's extras tell students to add these lines), the file name the course's
/// robot head gives it, and its neutral stand-in (a texel that changes nothing).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExtraMap {
    /// Its key.
    pub key: char,
    /// For messages.
    pub name: &'static str,
    /// What the import calls it.
    pub kind: TextureKind,
    /// The `.mtl` keyword.
    pub keyword: &'static str,
    /// The course's file name (`glava/textures/`).
    pub course_file: &'static str,
    neutral: [u8; 4],
}

/// The extra maps: ambient occlusion, glossiness, normal map, height (parallax).
pub const EXTRA_MAPS: [ExtraMap; 4] = [
    ExtraMap {
        key: '1',
        name: "ambient occlusion",
        kind: TextureKind::Ambient,
        keyword: "map_Ka",
        course_file: "_Ao.png",
        neutral: [255; 4],
    },
    ExtraMap {
        key: '2',
        name: "glossiness",
        kind: TextureKind::Shininess,
        keyword: "map_Ns",
        course_file: "_Glossiness.png",
        neutral: [128, 128, 128, 255],
    },
    ExtraMap {
        key: '3',
        name: "normal map",
        kind: TextureKind::Normals,
        keyword: "norm",
        course_file: "_Normal.png",
        // The tangent-space "straight up" normal (0, 0, 1) encoded as 0.5 * n + 0.5.
        neutral: [128, 128, 255, 255],
    },
    ExtraMap {
        key: '4',
        name: "parallax (height map)",
        kind: TextureKind::Height,
        keyword: "map_bump",
        course_file: "_Height.png",
        neutral: [128, 128, 128, 255],
    },
];

/// Where a map's file came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MapSource {
    /// The material names it.
    Material(PathBuf),
    /// The material names none, but a file with the course's name lies beside the diffuse
    /// texture, as in the course's own folder.
    CourseName(PathBuf),
    /// Neither (or the file does not load): the key has nothing to switch on.
    Missing,
}

impl MapSource {
    /// The map of `extra` for `material`: the material's own, else the course's file beside the
    /// diffuse texture.
    pub fn find(material: &MaterialData, extra: &ExtraMap) -> MapSource {
        if let Some(path) = material.texture(extra.kind) {
            return MapSource::Material(path.to_path_buf());
        }
        let beside = material
            .texture(TextureKind::Diffuse)
            .and_then(Path::parent)
            .map(|dir| dir.join(extra.course_file));
        match beside {
            Some(path) if path.is_file() => MapSource::CourseName(path),
            _ => MapSource::Missing,
        }
    }
}

/// The textures of the head's material, one per kind; a map with no file (or one that does not
/// load) is a 1x1 neutral stand-in, so drawing never needs to ask.
struct Textures {
    diffuse: Texture,
    /// In the order of [`EXTRA_MAPS`].
    extras: Vec<Texture>,
}

/// Texture units, one per map, and the sampler names set to them.
const UNITS: [(u32, &str); 5] = [
    (0, "u_diffuse_map"),
    (1, "u_ao_map"),
    (2, "u_gloss_map"),
    (3, "u_normal_map"),
    (4, "u_height_map"),
];

/// A texture from `path`, or `None` with a warning that names the file and what failed.
fn load_texture(gl: &Rc<glow::Context>, path: &Path) -> Option<Texture> {
    Texture::from_file(gl, path)
        .map_err(|e| eprintln!("warning: {e}; the map is left out"))
        .ok()
}

impl Textures {
    /// Loads the maps `sources` name (diffuse first); a source whose file fails to load becomes
    /// [`MapSource::Missing`].
    fn load(
        gl: &Rc<glow::Context>,
        diffuse: &mut Option<PathBuf>,
        sources: &mut [MapSource; 4],
    ) -> anyhow::Result<Textures> {
        let diffuse_texture = match diffuse.as_deref().and_then(|p| load_texture(gl, p)) {
            Some(t) => t,
            None => {
                *diffuse = None;
                // White times nothing: with no map_Kd the switch leaves Kd (see the shader).
                Texture::solid(gl, [255; 4])?
            }
        };
        let mut extras = Vec::with_capacity(4);
        for (source, extra) in sources.iter_mut().zip(&EXTRA_MAPS) {
            let loaded = match source {
                MapSource::Material(p) | MapSource::CourseName(p) => load_texture(gl, p),
                MapSource::Missing => None,
            };
            extras.push(match loaded {
                Some(t) => t,
                None => {
                    *source = MapSource::Missing;
                    Texture::solid(gl, extra.neutral)?
                }
            });
        }
        Ok(Textures {
            diffuse: diffuse_texture,
            extras,
        })
    }

    fn bind(&self, shader: &Shader) {
        for (texture, (unit, name)) in std::iter::once(&self.diffuse)
            .chain(&self.extras)
            .zip(UNITS)
        {
            texture.bind(unit);
            shader.set_i32(name, unit as i32);
        }
    }
}

/// What the console says about a map the material lacks: the `.mtl` line that would add it.
#[derive(Debug, Clone)]
struct MissingMapHint {
    /// The material's name (`newmtl`).
    material: String,
    /// Where the course keeps its maps, relative to the `.mtl`: the diffuse texture's folder.
    folder: String,
    /// The `.mtl` file beside the model, if there is one of the model's name.
    mtl: Option<String>,
}

impl MissingMapHint {
    fn new(model: &Path, material: &MaterialData) -> Self {
        let model_dir = model.parent().unwrap_or(Path::new(""));
        let dir = material
            .texture(TextureKind::Diffuse)
            .and_then(Path::parent)
            .map(Path::to_path_buf)
            .or_else(|| Some(model_dir.join("textures")).filter(|d| d.is_dir()));
        // Forward slashes: the import reads them on every system (and backslashes too).
        let folder = dir
            .and_then(|d| d.strip_prefix(model_dir).ok().map(Path::to_path_buf))
            .map(|rel| {
                rel.components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .map(|c| c + "/")
                    .collect::<String>()
            })
            .unwrap_or_default();
        let mtl = model
            .with_extension("mtl")
            .is_file()
            .then(|| model.with_extension("mtl"))
            .and_then(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()));
        MissingMapHint {
            material: material.name.clone(),
            folder,
            mtl,
        }
    }

    /// One line: what is missing and the exact line to add.
    fn line(&self, name: &str, key: char, keyword: &str, file: &str) -> String {
        let target = match &self.mtl {
            Some(mtl) => format!("under `newmtl {}` in {mtl}", self.material),
            None => format!("to material `{}` in the model's .mtl", self.material),
        };
        format!(
            "{name} ({}): unavailable, the material names no {keyword} map; add the line `{keyword} {}{file}` {target}",
            key.to_ascii_uppercase(),
            self.folder
        )
    }
}

/// The exercise: the head, its maps, a light, the camera.
pub struct Vjezba9 {
    mesh: Mesh,
    /// The head's material from the `.mtl`.
    pub material: Material,
    /// Which maps have a file: the switches of the others say so instead of turning on.
    pub available: Maps,
    /// Where each extra map came from, in the order of [`EXTRA_MAPS`].
    pub sources: [MapSource; 4],
    hint: MissingMapHint,
    /// Maps whose missing-map hint was printed (it is printed once).
    hinted: Maps,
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
    /// Switches one map, or says why it cannot be switched on.
    fn switch(&mut self, ctx: &mut Ctx, key: char) {
        let (name, hint) = match EXTRA_MAPS.iter().find(|e| e.key == key) {
            Some(e) => (e.name, (e.keyword, e.course_file)),
            None => ("diffuse texture", ("map_Kd", "_Diffuse.png")),
        };
        let (available, on, hinted) = match key {
            '1' => (self.available.ao, &mut self.maps.ao, &mut self.hinted.ao),
            '2' => (
                self.available.gloss,
                &mut self.maps.gloss,
                &mut self.hinted.gloss,
            ),
            '3' => (
                self.available.normal,
                &mut self.maps.normal,
                &mut self.hinted.normal,
            ),
            '4' => (
                self.available.parallax,
                &mut self.maps.parallax,
                &mut self.hinted.parallax,
            ),
            _ => (
                self.available.diffuse,
                &mut self.maps.diffuse,
                &mut self.hinted.diffuse,
            ),
        };
        if available {
            *on = !*on;
            ctx.say(format!("{name}: {}", on_off(*on)));
        } else if std::mem::replace(hinted, true) {
            ctx.say(format!("{name}: unavailable"));
        } else {
            ctx.say(self.hint.line(name, key, hint.0, hint.1));
        }
    }

    fn draw_head(&self, viewport: Viewport, maps: Maps, ctx: &Ctx) {
        viewport.apply(ctx.gl());
        let s = &self.shader;
        let projection = self
            .camera
            .perspective_matrix(viewport.width as u32, viewport.height as u32);
        s.set_mat4("u_projection", &projection);
        s.set_bool("u_use_diffuse_map", maps.diffuse && self.available.diffuse);
        s.set_bool("u_use_ao", maps.ao);
        s.set_bool("u_use_gloss", maps.gloss);
        s.set_bool("u_use_normal_map", maps.normal);
        s.set_bool("u_use_parallax", maps.parallax);
        self.mesh.draw();
    }
}

/// The console's first lines: which model and maps are in use, and each map taken by the course's
/// file name rather than from the material.
fn say_what_was_loaded(
    ctx: &mut Ctx,
    model: &Path,
    material: &str,
    available: Maps,
    sources: &[MapSource; 4],
) {
    let mut maps: Vec<&str> = Vec::new();
    if available.diffuse {
        maps.push("diffuse");
    }
    for (source, extra) in sources.iter().zip(&EXTRA_MAPS) {
        if *source != MapSource::Missing {
            maps.push(extra.name);
        }
    }
    let maps = if maps.is_empty() {
        "none".to_owned()
    } else {
        maps.join(", ")
    };
    ctx.say(format!(
        "head: {} (material {material}; maps: {maps})",
        model.display()
    ));
    for (source, extra) in sources.iter().zip(&EXTRA_MAPS) {
        if let MapSource::CourseName(path) = source {
            ctx.say(format!(
                "{}: the material names no {} map; using {} (the course's file name beside the diffuse texture)",
                extra.name,
                extra.keyword,
                path.display()
            ));
        }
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
        let loading = || format!("loading the head {}", path.display());
        // A missing texture is only a warning; the head keeps its material colour.
        let (mut mesh, data) =
            Mesh::load_with_material(ctx.gl_rc(), &path).with_context(loading)?;
        // A model without normals gets lab 8's (formula 8.1).
        mesh.set_normal_formula(vjezba8c::vertex_normals)
            .with_context(loading)?;
        // Normalised into [-1, 1]^3 as in lab 4.
        vjezba4::normalize(&mut mesh).with_context(loading)?;
        let mut diffuse = data.texture(TextureKind::Diffuse).map(Path::to_path_buf);
        let mut sources = EXTRA_MAPS.map(|extra| MapSource::find(&data, &extra));
        let textures = Textures::load(ctx.gl_rc(), &mut diffuse, &mut sources)?;
        let has = |i: usize| sources[i] != MapSource::Missing;
        let available = Maps {
            diffuse: diffuse.is_some(),
            ao: has(0),
            gloss: has(1),
            normal: has(2),
            parallax: has(3),
        };
        say_what_was_loaded(ctx, &path, &data.name, available, &sources);
        let shader = ctx.load_shader(&["vjezba9/textured.vert", "vjezba9/textured.frag"])?;
        // The chapter's model keeps intensities in [0, 1]: a white light of full intensity, and
        // the ambient term Ia * ka with the material's own ka (0.1 in the course's .mtl).
        let light = Light::default();
        Ok(Vjezba9 {
            mesh,
            material: Material::from(&data),
            available,
            sources,
            hint: MissingMapHint::new(&path, &data),
            hinted: Maps::NONE,
            textures,
            // The lab's task is on from the start where the material has a diffuse texture.
            maps: Maps {
                diffuse: available.diffuse,
                ..Maps::NONE
            },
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
        match key {
            Key::Char(c @ ('t' | '1' | '2' | '3' | '4')) => self.switch(ctx, *c),
            Key::Char('v') => {
                self.side_by_side = !self.side_by_side;
                ctx.say(format!("side by side: {}", on_off(self.side_by_side)));
            }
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
