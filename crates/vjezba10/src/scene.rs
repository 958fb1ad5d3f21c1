//! The scene of figure 10.1: a floor and more than ten textured bodies, each a mesh, a diffuse
//! texture (`map_Kd` of its `.mtl`), a material and a transform; and the spotlight presets.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use irg_core::assets::import::TextureKind;
use irg_core::gl::Texture;
use irg_core::glam::{Quat, Vec3};
use irg_core::scene::{Material, Mesh, SpotlightView, Transform};
use irg_core::Ctx;

/// One body of the scene.
#[derive(Debug, Clone)]
pub struct Body {
    /// What it is (the model file's stem), for messages and tests.
    pub name: &'static str,
    /// Index into the scene's meshes (bodies of one model share one upload).
    pub mesh: usize,
    /// Index into the scene's textures, `None` when the material has no `map_Kd`.
    pub texture: Option<usize>,
    /// Where it stands.
    pub transform: Transform,
    /// Its Phong coefficients (.mtl); the texture replaces `diffuse` (lab 9).
    pub material: Material,
}

/// Meshes, textures and the bodies that use them.
pub struct Scene {
    /// The uploaded meshes, one per model file.
    pub meshes: Vec<Mesh>,
    /// The diffuse textures, one per image file.
    pub textures: Vec<Texture>,
    /// The bodies, floor first.
    pub bodies: Vec<Body>,
}

/// One model file with what its first material says.
struct Model {
    mesh: usize,
    texture: Option<usize>,
    material: Material,
}

impl Scene {
    /// Loads the floor, cubes, spheres, tori and the picture frame from `resources/scene/` and the
    /// head from `head` (the command-line model, else the robot head), and places 12 bodies.
    pub fn load(ctx: &Ctx, head: &Path) -> anyhow::Result<Scene> {
        let mut scene = Scene {
            meshes: Vec::new(),
            textures: Vec::new(),
            bodies: Vec::new(),
        };
        let mut texture_paths: Vec<PathBuf> = Vec::new();
        let mut model = |scene: &mut Scene, path: &Path| -> anyhow::Result<Model> {
            // A missing texture is only a warning; the body keeps its material colour.
            let (mut mesh, mtl) = Mesh::load_with_material(ctx.gl_rc(), path)
                .with_context(|| format!("loading {}", path.display()))?;
            // A model without normals (a head given on the command line) gets lab 8's, formula 8.1.
            mesh.set_normal_formula(vjezba8c::vertex_normals)
                .with_context(|| format!("the normals of {}", path.display()))?;
            let texture = match mtl.texture(TextureKind::Diffuse) {
                Some(p) => Some(match texture_paths.iter().position(|q| q == p) {
                    Some(i) => i,
                    None => {
                        scene
                            .textures
                            .push(Texture::load_or_fallback(ctx.gl_rc(), p));
                        texture_paths.push(p.to_path_buf());
                        scene.textures.len() - 1
                    }
                }),
                None => None,
            };
            scene.meshes.push(mesh);
            Ok(Model {
                mesh: scene.meshes.len() - 1,
                texture,
                material: Material::from(&mtl),
            })
        };
        let resource = |name: &str| ctx.assets().resource(name);
        let floor = model(&mut scene, &resource("scene/floor.obj")?)?;
        let cube = model(&mut scene, &resource("scene/cube_uv.obj")?)?;
        let sphere = model(&mut scene, &resource("scene/sphere.obj")?)?;
        let torus = model(&mut scene, &resource("scene/torus.obj")?)?;
        let frame = model(&mut scene, &resource("scene/frame.obj")?)?;
        let mut head_model = model(&mut scene, head)?;
        // Any model given on the command line stands where the head stands, 2 units tall.
        let head_box = scene.meshes[head_model.mesh].bounding_box()?;
        let extent = head_box.max - head_box.min;
        let head_scale = 2.0 / extent.max_element().max(1e-6);
        let centre = (head_box.min + head_box.max) * 0.5;
        let head_offset = Vec3::new(-centre.x, -head_box.min.y, -centre.z) * head_scale;
        if head_model.texture.is_none() && head_model.material == Material::default() {
            head_model.material.diffuse = Vec3::new(0.7, 0.7, 0.7);
        }

        let place = |position: Vec3, scale: Vec3, turn: Quat| Transform {
            position,
            orientation: turn,
            scale,
        };
        let none = Quat::IDENTITY;
        let standing = Quat::from_rotation_x(std::f32::consts::FRAC_PI_2);
        let layout: [(&'static str, &Model, Transform); 12] = [
            ("floor", &floor, place(Vec3::ZERO, Vec3::ONE, none)),
            (
                "head",
                &head_model,
                place(head_offset, Vec3::splat(head_scale), none),
            ),
            (
                "cube",
                &cube,
                place(
                    Vec3::new(-2.5, 0.5, 1.0),
                    Vec3::splat(0.5),
                    Quat::from_rotation_y(0.4),
                ),
            ),
            (
                "cube",
                &cube,
                place(
                    Vec3::new(2.4, 0.6, -1.2),
                    Vec3::splat(0.6),
                    Quat::from_rotation_y(-0.3),
                ),
            ),
            (
                "cube",
                &cube,
                place(Vec3::new(1.2, 0.3, 2.6), Vec3::splat(0.3), none),
            ),
            (
                "column",
                &cube,
                place(Vec3::new(-4.0, 1.5, -1.5), Vec3::new(0.3, 1.5, 0.3), none),
            ),
            (
                "sphere",
                &sphere,
                place(Vec3::new(-1.6, 0.6, -2.2), Vec3::splat(0.6), none),
            ),
            (
                "sphere",
                &sphere,
                place(Vec3::new(3.2, 0.5, 1.6), Vec3::splat(0.5), none),
            ),
            (
                "sphere",
                &sphere,
                place(Vec3::new(-3.0, 0.35, 3.0), Vec3::splat(0.35), none),
            ),
            (
                "torus",
                &torus,
                place(Vec3::new(1.6, 0.24, -3.2), Vec3::splat(0.8), none),
            ),
            (
                "torus",
                &torus,
                place(Vec3::new(-1.0, 0.8, 2.6), Vec3::splat(0.8), standing),
            ),
            (
                "frame",
                &frame,
                place(Vec3::new(0.0, 1.4, -5.0), Vec3::new(1.6, 1.4, 1.0), none),
            ),
        ];
        scene.bodies = layout
            .into_iter()
            .map(|(name, m, transform)| Body {
                name,
                mesh: m.mesh,
                texture: m.texture,
                transform,
                material: m.material,
            })
            .collect();
        Ok(scene)
    }
}

/// A spotlight: where it is, where it points and how wide (the shadow map's geometry), what it
/// aims at (it keeps aiming there while it moves), and its colour (Id, Is of the Phong model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spot {
    /// Position, axis, cone and depth range.
    pub view: SpotlightView,
    /// The point on the axis it keeps aiming at.
    pub target: Vec3,
    /// Id per channel.
    pub diffuse: Vec3,
    /// Is per channel.
    pub specular: Vec3,
}

