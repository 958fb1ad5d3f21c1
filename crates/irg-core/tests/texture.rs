//! `Texture` on an offscreen context: every pixel kind uploads and samples as the image shows it,
//! right side up, whatever the width; a missing file gives a warning and a white stand-in.

use std::path::{Path, PathBuf};

use image::{ImageBuffer, Luma, LumaA, Rgb, Rgba};
use irg_core::app::{Ctx, Exercise};
use irg_core::gl::{GlError, GlObject, Shader, ShaderStage, Texture};
use irg_core::glow::{self, HasContext};
use irg_core::testing;

/// Screen pixels per texel: the quad is drawn at this magnification, and texel (x, y) is read
/// back at the centre of its cell.
const SCALE: u32 = 4;

const VERTEX: &str = "#version 330 core
out vec2 uv;
void main() {
    // A triangle strip (0,0) (1,0) (0,1) (1,1) over the whole screen, UV (0,1) at the top-left.
    vec2 p = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));
    uv = p;
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}";

const FRAGMENT: &str = "#version 330 core
uniform sampler2D tex;
in vec2 uv;
out vec4 color;
void main() { color = texture(tex, uv); }";

/// Draws the texture named by the model path of the run over the whole screen, texel for cell.
struct TexturedQuad {
    texture: Texture,
    shader: Shader,
    vao: glow::VertexArray,
}

impl Exercise for TexturedQuad {
    const TITLE: &'static str = "texture test";

    fn new(ctx: &mut Ctx) -> anyhow::Result<Self> {
        let path = ctx
            .model_override()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        let texture = Texture::load_or_fallback(ctx.gl_rc(), &path);
        let shader = Shader::from_sources(
            ctx.gl_rc(),
            &[
                (ShaderStage::Vertex, "quad.vert", VERTEX),
                (ShaderStage::Fragment, "quad.frag", FRAGMENT),
            ],
        )?;
        let gl = ctx.gl();
        // SAFETY: objects of the current context; the strip needs a VAO but no buffers.
        unsafe {
            let vao = gl
                .create_vertex_array()
                .map_err(GlError::creating(GlObject::VertexArray))?;
            texture.bind(0);
            // Exact texels: the test checks values, not filtering.
            gl.tex_parameter_i32(
                glow::TEXTURE_2D,
                glow::TEXTURE_MIN_FILTER,
                glow::NEAREST as i32,
            );
            gl.tex_parameter_i32(
                glow::TEXTURE_2D,
                glow::TEXTURE_MAG_FILTER,
                glow::NEAREST as i32,
            );
            Ok(TexturedQuad {
                texture,
                shader,
                vao,
            })
        }
    }

    fn render(&mut self, ctx: &mut Ctx) {
        let gl = ctx.gl();
        self.shader.bind();
        self.shader.set_i32("tex", 3);
        self.texture.bind(3);
        // SAFETY: draws with objects created in `new`.
        unsafe {
            gl.clear_color(1.0, 0.0, 1.0, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT);
            gl.bind_vertex_array(Some(self.vao));
            gl.draw_arrays(glow::TRIANGLE_STRIP, 0, 4);
        }
    }
}

/// A folder of its own for one test, removed when dropped (also when the test panics).
struct TempDir(tempfile::TempDir);

impl TempDir {
    fn new(name: &str) -> Self {
        let dir = tempfile::Builder::new()
            .prefix(&format!("irg-texture-{name}-"))
            .tempdir()
            .unwrap_or_else(|e| panic!("cannot create a temporary folder: {e}"));
        TempDir(dir)
    }

    fn file(&self, name: &str) -> PathBuf {
        self.0.path().join(name)
    }
}

/// An 8-bit colour per texel, distinct everywhere, so a mirrored or shifted upload shows.
fn colour(x: u32, y: u32) -> [u8; 4] {
    // Red tells the column, green the row; valid for up to 7 x 3 texels.
    [
        (20 + 33 * x) as u8,
        (25 + 70 * y) as u8,
        (230 - 25 * x - 15 * y) as u8,
        (255 - 20 * x - 30 * y) as u8,
    ]
}

/// The same value in 16 bits: v * 257 is exactly v / 255 when normalised, so it reads back as v.
fn wide(v: u8) -> u16 {
    u16::from(v) * 257
}

