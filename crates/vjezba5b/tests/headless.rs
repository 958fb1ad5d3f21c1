//! vjezba5b: the program's own matrices against the manual's tables of chapter 5.2.2, the same
//! picture as vjezba5a, and figure 5.2b on key Z. The builders alone are checked in `matrices.rs`.

use irg_core::glam::{Mat4, Vec3};
use irg_core::testing::{self, assert_golden, compare, rgb8, Tolerance};
use vjezba5a::check::{
    check_manual_square, compare_wires, mat4_uniforms, scene_segments, uniform_mat4, Picture,
    MANUAL_PROJECTION_TABLE, MANUAL_VIEW_TABLE, TABLE_TOLERANCE,
};
use vjezba5a::{MatrixSource, Vjezba5a, CLEAR, DROP_Z};
use vjezba5b::Vjezba5b;

/// The matrices the program draws with (a square drawable gives the manual's ±0.5 in x too) map
/// the corners of the loaded, normalised kocka.obj as both tables say: x and y of the second table
/// as printed, z by the standard frustum formula with f = 100.
#[test]
fn own_matrices_reproduce_the_manuals_tables() {
    let Some(run) = testing::run::<Vjezba5b>(Some((240, 240)), "") else {
        return;
    };
    let scene = &run.exercise().scene;
    assert!(scene.matrices.is_own());
    let (view, projection) = run.exercise().view_projection((240, 240));
    assert_eq!(scene.model_matrix(0), Mat4::IDENTITY);
    let corners = scene.mesh().positions();
    assert_eq!(corners.len(), 8);
    let (n, f) = (scene.camera.near, scene.camera.far);
    for &corner in corners {
        let (_, v) = MANUAL_VIEW_TABLE
            .iter()
            .find(|(c, _)| (Vec3::from_array(*c) - corner).length() < 1e-5)
            .expect("a cube corner");
        let eye = view.transform_point3(corner);
        assert!(
            (eye - Vec3::from_array(*v)).abs().max_element() <= TABLE_TOLERANCE,
            "view of {corner}: {eye} vs {v:?}"
        );

        let (_, p) = MANUAL_PROJECTION_TABLE
            .iter()
            .find(|(c, _)| Vec3::from_array(*c) == corner)
            .expect("a cube corner");
        let ndc = (projection * view).project_point3(corner);
        assert!(
            (ndc.x - p[0]).abs() <= TABLE_TOLERANCE && (ndc.y - p[1]).abs() <= TABLE_TOLERANCE,
            "{corner}: {ndc} vs {p:?}"
        );
        let standard = (f + n) / (f - n) + 2.0 * f * n / ((f - n) * eye.z);
        assert!(
            (ndc.z - standard).abs() <= 1e-5,
            "{corner}: z {} vs {standard}",
            ndc.z
        );
        // The printed column is the limit f -> infinity, 1 + 2n / z_eye, about 0.017 lower.
        assert!((1.0 + 2.0 * n / eye.z - p[2]).abs() <= TABLE_TOLERANCE);
        assert!(ndc.z - p[2] > 0.01);
    }
}

/// Our own builders equal glam's for the camera and both objects (and the renderer's M).
#[test]
fn own_matrices_equal_glams() {
    let Some(mut run) = testing::run::<Vjezba5b>(
        Some((320, 240)),
        "key tab; mouse 40 -25; down a; frames 5; up a",
    ) else {
        return;
    };
    let own_view = run.exercise().scene.view_matrix();
    let own_projection = run.exercise().scene.projection_matrix((320, 240));
    let own_models: Vec<Mat4> = (0..2)
        .map(|i| run.exercise().scene.model_matrix(i))
        .collect();
    let scene = &mut run.exercise_mut().scene;
    scene.matrices = MatrixSource::Glam;
    assert!(own_view.abs_diff_eq(scene.view_matrix(), 1e-5));
    assert!(own_view.abs_diff_eq(scene.camera.view_matrix(), 1e-5));
    assert!(own_projection.abs_diff_eq(scene.projection_matrix((320, 240)), 1e-5));
    for (i, m) in own_models.iter().enumerate() {
        assert!(m.abs_diff_eq(scene.model_matrix(i), 1e-5), "object {i}");
        assert!(m.abs_diff_eq(scene.renderer.objects[i].transform.model_matrix(), 1e-5));
    }
}

#[test]
fn same_picture_as_vjezba5a() {
    let script = "key x; key l; key 2; down w; frames 20; up w";
    let Some(a) = testing::run::<Vjezba5a>(Some((320, 240)), script) else {
        return;
    };
    let glam = a.image.clone();
    drop(a);
    let Some(b) = testing::run::<Vjezba5b>(Some((320, 240)), script) else {
        return;
    };
    compare(
        &glam,
        &b.image,
        Tolerance {
            channel: 8,
            budget: 0.002,
        },
    )
    .unwrap();
    let size = (320, 240);
    let (view, projection) = b.exercise().view_projection(size);
    let segments = scene_segments(&b.exercise().scene, view, projection, size);
    // Axes are drawn too, so only check that every edge is drawn.
    let picture = Picture::new(size.0, size.1, b.image.as_raw());
    assert!(compare_wires(&picture, &segments, rgb8(CLEAR), f32::INFINITY).is_ok());
    assert_eq!(b.gl_errors(), 0);
}

