//! vjezba7 on an offscreen context: points added from scripted camera positions, the three colours
//! of figure 7.1a, the flight of figure 7.1b at constant speed, the extras and the bad inputs.

use image::RgbaImage;
use irg_core::geometry::{bezier_bernstein, bezier_tangent, interpolating_cubic_control};
use irg_core::glam::{Quat, Vec3};
use irg_core::scene::{Curve, CurveKind};
use irg_core::testing::{self, assert_golden, near, rgb8, Tolerance};
use vjezba7::{LookMode, Vjezba7, APPROXIMATING, INTERPOLATING, POLYGON};

const SIZE: (u32, u32) = (900, 600);

/// Four points from four camera positions (moved with w/a/s/d/q, turned with the mouse), then the
/// camera turns and backs off to see them all.
const FOUR_POINTS: &str = "key p; down w; frames 45; up w; down a; frames 45; up a; \
    key tab; mouse 60 0; key p; down w; frames 45; up w; down d; frames 90; up d; mouse -40 30; \
    key p; down q; frames 45; up q; down s; frames 60; up s; down d; frames 30; up d; \
    mouse 0 -30; key p; mouse -140 -90; down s; frames 150; up s";

fn count(image: &RgbaImage, color: [f32; 3]) -> usize {
    image.pixels().filter(|p| near(p.0, rgb8(color), 6)).count()
}

/// Positions of the pixels of one colour.
fn pixels_of(image: &RgbaImage, color: [f32; 3]) -> Vec<(i64, i64)> {
    image
        .enumerate_pixels()
        .filter(|(_, _, p)| near(p.0, rgb8(color), 6))
        .map(|(x, y, _)| (i64::from(x), i64::from(y)))
        .collect()
}

/// Length-parameterised point of the last four points' interpolating cubic, computed here apart
/// from the exercise: a fine polyline walked until `distance`.
fn point_along(points: &[Vec3], distance: f32) -> Vec3 {
    let n = points.len();
    let control =
        interpolating_cubic_control([points[n - 4], points[n - 3], points[n - 2], points[n - 1]])
            .unwrap();
    let steps = 20_000;
    let mut walked = 0.0;
    let mut prev = control[0];
    for i in 1..=steps {
        let p = bezier_bernstein(&control, i as f32 / steps as f32).unwrap();
        let step = p.distance(prev);
        if walked + step >= distance {
            return prev.lerp(p, (distance - walked) / step);
        }
        walked += step;
        prev = p;
    }
    prev
}

