//! Random input against lab 1 (see `irg_core::testing::monkey`): its segments stay fragments a
//! click could reach and its raster stays whole.

use irg_core::glam::IVec2;
use irg_core::testing::{monkey, sane, TestRun};
use vjezba1::Vjezba1;

fn reachable(p: IVec2) -> bool {
    // No drawable of the monkey is wider than 240 or taller than 180 pixels.
    p.x >= 0 && p.y >= 0 && p.x < 240 && p.y < 180
}

fn check(run: &TestRun<Vjezba1>) -> Result<(), String> {
    let lab = run.exercise();
    let r = &lab.raster;
    sane(
        r.as_bytes().len() == (r.width() * r.height() * 4) as usize,
        || {
            format!(
                "raster {}x{} holds {} bytes",
                r.width(),
                r.height(),
                r.as_bytes().len()
            )
        },
    )?;
    let points = lab
        .segments
        .iter()
        .flat_map(|&(a, b)| [a, b])
        .chain(lab.pending);
    for p in points {
        sane(reachable(p), || {
            format!("segment end {p} no click can make")
        })?;
    }
    Ok(())
}

#[test]
fn random_input_keeps_lab_1_sane() {
    for seed in [1, 2, 3] {
        monkey::<Vjezba1>(seed, 300, check);
    }
}
