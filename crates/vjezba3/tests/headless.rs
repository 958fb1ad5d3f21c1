//! vjezba3 on an offscreen context: the triangles, their colours, the buffers and the extras.

use irg_core::glam::{Vec2, Vec3};
use irg_core::testing::{self, assert_golden, near, rgb8, Tolerance};
use vjezba3::{DrawMode, Vjezba3, CLEAR, INITIAL_COLOR, PALETTE};

const SIZE: (u32, u32) = (800, 600);

/// Three red clicks, a green one and a blue one: triangle 0 is red, triangle 1 two thirds red and
/// one third green, triangle 2 a third of each.
const FIVE_CLICKS: &str = "key 1; click 100 500; click 250 150; click 400 500; key 2; click 550 150; key 3; click 700 500";

/// The window pixel whose centre is nearest to an NDC point.
fn pixel_of(ndc: Vec2, (w, h): (u32, u32)) -> (u32, u32) {
    let x = (ndc.x + 1.0) / 2.0 * w as f32 - 0.5;
    let y = (1.0 - ndc.y) / 2.0 * h as f32 - 0.5;
    (x.round() as u32, y.round() as u32)
}

fn color_at(run: &testing::TestRun<Vjezba3>, ndc: Vec2) -> [u8; 4] {
    let (x, y) = pixel_of(ndc, run.image.dimensions());
    run.pixel(x, y)
}

#[test]
fn five_clicks_give_three_triangles_in_the_chosen_colours() {
    let Some(mut run) = testing::run::<Vjezba3>(Some(SIZE), FIVE_CLICKS) else {
        return;
    };
    let d = run.exercise().drawing();
    assert_eq!(d.triangle_count(), 3);
    let (red, green, blue) = (PALETTE[0], PALETTE[1], PALETTE[2]);
    assert_eq!(d.colors(), &[red, red, red, green, blue]);
    let expected = [red, (2.0 * red + green) / 3.0, (red + green + blue) / 3.0];
    for (i, colour) in expected.into_iter().enumerate() {
        let centroid = d.centroid(i).expect("three triangles");
        let got = color_at(&run, centroid);
        assert!(
            near(got, rgb8(colour.into()), 3),
            "triangle {i} at {centroid}: {got:?}, expected {colour}"
        );
    }
    // Outside every triangle: the background.
    assert!(near(run.pixel(100, 100), rgb8(CLEAR), 1));
    assert_eq!(run.gl_errors(), 0);

    // One upload for all five clicks; idle frames send nothing; a click sends once more.
    assert_eq!(run.exercise().gpu().uploads(), 1);
    run.script("frames 10");
    assert_eq!(run.exercise().gpu().uploads(), 1);
    run.script("click 700 100; frames 3");
    assert_eq!(run.exercise().gpu().uploads(), 2);
    assert_eq!(run.exercise().drawing().triangle_count(), 4);
}

