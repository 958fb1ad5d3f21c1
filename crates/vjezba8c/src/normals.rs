//! Vertex normals by formula 8.1 (lab 8.2): for a model whose `.obj` has none. The template's
//! `Mesh` takes [`vertex_normals`] as its `NormalFormula`; labs 8a, 8b, 8c, 9 and 10 load their
//! models through [`load_model`], which gives it to every mesh.

use std::path::Path;

use irg_core::geometry::{face_normal, triangles, GeometryError};
use irg_core::glam::Vec3;
use irg_core::scene::{Material, Mesh, MeshError};
use irg_core::Ctx;

/// Vertex normals by formula 8.1: for every vertex, the normalised sum of the **normalised**
/// normals of the triangles sharing it (the manual: "normirana aritmetička sredina normiranih
/// normala ravnina poligona"; the mean and the sum differ only in length). Each triangle counts
/// once per vertex, whatever its area or its angle there.
///
/// Degenerate triangles are skipped; a vertex used by no remaining triangle, or whose triangle
/// normals cancel out, gets `Vec3::ZERO` rather than NaN.
///
/// # Errors
/// [`GeometryError::IndexCount`] or [`GeometryError::IndexOutOfRange`] for a malformed index list.
pub fn vertex_normals(positions: &[Vec3], indices: &[u32]) -> Result<Vec<Vec3>, GeometryError> {
    // BEGIN SOLUTION
    // task: vertex normals by formula 8.1: each vertex the normalised sum of the normalised normals (formula 4.2, face_normal) of the triangles that share it (lab 8, 8.2)
    // starter: missing!();
    // starter: // Each vertex gets the normal of the last triangle listed with it: flat, not 8.1.
    // starter: let mut normals = vec![Vec3::ZERO; positions.len()];
    // starter: for (ids, [a, b, c]) in triangles(positions, indices)? {
    // starter:     for i in ids {
    // starter:         normals[i] = face_normal(a, b, c);
    // starter:     }
    // starter: }
    // starter: Ok(normals)
    let mut sums = vec![Vec3::ZERO; positions.len()];
    for (ids, [a, b, c]) in triangles(positions, indices)? {
        // Unit length (or zero for a degenerate triangle): every triangle weighs the same.
        let n = face_normal(a, b, c);
        for i in ids {
            sums[i] += n;
        }
    }
    Ok(sums.into_iter().map(Vec3::normalize_or_zero).collect())
    // END SOLUTION
}

/// Loads a model as one mesh with [`vertex_normals`] as its normal formula (used at once when the
/// file has no normals; key N of lab 8 switches to it for the others), and the Phong material of
/// its first part.
pub fn load_model(ctx: &Ctx, path: &Path) -> Result<(Mesh, Material), MeshError> {
    let (mut mesh, material) = Mesh::load(ctx.gl_rc(), path)?;
    mesh.set_normal_formula(vertex_normals)?;
    Ok((mesh, material))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::PI;

    /// A vertex shared by a large triangle and a small one at a right angle to it: formula 8.1
    /// weighs their normals equally, so the vertex normal is halfway between them, (0, 1, 1)
    /// normalised. Weighting by area (the unnormalised cross products) would give almost the large
    /// one's normal, (0, 0.0001, 1) normalised, and by the angle at the vertex something else
    /// again.
    #[test]
    fn a_large_and_a_small_triangle_count_the_same() {
        let positions = [
            Vec3::ZERO,
            // Large, in the plane z = 0: normal +z, area 50.
            Vec3::new(10.0, 0.0, 0.0),
            Vec3::new(0.0, 10.0, 0.0),
            // Small, in the plane y = 0: normal +y, area 0.005.
            Vec3::new(-0.1, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 0.1),
        ];
        let n = vertex_normals(&positions, &[0, 1, 2, 0, 3, 4]).unwrap();
        let halfway = Vec3::new(0.0, 1.0, 1.0).normalize();
        assert!((n[0] - halfway).length() < 1e-6, "{}", n[0]);
        // A vertex of one triangle only has that triangle's normal.
        assert_eq!(n[1], Vec3::Z);
        assert_eq!(n[3], Vec3::Y);
        // A third triangle at the vertex, tilted and thin, pulls by its unit normal only.
        let mut more = positions.to_vec();
        more.extend([Vec3::new(0.0, -0.01, 0.01), Vec3::new(-0.02, -0.01, 0.0)]);
        let n = vertex_normals(&more, &[0, 1, 2, 0, 3, 4, 0, 5, 6]).unwrap();
        let third = face_normal(Vec3::ZERO, more[5], more[6]);
        let want = (Vec3::Z + Vec3::Y + third).normalize();
        assert!((n[0] - want).length() < 1e-6, "{} vs {want}", n[0]);
    }

    #[test]
    fn cube_vertex_normals_are_the_mean_of_three_faces() {
        let (p, i) = irg_core::testing::kocka();
        let normals = vertex_normals(&p, &i).unwrap();
        for (v, n) in p.iter().zip(&normals) {
            // Triangles split faces, so one face may appear twice at a corner: formula 8.1
            // literally over the triangles.
            let mut sum = Vec3::ZERO;
            for t in i.chunks(3) {
                let [a, b, c] = [0, 1, 2].map(|k| p[t[k] as usize]);
                if [a, b, c].contains(v) {
                    sum += (b - a).cross(c - a).normalize();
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
