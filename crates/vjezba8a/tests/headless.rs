//! vjezba8a headless: the geometry shader's colour per triangle equals the CPU model at the
//! triangle's centre, one colour per triangle, random face colours, the keys' checks of
//! vjezba8c::checks with constant shading, golden image.

use irg_core::testing::{self, assert_golden, Tolerance};
use vjezba8a::{ConstantShading, Vjezba8a};
use vjezba8c::checks::{self, option_variants};

#[test]
fn geometry_shader_equals_the_cpu_model_at_each_triangles_centre() {
    for (name, options, several) in option_variants() {
        let compared = checks::assert_quad_matches_cpu::<ConstantShading>(|demo| {
            demo.options = options;
            demo.several_lights = several;
        });
        eprintln!("{name}: {compared} pixels compared");
    }
}

#[test]
fn back_lit_surface_gets_only_ambient_light() {
    checks::assert_back_lit_is_ambient_only::<ConstantShading>();
}

#[test]
fn one_colour_per_triangle() {
    // The quad's two triangles: every pixel inside one of them has the same colour, and the two
    // triangles differ (their centres see the light under different angles).
    let Some(mut run) = checks::run_on::<Vjezba8a>(checks::quad_model(), "") else {
        return;
    };
    checks::quad_scene(run.exercise_mut());
    run.script("frames 1");
    // Lower-right triangle (1, -1) corner side and upper-left side, away from the diagonal.
    let lower: Vec<[u8; 4]> = [(130, 140), (150, 120), (160, 160), (120, 150)]
        .map(|(x, y)| run.pixel(x, y))
        .to_vec();
    let upper: Vec<[u8; 4]> = [(60, 50), (80, 70), (40, 40), (50, 80)]
        .map(|(x, y)| run.pixel(x, y))
        .to_vec();
    assert!(lower.iter().all(|p| *p == lower[0]), "{lower:?}");
    assert!(upper.iter().all(|p| *p == upper[0]), "{upper:?}");
    assert_ne!(lower[0], upper[0]);
    // Key R: random colours per face, still one per triangle, and different from the lit ones.
    run.script("key r");
    let random: Vec<[u8; 4]> = [(130, 140), (150, 120), (60, 50), (80, 70)]
        .map(|(x, y)| run.pixel(x, y))
        .to_vec();
    assert_eq!(random[0], random[1]);
    assert_eq!(random[2], random[3]);
    assert_ne!(random[0], random[2]);
    assert_ne!(random[0], lower[0]);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn few_colours_on_the_sphere() {
    let Some(n) = checks::distinct_colours_on_sphere::<ConstantShading>() else {
        return;
    };
    assert!(
        n <= 12,
        "constant shading shows {n} colours in a 24x24 block (one per triangle expected)"
    );
}

#[test]
fn golden_constant_shading() {
    let Some(run) = testing::run::<Vjezba8a>(Some((600, 400)), "") else {
        return;
    };
    assert_golden("vjezba8a", &run.image, Tolerance::default());
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn golden_random_face_colours_without_z_buffer() {
    // Figure 8.1b: faces in random colours, back faces culled, no z-buffer.
    let Some(run) = testing::run::<Vjezba8a>(Some((600, 400)), "key r; key z") else {
        return;
    };
    assert_golden("vjezba8a-random-no-z", &run.image, Tolerance::default());
}

vjezba8c::lab8_key_tests!(ConstantShading);
