//! vjezba4 on an offscreen context: the normalised wireframe fits the cube's projected square and
//! fills it along the longest axis, the point tests give the chapter's verdicts, keys switch model,
//! normalisation and view, and a bad model path is an error.

use std::path::PathBuf;

use irg_core::app::{HeadlessRun, StartError};
use irg_core::assets::Assets;
use irg_core::geometry::BodyPoint;
use irg_core::testing::{self, assert_golden, near, rgb8, Tolerance};
use vjezba4::{projected_square, View, Vjezba4, CLEAR};

const SIZE: (u32, u32) = (900, 600);

fn resource(name: &str) -> PathBuf {
    Assets::locate()
        .and_then(|a| a.resource(name))
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Bounding rectangle `[x_min, y_min, x_max, y_max]` of the pixels that are not background.
fn drawn_rect(image: &image::RgbaImage) -> Option<[u32; 4]> {
    let clear = rgb8(CLEAR);
    image
        .enumerate_pixels()
        .filter(|(_, _, p)| !near(p.0, clear, 2))
        .fold(None, |r, (x, y, _)| match r {
            None => Some([x, y, x, y]),
            Some([a, b, c, d]) => Some([a.min(x), b.min(y), c.max(x), d.max(y)]),
        })
}

#[test]
fn wireframe_lies_in_the_projected_square_and_spans_it() {
    // Without the cube's outline only the body is drawn.
    let Some(run) = testing::run::<Vjezba4>(Some(SIZE), "key c") else {
        return;
    };
    assert!(!run.exercise().show_volume);
    let [x0, y0, x1, y1] = projected_square(SIZE.0, SIZE.1);
    let Some([a, b, c, d]) = drawn_rect(&run.image) else {
        panic!("nothing drawn")
    };
    // Inside the square, up to the pixel a line on its border rounds to.
    assert!(
        a as f32 >= x0 - 1.0 && c as f32 <= x1 + 1.0,
        "x {a}..{c} outside {x0}..{x1}"
    );
    assert!(
        b as f32 >= y0 - 1.0 && d as f32 <= y1 + 1.0,
        "y {b}..{d} outside {y0}..{y1}"
    );
    // The head's longest axis is y, so after normalisation it touches the top and the bottom.
    let e = run.exercise().bounds;
    assert!(
        (e.min.y + 1.0).abs() < 1e-5 && (e.max.y - 1.0).abs() < 1e-5,
        "{e:?}"
    );
    assert!(
        b as f32 <= y0 + 2.0 && d as f32 >= y1 - 2.0,
        "y {b}..{d} does not span {y0}..{y1}"
    );
    assert!(
        ((a + c) as f32 / 2.0 - SIZE.0 as f32 / 2.0).abs() < 2.0,
        "not centred: {a}..{c}"
    );
    // Wires, not filled triangles: the middle of the forehead shows the background between edges.
    let clear = rgb8(CLEAR);
    let background_in_face = (330..570)
        .filter(|&x| near(run.pixel(x, 230), clear, 2))
        .count();
    assert!(
        background_in_face > 60,
        "only {background_in_face} background pixels across the face"
    );
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn kocka_without_normalisation_stays_where_the_file_puts_it() {
    let Some(mut run) =
        testing::run_with_model::<Vjezba4>(Some(SIZE), Some(resource("kocka.obj")), "key c")
    else {
        return;
    };
    assert_eq!(run.exercise().model_name(), "kocka.obj");
    let [x0, y0, x1, y1] = projected_square(SIZE.0, SIZE.1);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    // Normalised: the front face is the whole square.
    let Some([a, b, c, d]) = drawn_rect(&run.image) else {
        panic!("nothing drawn")
    };
    assert!(
        (a as f32 - x0).abs() <= 1.5 && (c as f32 - x1).abs() <= 1.5,
        "{a}..{c} vs {x0}..{x1}"
    );
    assert!(
        (b as f32 - y0).abs() <= 1.5 && (d as f32 - y1).abs() <= 1.5,
        "{b}..{d} vs {y0}..{y1}"
    );
    run.script("key n");
    let ex = run.exercise();
    assert!(!ex.normalised && ex.normalization.is_none());
    assert_eq!(
        (ex.bounds.min, ex.bounds.max),
        (irg_core::glam::Vec3::ZERO, irg_core::glam::Vec3::ONE)
    );
    // [0, 1] is the upper-right half of [-1, 1] in x and y.
    let Some([a, b, c, d]) = drawn_rect(&run.image) else {
        panic!("nothing drawn")
    };
    assert!(
        (a as f32 - cx).abs() <= 1.5 && (c as f32 - x1).abs() <= 1.5,
        "{a}..{c}"
    );
    assert!(
        (b as f32 - y0).abs() <= 1.5 && (d as f32 - cy).abs() <= 1.5,
        "{b}..{d}"
    );
    run.script("key n");
    assert!(run.exercise().normalised && run.exercise().normalization.is_some());
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn plane_test_verdicts_for_the_cube() {
    let Some(run) =
        testing::run_with_model::<Vjezba4>(Some(SIZE), Some(resource("kocka.obj")), "key p")
    else {
        return;
    };
    let got: Vec<(BodyPoint, bool)> = run
        .exercise()
        .verdicts
        .iter()
        .map(|v| (v.plane_test, v.ray_cast_inside))
        .collect();
    assert_eq!(
        got,
        vec![
            (BodyPoint::Inside, true),    // centre
            (BodyPoint::OnSurface, true), // centroid of a face triangle
            (BodyPoint::Inside, true),    // just below it
            (BodyPoint::Outside, false),  // just above it
            (BodyPoint::Outside, false),  // beyond the bounding box
        ]
    );
    assert_eq!(run.exercise().verdicts[0].point, irg_core::glam::Vec3::ZERO);
}

#[test]
fn plane_test_fails_on_the_concave_head_where_ray_casting_does_not() {
    let Some(mut run) = testing::run::<Vjezba4>(Some(SIZE), "key p") else {
        return;
    };
    let centre = &run.exercise().verdicts[0];
    // Question 7: the centre of the head is inside, but above the plane of some face (an eye
    // socket, an ear), so the convex test says outside; the ray's parity is right.
    assert_eq!(centre.plane_test, BodyPoint::Outside);
    assert!(centre.ray_cast_inside);
    assert!(!run.exercise().verdicts.last().unwrap().ray_cast_inside);
    // A new mesh forgets the old verdicts.
    run.script("key n");
    assert!(run.exercise().verdicts.is_empty());
}

#[test]
fn keys_cycle_the_models_and_the_view() {
    let Some(mut run) = testing::run::<Vjezba4>(Some((300, 200)), "") else {
        return;
    };
    let ex = run.exercise();
    assert!(ex.models.len() >= 3, "{:?}", ex.models);
    assert_eq!(ex.model_name(), "glava.obj");
    assert!(ex.models[0].ends_with("kocka.obj"));
    let start = ex.current;
    let n = ex.models.len();
    run.script("key m");
    assert_eq!(run.exercise().current, (start + 1) % n);
    assert!(run.exercise().normalised);
    run.script("down shift; key m; key m; up shift");
    assert_eq!(run.exercise().current, (start + n - 1) % n);
    run.script("key v");
    assert_eq!(run.exercise().view, View::ThreeQuarter);
    run.script("key v");
    assert_eq!(run.exercise().view, View::Front);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn a_model_from_the_command_line_joins_the_list_first() {
    let dir = std::env::temp_dir().join(format!("vjezba4-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("tetra.obj");
    std::fs::write(
        &path,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
    )
    .unwrap();
    let Some(run) = testing::run_with_model::<Vjezba4>(Some((300, 200)), Some(path.clone()), "")
    else {
        return;
    };
    assert_eq!(
        (run.exercise().current, run.exercise().model_name().as_str()),
        (0, "tetra.obj")
    );
    assert_eq!(run.exercise().mesh().triangle_count(), 4);
    drop(run);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_bad_model_path_is_an_error() {
    let missing = std::env::temp_dir().join("vjezba4-no-such-model.obj");
    match HeadlessRun::<Vjezba4>::new(Some((64, 64)), Some(&missing)) {
        Err(StartError::Exercise(e)) => {
            let msg = format!("{e:#}");
            assert!(
                msg.contains("vjezba4-no-such-model.obj") && msg.contains("not found"),
                "{msg}"
            );
        }
        Err(e @ StartError::NoOpenGl { .. }) => {
            assert!(std::env::var_os("CI").is_none(), "{e}");
            eprintln!("skipped: {e}");
        }
        Ok(_) => panic!("a missing model started"),
    }
}

#[test]
fn golden_images() {
    for (name, script) in [("vjezba4", ""), ("vjezba4-three-quarter", "key v")] {
        let Some(run) = testing::run::<Vjezba4>(Some(SIZE), script) else {
            return;
        };
        assert_golden(name, &run.image, Tolerance::default());
        assert_eq!(run.gl_errors(), 0);
    }
}
