//! The Phong lighting model of lab 8 on the CPU, and the switches every shading method shares.
//!
//! The shaders of vjezba8a/b/c evaluate the same model in GLSL ([`LightingOptions::apply`] sets
//! their uniforms); this file is the reference the tests ([`crate::checks`]) compare the read-back
//! pixels with. What the student writes is the GLSL (`shaders/vjezba8c/lighting.glsl` and each
//! method's shaders), so nothing here is a solution region: like every acceptance test, the
//! reference states what the pixels must be.

use irg_core::gl::Shader;
use irg_core::glam::Vec3;
use irg_core::scene::{Light, LightUniforms, Material};

/// The three terms of the Phong model for one light, per colour channel.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PhongTerms {
    /// Ia * ka.
    pub ambient: Vec3,
    /// Id * kd * max(0, n·l).
    pub diffuse: Vec3,
    /// Is * ks * max(0, r·v)^n.
    pub specular: Vec3,
}

impl PhongTerms {
    /// The sum of the terms that `components` lets through.
    pub fn sum(&self, components: Components) -> Vec3 {
        let m = components.mask();
        self.ambient * m.x + self.diffuse * m.y + self.specular * m.z
    }
}

/// Which terms of the Phong model are shown (figure 8.4 shows each one alone).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Components {
    /// ambient + diffuse + specular.
    #[default]
    All,
    /// Only Ia * ka (figure 8.4a).
    Ambient,
    /// Only the diffuse term (figure 8.4b).
    Diffuse,
    /// Only the specular term (figure 8.4c).
    Specular,
}

impl Components {
    /// 1 or 0 for the ambient, diffuse and specular terms (the shaders' `u_components`).
    pub fn mask(self) -> Vec3 {
        match self {
            Components::All => Vec3::ONE,
            Components::Ambient => Vec3::X,
            Components::Diffuse => Vec3::Y,
            Components::Specular => Vec3::Z,
        }
    }
}

/// How a sum of intensities above 1 (several lights, a bright highlight) becomes a displayable
/// colour. The chapter fixes intensities to [0, 1] but leaves the sum open.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ToneMap {
    /// Each channel cut at 1: exactly the chapter's model wherever the sum stays in range (the
    /// default: one light of lab 8 never leaves the range except in highlights, which saturate to
    /// white as real highlights do). A coloured sum that overflows shifts its hue.
    #[default]
    Clamp,
    /// The colour divided by its largest channel when that exceeds 1: the hue of the sum is kept,
    /// colours in range are untouched.
    Scale,
    /// Reinhard's c / (1 + c) per channel: never saturates, but darkens every colour, also those
    /// one light would show correctly.
    Reinhard,
}

impl ToneMap {
    /// Maps a summed intensity (no channel negative) to [0, 1].
    pub fn apply(self, c: Vec3) -> Vec3 {
        match self {
            ToneMap::Clamp => c.clamp(Vec3::ZERO, Vec3::ONE),
            ToneMap::Scale => c / c.max_element().max(1.0),
            ToneMap::Reinhard => c / (Vec3::ONE + c),
        }
    }

    /// The next mode, for a key that cycles through them.
    pub fn next(self) -> Self {
        match self {
            ToneMap::Clamp => ToneMap::Scale,
            ToneMap::Scale => ToneMap::Reinhard,
            ToneMap::Reinhard => ToneMap::Clamp,
        }
    }

    fn index(self) -> i32 {
        self as i32
    }
}

/// The reflected vector of `l` (unit, from the surface to the light) about the unit normal `n`:
/// r = 2 (n·l) n - l, pointing away from the surface as the chapter takes it.
pub fn reflect(l: Vec3, n: Vec3) -> Vec3 {
    2.0 * n.dot(l) * n - l
}

/// The Phong model for one light, per colour channel, as chapter 8 generalises the book's 9.8:
/// ambient Ia * ka, diffuse Id * kd * max(0, n·l), specular Is * ks * max(0, r·v)^n.
///
/// `n`, `l` (to the light) and `v` (to the eye) are unit vectors. A light behind the surface
/// (n·l <= 0) gives neither diffuse nor specular light (no negative light, and a surface cannot
/// mirror what does not reach it); r·v < 0 (more than 90° apart) gives no specular light.
pub fn phong_terms(light: &Light, material: &Material, n: Vec3, l: Vec3, v: Vec3) -> PhongTerms {
    let ambient = light.ambient * material.ambient;
    let nl = n.dot(l);
    if nl <= 0.0 {
        return PhongTerms {
            ambient,
            ..Default::default()
        };
    }
    PhongTerms {
        ambient,
        diffuse: light.diffuse * material.diffuse * nl,
        specular: light.specular * material.specular * specular_factor(l, n, v, material.shininess),
    }
}

