//! Random input against lab 4 (see `irg_core::testing::monkey`): the shown model, its
//! normalisation and its verdicts stay finite.

use irg_core::testing::{finite, monkey, sane};
use vjezba4::Vjezba4;

#[test]
fn random_input_keeps_lab_4_finite() {
    for seed in [31, 32] {
        monkey::<Vjezba4>(seed, 300, |run| {
            let lab = run.exercise();
            sane(lab.current < lab.models.len(), || {
                format!("model {} of {}", lab.current, lab.models.len())
            })?;
            finite("bounds", &[lab.bounds.min, lab.bounds.max][..])?;
            if let Some(m) = &lab.normalization {
                finite("normalisation", m)?;
            }
            let points: Vec<_> = lab.verdicts.iter().map(|v| v.point).collect();
            finite("tested points", &points)
        });
    }
}
