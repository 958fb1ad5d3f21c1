//! The normalisation of lab 4.3: a model moved and scaled into the 2x2x2 cube at the origin.
//! Later labs load their models through [`normalize`] too.

use irg_core::geometry::GeometryError;
use irg_core::glam::{Mat4, Vec3};
use irg_core::scene::Mesh;

/// The matrix of lab 4.3 for a model with these vertices: from the minima and maxima of the
/// coordinates, translate by minus the centre (x̄, ȳ, z̄), then scale by 2 / M, where M is the
/// largest extent. The longest axis then spans exactly [-1, 1] and the others lie inside it. In
/// glam's column-vector convention that is `S(2/M) * T(-centre)`: the translation acts first.
///
/// A flat model (no extent along one or two axes) normalises fine, since only M matters.
///
/// # Errors
/// Those of [`Aabb::from_points`](irg_core::geometry::Aabb::from_points) (no vertices, a
/// coordinate that is not finite), and
/// [`GeometryError::ZeroExtent`] when all vertices coincide: M = 0 leaves nothing to scale.
pub fn normalization_matrix(positions: &[Vec3]) -> Result<Mat4, GeometryError> {
    // BEGIN SOLUTION
    // task: normalisation: the centre of the bounding box and the largest extent M, then scale(2/M) * translate(-centre) by glam (lab 4, 4.3)
    // starter: missing!();
    // starter: let _ = positions;
    // starter: Ok(Mat4::IDENTITY)
    // The template's bounding box: the minima and maxima of the coordinates.
    let bounds = irg_core::geometry::Aabb::from_points(positions)?;
    let m = bounds.extent().max_element();
    if m <= 0.0 {
        return Err(GeometryError::ZeroExtent);
    }
    Ok(Mat4::from_scale(Vec3::splat(2.0 / m)) * Mat4::from_translation(-bounds.centre()))
    // END SOLUTION
}

/// Normalises `mesh` in place (its vertices go through [`normalization_matrix`] once, and are
/// sent to the GPU again) and returns the matrix that did it.
pub fn normalize(mesh: &mut Mesh) -> Result<Mat4, GeometryError> {
    let m = normalization_matrix(mesh.positions())?;
    mesh.apply_transform(m);
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The corners of the box `min`..`max`.
    fn corners(min: Vec3, max: Vec3) -> Vec<Vec3> {
        (0..8)
            .map(|i| {
                Vec3::select(
                    irg_core::glam::BVec3::new(i & 1 != 0, i & 2 != 0, i & 4 != 0),
                    max,
                    min,
                )
            })
            .collect()
    }

    #[test]
    fn a_known_box_gets_the_manuals_matrix() {
        // Box [2, 6] x [0, 2] x [-1, 0]: centre (4, 1, -0.5), M = 4, so scale 2/M = 0.5.
        let (min, max) = (Vec3::new(2.0, 0.0, -1.0), Vec3::new(6.0, 2.0, 0.0));
        let m = normalization_matrix(&corners(min, max)).unwrap();
        let expected = Mat4::from_cols_array(&[
            0.5, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, -2.0, -0.5, 0.25, 1.0,
        ]);
        assert_eq!(m, expected);
        assert_eq!(m.transform_point3(min), Vec3::new(-1.0, -0.5, -0.25));
        assert_eq!(m.transform_point3(max), Vec3::new(1.0, 0.5, 0.25));
    }

    #[test]
    fn a_flat_model_normalises_and_a_point_does_not() {
        let flat = [Vec3::new(0.0, 3.0, 0.0), Vec3::new(10.0, 3.0, 5.0)];
        let m = normalization_matrix(&flat).unwrap();
        assert_eq!(m.transform_point3(flat[1]), Vec3::new(1.0, 0.0, 0.5));
        assert_eq!(
            normalization_matrix(&[Vec3::ONE, Vec3::ONE]),
            Err(GeometryError::ZeroExtent)
        );
        assert_eq!(normalization_matrix(&[]), Err(GeometryError::NoPoints));
    }
}
