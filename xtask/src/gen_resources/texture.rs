//! Small deterministic helpers for procedural textures.

use std::path::Path;

use anyhow::Context as _;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};

/// A greyscale or colour picture of `f32` channels in `[0, 1]`, row 0 at the top as in the file.
pub struct Canvas {
    width: u32,
    height: u32,
    channels: u32,
    data: Vec<f32>,
}

impl Canvas {
    /// Fills a `width x height` canvas by calling `f(x, y)` for every pixel.
    pub fn from_fn<const N: usize>(
        width: u32,
        height: u32,
        mut f: impl FnMut(u32, u32) -> [f32; N],
    ) -> Self {
        let mut data = Vec::with_capacity((width * height) as usize * N);
        for y in 0..height {
            for x in 0..width {
                data.extend_from_slice(&f(x, y));
            }
        }
        Self {
            width,
            height,
            channels: N as u32,
            data,
        }
    }

    /// Channel 0 at `(x, y)`, clamped to the edges.
    pub fn get(&self, x: i64, y: i64) -> f32 {
        let x = x.clamp(0, self.width as i64 - 1) as u32;
        let y = y.clamp(0, self.height as i64 - 1) as u32;
        self.data[((y * self.width + x) * self.channels) as usize]
    }

    /// PNG bytes at maximum compression (deterministic: the encoder has no time stamps).
    pub fn to_png(&self) -> anyhow::Result<Vec<u8>> {
        let bytes: Vec<u8> = self
            .data
            .iter()
            .map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8)
            .collect();
        let colour = match self.channels {
            1 => ExtendedColorType::L8,
            3 => ExtendedColorType::Rgb8,
            n => anyhow::bail!("{n} channels cannot be written as PNG"),
        };
        let mut out = Vec::new();
        PngEncoder::new_with_quality(&mut out, CompressionType::Best, FilterType::Adaptive)
            .write_image(&bytes, self.width, self.height, colour)
            .context("encoding a PNG")?;
        Ok(out)
    }

    /// A tangent-space normal map of this height map (channel 0), OpenGL convention (+y = +v).
    /// `strength` scales the slopes; rows run downwards, so +v is -y in pixel rows.
    pub fn normal_map(&self, strength: f32) -> Canvas {
        Canvas::from_fn(self.width, self.height, |x, y| {
            let (x, y) = (x as i64, y as i64);
            let du = (self.get(x + 1, y) - self.get(x - 1, y)) * 0.5 * strength;
            let dv = (self.get(x, y - 1) - self.get(x, y + 1)) * 0.5 * strength;
            let n = glam::Vec3::new(-du, -dv, 1.0).normalize();
            [n.x * 0.5 + 0.5, n.y * 0.5 + 0.5, n.z * 0.5 + 0.5]
        })
    }
}

/// Writes a file, creating its folder.
pub fn write(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    std::fs::write(path, bytes).with_context(|| format!("writing {}", path.display()))
}

/// A fixed integer hash in `[0, 1)`: the only "randomness" the generator uses, so output never
/// changes between runs or machines.
pub fn hash01(a: u32, b: u32, seed: u32) -> f32 {
    let mut h = a
        .wrapping_mul(0x9E37_79B1)
        .wrapping_add(b.wrapping_mul(0x85EB_CA77))
        .wrapping_add(seed.wrapping_mul(0xC2B2_AE3D));
    h ^= h >> 15;
    h = h.wrapping_mul(0x2C1B_3C6D);
    h ^= h >> 12;
    h = h.wrapping_mul(0x297A_2D39);
    h ^= h >> 15;
    (h >> 8) as f32 / (1u32 << 24) as f32
}

/// Hermite step from 0 at `e0` to 1 at `e1`.
pub fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Linear blend of two colours.
pub fn mix(a: [f32; 3], b: [f32; 3], t: f32) -> [f32; 3] {
    [
        a[0] + (b[0] - a[0]) * t,
        a[1] + (b[1] - a[1]) * t,
        a[2] + (b[2] - a[2]) * t,
    ]
}

/// Scales a colour.
pub fn scale(c: [f32; 3], s: f32) -> [f32; 3] {
    [c[0] * s, c[1] * s, c[2] * s]
}
