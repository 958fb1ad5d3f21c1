//! vjezba5a on an offscreen context: the picture of figure 5.2c, the steering of chapter 5.2.3 and
//! the extras.

use irg_core::glam::{Mat4, Quat, Vec3};
use irg_core::scene::{Camera, Transform};
use irg_core::testing::{self, assert_golden, rgb8, Tolerance};
use vjezba5a::check::{
    compare_wires, mat4_uniforms, scene_segments, to_image, uniform_mat4, wire_near, Picture,
};
use vjezba5a::{Selection, Vjezba5a, CLEAR};

const SIZE: (u32, u32) = (320, 240);

fn check_picture(run: &testing::TestRun<Vjezba5a>) -> Result<(), String> {
    let size = run.image.dimensions();
    let (view, projection) = run.exercise().view_projection(size);
    let segments = scene_segments(&run.exercise().scene, view, projection, size);
    let picture = Picture::new(size.0, size.1, run.image.as_raw());
    compare_wires(&picture, &segments, rgb8(CLEAR), 1.5)
}

/// The default camera is the manual's check; the cube's wires lie exactly on its edges projected
/// on the CPU (nothing outside them), for the default size and after a resize to another aspect.
#[test]
fn default_view_is_figure_5_2c() {
    let Some(mut run) = testing::run::<Vjezba5a>(Some(SIZE), "") else {
        return;
    };
    let scene = &run.exercise().scene;
    assert_eq!(scene.camera, Camera::default());
    assert_eq!(
        scene.renderer.objects[0].transform,
        Transform::default(),
        "object 1 is figure 5.2c's cube"
    );
    assert_ne!(scene.renderer.objects[1].transform, Transform::default());
    assert_eq!(scene.mesh().positions().len(), 8, "the manual's cube");
    check_picture(&run).unwrap();
    run.script("resize 480 240");
    check_picture(&run).unwrap();
    assert_eq!(run.gl_errors(), 0);
}

/// Lab 5.2.1 builds the projection with glm's `frustum`: it is glam's `Mat4::frustum_rh_gl` of the
/// camera's view volume, to the last bit, for several view volumes and window sizes (a matrix
/// from a field of view, `perspective_rh_gl`, rounds differently for some of them), and in the
/// manual's check (key R) the manual's frustum(-0.5, 0.5, -0.5, 0.5, 1, 100) itself.
#[test]
fn the_projection_is_glams_frustum_of_the_view_volume() {
    let Some(mut run) = testing::run::<Vjezba5a>(Some(SIZE), "") else {
        return;
    };
    for (half_height, near, far) in [
        (0.5, 1.0, 100.0),
        (0.17, 0.3, 40.0),
        (0.8, 1.7, 9.0),
        (0.33, 0.05, 500.0),
        (1.1, 0.7, 60.0),
    ] {
        for (w, h) in [(320, 240), (901, 599), (240, 333), (1000, 1000)] {
            let camera = &mut run.exercise_mut().scene.camera;
            (camera.half_height, camera.near, camera.far) = (half_height, near, far);
            let aspect = w as f32 / h as f32;
            let (t, r) = (half_height, half_height * aspect);
            let frustum = Mat4::frustum_rh_gl(-r, r, -t, t, near, far);
            let got = run.exercise().scene.projection_matrix((w, h));
            assert_eq!(
                got.to_cols_array().map(f32::to_bits),
                frustum.to_cols_array().map(f32::to_bits),
                "{w}x{h}, ±{half_height} at {near}..{far}: {got} vs {frustum}"
            );
        }
    }
    run.exercise_mut().scene.camera = Camera::default();
    run.script("key r");
    assert_eq!(
        run.exercise().scene.projection_matrix(SIZE),
        Mat4::frustum_rh_gl(-0.5, 0.5, -0.5, 0.5, 1.0, 100.0)
    );
    assert_eq!(run.gl_errors(), 0);
}