/// Writes an image with `channels` of `colour` (grey = the red value) at `bits` per channel and
/// returns what each texel must sample as.
fn write_png(path: &Path, (w, h): (u32, u32), channels: u8, bits: u8) -> Vec<[u8; 4]> {
    let saved = match (channels, bits) {
        (1, 8) => ImageBuffer::from_fn(w, h, |x, y| Luma([colour(x, y)[0]])).save(path),
        (2, 8) => {
            ImageBuffer::from_fn(w, h, |x, y| LumaA([colour(x, y)[0], colour(x, y)[3]])).save(path)
        }
        (3, 8) => ImageBuffer::from_fn(w, h, |x, y| {
            Rgb([colour(x, y)[0], colour(x, y)[1], colour(x, y)[2]])
        })
        .save(path),
        (4, 8) => ImageBuffer::from_fn(w, h, |x, y| Rgba(colour(x, y))).save(path),
        (1, 16) => ImageBuffer::from_fn(w, h, |x, y| Luma([wide(colour(x, y)[0])])).save(path),
        (2, 16) => ImageBuffer::from_fn(w, h, |x, y| {
            LumaA([wide(colour(x, y)[0]), wide(colour(x, y)[3])])
        })
        .save(path),
        (3, 16) => ImageBuffer::from_fn(w, h, |x, y| {
            let [r, g, b, _] = colour(x, y).map(wide);
            Rgb([r, g, b])
        })
        .save(path),
        (4, 16) => ImageBuffer::from_fn(w, h, |x, y| Rgba(colour(x, y).map(wide))).save(path),
        other => panic!("no such test image {other:?}"),
    };
    saved.unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let [r, g, b, a] = colour(x, y);
            match channels {
                1 => [r, r, r, 255],
                2 => [r, r, r, a],
                3 => [r, g, b, 255],
                _ => [r, g, b, a],
            }
        })
        .collect()
}

/// Draws the file and checks every texel at the centre of its cell, top-left first.
fn assert_samples(path: &Path, (w, h): (u32, u32), expected: &[[u8; 4]], tolerance: u8) {
    let Some(run) = testing::run_with_model::<TexturedQuad>(
        Some((w * SCALE, h * SCALE)),
        Some(path.to_path_buf()),
        "",
    ) else {
        return;
    };
    let texture = &run.exercise().texture;
    assert_eq!(texture.fallback_reason(), None, "{}", path.display());
    assert_eq!(texture.size(), (w, h));
    for y in 0..h {
        for x in 0..w {
            let got = run.pixel(x * SCALE + SCALE / 2, y * SCALE + SCALE / 2);
            let want = expected[(y * w + x) as usize];
            let close = got
                .iter()
                .zip(&want)
                .all(|(a, b)| a.abs_diff(*b) <= tolerance);
            assert!(
                close,
                "{}: texel ({x},{y}) sampled {got:?}, expected {want:?}",
                path.display()
            );
        }
    }
    assert_eq!(run.gl_errors(), 0, "{}", path.display());
}

#[test]
fn every_channel_count_and_depth_samples_as_the_image_shows() {
    let dir = TempDir::new("formats");
    for bits in [8, 16] {
        for channels in 1..=4 {
            // 3 wide: rows of 3, 6, 9 (8 bit) or 6, 12, 18 (16 bit) bytes, mostly not 4-aligned.
            let path = dir.file(&format!("c{channels}-b{bits}.png"));
            let expected = write_png(&path, (3, 2), channels, bits);
            assert_samples(&path, (3, 2), &expected, 0);
        }
    }
}

#[test]
fn odd_widths_upload_without_row_padding() {
    let dir = TempDir::new("widths");
    for (size, channels) in [
        ((5, 1), 3),
        ((1, 3), 1),
        ((5, 3), 3),
        ((4, 3), 3),
        ((7, 2), 2),
    ] {
        let path = dir.file(&format!("{}x{}-{channels}.png", size.0, size.1));
        let expected = write_png(&path, size, channels, 8);
        assert_samples(&path, size, &expected, 0);
    }
}

