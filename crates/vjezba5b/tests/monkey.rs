//! Random input against lab 5b, lab 5a with its own matrices (see `irg_core::testing::monkey`):
//! the camera, the frustum built by hand and the objects stay finite.

use irg_core::testing::{finite, monkey};
use vjezba5b::Vjezba5b;

#[test]
fn random_input_keeps_lab_5b_finite() {
    for seed in [54, 55] {
        monkey::<Vjezba5b>(seed, 300, |run| {
            let scene = &run.exercise().scene;
            let (w, h) = run.ctx().size();
            finite("camera", &scene.camera)?;
            // Lab 5b uploads the manual's frustum; at 1x1 or after a zoom it must still exist.
            let frustum = vjezba5b::camera_frustum(&scene.camera, w, h)
                .map_err(|e| format!("frustum: {e}"))?;
            finite("frustum", &frustum)?;
            let transforms: Vec<_> = scene.renderer.objects.iter().map(|o| o.transform).collect();
            transforms.iter().try_for_each(|t| finite("object", t))
        });
    }
}
