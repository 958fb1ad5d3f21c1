//! Lab 5b (chapter 5.2.2): the program of lab 5a with every matrix built by the course's own
//! functions (irg-core `math`: `translate3d`, `scale3d`, `rotate3d`, `look_at`, `frustum`), and a key
//! for the first step of the chapter, figure 5.2b: the view matrix alone, z dropped in the vertex
//! shader.

use irg_core::app::Control;
use irg_core::scene::FpsControls;
use vjezba5a::{Lab5, MatrixSource, Variant, DROP_Z_CONTROL, SCENE_KEYS};

/// Lab 5b's [`Variant`]: our own matrices and the Z key.
pub struct OwnMatrices;

const CONTROLS_5B: [Control; FpsControls::HELP.len() + SCENE_KEYS.len() + 1] =
    irg_core::app::join_controls(&[FpsControls::HELP, SCENE_KEYS, &[DROP_Z_CONTROL]]);

impl Variant for OwnMatrices {
    const TITLE: &'static str = "vjezba5b: our own matrices";
    const CONTROLS: &'static [Control] = &CONTROLS_5B;
    const MATRICES: MatrixSource = MatrixSource::Own;
    const DROP_Z_KEY: bool = true;
}

/// Lab 5b.
pub type Vjezba5b = Lab5<OwnMatrices>;
