//! Lab 8c: Phong shading. The Phong model is evaluated per fragment with the normal interpolated
//! from the vertices (figure 8.6c): shaders/vjezba8c/phong.vert, phong.frag, lighting.frag.
//!
//! This crate also holds what the three binaries of lab 8 share: [`ShadingDemo`] (scene, camera,
//! lights, keys) is generic over a [`Method`]; vjezba8a and vjezba8b depend on this crate by path
//! and only name their shaders. [`checks`] are the headless checks all three run.

pub mod checks;
mod demo;

pub use demo::{
    coloured_lights, default_camera, white_light, Evaluation, Method, ShadingDemo, CLEAR, CONTROLS,
    CUBE_MODEL, DEFAULT_MODEL, LIGHT_SPEED, ROUGHNESS_STEP,
};

/// Phong shading: per-fragment lighting with interpolated normals.
pub struct PhongShading;

impl Method for PhongShading {
    const TITLE: &'static str = "vjezba8c: Phong shading";
    const SHADERS: &'static [&'static str] = &[
        "vjezba8c/phong.vert",
        "vjezba8c/phong.frag",
        "vjezba8c/lighting.frag",
    ];
    const EVALUATION: Evaluation = Evaluation::PerFragment;
}

/// The exercise of lab 8c.
pub type Vjezba8c = ShadingDemo<PhongShading>;
