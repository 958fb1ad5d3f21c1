//! vjezba7 on an offscreen context: points added from scripted camera positions, the three colours
//! of figure 7.1a, the flight of figure 7.1b at constant speed, the extras and the bad inputs.

use image::RgbaImage;
use irg_core::glam::{Mat4, Quat, Vec2, Vec3};
use irg_core::scene::Camera;
use irg_core::testing::{self, assert_golden, is_named, near, rgb8, Named, TestRun, Tolerance};
use vjezba5a::check::{in_local_frame, segment_distance, to_image, MANUAL_KEY_AXES};
use vjezba7::bezier::bezier_tangent;
use vjezba7::{
    Curve, CurveKind, LookMode, Vjezba7, APPROXIMATING, GS_MAX_POINTS, INTERPOLATING, POLYGON,
};

const SIZE: (u32, u32) = (900, 600);

/// Four points from four camera positions (moved with w/a/s/d/q, turned with the mouse), then the
/// camera turns and backs off to see them all.
const FOUR_POINTS: &str = "key p; down w; frames 45; up w; down a; frames 45; up a; \
    key tab; mouse 60 0; key p; down w; frames 45; up w; down d; frames 90; up d; mouse -40 30; \
    key p; down q; frames 45; up q; down s; frames 60; up s; down d; frames 30; up d; \
    mouse 0 -30; key p; mouse -140 -90; down s; frames 150; up s";

/// The last line the exercise said.
fn last_said(run: &TestRun<Vjezba7>) -> &str {
    run.console().last().map_or("", String::as_str)
}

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

/// The cubic through four points met at t = 0, 1/3, 2/3, 1, by Lagrange's formula: the same
/// polynomial as the interpolating Bezier cubic (there is only one), computed without Bezier
/// control points, `B^-1` or anything of the exercise.
fn lagrange_cubic(p: [Vec3; 4], t: f32) -> Vec3 {
    let nodes = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];
    (0..4)
        .map(|k| {
            let weight: f32 = (0..4)
                .filter(|&j| j != k)
                .map(|j| (t - nodes[j]) / (nodes[k] - nodes[j]))
                .product();
            p[k] * weight
        })
        .sum()
}

/// The last four points, for [`lagrange_cubic`].
fn last_four(points: &[Vec3]) -> [Vec3; 4] {
    let n = points.len();
    [points[n - 4], points[n - 3], points[n - 2], points[n - 1]]
}

/// The approximating Bezier curve of `points` at `t` by de Casteljau's repeated linear
/// interpolation (the exercise uses Bernstein polynomials).
fn de_casteljau(points: &[Vec3], t: f32) -> Vec3 {
    let mut p = points.to_vec();
    while p.len() > 1 {
        p = p.windows(2).map(|w| w[0].lerp(w[1], t)).collect();
    }
    p[0]
}

/// `(t, point)` at arc length `distance` along the last four points' interpolating cubic,
/// computed here apart from the exercise: a fine polyline of [`lagrange_cubic`] walked until
/// `distance`.
fn walk_along(points: &[Vec3], distance: f32) -> (f32, Vec3) {
    let four = last_four(points);
    let steps = 20_000;
    let mut walked = 0.0;
    let mut prev = four[0];
    for i in 1..=steps {
        let p = lagrange_cubic(four, i as f32 / steps as f32);
        let step = p.distance(prev);
        if walked + step >= distance {
            let f = (distance - walked) / step;
            return ((i as f32 - 1.0 + f) / steps as f32, prev.lerp(p, f));
        }
        walked += step;
        prev = p;
    }
    (1.0, prev)
}

/// Length-parameterised point of the last four points' interpolating cubic (see [`walk_along`]).
fn point_along(points: &[Vec3], distance: f32) -> Vec3 {
    walk_along(points, distance).1
}

/// Length of the last four points' interpolating cubic, by the same fine polyline.
fn length_of_cubic(points: &[Vec3]) -> f32 {
    let four = last_four(points);
    let steps = 20_000;
    (1..=steps)
        .map(|i| {
            let (a, b) = ((i - 1) as f32 / steps as f32, i as f32 / steps as f32);
            lagrange_cubic(four, a).distance(lagrange_cubic(four, b))
        })
        .sum()
}

