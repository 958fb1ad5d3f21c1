//! Random input against lab 2 (see `irg_core::testing::monkey`): a filled polygon has at least
//! three vertices, and every vertex and tested point is a fragment a click could reach.

use irg_core::testing::{monkey, sane, TestRun};
use vjezba2::{Phase, Vjezba2};

fn check(run: &TestRun<Vjezba2>) -> Result<(), String> {
    let lab = run.exercise();
    if matches!(lab.phase, Phase::Filled) {
        sane(lab.vertices.len() >= 3, || {
            format!("filled with {} vertices", lab.vertices.len())
        })?;
    }
    let points = lab.vertices.iter().chain(lab.tested.iter().map(|(p, _)| p));
    for p in points {
        // The monkey's largest drawable is 240x180.
        sane(p.x >= 0 && p.y >= 0 && p.x < 240 && p.y < 180, || {
            format!("point {p} out of reach")
        })?;
    }
    Ok(())
}

#[test]
fn random_input_keeps_lab_2_sane() {
    for seed in [11, 12, 13] {
        monkey::<Vjezba2>(seed, 300, check);
    }
}
