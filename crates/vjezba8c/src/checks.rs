//! Headless checks shared by the tests of vjezba8a, vjezba8b and vjezba8c: each crate runs them on
//! its own [`Method`], so the three test files hold only what differs between the methods.
//!
//! Every check returns early (skips) when the machine has no headless OpenGL, as
//! [`irg_core::testing::run`] does, and panics with the numbers when the pixels are wrong.

use std::path::PathBuf;
use std::sync::atomic::{AtomicU32, Ordering};

use irg_core::glam::{Quat, Vec2, Vec3};
use irg_core::scene::{Camera, Light, LightingOptions, Material, Transform};
use irg_core::testing::{self, rgb8};

use crate::demo::{Evaluation, Method, ShadingDemo};

/// Size of the small test renders.
pub const SIZE: (u32, u32) = (200, 200);

/// A flat quad [-1, 1]^2 in the plane z = 0, facing +z, written to the temp folder as an OBJ (what
/// a student would pass on the command line). Each call writes its own file: tests run in parallel
/// threads, and one thread must not rewrite the file another is importing.
pub fn quad_model() -> PathBuf {
    write_obj(
        "quad",
        "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n",
    )
}

/// A flat quad in the plane x + z = 0, facing (1, 0, 1), with that normal in the file: tilted
/// against the axes, so that a non-uniform scale changes its normal's direction.
pub fn tilted_quad_model() -> PathBuf {
    write_obj(
        "tilted-quad",
        "v -0.7 -1 0.7\nv 0.7 -1 -0.7\nv 0.7 1 -0.7\nv -0.7 1 0.7\nvn 0.7071 0 0.7071\n\
         f 1//1 2//1 3//1\nf 1//1 3//1 4//1\n",
    )
}

/// Writes `obj` to its own file in the temp folder (tests run in parallel threads, and one thread
/// must not rewrite the file another is importing).
fn write_obj(name: &str, obj: &str) -> PathBuf {
    static NEXT: AtomicU32 = AtomicU32::new(0);
    let n = NEXT.fetch_add(1, Ordering::Relaxed);
    let path = std::env::temp_dir().join(format!(
        "irglab-vjezba8-{name}-{}-{n}.obj",
        std::process::id()
    ));
    std::fs::write(&path, obj).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    path
}

/// Where the normals of [`expected`]'s prediction come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Normals {
    /// The file's normals through irg-core's normal matrix (what the program does).
    NormalMatrix,
    /// Each triangle's own normal, from its vertices after the model matrix: the true normal of
    /// a flat surface however it was scaled, computed without any normal matrix.
    Geometric,
    /// The wrong rule the chapter warns about: the file's normals through mat3(model) itself.
    ModelMatrix,
}

/// The scene of the quad checks: the eye on the quad's axis, one light behind the eye (so its
/// marker is outside the view), a material whose sums stay below 1.
pub fn quad_scene<M: Method>(demo: &mut ShadingDemo<M>) {
    demo.camera = Camera::looking_at(Vec3::new(0.0, 0.0, 2.5), Vec3::ZERO, Vec3::Y);
    demo.light = Light {
        transform: Transform::at(Vec3::new(0.8, -0.6, 2.0)),
        ambient: Vec3::splat(0.5),
        diffuse: Vec3::new(1.0, 0.9, 0.8),
        specular: Vec3::ONE,
    };
    demo.shown_mut().material = Material {
        ambient: Vec3::new(0.2, 0.3, 0.4),
        diffuse: Vec3::new(0.5, 0.4, 0.3),
        specular: Vec3::new(0.4, 0.35, 0.3),
        shininess: 8.0,
    };
}

/// The world-space ray through the centre of image pixel (px, py) (origin top-left).
pub fn pixel_ray(camera: &Camera, (w, h): (u32, u32), px: u32, py: u32) -> (Vec3, Vec3) {
    let ndc = Vec2::new(
        2.0 * (px as f32 + 0.5) / w as f32 - 1.0,
        1.0 - 2.0 * (py as f32 + 0.5) / h as f32,
    );
    let inverse = (camera.perspective_matrix(w, h) * camera.view_matrix()).inverse();
    let near = inverse.project_point3(ndc.extend(-1.0));
    let far = inverse.project_point3(ndc.extend(1.0));
    (near, (far - near).normalize())
}