impl Spot {
    /// A spotlight at `position` aimed at `target` with a cone of half-angle `cutoff_deg`.
    pub fn aimed(position: Vec3, target: Vec3, cutoff_deg: f32, colour: Vec3) -> Spot {
        Spot {
            view: SpotlightView {
                position,
                direction: target - position,
                cutoff: cutoff_deg.to_radians(),
                // The scene lies 4 to 16 units from the lights: the depth precision goes there.
                near: 2.0,
                far: 25.0,
            },
            target,
            diffuse: colour,
            specular: colour,
        }
    }

    /// Moves the light by `delta`, still aimed at its target.
    pub fn move_by(&mut self, delta: Vec3) {
        self.view.position += delta;
        self.view.direction = self.target - self.view.position;
    }
}

/// The one white spotlight of the base task.
pub fn white_spot() -> Spot {
    Spot::aimed(
        Vec3::new(3.0, 7.0, 4.0),
        Vec3::new(0.0, 0.0, 0.0),
        32.0,
        Vec3::ONE,
    )
}

/// The extra task's red, green and blue spotlights, aimed at three points close enough that the
/// cones overlap in the middle of the scene (white where all three meet), while red and green also
/// share a yellow area in front that blue does not reach.
pub fn rgb_spots() -> [Spot; 3] {
    [
        Spot::aimed(
            Vec3::new(-4.0, 7.0, 5.0),
            Vec3::new(-1.5, 0.0, 2.0),
            25.0,
            Vec3::X,
        ),
        Spot::aimed(
            Vec3::new(4.0, 7.0, 5.0),
            Vec3::new(1.5, 0.0, 2.0),
            25.0,
            Vec3::Y,
        ),
        Spot::aimed(
            Vec3::new(0.0, 7.0, -6.0),
            Vec3::new(0.0, 0.0, -3.0),
            25.0,
            Vec3::Z,
        ),
    ]
}
