//! Relation of a point and a body (lab 4): the plane test for convex bodies and ray casting for
//! any closed mesh (the manual's closing question of the chapter).

use irg_core::geometry::{triangles, GeometryError};
use irg_core::glam::{DVec3, Vec3};

use crate::Plane;

/// Where a point lies relative to a body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyPoint {
    /// Below the plane of every face.
    Inside,
    /// On the plane of at least one face and below all the others.
    OnSurface,
    /// Above the plane of at least one face.
    Outside,
}

/// The plane of every triangle (formulas 4.2 and 4.4), skipping degenerate triangles, which lie in
/// no unique plane.
///
/// # Errors
/// [`GeometryError::IndexCount`] or [`GeometryError::IndexOutOfRange`] for a malformed index list.
pub fn planes_of(positions: &[Vec3], indices: &[u32]) -> Result<Vec<Plane>, GeometryError> {
    Ok(triangles(positions, indices)?
        .filter_map(|(_, [a, b, c])| Plane::from_points(a, b, c))
        .collect())
}

/// Lab 4's test for a convex body whose face normals point outside: inside when `p` is below every
/// plane, on the surface when it is on some planes and below the rest, outside when it is above
/// any plane.
///
/// "On" means within `eps` of the plane, measured as a distance ([`Plane::signed_distance`]), so
/// `eps` is in the model's length units whatever the triangles' sizes. An empty plane list
/// describes no body, so every point is outside. For a concave body the answer is wrong in
/// general (use [`point_in_mesh_ray_cast`]).
pub fn classify_point_convex(planes: &[Plane], p: Vec3, eps: f32) -> BodyPoint {
    // BEGIN SOLUTION
    // task: the point and the convex body: inside below every plane, on the surface on some and below the rest, outside above any (lab 4, relation of a point and a body)
    // starter: missing!();
    // starter: let _ = (planes, p, eps);
    // starter: BodyPoint::Outside
    if planes.is_empty() {
        return BodyPoint::Outside;
    }
    let mut on_surface = false;
    for plane in planes {
        let dist = plane.signed_distance(p);
        if dist > eps {
            return BodyPoint::Outside;
        }
        on_surface |= dist >= -eps;
    }
    if on_surface {
        BodyPoint::OnSurface
    } else {
        BodyPoint::Inside
    }
    // END SOLUTION
}

/// Rays tried in turn by [`point_in_mesh_ray_cast`]. None is parallel to an axis or to a
/// diagonal, so rays from "nice" points of axis-aligned models do not run along edges or faces.
const RAY_DIRECTIONS: [[f64; 3]; 6] = [
    [0.5377, 0.7091, 0.4561],
    [-0.6124, 0.3537, 0.6913],
    [0.2113, -0.8452, 0.4910],
    [-0.3831, -0.4172, -0.8240],
    [0.9013, -0.1317, -0.4128],
    [-0.0721, 0.9641, -0.2557],
];

/// Whether `p` is inside the closed mesh, by the parity of crossings of a ray from `p` (the
/// manual's "ispucavanje polupravca"): an odd count means inside. Works for concave bodies; the
/// mesh must be closed, its winding does not matter. Points on the surface count as inside.
///
/// A ray that passes (numerically) through an edge or a vertex, or runs in a face's plane, could
/// count a crossing twice or not at all, so that direction is dropped and the next of a fixed list
/// of directions is tried; should all of them be ambiguous, the last one's count is used.
///
/// # Errors
/// [`GeometryError::IndexCount`] or [`GeometryError::IndexOutOfRange`] for a malformed index list,
/// [`GeometryError::NonFinite`] for a non-finite point or vertex.
pub fn point_in_mesh_ray_cast(
    positions: &[Vec3],
    indices: &[u32],
    p: Vec3,
) -> Result<bool, GeometryError> {
    let dirs = RAY_DIRECTIONS.map(|d| DVec3::from_array(d).normalize());
    ray_cast_parity(positions, indices, p, &dirs)
}

