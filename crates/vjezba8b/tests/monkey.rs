//! Random input against lab 8b, Gouraud shading (see `irg_core::testing::monkey`): the camera,
//! its projection at every size and the lights stay finite.

use irg_core::testing::{finite, monkey, TestRun};
use vjezba8b::Vjezba8b;

fn check(run: &TestRun<Vjezba8b>) -> Result<(), String> {
    let lab = run.exercise();
    let (w, h) = run.ctx().size();
    finite("projection", &lab.camera.perspective_matrix(w, h))?;
    finite("camera", &lab.camera)?;
    finite(
        "lights",
        &[lab.light, lab.coloured[0], lab.coloured[1], lab.coloured[2]][..],
    )
}

#[test]
fn random_input_keeps_lab_8b_finite() {
    for seed in [83, 84] {
        monkey::<Vjezba8b>(seed, 300, check);
    }
}