#[test]
fn buffers_hold_one_vertex_per_click_and_exactly_the_expected_indices() {
    let Some(run) = testing::run::<Vjezba3>(Some(SIZE), FIVE_CLICKS) else {
        return;
    };
    let d = run.exercise().drawing();
    assert_eq!(d.indices(), &[0, 1, 2, 1, 2, 3, 2, 3, 4]);
    // No vertex is stored twice, in main memory or on the GPU.
    let positions = d.positions();
    assert_eq!(positions.len(), 5);
    for (i, p) in positions.iter().enumerate() {
        assert!(
            positions[i + 1..].iter().all(|q| q != p),
            "vertex {i} duplicated: {positions:?}"
        );
    }
    let gpu = run.exercise().gpu();
    let on_gpu = gpu.read_positions();
    assert_eq!(&on_gpu[..5], positions);
    assert_eq!(on_gpu.len(), 6, "five clicks and the pointer slot");
    // Triangles, then the strip (every vertex in order), then the rubber band (3, 4, pointer).
    assert_eq!(
        gpu.read_elements(),
        vec![0, 1, 2, 1, 2, 3, 2, 3, 4, 0, 1, 2, 3, 4, 3, 4, 5]
    );
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn corner_square_shows_the_current_colour_at_once() {
    let Some(mut run) = testing::run::<Vjezba3>(Some(SIZE), "") else {
        return;
    };
    let (x, y) = Vjezba3::square_centre();
    assert!(
        near(run.pixel(x, y), rgb8(INITIAL_COLOR.into()), 1),
        "{:?}",
        run.pixel(x, y)
    );
    run.script("key r; key plus");
    let expected = INITIAL_COLOR + Vec3::new(0.1, 0.0, 0.0);
    assert!(
        near(run.pixel(x, y), rgb8(expected.into()), 1),
        "{:?}",
        run.pixel(x, y)
    );
    run.script("key b; key minus; key minus");
    let expected = expected - Vec3::new(0.0, 0.0, 0.2);
    assert!(
        near(run.pixel(x, y), rgb8(expected.into()), 1),
        "{:?}",
        run.pixel(x, y)
    );
    run.script("key 6");
    assert!(near(run.pixel(x, y), rgb8(PALETTE[5].into()), 1));
    // The square keeps its place and size in pixels in another window size.
    run.script("resize 300 200");
    assert!(near(run.pixel(x, y), rgb8(PALETTE[5].into()), 1));
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn clicks_map_to_ndc_for_any_window_size() {
    let Some(mut run) = testing::run::<Vjezba3>(Some((400, 200)), "click 300 50") else {
        return;
    };
    let p = run.exercise().drawing().positions()[0];
    assert!(
        (p - Vec2::new(2.0 * 300.5 / 400.0 - 1.0, 1.0 - 2.0 * 50.5 / 200.0)).length() < 1e-6,
        "{p}"
    );
    run.script("resize 1000 300; click 0 0; click 999 299");
    let d = run.exercise().drawing();
    assert!(
        (d.positions()[1] - Vec2::new(-1.0, 1.0))
            .abs()
            .max_element()
            < 0.01
    );
    assert!(
        (d.positions()[2] - Vec2::new(1.0, -1.0))
            .abs()
            .max_element()
            < 0.01
    );
    // The triangle lands where it was clicked: its centroid pixel is covered.
    let c = d.centroid(0).expect("one triangle");
    assert!(near(color_at(&run, c), rgb8(INITIAL_COLOR.into()), 2));
}

#[test]
fn strip_modes_draw_the_same_triangles() {
    let Some(mut run) = testing::run::<Vjezba3>(Some(SIZE), FIVE_CLICKS) else {
        return;
    };
    let plain = run.image.clone();
    let blank = rgb8(CLEAR);
    assert!(
        plain.pixels().filter(|p| p.0 != blank).count() > 50_000,
        "the triangles are drawn"
    );
    for mode in [DrawMode::ElementStrip, DrawMode::ArrayStrip] {
        run.script("key s");
        assert_eq!(run.exercise().mode, mode);
        assert_golden_free_equal(&plain, &run.image, mode);
    }
    run.script("key s");
    assert_eq!(run.exercise().mode, DrawMode::Triangles);
    assert_eq!(run.gl_errors(), 0);
}

fn assert_golden_free_equal(a: &image::RgbaImage, b: &image::RgbaImage, mode: DrawMode) {
    // Strips flip the winding of every second triangle; the rasteriser covers the same pixels.
    let tolerance = Tolerance {
        channel: 2,
        budget: 0.0005,
    };
    if let Err(e) = testing::compare(a, b, tolerance) {
        panic!("{mode:?} draws another picture than GL_TRIANGLES: {e}");
    }
}

#[test]
fn rubber_band_follows_the_pointer_with_buffer_sub_data() {
    let script = "key 3; click 200 500; click 600 500; move 400 100; key e";
    let Some(mut run) = testing::run::<Vjezba3>(Some(SIZE), script) else {
        return;
    };
    let d = run.exercise().drawing();
    assert_eq!(d.triangle_count(), 0, "two clicks make no triangle yet");
    let blue = rgb8(PALETTE[2].into());
    // Centroid of (200,500), (600,500), (400,100) in window pixels.
    assert!(
        near(run.pixel(400, 367), blue, 1),
        "{:?}",
        run.pixel(400, 367)
    );
    let (uploads, pointer_uploads) = (
        run.exercise().gpu().uploads(),
        run.exercise().gpu().pointer_uploads(),
    );

    // Moving the pointer rewrites only the pointer vertex.
    run.script("move 400 580");
    assert_eq!(run.exercise().gpu().uploads(), uploads);
    assert_eq!(run.exercise().gpu().pointer_uploads(), pointer_uploads + 1);
    assert!(
        near(run.pixel(400, 300), rgb8(CLEAR), 1),
        "the old rubber band is gone"
    );
    // Thin now: (200,500), (600,500), (400,580) has its centroid at y = 527.
    assert!(
        near(run.pixel(400, 527), blue, 1),
        "{:?}",
        run.pixel(400, 527)
    );

    // Switched off, the same place is empty; moving the pointer sends nothing.
    run.script("key e; move 400 100");
    assert!(near(run.pixel(400, 527), rgb8(CLEAR), 1));
    assert_eq!(run.exercise().gpu().pointer_uploads(), pointer_uploads + 1);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn thick_black_lines_join_the_points_in_order() {
    let script = "click 100 300; click 700 300; click 400 100";
    let Some(mut run) = testing::run::<Vjezba3>(Some(SIZE), script) else {
        return;
    };
    // Below the triangle (the line 0-1 at y = 300 is its lower edge): nothing yet.
    assert!(!near(run.pixel(400, 302), [0, 0, 0, 255], 10));
    run.script("key l");
    // The first segment, 2 px off its centre: the line is wider than 1 px on every driver.
    for y in [298, 300, 302] {
        assert!(
            near(run.pixel(400, y), [0, 0, 0, 255], 10),
            "y={y}: {:?}",
            run.pixel(400, y)
        );
    }
    // Just outside the triangle's edge 1-2: the second segment.
    assert!(
        near(run.pixel(551, 198), [0, 0, 0, 255], 10),
        "{:?}",
        run.pixel(551, 198)
    );
    // The strip is open: just outside the edge 2-0 there is no line back to the first point.
    assert!(
        near(run.pixel(249, 198), rgb8(CLEAR), 1),
        "{:?}",
        run.pixel(249, 198)
    );
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn time_and_frag_coord_change_the_colours() {
    let Some(mut run) = testing::run::<Vjezba3>(Some(SIZE), FIVE_CLICKS) else {
        return;
    };
    let centroid = run.exercise().drawing().centroid(0).expect("a triangle");
    let red = color_at(&run, centroid);
    run.script("key t; frames 30");
    let at_half_second = color_at(&run, centroid);
    run.script("frames 30");
    let at_one_second = color_at(&run, centroid);
    assert!(!near(at_half_second, red, 10) && !near(at_half_second, at_one_second, 10));
    run.script("key t; key f");
    // Two points of the same solid red triangle now differ, by their window positions.
    let (a, b) = (
        color_at(&run, centroid),
        color_at(&run, centroid + Vec2::new(0.05, -0.1)),
    );
    assert!(!near(a, red, 10) && !near(a, b, 5), "{a:?} {b:?}");
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn golden_images() {
    for (name, script) in [
        ("vjezba3", FIVE_CLICKS.to_string()),
        (
            "vjezba3-extras",
            format!("{FIVE_CLICKS}; key 4; move 780 220; key e; key l"),
        ),
    ] {
        let Some(run) = testing::run::<Vjezba3>(Some(SIZE), &script) else {
            return;
        };
        assert_golden(name, &run.image, Tolerance::default());
        assert_eq!(run.gl_errors(), 0);
    }
}