/// Lab 5.2, step 6: each matrix reaches the shader as its own uniform. The wire program's mat4
/// uniforms are exactly u_model, u_view and u_projection (no product of them), and after a frame
/// GL holds in them (read back with glGetUniform) the view and projection the frame was drawn
/// with and the model matrix of the object drawn last, object 2.
#[test]
fn each_matrix_is_its_own_uniform() {
    let Some(mut run) = testing::run::<Vjezba5a>(Some(SIZE), "") else {
        return;
    };
    let scene = &run.exercise().scene;
    let program = scene.renderer.objects[0].shader.program();
    let gl = run.ctx().gl();
    assert_eq!(
        mat4_uniforms(gl, program),
        ["u_model", "u_projection", "u_view"]
    );
    let (view, projection) = run.exercise().view_projection(SIZE);
    let read = |name| uniform_mat4(gl, program, name).expect("an active uniform");
    assert_eq!(read("u_view"), view);
    assert_eq!(read("u_projection"), projection);
    assert_eq!(read("u_model"), scene.model_matrix(1));
    assert_ne!(scene.model_matrix(1), scene.model_matrix(0));
    // After the camera moves, the uniforms follow.
    run.script("down w; frames 10; up w");
    let (view, _) = run.exercise().view_projection(SIZE);
    let scene = &run.exercise().scene;
    let program = scene.renderer.objects[0].shader.program();
    assert_eq!(uniform_mat4(run.ctx().gl(), program, "u_view"), Some(view));
    assert_eq!(run.gl_errors(), 0);
}

/// Panel 4a's way (5.2.1): the two instances share the mesh and the shader, so a frame binds their
/// VAO once and draws twice; with the robot head (key H) as well.
#[test]
fn objects_of_one_mesh_and_shader_bind_the_vao_once_per_frame() {
    let Some(mut run) = testing::run::<Vjezba5a>(Some(SIZE), "") else {
        return;
    };
    for script in ["", "key h"] {
        run.script(script);
        let before = run.exercise().scene.mesh().binds();
        run.frame();
        run.frame();
        assert_eq!(
            run.exercise().scene.mesh().binds() - before,
            2,
            "{script:?}: one bind per frame for both objects"
        );
    }
    assert_eq!(run.gl_errors(), 0);
}

/// A wrong matrix order or a transposed matrix moves the wires off the CPU's edges.
#[test]
fn the_check_fails_for_a_wrong_camera() {
    let Some(mut run) = testing::run::<Vjezba5a>(Some(SIZE), "") else {
        return;
    };
    run.exercise_mut().scene.camera =
        Camera::looking_at(Vec3::new(3.0, 4.0, 1.2), Vec3::ZERO, Vec3::Y);
    let image = run.image.clone();
    run.script("");
    assert!(check_picture(&run).is_ok());
    run.image = image;
    assert!(
        check_picture(&run).is_err(),
        "the picture of the old camera must not match the new one"
    );
}

#[test]
fn keys_move_and_the_mouse_turns_frame_rate_independently() {
    let Some(mut run) = testing::run::<Vjezba5a>(Some(SIZE), "down w; frames 30; up w") else {
        return;
    };
    let start = Camera::default().transform;
    let speed = run.exercise().scene.controls.speed;
    // 30 frames of 1/60 s: half a second along the view direction.
    let moved = run.exercise().scene.camera.transform.position;
    let expected = start.position + start.forward() * speed * 0.5;
    assert!((moved - expected).length() < 1e-4, "{moved} vs {expected}");

    run.script("key tab; mouse 100 0");
    let scene = &run.exercise().scene;
    assert!(scene.controls.captured);
    let turned =
        Quat::from_axis_angle(Vec3::Y, -100.0 * scene.controls.sensitivity) * start.forward();
    let forward = scene.camera.transform.forward();
    assert!((forward - turned).length() < 1e-4, "{forward} vs {turned}");
    check_picture(&run).unwrap();
    run.script("key tab");
    assert!(!run.exercise().scene.controls.captured);
    // Released: mouse motion no longer turns.
    run.script("mouse 50 50");
    assert!((run.exercise().scene.camera.transform.forward() - turned).length() < 1e-4);
    assert_eq!(run.gl_errors(), 0);
}

