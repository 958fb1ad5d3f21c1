//! vjezba5a on an offscreen context: the picture of figure 5.2c, the steering of chapter 5.2.3 and
//! the extras.

use irg_core::glam::{Quat, Vec3};
use irg_core::scene::{Camera, Transform};
use irg_core::testing::{self, assert_golden, rgb8, Tolerance};
use vjezba5a::check::{compare_wires, scene_segments, to_image, wire_near, Picture};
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

/// A wrong matrix order or a transposed matrix moves the wires off the CPU's edges.
#[test]
fn the_check_fails_for_a_wrong_camera() {
    let Some(mut run) = testing::run::<Vjezba5a>(Some(SIZE), "") else {
        return;
    };
    run.run.exercise_mut().scene.camera =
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
    check_picture(&run).unwrap();

    run.script("key 0; down s; frames 10; up s");
    assert_ne!(run.exercise().scene.camera, Camera::default());
    run.script("key r");
    assert_eq!(run.exercise().scene.camera, Camera::default());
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