/// [`point_in_mesh_ray_cast`] with the list of unit directions to try, so tests can start with a
/// direction known to hit an edge.
fn ray_cast_parity(
    positions: &[Vec3],
    indices: &[u32],
    p: Vec3,
    dirs: &[DVec3],
) -> Result<bool, GeometryError> {
    // BEGIN SOLUTION
    // task: ray casting: count the crossings of a half-line from p with the triangles, odd means inside, and retry a direction that hits an edge (lab 4, question 8)
    // starter: missing!();
    // starter: let _ = (positions, indices, p, dirs);
    // starter: Ok(false)
    let tris: Vec<[DVec3; 3]> = triangles(positions, indices)?
        .map(|(_, corners)| corners.map(|v| v.as_dvec3()))
        .collect();
    if !p.is_finite() {
        return Err(GeometryError::NonFinite);
    }
    if tris.is_empty() {
        return Ok(false);
    }
    let size = f64::from(
        irg_core::geometry::Aabb::from_points(positions)?
            .extent()
            .max_element(),
    );
    let eps_len = SURFACE_EPS * size.max(f64::MIN_POSITIVE);
    let origin = p.as_dvec3();
    let mut crossings = 0usize;
    for &dir in dirs {
        crossings = 0;
        let mut ambiguous = false;
        for tri in &tris {
            match cast(origin, dir, tri, eps_len) {
                RayHit::OnSurface => return Ok(true),
                RayHit::Cross => crossings += 1,
                RayHit::Ambiguous => {
                    ambiguous = true;
                    crossings += 1;
                }
                RayHit::Miss => {}
            }
        }
        if !ambiguous {
            break;
        }
    }
    Ok(crossings % 2 == 1)
    // END SOLUTION
}

/// Where a ray meets a triangle: Möller–Trumbore, front face or back.
///
/// Returns the distance `t` along `dir` (in units of `dir`'s length, so with `dir = b - a` the
/// segment from `a` to `b` is `0 < t < 1`) and the barycentric coordinates `(t1, t2, t3)` of the
/// hit with respect to the vertices `[a, b, c]`; `None` when the ray misses, runs parallel to the
/// triangle's plane, or the triangle lies behind the origin (`t <= 0`).
///
/// Given, not a task: the later labs' tests use it as the reference for what a pixel's ray shows
/// (lab 8's shading, lab 10's shadows). Lab 4's own ray casting needs more than hit or miss, namely
/// which hits the parity cannot trust, and decides them in f64.
pub fn ray_triangle(origin: Vec3, dir: Vec3, [a, b, c]: [Vec3; 3]) -> Option<(f32, Vec3)> {
    let (e1, e2) = (b - a, c - a);
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let s = origin - a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = dir.dot(q) / det;
    let t = e2.dot(q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0).then_some((t, Vec3::new(1.0 - u - v, u, v)))
}

// BEGIN SOLUTION
// task: one ray against one triangle for ray casting, in f64 (lab 4, question 8)
/// Barycentric tolerance: a hit closer than this to an edge of a triangle (in barycentric units)
/// may be counted by both neighbouring triangles, or by neither, so the ray is retried.
const EDGE_EPS: f64 = 1e-9;

/// Relative length tolerance (times the model's size) for "the point lies on a face".
const SURFACE_EPS: f64 = 1e-6;

/// Outcome of one ray against one triangle.
enum RayHit {
    Miss,
    Cross,
    /// Too close to an edge, or the ray runs in the triangle's plane: the parity is unreliable.
    Ambiguous,
    /// The ray's origin lies on the triangle.
    OnSurface,
}

/// One ray against one triangle, in f64 so that edge decisions are made far below f32's noise.
fn cast(origin: DVec3, dir: DVec3, [a, b, c]: &[DVec3; 3], eps_len: f64) -> RayHit {
    let n = (*b - *a).cross(*c - *a);
    let n_len = n.length();
    if n_len == 0.0 {
        // A zero-area triangle covers nothing a ray could cross.
        return RayHit::Miss;
    }
    let dist = n.dot(origin - *a) / n_len;
    let along = n.dot(dir) / n_len;
    let parallel = along.abs() <= 1e-12;
    if dist.abs() <= eps_len {
        let foot = origin - n * (dist / n_len);
        return match min_barycentric(foot, [*a, *b, *c]) {
            m if m >= -EDGE_EPS => RayHit::OnSurface,
            _ if parallel => RayHit::Ambiguous,
            _ => RayHit::Miss,
        };
    }
    if parallel {
        return RayHit::Miss;
    }
    // Distance along the ray to the plane; negative means the plane is behind the origin.
    let t = -dist / along;
    if t <= 0.0 {
        return RayHit::Miss;
    }
    match min_barycentric(origin + dir * t, [*a, *b, *c]) {
        m if m < -EDGE_EPS => RayHit::Miss,
        m if m <= EDGE_EPS => RayHit::Ambiguous,
        _ => RayHit::Cross,
    }
}