/// The camera's projection times view, built here from its pose: the inverse of its placement
/// (rotation, then translation) and the ±0.5 view volume at near 1 of lab 5, its width following
/// the aspect ratio.
fn camera_vp(camera: &Camera, size: (u32, u32)) -> Mat4 {
    let t = camera.transform;
    let view = Mat4::from_rotation_translation(t.orientation, t.position).inverse();
    let aspect = size.0 as f32 / size.1 as f32;
    Mat4::frustum_rh_gl(-0.5 * aspect, 0.5 * aspect, -0.5, 0.5, 1.0, 100.0) * view
}

/// The curve `f` over t in [0, 1] as 400 projected segments (those with an end behind the eye
/// left out).
fn projected_polyline(f: impl Fn(f32) -> Vec3, vp: Mat4, size: (u32, u32)) -> Vec<[Vec2; 2]> {
    let steps = 400;
    let points: Vec<Option<Vec2>> = (0..=steps)
        .map(|i| to_image(vp, f(i as f32 / steps as f32), size))
        .collect();
    points
        .windows(2)
        .filter_map(|w| Some([w[0]?, w[1]?]))
        .collect()
}

/// For the pixels of `color`: the fraction within 2 px of the projected CPU polyline, and the
/// fraction of points along the polyline (every ~2 px, inside the image) with such a pixel
/// within 2 px; and how many pixels of that colour there are.
fn curve_fit(image: &RgbaImage, color: [f32; 3], polyline: &[[Vec2; 2]]) -> (f64, f64, usize) {
    let pixels = pixels_of(image, color);
    let near_curve = pixels
        .iter()
        .filter(|(x, y)| {
            let c = Vec2::new(*x as f32 + 0.5, *y as f32 + 0.5);
            polyline.iter().any(|s| segment_distance(c, *s) <= 2.0)
        })
        .count();
    let (w, h) = (image.width() as f32, image.height() as f32);
    let samples: Vec<Vec2> = polyline
        .iter()
        .flat_map(|[a, b]| {
            let n = (a.distance(*b) / 2.0).ceil().max(1.0) as usize;
            (0..n).map(move |k| a.lerp(*b, k as f32 / n as f32))
        })
        .filter(|p| p.x >= 3.0 && p.y >= 3.0 && p.x < w - 3.0 && p.y < h - 3.0)
        .collect();
    let covered = samples
        .iter()
        .filter(|p| {
            let (cx, cy) = (p.x.floor() as i64, p.y.floor() as i64);
            pixels
                .iter()
                .any(|(x, y)| (x - cx).abs() <= 2 && (y - cy).abs() <= 2)
        })
        .count();
    (
        near_curve as f64 / pixels.len().max(1) as f64,
        covered as f64 / samples.len().max(1) as f64,
        pixels.len(),
    )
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
        last_said(&run).starts_with("point 4"),
        "{:?}",
        last_said(&run)
    );
    let (black, purple, blue) = (
        count(&run.image, POLYGON),
        count(&run.image, APPROXIMATING),
        count(&run.image, INTERPOLATING),
    );
    assert!(
        black > 300 && purple > 200 && blue > 300,
        "black {black}, purple {purple}, blue {blue}"
    );
    // The colours figure 7.1a names, by hue: the approximating curve purple ("purpurna"), the
    // interpolating one blue ("modra", as lab 1's lines).
    for (color, name) in [(APPROXIMATING, Named::Purple), (INTERPOLATING, Named::Blue)] {
        let pixels = pixels_of(&run.image, color);
        assert!(
            pixels
                .iter()
                .all(|&(x, y)| is_named(run.pixel(x as u32, y as u32), name)),
            "{color:?} is not {name:?}"
        );
    }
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
    let gl = run.ctx().gl_rc().clone();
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
    let message = last_said(&run);
    assert!(
        message.contains("at least 4 points, there are 1"),
        "{message}"
    );
    assert!(run.exercise().approximating.error().is_some());
    assert_eq!(count(&run.image, APPROXIMATING), 0);
    run.script("key space");
    assert!(last_said(&run).starts_with("cannot fly"));
    assert_eq!(run.exercise().flight, None);

    // Four points without moving the camera.
    run.script("key p; key p; key p");
    let ex = run.exercise();
    assert!(
        last_said(&run).contains("coincide"),
        "{:?}",
        last_said(&run)
    );
    assert!(ex.interpolating.vertices().is_empty() && ex.approximating.vertices().is_empty());
    run.script("key space; frames 5");
    assert_eq!(run.exercise().flight, None);
    assert_eq!(count(&run.image, INTERPOLATING), 0);

    // A NaN point (no camera makes one, a student's code might): a message, no NaN vertices.
    let (ex, ctx) = run.exercise_and_ctx();
    ex.add_point(ctx, Vec3::new(f32::NAN, 1.0, 0.0), Quat::IDENTITY);
    run.script("frames 1");
    let ex = run.exercise();
    assert!(last_said(&run).contains("NaN"), "{:?}", last_said(&run));
    assert!(ex.approximating.vertices().is_empty() && ex.interpolating.vertices().is_empty());

    // Eighty points through which one polynomial should pass: the system is singular in f64.
    run.script("key c");
    for i in 0..80 {
        let (ex, ctx) = run.exercise_and_ctx();
        ex.add_point(
            ctx,
            Vec3::new(i as f32 * 0.05, (i % 3) as f32 * 0.1, 0.0),
            Quat::IDENTITY,
        );
    }
    run.script("key n");
    let ex = run.exercise();
    assert!(
        last_said(&run).contains("singular"),
        "{:?}",
        last_said(&run)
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

/// Extra 3, "limited in the number of points by the input primitive": with G, for 2 to 7 points
/// (the test's own, seen from a camera it places), the geometry shader draws the approximating
/// curve of up to six points (triangles_adjacency's six vertices) and the interpolating cubic of
/// the last four from four points on: the CPU's curve is not drawn (`Curve::draws`), and the
/// pixels lie on de Casteljau's curve of all points and Lagrange's cubic through the last four.
/// With seven points the CPU draws the approximating curve, and the console says so.
#[test]
fn geometry_shader_draws_as_many_points_as_its_primitive_holds() {
    let size = (480, 320);
    let Some(mut run) = testing::run::<Vjezba7>(Some(size), "key g") else {
        return;
    };
    assert!(run.exercise().geometry_shader);
    let all = [
        Vec3::new(-1.6, -0.8, 0.2),
        Vec3::new(-1.0, 1.0, -0.3),
        Vec3::new(-0.3, -0.7, 0.4),
        Vec3::new(0.3, 0.9, 0.0),
        Vec3::new(0.9, -1.0, -0.4),
        Vec3::new(1.4, 0.5, 0.3),
        Vec3::new(1.8, -0.3, 0.0),
    ]
    .map(|p| p * 1.5);
    assert_eq!(GS_MAX_POINTS, 6);
    for n in 2..=7 {
        let (ex, ctx) = run.exercise_and_ctx();
        ex.clear_points(ctx);
        ex.camera = Camera::looking_at(Vec3::new(0.3, 0.4, 6.0), Vec3::ZERO, Vec3::Y);
        for &p in &all[..n] {
            ex.add_point(ctx, p, Quat::IDENTITY);
        }
        let (cpu_approximating, cpu_interpolating) = (
            run.exercise().approximating.draws(),
            run.exercise().interpolating.draws(),
        );
        run.frame();
        let ex = run.exercise();
        let points = &all[..n];
        assert_eq!(
            ex.approximating.draws() > cpu_approximating,
            n > 6,
            "{n} points: the CPU draws the approximating curve only beyond six"
        );
        if n >= 4 {
            assert_eq!(
                ex.interpolating.draws(),
                cpu_interpolating,
                "{n} points: the CPU draws the cubic"
            );
        }
        let vp = camera_vp(&ex.camera, size);
        let (near, covered, pixels) = curve_fit(
            &run.image,
            APPROXIMATING,
            &projected_polyline(|t| de_casteljau(points, t), vp, size),
        );
        // Two points: the curve is the control polygon's one segment, which is drawn first and
        // hides most of it at equal depth; what shows still lies on it.
        let (least, along) = if n == 2 { (5, 0.0) } else { (100, 0.9) };
        assert!(
            pixels > least && near >= 0.97 && covered >= along,
            "{n} points, approximating: {pixels} pixels, {near:.3} near, {covered:.3} covered"
        );
        if n >= 4 {
            let four = last_four(points);
            let (near, covered, pixels) = curve_fit(
                &run.image,
                INTERPOLATING,
                &projected_polyline(|t| lagrange_cubic(four, t), vp, size),
            );
            assert!(
                pixels > 100 && near >= 0.97 && covered >= 0.9,
                "{n} points, interpolating: {pixels} pixels, {near:.3} near, {covered:.3} covered"
            );
        } else {
            assert_eq!(count(&run.image, INTERPOLATING), 0, "{n} points");
        }
        assert_eq!(
            run.said("the approximating curve of 7 points is drawn on the CPU"),
            n == 7,
            "{n} points: {:?}",
            run.console()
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
    // Holding a run takes the GL lock, so `golden_images` cannot be rewriting the file (under
    // `cargo xtask bless`) while it is read.
    let Some(_lock) = testing::run::<Vjezba7>(Some((16, 16)), "") else {
        return;
    };
    let golden = testing::read_golden("vjezba7");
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

/// Figure 7.1a where the CPU puts it: the purple pixels lie on the approximating Bezier curve of
/// all four points (de Casteljau here) and the blue ones on the cubic through them (Lagrange
/// here), both projected with the camera's matrices built here: at least 97 % of each colour's
/// pixels within 2 px of its projected polyline, and the polyline drawn along at least 90 %.
#[test]
fn curves_are_drawn_where_the_cpu_projects_them() {
    let Some(run) = testing::run::<Vjezba7>(Some(SIZE), FOUR_POINTS) else {
        return;
    };
    let ex = run.exercise();
    let points = ex.points().to_vec();
    let vp = camera_vp(&ex.camera, SIZE);
    let four = last_four(&points);
    for (name, color, polyline) in [
        (
            "approximating (purple)",
            APPROXIMATING,
            projected_polyline(|t| de_casteljau(&points, t), vp, SIZE),
        ),
        (
            "interpolating (blue)",
            INTERPOLATING,
            projected_polyline(|t| lagrange_cubic(four, t), vp, SIZE),
        ),
    ] {
        let (near, covered, count) = curve_fit(&run.image, color, &polyline);
        assert!(count > 200, "{name}: only {count} pixels");
        assert!(
            near >= 0.97,
            "{name}: {:.1} % of {count} pixels near the CPU curve",
            near * 100.0
        );
        assert!(
            covered >= 0.9,
            "{name}: the CPU curve is drawn along {:.1} %",
            covered * 100.0
        );
    }
    assert_eq!(run.gl_errors(), 0);
}

/// P appends exactly the camera's position and orientation, each time, and keeps the earlier
/// points; during the flight it adds nothing and says why.
#[test]
fn key_p_appends_the_cameras_pose() {
    let Some(mut run) = testing::run::<Vjezba7>(Some(SIZE), "") else {
        return;
    };
    let moves = [
        "",
        "down w; frames 20; up w",
        "key tab; mouse 50 -20; down d; frames 15; up d",
        "down q; frames 10; up q; mouse -30 10",
        "down s; frames 25; up s; mouse 0 -15",
    ];
    for (k, step) in moves.iter().enumerate() {
        run.script(step);
        let camera = run.exercise().camera.transform;
        let (points, orientations) = (
            run.exercise().points().to_vec(),
            run.exercise().orientations().to_vec(),
        );
        assert_eq!(points.len(), k);
        run.script("key p");
        let ex = run.exercise();
        assert_eq!(ex.points().len(), k + 1);
        assert_eq!(&ex.points()[..k], &points[..], "earlier points kept");
        assert_eq!(&ex.orientations()[..k], &orientations[..]);
        assert_eq!(ex.points()[k], camera.position, "point {}", k + 1);
        assert_eq!(ex.orientations()[k], camera.orientation, "point {}", k + 1);
    }
    assert!(last_said(&run).starts_with("point 5"));
    run.script("key space; frames 10; key p");
    let ex = run.exercise();
    assert!(ex.flight.is_some());
    assert_eq!(ex.points().len(), 5, "P during the flight adds nothing");
    assert!(last_said(&run).starts_with("stop the flight"));
    assert_eq!(run.gl_errors(), 0);
}

/// Backspace removes the newest point only (the rest and their orientations stay, the curves are
/// rebuilt from them: the purple curve of three points is drawn where the CPU puts it, the cubic
/// says it needs four); C removes all, and no curve, polygon or marker is drawn.
#[test]
fn backspace_removes_the_last_point_and_c_all() {
    let script = format!("{FOUR_POINTS}; down a; frames 30; up a; key p");
    let Some(mut run) = testing::run::<Vjezba7>(Some(SIZE), &script) else {
        return;
    };
    let points = run.exercise().points().to_vec();
    let orientations = run.exercise().orientations().to_vec();
    assert_eq!(points.len(), 5);
    run.script("key backspace");
    let ex = run.exercise();
    assert_eq!(ex.points(), &points[..4]);
    assert_eq!(ex.orientations(), &orientations[..4]);
    assert_eq!(last_said(&run), "removed the last point, 4 left");
    assert_eq!(ex.interpolating.control().len(), 4);
    assert!(ex
        .interpolating
        .point(1.0 / 3.0)
        .unwrap()
        .abs_diff_eq(points[1], 1e-4));

    run.script("key backspace");
    let ex = run.exercise();
    assert_eq!(ex.points(), &points[..3]);
    assert_eq!(ex.orientations(), &orientations[..3]);
    let message = last_said(&run);
    assert!(
        message.contains("at least 4 points, there are 3"),
        "{message}"
    );
    assert!(ex.interpolating.vertices().is_empty());
    assert_eq!(count(&run.image, INTERPOLATING), 0);
    let three = points[..3].to_vec();
    let polyline = projected_polyline(
        |t| de_casteljau(&three, t),
        camera_vp(&ex.camera, SIZE),
        SIZE,
    );
    let (near, covered, n) = curve_fit(&run.image, APPROXIMATING, &polyline);
    assert!(
        n > 100 && near >= 0.97 && covered >= 0.9,
        "purple curve of three points: {n} pixels, {near} near, {covered} covered"
    );

    run.script("key c");
    let ex = run.exercise();
    assert!(ex.points().is_empty() && ex.orientations().is_empty());
    // The last message is the curves' complaint; "all points removed" came before it.
    assert!(ex.approximating.vertices().is_empty() && ex.interpolating.vertices().is_empty());
    for color in [APPROXIMATING, INTERPOLATING, POLYGON] {
        assert_eq!(count(&run.image, color), 0, "{color:?} still drawn");
    }
    // Backspace with nothing left does nothing.
    run.script("key backspace");
    assert!(run.exercise().points().is_empty());
    assert_eq!(run.gl_errors(), 0);
}

/// Plus doubles and Minus halves the samples of both curves, within 2..256: the vertex counts
/// follow, and the vertices are the curves at uniform t (at the manual's 4 the cubic's vertices
/// are the four points themselves).
#[test]
fn plus_and_minus_change_the_samples_of_both_curves_within_2_to_256() {
    let Some(mut run) = testing::run::<Vjezba7>(Some(SIZE), FOUR_POINTS) else {
        return;
    };
    let points = run.exercise().points().to_vec();
    let four = last_four(&points);
    let check = |run: &testing::TestRun<Vjezba7>, expected: usize| {
        let ex = run.exercise();
        assert_eq!(ex.approximating.vertices().len(), expected, "approximating");
        assert_eq!(ex.interpolating.vertices().len(), expected, "interpolating");
        for (k, (a, i)) in ex
            .approximating
            .vertices()
            .iter()
            .zip(ex.interpolating.vertices())
            .enumerate()
        {
            let t = k as f32 / (expected - 1) as f32;
            assert!(
                a.distance(de_casteljau(&points, t)) < 1e-4,
                "{expected}: {k}"
            );
            assert!(
                i.distance(lagrange_cubic(four, t)) < 1e-3,
                "{expected}: {k}"
            );
        }
        let message = last_said(run);
        assert!(
            message.starts_with(&format!("{expected} samples per curve")),
            "{message}"
        );
    };
    assert_eq!(run.exercise().approximating.vertices().len(), 64);
    for expected in [128, 256, 256] {
        run.script("key plus");
        check(&run, expected);
    }
    for expected in [128, 64, 32, 16, 8, 4, 2, 2] {
        run.script("key minus");
        check(&run, expected);
    }
    run.script("key plus");
    check(&run, 4);
    for (k, v) in run.exercise().interpolating.vertices().iter().enumerate() {
        assert!(v.distance(four[k]) < 1e-4, "vertex {k} of 4 is point {k}");
    }
    assert_eq!(run.gl_errors(), 0);
}

/// Up flies 1.5 times faster, Down 1.5 times slower, and the flight covers speed · time: 30 frames
/// of 1/60 s at 1.5 units/s are 0.75 units, where the CPU's arc-length walk puts the eye.
#[test]
fn up_and_down_change_the_flight_speed() {
    let Some(mut run) = testing::run::<Vjezba7>(Some(SIZE), FOUR_POINTS) else {
        return;
    };
    let base = vjezba7::DEFAULT_SPEED;
    assert_eq!(run.exercise().speed, base);
    run.script("key up");
    assert!((run.exercise().speed - base * 1.5).abs() < 1e-6);
    run.script("key up");
    assert!((run.exercise().speed - base * 2.25).abs() < 1e-6);
    run.script("key down; key down; key down");
    assert!((run.exercise().speed - base / 1.5).abs() < 1e-6);
    run.script("key up");
    assert!((run.exercise().speed - base).abs() < 1e-6);

    run.script("key up; key space; frames 29");
    let ex = run.exercise();
    let flown = ex.flight.unwrap();
    assert!((flown - 0.75 * base).abs() < 1e-4, "flew {flown}");
    let expected = point_along(ex.points(), 0.75 * base);
    let eye = ex.camera.transform.position;
    assert!(eye.distance(expected) < 5e-3, "eye {eye}, curve {expected}");

    // Slower during the flight: the next 30 frames cover 0.75 / 1.5 / 1.5.
    run.script("key down; key down; frames 29");
    let flown = run.exercise().flight.unwrap();
    assert!(
        (flown - 0.75 * base - 0.5 * base / 1.5).abs() < 1e-4,
        "flew {flown}"
    );
    assert_eq!(run.gl_errors(), 0);
}

/// At the end of the curve the flight starts over: flying length + 0.3 leaves the eye 0.3 along
/// the curve from its start (the length and the point by the CPU's own walk).
#[test]
fn the_flight_starts_over_at_the_end() {
    let Some(mut run) =
        testing::run::<Vjezba7>(Some(SIZE), &format!("{FOUR_POINTS}; key up; key up"))
    else {
        return;
    };
    let speed = run.exercise().speed;
    let length = length_of_cubic(run.exercise().points());
    assert!(
        (run.exercise().interpolating.arc_length().length() - length).abs() < 1e-3,
        "length {length}"
    );
    // `key space` renders one frame, `frames K` K + 1.
    let total = ((length + 0.3) * 60.0 / speed).round() as u32;
    run.script("key space");
    run.script(&format!("frames {}", total - 2));
    let ex = run.exercise();
    let expected = total as f32 * speed / 60.0 - length;
    assert!((expected - 0.3).abs() < speed / 60.0);
    let flown = ex.flight.unwrap();
    assert!(
        (flown - expected).abs() < 2e-3,
        "flew {flown}, expected {expected}"
    );
    let eye = ex.camera.transform.position;
    let on_curve = point_along(ex.points(), expected);
    assert!(eye.distance(on_curve) < 5e-3, "eye {eye}, curve {on_curve}");
    assert!(eye.distance(last_four(ex.points())[0]) < expected + 1e-3);
    assert_eq!(run.gl_errors(), 0);
}

/// L twice: SLERP between the orientations stored with the points. All along the flight the eye's
/// orientation is q[i].slerp(q[i + 1], u), with t found by the CPU's own arc-length walk, i and
/// u its whole and fractional part of 3t (the cubic meets point k at t = k/3); all three pieces
/// are visited.
#[test]
fn slerp_interpolates_the_stored_orientations_piece_by_piece() {
    let script = format!("{FOUR_POINTS}; key l; key l; key up; key space");
    let Some(mut run) = testing::run::<Vjezba7>(Some(SIZE), &script) else {
        return;
    };
    assert_eq!(run.exercise().look, LookMode::Slerp);
    let q = run.exercise().orientations().to_vec();
    let points = run.exercise().points().to_vec();
    let mut pieces = [false; 3];
    let mut previous = 0.0;
    // Enough steps of 7 frames for the whole flight at its speed, and a few more: a flight that
    // stopped or clamped at the end fails below instead of looping for ever.
    let speed = run.exercise().speed;
    let steps = (length_of_cubic(&points) / speed * 60.0 / 7.0) as usize + 5;
    let mut wrapped = false;
    for _ in 0..steps {
        run.script("frames 7");
        let ex = run.exercise();
        let flown = ex.flight.expect("the flight stopped");
        if flown < previous {
            wrapped = true;
            break;
        }
        previous = flown;
        let (t, _) = walk_along(&points, flown);
        let x = t * 3.0;
        let i = (x.floor() as usize).min(2);
        let expected = q[i].slerp(q[i + 1], x - i as f32);
        let now = ex.camera.transform.orientation;
        // The angle of the rotation between them, by asin (acos of the dot product would round
        // to a few 1e-4 near zero).
        let off = 2.0 * (now.conjugate() * expected).xyz().length().min(1.0).asin();
        assert!(
            off < 1e-3,
            "t {t}: {off} rad from the SLERP of stored {i} and {}",
            i + 1
        );
        if x - i as f32 > 0.2 && x - (i as f32) < 0.8 {
            pieces[i] = true;
        }
    }
    assert!(wrapped, "the flight never started over");
    assert_eq!(pieces, [true; 3], "the middle of every piece is checked");
    // A third L goes back to looking at the origin.
    run.script("key l; frames 3");
    let ex = run.exercise();
    assert_eq!(ex.look, LookMode::Origin);
    let eye = ex.camera.transform.position;
    assert!(ex.camera.transform.forward().dot(-eye.normalize()) > 0.9999);
    assert_eq!(run.gl_errors(), 0);
}

/// Whether a pixel of the image differs from the background.
fn is_background(p: [u8; 4]) -> bool {
    near(p, rgb8(vjezba7::BACKGROUND), 6)
}

/// Convex hull (counter-clockwise, in image coordinates) by the monotone chain.
fn hull(mut pts: Vec<Vec2>) -> Vec<Vec2> {
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let mut out: Vec<Vec2> = Vec::new();
    for pass in 0..2 {
        let start = out.len();
        let iter: Box<dyn Iterator<Item = &Vec2>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while out.len() >= start + 2 {
                let (a, b) = (out[out.len() - 2], out[out.len() - 1]);
                if (b - a).perp_dot(p - a) <= 0.0 {
                    out.pop();
                } else {
                    break;
                }
            }
            out.push(p);
        }
        out.pop();
    }
    out
}

/// F: the model filled instead of its wireframe. Inside the cube's silhouette (the hull of its
/// eight projected corners, shrunk to 80 % about its centre so no outline is sampled) almost every
/// pixel is the model's grey when filled, and almost every one is background as a wireframe; F
/// again is the wireframe.
#[test]
fn key_f_fills_the_model() {
    let Some(mut run) = testing::run::<Vjezba7>(Some(SIZE), "") else {
        return;
    };
    assert!(run.exercise().wireframe);
    let vp = camera_vp(&run.exercise().camera, SIZE);
    let corners: Vec<Vec2> = (0..8)
        .map(|i| {
            let c = Vec3::new(
                if i & 1 == 0 { -1.0 } else { 1.0 },
                if i & 2 == 0 { -1.0 } else { 1.0 },
                if i & 4 == 0 { -1.0 } else { 1.0 },
            );
            to_image(vp, c, SIZE).unwrap()
        })
        .collect();
    let outline = hull(corners);
    let centre = outline.iter().copied().sum::<Vec2>() / outline.len() as f32;
    let inside = |p: Vec2| {
        let q = centre + (p - centre) / 0.8;
        (0..outline.len()).all(|k| {
            let (a, b) = (outline[k], outline[(k + 1) % outline.len()]);
            (b - a).perp_dot(q - a) > 0.0
        })
    };
    let samples: Vec<(u32, u32)> = (0..SIZE.1)
        .step_by(4)
        .flat_map(|y| (0..SIZE.0).step_by(4).map(move |x| (x, y)))
        .filter(|&(x, y)| inside(Vec2::new(x as f32 + 0.5, y as f32 + 0.5)))
        .collect();
    assert!(samples.len() > 500, "{} samples", samples.len());
    let grey = |p: [u8; 4]| {
        let m = rgb8(vjezba7::MODEL)[0];
        p[0].abs_diff(p[1]) <= 2 && p[1].abs_diff(p[2]) <= 2 && p[0] <= m && p[0] >= m / 2
    };
    let fraction = |run: &testing::TestRun<Vjezba7>, f: &dyn Fn([u8; 4]) -> bool| {
        samples.iter().filter(|&&(x, y)| f(run.pixel(x, y))).count() as f64 / samples.len() as f64
    };
    let wire_background = fraction(&run, &is_background);
    assert!(
        wire_background > 0.8,
        "wireframe: {wire_background} background"
    );
    run.script("key f");
    assert!(!run.exercise().wireframe);
    let filled = fraction(&run, &grey);
    assert!(filled > 0.97, "filled: {filled} grey");
    run.script("key f");
    assert!(run.exercise().wireframe);
    assert!(fraction(&run, &is_background) > 0.8);
    assert_eq!(run.gl_errors(), 0);
}

/// Lab 5a's steering on vjezba7's camera: each of W, S, A, D, E, Q alone moves along the camera's
/// local -z, +z, -x, +x, -y, +y by speed · 0.5 s; Tab or the middle button captures the mouse,
/// which then turns by dx · sensitivity about the world y and dy · sensitivity about the local x;
/// released, it turns nothing.
#[test]
fn steering_keys_and_mouse_capture() {
    let Some(mut run) = testing::run::<Vjezba7>(Some(SIZE), "") else {
        return;
    };
    let start = Camera::default().transform;
    let step = run.exercise().controls.speed * 0.5;
    for (key, expected) in MANUAL_KEY_AXES {
        run.exercise_mut().camera = Camera::default();
        run.script(&format!("down {key}; frames 30; up {key}"));
        let delta = run.exercise().camera.transform.position - start.position;
        let local = in_local_frame(&start, delta);
        assert!(
            (local - expected * step).length() < 1e-4,
            "key {key}: moved {local} in the local frame, expected {}",
            expected * step
        );
    }
    for capture in ["key tab", "mclick 10 10"] {
        run.exercise_mut().camera = Camera::default();
        run.script(&format!("{capture}; mouse 50 0"));
        let ex = run.exercise();
        assert!(ex.controls.captured, "{capture}");
        let s = ex.controls.sensitivity;
        let turned = Quat::from_axis_angle(Vec3::Y, -50.0 * s) * start.forward();
        assert!(
            (ex.camera.transform.forward() - turned).length() < 1e-5,
            "{capture}"
        );
        let right = ex.camera.transform.right();
        run.script("mouse 0 30");
        let ex = run.exercise();
        let pitched = Quat::from_axis_angle(right, -30.0 * s) * turned;
        assert!(
            (ex.camera.transform.forward() - pitched).length() < 1e-5,
            "{capture}"
        );
        run.script(capture);
        assert!(
            !run.exercise().controls.captured,
            "{capture} again releases"
        );
        run.script("mouse 40 40");
        assert!((run.exercise().camera.transform.forward() - pitched).length() < 1e-5);
    }
    assert_eq!(run.gl_errors(), 0);
}
