//! Headless checks shared by the tests of vjezba8a, vjezba8b and vjezba8c: each crate runs them on
//! its own [`Method`], so the three test files hold only what differs between the methods.
//!
//! Every check returns early (skips) when the machine has no headless OpenGL, as
//! [`irg_core::testing::run`] does, and panics with the numbers when the pixels are wrong.

use std::path::PathBuf;

use irg_core::glam::{Quat, Vec2, Vec3};
use irg_core::scene::{Camera, Light, Material, Transform};
use irg_core::testing::{self, rgb8, TestRun};

use crate::demo::{Evaluation, Method, ShadingDemo};
use crate::lighting::LightingOptions;

/// Size of the small test renders.
pub const SIZE: (u32, u32) = (200, 200);

/// A flat quad [-1, 1]^2 in the plane z = 0, facing +z, written to the temp folder as an OBJ (what
/// a student would pass on the command line). Each call writes its own file: tests run in parallel
/// threads, and one thread must not rewrite the file another is importing.
pub fn quad_model() -> TempModel {
    write_obj(
        "quad",
        "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n",
    )
}

/// A flat quad in the plane x + z = 0, facing (1, 0, 1), with that normal in the file: tilted
/// against the axes, so that a non-uniform scale changes its normal's direction.
pub fn tilted_quad_model() -> TempModel {
    write_obj(
        "tilted-quad",
        "v -0.7 -1 0.7\nv 0.7 -1 -0.7\nv 0.7 1 -0.7\nv -0.7 1 0.7\nvn 0.7071 0 0.7071\n\
         f 1//1 2//1 3//1\nf 1//1 3//1 4//1\n",
    )
}

/// A model file a check wrote into its own temporary folder; the folder and the file are removed
/// when this is dropped, also when the check panics.
pub struct TempModel {
    // Kept only to remove the folder on drop.
    _dir: tempfile::TempDir,
    path: PathBuf,
}

impl TempModel {
    /// Where the file is.
    pub fn path(&self) -> &std::path::Path {
        &self.path
    }
}

/// Writes `obj` to `<name>.obj` in a fresh temporary folder of its own (tests run in parallel
/// threads, and one thread must not rewrite the file another is importing).
fn write_obj(name: &str, obj: &str) -> TempModel {
    let dir = tempfile::Builder::new()
        .prefix(&format!("irglab-vjezba8-{name}-"))
        .tempdir()
        .unwrap_or_else(|e| panic!("cannot create a temporary folder: {e}"));
    let path = dir.path().join(format!("{name}.obj"));
    std::fs::write(&path, obj).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    TempModel { _dir: dir, path }
}

/// Runs `E` on a model a check wrote (see [`testing::run_with_model`]); the exercise imports it
/// when it starts, so the file is removed as soon as the run exists.
pub fn run_on<E: irg_core::Exercise>(
    model: TempModel,
    script: &str,
) -> Option<testing::TestRun<E>> {
    testing::run_with_model::<E>(Some(SIZE), Some(model.path().to_path_buf()), script)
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

/// Which of the triangles a pixel's ray hits the picture shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pick {
    /// The nearest (the z-buffer on).
    Nearest,
    /// The last one in the file (the z-buffer off: later triangles overdraw earlier ones).
    LastDrawn,
}

/// A triangle of the shown mesh hit by a pixel's ray.
#[derive(Debug, Clone, Copy)]
pub struct Hit {
    /// Its number in the mesh (the order of the file), what `gl_PrimitiveID` counts.
    pub triangle: usize,
    /// Its vertices after the model matrix.
    pub vertices: [Vec3; 3],
    /// The vertices' normals, as `normals` asked.
    pub normals: [Vec3; 3],
    /// The point hit, in world space.
    pub point: Vec3,
    /// Its barycentric coordinates in the triangle.
    pub barycentric: Vec3,
}