/// The table of chapter 5.2.3, key by key: each key alone moves along one axis of the camera's own
/// (local) frame at the start, in the manual's direction; the mouse turns up/down about the local x
/// axis (right stays) and left/right about the world y axis (the height of the view direction and
/// the level right axis stay).
#[test]
fn each_key_moves_along_the_manuals_local_axis() {
    let Some(mut run) = testing::run::<Vjezba5a>(Some(SIZE), "") else {
        return;
    };
    let start = Camera::default().transform;
    let step = run.exercise().scene.controls.speed * 0.5;
    for (key, expected) in vjezba5a::check::MANUAL_KEY_AXES {
        run.script(&format!("key r; down {key}; frames 30; up {key}"));
        let delta = run.exercise().scene.camera.transform.position - start.position;
        let local = vjezba5a::check::in_local_frame(&start, delta);
        assert!(
            (local - expected * step).length() < 1e-4,
            "key {key}: moved {local} in the local frame, the manual says {}",
            expected * step
        );
    }

    // Mouse down by 40 px: a turn by -40 * sensitivity about the camera's own x axis (right), so
    // the view tilts down (right-hand rule about right).
    run.script("key r; key tab; mouse 0 40");
    let sensitivity = run.exercise().scene.controls.sensitivity;
    let t = run.exercise().scene.camera.transform;
    assert!(
        (t.right() - start.right()).length() < 1e-5,
        "up/down must turn about local x"
    );
    let expected = Quat::from_axis_angle(start.right(), -40.0 * sensitivity) * start.forward();
    assert!(
        (t.forward() - expected).length() < 1e-5,
        "mouse down 40: forward {} vs {expected}",
        t.forward()
    );
    assert!(t.forward().y < start.forward().y, "mouse down looks down");
    run.script("key r; mouse 40 0");
    let t = run.exercise().scene.camera.transform;
    assert!(
        (t.forward().y - start.forward().y).abs() < 1e-5,
        "left/right must turn about world y"
    );
    assert!(t.right().y.abs() < 1e-5);
    assert!(
        t.forward().dot(start.forward()) < 1.0 - 1e-4,
        "left/right turned nothing"
    );
}

/// Key R in the default 900x600 window: the manual's frustum(-0.5, 0.5, -0.5, 0.5, 1, 100) and
/// lookAt((3,4,1), 0, y), drawn into the largest centred square (600x600 at x = 150). The cube's
/// eight corners land where the x and y of the manual's table (lab 5.2.2, second step) put them.
#[test]
fn key_r_draws_the_manuals_figure_5_2c_in_a_square() {
    let Some(run) = testing::run::<Vjezba5a>(None, "key r") else {
        return;
    };
    let size = run.image.dimensions();
    assert_eq!(size, (900, 600));
    let scene = &run.exercise().scene;
    assert!(scene.manual_check());
    assert_eq!(scene.viewport(size), [150, 0, 600, 600]);
    let picture = Picture::new(size.0, size.1, run.image.as_raw());
    vjezba5a::check::check_manual_square(&picture, rgb8(CLEAR)).unwrap();
    check_picture(&run).unwrap();
}

/// Steering the camera leaves the check for the window-filling view; R again turns it off too.
#[test]
fn the_manual_check_ends_when_the_camera_moves() {
    let Some(mut run) = testing::run::<Vjezba5a>(None, "key r; down w; frames 2; up w") else {
        return;
    };
    assert!(!run.exercise().scene.manual_check());
    assert_eq!(run.exercise().scene.viewport((900, 600)), [0, 0, 900, 600]);
    run.script("key r");
    assert!(run.exercise().scene.manual_check());
    run.script("key r");
    assert!(!run.exercise().scene.manual_check());
    assert_eq!(run.exercise().scene.camera, Camera::default());
    check_picture(&run).unwrap();
}

