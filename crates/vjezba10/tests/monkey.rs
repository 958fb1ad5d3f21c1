//! Random input against lab 10 (see `irg_core::testing::monkey`): fixes, lights and resolutions
//! switched at random; the camera, each spotlight's clip matrix and the bias stay finite.

use irg_core::testing::{finite, monkey, sane};
use vjezba10::Vjezba10;

#[test]
fn random_input_keeps_the_shadows_of_lab_10_finite() {
    for seed in [101, 102] {
        monkey::<Vjezba10>(seed, 300, |run| {
            let lab = run.exercise();
            finite("camera", &lab.camera)?;
            finite("bias", &lab.bias)?;
            sane(lab.resolution > 0, || "a shadow map of no texels".into())?;
            for spot in lab.white.iter().chain(&lab.rgb) {
                finite("spotlight clip matrix", &spot.view.clip_matrix())?;
            }
            Ok(())
        });
    }
}
