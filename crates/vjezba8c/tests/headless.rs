//! vjezba8c headless: the per-fragment Phong model equals the CPU reference, the keys do what
//! CONTROLS says, the z-buffer lesson, golden images, and the frame-time benchmark (ignored).

use irg_core::testing::{self, assert_golden, Tolerance};
use vjezba8c::checks::{self, option_variants};
use vjezba8c::{Components, PhongShading, ToneMap, Vjezba8c};

#[test]
fn glsl_equals_the_cpu_model_for_every_option() {
    for (name, options, several) in option_variants() {
        let compared = checks::assert_quad_matches_cpu::<PhongShading>(|demo| {
            demo.options = options;
            demo.several_lights = several;
        });
        eprintln!("{name}: {compared} pixels compared");
    }
}

#[test]
fn back_lit_surface_gets_only_ambient_light() {
    checks::assert_back_lit_is_ambient_only::<PhongShading>();
}

#[test]
fn phong_shading_varies_inside_triangles() {
    let Some(n) = checks::distinct_colours_on_sphere::<PhongShading>() else {
        return;
    };
    assert!(n > 40, "only {n} colours in a 24x24 block of the sphere");
}

#[test]
fn z_buffer_off_shows_the_chapters_errors() {
    let Some((culled, unculled)) = checks::assert_z_buffer_lesson::<PhongShading>() else {
        return;
    };
    eprintln!(
        "z off: {:.1} % of pixels wrong with culling, {:.1} % without",
        culled * 100.0,
        unculled * 100.0
    );
}

#[test]
fn keys_switch_what_controls_says() {
    let Some(mut run) = testing::run::<Vjezba8c>(Some(checks::SIZE), "") else {
        return;
    };
    let before = run.exercise().status();
    assert!(run.exercise().z_buffer && run.exercise().culling && !run.exercise().random_colors);
    run.script("key z; key b; key r; key 2; key t; key plus; key plus; key l; key x; key m");
    let d = run.exercise();
    assert!(
        !d.z_buffer
            && !d.culling
            && d.random_colors
            && d.options.toon
            && d.several_lights
            && d.show_cube
    );
    assert_eq!(d.options.components, Components::Diffuse);
    assert!((d.options.roughness - 0.2).abs() < 1e-6);
    assert_eq!(d.options.tone_map, ToneMap::Scale);
    assert_eq!(d.lights().len(), 3);
    assert_ne!(d.status(), before);
    run.script("key 1; key minus; key minus; key minus; key m");
    assert_eq!(run.exercise().options.components, Components::Ambient);
    assert_eq!(run.exercise().options.roughness, 0.0);
    assert!(!run.exercise().show_cube);
    // Held arrows move the light at LIGHT_SPEED (headless: 1/60 s per frame).
    run.script("key l; key 0");
    let start = run.exercise().light.transform.position;
    run.script("down right; frames 30; up right; down shift; down up; frames 30; up up; up shift");
    let moved = run.exercise().light.transform.position - start;
    let expect = vjezba8c::LIGHT_SPEED * 30.0 / 60.0;
    assert!(
        (moved.x - expect).abs() < 0.1 && (moved.z + expect).abs() < 0.1 && moved.y.abs() < 1e-4,
        "{moved}"
    );
    assert_eq!(run.gl_errors(), 0);
}

/// Each key of CONTROLS prints the whole status line once, as it is after the key.
#[test]
fn each_key_prints_the_status_line() {
    let Some(mut run) = testing::run::<Vjezba8c>(Some(checks::SIZE), "key z") else {
        return;
    };
    assert_eq!(run.console(), [run.exercise().status()]);
    assert!(
        run.console()[0].starts_with("z-buffer off, culling on"),
        "{:?}",
        run.console()
    );
    run.script("key z; key t");
    assert_eq!(run.console().len(), 3);
    assert!(
        run.console()[1].starts_with("z-buffer on,"),
        "{:?}",
        run.console()
    );
    assert_eq!(run.console()[2], run.exercise().status());
    assert!(run.console()[2].contains("toon on"), "{:?}", run.console());
}

