//! Lab 4 ("Laboratorijska vježba 4"): load a body from a model file, normalise it into the cube
//! [-1, 1]^3 as chapter 4.3 prescribes, draw its wireframe, and test how points relate to it: the
//! chapter's plane test for convex bodies next to ray casting, which also works for concave ones.
//!
//! The plane equation is in [`Plane`] (formulas 4.1 to 4.4), the point tests in
//! [`classify_point_convex`] and [`point_in_mesh_ray_cast`]; [`ray_triangle`] is the plain
//! ray/triangle intersection the tests of later labs share. The normalisation is
//! [`normalization_matrix`] and [`normalize`], which later labs load their models with.
//!
//! The camera is fixed and orthographic, looking down -z at the "basic OpenGL volume" of figure
//! 4.3 with a 10 % margin, so a normalised body always fits the window and its longest axis (when
//! it is x or y) spans exactly the square the cube projects to ([`projected_square`]).

mod body;
mod normalize;
mod plane;

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use irg_core::app::{Control, Ctx, Exercise, Input, Key};
use irg_core::assets::same_file;
use irg_core::geometry::{face_normal, Aabb, GeometryError};
use irg_core::gl::Shader;
use irg_core::glam::{Mat4, Vec3};
use irg_core::glow::{self, HasContext};
use irg_core::scene::{Lines, Mesh};

pub use body::{classify_point_convex, planes_of, point_in_mesh_ray_cast, ray_triangle, BodyPoint};
pub use normalize::{normalization_matrix, normalize};
pub use plane::Plane;

/// The model shown when none is given on the command line (under `resources/`).
pub const DEFAULT_MODEL: &str = "glava/glava.obj";
/// Background colour.
pub const CLEAR: [f32; 3] = [0.08, 0.08, 0.1];
/// Colour of the nearest edges of the wireframe.
pub const NEAR_COLOR: [f32; 3] = [1.0, 0.85, 0.4];
/// Colour of the farthest edges (all edges are drawn; the depth cue tells front from back).
pub const FAR_COLOR: [f32; 3] = [0.3, 0.15, 0.06];
/// Colour of the outline of the cube [-1, 1]^3.
pub const VOLUME_COLOR: [f32; 3] = [0.25, 0.4, 0.8];
/// Half the height of the visible region in the front view: the cube's half-size 1 plus a margin.
pub const VIEW_HALF: f32 = 1.1;
/// "On a plane" tolerance of the plane test, relative to the body's largest extent M.
pub const PLANE_EPS: f32 = 1e-4;

/// Which fixed view of the cube [-1, 1]^3 is shown (key V).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// Straight down -z, as figure 4.3 shows the normalised head.
    Front,
    /// Turned by fixed angles so the depth of the body shows.
    ThreeQuarter,
}

impl View {
    /// The view matrix (a pure rotation about the origin, the cube's centre).
    pub fn matrix(self) -> Mat4 {
        match self {
            View::Front => Mat4::IDENTITY,
            View::ThreeQuarter => Mat4::from_rotation_x(0.45) * Mat4::from_rotation_y(-0.6),
        }
    }

    /// Half the height of the visible region: a turned cube reaches up to √3 from its centre.
    pub fn half_size(self) -> f32 {
        match self {
            View::Front => VIEW_HALF,
            View::ThreeQuarter => VIEW_HALF * 3f32.sqrt(),
        }
    }
}

/// An orthographic projection showing `[-half, half]` vertically (and the depth range
/// `[-half, half]`, +z nearest), widened to the window's aspect ratio so nothing is stretched.
pub fn projection(width: u32, height: u32, half: f32) -> Mat4 {
    let aspect = width.max(1) as f32 / height.max(1) as f32;
    let (hx, hy) = if aspect >= 1.0 {
        (half * aspect, half)
    } else {
        (half, half / aspect)
    };
    Mat4::orthographic_rh_gl(-hx, hx, -hy, hy, -half, half)
}

