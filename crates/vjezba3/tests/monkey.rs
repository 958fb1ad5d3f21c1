//! Random input against lab 3 (see `irg_core::testing::monkey`): the picked colour, a uniform,
//! stays a colour.

use irg_core::glam::Vec3;
use irg_core::testing::{finite, monkey, sane};
use vjezba3::Vjezba3;

#[test]
fn random_input_keeps_the_colour_of_lab_3_a_colour() {
    for seed in [21, 22, 23] {
        monkey::<Vjezba3>(seed, 300, |run| {
            let picker = &run.exercise().picker;
            finite("picked colour", &picker.color)?;
            sane(
                picker.color.cmpge(Vec3::ZERO).all() && picker.color.cmple(Vec3::ONE).all(),
                || format!("picked colour {} outside 0..1", picker.color),
            )?;
            sane(picker.component < 3, || {
                format!("component {}", picker.component)
            })
        });
    }
}