/// max(0, r·v)^n, and 0 (not 0^0) when r·v <= 0, as the shaders compute it (GLSL leaves pow(0, 0)
/// undefined).
fn specular_factor(l: Vec3, n: Vec3, v: Vec3, shininess: f32) -> f32 {
    let rv = reflect(l, n).dot(v);
    if rv > 0.0 {
        rv.powf(shininess)
    } else {
        0.0
    }
}

/// [`phong_terms`] summed: the intensity one light gives, before any tone mapping.
pub fn phong(light: &Light, material: &Material, n: Vec3, l: Vec3, v: Vec3) -> Vec3 {
    phong_terms(light, material, n, l, v).sum(Components::All)
}

/// Steps of the toon shading's diffuse factor (figure 8.7).
pub const TOON_BANDS: f32 = 4.0;
/// How much of the world-space normal (as a colour) the toon shading mixes in (figure 8.7).
pub const TOON_NORMAL_MIX: f32 = 0.25;

/// The switches of lab 8's exercise and its extras that change how a point is lit; the same
/// values go to the shaders as uniforms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightingOptions {
    /// Which terms are shown.
    pub components: Components,
    /// Non-photorealistic shading (figure 8.7): the diffuse factor in [`TOON_BANDS`] steps, the
    /// specular factor only 0 or 1, and the world normal mixed into the colour.
    pub toon: bool,
    /// Surface roughness in [0, 1]: 0 is the chapter's model. Rougher surfaces scatter diffuse
    /// light by Oren–Nayar (σ = roughness radians: flatter shading, less darkening at grazing
    /// angles) and spread the highlight (exponent n·(1 - roughness)², at least 1).
    pub roughness: f32,
    /// How sums above 1 are shown.
    pub tone_map: ToneMap,
}

impl Default for LightingOptions {
    fn default() -> Self {
        LightingOptions {
            components: Components::All,
            toon: false,
            roughness: 0.0,
            tone_map: ToneMap::Clamp,
        }
    }
}

impl LightingOptions {
    /// The terms of one light at a point with these options: [`phong_terms`] when roughness is 0
    /// and toon is off. `n`, `l`, `v` as in [`phong_terms`].
    pub fn terms(
        &self,
        light: &Light,
        material: &Material,
        n: Vec3,
        l: Vec3,
        v: Vec3,
    ) -> PhongTerms {
        let rough = self.roughness.clamp(0.0, 1.0);
        let mut material = *material;
        if rough > 0.0 {
            // Never below 1 (a flat glow), nor raised for a material whose n is below 1.
            material.shininess =
                (material.shininess * (1.0 - rough).powi(2)).max(material.shininess.min(1.0));
        }
        let mut t = phong_terms(light, &material, n, l, v);
        let nl = n.dot(l);
        if nl > 0.0 && rough > 0.0 {
            t.diffuse *= oren_nayar(rough, n, l, v);
        }
        if self.toon && nl > 0.0 {
            // Re-quantise the factors, not the colours, so the material's hue stays.
            let step_diffuse = (nl * TOON_BANDS).ceil() / TOON_BANDS;
            t.diffuse *= step_diffuse / nl;
            let s = specular_factor(l, n, v, material.shininess);
            t.specular = if s > 0.5 {
                light.specular * material.specular
            } else {
                Vec3::ZERO
            };
        }
        t
    }

    /// The displayed colour at a point: the terms of every light summed per channel, tone mapped,
    /// and with toon shading the world normal mixed in. `point`, `normal` and `eye` in world space.
    pub fn shade(
        &self,
        lights: &[Light],
        material: &Material,
        point: Vec3,
        normal: Vec3,
        eye: Vec3,
    ) -> Vec3 {
        let n = normal.normalize_or_zero();
        let v = (eye - point).normalize_or_zero();
        let mut sum = Vec3::ZERO;
        for light in lights {
            let l = (light.transform.position - point).normalize_or_zero();
            sum += self.terms(light, material, n, l, v).sum(self.components);
        }
        let c = self.tone_map.apply(sum);
        if self.toon {
            c.lerp(n * 0.5 + Vec3::splat(0.5), TOON_NORMAL_MIX)
        } else {
            c
        }
    }

    /// Sets the uniforms of the bound shader: `u_components` (mask), `u_toon`, `u_roughness`,
    /// `u_tone_map` (0 clamp, 1 scale, 2 Reinhard).
    pub fn apply(&self, shader: &Shader) {
        shader.set_vec3("u_components", self.components.mask());
        shader.set_bool("u_toon", self.toon);
        shader.set_f32("u_roughness", self.roughness.clamp(0.0, 1.0));
        shader.set_i32("u_tone_map", self.tone_map.index());
    }
}