/// Key Z: figure 5.2b, the view matrix alone with z set to 0, i.e. x and y of the first table
/// become normalised device coordinates; key Z again goes back to the projection of 5.2c.
#[test]
fn key_z_shows_figure_5_2b() {
    let Some(mut run) = testing::run::<Vjezba5b>(Some((240, 240)), "key z") else {
        return;
    };
    assert!(run.exercise().drop_z);
    let size = (240, 240);
    let (view, projection) = run.exercise().view_projection(size);
    assert_eq!(projection, DROP_Z);
    let segments = scene_segments(&run.exercise().scene, view, projection, size);
    let picture = Picture::new(size.0, size.1, run.image.as_raw());
    compare_wires(&picture, &segments, rgb8(CLEAR), 1.5).unwrap();
    let dropped = run.image.clone();
    run.script("key z");
    assert!(!run.exercise().drop_z);
    assert!(compare(&dropped, &run.image, Tolerance::default()).is_err());
    assert_eq!(run.gl_errors(), 0);
}

/// Key Z twice: back to figure 5.2c, the wires again exactly on the cube's edges projected by
/// glam's lookAt((3,4,1), 0, y) and the ±0.5 frustum at near 1 (square window), built here.
#[test]
fn key_z_twice_returns_to_figure_5_2c() {
    let Some(mut run) = testing::run::<Vjezba5b>(Some((240, 240)), "key z; key z") else {
        return;
    };
    assert!(!run.exercise().drop_z);
    let size = (240, 240);
    let view = Mat4::look_at_rh(Vec3::new(3.0, 4.0, 1.0), Vec3::ZERO, Vec3::Y);
    let projection = Mat4::frustum_rh_gl(-0.5, 0.5, -0.5, 0.5, 1.0, 100.0);
    let (v, p) = run.exercise().view_projection(size);
    assert!(v.abs_diff_eq(view, 1e-5) && p.abs_diff_eq(projection, 1e-5));
    let segments = scene_segments(&run.exercise().scene, view, projection, size);
    let picture = Picture::new(size.0, size.1, run.image.as_raw());
    compare_wires(&picture, &segments, rgb8(CLEAR), 1.5).unwrap();
    // And Z once more is 5.2b again: the check above can fail.
    run.script("key z");
    let picture = Picture::new(size.0, size.1, run.image.as_raw());
    assert!(compare_wires(&picture, &segments, rgb8(CLEAR), 1.5).is_err());
    assert_eq!(run.gl_errors(), 0);
}

/// Key R with the own matrices (`vjezba5b::look_at`, `vjezba5b::frustum`), in the default 900x600 window:
/// the matrices equal glam's `look_at_rh((3,4,1), 0, y)` and `frustum_rh_gl(-0.5, 0.5, -0.5, 0.5,
/// 1, 100)`, the cube's eight corners land where the x and y of the manual's second table put them
/// in the centred 600x600 square, nothing is drawn outside it, and the wires lie on the edges
/// projected by glam's matrices through that square.
#[test]
fn key_r_draws_the_manuals_figure_5_2c_in_a_square() {
    let Some(run) = testing::run::<Vjezba5b>(None, "key r") else {
        return;
    };
    let size = run.image.dimensions();
    assert_eq!(size, (900, 600));
    let scene = &run.exercise().scene;
    assert!(scene.matrices.is_own());
    assert!(scene.manual_check());
    assert_eq!(scene.viewport(size), [150, 0, 600, 600]);
    let view = Mat4::look_at_rh(Vec3::new(3.0, 4.0, 1.0), Vec3::ZERO, Vec3::Y);
    let projection = Mat4::frustum_rh_gl(-0.5, 0.5, -0.5, 0.5, 1.0, 100.0);
    let (v, p) = run.exercise().view_projection(size);
    assert!(v.abs_diff_eq(view, 1e-5), "{v} vs {view}");
    assert!(p.abs_diff_eq(projection, 1e-5), "{p} vs {projection}");
    let picture = Picture::new(size.0, size.1, run.image.as_raw());
    check_manual_square(&picture, rgb8(CLEAR)).unwrap();
    let segments = scene_segments(scene, view, projection, size);
    compare_wires(&picture, &segments, rgb8(CLEAR), 1.5).unwrap();
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn golden_figure_5_2b() {
    let Some(run) = testing::run::<Vjezba5b>(Some((900, 600)), "key z") else {
        return;
    };
    assert_golden("vjezba5b-figure-5.2b", &run.image, Tolerance::default());
}

/// Lab 5.2, step 6, with the program's own matrices: u_model, u_view and u_projection are the wire
/// program's only mat4 uniforms, and after a frame they hold (read back from GL) the matrices the
/// frame was drawn with: object 2's model matrix (drawn last), the view and the projection.
#[test]
fn each_own_matrix_is_its_own_uniform() {
    let Some(run) = testing::run::<Vjezba5b>(Some((240, 240)), "") else {
        return;
    };
    let scene = &run.exercise().scene;
    let program = scene.renderer.objects[0].shader.program();
    let gl = run.ctx().gl();
    assert_eq!(
        mat4_uniforms(gl, program),
        ["u_model", "u_projection", "u_view"]
    );
    let (view, projection) = run.exercise().view_projection((240, 240));
    assert_eq!(uniform_mat4(gl, program, "u_view"), Some(view));
    assert_eq!(uniform_mat4(gl, program, "u_projection"), Some(projection));
    assert_eq!(
        uniform_mat4(gl, program, "u_model"),
        Some(scene.model_matrix(1))
    );
    assert_eq!(run.gl_errors(), 0);
}
