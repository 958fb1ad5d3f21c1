//! What the test files of vjezba10 share: where the camera sees a point, the ambient-only
//! picture a shadowed fragment must equal, and what a pixel's ray meets in the scene.

// Each test file includes this module and uses part of it.
#![allow(dead_code)]

use image::RgbaImage;
use irg_core::glam::{Mat3, Vec2, Vec3};
use irg_core::testing::TestRun;
use vjezba10::Vjezba10;

/// The image pixel (origin top-left) where the camera sees a world point, in a picture of `size`.
pub fn pixel_of(ex: &Vjezba10, p: Vec3, (w, h): (u32, u32)) -> (u32, u32) {
    let clip = ex.camera.perspective_matrix(w, h) * ex.camera.view_matrix() * p.extend(1.0);
    let ndc = clip.truncate() / clip.w;
    assert!(
        ndc.x.abs() < 1.0 && ndc.y.abs() < 1.0,
        "{p} is off screen: {ndc}"
    );
    let x = (ndc.x * 0.5 + 0.5) * w as f32;
    let y = (0.5 - ndc.y * 0.5) * h as f32;
    (x as u32, y as u32)
}

/// Renders with every light's diffuse and specular at zero: the ambient term alone. The lights
/// are restored (and rendered) afterwards.
pub fn ambient_only(run: &mut TestRun<Vjezba10>) -> RgbaImage {
    let ex = run.exercise_mut();
    let saved = (ex.white, ex.rgb);
    for s in ex.white.iter_mut().chain(ex.rgb.iter_mut()) {
        s.diffuse = Vec3::ZERO;
        s.specular = Vec3::ZERO;
    }
    run.script("");
    let image = run.image.clone();
    let ex = run.exercise_mut();
    (ex.white, ex.rgb) = saved;
    run.script("");
    image
}

/// The scene's bodies in world space, for what a pixel's ray shows: each body's triangles, with its
/// vertex normals turned by its normal matrix (worked out here as the inverse transpose), and its
/// bounding box.
pub struct World {
    bodies: Vec<WorldBody>,
}

struct WorldBody {
    lo: Vec3,
    hi: Vec3,
    triangles: Vec<([Vec3; 3], [Vec3; 3])>,
}

/// What a ray met first: which body, where, and the body's interpolated unit normal there.
#[derive(Debug, Clone, Copy)]
pub struct WorldHit {
    /// Index into the scene's bodies.
    pub body: usize,
    /// The point hit.
    pub point: Vec3,
    /// The vertex normals interpolated at the point (barycentric, exact for perspective), unit.
    pub normal: Vec3,
}

impl World {
    /// Every body of the exercise's scene.
    pub fn of(ex: &Vjezba10) -> World {
        let bodies = ex
            .scene
            .bodies
            .iter()
            .map(|b| {
                let m = b.transform.model_matrix();
                let normal_matrix = Mat3::from_mat4(m).inverse().transpose();
                let mesh = &ex.scene.meshes[b.mesh];
                let p: Vec<Vec3> = mesh
                    .positions()
                    .iter()
                    .map(|&v| m.transform_point3(v))
                    .collect();
                let n: Vec<Vec3> = mesh.normals().iter().map(|&v| normal_matrix * v).collect();
                let triangles = mesh
                    .indices()
                    .chunks_exact(3)
                    .map(|t| {
                        let ids = [t[0] as usize, t[1] as usize, t[2] as usize];
                        (ids.map(|i| p[i]), ids.map(|i| n[i]))
                    })
                    .collect();
                WorldBody {
                    lo: p.iter().copied().fold(Vec3::INFINITY, Vec3::min),
                    hi: p.iter().copied().fold(Vec3::NEG_INFINITY, Vec3::max),
                    triangles,
                }
            })
            .collect();
        World { bodies }
    }

    /// The first body the ray from `origin` along `dir` meets (Möller–Trumbore per triangle,
    /// `vjezba4::ray_triangle`, after a slab test against each body's box).
    pub fn first_hit(&self, origin: Vec3, dir: Vec3) -> Option<WorldHit> {
        let inv = dir.recip();
        let mut best: Option<(f32, WorldHit)> = None;
        for (i, body) in self.bodies.iter().enumerate() {
            let (t1, t2) = ((body.lo - origin) * inv, (body.hi - origin) * inv);
            let (enter, leave) = (t1.min(t2).max_element(), t1.max(t2).min_element());
            if enter > leave || leave <= 0.0 || best.is_some_and(|(t, _)| t < enter) {
                continue;
            }
            for &(p, n) in &body.triangles {
                let Some((t, b)) = vjezba4::ray_triangle(origin, dir, p) else {
                    continue;
                };
                if best.is_some_and(|(bt, _)| bt <= t) {
                    continue;
                }
                let normal = (n[0] * b.x + n[1] * b.y + n[2] * b.z).normalize_or_zero();
                best = Some((
                    t,
                    WorldHit {
                        body: i,
                        point: origin + dir * t,
                        normal,
                    },
                ));
            }
        }
        best.map(|(_, h)| h)
    }
}

/// The ray from the camera through the centre of image pixel (x, y) of a picture of `size`:
/// origin on the near plane and direction, unnormalised.
pub fn pixel_ray(ex: &Vjezba10, (x, y): (u32, u32), (w, h): (u32, u32)) -> (Vec3, Vec3) {
    let inverse = (ex.camera.perspective_matrix(w, h) * ex.camera.view_matrix()).inverse();
    let ndc = Vec2::new(
        2.0 * (x as f32 + 0.5) / w as f32 - 1.0,
        1.0 - 2.0 * (y as f32 + 0.5) / h as f32,
    );
    let near = inverse.project_point3(ndc.extend(-1.0));
    let far = inverse.project_point3(ndc.extend(1.0));
    (near, far - near)
}