/// The square the cube [-1, 1]^3 covers in the front view, in image pixels with the origin
/// top-left: `[x_min, y_min, x_max, y_max]`.
pub fn projected_square(width: u32, height: u32) -> [f32; 4] {
    let half = width.min(height) as f32 / 2.0 / VIEW_HALF;
    let (cx, cy) = (width as f32 / 2.0, height as f32 / 2.0);
    [cx - half, cy - half, cx + half, cy + half]
}

/// The verdicts of both tests for one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// Which point of [`probe_points`] this is.
    pub label: &'static str,
    /// The point, in the coordinates of the mesh as shown.
    pub point: Vec3,
    /// The chapter's plane test (valid for convex bodies only).
    pub plane_test: BodyPoint,
    /// Ray casting: inside (or on the surface) of the closed mesh.
    pub ray_cast_inside: bool,
}

/// The fixed list of points that key P tests, derived from the mesh so that they mean the same on
/// every model: the centre of the bounding box; the centroid of the first triangle (on the
/// surface); that centroid moved by 1 % of M against and along the triangle's normal (just
/// inside and just outside where the body is thicker than that); a point beyond the bounding box.
pub fn probe_points(
    positions: &[Vec3],
    indices: &[u32],
) -> Result<Vec<(&'static str, Vec3)>, GeometryError> {
    let bounds = Aabb::from_points(positions)?;
    let m = bounds.extent().max_element();
    let mut points = vec![("centre of the bounding box", bounds.centre())];
    if let Some(&[a, b, c]) = indices.get(..3) {
        let [a, b, c] = [a, b, c].map(|i| positions.get(i as usize).copied());
        if let (Some(a), Some(b), Some(c)) = (a, b, c) {
            let centroid = (a + b + c) / 3.0;
            let n = face_normal(a, b, c);
            points.push(("centroid of triangle 1", centroid));
            points.push(("triangle 1 centroid - 0.01 M n", centroid - n * 0.01 * m));
            points.push(("triangle 1 centroid + 0.01 M n", centroid + n * 0.01 * m));
        }
    }
    points.push((
        "box corner + M/2 (far outside)",
        bounds.max + Vec3::splat(0.5 * m),
    ));
    Ok(points)
}

/// Tests every point of [`probe_points`] with the plane test (formulas 4.2 to 4.4, tolerance
/// [`PLANE_EPS`] times M) and with ray casting.
pub fn classify_probe_points(
    positions: &[Vec3],
    indices: &[u32],
) -> Result<Vec<Verdict>, GeometryError> {
    let planes = planes_of(positions, indices)?;
    let eps = PLANE_EPS * Aabb::from_points(positions)?.extent().max_element();
    probe_points(positions, indices)?
        .into_iter()
        .map(|(label, point)| {
            Ok(Verdict {
                label,
                point,
                plane_test: classify_point_convex(&planes, point, eps),
                ray_cast_inside: point_in_mesh_ray_cast(positions, indices, point)?,
            })
        })
        .collect()
}

/// The 12 edges of the cube [-1, 1]^3 as 24 line end points.
pub fn cube_edges() -> Vec<Vec3> {
    let corner = |i: usize| {
        Vec3::new(
            if i & 1 == 0 { -1.0 } else { 1.0 },
            if i & 2 == 0 { -1.0 } else { 1.0 },
            if i & 4 == 0 { -1.0 } else { 1.0 },
        )
    };
    // Two corners share an edge when their numbers differ in exactly one bit.
    (0..8)
        .flat_map(|i| (0..3).map(move |bit| (i, i | 1 << bit)))
        .filter(|(i, j)| i != j)
        .flat_map(|(i, j)| [corner(i), corner(j)])
        .collect()
}

/// The models of `resources/` that key M cycles through: the cube, the robot head, then every
/// `.obj` of `resources/scene/` in name order. Missing ones are left out.
pub fn resource_models(ctx: &Ctx) -> Vec<PathBuf> {
    let mut models: Vec<PathBuf> = ["kocka.obj", DEFAULT_MODEL]
        .iter()
        .filter_map(|name| ctx.assets().resource(name).ok())
        .collect();
    let mut scene: Vec<PathBuf> = ctx
        .assets()
        .resource_dir()
        .and_then(|d| std::fs::read_dir(d.join("scene")).ok())
        .map(|dir| {
            dir.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj")))
                .collect()
        })
        .unwrap_or_default();
    scene.sort();
    models.extend(scene);
    models
}