#[test]
fn key_n_recomputes_normals_and_changes_the_picture() {
    let Some(mut run) = testing::run::<Vjezba8c>(Some(checks::SIZE), "") else {
        return;
    };
    assert!(
        !run.exercise().recomputed_normals(),
        "the head has normals in its file"
    );
    let uploads = run.exercise().shown_mesh().uploads();
    let file = run.image.clone();
    run.script("frames 3");
    assert_eq!(
        run.exercise().shown_mesh().uploads(),
        uploads,
        "nothing is re-sent per frame"
    );
    run.script("key n");
    assert!(run.exercise().recomputed_normals());
    assert_eq!(run.exercise().shown_mesh().uploads(), uploads + 1);
    let changed = file
        .pixels()
        .zip(run.image.pixels())
        .filter(|(a, b)| !testing::near(a.0, b.0, 2))
        .count();
    assert!(
        changed > 0,
        "formula 8.1 normals differ from the file's at the head's sharp edges"
    );
    run.script("key n");
    assert!(!run.exercise().recomputed_normals());
}

#[test]
fn golden_phong_shading() {
    let Some(run) = testing::run::<Vjezba8c>(Some((600, 400)), "") else {
        return;
    };
    assert_golden("vjezba8c", &run.image, Tolerance::default());
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn golden_extras_three_lights_toon_and_rough() {
    let Some(run) = testing::run::<Vjezba8c>(Some((600, 400)), "key l; key x; frames 1") else {
        return;
    };
    assert_golden("vjezba8c-lights", &run.image, Tolerance::default());
    drop(run);
    let Some(run) =
        testing::run::<Vjezba8c>(Some((600, 400)), "key t; key plus; key plus; key plus")
    else {
        return;
    };
    assert_golden("vjezba8c-toon", &run.image, Tolerance::default());
}

/// `cargo xtask bench`, or `cargo test --release -p vjezba8c --test headless -- --ignored
/// --nocapture frame_time`: the head with Phong shading at 1280x720 against an empty frame.
#[test]
#[ignore = "benchmark: run on purpose, prints timings"]
fn frame_time_of_the_head_against_an_empty_frame() {
    testing::report_frame_time::<Vjezba8c>((1280, 720), "", 60);
}

vjezba8c::lab8_key_tests!(PhongShading);

/// Every arrow (and Shift+Up/Down) moves the light by LIGHT_SPEED·dt along its axis and nothing
/// else; with L on the first coloured light moves instead and the white one stays.
#[test]
fn arrows_move_the_light_along_their_axes_at_light_speed() {
    use irg_core::glam::Vec3;
    let Some(mut run) = testing::run::<Vjezba8c>(Some(checks::SIZE), "") else {
        return;
    };
    // 30 headless frames of 1/60 s.
    let step = vjezba8c::LIGHT_SPEED * 30.0 / 60.0;
    let cases = [
        ("down right", "up right", Vec3::X),
        ("down left", "up left", Vec3::NEG_X),
        ("down up", "up up", Vec3::Y),
        ("down down", "up down", Vec3::NEG_Y),
        ("down shift; down up", "up up; up shift", Vec3::NEG_Z),
        ("down shift; down down", "up down; up shift", Vec3::Z),
    ];
    for several in [false, true] {
        if several {
            run.script("key l");
        }
        for (press, release, axis) in cases {
            let d = run.exercise();
            let (white, coloured) = (d.light.transform.position, d.coloured);
            run.script(&format!("{press}; frames 30; {release}"));
            let d = run.exercise();
            let (moved_white, moved) = if several {
                (d.light.transform.position, d.coloured[0].transform.position)
            } else {
                (d.light.transform.position, d.light.transform.position)
            };
            let start = if several {
                coloured[0].transform.position
            } else {
                white
            };
            assert!(
                (moved - start - axis * step).length() < 1e-4,
                "`{press}` (lights {}): moved by {} instead of {}",
                d.lights().len(),
                moved - start,
                axis * step
            );
            if several {
                assert_eq!(moved_white, white, "the white light must stay");
                assert_eq!(
                    d.coloured[1..],
                    coloured[1..],
                    "only the first coloured light moves"
                );
            }
        }
    }
    assert_eq!(run.gl_errors(), 0);
}