/// The triangle of the shown mesh that pixel (px, py) shows by `pick`, with its vertex normals
/// taken from `normals`. `None` when the ray misses the mesh. Culling is not applied: a back face
/// hit counts.
pub fn hit_at<M: Method>(
    demo: &ShadingDemo<M>,
    size: (u32, u32),
    (px, py): (u32, u32),
    normals: Normals,
    pick: Pick,
) -> Option<Hit> {
    let (origin, dir) = pixel_ray(&demo.camera, size, px, py);
    let mesh = demo.shown_mesh();
    let model = demo.shown().transform.model_matrix();
    let normal_matrix = irg_core::math::normal_matrix(&model);
    let mut best: Option<(f32, Hit)> = None;
    for (triangle, tri) in mesh.indices().chunks_exact(3).enumerate() {
        let ids = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
        let p = ids.map(|i| model.transform_point3(mesh.positions()[i]));
        let face = (p[1] - p[0]).cross(p[2] - p[0]).normalize();
        let n = ids.map(|i| match normals {
            Normals::NormalMatrix => normal_matrix * mesh.normals()[i],
            Normals::Geometric => face,
            Normals::ModelMatrix => irg_core::glam::Mat3::from_mat4(model) * mesh.normals()[i],
        });
        let Some((t, b)) = vjezba4::ray_triangle(origin, dir, p) else {
            continue;
        };
        if pick == Pick::Nearest && best.is_some_and(|(bt, _)| bt <= t) {
            continue;
        }
        let hit = Hit {
            triangle,
            vertices: p,
            normals: n,
            point: origin + dir * t,
            barycentric: b,
        };
        best = Some((t, hit));
    }
    best.map(|(_, h)| h)
}

/// The colour of a hit by the demo's method, with `shade(point, normal)` the model at a point:
/// the centre's colour with the plane's normal (constant shading), the vertex colours
/// interpolated (Gouraud: perspective-correct interpolation is linear in the triangle's own
/// barycentric coordinates) or the colour with the interpolated normal (Phong).
pub fn colour_of<M: Method>(hit: &Hit, shade: impl Fn(Vec3, Vec3) -> Vec3) -> Vec3 {
    let (p, n, b) = (hit.vertices, hit.normals, hit.barycentric);
    match M::EVALUATION {
        Evaluation::PerTriangle => {
            shade((p[0] + p[1] + p[2]) / 3.0, (p[1] - p[0]).cross(p[2] - p[0]))
        }
        Evaluation::PerVertex => {
            shade(p[0], n[0]) * b.x + shade(p[1], n[1]) * b.y + shade(p[2], n[2]) * b.z
        }
        Evaluation::PerFragment => shade(hit.point, n[0] * b.x + n[1] * b.y + n[2] * b.z),
    }
}

/// What the CPU model predicts at pixel (px, py) for the shown mesh, by the demo's method (see
/// [`colour_of`]) on the nearest triangle the pixel's ray hits. `None` when the ray misses the
/// mesh.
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
    expected_picked(demo, size, (px, py), normals, Pick::Nearest)
}

/// [`expected_with`] on the triangle `pick` chooses.
pub fn expected_picked<M: Method>(
    demo: &ShadingDemo<M>,
    size: (u32, u32),
    pixel: (u32, u32),
    normals: Normals,
    pick: Pick,
) -> Option<Vec3> {
    let material = &demo.shown().material;
    let (lights, options, eye) = (demo.lights(), &demo.options, demo.camera.transform.position);
    let hit = hit_at(demo, size, pixel, normals, pick)?;
    Some(colour_of::<M>(&hit, |p, n| {
        options.shade(lights, material, p, n, eye)
    }))
}

/// The chapter's model summed over `lights`, written out here (not [`LightingOptions::shade`])
/// and not tone mapped: per light Ia·ka + Id·kd·max(0, n·l) +
/// Is·ks·max(0, r·v)^n with r = 2(n·l)n - l, the specular term only where n·l > 0.
pub fn raw_phong(lights: &[Light], material: &Material, p: Vec3, n: Vec3, eye: Vec3) -> Vec3 {
    let n = n.normalize();
    let v = (eye - p).normalize();
    let mut sum = Vec3::ZERO;
    for light in lights {
        let l = (light.transform.position - p).normalize();
        let nl = n.dot(l);
        sum += light.ambient * material.ambient;
        if nl > 0.0 {
            let r = 2.0 * nl * n - l;
            let rv = r.dot(v).max(0.0);
            let s = if rv > 0.0 {
                rv.powf(material.shininess)
            } else {
                0.0
            };
            sum += light.diffuse * material.diffuse * nl + light.specular * material.specular * s;
        }
    }
    sum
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
    let Some(mut run) = run_on::<ShadingDemo<M>>(tilted_quad_model(), "") else {
        return compared;
    };
    let demo = run.exercise_mut();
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
    model: TempModel,
    normals: Normals,
    setup: impl Fn(&mut ShadingDemo<M>),
) -> usize {
    let Some(mut run) = run_on::<ShadingDemo<M>>(model, "") else {
        return 0;
    };
    let demo = run.exercise_mut();
    quad_scene(demo);
    setup(demo);
    run.script("frames 1");
    let compared = assert_grid_matches(&run, "the CPU model", 7, 200, |demo, px, py| {
        expected_with(demo, SIZE, px, py, normals)
    });
    assert_eq!(run.gl_errors(), 0);
    compared
}

