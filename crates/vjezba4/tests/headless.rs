//! vjezba4 on an offscreen context: the normalised wireframe fits the cube's projected square and
//! fills it along the longest axis, the point tests give the chapter's verdicts, keys switch model,
//! normalisation and view, a bad model path is an error, and `normalize` moves a known box into
//! the cube with the manual's matrix.

use std::path::{Path, PathBuf};

use irg_core::app::{HeadlessRun, StartError};
use irg_core::assets::Assets;
use irg_core::glam::{Mat4, Vec3};
use irg_core::scene::Mesh;
use irg_core::testing::{self, assert_golden, near, rgb8, Tolerance};
use vjezba4::{normalize, projected_square, BodyPoint, View, Vjezba4, CLEAR, VOLUME_COLOR};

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

/// The console names the model shown (at the start and after N), and P prints a line per probe
/// point and says when the two tests disagree.
#[test]
fn the_model_and_the_point_tests_are_reported_on_the_console() {
    let Some(mut run) = testing::run::<Vjezba4>(Some(SIZE), "key p") else {
        return;
    };
    let console = run.console();
    assert!(
        console[0].starts_with("glava.obj (") && console[0].contains("normalised: bounds"),
        "{console:?}"
    );
    let header = console
        .iter()
        .position(|l| l.starts_with("point tests on glava.obj ("))
        .unwrap_or_else(|| panic!("{console:?}"));
    let verdicts = &console[header + 1..];
    assert_eq!(
        verdicts.len(),
        run.exercise().verdicts.len() + 1,
        "{verdicts:?}"
    );
    assert!(
        verdicts[0].contains("plane test: outside") && verdicts[0].contains("ray casting: inside")
    );
    assert!(verdicts.last().unwrap().contains("the tests disagree"));
    run.script("key n");
    let last = run.console().last().unwrap();
    assert!(
        last.starts_with("glava.obj (") && last.contains("as in the file"),
        "{last}"
    );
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

/// What an .obj file holds, read here line by line: the triangles its faces make (a face of k
/// vertices makes k - 2) and the bounding box of its `v` lines.
fn obj_by_hand(path: &Path) -> (usize, Vec3, Vec3) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let (mut triangles, mut min, mut max) = (0, Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for line in text.lines() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let v: Vec<f32> = words.take(3).map(|w| w.parse().unwrap()).collect();
                let v = Vec3::new(v[0], v[1], v[2]);
                min = min.min(v);
                max = max.max(v);
            }
            Some("f") => triangles += words.count() - 2,
            _ => {}
        }
    }
    (triangles, min, max)
}

/// Chapter 4.3's normalisation of a box, worked out here: centre to the origin, scaled by 2/M.
fn normalised_by_hand(min: Vec3, max: Vec3) -> (Vec3, Vec3) {
    let centre = (min + max) / 2.0;
    let m = (max - min).max_element();
    ((min - centre) * 2.0 / m, (max - centre) * 2.0 / m)
}

/// Where the camera puts a point of the (turned) scene in the image, origin top-left: an
/// orthographic view of `half` units up and down from the centre, square pixels.
fn to_image(p: Vec3, (w, h): (u32, u32), half: f32) -> (f32, f32) {
    let pixels_per_unit = w.min(h) as f32 / 2.0 / half;
    (
        w as f32 / 2.0 + p.x * pixels_per_unit,
        h as f32 / 2.0 - p.y * pixels_per_unit,
    )
}

/// `[x_min, y_min, x_max, y_max]` of points in the image.
fn rect_of(points: impl Iterator<Item = (f32, f32)>) -> [f32; 4] {
    points.fold([f32::MAX, f32::MAX, f32::MIN, f32::MIN], |r, (x, y)| {
        [r[0].min(x), r[1].min(y), r[2].max(x), r[3].max(y)]
    })
}

fn assert_rect_near(got: [u32; 4], want: [f32; 4], what: &str) {
    for (g, w) in got.iter().zip(want) {
        assert!(
            (*g as f32 - w).abs() <= 1.5,
            "{what}: drawn {got:?}, expected {want:?}"
        );
    }
}

