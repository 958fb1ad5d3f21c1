//! Bounding box and the normalisation of lab 4.3: move the model into the 2x2x2 cube centred at
//! the origin.

use glam::{Mat4, Vec3};

use super::GeometryError;

/// Axis-aligned bounding box: the minimum and maximum of every coordinate (lab 4.3's
/// `x_min .. z_max`, and the `getBoundingBox` of its `Mesh` class).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// `(x_min, y_min, z_min)`.
    pub min: Vec3,
    /// `(x_max, y_max, z_max)`.
    pub max: Vec3,
}

impl Aabb {
    /// The smallest box holding every point.
    ///
    /// # Errors
    /// [`GeometryError::NoPoints`] for an empty slice, [`GeometryError::NonFinite`] when a
    /// coordinate is NaN or infinite (a NaN would otherwise be skipped silently by `min`/`max`).
    pub fn from_points(points: &[Vec3]) -> Result<Aabb, GeometryError> {
        let (&first, rest) = points.split_first().ok_or(GeometryError::NoPoints)?;
        if !points.iter().all(|p| p.is_finite()) {
            return Err(GeometryError::NonFinite);
        }
        Ok(rest.iter().fold(
            Aabb {
                min: first,
                max: first,
            },
            |b, &p| Aabb {
                min: b.min.min(p),
                max: b.max.max(p),
            },
        ))
    }

    /// The centre `((x_min + x_max) / 2, ...)` of lab 4.3.
    pub fn centre(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// The extent `(x_max - x_min, y_max - y_min, z_max - z_min)` along each axis.
    pub fn extent(&self) -> Vec3 {
        self.max - self.min
    }
}

/// The normalisation of lab 4.3: translate by minus the centre, then scale by `2 / M`, where `M` is
/// the largest extent, so the longest axis spans exactly `[-1, 1]` and the others lie inside it.
/// The result is `S(2/M) * T(-centre)` (column vectors: the translation acts first), built by glam.
///
/// A flat model (zero extent along one or two axes) normalises fine, since only the largest
/// extent matters.
///
/// # Errors
/// [`GeometryError::ZeroExtent`] when all points coincide: `M = 0` leaves nothing to scale.
pub fn normalization_matrix(bounds: &Aabb) -> Result<Mat4, GeometryError> {
    let m = bounds.extent().max_element();
    if m <= 0.0 {
        return Err(GeometryError::ZeroExtent);
    }
    Ok(Mat4::from_scale(Vec3::splat(2.0 / m)) * Mat4::from_translation(-bounds.centre()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounding_box_of_points() {
        let pts = [
            Vec3::new(1.0, -2.0, 3.0),
            Vec3::new(-4.0, 5.0, 0.5),
            Vec3::new(0.0, 0.0, 7.0),
        ];
        let b = Aabb::from_points(&pts).unwrap();
        assert_eq!(b.min, Vec3::new(-4.0, -2.0, 0.5));
        assert_eq!(b.max, Vec3::new(1.0, 5.0, 7.0));
        assert_eq!(Aabb::from_points(&[]), Err(GeometryError::NoPoints));
        assert_eq!(
            Aabb::from_points(&[Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 0.0)]),
            Err(GeometryError::NonFinite)
        );
    }

    #[test]
    fn normalisation_of_a_known_box() {
        // Box [2, 6] x [0, 2] x [-1, 0]: centre (4, 1, -0.5), M = 4, scale 0.5.
        let b = Aabb {
            min: Vec3::new(2.0, 0.0, -1.0),
            max: Vec3::new(6.0, 2.0, 0.0),
        };
        let m = normalization_matrix(&b).unwrap();
        let expected = Mat4::from_cols_array(&[
            0.5, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, -2.0, -0.5, 0.25, 1.0,
        ]);
        assert_eq!(m, expected);
        let lo = m.transform_point3(b.min);
        let hi = m.transform_point3(b.max);
        assert_eq!(lo, Vec3::new(-1.0, -0.5, -0.25));
        assert_eq!(hi, Vec3::new(1.0, 0.5, 0.25));
    }

    #[test]
    fn flat_box_normalises_and_a_point_does_not() {
        let flat = Aabb {
            min: Vec3::new(0.0, 3.0, 0.0),
            max: Vec3::new(10.0, 3.0, 5.0),
        };
        let m = normalization_matrix(&flat).unwrap();
        assert_eq!(m.transform_point3(flat.max), Vec3::new(1.0, 0.0, 0.5));
        let point = Aabb {
            min: Vec3::ONE,
            max: Vec3::ONE,
        };
        assert_eq!(normalization_matrix(&point), Err(GeometryError::ZeroExtent));
    }
}
