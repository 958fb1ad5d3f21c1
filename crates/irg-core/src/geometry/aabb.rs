//! The axis-aligned bounding box: the minima and maxima that lab 4.3's normalisation (vjezba4's
//! own code) starts from, and what later labs frame their scenes with.

use glam::Vec3;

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
}
