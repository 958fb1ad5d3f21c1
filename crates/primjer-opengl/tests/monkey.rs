//! Random input against the OpenGL example (see `irg_core::testing::monkey`): at any size, in
//! either layout, its panels' viewports stay inside the drawable.

use irg_core::testing::{monkey, sane};
use primjer_opengl::PrimjerOpenGl;

#[test]
fn random_input_keeps_the_panels_inside() {
    for seed in [201, 202] {
        monkey::<PrimjerOpenGl>(seed, 300, |run| {
            let (w, h) = run.ctx().size();
            for v in run.exercise().viewports((w, h)) {
                let inside =
                    v.x >= 0 && v.y >= 0 && v.x + v.width <= w as i32 && v.y + v.height <= h as i32;
                sane(inside && v.width >= 0 && v.height >= 0, || {
                    format!("viewport {v:?} in {w}x{h}")
                })?;
            }
            Ok(())
        });
    }
}
