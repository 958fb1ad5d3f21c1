//! Face normals (formula 4.2). Vertex normals by formula 8.1 are lab 8's task, in vjezba8c
//! (`vjezba8c::vertex_normals`), which a [`Mesh`](crate::scene::Mesh) takes as its
//! [`NormalFormula`](crate::scene::NormalFormula).

use glam::Vec3;

/// Unit normal of the triangle `a, b, c`: `(b - a) x (c - a)` normalised (formula 4.2), so it
/// points to the side from which the triangle is seen counter-clockwise (outside, by lab 4's
/// convention). A degenerate triangle (collinear or coincident vertices) has no direction and
/// gives `Vec3::ZERO`.
pub fn face_normal(a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    let n = (b - a).cross(c - a);
    // A NaN vertex would otherwise give a NaN normal, and a Vec3::ZERO is what callers expect
    // for "no direction".
    if n.is_finite() && a.is_finite() {
        n.normalize_or_zero()
    } else {
        Vec3::ZERO
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_meshes::cube;
    use super::*;

    #[test]
    fn face_normal_is_unit_and_ccw_outward() {
        let n = face_normal(Vec3::ZERO, Vec3::X * 3.0, Vec3::Y * 3.0);
        assert_eq!(n, Vec3::Z);
        assert_eq!(face_normal(Vec3::ZERO, Vec3::Y, Vec3::X), -Vec3::Z);
        assert_eq!(face_normal(Vec3::ONE, Vec3::ONE, Vec3::X), Vec3::ZERO);
    }

    #[test]
    fn cube_faces_point_outward() {
        let (p, i) = cube();
        for t in i.chunks(3) {
            let [a, b, c] = [0, 1, 2].map(|k| p[t[k] as usize]);
            let centre = (a + b + c) / 3.0;
            assert!(face_normal(a, b, c).dot(centre) > 0.0, "{t:?}");
        }
    }
}