/// What the CPU model predicts at pixel (px, py) for the shown mesh, by the demo's method: the
/// nearest triangle the pixel's ray hits, and there the centre's colour (constant shading), the
/// vertex colours interpolated (Gouraud: perspective-correct interpolation is linear in the
/// triangle's own barycentric coordinates) or the colour with the interpolated normal (Phong).
/// `None` when the ray misses the mesh.
pub fn expected<M: Method>(
    demo: &ShadingDemo<M>,
    size: (u32, u32),
    px: u32,
    py: u32,
) -> Option<Vec3> {
    expected_with::<M>(demo, size, px, py, Normals::NormalMatrix)
}

/// [`expected`] with the normals taken from `normals`.
pub fn expected_with<M: Method>(
    demo: &ShadingDemo<M>,
    size: (u32, u32),
    px: u32,
    py: u32,
    normals: Normals,
) -> Option<Vec3> {
    let (origin, dir) = pixel_ray(&demo.camera, size, px, py);
    let mesh = demo.shown_mesh();
    let model = demo.shown().transform.model_matrix();
    let normal_matrix = irg_core::math::normal_matrix(&model);
    let material = &demo.shown().material;
    let (lights, options, eye) = (demo.lights(), &demo.options, demo.camera.transform.position);
    let shade = |p: Vec3, n: Vec3| options.shade(lights, material, p, n, eye);
    let mut best: Option<(f32, Vec3)> = None;
    for tri in mesh.indices().chunks_exact(3) {
        let ids = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
        let p = ids.map(|i| model.transform_point3(mesh.positions()[i]));
        let face = (p[1] - p[0]).cross(p[2] - p[0]).normalize();
        let n = ids.map(|i| match normals {
            Normals::NormalMatrix => normal_matrix * mesh.normals()[i],
            Normals::Geometric => face,
            Normals::ModelMatrix => irg_core::glam::Mat3::from_mat4(model) * mesh.normals()[i],
        });
        let Some((t, b)) = intersect(origin, dir, p) else {
            continue;
        };
        if best.is_some_and(|(bt, _)| bt <= t) {
            continue;
        }
        let colour = match M::EVALUATION {
            Evaluation::PerTriangle => {
                shade((p[0] + p[1] + p[2]) / 3.0, (p[1] - p[0]).cross(p[2] - p[0]))
            }
            Evaluation::PerVertex => {
                shade(p[0], n[0]) * b.x + shade(p[1], n[1]) * b.y + shade(p[2], n[2]) * b.z
            }
            Evaluation::PerFragment => {
                shade(origin + dir * t, n[0] * b.x + n[1] * b.y + n[2] * b.z)
            }
        };
        best = Some((t, colour));
    }
    best.map(|(_, c)| c)
}

/// Möller–Trumbore: distance along the ray and barycentric coordinates of the hit, front or back.
fn intersect(origin: Vec3, dir: Vec3, [a, b, c]: [Vec3; 3]) -> Option<(f32, Vec3)> {
    let (e1, e2) = (b - a, c - a);
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-9 {
        return None;
    }
    let s = origin - a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = dir.dot(q) / det;
    let t = e2.dot(q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0).then_some((t, Vec3::new(1.0 - u - v, u, v)))
}

/// Renders the quad scene with `setup` applied after [`quad_scene`], and compares a grid of
/// pixels with the CPU model, 8-bit exact within 1. Pixels next to a jump of the expected colour
/// (a triangle edge of constant shading, a toon band) are left out, since a last-bit difference
/// decides their side. Returns how many pixels were compared (0 when skipped).
pub fn assert_quad_matches_cpu<M: Method>(setup: impl Fn(&mut ShadingDemo<M>)) -> usize {
    assert_model_matches_cpu::<M>(quad_model(), Normals::NormalMatrix, setup)
}

