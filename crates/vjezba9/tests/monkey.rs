//! Random input against lab 9 (see `irg_core::testing::monkey`): maps switched on and off, the
//! head turned; the camera, the light, the head and the parallax scale stay finite.

use irg_core::testing::{finite, monkey};
use vjezba9::Vjezba9;

#[test]
fn random_input_keeps_lab_9_finite() {
    for seed in [91, 92] {
        monkey::<Vjezba9>(seed, 300, |run| {
            let lab = run.exercise();
            finite("camera", &lab.camera)?;
            finite("light", &lab.light)?;
            finite("head", &lab.head)?;
            finite("parallax scale", &lab.parallax_scale)
        });
    }
}
