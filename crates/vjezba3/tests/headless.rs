//! vjezba3 on an offscreen context: the triangles, their colours, the buffers and the extras.

use irg_core::glam::{Vec2, Vec3};
use irg_core::glow;
use irg_core::testing::{self, assert_golden, near, rgb8, Tolerance};
use vjezba3::{
    DrawCall, DrawMode, Vjezba3, BAR_HEIGHT, CLEAR, INITIAL_COLOR, LINE_WIDTH, PALETTE,
    SQUARE_FRAME, SQUARE_MARGIN, SQUARE_SIDE,
};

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

/// Lab 3.2: the square is drawn with `glDrawArrays` and `GL_TRIANGLES` (the call recorded as it was
/// made: six vertices, two triangles), and its colour reaches the shaders as a uniform, as in
/// example 1 of primjerOpenGL: the square's program reads no vertex attribute but the position, has
/// the vec3 uniform `u_color`, and the square shows the current colour as it changes.
#[test]
fn the_square_is_drawn_with_draw_arrays_triangles_and_a_uniform_colour() {
    use irg_core::glow::HasContext;
    let Some(mut run) = testing::run::<Vjezba3>(Some(SIZE), "") else {
        return;
    };
    assert_eq!(
        run.exercise().gpu().last_square_draw(),
        Some(DrawCall {
            elements: false,
            primitive: glow::TRIANGLES,
            count: 6,
            offset: 0,
        })
    );
    let program = run.exercise().square_shader().program();
    let gl = run.ctx().gl();
    // SAFETY: queries of a linked program on the run's current context.
    let (attributes, uniforms) = unsafe {
        let attributes: Vec<String> = (0..gl.get_active_attributes(program))
            .filter_map(|i| gl.get_active_attribute(program, i))
            .map(|a| a.name)
            .collect();
        let uniforms: Vec<(String, u32)> = (0..gl.get_active_uniforms(program))
            .filter_map(|i| gl.get_active_uniform(program, i))
            .map(|u| (u.name, u.utype))
            .collect();
        (attributes, uniforms)
    };
    assert_eq!(attributes.len(), 1, "only the position: {attributes:?}");
    assert!(
        uniforms.contains(&("u_color".to_string(), glow::FLOAT_VEC3)),
        "{uniforms:?}"
    );
    let (x, y) = Vjezba3::square_centre();
    for (script, colour) in [
        ("key 5", PALETTE[4]),
        (
            "key 2; key g; key minus",
            PALETTE[1] - Vec3::new(0.0, 0.1, 0.0),
        ),
    ] {
        run.script(script);
        assert!(
            near(run.pixel(x, y), rgb8(colour.into()), 1),
            "{script}: {:?}",
            run.pixel(x, y)
        );
        assert_eq!(
            run.exercise().gpu().last_square_draw().map(|c| c.primitive),
            Some(glow::TRIANGLES)
        );
    }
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

/// The triangles a draw call really draws, as sorted vertex triples: the indices it reads from
/// the element buffer read back from the GPU (or, for `glDrawArrays`, the vertex numbers it
/// walks), grouped by the primitive's rule (`GL_TRIANGLES` three at a time, `GL_TRIANGLE_STRIP`
/// every window of three).
fn triangles_drawn(call: DrawCall, elements: &[u32]) -> Vec<[u32; 3]> {
    let count = call.count as usize;
    let vertices: Vec<u32> = if call.elements {
        assert_eq!(call.offset % 4, 0, "offset of a u32 index");
        let first = call.offset as usize / 4;
        assert!(
            first + count <= elements.len(),
            "{call:?} reads past the buffer"
        );
        elements[first..first + count].to_vec()
    } else {
        (call.offset as u32..).take(count).collect()
    };
    let triples: Vec<[u32; 3]> = match call.primitive {
        glow::TRIANGLES => vertices
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]])
            .collect(),
        glow::TRIANGLE_STRIP => vertices.windows(3).map(|t| [t[0], t[1], t[2]]).collect(),
        other => panic!("unexpected primitive {other:#x}"),
    };
    triples
        .into_iter()
        .map(|mut t| {
            t.sort_unstable();
            t
        })
        .collect()
}

