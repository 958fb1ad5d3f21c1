//! Random input against lab 5a (see `irg_core::testing::monkey`): the camera, its matrices and
//! every object's transform stay finite, whatever was selected and steered.

use irg_core::testing::{finite, monkey, TestRun};
use vjezba5a::Vjezba5a;

fn check(run: &TestRun<Vjezba5a>) -> Result<(), String> {
    let scene = &run.exercise().scene;
    let (w, h) = run.ctx().size();
    finite("camera", &scene.camera)?;
    finite("projection", &scene.camera.perspective_matrix(w, h))?;
    for (i, o) in scene.renderer.objects.iter().enumerate() {
        finite(&format!("object {i}"), &o.transform)?;
    }
    Ok(())
}

#[test]
fn random_input_keeps_lab_5a_finite() {
    for seed in [51, 52, 53] {
        monkey::<Vjezba5a>(seed, 300, check);
    }
}
