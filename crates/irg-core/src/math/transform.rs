//! The operator matrices of lab 5.2.2 ("MyGLM"), written element by element.
//!
//! glam stores matrices by columns, so each constructor below lists the four *columns*; the
//! comments show the matrix as it is written on paper (rows), the form the book derives.

use glam::{Mat4, Vec3, Vec4};

use super::MathError;

/// Translation operator for `V' = M * V`: the offset sits in the last column
/// (`m[3][0..3]`, which is why lab 5's hints say `matrica[3][0]` holds the x offset).
pub fn translate3d(offset: Vec3) -> Mat4 {
    Mat4::from_cols(
        Vec4::X,
        Vec4::Y,
        Vec4::Z,
        Vec4::new(offset.x, offset.y, offset.z, 1.0),
    )
}

/// Scaling operator with factors `(sx, sy, sz)` on the diagonal.
pub fn scale3d(factors: Vec3) -> Mat4 {
    Mat4::from_cols(
        Vec4::new(factors.x, 0.0, 0.0, 0.0),
        Vec4::new(0.0, factors.y, 0.0, 0.0),
        Vec4::new(0.0, 0.0, factors.z, 0.0),
        Vec4::W,
    )
}

/// Rotation by `angle_rad` about `axis` through the origin, counter-clockwise when the axis
/// points at the viewer (right-hand rule, as in the book).
///
/// Built with Rodrigues' formula `R = cos(a) I + (1 - cos(a)) k k^T + sin(a) [k]x`, where `k` is the
/// normalised axis and `[k]x` the cross-product matrix. An axis of zero length (or NaN) names no
/// direction to turn about, so the result is the identity rather than a matrix full of NaN.
pub fn rotate3d(axis: Vec3, angle_rad: f32) -> Mat4 {
    let Some(k) = axis.try_normalize() else {
        return Mat4::IDENTITY;
    };
    let (s, c) = angle_rad.sin_cos();
    let t = 1.0 - c;
    // Row r, column j of R is t*k_r*k_j + c*delta_rj + s*[k]x_rj; listed here column by column.
    Mat4::from_cols(
        Vec4::new(
            t * k.x * k.x + c,
            t * k.x * k.y + s * k.z,
            t * k.x * k.z - s * k.y,
            0.0,
        ),
        Vec4::new(
            t * k.x * k.y - s * k.z,
            t * k.y * k.y + c,
            t * k.y * k.z + s * k.x,
            0.0,
        ),
        Vec4::new(
            t * k.x * k.z + s * k.y,
            t * k.y * k.z - s * k.x,
            t * k.z * k.z + c,
            0.0,
        ),
        Vec4::W,
    )
}

/// View matrix of book chapter 6.4: the origin moves to the eye, the negative z axis points from
/// the eye to `centre`, the y axis is the view-up vector projected onto the image plane and the
/// system is right-handed (the same matrix as glam's `Mat4::look_at_rh` / glm's `lookAt`).
///
/// Two inputs name no unique camera, and both still give a finite matrix:
/// - `eye == centre`: there is no viewing direction, so the camera keeps looking along -z and the
///   result is `translate3d(-eye)`;
/// - `up` parallel to the viewing direction (or zero): its projection onto the image plane is zero,
///   so the world axis least parallel to the viewing direction is used as view-up instead (looking
///   straight down with up = +y then uses +x or +z rather than producing NaN).
pub fn look_at(eye: Vec3, centre: Vec3, up: Vec3) -> Mat4 {
    let Some(forward) = (centre - eye).try_normalize() else {
        return translate3d(-eye);
    };
    // x = forward x up. The test is relative to |up| so a short but valid up vector still counts;
    // a NaN up fails the comparison and takes the fallback too.
    let cross = forward.cross(up);
    let right = if cross.length() > 1e-6 * up.length() {
        cross.normalize()
    } else {
        forward.cross(least_parallel_axis(forward)).normalize()
    };
    let true_up = right.cross(forward);
    // Rows of the rotation are the camera axes (x, y, z = -forward); the last column moves the eye
    // to the origin, expressed in those axes.
    Mat4::from_cols(
        Vec4::new(right.x, true_up.x, -forward.x, 0.0),
        Vec4::new(right.y, true_up.y, -forward.y, 0.0),
        Vec4::new(right.z, true_up.z, -forward.z, 0.0),
        Vec4::new(-right.dot(eye), -true_up.dot(eye), forward.dot(eye), 1.0),
    )
}