/// Smallest barycentric coordinate of `q`, a point in the plane of the non-degenerate triangle
/// `tri`: negative outside the triangle, zero on its border. This is the in-plane (2D) form in
/// f64; `primjer_glm::barycentric` solves the refresher's 3x3 system for arbitrary points.
fn min_barycentric(q: DVec3, [a, b, c]: [DVec3; 3]) -> f64 {
    let (e1, e2, w) = (b - a, c - a, q - a);
    let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
    let (dw1, dw2) = (w.dot(e1), w.dot(e2));
    let den = d11 * d22 - d12 * d12;
    let beta = (d22 * dw1 - d12 * dw2) / den;
    let gamma = (d11 * dw2 - d12 * dw1) / den;
    (1.0 - beta - gamma).min(beta).min(gamma)
}
// END SOLUTION

#[cfg(test)]
mod tests {
    use super::*;
    use irg_core::testing::kocka as cube;

    #[test]
    fn cube_points_inside_surface_outside() {
        let (p, i) = cube();
        let planes = planes_of(&p, &i).unwrap();
        assert_eq!(planes.len(), 12);
        let eps = 1e-5;
        for (q, want) in [
            (Vec3::ZERO, BodyPoint::Inside),
            (Vec3::splat(0.99), BodyPoint::Inside),
            (Vec3::new(1.0, 0.2, -0.3), BodyPoint::OnSurface),
            (Vec3::new(1.0, 1.0, 1.0), BodyPoint::OnSurface),
            (Vec3::new(0.5, -1.0, 0.0), BodyPoint::OnSurface),
            (Vec3::new(1.01, 0.0, 0.0), BodyPoint::Outside),
            (Vec3::new(1.0, 1.0, 1.5), BodyPoint::Outside),
            (Vec3::new(0.0, -3.0, 0.0), BodyPoint::Outside),
        ] {
            assert_eq!(classify_point_convex(&planes, q, eps), want, "{q}");
        }
        assert_eq!(
            classify_point_convex(&[], Vec3::ZERO, eps),
            BodyPoint::Outside
        );
    }

    #[test]
    fn ray_casting_agrees_with_plane_test_on_the_cube() {
        let (p, i) = cube();
        let planes = planes_of(&p, &i).unwrap();
        for k in 0..=40 {
            let x = -2.0 + 0.1 * k as f32;
            // Points on the axis, on face diagonals, through vertices: the rays' hard cases.
            for q in [Vec3::new(x, 0.0, 0.0), Vec3::new(x, x, 0.0), Vec3::splat(x)] {
                let convex = classify_point_convex(&planes, q, 1e-5) != BodyPoint::Outside;
                assert_eq!(point_in_mesh_ray_cast(&p, &i, q).unwrap(), convex, "{q}");
            }
        }
    }

    /// A U-shaped prism: the outline below (a 3x3 square with the notch [1,2] x [1,3] cut out)
    /// extruded along z over [0, 1], counter-clockwise from outside.
    fn u_shape() -> (Vec<Vec3>, Vec<u32>) {
        // Outline counter-clockwise seen from +z.
        let outline = [
            (0.0, 0.0),
            (3.0, 0.0),
            (3.0, 3.0),
            (2.0, 3.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 3.0),
            (0.0, 3.0),
        ];
        let n = outline.len() as u32;
        let mut positions: Vec<Vec3> = outline.iter().map(|&(x, y)| Vec3::new(x, y, 0.0)).collect();
        positions.extend(outline.iter().map(|&(x, y)| Vec3::new(x, y, 1.0)));
        let mut indices = Vec::new();
        // Caps, fanned by hand into triangles of the concave outline: bottom (seen from -z,
        // reversed) and top.
        let cap = [
            [0, 1, 4],
            [0, 4, 5],
            [1, 2, 3],
            [1, 3, 4],
            [0, 5, 6],
            [0, 6, 7],
        ];
        for [a, b, c] in cap {
            indices.extend([a, c, b]);
            indices.extend([a + n, b + n, c + n]);
        }
        // Walls: outward when the outline runs counter-clockwise.
        for k in 0..n {
            let (a, b) = (k, (k + 1) % n);
            indices.extend([a, b, b + n, a, b + n, a + n]);
        }
        (positions, indices)
    }