/// Compares every `step`-th pixel of the run's last frame (a border of 4 left out) with
/// `predict(demo, px, py)`, 8-bit within 1; `None` predicts nothing there. Pixels at a jump or a
/// kink of the prediction (a triangle edge of constant shading, a toon band, an edge between two
/// triangles, where a clamp sets in: the second difference to the neighbours is above 2/255) are
/// left out, since a last-bit difference decides their side. Panics with the
/// differing pixels, or when fewer than `min` could be compared; returns how many were.
pub fn assert_grid_matches<M: Method>(
    run: &TestRun<ShadingDemo<M>>,
    what: &str,
    step: usize,
    min: usize,
    predict: impl Fn(&ShadingDemo<M>, u32, u32) -> Option<Vec3>,
) -> usize {
    let demo = run.exercise();
    let (w, h) = run.image.dimensions();
    let q = |c: Vec3| rgb8(c.to_array());
    let (mut compared, mut outliers) = (0, Vec::new());
    for py in (4..h - 4).step_by(step) {
        for px in (4..w - 4).step_by(step) {
            let Some(here) = predict(demo, px, py) else {
                continue;
            };
            // A jump (or a kink, where a clamp sets in) shows in the second difference; a smooth
            // gradient, however steep, does not.
            let bent = |a: (u32, u32), b: (u32, u32)| match (
                predict(demo, a.0, a.1),
                predict(demo, b.0, b.1),
            ) {
                (Some(a), Some(b)) => (a + b - 2.0 * here).abs().max_element() > 2.0 / 255.0,
                _ => true,
            };
            if bent((px - 1, py), (px + 1, py)) || bent((px, py - 1), (px, py + 1)) {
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
        "{} of {compared} pixels differ from {what}:\n{}",
        outliers.len(),
        outliers.join("\n")
    );
    assert!(
        compared >= min,
        "{what}: only {compared} pixels could be compared"
    );
    compared
}

/// A light behind the quad: every pixel shows only the ambient term Ia * ka.
pub fn assert_back_lit_is_ambient_only<M: Method>() {
    let Some(mut run) = run_on::<ShadingDemo<M>>(quad_model(), "") else {
        return;
    };
    let demo = run.exercise_mut();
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
/// hue-keeping tone map and with Reinhard's, toon shading, roughness, each term alone.
pub fn option_variants() -> Vec<(&'static str, LightingOptions, bool)> {
    let d = LightingOptions::default();
    vec![
        ("default", d, false),
        (
            "three lights, scaled sums",
            LightingOptions {
                tone_map: crate::lighting::ToneMap::Scale,
                ..d
            },
            true,
        ),
        (
            "three lights, Reinhard",
            LightingOptions {
                tone_map: crate::lighting::ToneMap::Reinhard,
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
            "ambient only",
            LightingOptions {
                components: crate::lighting::Components::Ambient,
                ..d
            },
            false,
        ),
        (
            "diffuse only",
            LightingOptions {
                components: crate::lighting::Components::Diffuse,
                ..d
            },
            false,
        ),
        (
            "specular only",
            LightingOptions {
                components: crate::lighting::Components::Specular,
                ..d
            },
            false,
        ),
    ]
}

/// Pixels of the quad (the pixel and its four neighbours hit it) on a grid of every `step`-th.
fn quad_pixels<M: Method>(demo: &ShadingDemo<M>, step: usize) -> Vec<(u32, u32)> {
    let on = |x: u32, y: u32| hit_at(demo, SIZE, (x, y), Normals::NormalMatrix, Pick::Nearest);
    (4..SIZE.1 - 4)
        .step_by(step)
        .flat_map(|y| (4..SIZE.0 - 4).step_by(step).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            [(x, y), (x - 1, y), (x + 1, y), (x, y - 1), (x, y + 1)]
                .iter()
                .all(|&(a, b)| on(a, b).is_some())
        })
        .collect()
}

/// Keys 0 1 2 3 (figure 8.4): each sets exactly `components` (full, ambient, diffuse, specular);
/// with key 1 every pixel of the quad is Ia·ka (computed here from the light and the material),
/// and in a scene whose sums stay below 1 (checked with [`raw_phong`]) the renders of 1, 2 and 3
/// add up to the render of 0, pixel by pixel. Returns the quad pixels compared.
pub fn assert_components_add_up<M: Method>() -> usize {
    use crate::lighting::Components;
    let Some(mut run) = run_on::<ShadingDemo<M>>(quad_model(), "") else {
        return 0;
    };
    quad_scene(run.exercise_mut());
    run.script("frames 1");
    let initial = run.image.clone();
    let mut images = Vec::new();
    for (key, components) in [
        ("1", Components::Ambient),
        ("2", Components::Diffuse),
        ("3", Components::Specular),
        ("0", Components::All),
    ] {
        run.script(&format!("key {key}"));
        assert_eq!(
            run.exercise().options,
            LightingOptions {
                components,
                ..LightingOptions::default()
            },
            "key {key} must set only the components"
        );
        images.push(run.image.clone());
    }
    assert!(images[3] == initial, "key 0 must give back the full model");
    let demo = run.exercise();
    let (light, material) = (demo.light, demo.shown().material);
    let ambient = rgb8((light.ambient * material.ambient).to_array());
    let pixels = quad_pixels(demo, 3);
    assert!(pixels.len() > 1000, "only {} quad pixels", pixels.len());
    let eye = demo.camera.transform.position;
    let (mut diffuse_max, mut specular_max) = (0u8, 0u8);
    for &(x, y) in &pixels {
        // The scene must not overflow anywhere the model is evaluated, or clamping breaks the sum.
        let hit = hit_at(demo, SIZE, (x, y), Normals::NormalMatrix, Pick::Nearest).unwrap();
        colour_of::<M>(&hit, |p, n| {
            let raw = raw_phong(&[light], &material, p, n, eye);
            assert!(raw.max_element() < 1.0, "the sum overflows at {p}: {raw}");
            raw
        });
        let [a, d, s, all] = [0, 1, 2, 3].map(|i| images[i].get_pixel(x, y).0);
        assert!(
            testing::near(a, ambient, 1) && a == images[0].get_pixel(pixels[0].0, pixels[0].1).0,
            "key 1 at ({x},{y}): {a:?}, Ia·ka is {ambient:?} everywhere"
        );
        for c in 0..3 {
            let sum = u32::from(a[c]) + u32::from(d[c]) + u32::from(s[c]);
            assert!(
                sum.abs_diff(u32::from(all[c])) <= 2,
                "({x},{y}) channel {c}: ambient {a:?} + diffuse {d:?} + specular {s:?} vs full {all:?}"
            );
        }
        diffuse_max = diffuse_max.max(d[0]);
        specular_max = specular_max.max(s[0]);
    }
    assert!(
        diffuse_max > 40 && specular_max > 5,
        "the terms must show: diffuse up to {diffuse_max}, specular up to {specular_max}"
    );
    assert_eq!(run.gl_errors(), 0);
    pixels.len()
}

/// Key X on a quad whose sums exceed 1 on part of it (Id doubled, kd 0.9 in red): clamp shows min(sum, 1) per
/// channel, scale divides by the largest channel when it exceeds 1 (the ratios of the channels
/// kept), Reinhard shows sum / (1 + sum), each computed here from [`raw_phong`] and compared
/// pixel by pixel; X cycles clamp, scale, Reinhard, clamp and changes nothing else.
pub fn assert_tone_maps_of_an_overflowing_sum<M: Method>() {
    use crate::lighting::ToneMap;
    let Some(mut run) = run_on::<ShadingDemo<M>>(quad_model(), "") else {
        return;
    };
    let demo = run.exercise_mut();
    quad_scene(demo);
    demo.light.diffuse *= 2.0;
    // Nearer the quad and to one side: n·l from about 0.3 to 1, so the red sum exceeds 1 on part
    // of it only (for constant shading: at one triangle's centre of the two).
    demo.light.transform.position = Vec3::new(1.4, -0.9, 1.0);
    demo.shown_mut().material.diffuse = Vec3::new(0.9, 0.6, 0.3);
    run.script("frames 1");
    type Map = fn(Vec3) -> Vec3;
    let maps: [(&str, ToneMap, Map); 4] = [
        ("clamp", ToneMap::Clamp, |c| c.min(Vec3::ONE)),
        ("scale", ToneMap::Scale, |c| c / c.max_element().max(1.0)),
        ("Reinhard", ToneMap::Reinhard, |c| c / (Vec3::ONE + c)),
        ("clamp again", ToneMap::Clamp, |c| c.min(Vec3::ONE)),
    ];
    let predict = |demo: &ShadingDemo<M>, px: u32, py: u32, map: Map| {
        let hit = hit_at(demo, SIZE, (px, py), Normals::NormalMatrix, Pick::Nearest)?;
        let (lights, material) = (demo.lights(), &demo.shown().material);
        let eye = demo.camera.transform.position;
        Some(colour_of::<M>(&hit, |p, n| {
            map(raw_phong(lights, material, p, n, eye))
        }))
    };
    // The scene must overflow, and clamp and scale must tell apart, or the check proves nothing.
    let demo = run.exercise();
    let pixels = quad_pixels(demo, 5);
    let raw = |(x, y): (u32, u32)| predict(demo, x, y, |c| c).unwrap();
    let over = pixels
        .iter()
        .filter(|&&p| raw(p).max_element() > 1.02)
        .count();
    let under = pixels
        .iter()
        .filter(|&&p| raw(p).max_element() < 1.0)
        .count();
    let apart = pixels
        .iter()
        .filter(|&&(x, y)| {
            let (c, s) = (maps[0].2, maps[1].2);
            (predict(demo, x, y, c).unwrap() - predict(demo, x, y, s).unwrap())
                .abs()
                .max_element()
                > 10.0 / 255.0
        })
        .count();
    eprintln!(
        "tone maps: {over} of {} quad pixels overflow, {under} stay in range, {apart} tell clamp from scale",
        pixels.len()
    );
    assert!(
        over > 100 && under > 20 && apart > 100,
        "{over} of {} quad pixels overflow, {under} stay in range, {apart} tell clamp from scale",
        pixels.len()
    );
    for (i, (name, tone_map, map)) in maps.into_iter().enumerate() {
        if i > 0 {
            run.script("key x");
        }
        let options = run.exercise().options;
        assert_eq!(
            options,
            LightingOptions {
                tone_map,
                ..LightingOptions::default()
            },
            "X must step the tone map to {name} and change nothing else"
        );
        assert_grid_matches(&run, name, 5, 300, |demo, px, py| {
            predict(demo, px, py, map)
        });
    }
    assert_eq!(run.gl_errors(), 0);
}

/// The colour of face `id` (figure 8.1), as lighting.glsl's face_color computes it from the
/// primitive's number: Knuth's multiplicative hash h = (id + 1)·2654435761 mod 2^32, red from
/// bits 8..16, green 16..24, blue 24..32.
pub fn face_colour(id: u32) -> [u8; 4] {
    let h = (id + 1).wrapping_mul(2_654_435_761);
    [(h >> 8) as u8, (h >> 16) as u8, (h >> 24) as u8, 255]
}

/// Key R on the sphere: every pixel away from a triangle's edge shows exactly [`face_colour`] of
/// the triangle it sees (its number in the file). Returns (pixels, distinct triangles) compared.
pub fn assert_random_colours_are_the_hash<M: Method>() -> (usize, usize) {
    let Some(sphere) = irg_core::assets::Assets::locate()
        .ok()
        .and_then(|a| a.resource("scene/sphere.obj").ok())
    else {
        panic!("resources/scene/sphere.obj is missing");
    };
    let Some(run) = testing::run_with_model::<ShadingDemo<M>>(Some(SIZE), Some(sphere), "key r")
    else {
        return (0, 0);
    };
    let demo = run.exercise();
    assert!(demo.random_colors);
    let tri = |x: u32, y: u32| {
        hit_at(demo, SIZE, (x, y), Normals::NormalMatrix, Pick::Nearest).map(|h| h.triangle)
    };
    let (mut compared, mut triangles, mut wrong) = (0, Vec::new(), Vec::new());
    for y in (4..SIZE.1 - 4).step_by(5) {
        for x in (4..SIZE.0 - 4).step_by(5) {
            let Some(t) = tri(x, y) else { continue };
            if [(x - 1, y), (x + 1, y), (x, y - 1), (x, y + 1)]
                .iter()
                .any(|&(a, b)| tri(a, b) != Some(t))
            {
                continue;
            }
            compared += 1;
            triangles.push(t);
            let (want, got) = (face_colour(t as u32), run.pixel(x, y));
            if want[..3] != got[..3] {
                wrong.push(format!(
                    "({x},{y}) triangle {t}: {got:?}, the hash gives {want:?}"
                ));
            }
        }
    }
    triangles.sort_unstable();
    triangles.dedup();
    assert!(
        wrong.is_empty(),
        "{} of {compared} pixels are not their face's colour:\n{}",
        wrong.len(),
        wrong[..wrong.len().min(8)].join("\n")
    );
    assert!(
        compared > 250 && triangles.len() > 30,
        "only {compared} pixels of {} triangles compared",
        triangles.len()
    );
    assert_eq!(run.gl_errors(), 0);
    (compared, triangles.len())
}

/// Two parallel quads facing the eye, the near one (z = 0.5) first in the file and the far one
/// (z = -0.5) second, the far one hidden behind the near one.
pub fn two_quads_model() -> TempModel {
    write_obj(
        "two-quads",
        "v -1 -1 0.5\nv 1 -1 0.5\nv 1 1 0.5\nv -1 1 0.5\n\
         v -1 -1 -0.5\nv 1 -1 -0.5\nv 1 1 -0.5\nv -1 1 -0.5\nvn 0 0 1\n\
         f 1//1 2//1 3//1\nf 1//1 3//1 4//1\nf 5//1 6//1 7//1\nf 5//1 7//1 8//1\n",
    )
}

/// Key Z on [`two_quads_model`]: with the z-buffer the near quad's colour shows (the nearest
/// triangle), without it the far quad's wherever it covers the pixel (the last one drawn), each
/// compared with the CPU model; the two differ visibly on many pixels.
pub fn assert_z_buffer_keeps_the_nearest_quad<M: Method>() {
    let Some(mut run) = run_on::<ShadingDemo<M>>(two_quads_model(), "") else {
        return;
    };
    quad_scene(run.exercise_mut());
    run.script("frames 1");
    let demo = run.exercise();
    assert!(demo.z_buffer);
    let pick = |demo: &ShadingDemo<M>, x, y, pick| {
        expected_picked(demo, SIZE, (x, y), Normals::NormalMatrix, pick)
    };
    let apart = quad_pixels(demo, 4)
        .into_iter()
        .filter(|&(x, y)| {
            let near = hit_at(demo, SIZE, (x, y), Normals::NormalMatrix, Pick::Nearest).unwrap();
            let last = hit_at(demo, SIZE, (x, y), Normals::NormalMatrix, Pick::LastDrawn).unwrap();
            let a = pick(demo, x, y, Pick::Nearest).unwrap();
            let b = pick(demo, x, y, Pick::LastDrawn).unwrap();
            near.triangle < 2 && last.triangle >= 2 && (a - b).abs().max_element() > 3.0 / 255.0
        })
        .count();
    assert!(
        apart > 200,
        "the quads differ visibly on only {apart} pixels"
    );
    assert_grid_matches(&run, "the near quad", 5, 300, |d, x, y| {
        pick(d, x, y, Pick::Nearest)
    });
    run.script("key z");
    assert!(!run.exercise().z_buffer);
    assert_grid_matches(&run, "the quad drawn last", 5, 300, |d, x, y| {
        pick(d, x, y, Pick::LastDrawn)
    });
    assert_eq!(run.gl_errors(), 0);
}

/// Key B on the quad seen from behind: with culling (the default) it is not drawn, every pixel
/// it covers shows the background; without, it is lit as the CPU model says.
pub fn assert_culling_hides_a_quad_seen_from_behind<M: Method>() {
    let Some(mut run) = run_on::<ShadingDemo<M>>(quad_model(), "") else {
        return;
    };
    let demo = run.exercise_mut();
    quad_scene(demo);
    demo.camera = Camera::looking_at(Vec3::new(0.0, 0.0, -2.5), Vec3::ZERO, Vec3::Y);
    // On the quad's front side, its marker out of the eye's view.
    demo.light.transform.position = Vec3::new(2.5, -1.5, 1.5);
    run.script("frames 1");
    assert!(run.exercise().culling);
    let background = rgb8(crate::demo::CLEAR);
    let pixels = quad_pixels(run.exercise(), 5);
    assert!(
        pixels.len() > 300,
        "the quad covers only {} pixels",
        pixels.len()
    );
    for &(x, y) in &pixels {
        assert!(
            testing::near(run.pixel(x, y), background, 1),
            "culling on: the back face shows at ({x},{y}): {:?}",
            run.pixel(x, y)
        );
    }
    run.script("key b");
    assert!(!run.exercise().culling);
    assert_grid_matches(&run, "the back face, lit", 5, 300, |d, x, y| {
        expected(d, SIZE, x, y)
    });
    assert_eq!(run.gl_errors(), 0);
}

/// The quad with a deliberately wrong normal in its file, (-0.6, 0, 0.8) instead of its plane's
/// (0, 0, 1).
pub fn wrong_normal_quad_model() -> TempModel {
    write_obj(
        "wrong-normal-quad",
        "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn -0.6 0 0.8\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n",
    )
}

/// Key N on [`wrong_normal_quad_model`]: before it, the mesh's normals are the file's and the
/// pixels are those of the file's normal; after it, those of formula 8.1 (on a flat quad: the
/// plane's normal from its vertices, [`Normals::Geometric`]). Constant shading never uses vertex
/// normals: both are the plane's; the other methods must see the difference.
pub fn assert_key_n_recomputes_the_normals<M: Method>() {
    let Some(mut run) = run_on::<ShadingDemo<M>>(wrong_normal_quad_model(), "") else {
        return;
    };
    quad_scene(run.exercise_mut());
    run.script("frames 1");
    let demo = run.exercise();
    assert!(!demo.recomputed_normals());
    let file = Vec3::new(-0.6, 0.0, 0.8);
    assert!(
        demo.shown_mesh()
            .normals()
            .iter()
            .all(|n| (*n - file).length() < 1e-5),
        "the file's normals: {:?}",
        demo.shown_mesh().normals()
    );
    let (cx, cy) = (SIZE.0 / 2, SIZE.1 / 2);
    let from_file = expected_with(demo, SIZE, cx, cy, Normals::NormalMatrix).unwrap();
    let geometric = expected_with(demo, SIZE, cx, cy, Normals::Geometric).unwrap();
    if M::EVALUATION != Evaluation::PerTriangle {
        assert!(
            (from_file - geometric).abs().max_element() > 0.05,
            "the scene cannot tell the normals apart: {from_file} vs {geometric}"
        );
    }
    assert_grid_matches(&run, "the file's normal", 7, 200, |d, x, y| {
        expected_with(d, SIZE, x, y, Normals::NormalMatrix)
    });
    run.script("key n");
    assert_grid_matches(&run, "formula 8.1's normal", 7, 200, |d, x, y| {
        expected_with(d, SIZE, x, y, Normals::Geometric)
    });
    assert!(run.exercise().recomputed_normals());
    assert_eq!(run.gl_errors(), 0);
}

/// Key M: the cube (its normals by formula 8.1) instead of the model, with the exercise's light,
/// seen from the upper left so that three faces and its outline show, compared with the CPU
/// model pixel by pixel. Returns the pixels compared.
pub fn assert_cube_matches_cpu<M: Method>() -> usize {
    let Some(mut run) = testing::run::<ShadingDemo<M>>(Some(SIZE), "key m") else {
        return 0;
    };
    assert!(run.exercise().show_cube && run.exercise().shown_mesh().computed_normals());
    // The normals the pixels are predicted from are formula 8.1's, worked out here: at each corner
    // the normalised sum of the unit normals of the triangles there.
    let mesh = run.exercise().shown_mesh();
    for (v, n) in mesh.positions().iter().zip(mesh.normals()) {
        let sum: Vec3 = mesh
            .indices()
            .chunks_exact(3)
            .map(|t| [0, 1, 2].map(|k| mesh.positions()[t[k] as usize]))
            .filter(|p| p.contains(v))
            .map(|[a, b, c]| (b - a).cross(c - a).normalize())
            .sum();
        assert!(
            (*n - sum.normalize()).length() < 1e-5,
            "the cube's normal at {v}: {n}, formula 8.1 gives {}",
            sum.normalize()
        );
    }
    // The light (and its marker) behind this eye.
    run.exercise_mut().camera = Camera::looking_at(Vec3::new(-2.5, 2.0, 3.5), Vec3::ZERO, Vec3::Y);
    run.script("frames 1");
    let background = rgb8(crate::demo::CLEAR);
    let off_cube = (0..SIZE.1)
        .flat_map(|y| (0..SIZE.0).map(move |x| (x, y)))
        .filter(|&(x, y)| expected(run.exercise(), SIZE, x, y).is_none())
        .filter(|&(x, y)| !testing::near(run.pixel(x, y), background, 1))
        .count();
    assert!(
        off_cube <= 20,
        "{off_cube} pixels off the cube are not background"
    );
    let compared = assert_grid_matches(&run, "the cube", 3, 500, |d, x, y| expected(d, SIZE, x, y));
    assert_eq!(run.gl_errors(), 0);
    compared
}

/// The checks of the keys every method of lab 8 must pass, as `#[test]`s of the crate that
/// invokes it with its [`Method`]: `vjezba8c::lab8_key_tests!(PhongShading);` in vjezba8c's tests,
/// the same with `ConstantShading` and `GouraudShading` in vjezba8a's and vjezba8b's.
#[macro_export]
macro_rules! lab8_key_tests {
    ($method:ty) => {
        /// The normal matrix (mat3(transpose(inverse(model))), the chapter's hint) with a model that is
        /// turned and scaled non-uniformly: the colours are those of the surface's true normal.
        #[test]
        fn normals_stay_true_under_a_non_uniform_scale() {
            let compared = $crate::checks::assert_normal_matrix_keeps_normals_true::<$method>();
            eprintln!("{compared} pixels compared");
        }

        /// Keys 0 1 2 3: each sets only the components; 1 is Ia·ka everywhere, and 1 + 2 + 3 = 0.
        #[test]
        fn keys_0_to_3_show_the_terms_that_add_up_to_the_model() {
            let compared = $crate::checks::assert_components_add_up::<$method>();
            eprintln!("{compared} quad pixels compared");
        }

        /// Key X on sums above 1: clamp, scale (ratios kept) and Reinhard as computed in the test.
        #[test]
        fn key_x_maps_sums_above_one_by_clamp_scale_and_reinhard() {
            $crate::checks::assert_tone_maps_of_an_overflowing_sum::<$method>();
        }

        /// Key R: each face shows exactly the colour the shader's hash gives its number.
        #[test]
        fn key_r_gives_each_face_its_hash_colour() {
            let (pixels, faces) = $crate::checks::assert_random_colours_are_the_hash::<$method>();
            eprintln!("{pixels} pixels of {faces} faces compared");
        }

        /// Key Z: the near quad with the z-buffer, the one drawn last without.
        #[test]
        fn key_z_nearest_quad_with_the_z_buffer_last_drawn_without() {
            $crate::checks::assert_z_buffer_keeps_the_nearest_quad::<$method>();
        }

        /// Key B: a quad seen from behind is culled, and lit as expected without culling.
        #[test]
        fn key_b_culls_a_quad_seen_from_behind() {
            $crate::checks::assert_culling_hides_a_quad_seen_from_behind::<$method>();
        }

        /// Key N: the file's (wrong) normal before, formula 8.1's after.
        #[test]
        fn key_n_replaces_a_wrong_file_normal_by_formula_8_1() {
            $crate::checks::assert_key_n_recomputes_the_normals::<$method>();
        }

        /// Key M: the cube, pixel by pixel as the CPU model says.
        #[test]
        fn key_m_shows_the_cube_as_the_cpu_model_says() {
            let compared = $crate::checks::assert_cube_matches_cpu::<$method>();
            eprintln!("{compared} cube pixels compared");
        }
    };
}
