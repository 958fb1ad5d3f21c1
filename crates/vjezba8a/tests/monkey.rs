//! Random input against lab 8a, constant shading (see `irg_core::testing::monkey`): the camera
//! and every light stay finite.

use irg_core::testing::{finite, monkey};
use vjezba8a::Vjezba8a;

#[test]
fn random_input_keeps_the_lights_of_lab_8a_finite() {
    for seed in [81, 82] {
        monkey::<Vjezba8a>(seed, 300, |run| {
            let lab = run.exercise();
            finite("camera", &lab.camera)?;
            finite("light", &lab.light)?;
            lab.coloured
                .iter()
                .try_for_each(|l| finite("coloured light", l))
        });
    }
}
