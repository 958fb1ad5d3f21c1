//! Lab 8c: Phong shading. The Phong model is evaluated per fragment with the normal interpolated
//! from the vertices (figure 8.6c): shaders/vjezba8c/phong.vert, phong.frag, and the Phong model
//! in lighting.glsl linked into the fragment stage.
//!
//! This crate also holds what the three binaries of lab 8 share: [`ShadingDemo`] (scene, camera,
//! lights, keys) is generic over a [`Method`]; vjezba8a and vjezba8b depend on this crate by path
//! and only name their shaders; the Phong model itself is one file, [`LIGHTING`], that each links
//! into the stage that lights. [`lighting`] is the same model on the CPU with the switches of the
//! extras ([`LightingOptions`]), the reference of [`checks`], the headless checks all three run.
//! [`normals`] holds the lab's vertex normals by formula 8.1, which labs 8 to 10 give to every
//! mesh they load ([`load_model`]).

pub mod checks;
mod demo;
pub mod lighting;
pub mod normals;

use irg_core::gl::{ShaderSource, ShaderStage};

pub use demo::{
    coloured_lights, default_camera, white_light, Evaluation, Method, ShadingDemo, CLEAR, CONTROLS,
    CUBE_MODEL, DEFAULT_MODEL, LIGHT_SPEED, ROUGHNESS_STEP,
};
pub use lighting::{
    phong, phong_terms, reflect, Components, LightArrayUniforms, LightingOptions, PhongTerms,
    ToneMap, TOON_BANDS, TOON_NORMAL_MIX,
};
pub use normals::{load_model, vertex_normals};

/// The Phong model of lab 8 in GLSL, `shade(point, normal)` and `face_color(id)`, shared by the
/// three programs. Its extension names no stage: each program links it into the stage that lights,
/// e.g. `ShaderStage::Fragment.file(LIGHTING)`.
pub const LIGHTING: &str = "vjezba8c/lighting.glsl";

/// Phong shading: per-fragment lighting with interpolated normals.
pub struct PhongShading;

impl Method for PhongShading {
    const TITLE: &'static str = "vjezba8c: Phong shading";
    const SHADERS: &'static [ShaderSource<'static>] = &[
        ShaderSource::file("vjezba8c/phong.vert"),
        ShaderSource::file("vjezba8c/phong.frag"),
        // Per fragment: the Phong model in the fragment stage.
        ShaderStage::Fragment.file(LIGHTING),
    ];
    const EVALUATION: Evaluation = Evaluation::PerFragment;
}

/// The exercise of lab 8c.
pub type Vjezba8c = ShadingDemo<PhongShading>;
