//! The back-face tests of lab 6 on the CPU: algorithms 1 and 2 in the scene, algorithm 3 after
//! projection. They decide as the geometry shaders do (`shaders/vjezba6/cull_*.geom`), so the tests
//! can say which faces the GPU must keep.

use irg_core::geometry::GeometryError;
use irg_core::glam::{Mat4, Vec3, Vec4};

/// Algorithm 1 (before projection): the triangle `a, b, c` is a front face when the eye lies above
/// its plane, `a*eye_x + b*eye_y + c*eye_z + d > 0`, with the plane by formulas 4.2 and 4.3: the
/// normal `n = (b - a) x (c - a)` of the counter-clockwise vertices and `d = -n . a`.
///
/// Algorithm 2 (`n . (eye - centroid) > 0`) gives the same answer: the centroid lies in the plane,
/// so `n . centroid = -d` and the two expressions are equal. A degenerate triangle is never front
/// facing (it has no side to show). Exactly edge-on faces (value 0) count as back faces.
pub fn is_front_facing_scene(a: Vec3, b: Vec3, c: Vec3, eye: Vec3) -> bool {
    // BEGIN SOLUTION
    // task: lab 6 (6.3), algorithm 1 or 2 on the CPU: whether the eye lies above the triangle's plane (the tests' reference for cull_scene.geom)
    // starter: missing!();
    // starter: let _ = (a, b, c, eye);
    // starter: true
    let n = (b - a).cross(c - a);
    // A zero normal (collinear vertices) would put every eye "on" the plane.
    if n == Vec3::ZERO || !n.is_finite() || !a.is_finite() {
        return false;
    }
    let d = -n.dot(a);
    n.dot(eye) + d > 0.0
    // END SOLUTION
}

/// Algorithm 3 (after projection): from clip-space vertices (`proj * view * model * V`), divide by
/// `w` first (lab 6's hint: deciding on undivided coordinates mixes an orthographic decision into a
/// perspective picture) and call the triangle front facing when the projected vertices run
/// counter-clockwise, as OpenGL's default `glFrontFace(GL_CCW)`.
///
/// When a vertex has `w <= 0` (at or behind the eye), division would mirror it, so the sign of the
/// determinant of the `(x, y, w)` columns is used instead: it equals the projected signed area times
/// `w_a w_b w_c`, and it is the orientation of the part that survives clipping.
pub fn is_front_facing_clip(a: Vec4, b: Vec4, c: Vec4) -> bool {
    // BEGIN SOLUTION
    // task: lab 6 (6.3), algorithm 3 on the CPU: whether the projected triangle runs counter-clockwise after dividing by w (the tests' reference for cull_clip.geom)
    // starter: missing!();
    // starter: let _ = (a, b, c);
    // starter: true
    if a.w > 0.0 && b.w > 0.0 && c.w > 0.0 {
        let [p, q, r] = [a, b, c].map(|v| v.truncate().truncate() / v.w);
        (q - p).perp_dot(r - p) > 0.0
    } else {
        let xyw = |v: Vec4| Vec3::new(v.x, v.y, v.w);
        irg_core::glam::Mat3::from_cols(xyw(a), xyw(b), xyw(c)).determinant() > 0.0
    }
    // END SOLUTION
}

/// Per-triangle front-face flags of a mesh by both tests.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FrontFaces {
    /// By [`is_front_facing_scene`], with the eye in the mesh's coordinate system.
    pub scene: Vec<bool>,
    /// By [`is_front_facing_clip`], after multiplying each vertex by `view_proj`.
    pub projected: Vec<bool>,
}