/// Key S: each mode makes the GL call it names (primitive, element or array, count, offset), and
/// what that call reads from the buffers on the GPU is exactly the three clicked triangles
/// (0 1 2, 1 2 3, 2 3 4), nothing more; the pictures are the same.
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
    let clicked = vec![[0, 1, 2], [1, 2, 3], [2, 3, 4]];
    // Five clicks: 9 triangle indices (36 bytes) come before the strip's 5.
    let expected_calls = [
        (DrawMode::Triangles, true, glow::TRIANGLES, 9, 0),
        (DrawMode::ElementStrip, true, glow::TRIANGLE_STRIP, 5, 36),
        (DrawMode::ArrayStrip, false, glow::TRIANGLE_STRIP, 5, 0),
    ];
    for (i, &(mode, elements, primitive, count, offset)) in expected_calls.iter().enumerate() {
        if i > 0 {
            run.script("key s");
        }
        assert_eq!(run.exercise().mode, mode);
        let call = run.exercise().gpu().last_draw().expect("a draw call");
        assert_eq!(
            call,
            DrawCall {
                elements,
                primitive,
                count,
                offset
            },
            "{mode:?}"
        );
        let on_gpu = run.exercise().gpu().read_elements();
        assert_eq!(triangles_drawn(call, &on_gpu), clicked, "{mode:?}");
        assert_golden_free_equal(&plain, &run.image, mode);
    }
    run.script("key s");
    assert_eq!(run.exercise().mode, DrawMode::Triangles);
    assert_eq!(
        run.exercise().gpu().last_draw().map(|c| c.primitive),
        Some(glow::TRIANGLES)
    );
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

/// What triangles.vert makes of a vertex colour at time `t` with T on, written out here:
/// 0.5 + 0.5 cos(t (1, 1.3, 1.7) + acos(2c - 1)) per channel, which is c at t = 0.
fn animated(c: Vec3, t: f32) -> Vec3 {
    let speed = [1.0f64, 1.3, 1.7];
    let channel = |k: usize| {
        let phase = (2.0 * f64::from(c[k]) - 1.0).acos();
        (0.5 + 0.5 * (f64::from(t) * speed[k] + phase).cos()) as f32
    };
    Vec3::new(channel(0), channel(1), channel(2))
}

/// Key T: at two times (the `u_time` the frame was drawn with is the run's clock), the solid red
/// triangle's centroid has the shader's formula applied to red, and triangle 1's centroid (two
/// red vertices, one green) the mean of the formula applied to its vertices. Vertices of
/// different colours stay different: the two triangles never look alike. T off brings the
/// clicked colours back.
#[test]
fn key_t_cycles_vertex_colours_by_the_time() {
    let Some(mut run) = testing::run::<Vjezba3>(Some(SIZE), FIVE_CLICKS) else {
        return;
    };
    let d = run.exercise().drawing().clone();
    let (red, green) = (PALETTE[0], PALETTE[1]);
    let mut seen = Vec::new();
    for script in ["key t; frames 30", "frames 47"] {
        run.script(script);
        assert!(run.exercise().animate);
        let t = run.ctx().time();
        let solid = animated(red, t);
        let mixed = (2.0 * animated(red, t) + animated(green, t)) / 3.0;
        for (i, want) in [(0, solid), (1, mixed)] {
            let got = color_at(&run, d.centroid(i).unwrap());
            assert!(
                near(got, rgb8(want.into()), 3),
                "t = {t}: triangle {i} {got:?}, expected {want}"
            );
        }
        let (solid, mixed) = (
            color_at(&run, d.centroid(0).unwrap()),
            color_at(&run, d.centroid(1).unwrap()),
        );
        // One green vertex in three: at these two times the formula puts them 73 and 20 apart
        // in red.
        assert!(
            !near(solid, mixed, 8),
            "t = {t}: red and green vertices cycle alike ({solid:?}, {mixed:?})"
        );
        seen.push(solid);
    }
    // The two times are far enough apart to tell the formula from a constant.
    assert!(!near(seen[0], seen[1], 20), "{seen:?}");
    run.script("key t");
    assert!(near(
        color_at(&run, d.centroid(0).unwrap()),
        rgb8(red.into()),
        1
    ));
    assert_eq!(run.gl_errors(), 0);
}

