//! Lab 8b: Gouraud shading. The vertex normals come in as attribute 1 (formula 8.1 when the file
//! has none), the vertex shader evaluates the whole Phong model per vertex and the fragment shader
//! only passes on the interpolated colour (figure 8.6b): shaders/vjezba8b/gouraud.vert,
//! gouraud.frag, and the Phong model (shaders/vjezba8c/lighting.glsl) linked into the vertex stage.
//!
//! The scene, camera, lights and keys are shared by the three binaries of lab 8 and live in
//! vjezba8c ([`vjezba8c::ShadingDemo`]); this crate only names its shaders.

use irg_core::gl::{ShaderSource, ShaderStage};
use vjezba8c::{Evaluation, Method, ShadingDemo, LIGHTING};

/// Gouraud shading: one evaluation per vertex, colours interpolated.
pub struct GouraudShading;

impl Method for GouraudShading {
    const TITLE: &'static str = "vjezba8b: Gouraud shading";
    const SHADERS: &'static [ShaderSource<'static>] = &[
        ShaderSource::file("vjezba8b/gouraud.vert"),
        // Per vertex: the Phong model in the vertex stage.
        ShaderStage::Vertex.file(LIGHTING),
        ShaderSource::file("vjezba8b/gouraud.frag"),
    ];
    const EVALUATION: Evaluation = Evaluation::PerVertex;
}

/// The exercise of lab 8b.
pub type Vjezba8b = ShadingDemo<GouraudShading>;
