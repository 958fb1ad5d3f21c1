//! The 3D scene classes of figure 4.4 in Rust form: [`Transform`], [`Mesh`], [`Object`],
//! [`Renderer`], [`Camera`] with [`FpsControls`], [`Light`], [`Material`], and [`Lines`] for axes,
//! curves and control polygons.

mod camera;
mod curve;
mod lighting;
mod lines;
mod material;
mod mesh;
mod renderer;
mod shadow_map;
mod transform;

pub use camera::{Camera, FpsControls, Steer};
pub use curve::*;
pub use lighting::{
    phong, phong_terms, reflect, Components, LightArrayUniforms, LightingOptions, PhongTerms,
    ToneMap, TOON_BANDS, TOON_NORMAL_MIX,
};
pub use lines::Lines;
pub use material::{Light, LightUniforms, Material};
pub use mesh::{interleave, merge_meshes, tangent_frames, Mesh, MeshError, FLOATS_PER_VERTEX};
pub use renderer::{DrawStats, MeshId, Object, Renderer};
pub use shadow_map::*;
pub use transform::Transform;
