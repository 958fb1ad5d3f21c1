//! Random input against lab 7 (see `irg_core::testing::monkey`): points added anywhere, flights
//! started and stopped; the camera, the curves' vertices and the flight stay finite.

use irg_core::testing::{finite, monkey, TestRun};
use vjezba7::Vjezba7;

fn check(run: &TestRun<Vjezba7>) -> Result<(), String> {
    let lab = run.exercise();
    finite("camera", &lab.camera)?;
    finite("approximating curve", lab.approximating.vertices())?;
    finite("interpolating curve", lab.interpolating.vertices())?;
    finite("speed", &lab.speed)?;
    lab.flight.map_or(Ok(()), |t| finite("flight", &t))
}

#[test]
fn random_input_keeps_lab_7_finite() {
    for seed in [71, 72, 73] {
        monkey::<Vjezba7>(seed, 300, check);
    }
}