/// The world axis that makes the largest angle with the unit vector `dir`; its cross product with
/// `dir` is therefore never close to zero.
fn least_parallel_axis(dir: Vec3) -> Vec3 {
    let a = dir.abs();
    if a.x <= a.y && a.x <= a.z {
        Vec3::X
    } else if a.y <= a.z {
        Vec3::Y
    } else {
        Vec3::Z
    }
}

/// Perspective projection of book chapter 6.5.6, the matrix of OpenGL's `glFrustum`: the view
/// volume is the truncated pyramid whose near face spans `[l, r] x [b, t]` at distance `n` in front
/// of the eye, cut off at distance `f`; it maps to the cube `[-1, 1]^3` after division by `w = -z`.
///
/// On lab 5's second table: the manual prints z = 0.700, 0.681, ... for
/// `frustum(-0.5, 0.5, -0.5, 0.5, 1, 100)`. Those numbers are `1 + 2n / z_eye`, what this matrix
/// gives when the far plane goes to infinity; with `f = 100` the formula below yields
/// `(f + n) / (f - n) + 2fn / ((f - n) z_eye)`, i.e. 0.717, 0.698, ... The x and y columns agree.
///
/// # Errors
/// [`MathError::InvalidFrustum`] when `l == r`, `b == t`, `n <= 0`, `f <= n` or a value is not
/// finite (a minimised window with zero height is a typical cause): no finite matrix exists then.
pub fn frustum(l: f32, r: f32, b: f32, t: f32, n: f32, f: f32) -> Result<Mat4, MathError> {
    let invalid = |reason| Err(MathError::InvalidFrustum { reason });
    if ![l, r, b, t, n, f].iter().all(|v| v.is_finite()) {
        return invalid("a parameter is NaN or infinite");
    }
    if l == r || b == t {
        return invalid("left == right or bottom == top: the near face has no area");
    }
    if n <= 0.0 || f <= n {
        return invalid("need 0 < near < far");
    }
    // On paper:
    // | 2n/(r-l)   0          (r+l)/(r-l)    0           |
    // | 0          2n/(t-b)   (t+b)/(t-b)    0           |
    // | 0          0          -(f+n)/(f-n)   -2fn/(f-n)  |
    // | 0          0          -1             0           |
    Ok(Mat4::from_cols(
        Vec4::new(2.0 * n / (r - l), 0.0, 0.0, 0.0),
        Vec4::new(0.0, 2.0 * n / (t - b), 0.0, 0.0),
        Vec4::new(
            (r + l) / (r - l),
            (t + b) / (t - b),
            -(f + n) / (f - n),
            -1.0,
        ),
        Vec4::new(0.0, 0.0, -2.0 * f * n / (f - n), 0.0),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn close(a: Mat4, b: Mat4, tol: f32) -> bool {
        a.to_cols_array()
            .iter()
            .zip(b.to_cols_array().iter())
            .all(|(x, y)| (x - y).abs() <= tol * (1.0 + y.abs()))
    }

    fn vec3(range: f32) -> impl Strategy<Value = Vec3> {
        (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    #[test]
    fn translation_lives_in_the_last_column() {
        let m = translate3d(Vec3::new(2.0, 3.0, 4.0));
        // Lab 5 hints: element order {1,0,0,0, 0,1,0,0, 0,0,1,0, X,Y,Z,1}.
        assert_eq!(
            m.to_cols_array(),
            [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 2.0, 3.0, 4.0, 1.0]
        );
        assert_eq!(m.w_axis.x, 2.0);
    }

    #[test]
    fn zero_axis_rotation_is_identity() {
        assert_eq!(rotate3d(Vec3::ZERO, 1.0), Mat4::IDENTITY);
        assert_eq!(rotate3d(Vec3::splat(f32::NAN), 1.0), Mat4::IDENTITY);
    }

    #[test]
    fn quarter_turn_about_z_maps_x_to_y() {
        let p = rotate3d(Vec3::Z * 5.0, std::f32::consts::FRAC_PI_2).transform_point3(Vec3::X);
        assert!((p - Vec3::Y).length() < 1e-6, "{p}");
    }

    /// Lab 5.2.2, first step: eye (3,4,1), centre (0,0,0), up (0,1,0) maps the corners of the
    /// normalised cube to the manual's table (printed to 3 decimals).
    #[test]
    fn view_matrix_matches_the_lab5_table() {
        let table = [
            ([-1.0, -1.0, -1.0], [0.632, 0.372, -6.668]),
            ([-1.0, -1.0, 1.0], [-1.265, -0.124, -6.276]),
            ([1.0, -1.0, -1.0], [1.265, -1.116, -5.491]),
            ([1.0, -1.0, 1.0], [-0.632, -1.612, -5.099]),
            ([1.0, 1.0, -1.0], [1.265, 0.124, -3.922]),
            ([1.0, 1.0, 1.0], [-0.632, -0.372, -3.530]),
            ([-1.0, 1.0, -1.0], [0.632, 1.612, -5.099]),
            ([-1.0, 1.0, 1.0], [-1.265, 1.116, -4.707]),
        ];
        let view = look_at(Vec3::new(3.0, 4.0, 1.0), Vec3::ZERO, Vec3::Y);
        for (corner, expected) in table {
            let got = view.transform_point3(Vec3::from_array(corner));
            let want = Vec3::from_array(expected);
            assert!(
                (got - want).abs().max_element() <= 0.0006,
                "{corner:?}: {got} vs {want}"
            );
        }
    }

    /// Lab 5.2.2, second step: x and y as printed; z by the standard formula with f = 100 (the
    /// printed z column is the infinite-far-plane value, see [`frustum`]).
    #[test]
    fn projection_matches_the_lab5_table() {
        let table = [
            ([-1.0, -1.0, -1.0], [0.190, 0.112, 0.700]),
            ([-1.0, -1.0, 1.0], [-0.403, -0.040, 0.681]),
            ([1.0, -1.0, -1.0], [0.461, -0.407, 0.636]),
            ([1.0, -1.0, 1.0], [-0.248, -0.632, 0.608]),
            ([1.0, 1.0, -1.0], [0.645, 0.063, 0.490]),
            ([1.0, 1.0, 1.0], [-0.358, -0.211, 0.433]),
            ([-1.0, 1.0, -1.0], [0.248, 0.632, 0.608]),
            ([-1.0, 1.0, 1.0], [-0.537, 0.474, 0.575]),
        ];
        let view = look_at(Vec3::new(3.0, 4.0, 1.0), Vec3::ZERO, Vec3::Y);
        let (n, f) = (1.0, 100.0);
        let proj = frustum(-0.5, 0.5, -0.5, 0.5, n, f).unwrap();
        for (corner, expected) in table {
            let p = Vec3::from_array(corner);
            let z_eye = view.transform_point3(p).z;
            let ndc = (proj * view).project_point3(p);
            assert!(
                (ndc.x - expected[0]).abs() <= 0.0006,
                "{corner:?} x {}",
                ndc.x
            );
            assert!(
                (ndc.y - expected[1]).abs() <= 0.0006,
                "{corner:?} y {}",
                ndc.y
            );
            let standard = (f + n) / (f - n) + 2.0 * f * n / ((f - n) * z_eye);
            assert!((ndc.z - standard).abs() <= 1e-5, "{corner:?} z {}", ndc.z);
            // The printed column is the limit f -> infinity: 1 + 2n / z_eye.
            assert!((1.0 + 2.0 * n / z_eye - expected[2]).abs() <= 0.0006);
        }
    }

    #[test]
    fn degenerate_look_at_stays_finite() {
        let eye = Vec3::new(1.0, 2.0, 3.0);
        assert_eq!(look_at(eye, eye, Vec3::Y), translate3d(-eye));
        let down = look_at(Vec3::new(0.0, 5.0, 0.0), Vec3::ZERO, Vec3::Y);
        assert!(down.is_finite());
        // The eye still goes to the origin and the centre onto the -z axis.
        assert!(down.transform_point3(Vec3::new(0.0, 5.0, 0.0)).length() < 1e-6);
        let c = down.transform_point3(Vec3::ZERO);
        assert!((c - Vec3::new(0.0, 0.0, -5.0)).length() < 1e-5, "{c}");
    }

    #[test]
    fn invalid_frustum_is_an_error() {
        assert!(frustum(1.0, 1.0, -1.0, 1.0, 1.0, 10.0).is_err());
        assert!(frustum(-1.0, 1.0, 0.0, 0.0, 1.0, 10.0).is_err());
        assert!(frustum(-1.0, 1.0, -1.0, 1.0, 0.0, 10.0).is_err());
        assert!(frustum(-1.0, 1.0, -1.0, 1.0, 2.0, 2.0).is_err());
        assert!(frustum(f32::NAN, 1.0, -1.0, 1.0, 1.0, 10.0).is_err());
    }

    proptest! {
        #[test]
        fn translate_equals_glam(v in vec3(100.0)) {
            prop_assert_eq!(translate3d(v), Mat4::from_translation(v));
        }

        #[test]
        fn scale_equals_glam(v in vec3(100.0)) {
            prop_assert_eq!(scale3d(v), Mat4::from_scale(v));
        }

        #[test]
        fn rotate_equals_glam(axis in vec3(10.0), angle in -7.0f32..7.0) {
            prop_assume!(axis.length() > 1e-3);
            let want = Mat4::from_axis_angle(axis.normalize(), angle);
            prop_assert!(close(rotate3d(axis, angle), want, 1e-5));
        }

        #[test]
        fn look_at_equals_glam(eye in vec3(50.0), centre in vec3(50.0), up in vec3(1.0)) {
            let dir = (centre - eye).normalize_or_zero();
            prop_assume!((centre - eye).length() > 1e-2 && up.length() > 1e-2);
            prop_assume!(dir.cross(up.normalize()).length() > 1e-2);
            let want = Mat4::look_at_rh(eye, centre, up);
            prop_assert!(close(look_at(eye, centre, up), want, 1e-4));
        }

        #[test]
        fn symmetric_frustum_equals_glam_perspective(
            fov in 0.1f32..3.0, aspect in 0.2f32..5.0, n in 0.01f32..10.0, depth in 0.1f32..1000.0
        ) {
            let f = n + depth;
            let t = n * (fov / 2.0).tan();
            let r = t * aspect;
            let want = Mat4::perspective_rh_gl(fov, aspect, n, f);
            prop_assert!(close(frustum(-r, r, -t, t, n, f).unwrap(), want, 1e-4));
        }

        /// Off-centre volumes: the hand derivation says the eight corners of the pyramid land on
        /// the corners of the NDC cube and w = -z_eye; that fixes the projective map completely.
        #[test]
        fn frustum_maps_view_volume_corners_to_the_cube(
            l in -5.0f32..5.0, w in 0.1f32..5.0, b in -5.0f32..5.0, h in 0.1f32..5.0,
            n in 0.1f32..5.0, depth in 0.1f32..50.0
        ) {
            let (r, t, f) = (l + w, b + h, n + depth);
            let m = frustum(l, r, b, t, n, f).unwrap();
            for (dist, z_ndc) in [(n, -1.0f32), (f, 1.0)] {
                let k = dist / n;
                for (x, y, xn, yn) in [(l, b, -1.0, -1.0), (r, b, 1.0, -1.0), (r, t, 1.0, 1.0), (l, t, -1.0, 1.0)] {
                    let clip = m * Vec4::new(x * k, y * k, -dist, 1.0);
                    prop_assert!((clip.w - dist).abs() <= 1e-4 * dist);
                    let ndc = clip.truncate() / clip.w;
                    prop_assert!((ndc - Vec3::new(xn, yn, z_ndc)).abs().max_element() < 2e-3, "{ndc}");
                }
            }
        }
    }
}
