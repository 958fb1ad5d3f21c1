//! The Phong model's inputs: materials, point lights, and light uniform names built once.
use glam::Vec3;

use super::transform::Transform;
use crate::assets::import::MaterialData;
use crate::gl::Shader;

/// Phong material coefficients (chapter 8): ambient, diffuse and specular reflection per colour
/// channel and the shininess exponent n.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// ka per channel (.mtl `Ka`).
    pub ambient: Vec3,
    /// kd per channel (.mtl `Kd`).
    pub diffuse: Vec3,
    /// ks per channel (.mtl `Ks`).
    pub specular: Vec3,
    /// The exponent n of the specular term (.mtl `Ns`).
    pub shininess: f32,
}

impl Default for Material {
    fn default() -> Self {
        Material::from(&MaterialData::default())
    }
}

impl From<&MaterialData> for Material {
    fn from(m: &MaterialData) -> Self {
        Material {
            ambient: m.ambient,
            diffuse: m.diffuse,
            specular: m.specular,
            shininess: m.shininess.max(0.0),
        }
    }
}

impl Material {
    /// Sets `u_material.ambient`, `.diffuse`, `.specular`, `.shininess` of the bound shader.
    pub fn apply(&self, shader: &Shader) {
        shader.set_vec3("u_material.ambient", self.ambient);
        shader.set_vec3("u_material.diffuse", self.diffuse);
        shader.set_vec3("u_material.specular", self.specular);
        shader.set_f32("u_material.shininess", self.shininess);
    }
}

/// A point light source: a [`Transform`] (only the position matters for a point light) with ambient,
/// diffuse and specular intensities per colour channel (Ia, Id, Is of chapter 8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    /// Where the light is.
    pub transform: Transform,
    /// Ia per channel.
    pub ambient: Vec3,
    /// Id per channel.
    pub diffuse: Vec3,
    /// Is per channel.
    pub specular: Vec3,
}

impl Default for Light {
    fn default() -> Self {
        Light {
            transform: Transform::at(Vec3::new(4.0, 4.0, 4.0)),
            ambient: Vec3::splat(1.0),
            diffuse: Vec3::splat(1.0),
            specular: Vec3::splat(1.0),
        }
    }
}

/// The uniform names of one light in a shader, built once so that setting them each frame does
/// not allocate: `LightUniforms::new("u_light")` or `LightUniforms::new("u_lights[1]")`.
#[derive(Debug, Clone)]
pub struct LightUniforms {
    position: String,
    ambient: String,
    diffuse: String,
    specular: String,
}

impl LightUniforms {
    /// Names `<prefix>.position`, `.ambient`, `.diffuse`, `.specular`.
    pub fn new(prefix: &str) -> Self {
        LightUniforms {
            position: format!("{prefix}.position"),
            ambient: format!("{prefix}.ambient"),
            diffuse: format!("{prefix}.diffuse"),
            specular: format!("{prefix}.specular"),
        }
    }
}

impl Light {
    /// Sets the light's position and intensities on the bound shader.
    pub fn apply(&self, shader: &Shader, names: &LightUniforms) {
        shader.set_vec3(&names.position, self.transform.position);
        shader.set_vec3(&names.ambient, self.ambient);
        shader.set_vec3(&names.diffuse, self.diffuse);
        shader.set_vec3(&names.specular, self.specular);
    }
}