/// Lab 8's hint, checked: a tilted quad, turned and scaled non-uniformly by its model matrix, is
/// shaded with its true normal (from its transformed vertices, no normal matrix involved), and
/// the wrong rule, mat3(model), would give visibly other colours. Returns the pixels compared.
pub fn assert_normal_matrix_keeps_normals_true<M: Method>() -> usize {
    let place = |demo: &mut ShadingDemo<M>| {
        let t = &mut demo.shown_mut().transform;
        t.set_scale(Vec3::new(0.4, 1.0, 2.0));
        t.set_orientation(Quat::from_rotation_y(-60f32.to_radians()) * Quat::from_rotation_x(0.2));
    };
    let compared = assert_model_matches_cpu::<M>(tilted_quad_model(), Normals::Geometric, place);
    if M::EVALUATION == Evaluation::PerTriangle {
        // Constant shading takes each triangle's normal from its world-space vertices (geometry
        // shader): no normal matrix is involved, and the comparison above is the whole check.
        return compared;
    }
    // The test can fail: with mat3(model) the centre would look different.
    let Some(mut run) =
        testing::run_with_model::<ShadingDemo<M>>(Some(SIZE), Some(tilted_quad_model()), "")
    else {
        return compared;
    };
    let demo = run.run.exercise_mut();
    quad_scene(demo);
    place(demo);
    run.script("frames 1");
    let demo = run.exercise();
    let (cx, cy) = (SIZE.0 / 2, SIZE.1 / 2);
    let right = expected_with(demo, SIZE, cx, cy, Normals::Geometric).unwrap();
    let wrong = expected_with(demo, SIZE, cx, cy, Normals::ModelMatrix).unwrap();
    assert!(
        (right - wrong).abs().max_element() > 0.05,
        "the scene cannot tell the normal matrix from mat3(model): {right} vs {wrong}"
    );
    compared
}

/// Renders `model` in the quad scene with `setup` applied after [`quad_scene`] and compares a grid
/// of pixels with the CPU model using `normals` (see [`assert_quad_matches_cpu`]).
fn assert_model_matches_cpu<M: Method>(
    model: PathBuf,
    normals: Normals,
    setup: impl Fn(&mut ShadingDemo<M>),
) -> usize {
    let Some(mut run) = testing::run_with_model::<ShadingDemo<M>>(Some(SIZE), Some(model), "")
    else {
        return 0;
    };
    let demo = run.run.exercise_mut();
    quad_scene(demo);
    setup(demo);
    run.script("frames 1");
    let demo = run.exercise();
    let q = |c: Vec3| rgb8(c.to_array());
    let (mut compared, mut outliers) = (0, Vec::new());
    for py in (4..SIZE.1 - 4).step_by(7) {
        for px in (4..SIZE.0 - 4).step_by(7) {
            let Some(here) = expected_with(demo, SIZE, px, py, normals) else {
                continue;
            };
            let neighbours = [(px - 1, py), (px + 1, py), (px, py - 1), (px, py + 1)];
            let jump = neighbours.iter().any(|&(x, y)| {
                expected_with(demo, SIZE, x, y, normals)
                    .is_none_or(|c| (c - here).abs().max_element() > 2.0 / 255.0)
            });
            if jump {
                continue;
            }
            compared += 1;
            let (want, got) = (q(here), run.pixel(px, py));
            if !testing::near(want, got, 1) {
                outliers.push(format!("({px},{py}) expected {want:?} got {got:?}"));
            }
        }
    }
    assert!(
        outliers.is_empty(),
        "{} of {compared} pixels differ from the CPU model:\n{}",
        outliers.len(),
        outliers.join("\n")
    );
    assert!(compared >= 200, "only {compared} pixels could be compared");
    assert_eq!(run.gl_errors(), 0);
    compared
}

/// A light behind the quad: every pixel shows only the ambient term Ia * ka.
pub fn assert_back_lit_is_ambient_only<M: Method>() {
    let Some(mut run) =
        testing::run_with_model::<ShadingDemo<M>>(Some(SIZE), Some(quad_model()), "")
    else {
        return;
    };
    let demo = run.run.exercise_mut();
    quad_scene(demo);
    demo.light.transform.position = Vec3::new(0.3, 0.2, -2.0);
    run.script("frames 1");
    let demo = run.exercise();
    let ambient = rgb8((demo.light.ambient * demo.shown().material.ambient).to_array());
    let (cx, cy) = (SIZE.0 / 2, SIZE.1 / 2);
    for (px, py) in [
        (cx, cy),
        (cx - 50, cy - 50),
        (cx + 50, cy + 40),
        (cx - 40, cy + 55),
    ] {
        assert!(
            testing::near(run.pixel(px, py), ambient, 1),
            "({px},{py}) {:?} vs ambient {ambient:?}",
            run.pixel(px, py)
        );
    }
    assert_eq!(run.gl_errors(), 0);
}