#[test]
fn objects_can_be_steered_and_the_camera_reset() {
    let Some(mut run) = testing::run::<Vjezba5a>(Some(SIZE), "key 2; down d; frames 30; up d")
    else {
        return;
    };
    let scene = &run.exercise().scene;
    assert_eq!(scene.selected, Selection::Object(1));
    assert_eq!(
        scene.camera,
        Camera::default(),
        "the camera stays while an object is steered"
    );
    let placed = vjezba5a::lab5_placements()[1].0;
    let expected = placed.position + placed.right() * scene.controls.speed * 0.5;
    let got = scene.renderer.objects[1].transform.position;
    assert!((got - expected).length() < 1e-4, "{got} vs {expected}");
    assert_eq!(
        scene.renderer.objects[0].transform,
        vjezba5a::lab5_placements()[0].0,
        "object 1 stays"
    );
    check_picture(&run).unwrap();

    run.script("key 0; down s; frames 10; up s");
    assert_ne!(run.exercise().scene.camera, Camera::default());
    run.script("key r");
    assert_eq!(run.exercise().scene.camera, Camera::default());
}

/// The middle mouse button toggles the capture exactly as Tab does: captured, mouse motion turns
/// the camera (by dx * sensitivity about world y); clicked again, released, and motion turns nothing.
#[test]
fn middle_click_captures_and_releases_the_mouse() {
    let Some(mut run) = testing::run::<Vjezba5a>(Some(SIZE), "mclick 100 100") else {
        return;
    };
    assert!(
        run.exercise().scene.controls.captured,
        "middle click captures"
    );
    let start = Camera::default().transform;
    run.script("mouse 60 0");
    let scene = &run.exercise().scene;
    let turned =
        Quat::from_axis_angle(Vec3::Y, -60.0 * scene.controls.sensitivity) * start.forward();
    let forward = scene.camera.transform.forward();
    assert!((forward - turned).length() < 1e-5, "{forward} vs {turned}");
    run.script("mclick 100 100");
    assert!(
        !run.exercise().scene.controls.captured,
        "middle click again releases"
    );
    run.script("mouse 60 30");
    let forward = run.exercise().scene.camera.transform.forward();
    assert!(
        (forward - turned).length() < 1e-5,
        "released, the mouse turns nothing"
    );
    // Tab and the middle button share one switch: Tab after a middle click releases.
    run.script("mclick 10 10; key tab");
    assert!(!run.exercise().scene.controls.captured);
    check_picture(&run).unwrap();
    assert_eq!(run.gl_errors(), 0);
}

/// Key 1 selects object 1 (index 0): D then moves it along its own x by speed * 0.5 s while
/// object 2 and the camera stay; key 0 gives the controls back to the camera (S moves it back
/// along its local +z) and the objects stay.
#[test]
fn key_1_steers_object_1_and_key_0_the_camera() {
    let Some(mut run) = testing::run::<Vjezba5a>(Some(SIZE), "key 1; down d; frames 30; up d")
    else {
        return;
    };
    let placements = vjezba5a::lab5_placements();
    let scene = &run.exercise().scene;
    assert_eq!(scene.selected, Selection::Object(0));
    let speed = scene.controls.speed;
    let placed = placements[0].0;
    let expected = placed.position + placed.right() * speed * 0.5;
    let got = scene.renderer.objects[0].transform.position;
    assert!(
        (got - expected).length() < 1e-4,
        "object 1 at {got}, expected {expected}"
    );
    assert_eq!(
        scene.renderer.objects[0].transform.orientation,
        placed.orientation
    );
    assert_eq!(
        scene.renderer.objects[1].transform, placements[1].0,
        "object 2 stays"
    );
    assert_eq!(scene.camera, Camera::default(), "the camera stays");
    check_picture(&run).unwrap();

    let moved = run.exercise().scene.renderer.objects[0].transform;
    run.script("key 0; down s; frames 30; up s");
    let scene = &run.exercise().scene;
    assert_eq!(scene.selected, Selection::Camera);
    let start = Camera::default().transform;
    let expected = start.position - start.forward() * speed * 0.5;
    let got = scene.camera.transform.position;
    assert!(
        (got - expected).length() < 1e-4,
        "camera at {got}, expected {expected}"
    );
    assert_eq!(scene.renderer.objects[0].transform, moved);
    assert_eq!(scene.renderer.objects[1].transform, placements[1].0);
    check_picture(&run).unwrap();
}

