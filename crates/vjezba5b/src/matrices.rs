//! The operator matrices of lab 5.2.2 ("MyGLM"), written element by element.
//!
//! Lab 5b builds every matrix itself; glam only stores them and multiplies (the manual allows glm
//! for that). glam stores matrices by columns, so each constructor below lists the four *columns*;
//! the comments show the matrix as it is written on paper (rows), the form the book derives. All are
//! for column vectors, `V' = M * V` (the second convention of lab 5).

use irg_core::glam::{Mat4, Vec3};

/// The parameters of [`frustum`] describe no view volume, so no finite matrix exists.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("invalid view volume for frustum: {reason}")]
pub struct InvalidFrustum {
    /// Which condition failed, in words.
    pub reason: &'static str,
}

/// Translation operator for `V' = M * V`: the offset sits in the last column
/// (`m[3][0..3]`, which is why lab 5's hints say `matrica[3][0]` holds the x offset).
pub fn translate3d(offset: Vec3) -> Mat4 {
    // BEGIN SOLUTION
    // task: lab 5b (5.2.2, first step): translate3D, the translation operator for V' = M * V
    // starter: missing!();
    // starter: let _ = offset;
    // starter: Mat4::IDENTITY
    use irg_core::glam::Vec4;
    Mat4::from_cols(
        Vec4::X,
        Vec4::Y,
        Vec4::Z,
        Vec4::new(offset.x, offset.y, offset.z, 1.0),
    )
    // END SOLUTION
}

/// Scaling operator with factors `(sx, sy, sz)` on the diagonal.
pub fn scale3d(factors: Vec3) -> Mat4 {
    // BEGIN SOLUTION
    // task: lab 5b (5.2.2, first step): scale3D, the scaling operator for V' = M * V
    // starter: missing!();
    // starter: let _ = factors;
    // starter: Mat4::IDENTITY
    use irg_core::glam::Vec4;
    Mat4::from_cols(
        Vec4::new(factors.x, 0.0, 0.0, 0.0),
        Vec4::new(0.0, factors.y, 0.0, 0.0),
        Vec4::new(0.0, 0.0, factors.z, 0.0),
        Vec4::W,
    )
    // END SOLUTION
}

/// Rotation by `angle_rad` about `axis` through the origin, counter-clockwise when the axis
/// points at the viewer (right-hand rule, as in the book).
///
/// An axis of zero length (or NaN) names no direction to turn about, so the result is the identity
/// rather than a matrix full of NaN.
pub fn rotate3d(axis: Vec3, angle_rad: f32) -> Mat4 {
    // BEGIN SOLUTION
    // task: lab 5b (5.2.2, first step): rotate3D, the rotation by an angle about an axis through the origin
    // starter: missing!();
    // starter: let _ = (axis, angle_rad);
    // starter: Mat4::IDENTITY
    use irg_core::glam::Vec4;
    // Rodrigues' formula R = cos(a) I + (1 - cos(a)) k k^T + sin(a) [k]x, where k is the
    // normalised axis and [k]x the cross-product matrix.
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
    // END SOLUTION
}

/// View matrix of book chapter 6.4 (the manual's `lookAtMatrix`): the origin moves to the eye, the
/// negative z axis points from the eye to `centre`, the y axis is the view-up vector projected onto
/// the image plane and the system is right-handed (the same matrix as glam's `Mat4::look_at_rh` /
/// glm's `lookAt`).
///
/// Two inputs name no unique camera, and both still give a finite matrix:
/// - `eye == centre`: there is no viewing direction, so the camera keeps looking along -z and the
///   result is `translate3d(-eye)`;
/// - `up` parallel to the viewing direction (or zero): its projection onto the image plane is zero,
///   so the world axis least parallel to the viewing direction is used as view-up instead (looking
///   straight down with up = +y then uses +x or +z rather than producing NaN).
pub fn look_at(eye: Vec3, centre: Vec3, up: Vec3) -> Mat4 {
    // BEGIN SOLUTION
    // task: lab 5b (5.2.2, first step): lookAtMatrix, the view matrix of book 6.4 from eye, centre and view-up
    // starter: missing!();
    // starter: let _ = (eye, centre, up);
    // starter: Mat4::IDENTITY
    use irg_core::glam::Vec4;

    let Some(forward) = (centre - eye).try_normalize() else {
        return translate3d(-eye);
    };
    // x = forward x up. The test is relative to |up| so a short but valid up vector still counts;
    // a NaN up fails the comparison and takes the fallback too.
    let cross = forward.cross(up);
    let right = if cross.length() > 1e-6 * up.length() {
        cross.normalize()
    } else {
        forward
            .cross(irg_core::math::least_parallel_axis(forward))
            .normalize()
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
    // END SOLUTION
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
/// [`InvalidFrustum`] when `l == r`, `b == t`, `n <= 0`, `f <= n` or a value is not finite (a
/// minimised window with zero height is a typical cause): no finite matrix exists then.
pub fn frustum(l: f32, r: f32, b: f32, t: f32, n: f32, f: f32) -> Result<Mat4, InvalidFrustum> {
    // BEGIN SOLUTION
    // task: lab 5b (5.2.2, second step): frustum, the perspective projection of book 6.5.6
    // starter: missing!();
    // starter: let _ = (l, r, b, t, n, f);
    // starter: Ok(Mat4::IDENTITY)
    use irg_core::glam::Vec4;
    let invalid = |reason| Err(InvalidFrustum { reason });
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
    // END SOLUTION
}
