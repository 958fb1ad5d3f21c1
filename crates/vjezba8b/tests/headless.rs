//! vjezba8b headless: the vertex shader's colours, interpolated, equal the CPU model at the
//! vertices interpolated; colours vary inside triangles; golden image.

use irg_core::testing::{self, assert_golden, Tolerance};
use vjezba8b::{GouraudShading, Vjezba8b};
use vjezba8c::checks::{self, option_variants};

#[test]
fn vertex_shader_equals_the_cpu_model_interpolated() {
    for (name, options, several) in option_variants() {
        let compared = checks::assert_quad_matches_cpu::<GouraudShading>(|demo| {
            demo.options = options;
            demo.several_lights = several;
        });
        eprintln!("{name}: {compared} pixels compared");
    }
}

#[test]
fn back_lit_surface_gets_only_ambient_light() {
    checks::assert_back_lit_is_ambient_only::<GouraudShading>();
}

#[test]
fn gouraud_colours_vary_inside_triangles() {
    let Some(n) = checks::distinct_colours_on_sphere::<GouraudShading>() else {
        return;
    };
    assert!(n > 40, "only {n} colours in a 24x24 block of the sphere");
}

#[test]
fn golden_gouraud_shading() {
    let Some(run) = testing::run::<Vjezba8b>(Some((600, 400)), "") else {
        return;
    };
    assert_golden("vjezba8b", &run.image, Tolerance::default());
    assert_eq!(run.gl_errors(), 0);
}

/// The normal matrix (mat3(transpose(inverse(model))), the chapter's hint) with a model that is
/// turned and scaled non-uniformly: the colours are those of the surface's true normal.
#[test]
fn normals_stay_true_under_a_non_uniform_scale() {
    let compared = checks::assert_normal_matrix_keeps_normals_true::<GouraudShading>();
    eprintln!("{compared} pixels compared");
}
