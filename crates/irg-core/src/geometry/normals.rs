//! Face normals (formula 4.2) and vertex normals (formula 8.1).

use glam::Vec3;

use super::{triangles, GeometryError};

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

/// Vertex normals by formula 8.1: for every vertex, the normalised sum of the unit normals of the
/// faces sharing it (lab 8 asks for the normalised mean of normalised face normals; the mean and
/// the sum differ only in length). Each face counts once per vertex, whatever its area.
///
/// Degenerate faces are skipped; a vertex used by no remaining face, or whose face normals cancel
/// out, gets `Vec3::ZERO` rather than NaN.
///
/// # Errors
/// [`GeometryError::IndexCount`] or [`GeometryError::IndexOutOfRange`] for a malformed index list.
pub fn vertex_normals(positions: &[Vec3], indices: &[u32]) -> Result<Vec<Vec3>, GeometryError> {
    let mut sums = vec![Vec3::ZERO; positions.len()];
    for (ids, [a, b, c]) in triangles(positions, indices)? {
        let n = face_normal(a, b, c);
        for i in ids {
            sums[i] += n;
        }
    }
    Ok(sums.into_iter().map(Vec3::normalize_or_zero).collect())
}

#[cfg(test)]
mod tests {
    use super::super::test_meshes::cube;
    use super::*;
    use std::f32::consts::PI;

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

    #[test]
    fn cube_vertex_normals_are_the_mean_of_three_faces() {
        let (p, i) = cube();
        let normals = vertex_normals(&p, &i).unwrap();
        for (v, n) in p.iter().zip(&normals) {
            // Each corner touches three faces; their unit normals are the signs of its coordinates
            // along each axis. Triangles split faces, so one face may appear twice at a corner:
            // the test checks formula 8.1 literally over triangles.
            let mut sum = Vec3::ZERO;
            for t in i.chunks(3) {
                let [a, b, c] = [0, 1, 2].map(|k| p[t[k] as usize]);
                if [a, b, c].contains(v) {
                    sum += face_normal(a, b, c);
                }
            }
            assert!((*n - sum.normalize()).length() < 1e-6);
            assert!((n.length() - 1.0).abs() < 1e-6);
            // Every component points away from the centre, as for the corner of a cube.
            assert!((*n * *v).min_element() > 0.0, "{v} {n}");
        }
    }

    /// A UV sphere with shared seam and poles: formula 8.1 approaches the analytic normal, the
    /// position itself on a unit sphere.
    #[test]
    fn uv_sphere_vertex_normals_are_radial() {
        let (rings, segments) = (24u32, 48u32);
        let mut positions = vec![Vec3::Y];
        for r in 1..rings {
            let theta = PI * r as f32 / rings as f32;
            for s in 0..segments {
                let phi = 2.0 * PI * s as f32 / segments as f32;
                positions.push(Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.cos(),
                    -theta.sin() * phi.sin(),
                ));
            }
        }
        positions.push(-Vec3::Y);
        let south = positions.len() as u32 - 1;
        let ring = |r: u32, s: u32| 1 + (r - 1) * segments + s % segments;
        let mut indices = Vec::new();
        for s in 0..segments {
            indices.extend([0, ring(1, s), ring(1, s + 1)]);
            indices.extend([south, ring(rings - 1, s + 1), ring(rings - 1, s)]);
        }
        for r in 1..rings - 1 {
            for s in 0..segments {
                let (a, b, c, d) = (
                    ring(r, s),
                    ring(r + 1, s),
                    ring(r + 1, s + 1),
                    ring(r, s + 1),
                );
                indices.extend([a, b, c, a, c, d]);
            }
        }
        let normals = vertex_normals(&positions, &indices).unwrap();
        for (p, n) in positions.iter().zip(&normals) {
            assert!(n.dot(*p) > 0.999, "{p}: {n}");
        }
    }

    #[test]
    fn degenerate_faces_are_skipped_and_bad_indices_rejected() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::X * 2.0];
        // Triangle 1 is collinear (0, 1, 3) and must not disturb vertex 0's normal.
        let n = vertex_normals(&p, &[0, 1, 2, 0, 1, 3]).unwrap();
        assert_eq!(n[0], Vec3::Z);
        assert_eq!(n[3], Vec3::ZERO);
        assert_eq!(
            vertex_normals(&p, &[0, 1]),
            Err(GeometryError::IndexCount { len: 2 })
        );
        assert_eq!(
            vertex_normals(&p, &[0, 1, 2, 0, 1, 4]),
            Err(GeometryError::IndexOutOfRange {
                triangle: 1,
                index: 4,
                vertex_count: 4
            })
        );
    }
}
