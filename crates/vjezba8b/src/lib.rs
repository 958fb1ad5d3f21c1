//! Lab 8b: Gouraud shading. The vertex normals come in as attribute 1 (formula 8.1 when the file
//! has none), the vertex shader evaluates the whole Phong model per vertex and the fragment shader
//! only passes on the interpolated colour (figure 8.6b): shaders/vjezba8b/gouraud.vert,
//! gouraud.frag, and the Phong model in lighting.vert.
//!
//! The scene, camera, lights and keys are shared by the three binaries of lab 8 and live in
//! vjezba8c ([`vjezba8c::ShadingDemo`]); this crate only names its shaders.

use vjezba8c::{Evaluation, Method, ShadingDemo};

/// Gouraud shading: one evaluation per vertex, colours interpolated.
pub struct GouraudShading;

impl Method for GouraudShading {
    const TITLE: &'static str = "vjezba8b: Gouraud shading";
    const SHADERS: &'static [&'static str] = &[
        "vjezba8b/gouraud.vert",
        "vjezba8b/lighting.vert",
        "vjezba8b/gouraud.frag",
    ];
    const EVALUATION: Evaluation = Evaluation::PerVertex;
}

/// The exercise of lab 8b.
pub type Vjezba8b = ShadingDemo<GouraudShading>;
