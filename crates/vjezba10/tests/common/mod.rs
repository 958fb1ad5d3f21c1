//! What the test files of vjezba10 share: where the camera sees a point, and the ambient-only
//! picture a shadowed fragment must equal.

use image::RgbaImage;
use irg_core::glam::Vec3;
use irg_core::testing::TestRun;
use vjezba10::Vjezba10;

/// The image pixel (origin top-left) where the camera sees a world point, in a picture of `size`.
pub fn pixel_of(ex: &Vjezba10, p: Vec3, (w, h): (u32, u32)) -> (u32, u32) {
    let clip = ex.camera.perspective_matrix(w, h) * ex.camera.view_matrix() * p.extend(1.0);
    let ndc = clip.truncate() / clip.w;
    assert!(
        ndc.x.abs() < 1.0 && ndc.y.abs() < 1.0,
        "{p} is off screen: {ndc}"
    );
    let x = (ndc.x * 0.5 + 0.5) * w as f32;
    let y = (0.5 - ndc.y * 0.5) * h as f32;
    (x as u32, y as u32)
}

/// Renders with every light's diffuse and specular at zero: the ambient term alone. The lights
/// are restored (and rendered) afterwards.
pub fn ambient_only(run: &mut TestRun<Vjezba10>) -> RgbaImage {
    let ex = run.exercise_mut();
    let saved = (ex.white, ex.rgb);
    for s in ex.white.iter_mut().chain(ex.rgb.iter_mut()) {
        s.diffuse = Vec3::ZERO;
        s.specular = Vec3::ZERO;
    }
    run.script("");
    let image = run.image.clone();
    let ex = run.exercise_mut();
    (ex.white, ex.rgb) = saved;
    run.script("");
    image
}