/// The Oren–Nayar factor that multiplies Lambert's n·l for roughness σ (radians): A + B·max(0,
/// cos(φi - φr))·sin α·tan β. It is 1 for σ = 0.
fn oren_nayar(sigma: f32, n: Vec3, l: Vec3, v: Vec3) -> f32 {
    let s2 = sigma * sigma;
    let a = 1.0 - 0.5 * s2 / (s2 + 0.33);
    let b = 0.45 * s2 / (s2 + 0.09);
    let (nl, nv) = (n.dot(l).clamp(-1.0, 1.0), n.dot(v).clamp(-1.0, 1.0));
    let cos_phi = (l - n * nl)
        .normalize_or_zero()
        .dot((v - n * nv).normalize_or_zero())
        .max(0.0);
    let (ti, tr) = (nl.acos(), nv.max(0.0).acos());
    let (alpha, beta) = (ti.max(tr), ti.min(tr));
    a + b * cos_phi * alpha.sin() * beta.tan()
}

/// Uniform names of up to `N` lights (`u_lights[i].*`) and their count (`u_light_count`), built
/// once so that uploading the lights each frame does not allocate.
#[derive(Debug, Clone)]
pub struct LightArrayUniforms<const N: usize> {
    names: [LightUniforms; N],
}

impl<const N: usize> Default for LightArrayUniforms<N> {
    fn default() -> Self {
        LightArrayUniforms {
            names: std::array::from_fn(|i| LightUniforms::new(&format!("u_lights[{i}]"))),
        }
    }
}