/// How many different colours a 24 x 24 block in the middle of the sphere (resources/scene)
/// shows: few under constant shading (one per triangle), many under Gouraud and Phong shading.
pub fn distinct_colours_on_sphere<M: Method>() -> Option<usize> {
    let sphere = irg_core::assets::Assets::locate()
        .ok()?
        .resource("scene/sphere.obj")
        .ok()?;
    let run = testing::run_with_model::<ShadingDemo<M>>(Some(SIZE), Some(sphere), "")?;
    let (cx, cy) = (SIZE.0 / 2, SIZE.1 / 2);
    let mut colours: Vec<[u8; 4]> = (cy - 12..cy + 12)
        .flat_map(|y| (cx - 12..cx + 12).map(move |x| (x, y)))
        .map(|(x, y)| run.pixel(x, y))
        .collect();
    assert_eq!(run.gl_errors(), 0);
    colours.sort_unstable();
    colours.dedup();
    Some(colours.len())
}

/// The z-buffer lesson on the head (figures 8.1b, 8.2, 8.3): without depth test, triangles later in
/// the file overdraw nearer ones, so the picture differs from the z-buffer one; back-face culling
/// removes part of that error; with the z-buffer, culling changes almost nothing (it only saves
/// work). Returns the fractions of pixels that differ (z off + culling, z off without culling).
pub fn assert_z_buffer_lesson<M: Method>() -> Option<(f64, f64)> {
    let mut run = testing::run::<ShadingDemo<M>>(Some(SIZE), "")?;
    let reference = run.image.as_raw().clone();
    run.script("key b");
    let culling_only_with_z = differing(&reference, run.image.as_raw());
    run.script("key z; key b");
    assert!(!run.exercise().z_buffer && run.exercise().culling);
    let culled = differing(&reference, run.image.as_raw());
    run.script("key b");
    let unculled = differing(&reference, run.image.as_raw());
    assert_eq!(run.gl_errors(), 0);
    assert!(
        culled > 0.005,
        "without the z-buffer the head must look wrong somewhere: {culled}"
    );
    assert!(
        unculled > culled,
        "culling must remove overdraw by back faces: {unculled} vs {culled}"
    );
    assert!(
        culling_only_with_z < 0.002,
        "with the z-buffer culling only saves work: {culling_only_with_z}"
    );
    Some((culled, unculled))
}

/// Fraction of RGBA pixels that differ by more than 2 in some channel.
fn differing(a: &[u8], b: &[u8]) -> f64 {
    let n = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .filter(|(p, q)| p.iter().zip(*q).any(|(x, y)| x.abs_diff(*y) > 2))
        .count();
    n as f64 / (a.len() / 4).max(1) as f64
}

/// The options the GLSL-versus-CPU checks run with, besides the defaults: three lights with the
/// hue-keeping tone map, toon shading, roughness.
pub fn option_variants() -> Vec<(&'static str, LightingOptions, bool)> {
    let d = LightingOptions::default();
    vec![
        ("default", d, false),
        (
            "three lights, scaled sums",
            LightingOptions {
                tone_map: irg_core::scene::ToneMap::Scale,
                ..d
            },
            true,
        ),
        (
            "three lights, Reinhard",
            LightingOptions {
                tone_map: irg_core::scene::ToneMap::Reinhard,
                ..d
            },
            true,
        ),
        ("toon", LightingOptions { toon: true, ..d }, false),
        (
            "roughness 0.6",
            LightingOptions {
                roughness: 0.6,
                ..d
            },
            false,
        ),
        (
            "specular only",
            LightingOptions {
                components: irg_core::scene::Components::Specular,
                ..d
            },
            false,
        ),
    ]
}
