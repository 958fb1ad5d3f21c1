//! Random input against lab 8c, Phong shading (see `irg_core::testing::monkey`): the camera, the
//! lights and the lighting options (roughness is a uniform) stay finite.

use irg_core::testing::{finite, monkey};
use vjezba8c::Vjezba8c;

#[test]
fn random_input_keeps_lab_8c_finite() {
    for seed in [85, 86, 87] {
        monkey::<Vjezba8c>(seed, 300, |run| {
            let lab = run.exercise();
            finite("camera", &lab.camera)?;
            finite("roughness", &lab.options.roughness)?;
            let lights: Vec<_> = std::iter::once(&lab.light).chain(&lab.coloured).collect();
            lights.into_iter().try_for_each(|l| finite("light", l))
        });
    }
}