/// File name of a model for messages.
fn short_name(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// Lab 4's program: one body as a wireframe, its normalisation and the point tests.
pub struct Vjezba4 {
    mesh: Mesh,
    wire: Shader,
    lines_shader: Shader,
    volume: Lines,
    /// The models key M cycles through (the command-line model first when one was given).
    pub models: Vec<PathBuf>,
    /// Index of the model shown in [`Vjezba4::models`].
    pub current: usize,
    /// Whether the shown mesh was normalised (key N reloads it the other way).
    pub normalised: bool,
    /// The normalisation matrix applied to the shown mesh, `None` when not normalised.
    pub normalization: Option<Mat4>,
    /// Bounding box of the mesh as shown.
    pub bounds: Aabb,
    /// Verdicts of the last point test (key P); emptied when the mesh changes.
    pub verdicts: Vec<Verdict>,
    /// Whether the outline of the cube [-1, 1]^3 is drawn (key C).
    pub show_volume: bool,
    /// The fixed view (key V).
    pub view: View,
}

/// A loaded mesh and what normalising it did.
struct Loaded {
    mesh: Mesh,
    normalization: Option<Mat4>,
    bounds: Aabb,
}

fn load(ctx: &Ctx, path: &Path, normalise: bool) -> anyhow::Result<Loaded> {
    let (mut mesh, _material) = Mesh::load(ctx.gl_rc(), path)
        .with_context(|| format!("cannot load model {}", path.display()))?;
    // Lab 4.3: centre of the bounding box to the origin, then scale by 2/M, as one matrix.
    let normalization = if normalise {
        Some(normalize(&mut mesh).with_context(|| format!("cannot normalise {}", path.display()))?)
    } else {
        None
    };
    let bounds = mesh.bounding_box()?;
    Ok(Loaded {
        mesh,
        normalization,
        bounds,
    })
}

impl Vjezba4 {
    /// The mesh shown.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// File name of the model shown.
    pub fn model_name(&self) -> String {
        self.models
            .get(self.current)
            .map(|p| short_name(p))
            .unwrap_or_default()
    }

    /// Shows model `index` of [`Vjezba4::models`], normalised or not. A model that fails to load is
    /// reported and the current one stays.
    pub fn show(&mut self, ctx: &mut Ctx, index: usize, normalise: bool) {
        let Some(path) = self.models.get(index) else {
            return;
        };
        match load(ctx, path, normalise) {
            Ok(loaded) => {
                self.mesh = loaded.mesh;
                self.normalization = loaded.normalization;
                self.bounds = loaded.bounds;
                self.current = index;
                self.normalised = normalise;
                self.verdicts.clear();
                self.print_model(ctx);
            }
            Err(e) => eprintln!("error: {e:#}; still showing {}", self.model_name()),
        }
    }

    /// Runs both point tests on [`probe_points`] of the mesh as shown, stores and prints them.
    pub fn test_points(&mut self, ctx: &mut Ctx) {
        match classify_probe_points(self.mesh.positions(), self.mesh.indices()) {
            Ok(v) => self.verdicts = v,
            Err(e) => {
                eprintln!("error: point test of {}: {e}", self.model_name());
                return;
            }
        }
        ctx.say(format!(
            "point tests on {} ({} triangles):",
            self.model_name(),
            self.mesh.triangle_count()
        ));
        for v in &self.verdicts {
            let p = v.point;
            let plane = match v.plane_test {
                BodyPoint::Inside => "inside",
                BodyPoint::OnSurface => "on the surface",
                BodyPoint::Outside => "outside",
            };
            let ray = if v.ray_cast_inside {
                "inside"
            } else {
                "outside"
            };
            ctx.say(format!(
                "  {:32} ({:7.3}, {:7.3}, {:7.3})  plane test: {plane:15} ray casting: {ray}",
                v.label, p.x, p.y, p.z
            ));
        }
        let disagree = self
            .verdicts
            .iter()
            .any(|v| (v.plane_test != BodyPoint::Outside) != v.ray_cast_inside);
        if disagree {
            ctx.say("  the tests disagree: the body is not convex, so the plane test does not apply (question 7)");
        }
    }

    fn print_model(&self, ctx: &mut Ctx) {
        let b = self.bounds;
        ctx.say(format!(
            "{} ({} vertices, {} triangles), {}: bounds ({:.3}, {:.3}, {:.3}) .. ({:.3}, {:.3}, {:.3})",
            self.model_name(),
            self.mesh.positions().len(),
            self.mesh.triangle_count(),
            if self.normalised { "normalised" } else { "as in the file" },
            b.min.x,
            b.min.y,
            b.min.z,
            b.max.x,
            b.max.y,
            b.max.z
        ));
    }
}

impl Exercise for Vjezba4 {
    const TITLE: &'static str = "vjezba4";
    const SIZE: (u32, u32) = (900, 600);
    const CONTROLS: &'static [Control] = &[
        Control {
            keys: "M / Shift+M",
            action: "next / previous model of resources/",
        },
        Control {
            keys: "N",
            action: "reload the model normalised / as in the file",
        },
        Control {
            keys: "P",
            action: "test the fixed points: plane test and ray casting",
        },
        Control {
            keys: "C",
            action: "show / hide the cube [-1, 1]^3",
        },
        Control {
            keys: "V",
            action: "front view / three-quarter view",
        },
    ];

    fn new(ctx: &mut Ctx) -> anyhow::Result<Self> {
        let wire = ctx.load_shader(&["vjezba4/wire.vert", "vjezba4/wire.frag"])?;
        let lines_shader = ctx.load_shader(&["common/lines.vert", "common/lines.frag"])?;
        let first = ctx.model_path(DEFAULT_MODEL)?;
        let mut models = resource_models(ctx);
        let current = match models.iter().position(|p| same_file(p, &first)) {
            Some(i) => i,
            None => {
                models.insert(0, first.clone());
                0
            }
        };
        let loaded = load(ctx, &first, true)?;
        let mut volume = Lines::new(ctx.gl_rc())?;
        volume.set(&cube_edges(), &[Vec3::from(VOLUME_COLOR)]);
        let exercise = Vjezba4 {
            mesh: loaded.mesh,
            wire,
            lines_shader,
            volume,
            models,
            current,
            normalised: true,
            normalization: loaded.normalization,
            bounds: loaded.bounds,
            verdicts: Vec::new(),
            show_volume: true,
            view: View::Front,
        };
        exercise.print_model(ctx);
        Ok(exercise)
    }

    fn input(&mut self, ctx: &mut Ctx, event: &Input) {
        let Input::KeyPress(key) = event else { return };
        match key {
            Key::Char('m') => {
                let n = self.models.len().max(1);
                let step = if ctx.is_key_down(Key::Shift) {
                    n - 1
                } else {
                    1
                };
                self.show(ctx, (self.current + step) % n, self.normalised);
            }
            Key::Char('n') => self.show(ctx, self.current, !self.normalised),
            Key::Char('p') => self.test_points(ctx),
            Key::Char('c') => self.show_volume = !self.show_volume,
            Key::Char('v') => {
                self.view = match self.view {
                    View::Front => View::ThreeQuarter,
                    View::ThreeQuarter => View::Front,
                }
            }
            _ => {}
        }
    }

    fn render(&mut self, ctx: &mut Ctx) {
        let (w, h) = ctx.size();
        let projection = projection(w, h, self.view.half_size());
        let view = self.view.matrix();
        let gl = ctx.gl();
        // SAFETY: draws with the shaders, lines and mesh created on this context.
        unsafe {
            gl.clear_color(CLEAR[0], CLEAR[1], CLEAR[2], 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
            // A wireframe shows every edge, the hidden ones too.
            gl.disable(glow::DEPTH_TEST);
            if self.show_volume {
                self.lines_shader.bind();
                self.lines_shader.set_mat4("u_model", &Mat4::IDENTITY);
                self.lines_shader.set_mat4("u_view", &view);
                self.lines_shader.set_mat4("u_projection", &projection);
                self.volume.draw(glow::LINES);
            }
            // BEGIN SOLUTION
            // task: draw the body as a wireframe: rasterise only the triangles' edges, still drawing GL_TRIANGLES (lab 4, 4.3 and its hint)
            // starter: missing!();
            // The lab's hint: rasterise the triangles' edges only, still drawing GL_TRIANGLES.
            gl.polygon_mode(glow::FRONT_AND_BACK, glow::LINE);
            // END SOLUTION
            self.wire.bind();
            self.wire.set_mat4("u_model", &Mat4::IDENTITY);
            self.wire.set_mat4("u_view", &view);
            self.wire.set_mat4("u_projection", &projection);
            self.wire.set_vec3("u_near_color", Vec3::from(NEAR_COLOR));
            self.wire.set_vec3("u_far_color", Vec3::from(FAR_COLOR));
            self.mesh.draw();
            gl.polygon_mode(glow::FRONT_AND_BACK, glow::FILL);
            gl.bind_vertex_array(None);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_outline_has_twelve_axis_parallel_edges_of_length_two() {
        let e = cube_edges();
        assert_eq!(e.len(), 24);
        for pair in e.chunks(2) {
            assert_eq!((pair[1] - pair[0]).length(), 2.0, "{pair:?}");
        }
    }

    #[test]
    fn projection_maps_the_cube_onto_the_projected_square() {
        let (w, h) = (900, 600);
        let p = projection(w, h, VIEW_HALF);
        let [x0, y0, x1, y1] = projected_square(w, h);
        let to_image = |v: Vec3| {
            let ndc = p.project_point3(v);
            (
                (ndc.x + 1.0) / 2.0 * w as f32,
                (1.0 - ndc.y) / 2.0 * h as f32,
            )
        };
        let (ax, ay) = to_image(Vec3::new(-1.0, 1.0, 1.0));
        let (bx, by) = to_image(Vec3::new(1.0, -1.0, -1.0));
        for (got, want) in [(ax, x0), (ay, y0), (bx, x1), (by, y1)] {
            assert!((got - want).abs() < 1e-3, "{got} vs {want}");
        }
        // Depth: +z is nearer (NDC -z) and the whole cube is inside the depth range.
        assert!(p.project_point3(Vec3::Z).z < p.project_point3(-Vec3::Z).z);
        assert!(p.project_point3(Vec3::Z).z > -1.0);
    }

    #[test]
    fn turned_cube_stays_in_the_three_quarter_view() {
        let v = View::ThreeQuarter;
        let m = projection(600, 600, v.half_size()) * v.matrix();
        for c in cube_edges() {
            let ndc = m.project_point3(c);
            assert!(ndc.abs().max_element() < 1.0, "{c} -> {ndc}");
        }
    }

    #[test]
    fn probe_points_of_a_tetrahedron() {
        // Counter-clockwise from outside (lab 4's convention), convex.
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        let i = [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3];
        let v = classify_probe_points(&p, &i).unwrap();
        let got: Vec<(BodyPoint, bool)> = v
            .iter()
            .map(|v| (v.plane_test, v.ray_cast_inside))
            .collect();
        // The bounding-box centre (0.5, 0.5, 0.5) lies beyond the slanted face x + y + z = 1.
        assert_eq!(
            got,
            vec![
                (BodyPoint::Outside, false),
                (BodyPoint::OnSurface, true),
                (BodyPoint::Inside, true),
                (BodyPoint::Outside, false),
                (BodyPoint::Outside, false),
            ]
        );
        assert!(matches!(
            classify_probe_points(&p, &i[..4]),
            Err(GeometryError::IndexCount { .. })
        ));
    }
}
