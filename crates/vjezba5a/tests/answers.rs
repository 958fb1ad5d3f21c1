//! The matrices of the README's answers to questions 8 to 11 of lab 5.1, entry by entry as the
//! README writes them, against glam's functions (GLM's counterparts). No GL.

use irg_core::glam::{Mat4, Vec3, Vec4};

/// A matrix written row by row, as the README prints it (glam stores columns).
fn rows(r: [[f32; 4]; 4]) -> Mat4 {
    Mat4::from_cols_array_2d(&r).transpose()
}

fn assert_close(a: Mat4, b: Mat4, what: &str) {
    assert!(a.abs_diff_eq(b, 1e-5), "{what}:\n{a}\nvs\n{b}");
}

#[test]
fn question_8_translate_scale_rotate() {
    let (dx, dy, dz) = (0.3, -1.2, 2.5);
    let t = rows([
        [1.0, 0.0, 0.0, dx],
        [0.0, 1.0, 0.0, dy],
        [0.0, 0.0, 1.0, dz],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    assert_close(t, Mat4::from_translation(Vec3::new(dx, dy, dz)), "T(d)");
    let (sx, sy, sz) = (0.5, 2.0, -1.5);
    let s = Mat4::from_diagonal(Vec4::new(sx, sy, sz, 1.0));
    assert_close(s, Mat4::from_scale(Vec3::new(sx, sy, sz)), "S(s)");
    let axis = Vec3::new(1.0, -2.0, 0.5).normalize();
    let angle = 0.7f32;
    let (x, y, z) = (axis.x, axis.y, axis.z);
    let (c, sn) = (angle.cos(), angle.sin());
    let cc = 1.0 - c;
    let r = rows([
        [
            x * x * cc + c,
            x * y * cc - z * sn,
            x * z * cc + y * sn,
            0.0,
        ],
        [
            y * x * cc + z * sn,
            y * y * cc + c,
            y * z * cc - x * sn,
            0.0,
        ],
        [
            z * x * cc - y * sn,
            z * y * cc + x * sn,
            z * z * cc + c,
            0.0,
        ],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    assert_close(r, Mat4::from_axis_angle(axis, angle), "R(angle, axis)");
    // The call made last acts first: T * R * S, glam's from_scale_rotation_translation.
    let trs = Mat4::from_scale_rotation_translation(
        Vec3::new(sx, sy, sz),
        irg_core::glam::Quat::from_axis_angle(axis, angle),
        Vec3::new(dx, dy, dz),
    );
    assert_close(t * r * s, trs, "T * R * S");
}

#[test]
fn question_9_look_at() {
    let (eye, center, up) = (Vec3::new(3.0, 4.0, 1.0), Vec3::ZERO, Vec3::Y);
    let f = (center - eye).normalize();
    let r = f.cross(up).normalize();
    let u = r.cross(f);
    let m = rows([
        [r.x, r.y, r.z, -r.dot(eye)],
        [u.x, u.y, u.z, -u.dot(eye)],
        [-f.x, -f.y, -f.z, f.dot(eye)],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    assert_close(m, Mat4::look_at_rh(eye, center, up), "lookAt");
}

#[test]
fn question_10_ortho() {
    let (l, r, b, t, n, f) = (-2.0f32, 3.0, -1.0, 1.5, 0.5, 20.0);
    let m = rows([
        [2.0 / (r - l), 0.0, 0.0, -(r + l) / (r - l)],
        [0.0, 2.0 / (t - b), 0.0, -(t + b) / (t - b)],
        [0.0, 0.0, -2.0 / (f - n), -(f + n) / (f - n)],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    assert_close(m, Mat4::orthographic_rh_gl(l, r, b, t, n, f), "ortho");
}

#[test]
fn question_11_frustum() {
    let (l, r, b, t, n, f) = (-0.75f32, 0.75, -0.5, 0.5, 1.0, 100.0);
    let m = rows([
        [2.0 * n / (r - l), 0.0, (r + l) / (r - l), 0.0],
        [0.0, 2.0 * n / (t - b), (t + b) / (t - b), 0.0],
        [0.0, 0.0, -(f + n) / (f - n), -2.0 * f * n / (f - n)],
        [0.0, 0.0, -1.0, 0.0],
    ]);
    assert_close(m, Mat4::frustum_rh_gl(l, r, b, t, n, f), "frustum");
    // An off-centre one too: the third column is where frustum differs from perspective.
    let (l, r, b, t) = (-0.2f32, 0.9, -0.4, 0.1);
    let m = rows([
        [2.0 * n / (r - l), 0.0, (r + l) / (r - l), 0.0],
        [0.0, 2.0 * n / (t - b), (t + b) / (t - b), 0.0],
        [0.0, 0.0, -(f + n) / (f - n), -2.0 * f * n / (f - n)],
        [0.0, 0.0, -1.0, 0.0],
    ]);
    assert_close(
        m,
        Mat4::frustum_rh_gl(l, r, b, t, n, f),
        "off-centre frustum",
    );
}
