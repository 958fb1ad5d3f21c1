//! Random input against lab 6 (see `irg_core::testing::monkey`): culling on any key, the camera
//! and the objects stay finite.

use irg_core::testing::{finite, monkey};
use vjezba6::Vjezba6;

#[test]
fn random_input_keeps_lab_6_finite() {
    for seed in [61, 62] {
        monkey::<Vjezba6>(seed, 300, |run| {
            let scene = &run.exercise().scene;
            finite("camera", &scene.camera)?;
            for o in &scene.renderer.objects {
                finite("object", &o.transform)?;
            }
            Ok(())
        });
    }
}
