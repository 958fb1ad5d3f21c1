//! vjezba8b headless: the vertex shader's colours, interpolated, equal the CPU model at the
//! vertices interpolated; colours vary inside triangles; the keys' checks of vjezba8c::checks with
//! Gouraud shading; a face's centre no brighter than its brightest corner; golden image.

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

vjezba8c::lab8_key_tests!(GouraudShading);

/// The README's claim about key M (the cube): inside a face the colour is interpolated from its
/// corners, so its centre is never brighter than its brightest corner, even with the light placed
/// to put the highlight right at the centre, where Phong shading (vjezba8c, the same scene) shows
/// it far brighter than every corner.
#[test]
fn a_gouraud_faces_centre_is_never_brighter_than_its_brightest_corner() {
    use irg_core::glam::Vec3;
    use irg_core::scene::Material;
    use vjezba8c::ShadingDemo;

    /// The cube's front face (z = 1) seen whole from a little above, the light mirrored about its
    /// normal from the eye (the highlight at the face's centre; its marker out of view), a shiny
    /// material.
    fn setup<M: vjezba8c::Method>(demo: &mut ShadingDemo<M>) {
        demo.camera =
            irg_core::scene::Camera::looking_at(Vec3::new(0.0, 0.6, 5.0), Vec3::ZERO, Vec3::Y);
        let centre = Vec3::Z;
        let to_eye = demo.camera.transform.position - centre;
        let mirrored = Vec3::new(-to_eye.x, -to_eye.y, to_eye.z).normalize();
        demo.light.transform.position = centre + mirrored * 3.0;
        demo.shown_mut().material = Material {
            ambient: Vec3::splat(0.1),
            diffuse: Vec3::splat(0.3),
            specular: Vec3::splat(0.7),
            shininess: 40.0,
        };
    }
    /// Brightness (sum of the channels) at the face's centre and near its four corners (inset by
    /// a tenth of the face towards the centre, to stay inside it).
    fn centre_and_corners<M: vjezba8c::Method>() -> Option<(u32, [u32; 4])> {
        let mut run = testing::run::<ShadingDemo<M>>(Some(checks::SIZE), "key m")?;
        setup(run.exercise_mut());
        run.script("frames 1");
        let demo = run.exercise();
        let (w, h) = checks::SIZE;
        let clip = demo.camera.perspective_matrix(w, h) * demo.camera.view_matrix();
        let brightness = |p: Vec3| {
            let ndc = clip.project_point3(p);
            let x = ((ndc.x * 0.5 + 0.5) * w as f32) as u32;
            let y = ((0.5 - ndc.y * 0.5) * h as f32) as u32;
            run.pixel(x, y)[..3]
                .iter()
                .map(|&c| u32::from(c))
                .sum::<u32>()
        };
        let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .map(|(x, y)| brightness(Vec3::new(x * 0.9, y * 0.9, 1.0)));
        assert_eq!(run.gl_errors(), 0);
        Some((brightness(Vec3::Z), corners))
    }
    let Some((gouraud, corners)) = centre_and_corners::<GouraudShading>() else {
        return;
    };
    let brightest = corners.into_iter().max().unwrap();
    assert!(
        gouraud <= brightest + 3,
        "Gouraud: the centre {gouraud} is brighter than the brightest corner {brightest} ({corners:?})"
    );
    let (phong, phong_corners) = centre_and_corners::<vjezba8c::PhongShading>().unwrap();
    let phong_brightest = phong_corners.into_iter().max().unwrap();
    assert!(
        phong > phong_brightest + 90,
        "the scene must put a highlight at the centre: Phong {phong} vs corners {phong_corners:?}"
    );
    eprintln!(
        "face centre / brightest corner: Gouraud {gouraud} / {brightest}, Phong {phong} / {phong_brightest}"
    );
}
