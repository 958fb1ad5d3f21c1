//! The 3D scene classes of figure 4.4 in Rust form: [`Transform`], [`Mesh`], [`Object`],
//! [`Renderer`], [`Camera`] with [`FpsControls`], [`Light`], [`Material`], [`ShadowMap`], and
//! [`Lines`] for axes, curves and control polygons. (Lab 7's `Curve` and lab 8's CPU Phong model
//! are in the vjezba7 and vjezba8c crates.)

mod camera;
mod lines;
mod material;
mod mesh;
mod renderer;
mod shadow_map;
mod transform;

pub use camera::{Camera, FpsControls, Steer};
pub use lines::Lines;
pub use material::{Light, LightUniforms, Material};
pub use mesh::{
    interleave, merge_meshes, tangent_frames, Mesh, MeshError, NormalFormula, FLOATS_PER_VERTEX,
};
pub use renderer::{DrawStats, MeshId, Object, Renderer};
pub use shadow_map::*;
pub use transform::Transform;
