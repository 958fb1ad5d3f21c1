//! Lab 5b (chapter 5.2.2): the program of lab 5a with every matrix built by the lab's own
//! functions ([`matrices`]: `translate3d`, `scale3d`, `rotate3d`, `look_at`, `frustum`), and a key
//! for the first step of the chapter, figure 5.2b: the view matrix alone, z dropped in the vertex
//! shader (`shaders/vjezba5b/wire.vert`).
//!
//! vjezba5a's scene calls the builders through [`OWN_BUILDERS`], so lab 5a's program stays free of
//! lab 5b's code while lab 5b reuses all of lab 5a's.

pub mod matrices;

use irg_core::app::Control;
use irg_core::glam::Mat4;
use irg_core::scene::{Camera, FpsControls, Transform};
use vjezba5a::{Builders, Lab5, MatrixSource, Variant, DROP_Z_CONTROL, SCENE_KEYS};

pub use matrices::{frustum, look_at, rotate3d, scale3d, translate3d, InvalidFrustum};

/// The model matrix of a transform from the own operators: M = translate3d * rotate3d * scale3d
/// (column vectors: scale first, then rotate, then move), the rotation as the axis and angle of the
/// transform's orientation.
pub fn model_matrix(t: &Transform) -> Mat4 {
    let (axis, angle) = t.orientation.to_axis_angle();
    translate3d(t.position) * rotate3d(axis, angle) * scale3d(t.scale)
}

/// The projection of lab 5b for a drawable of `width x height`: [`frustum`] of the camera's view
/// volume (its height stays, its width follows the aspect ratio).
///
/// # Errors
/// [`InvalidFrustum`] when the camera's near and far planes describe no view volume.
pub fn camera_frustum(camera: &Camera, width: u32, height: u32) -> Result<Mat4, InvalidFrustum> {
    let [l, r, b, t, n, f] = camera.frustum_bounds(width, height);
    frustum(l, r, b, t, n, f)
}

fn frustum_of_bounds([l, r, b, t, n, f]: [f32; 6]) -> Option<Mat4> {
    frustum(l, r, b, t, n, f).ok()
}

/// The own builders as lab 5a's scene takes them.
pub const OWN_BUILDERS: Builders = Builders {
    look_at,
    frustum: frustum_of_bounds,
    model: model_matrix,
};

/// Lab 5b's [`Variant`]: our own matrices and the Z key.
pub struct OwnMatrices;

const CONTROLS_5B: [Control; FpsControls::HELP.len() + SCENE_KEYS.len() + 1] =
    irg_core::app::join_controls(&[FpsControls::HELP, SCENE_KEYS, &[DROP_Z_CONTROL]]);

impl Variant for OwnMatrices {
    const TITLE: &'static str = "vjezba5b: our own matrices";
    const CONTROLS: &'static [Control] = &CONTROLS_5B;
    const MATRICES: MatrixSource = MatrixSource::Own(OWN_BUILDERS);
    const WIRE_VERTEX_SHADER: &'static str = "vjezba5b/wire.vert";
    const DROP_Z_KEY: bool = true;
}

/// Lab 5b.
pub type Vjezba5b = Lab5<OwnMatrices>;