/// Classifies every triangle of a mesh with both back-face tests, e.g. to check that they agree
/// (they must, for every face that is not edge-on, as long as `eye` is the eye of `view_proj`).
///
/// # Errors
/// [`GeometryError::IndexCount`] or [`GeometryError::IndexOutOfRange`] for a malformed index list.
pub fn front_faces(
    positions: &[Vec3],
    indices: &[u32],
    eye: Vec3,
    view_proj: Mat4,
) -> Result<FrontFaces, GeometryError> {
    let (scene, projected) = irg_core::geometry::triangles(positions, indices)?
        .map(|(_, [a, b, c])| {
            let [pa, pb, pc] = [a, b, c].map(|v| view_proj * v.extend(1.0));
            (
                is_front_facing_scene(a, b, c, eye),
                is_front_facing_clip(pa, pb, pc),
            )
        })
        .unzip();
    Ok(FrontFaces { scene, projected })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    use irg_core::testing::kocka as cube;

    /// The unit outward normal of a counter-clockwise triangle.
    fn normal(a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
        (b - a).cross(c - a).normalize()
    }

    /// Lab 5's projection and a view of the origin from `eye`, by glam (lab 6 may use either of
    /// lab 5's programs; these tests need no particular builder).
    fn view_proj(eye: Vec3) -> Mat4 {
        Mat4::frustum_rh_gl(-0.5, 0.5, -0.5, 0.5, 1.0, 100.0)
            * Mat4::look_at_rh(eye, Vec3::ZERO, Vec3::Y)
    }

    /// Lab 5's eye (3, 4, 1) lies exactly in the plane of the normalised cube's face z = 1, so
    /// that face is edge-on there; one unit higher in z all three faces facing the eye show.
    #[test]
    fn cube_seen_from_a_corner() {
        let (p, i) = cube();
        let lab5 = front_faces(&p, &i, Vec3::new(3.0, 4.0, 1.0), Mat4::IDENTITY).unwrap();
        assert_eq!(lab5.scene.iter().filter(|&&v| v).count(), 4);
        let eye = Vec3::new(3.0, 4.0, 2.0);
        let f = front_faces(&p, &i, eye, view_proj(eye)).unwrap();
        assert_eq!(f.scene, f.projected);
        // The faces x = 1, y = 1 and z = 1 are visible: two triangles each.
        assert_eq!(f.scene.iter().filter(|&&v| v).count(), 6);
        for (t, front) in i.chunks(3).zip(&f.scene) {
            let [a, b, c] = [0, 1, 2].map(|k| p[t[k] as usize]);
            assert_eq!(*front, normal(a, b, c).dot(Vec3::ONE) > 0.0, "{t:?}");
        }
    }

    #[test]
    fn algorithm_2_equals_algorithm_1() {
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        for eye in [Vec3::new(0.3, 0.2, 1.0), Vec3::new(5.0, -3.0, -0.1)] {
            let n = (b - a).cross(c - a);
            let centroid = (a + b + c) / 3.0;
            assert_eq!(
                is_front_facing_scene(a, b, c, eye),
                n.dot(eye - centroid) > 0.0
            );
        }
        assert!(!is_front_facing_scene(
            Vec3::ZERO,
            Vec3::X,
            Vec3::X * 2.0,
            Vec3::Z
        ));
    }

    /// A face nearly edge-on: the eye is `delta` in front of (or behind) the plane x = 1.
    /// In f32 the projected area of such a face is ~delta while rounding in the matrices is ~1e-6
    /// of the coordinates, so both tests must still agree down to delta = 1e-3.
    #[test]
    fn nearly_edge_on_faces_agree() {
        let (p, i) = cube();
        for delta in [1e-1, 1e-2, 1e-3, -1e-3, -1e-2] {
            let eye = Vec3::new(1.0 + delta, 0.4, 6.0);
            let f = front_faces(&p, &i, eye, view_proj(eye)).unwrap();
            assert_eq!(f.scene, f.projected, "delta {delta}");
            // The triangles of face x = 1 (indices 2..6 of the manual's list) flip with delta.
            assert_eq!(f.scene[2], delta > 0.0, "delta {delta}");
        }
    }

    #[test]
    fn vertex_behind_the_eye_uses_the_homogeneous_orientation() {
        // A big CCW (seen from +z) triangle in the plane z = 0 around an eye at z = 1 looking
        // down -z: one vertex far behind the eye still leaves the visible part front facing.
        let eye = Vec3::new(0.0, 0.0, 1.0);
        let vp = Mat4::frustum_rh_gl(-0.5, 0.5, -0.5, 0.5, 0.5, 100.0)
            * Mat4::look_at_rh(eye, Vec3::new(0.0, -1.0, 0.0), Vec3::Z);
        let (a, b, c) = (
            Vec3::new(-5.0, -5.0, 0.0),
            Vec3::new(5.0, -5.0, 0.0),
            Vec3::new(0.0, 20.0, 0.0),
        );
        let [pa, pb, pc] = [a, b, c].map(|v| vp * v.extend(1.0));
        assert!([pa, pb, pc].iter().any(|v| v.w <= 0.0));
        assert!(is_front_facing_scene(a, b, c, eye));
        assert!(is_front_facing_clip(pa, pb, pc));
        assert!(!is_front_facing_clip(pa, pc, pb));
    }

    #[test]
    fn malformed_index_lists_are_errors() {
        let (p, _) = cube();
        assert_eq!(
            front_faces(&p, &[0, 1], Vec3::Z, Mat4::IDENTITY),
            Err(GeometryError::IndexCount { len: 2 })
        );
        assert_eq!(
            front_faces(&p, &[0, 1, 2, 0, 1, 8], Vec3::Z, Mat4::IDENTITY),
            Err(GeometryError::IndexOutOfRange {
                triangle: 1,
                index: 8,
                vertex_count: 8
            })
        );
    }

    proptest! {
        /// Random eyes around the cube; faces whose cosine with the eye vector is below 1e-3
        /// are left out (edge-on within f32 noise, where either answer is right).
        #[test]
        fn scene_and_projection_tests_agree(
            theta in 0.1f32..3.0, phi in 0.0f32..std::f32::consts::TAU, dist in 3.0f32..30.0
        ) {
            let eye = dist * Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
            let (p, i) = cube();
            let f = front_faces(&p, &i, eye, view_proj(eye)).unwrap();
            for (k, t) in i.chunks(3).enumerate() {
                let [a, b, c] = [0, 1, 2].map(|j| p[t[j] as usize]);
                let cos = normal(a, b, c).dot((eye - a).normalize());
                if cos.abs() > 1e-3 {
                    prop_assert_eq!(f.scene[k], f.projected[k], "triangle {} cos {}", k, cos);
                }
            }
        }
    }
}