/// Whether a pixel of the 3x3 block around `p` has the colour `which` picks (an axis is a pure
/// red, green or blue line; the wires are amber and light blue, which none of these matches).
fn axis_colour_near(
    run: &testing::TestRun<Vjezba5a>,
    p: irg_core::glam::Vec2,
    which: usize,
) -> bool {
    let (cx, cy) = (p.x.floor() as i32, p.y.floor() as i32);
    let (w, h) = run.image.dimensions();
    (-1..=1).any(|dy| {
        (-1..=1).any(|dx| {
            let (x, y) = (cx + dx, cy + dy);
            if x < 0 || y < 0 || x >= w as i32 || y >= h as i32 {
                return false;
            }
            let c = run.pixel(x as u32, y as u32);
            (0..3).all(|k| if k == which { c[k] > 150 } else { c[k] < 60 })
        })
    })
}

/// Key X: the global axes, 2.5 long, x red, y green, z blue: each colour is where (2, 0, 0),
/// (0, 2, 0), (0, 0, 2) project (outside the cube's wires), and X again removes all three.
#[test]
fn key_x_draws_the_global_axes_in_their_colours() {
    let Some(mut run) = testing::run::<Vjezba5a>(Some(SIZE), "key x") else {
        return;
    };
    assert!(run.exercise().scene.show_axes);
    let size = run.image.dimensions();
    // The default camera and view volume, built here: lookAt((3,4,1), 0, y), ±0.5 high at near 1.
    let view = irg_core::glam::Mat4::look_at_rh(Vec3::new(3.0, 4.0, 1.0), Vec3::ZERO, Vec3::Y);
    let aspect = size.0 as f32 / size.1 as f32;
    let projection =
        irg_core::glam::Mat4::frustum_rh_gl(-0.5 * aspect, 0.5 * aspect, -0.5, 0.5, 1.0, 100.0);
    let ends: Vec<_> = [Vec3::X, Vec3::Y, Vec3::Z]
        .iter()
        .map(|a| to_image(projection * view, *a * 2.0, size).unwrap())
        .collect();
    for (k, p) in ends.iter().enumerate() {
        assert!(
            axis_colour_near(&run, *p, k),
            "axis {k}: not its colour near {p}"
        );
    }
    run.script("key x");
    assert!(!run.exercise().scene.show_axes);
    for (k, p) in ends.iter().enumerate() {
        assert!(
            !axis_colour_near(&run, *p, k),
            "axis {k} still drawn near {p}"
        );
    }
    check_picture(&run).unwrap();
    assert_eq!(run.gl_errors(), 0);
}

/// Key L: every object's local axes, 1.5 long, through its own model matrix: red, green, blue
/// where its local (1.4, 0, 0), (0, 1.4, 0), (0, 0, 1.4) land (the world point computed here from
/// the placement: position + orientation · (scale · local)), nothing of that colour beyond the
/// end at local 1.8 of object 1, and L again removes them.
#[test]
fn key_l_draws_each_objects_local_axes() {
    let Some(mut run) = testing::run::<Vjezba5a>(Some(SIZE), "key l") else {
        return;
    };
    assert!(run.exercise().scene.show_local_axes);
    let size = run.image.dimensions();
    let (view, projection) = run.exercise().view_projection(size);
    let vp = projection * view;
    let placements = vjezba5a::lab5_placements();
    let world = |object: usize, local: Vec3| {
        let t = placements[object].0;
        t.position + t.orientation * (t.scale * local)
    };
    let mut points = Vec::new();
    for object in 0..2 {
        for (k, axis) in [Vec3::X, Vec3::Y, Vec3::Z].into_iter().enumerate() {
            let p = to_image(vp, world(object, axis * 1.4), size).unwrap();
            points.push((object, k, p));
            assert!(
                axis_colour_near(&run, p, k),
                "object {}, local axis {k}: not its colour near {p}",
                object + 1
            );
        }
    }
    for (k, axis) in [Vec3::X, Vec3::Y, Vec3::Z].into_iter().enumerate() {
        let beyond = to_image(vp, world(0, axis * 1.8), size).unwrap();
        assert!(
            !axis_colour_near(&run, beyond, k),
            "local axis {k} longer than 1.5"
        );
    }
    run.script("key l");
    assert!(!run.exercise().scene.show_local_axes);
    for (object, k, p) in points {
        assert!(
            !axis_colour_near(&run, p, k),
            "object {}, local axis {k} still drawn near {p}",
            object + 1
        );
    }
    check_picture(&run).unwrap();
    assert_eq!(run.gl_errors(), 0);
}