/// Keys M and Shift+M: every model of the list in turn is really shown: its file's name, as many
/// triangles as the file's faces make, its bounds normalised as chapter 4.3 says (worked out from
/// the file here), and the wireframe on screen covering exactly those bounds' front view.
#[test]
fn keys_m_and_shift_m_show_each_model_normalised() {
    let size = (450, 300);
    let Some(mut run) = testing::run::<Vjezba4>(Some(size), "key c") else {
        return;
    };
    let models = run.exercise().models.clone();
    let n = models.len();
    assert!(n >= 3, "{models:?}");
    let check = |run: &testing::TestRun<Vjezba4>, index: usize, key: &str| {
        let ex = run.exercise();
        let path = &models[index];
        assert_eq!(ex.current, index, "{key}");
        assert!(ex.normalised, "{key}");
        assert_eq!(
            ex.model_name(),
            path.file_name().unwrap().to_string_lossy(),
            "{key}"
        );
        let (triangles, min, max) = obj_by_hand(path);
        assert_eq!(ex.mesh().triangle_count(), triangles, "{key}: {path:?}");
        let (nmin, nmax) = normalised_by_hand(min, max);
        let shown = rect_of(ex.mesh().positions().iter().map(|p| (p.x, p.y)));
        let shown_z = ex
            .mesh()
            .positions()
            .iter()
            .fold((f32::MAX, f32::MIN), |(a, b), p| (a.min(p.z), b.max(p.z)));
        for (got, want) in [
            (shown[0], nmin.x),
            (shown[1], nmin.y),
            (shown[2], nmax.x),
            (shown[3], nmax.y),
            (shown_z.0, nmin.z),
            (shown_z.1, nmax.z),
            (ex.bounds.min.x, nmin.x),
            (ex.bounds.max.y, nmax.y),
        ] {
            assert!(
                (got - want).abs() < 1e-4,
                "{key}: {path:?} mesh xy {shown:?} z {shown_z:?}, bounds {:?}, expected {nmin} .. {nmax}",
                ex.bounds
            );
        }
        // Its longest axis spans [-1, 1].
        assert!(((nmax - nmin).max_element() - 2.0).abs() < 1e-5);
        let want = rect_of([nmin, nmax].into_iter().map(|p| to_image(p, size, 1.1)));
        // The image's y grows downwards: the box's top is its max y.
        let want = [want[0], want[1], want[2], want[3]];
        let got = drawn_rect(&run.image).expect("a wireframe");
        assert_rect_near(got, want, &format!("{key}: {path:?}"));
    };
    let start = run.exercise().current;
    check(&run, start, "start");
    for i in 1..=n {
        run.script("key m");
        check(&run, (start + i) % n, "M");
    }
    for i in 1..=n {
        run.script("down shift; key m; up shift");
        check(&run, (start + n - i) % n, "Shift+M");
    }
    assert_eq!(run.gl_errors(), 0);
}