impl<const N: usize> LightArrayUniforms<N> {
    /// Sets the first `lights.len().min(N)` lights and `u_light_count` on the bound shader.
    pub fn apply(&self, shader: &Shader, lights: &[Light]) {
        let count = lights.len().min(N);
        for (light, names) in lights.iter().zip(&self.names) {
            light.apply(shader, names);
        }
        shader.set_i32("u_light_count", count as i32);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use irg_core::scene::Transform;

    fn light() -> Light {
        Light {
            transform: Transform::at(Vec3::new(0.0, 0.0, 5.0)),
            ambient: Vec3::new(0.2, 0.3, 0.4),
            diffuse: Vec3::new(1.0, 0.8, 0.6),
            specular: Vec3::new(1.0, 1.0, 0.5),
        }
    }

    fn material() -> Material {
        Material {
            ambient: Vec3::new(0.5, 0.5, 1.0),
            diffuse: Vec3::new(0.6, 0.5, 0.4),
            specular: Vec3::new(0.4, 0.2, 0.2),
            shininess: 2.0,
        }
    }

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).abs().max_element() < 1e-6
    }

    #[test]
    fn phong_equals_a_hand_computation() {
        // n = z, l at 60° from n in the xz plane, v = z.
        let n = Vec3::Z;
        let l = Vec3::new(3f32.sqrt() / 2.0, 0.0, 0.5);
        let v = Vec3::Z;
        // cos = 0.5; r = 2·0.5·z - l = (-√3/2, 0, 0.5); r·v = 0.5; (r·v)^2 = 0.25.
        let t = phong_terms(&light(), &material(), n, l, v);
        assert!(
            close(t.ambient, Vec3::new(0.1, 0.15, 0.4)),
            "{:?}",
            t.ambient
        );
        assert!(
            close(t.diffuse, Vec3::new(0.3, 0.2, 0.12)),
            "{:?}",
            t.diffuse
        );
        assert!(
            close(t.specular, Vec3::new(0.1, 0.05, 0.025)),
            "{:?}",
            t.specular
        );
        let total = phong(&light(), &material(), n, l, v);
        assert!(close(total, Vec3::new(0.5, 0.4, 0.545)), "{total:?}");
    }

    #[test]
    fn back_lit_and_mirror_away_give_only_what_the_chapter_allows() {
        let (lt, m) = (light(), material());
        // Light behind the surface: ambient only, even if the eye sees the reflection direction.
        let t = phong_terms(
            &lt,
            &m,
            Vec3::Z,
            Vec3::new(0.0, 0.6, -0.8),
            Vec3::new(0.0, -0.6, -0.8),
        );
        assert_eq!((t.diffuse, t.specular), (Vec3::ZERO, Vec3::ZERO));
        assert!(close(t.ambient, lt.ambient * m.ambient));
        // Reflected vector more than 90° from the view vector: no specular, diffuse stays.
        let l = Vec3::new(0.6, 0.0, 0.8);
        let v = Vec3::new(0.9, 0.0, 0.3).normalize();
        assert!(reflect(l, Vec3::Z).dot(v) < 0.0);
        let t = phong_terms(&lt, &m, Vec3::Z, l, v);
        assert_eq!(t.specular, Vec3::ZERO);
        assert!(close(t.diffuse, lt.diffuse * m.diffuse * 0.8));
    }

    #[test]
    fn components_select_terms_and_options_default_to_the_plain_model() {
        let (lt, m) = (light(), material());
        let (n, l, v) = (Vec3::Z, Vec3::new(0.0, 0.6, 0.8), Vec3::new(0.0, -0.6, 0.8));
        let t = phong_terms(&lt, &m, n, l, v);
        assert_eq!(t.sum(Components::Ambient), t.ambient);
        assert_eq!(t.sum(Components::Diffuse), t.diffuse);
        assert_eq!(t.sum(Components::Specular), t.specular);
        assert!(close(
            LightingOptions::default()
                .terms(&lt, &m, n, l, v)
                .sum(Components::All),
            phong(&lt, &m, n, l, v)
        ));
        // shade() with the point, eye and light placed to give the same unit vectors.
        let eye = Vec3::new(0.0, -6.0, 8.0);
        let lt = Light {
            transform: Transform::at(Vec3::new(0.0, 3.0, 4.0)),
            ..lt
        };
        let shaded = LightingOptions::default().shade(&[lt], &m, Vec3::ZERO, n, eye);
        assert!(close(shaded, phong(&lt, &m, n, l, v).min(Vec3::ONE)));
    }

    #[test]
    fn tone_maps_keep_range_and_their_promises() {
        let c = Vec3::new(1.6, 0.8, 0.4);
        assert_eq!(ToneMap::Clamp.apply(c), Vec3::new(1.0, 0.8, 0.4));
        assert!(
            close(ToneMap::Scale.apply(c), Vec3::new(1.0, 0.5, 0.25)),
            "hue kept"
        );
        assert_eq!(
            ToneMap::Scale.apply(Vec3::splat(0.5)),
            Vec3::splat(0.5),
            "in range untouched"
        );
        assert!(ToneMap::Reinhard.apply(c).max_element() < 1.0);
        assert_eq!(ToneMap::Clamp.next().next().next(), ToneMap::Clamp);
    }

    #[test]
    fn roughness_flattens_diffuse_and_widens_the_highlight() {
        let (lt, m) = (
            light(),
            Material {
                shininess: 50.0,
                ..material()
            },
        );
        let n = Vec3::Z;
        let l = Vec3::new(0.0, 0.8, 0.6);
        let v = Vec3::new(0.0, -0.7, 0.714).normalize();
        let smooth = LightingOptions::default();
        let rough = LightingOptions {
            roughness: 0.8,
            ..smooth
        };
        let (ts, tr) = (
            smooth.terms(&lt, &m, n, l, v),
            rough.terms(&lt, &m, n, l, v),
        );
        assert!(
            tr.diffuse.x < ts.diffuse.x,
            "Oren-Nayar darkens the direct term at these angles"
        );
        assert!(
            tr.specular.x > ts.specular.x,
            "a lower exponent spreads the highlight"
        );
        // Backscatter (eye on the light's side) keeps nearly all of Lambert's light; forward
        // scattering loses a third: the retro-reflection that makes rough surfaces look flat.
        let back = Vec3::new(0.0, 0.7, 0.714).normalize();
        let ratio = |v: Vec3| {
            rough.terms(&lt, &m, n, l, v).diffuse.x / smooth.terms(&lt, &m, n, l, v).diffuse.x
        };
        assert!(
            ratio(back) > ratio(v) + 0.2,
            "{} vs {}",
            ratio(back),
            ratio(v)
        );
    }

    #[test]
    fn toon_limits_specular_to_two_values() {
        let (lt, m) = (light(), material());
        let toon = LightingOptions {
            toon: true,
            ..Default::default()
        };
        let n = Vec3::Z;
        for k in 0..50 {
            let a = k as f32 * 0.03;
            let l = Vec3::new(a.sin(), 0.0, a.cos());
            let t = toon.terms(&lt, &m, n, l, Vec3::Z);
            assert!(
                t.specular == Vec3::ZERO || t.specular == lt.specular * m.specular,
                "{:?}",
                t.specular
            );
            let f = t.diffuse.x / (lt.diffuse.x * m.diffuse.x);
            assert!(
                ((f * TOON_BANDS).round() - f * TOON_BANDS).abs() < 1e-4,
                "banded diffuse {f}"
            );
        }
    }
}
