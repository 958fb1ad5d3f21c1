//! Lab 8a: constant shading. The geometry shader computes each triangle's normal from its
//! vertices and the Phong model at the triangle's centre, and gives that one colour to all three
//! vertices (figure 8.6a): shaders/vjezba8a/constant.vert, constant.geom, constant.frag, and the
//! Phong model (shaders/vjezba8c/lighting.glsl) linked into the geometry stage.
//!
//! The scene, camera, lights and keys are shared by the three binaries of lab 8 and live in
//! vjezba8c ([`vjezba8c::ShadingDemo`]); this crate only names its shaders.

use irg_core::gl::{ShaderSource, ShaderStage};
use vjezba8c::{Evaluation, Method, ShadingDemo, LIGHTING};

/// Constant (flat) shading: one evaluation per triangle.
pub struct ConstantShading;

impl Method for ConstantShading {
    const TITLE: &'static str = "vjezba8a: constant shading";
    const SHADERS: &'static [ShaderSource<'static>] = &[
        ShaderSource::file("vjezba8a/constant.vert"),
        ShaderSource::file("vjezba8a/constant.geom"),
        // Per triangle: the Phong model in the geometry stage, beside constant.geom.
        ShaderStage::Geometry.file(LIGHTING),
        ShaderSource::file("vjezba8a/constant.frag"),
    ];
    const EVALUATION: Evaluation = Evaluation::PerTriangle;
}

/// The exercise of lab 8a.
pub type Vjezba8a = ShadingDemo<ConstantShading>;