/// Key C: the pixels the outline adds (the picture with it minus the picture without) are in the
/// outline's colour and lie on the border of the square where the front view puts [-1, 1]
/// (300/1.1 pixels from the centre of a 900 x 600 image), and they run along all four sides,
/// except where the wireframe is drawn over them (the torus, flat in y, touches only the left and
/// right sides).
#[test]
fn key_c_shows_the_cube_outline_on_the_projected_square() {
    let torus = resource("scene/torus.obj");
    let Some(mut run) = testing::run_with_model::<Vjezba4>(Some(SIZE), Some(torus), "") else {
        return;
    };
    assert!(run.exercise().show_volume);
    let with = run.image.clone();
    run.script("key c");
    assert!(!run.exercise().show_volume);
    let without = run.image.clone();
    let half = 300.0 / 1.1;
    let (x0, x1, y0, y1) = (450.0 - half, 450.0 + half, 300.0 - half, 300.0 + half);
    let volume = rgb8(VOLUME_COLOR);
    let clear = rgb8(CLEAR);
    let on = |v: f32, edge: f32| (v + 0.5 - edge).abs() <= 1.5;
    let within = |v: f32, a: f32, b: f32| v + 0.5 >= a - 1.5 && v + 0.5 <= b + 1.5;
    let mut added = 0;
    for (x, y, p) in with.enumerate_pixels() {
        if p == without.get_pixel(x, y) {
            continue;
        }
        added += 1;
        let (fx, fy) = (x as f32, y as f32);
        let on_border = ((on(fx, x0) || on(fx, x1)) && within(fy, y0, y1))
            || ((on(fy, y0) || on(fy, y1)) && within(fx, x0, x1));
        assert!(on_border, "({x}, {y}) is off the square's border");
        assert!(near(p.0, volume, 2), "({x}, {y}): {:?}", p.0);
    }
    // Each side, pixel by pixel: the outline is there, or the wireframe covers the place.
    let mut covered = 0;
    let sides: [(bool, f32); 4] = [(true, y0), (true, y1), (false, x0), (false, x1)];
    for (horizontal, edge) in sides {
        let (from, to) = if horizontal { (x0, x1) } else { (y0, y1) };
        for along in (from.ceil() as u32 + 1)..(to.floor() as u32 - 1) {
            let across = (edge - 2.0).max(0.0) as u32..=(edge + 1.0) as u32;
            let at = |c: u32| if horizontal { (along, c) } else { (c, along) };
            if across.clone().any(|c| {
                let (x, y) = at(c);
                near(with.get_pixel(x, y).0, volume, 2)
                    && with.get_pixel(x, y) != without.get_pixel(x, y)
            }) {
                continue;
            }
            assert!(
                across.clone().any(|c| {
                    let (x, y) = at(c);
                    !near(without.get_pixel(x, y).0, clear, 2)
                }),
                "no outline at {:?}",
                at(edge as u32)
            );
            covered += 1;
        }
    }
    // Four sides of 545 pixels, less what the wireframe covers.
    assert!(added > 2000, "only {added} outline pixels");
    assert!(
        covered < 30,
        "{covered} places of the outline covered by the wireframe"
    );
    // Shown again: the same picture as before.
    run.script("key c");
    assert!(run.image == with);
    assert_eq!(run.gl_errors(), 0);
}

/// The three-quarter view's rotation, written out here from the lab's description: first about
/// y by -0.6 rad, then about x by 0.45 rad (right-handed, as glam's `from_rotation_*`).
fn three_quarter_by_hand(p: Vec3) -> Vec3 {
    let (s, c) = (-0.6f32).sin_cos();
    let q = Vec3::new(c * p.x + s * p.z, p.y, -s * p.x + c * p.z);
    let (s, c) = 0.45f32.sin_cos();
    Vec3::new(q.x, c * q.y - s * q.z, s * q.y + c * q.z)
}

/// Key V: in the three-quarter view (sqrt(3) * 1.1 units up and down, so the turned cube fits)
/// the drawn picture's bounding rectangle is that of the cube's 8 corners turned by the rotation
/// worked out here and projected; without the outline it is that of the mesh's vertices.
#[test]
fn key_v_turns_the_view_by_the_three_quarter_rotation() {
    let Some(mut run) = testing::run::<Vjezba4>(Some(SIZE), "key v") else {
        return;
    };
    assert_eq!(run.exercise().view, View::ThreeQuarter);
    let half = 1.1 * 3f32.sqrt();
    let corners = (0..8).map(|i| {
        let c = |bit: i32| if i & bit == 0 { -1.0 } else { 1.0 };
        Vec3::new(c(1), c(2), c(4))
    });
    let want = rect_of(corners.map(|c| to_image(three_quarter_by_hand(c), SIZE, half)));
    let got = drawn_rect(&run.image).expect("something drawn");
    assert_rect_near(got, want, "turned cube");
    // Not the front view's square (545 pixels wide and high), nor a square.
    assert!(2.0 * 300.0 / 1.1 - (want[2] - want[0]) > 50.0, "{want:?}");
    assert!(
        ((want[3] - want[1]) - (want[2] - want[0])).abs() > 20.0,
        "{want:?}"
    );

    run.script("key c");
    let ex = run.exercise();
    let want = rect_of(
        ex.mesh()
            .positions()
            .iter()
            .map(|&p| to_image(three_quarter_by_hand(p), SIZE, half)),
    );
    let got = drawn_rect(&run.image).expect("a wireframe");
    assert_rect_near(got, want, "turned head");
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn a_model_from_the_command_line_joins_the_list_first() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("tetra.obj");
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
}