    #[test]
    fn ray_casting_on_a_concave_mesh() {
        let (p, i) = u_shape();
        // Sanity of the test mesh: every face normal points away from the solid.
        for t in i.chunks(3) {
            let [a, b, c] = [0, 1, 2].map(|k| p[t[k] as usize]);
            let probe = (a + b + c) / 3.0 + irg_core::geometry::face_normal(a, b, c) * 0.01;
            assert!(!point_in_mesh_ray_cast(&p, &i, probe).unwrap(), "{t:?}");
        }
        let inside = [
            Vec3::new(0.5, 0.5, 0.5),
            Vec3::new(1.5, 0.5, 0.5),
            Vec3::new(0.5, 2.5, 0.5),
            Vec3::new(2.5, 2.5, 0.5),
            Vec3::new(2.5, 1.0, 0.5),
            Vec3::new(1.0, 1.0, 0.5),
        ];
        let outside = [
            Vec3::new(1.5, 2.0, 0.5),
            Vec3::new(1.5, 1.01, 0.5),
            Vec3::new(1.5, 2.5, 0.9),
            Vec3::new(-0.5, 0.5, 0.5),
            Vec3::new(1.5, 0.5, 1.5),
            Vec3::new(4.0, 4.0, 4.0),
        ];
        for q in inside {
            assert!(point_in_mesh_ray_cast(&p, &i, q).unwrap(), "{q}");
        }
        for q in outside {
            assert!(!point_in_mesh_ray_cast(&p, &i, q).unwrap(), "{q}");
        }
        // Lab 4's question 7: the plane test fails on a concave body, here a point in the left
        // post lies above the plane of the notch's wall x = 2.
        let planes = planes_of(&p, &i).unwrap();
        assert_eq!(
            classify_point_convex(&planes, Vec3::new(0.5, 2.5, 0.5), 1e-5),
            BodyPoint::Outside,
            "a point inside the concave body is outside some face plane"
        );
    }

    /// From the centre along +x the ray meets face x = 1 exactly on the diagonal shared by its two
    /// triangles: counted twice, the parity would say "outside", so the direction must be dropped
    /// for the next one.
    #[test]
    fn ray_through_an_edge_is_retried() {
        let (p, i) = cube();
        let dirs = [DVec3::X, DVec3::from_array(RAY_DIRECTIONS[0]).normalize()];
        assert!(ray_cast_parity(&p, &i, Vec3::ZERO, &dirs).unwrap());
        assert!(!ray_cast_parity(&p, &i, Vec3::new(-3.0, 0.0, 0.0), &dirs).unwrap());
    }

    #[test]
    fn ray_triangle_gives_distance_and_barycentric_coordinates() {
        let tri = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let (t, b) = ray_triangle(Vec3::new(0.25, 0.5, 2.0), -Vec3::Z, tri).unwrap();
        assert!((t - 2.0).abs() < 1e-6);
        assert!((b - Vec3::new(0.25, 0.25, 0.5)).length() < 1e-6, "{b}");
        // From behind (back face) too, but not when the triangle lies behind the origin.
        assert!(ray_triangle(Vec3::new(0.25, 0.5, -2.0), Vec3::Z, tri).is_some());
        assert_eq!(ray_triangle(Vec3::new(0.25, 0.5, 2.0), Vec3::Z, tri), None);
        assert_eq!(
            ray_triangle(Vec3::new(0.75, 0.75, 2.0), -Vec3::Z, tri),
            None
        );
        assert_eq!(ray_triangle(Vec3::new(0.2, 0.2, 1.0), Vec3::X, tri), None);
        // The distance is in units of the direction's length.
        let (t, _) = ray_triangle(Vec3::new(0.25, 0.25, 2.0), Vec3::NEG_Z * 4.0, tri).unwrap();
        assert!((t - 0.5).abs() < 1e-6);
    }

    #[test]
    fn ray_casting_rejects_bad_input() {
        let (p, i) = cube();
        assert!(matches!(
            point_in_mesh_ray_cast(&p, &i[..5], Vec3::ZERO),
            Err(GeometryError::IndexCount { len: 5 })
        ));
        assert_eq!(
            point_in_mesh_ray_cast(&p, &i, Vec3::NAN),
            Err(GeometryError::NonFinite)
        );
        assert!(!point_in_mesh_ray_cast(&p, &[], Vec3::ZERO).unwrap());
    }
}