#[test]
fn scripted_points_draw_polygon_and_both_curves() {
    let Some(run) = testing::run::<Vjezba7>(Some(SIZE), FOUR_POINTS) else {
        return;
    };
    let ex = run.exercise();
    assert_eq!(ex.points().len(), 4);
    assert_eq!(ex.orientations().len(), 4);
    assert_eq!(
        ex.points()[0],
        Vec3::new(3.0, 4.0, 1.0),
        "the first point is the start camera"
    );
    for (i, a) in ex.points().iter().enumerate() {
        for b in &ex.points()[i + 1..] {
            assert!(
                a.distance(*b) > 0.5,
                "points from different camera positions"
            );
        }
    }
    assert!(ex.approximating.error().is_none() && ex.interpolating.error().is_none());
    assert_eq!(ex.approximating.vertices().len(), vjezba7::DEFAULT_SAMPLES);
    assert!(
        ex.last_message.as_deref().unwrap().starts_with("point 4"),
        "{:?}",
        ex.last_message
    );
    let (black, purple, cyan) = (
        count(&run.image, POLYGON),
        count(&run.image, APPROXIMATING),
        count(&run.image, INTERPOLATING),
    );
    assert!(
        black > 300 && purple > 200 && cyan > 300,
        "black {black}, purple {purple}, cyan {cyan}"
    );
    // The axes are there too.
    assert!(count(&run.image, [1.0, 0.0, 0.0]) > 50 && count(&run.image, [0.0, 1.0, 0.0]) > 50);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn curves_upload_only_when_the_points_change() {
    let Some(mut run) = testing::run::<Vjezba7>(Some(SIZE), FOUR_POINTS) else {
        return;
    };
    // One upload at creation and one per added point.
    let uploads = run.exercise().approximating.uploads();
    assert_eq!(uploads, 5);
    run.script("frames 30; down w; frames 10; up w");
    assert_eq!(run.exercise().approximating.uploads(), uploads);
    run.script("key space; frames 30");
    assert_eq!(
        run.exercise().interpolating.uploads(),
        uploads,
        "flying re-sends nothing"
    );
    run.script("key space; key plus");
    assert_eq!(run.exercise().approximating.uploads(), uploads + 1);
    assert_eq!(
        run.exercise().approximating.vertices().len(),
        2 * vjezba7::DEFAULT_SAMPLES
    );

    // The same on a curve of its own.
    let gl = run.run.ctx().gl_rc().clone();
    let mut curve = Curve::new(&gl, CurveKind::Approximating, 4, Vec3::ONE).unwrap();
    assert_eq!(curve.uploads(), 1);
    let pts = [Vec3::ZERO, Vec3::X, Vec3::Y];
    assert!(curve.set_points(&pts).is_ok());
    assert_eq!((curve.uploads(), curve.vertices().len()), (2, 4));
    assert!(curve.set_points(&pts).is_ok());
    curve.set_samples(4);
    curve.set_color(Vec3::ONE);
    curve.set_kind(CurveKind::Approximating);
    assert_eq!(curve.uploads(), 2, "nothing changed, nothing sent");
    curve.set_samples(9);
    assert_eq!((curve.uploads(), curve.vertices().len()), (3, 9));
    // A NaN point: an error, no vertices, and the same NaN again is no change.
    let bad = [Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 0.0)];
    assert!(curve.set_points(&bad).is_err());
    assert!(curve.set_points(&bad).is_err());
    assert_eq!((curve.uploads(), curve.vertices().len()), (4, 0));
    assert_eq!(curve.point(0.5), None);
    drop(curve);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn flight_follows_the_curve_at_constant_speed() {
    // 59 frames here and the one that `run` renders after the script: 60 frames of 1/60 s.
    let script = format!("{FOUR_POINTS}; key space; frames 59");
    let Some(mut run) = testing::run::<Vjezba7>(Some(SIZE), &script) else {
        return;
    };
    let ex = run.exercise();
    let length = ex.interpolating.arc_length().length();
    assert!(length > 2.0, "{length}");
    let flown = ex.flight.unwrap();
    assert!(
        (flown - ex.speed).abs() < 1e-4,
        "1 s at {} units/s flew {flown}",
        ex.speed
    );
    let expected = point_along(ex.points(), flown);
    let eye = ex.camera.transform.position;
    assert!(eye.distance(expected) < 5e-3, "eye {eye}, curve {expected}");
    // It looks at the origin.
    assert!(ex.camera.transform.forward().dot(-eye.normalize()) > 0.9999);

    // Equal distances in equal times: the chord of 1/6 s is 1/6 of the speed (a short chord is
    // almost the arc).
    let mut previous = eye;
    let mut chords = Vec::new();
    for _ in 0..6 {
        run.script("frames 9");
        let eye = run.exercise().camera.transform.position;
        chords.push(eye.distance(previous));
        previous = eye;
    }
    let step = run.exercise().speed / 6.0;
    for c in &chords {
        assert!(
            (c - step).abs() < 0.03 * step,
            "chords {chords:?}, expected {step}"
        );
    }
    let ex = run.exercise();
    assert!(
        ex.camera
            .transform
            .position
            .distance(point_along(ex.points(), ex.flight.unwrap()))
            < 5e-3
    );
    let image = run.image.clone();
    assert!(count(&image, INTERPOLATING) > 0 || count(&image, APPROXIMATING) > 0);
    run.script("key space");
    assert_eq!(run.exercise().flight, None);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn flight_looks_along_the_tangent_or_slerps_the_stored_orientations() {
    let script = format!("{FOUR_POINTS}; key l; key space; frames 40");
    let Some(mut run) = testing::run::<Vjezba7>(Some(SIZE), &script) else {
        return;
    };
    let ex = run.exercise();
    assert_eq!(ex.look, LookMode::Tangent);
    let t = ex.interpolating.arc_length().t_at(ex.flight.unwrap());
    let tangent = bezier_tangent(ex.interpolating.control(), t)
        .unwrap()
        .normalize();
    assert!(ex.camera.transform.forward().dot(tangent) > 0.9999);

    // SLERP: at the start the eye has the first stored orientation of the last four points, and
    // later one on the great arc between two neighbouring stored ones.
    run.script("key space; key l; key space");
    let ex = run.exercise();
    assert_eq!(ex.look, LookMode::Slerp);
    let q = ex.orientations().to_vec();
    let angle = |a: Quat, b: Quat| a.angle_between(b);
    assert!(angle(ex.camera.transform.orientation, q[0]) < 0.02);
    assert!(
        angle(q[0], q[1]) > 0.1,
        "the script turns the camera between points"
    );
    run.script("frames 30");
    let ex = run.exercise();
    let now = ex.camera.transform.orientation;
    let t = ex.interpolating.arc_length().t_at(ex.flight.unwrap());
    let i = ((t * 3.0) as usize).min(2);
    let (a, b) = (q[i], q[i + 1]);
    assert!(
        (angle(a, now) + angle(now, b) - angle(a, b)).abs() < 1e-3,
        "t {t}: not between stored {i} and {}",
        i + 1
    );
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn too_few_coincident_and_bad_points_give_messages() {
    let Some(mut run) = testing::run::<Vjezba7>(Some(SIZE), "key p") else {
        return;
    };
    let message = run.exercise().last_message.clone().unwrap();
    assert!(
        message.contains("at least 4 points, there are 1"),
        "{message}"
    );
    assert!(run.exercise().approximating.error().is_some());
    assert_eq!(count(&run.image, APPROXIMATING), 0);
    run.script("key space");
    assert!(run
        .exercise()
        .last_message
        .as_deref()
        .unwrap()
        .starts_with("cannot fly"));
    assert_eq!(run.exercise().flight, None);

    // Four points without moving the camera.
    run.script("key p; key p; key p");
    let ex = run.exercise();
    assert!(
        ex.last_message.as_deref().unwrap().contains("coincide"),
        "{:?}",
        ex.last_message
    );
    assert!(ex.interpolating.vertices().is_empty() && ex.approximating.vertices().is_empty());
    run.script("key space; frames 5");
    assert_eq!(run.exercise().flight, None);
    assert_eq!(count(&run.image, INTERPOLATING), 0);

    // A NaN point (no camera makes one, a student's code might): a message, no NaN vertices.
    run.run
        .exercise_mut()
        .add_point(Vec3::new(f32::NAN, 1.0, 0.0), Quat::IDENTITY);
    run.script("frames 1");
    let ex = run.exercise();
    assert!(
        ex.last_message.as_deref().unwrap().contains("NaN"),
        "{:?}",
        ex.last_message
    );
    assert!(ex.approximating.vertices().is_empty() && ex.interpolating.vertices().is_empty());

    // Eighty points through which one polynomial should pass: the system is singular in f64.
    run.script("key c");
    for i in 0..80 {
        run.run.exercise_mut().add_point(
            Vec3::new(i as f32 * 0.05, (i % 3) as f32 * 0.1, 0.0),
            Quat::IDENTITY,
        );
    }
    run.script("key n");
    let ex = run.exercise();
    assert!(
        ex.last_message.as_deref().unwrap().contains("singular"),
        "{:?}",
        ex.last_message
    );
    assert!(ex.interpolating.vertices().is_empty());
    assert!(ex.approximating.vertices().iter().all(|v| v.is_finite()));
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn geometry_shader_draws_the_same_cubics() {
    let Some(mut run) = testing::run::<Vjezba7>(Some(SIZE), FOUR_POINTS) else {
        return;
    };
    let cpu = run.image.clone();
    run.script("key g");
    assert!(run.exercise().geometry_shader);
    let gpu = run.image.clone();
    for color in [INTERPOLATING, APPROXIMATING] {
        let (a, b) = (pixels_of(&cpu, color), pixels_of(&gpu, color));
        let ratio = b.len() as f64 / a.len() as f64;
        assert!(
            (0.9..1.1).contains(&ratio),
            "{color:?}: cpu {} gpu {}",
            a.len(),
            b.len()
        );
        let close = b
            .iter()
            .filter(|(x, y)| {
                a.iter()
                    .any(|(u, v)| (x - u).abs() <= 2 && (y - v).abs() <= 2)
            })
            .count();
        assert!(
            close as f64 > 0.97 * b.len() as f64,
            "{color:?}: {close} of {} near the CPU curve",
            b.len()
        );
    }
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn n_point_curve_passes_through_every_point() {
    let script =
        format!("{FOUR_POINTS}; down a; frames 60; up a; key p; down s; frames 60; up s; key n");
    let Some(run) = testing::run::<Vjezba7>(Some(SIZE), &script) else {
        return;
    };
    let ex = run.exercise();
    assert_eq!(ex.interpolating.kind(), CurveKind::InterpolatingN);
    assert_eq!(ex.points().len(), 5);
    for (k, p) in ex.points().iter().enumerate() {
        let on = ex.interpolating.point(k as f32 / 4.0).unwrap();
        assert!(on.distance(*p) < 1e-3, "point {k}: {on} vs {p}");
    }
    assert!(count(&run.image, INTERPOLATING) > 300);
    assert_eq!(run.gl_errors(), 0);
}

/// The golden comparison sees the interpolating curve: erased from the golden picture, it fails
/// the comparison; a one-pixel shift or noise passes.
#[test]
fn golden_comparison_sees_the_curve() {
    let golden = image::open(testing::golden_dir().join("vjezba7.png"))
        .unwrap()
        .to_rgba8();
    testing::assert_comparison_sees(&golden, Tolerance::default(), |_, _, p| {
        near(p, rgb8(INTERPOLATING), 6)
    });
}

#[test]
fn golden_images() {
    let flight = format!("{FOUR_POINTS}; key space; frames 90");
    for (name, script) in [
        ("vjezba7", FOUR_POINTS),
        ("vjezba7-flight", flight.as_str()),
    ] {
        let Some(run) = testing::run::<Vjezba7>(Some(SIZE), script) else {
            return;
        };
        assert_golden(name, &run.image, Tolerance::default());
    }
}