#[test]
fn a_bad_model_path_is_an_error() {
    if testing::skip_gl() {
        return;
    }
    // A fresh empty folder: the name surely does not exist there.
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("vjezba4-no-such-model.obj");
    match HeadlessRun::<Vjezba4>::new(Some((64, 64)), Some(&missing)) {
        Err(StartError::Exercise(e)) => {
            let msg = format!("{e:#}");
            assert!(
                msg.contains("vjezba4-no-such-model.obj") && msg.contains("not found"),
                "{msg}"
            );
        }
        Err(e @ StartError::NoOpenGl { .. }) => testing::fail_without_gl(&e),
        Err(e) => panic!("a missing model gave the wrong error: {e}"),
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

/// Writes an OBJ of the box `[min, max]` (8 vertices, 12 triangles counter-clockwise from
/// outside, the layout of the manual's `kocka.obj`) into a fresh temporary folder; the folder goes
/// when the returned guard is dropped.
fn write_box(name: &str, min: Vec3, max: Vec3) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::Builder::new()
        .prefix(&format!("vjezba4-{name}-"))
        .tempdir()
        .unwrap();
    let mut obj = String::new();
    for (x, y, z) in [
        (0, 0, 0),
        (0, 0, 1),
        (1, 0, 0),
        (1, 0, 1),
        (1, 1, 0),
        (1, 1, 1),
        (0, 1, 0),
        (0, 1, 1),
    ] {
        let pick = |bit: i32, lo: f32, hi: f32| if bit == 0 { lo } else { hi };
        obj += &format!(
            "v {} {} {}\n",
            pick(x, min.x, max.x),
            pick(y, min.y, max.y),
            pick(z, min.z, max.z)
        );
    }
    for f in [
        "1 3 2", "3 4 2", "3 5 4", "5 6 4", "5 7 6", "7 8 6", "7 1 8", "1 2 8", "1 5 3", "1 7 5",
        "2 4 6", "2 6 8",
    ] {
        obj += &format!("f {f}\n");
    }
    let path = dir.path().join(format!("{name}.obj"));
    std::fs::write(&path, obj).unwrap();
    (dir, path)
}

#[test]
fn normalising_a_known_box_gives_the_manuals_matrix_and_bounds() {
    let Some(run) = testing::run::<Vjezba4>(Some((64, 64)), "") else {
        return;
    };
    // Box [2, 6] x [0, 2] x [-1, 0]: centre (4, 1, -0.5), M = 4, so scale 2/M = 0.5.
    let (dir, path) = write_box("known", Vec3::new(2.0, 0.0, -1.0), Vec3::new(6.0, 2.0, 0.0));
    let (mut mesh, _) = Mesh::load(run.ctx().gl_rc(), &path).unwrap();
    let before = mesh.uploads();
    let m = normalize(&mut mesh).unwrap();
    let expected =
        Mat4::from_scale(Vec3::splat(0.5)) * Mat4::from_translation(Vec3::new(-4.0, -1.0, 0.5));
    assert!(m.abs_diff_eq(expected, 1e-6), "{m} vs {expected}");
    let b = mesh.bounding_box().unwrap();
    assert!(
        b.min.abs_diff_eq(Vec3::new(-1.0, -0.5, -0.25), 1e-6),
        "{b:?}"
    );
    assert!(b.max.abs_diff_eq(Vec3::new(1.0, 0.5, 0.25), 1e-6), "{b:?}");
    assert_eq!(
        mesh.uploads(),
        before + 1,
        "normalising re-sends the vertices once"
    );
    // Normalising again changes nothing: the box already is centred with M = 2.
    assert!(normalize(&mut mesh)
        .unwrap()
        .abs_diff_eq(Mat4::IDENTITY, 1e-6));
    drop(mesh);
    drop(dir);
    assert_eq!(run.gl_errors(), 0);
}
