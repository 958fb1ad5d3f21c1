//! Lab 5b's own builders (5.2.2) against the manual's tables and against glam, which lab 5a uses:
//! each table is checked for both, and every builder equals glam's counterpart on random inputs.

use irg_core::glam::{Mat4, Vec3, Vec4};
use proptest::prelude::*;
use vjezba5a::check::{MANUAL_PROJECTION_TABLE, MANUAL_VIEW_TABLE, TABLE_TOLERANCE};
use vjezba5b::{frustum, look_at, model_matrix, rotate3d, scale3d, translate3d};

fn close(a: Mat4, b: Mat4, tol: f32) -> bool {
    a.to_cols_array()
        .iter()
        .zip(b.to_cols_array().iter())
        .all(|(x, y)| (x - y).abs() <= tol * (1.0 + y.abs()))
}

fn vec3(range: f32) -> impl Strategy<Value = Vec3> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// The manual's camera: eye (3,4,1), centre (0,0,0), view-up (0,1,0).
const EYE: Vec3 = Vec3::new(3.0, 4.0, 1.0);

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
/// normalised cube to the manual's first table, by the own lookAt and by glam's.
#[test]
fn view_matrix_matches_the_lab5_table() {
    let own = look_at(EYE, Vec3::ZERO, Vec3::Y);
    let glam = Mat4::look_at_rh(EYE, Vec3::ZERO, Vec3::Y);
    for (name, view) in [("own", own), ("glam", glam)] {
        for (corner, expected) in MANUAL_VIEW_TABLE {
            let got = view.transform_point3(Vec3::from_array(corner));
            let want = Vec3::from_array(expected);
            assert!(
                (got - want).abs().max_element() <= TABLE_TOLERANCE,
                "{name} {corner:?}: {got} vs {want}"
            );
        }
    }
}

/// Lab 5.2.2, second step: x and y as printed; z by the standard formula with f = 100 (the
/// printed z column is the infinite-far-plane value, see [`frustum`]), by the own matrices and by
/// glam's.
#[test]
fn projection_matches_the_lab5_table() {
    let (n, f) = (1.0, 100.0);
    let own = frustum(-0.5, 0.5, -0.5, 0.5, n, f).unwrap() * look_at(EYE, Vec3::ZERO, Vec3::Y);
    let glam = Mat4::frustum_rh_gl(-0.5, 0.5, -0.5, 0.5, n, f)
        * Mat4::look_at_rh(EYE, Vec3::ZERO, Vec3::Y);
    let view = Mat4::look_at_rh(EYE, Vec3::ZERO, Vec3::Y);
    for (name, vp) in [("own", own), ("glam", glam)] {
        for (corner, expected) in MANUAL_PROJECTION_TABLE {
            let p = Vec3::from_array(corner);
            let z_eye = view.transform_point3(p).z;
            let ndc = vp.project_point3(p);
            assert!(
                (ndc.x - expected[0]).abs() <= TABLE_TOLERANCE,
                "{name} {corner:?} x {}",
                ndc.x
            );
            assert!(
                (ndc.y - expected[1]).abs() <= TABLE_TOLERANCE,
                "{name} {corner:?} y {}",
                ndc.y
            );
            let standard = (f + n) / (f - n) + 2.0 * f * n / ((f - n) * z_eye);
            assert!(
                (ndc.z - standard).abs() <= 1e-5,
                "{name} {corner:?} z {}",
                ndc.z
            );
            // The printed column is the limit f -> infinity: 1 + 2n / z_eye.
            assert!((1.0 + 2.0 * n / z_eye - expected[2]).abs() <= TABLE_TOLERANCE);
        }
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

    /// M = translate3d * rotate3d * scale3d is the model matrix of the transform (glam's
    /// scale-rotation-translation, what lab 5a's renderer uploads).
    #[test]
    fn model_matrix_equals_glam(
        position in vec3(50.0), axis in vec3(1.0), angle in -3.0f32..3.0, scale in vec3(3.0)
    ) {
        prop_assume!(axis.length() > 1e-2);
        let mut t = irg_core::scene::Transform::at(position);
        t.set_orientation(irg_core::glam::Quat::from_axis_angle(axis.normalize(), angle));
        t.set_scale(scale);
        prop_assert!(close(model_matrix(&t), t.model_matrix(), 1e-4));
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