/// Key H: every object switches to the robot head (one mesh for all, thousands of triangles) and
/// the wires lie exactly on the CPU projection of the head's edges; H again brings the cube back.
#[test]
fn key_h_draws_the_robot_head_for_every_object() {
    let Some(mut run) = testing::run::<Vjezba5a>(Some(SIZE), "key h") else {
        return;
    };
    let scene = &run.exercise().scene;
    assert!(scene.showing_head());
    let head = scene.renderer.objects[0].mesh;
    assert!(
        scene.renderer.objects.iter().all(|o| o.mesh == head),
        "every object uses the head"
    );
    assert!(scene.renderer.mesh(head).triangle_count() > 1000);
    check_picture(&run).unwrap();
    run.script("key h");
    let scene = &run.exercise().scene;
    assert!(!scene.showing_head());
    assert!(scene
        .renderer
        .objects
        .iter()
        .all(|o| scene.renderer.mesh(o.mesh).positions().len() == 8));
    check_picture(&run).unwrap();
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn head_and_axes_on_keys() {
    let Some(mut run) = testing::run::<Vjezba5a>(Some(SIZE), "key x") else {
        return;
    };
    let size = run.image.dimensions();
    let (view, projection) = run.exercise().view_projection(size);
    let picture = Picture::new(size.0, size.1, run.image.as_raw());
    // The x axis is red where (2, 0, 0) projects (outside the cube's wires).
    let p = to_image(projection * view, Vec3::new(2.0, 0.0, 0.0), size).unwrap();
    assert!(wire_near(&picture, p, 1, rgb8(CLEAR)));
    let (x, y) = (p.x as u32, p.y as u32);
    let red = (-1..=1)
        .flat_map(|d| [(x as i32 + d, y as i32), (x as i32, y as i32 + d)])
        .any(|(x, y)| {
            let c = run.pixel(x as u32, y as u32);
            c[0] > 150 && c[1] < 60 && c[2] < 60
        });
    assert!(red, "no red x axis near {p}");

    run.script("key h");
    assert!(run.exercise().scene.showing_head());
    assert!(run.exercise().scene.mesh().triangle_count() > 1000);
    run.script("key h");
    assert_eq!(run.exercise().scene.mesh().positions().len(), 8);
    assert_eq!(run.gl_errors(), 0);
}

/// The golden comparison sees a thin line: the global x axis beyond the local axes (x from 1.6
/// to 2.5), erased from the golden picture, fails it; the picture shifted by a pixel or with
/// noise passes.
#[test]
fn golden_comparison_sees_the_x_axis() {
    let Some(run) = testing::run::<Vjezba5a>(Some((900, 600)), "key x; key l") else {
        return;
    };
    let size = (900, 600);
    let (view, projection) = run.exercise().view_projection(size);
    let end = |x: f32| to_image(projection * view, Vec3::new(x, 0.0, 0.0), size).unwrap();
    let axis = [end(1.6), end(2.5)];
    let golden = testing::read_golden("vjezba5a");
    testing::assert_comparison_sees(&golden, Tolerance::default(), |x, y, p| {
        let centre = irg_core::glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
        vjezba5a::check::segment_distance(centre, axis) < 1.5 && p[0] > 120 && p[1] < 90
    });
}

#[test]
fn golden_images() {
    for (name, script) in [("vjezba5a", "key x; key l"), ("vjezba5a-head", "key h")] {
        let Some(run) = testing::run::<Vjezba5a>(Some((900, 600)), script) else {
            return;
        };
        assert_golden(name, &run.image, Tolerance::default());
        assert_eq!(run.gl_errors(), 0);
    }
}