/// Key F: inside the solid red triangle each pixel is half red and half (x, y, 1 - x) of its
/// window position, x and y from 0 to 1 with the origin bottom-left (gl_FragCoord at the pixel's
/// centre divided by the window size), as triangles.frag says.
#[test]
fn key_f_colours_by_the_window_position() {
    let Some(mut run) = testing::run::<Vjezba3>(Some(SIZE), FIVE_CLICKS) else {
        return;
    };
    run.script("key f");
    assert!(run.exercise().frag_coord);
    let red = PALETTE[0];
    let (w, h) = (SIZE.0 as f32, SIZE.1 as f32);
    // Pixels (origin top-left) inside triangle 0: (100, 500), (250, 150), (400, 500).
    for (x, y) in [
        (250, 383),
        (200, 450),
        (300, 450),
        (250, 250),
        (130, 495),
        (390, 495),
    ] {
        let fx = (x as f32 + 0.5) / w;
        let fy = (h - y as f32 - 0.5) / h;
        let want = 0.5 * red + 0.5 * Vec3::new(fx, fy, 1.0 - fx);
        let got = run.pixel(x, y);
        assert!(
            near(got, rgb8(want.into()), 2),
            "({x}, {y}): {got:?}, expected {want}"
        );
    }
    run.script("key f");
    assert!(near(run.pixel(250, 250), rgb8(red.into()), 1));
    assert_eq!(run.gl_errors(), 0);
}

/// The bar under the colour square shows the component + and - change, in its primary colour,
/// across the square's width inside the black frame.
#[test]
fn the_bar_shows_the_selected_component() {
    let Some(mut run) = testing::run::<Vjezba3>(Some(SIZE), "") else {
        return;
    };
    // The bar's rows, between the frame's rows under the square and at the bottom.
    let bar_top = SQUARE_MARGIN + SQUARE_SIDE + SQUARE_FRAME;
    let bar_y = bar_top + BAR_HEIGHT / 2;
    let (left, right) = (SQUARE_MARGIN, SQUARE_MARGIN + SQUARE_SIDE - 1);
    let black = [0, 0, 0, 255];
    for (script, want) in [
        ("", [255, 0, 0, 255]),
        ("key g", [0, 255, 0, 255]),
        ("key b", [0, 0, 255, 255]),
        ("key r", [255, 0, 0, 255]),
    ] {
        run.script(script);
        for x in [left, left + SQUARE_SIDE / 2, right] {
            assert!(
                near(run.pixel(x, bar_y), want, 1),
                "`{script}` ({x}, {bar_y}): {:?}",
                run.pixel(x, bar_y)
            );
        }
        // The frame around it, and the square keeps the colour.
        assert!(near(run.pixel(left - 1, bar_y), black, 1));
        assert!(near(run.pixel(right + 1, bar_y), black, 1));
        assert!(near(run.pixel(left + 5, bar_top - 1), black, 1));
        assert!(near(run.pixel(left + 5, bar_top + BAR_HEIGHT), black, 1));
        let (cx, cy) = Vjezba3::square_centre();
        assert!(near(run.pixel(cx, cy), rgb8(INITIAL_COLOR.into()), 1));
    }
    assert_eq!(run.gl_errors(), 0);
}

/// The console names the component + and - now change, each switch's new state and the draw
/// call S chose.
#[test]
fn keys_are_reported_on_the_console() {
    let Some(mut run) = testing::run::<Vjezba3>(Some(SIZE), "key g") else {
        return;
    };
    let last = |run: &testing::TestRun<Vjezba3>| run.console().last().cloned().unwrap_or_default();
    assert!(last(&run).ends_with("+/- change green"), "{}", last(&run));
    run.script("key l");
    assert_eq!(
        last(&run),
        "thick lines (GL_LINE_STRIP widened to quads): on"
    );
    run.script("key s");
    assert_eq!(
        last(&run),
        "drawing with glDrawElements + GL_TRIANGLE_STRIP"
    );
    run.script("key l");
    assert!(run.said("thick lines (GL_LINE_STRIP widened to quads): off"));
}

