//! The plane equation of lab 4, `ax + by + cz + d = 0` (formula 4.1), from three vertices of a
//! triangle (formulas 4.2 to 4.4).

use irg_core::glam::Vec3;

/// A plane `ax + by + cz + d = 0`; `(a, b, c)` is its normal, not necessarily of unit length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// x component of the normal.
    pub a: f32,
    /// y component of the normal.
    pub b: f32,
    /// z component of the normal.
    pub c: f32,
    /// Offset: `-n . V` for any point `V` of the plane (formula 4.3).
    pub d: f32,
}

impl Plane {
    /// The plane through `v1, v2, v3` (in that order): normal `(v2 - v1) x (v3 - v1)` by formula 4.2,
    /// so a counter-clockwise triangle seen from outside has its normal pointing outside, and `d`
    /// from `v1` by formula 4.4.
    ///
    /// Returns `None` when the points are collinear (the cross product is zero) or not finite:
    /// such a triangle lies in no unique plane, and a zero normal would make every point "on" it.
    pub fn from_points(v1: Vec3, v2: Vec3, v3: Vec3) -> Option<Plane> {
        // BEGIN SOLUTION
        // task: the plane of a triangle: normal n = (V2 - V1) x (V3 - V1) and d = -n . V1 (lab 4, formulas 4.2 to 4.4)
        // starter: missing!();
        // starter: let _ = (v1, v2, v3);
        // starter: None
        let n = (v2 - v1).cross(v3 - v1);
        if n == Vec3::ZERO || !n.is_finite() || !v1.is_finite() {
            return None;
        }
        Some(Plane {
            a: n.x,
            b: n.y,
            c: n.z,
            d: -n.dot(v1),
        })
        // END SOLUTION
    }

    /// The normal `(a, b, c)` as computed, unnormalised.
    pub fn normal(&self) -> Vec3 {
        Vec3::new(self.a, self.b, self.c)
    }

    /// The manual's test value `ax + by + cz + d`: positive above the plane (the side the normal
    /// points to), zero on it, negative below. Its magnitude scales with the normal's length, i.e.
    /// with the triangle's area.
    pub fn eval(&self, p: Vec3) -> f32 {
        // BEGIN SOLUTION
        // task: the test value ax + by + cz + d of a point and a plane (lab 4, relation of a point and a body)
        // starter: missing!();
        // starter: let _ = p;
        // starter: 0.0
        self.normal().dot(p) + self.d
        // END SOLUTION
    }

    /// [`Plane::eval`] divided by the normal's length: the signed distance of `p` from the plane,
    /// so one tolerance in length units works for large and small triangles alike.
    pub fn signed_distance(&self, p: Vec3) -> f32 {
        self.eval(p) / self.normal().length()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_of_ccw_triangle_points_towards_viewer() {
        // Counter-clockwise seen from +z.
        let p = Plane::from_points(Vec3::ZERO, Vec3::X, Vec3::Y).unwrap();
        assert_eq!((p.a, p.b, p.c, p.d), (0.0, 0.0, 1.0, 0.0));
        assert!(p.eval(Vec3::new(0.3, 0.3, 2.0)) > 0.0);
        assert!(p.eval(Vec3::new(0.3, 0.3, -2.0)) < 0.0);
        assert_eq!(p.eval(Vec3::new(5.0, -7.0, 0.0)), 0.0);
    }

    #[test]
    fn all_three_points_satisfy_the_equation() {
        let (v1, v2, v3) = (
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(-2.0, 0.5, 4.0),
            Vec3::new(0.0, -1.0, -2.0),
        );
        let p = Plane::from_points(v1, v2, v3).unwrap();
        for v in [v1, v2, v3] {
            assert!(p.eval(v).abs() < 1e-4, "{}", p.eval(v));
        }
        let scaled = Plane::from_points(v1 * 10.0, v2 * 10.0, v3 * 10.0).unwrap();
        let q = Vec3::new(3.0, 3.0, 3.0);
        assert!((scaled.signed_distance(q * 10.0) - 10.0 * p.signed_distance(q)).abs() < 1e-3);
    }

    #[test]
    fn collinear_points_have_no_plane() {
        assert_eq!(Plane::from_points(Vec3::ZERO, Vec3::X, Vec3::X * 2.0), None);
        assert_eq!(Plane::from_points(Vec3::ONE, Vec3::ONE, Vec3::Y), None);
        assert_eq!(Plane::from_points(Vec3::NAN, Vec3::X, Vec3::Y), None);
    }
}