#[test]
fn jpeg_loads() {
    let dir = TempDir::new("jpeg");
    let path = dir.file("flat.jpg");
    let (w, h) = (8, 4);
    let colour = [200, 120, 40];
    ImageBuffer::from_pixel(w, h, Rgb(colour))
        .save(&path)
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    let expected = vec![[colour[0], colour[1], colour[2], 255]; (w * h) as usize];
    // JPEG is lossy, even for a flat colour.
    assert_samples(&path, (w, h), &expected, 6);
}

#[test]
fn missing_file_gives_a_warning_and_white() {
    let dir = TempDir::new("missing");
    let path = dir.file("no-such-texture.png");
    let Some(run) = testing::run_with_model::<TexturedQuad>(Some((8, 8)), Some(path.clone()), "")
    else {
        return;
    };
    let texture = &run.exercise().texture;
    let reason = texture
        .fallback_reason()
        .unwrap_or_else(|| panic!("no fallback reason for a missing file"));
    assert!(reason.contains(&path.display().to_string()), "{reason}");
    assert!(reason.contains("not found"), "{reason}");
    assert_eq!(texture.size(), (1, 1));
    assert_eq!(run.pixel(4, 4), [255, 255, 255, 255]);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn a_file_that_is_not_an_image_falls_back_too() {
    let dir = TempDir::new("garbage");
    let path = dir.file("broken.png");
    std::fs::write(&path, b"this is no PNG")
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    let Some(run) = testing::run_with_model::<TexturedQuad>(Some((8, 8)), Some(path.clone()), "")
    else {
        return;
    };
    let reason = run
        .exercise()
        .texture
        .fallback_reason()
        .unwrap_or_default()
        .to_owned();
    assert!(
        reason.contains("cannot be decoded") && reason.contains(&path.display().to_string()),
        "{reason}"
    );
    assert_eq!(run.pixel(0, 0), [255, 255, 255, 255]);
}

#[test]
fn defaults_are_mipmapped_repeating_and_linear() {
    // Any file will do: the test exercise only changes the filters it samples with.
    let dir = TempDir::new("defaults");
    let path = dir.file("missing.png");
    let Some(run) = testing::run_with_model::<TexturedQuad>(Some((4, 4)), Some(path), "") else {
        return;
    };
    let gl = run.ctx().gl_rc();
    // A 2x2 checker of black and white: its 1x1 mip level is the mean grey.
    let checker: Vec<u8> = [0u8, 255, 255, 0]
        .iter()
        .flat_map(|&v| [v, v, v, 255])
        .collect();
    let texture = Texture::from_rgba8(gl, 2, 2, &checker).unwrap_or_else(|e| panic!("{e}"));
    // SAFETY: queries on the texture just made.
    unsafe {
        texture.bind(0);
        let param = |p| gl.get_tex_parameter_i32(glow::TEXTURE_2D, p) as u32;
        assert_eq!(param(glow::TEXTURE_WRAP_S), glow::REPEAT);
        assert_eq!(param(glow::TEXTURE_WRAP_T), glow::REPEAT);
        assert_eq!(param(glow::TEXTURE_MIN_FILTER), glow::LINEAR_MIPMAP_LINEAR);
        assert_eq!(param(glow::TEXTURE_MAG_FILTER), glow::LINEAR);
        let mut level1 = [0u8; 4];
        gl.get_tex_image(
            glow::TEXTURE_2D,
            1,
            glow::RGBA,
            glow::UNSIGNED_BYTE,
            glow::PixelPackData::Slice(Some(&mut level1)),
        );
        assert!(
            level1[..3].iter().all(|&c| c.abs_diff(128) <= 2),
            "mip level 1 is {level1:?}"
        );
        // Uploading rows of 3 bytes must leave the caller's alignment (GL's default 4) as it was.
        let odd = dir.file("odd.png");
        write_png(&odd, (3, 1), 1, 8);
        let _odd = Texture::from_file(gl, &odd).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(gl.get_parameter_i32(glow::UNPACK_ALIGNMENT), 4);
    }
    assert!(matches!(
        Texture::from_rgba8(gl, 3, 2, &[0; 5]),
        Err(irg_core::gl::TextureError::WrongLength { expected: 24, .. })
    ));
    assert!(matches!(
        Texture::from_rgba8(gl, 0, 2, &[]),
        Err(irg_core::gl::TextureError::Empty { .. })
    ));
    assert_eq!(run.gl_errors(), 0);
}