/// Length of the run of black pixels through `(x, y)` along `(dx, dy)`.
fn black_run(run: &testing::TestRun<Vjezba3>, (x, y): (u32, u32), (dx, dy): (i32, i32)) -> u32 {
    let black = |x: i32, y: i32| near(run.pixel(x as u32, y as u32), [0, 0, 0, 255], 10);
    assert!(black(x as i32, y as i32), "({x}, {y}) is not on the line");
    let mut n = 1;
    for sign in [-1, 1] {
        let (mut px, mut py) = (x as i32 + sign * dx, y as i32 + sign * dy);
        while black(px, py) {
            n += 1;
            px += sign * dx;
            py += sign * dy;
        }
    }
    n
}

/// Key L: the lines are LINE_WIDTH pixels wide across a horizontal and a vertical segment (in a
/// window that is not square, so NDC units differ along x and y) and LINE_WIDTH * sqrt(2) along
/// a row across a 45-degree segment.
#[test]
fn thick_lines_are_line_width_pixels_wide() {
    let script = "key l; click 100 300; click 700 300; click 700 100; click 300 500";
    let Some(run) = testing::run::<Vjezba3>(Some(SIZE), script) else {
        return;
    };
    let horizontal = black_run(&run, (400, 300), (0, 1));
    let vertical = black_run(&run, (700, 200), (1, 0));
    // The segment (700, 100)-(300, 500) passes (400, 400).
    let diagonal = black_run(&run, (400, 400), (1, 0));
    for (what, got, want) in [
        ("horizontal", horizontal, LINE_WIDTH),
        ("vertical", vertical, LINE_WIDTH),
        (
            "45 degrees, along a row",
            diagonal,
            LINE_WIDTH * 2f32.sqrt(),
        ),
    ] {
        assert!(
            (got as f32 - want).abs() <= 1.0,
            "{what}: {got} px, expected {want}"
        );
    }
    assert_eq!(run.gl_errors(), 0);
}

/// Backspace removes the last vertex and the triangle it closed, from the model, from the element
/// buffer on the GPU and from the picture; C removes everything. On an empty drawing neither
/// sends anything.
#[test]
fn backspace_and_c_remove_vertices() {
    let Some(mut run) = testing::run::<Vjezba3>(Some(SIZE), FIVE_CLICKS) else {
        return;
    };
    let removed = run.exercise().drawing().centroid(2).unwrap();
    let kept = run.exercise().drawing().centroid(1).unwrap();
    let kept_colour = color_at(&run, kept);
    let clear = rgb8(CLEAR);
    assert!(!near(color_at(&run, removed), clear, 10));
    let uploads = run.exercise().gpu().uploads();

    run.script("key backspace");
    let d = run.exercise().drawing();
    assert_eq!((d.len(), d.triangle_count()), (4, 2));
    assert_eq!(d.indices(), &[0, 1, 2, 1, 2, 3]);
    assert_eq!(
        d.colors(),
        &[PALETTE[0], PALETTE[0], PALETTE[0], PALETTE[1]]
    );
    assert!(
        near(color_at(&run, removed), clear, 1),
        "{:?}",
        color_at(&run, removed)
    );
    assert!(near(color_at(&run, kept), kept_colour, 1));
    // Triangles, the strip 0..4, the rubber band (2, 3, pointer slot 4).
    assert_eq!(
        run.exercise().gpu().read_elements(),
        vec![0, 1, 2, 1, 2, 3, 0, 1, 2, 3, 2, 3, 4]
    );
    assert_eq!(run.exercise().gpu().uploads(), uploads + 1);

    run.script("key c");
    let d = run.exercise().drawing();
    assert!(d.is_empty() && d.triangle_count() == 0 && d.indices().is_empty());
    // Everything but the colour square in its corner is background.
    let corner = SQUARE_MARGIN + SQUARE_SIDE + BAR_HEIGHT + 2 * SQUARE_FRAME;
    let drawn = run
        .image
        .enumerate_pixels()
        .filter(|&(x, y, p)| (x >= corner || y >= corner) && !near(p.0, clear, 1))
        .count();
    assert_eq!(drawn, 0, "pixels left outside the colour square");
    assert!(run.exercise().gpu().read_elements().is_empty());
    assert_eq!(run.exercise().gpu().last_draw(), None);
    assert_eq!(run.exercise().gpu().uploads(), uploads + 2);

    run.script("key backspace; key c; frames 2");
    assert_eq!(run.exercise().gpu().uploads(), uploads + 2);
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
