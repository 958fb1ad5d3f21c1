//! `Texture` on an offscreen context: every pixel kind uploads and samples as the image shows it,
//! right side up, whatever the width; a missing, corrupt or folder path gives a warning and a white
//! stand-in; an image beyond the driver's limit is scaled down to it.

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

/// Runs the quad exercise on `path` at `size` and returns why the texture is a stand-in.
fn fallback_reason(path: &Path) -> Option<String> {
    let run = testing::run_with_model::<TexturedQuad>(Some((8, 8)), Some(path.to_path_buf()), "")?;
    let texture = &run.exercise().texture;
    let reason = texture
        .fallback_reason()
        .unwrap_or_else(|| panic!("{} gave a real texture", path.display()))
        .to_owned();
    assert_eq!(texture.size(), (1, 1), "{reason}");
    assert_eq!(run.pixel(4, 4), [255, 255, 255, 255], "{reason}");
    assert_eq!(run.gl_errors(), 0, "{reason}");
    assert!(reason.contains(&path.display().to_string()), "{reason}");
    Some(reason)
}

/// The bytes of an encoded image of `w` x `h` flat pixels in the format the extension names.
fn encoded(dir: &TempDir, name: &str, (w, h): (u32, u32)) -> Vec<u8> {
    let path = dir.file(name);
    ImageBuffer::from_fn(w, h, |x, y| {
        Rgb(colour(x % 7, y % 3)[..3].try_into().unwrap())
    })
    .save(&path)
    .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    std::fs::read(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

fn write(path: &Path, bytes: &[u8]) {
    std::fs::write(path, bytes).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
}

#[test]
fn corrupt_png_and_jpeg_files_fall_back_with_a_warning() {
    let dir = TempDir::new("corrupt");
    let png = encoded(&dir, "good.png", (64, 64));
    let jpeg = encoded(&dir, "good.jpg", (64, 64));
    let mut cases = Vec::new();
    // A PNG cut off in its pixel data, and one whose pixel data is overwritten (its CRC fails).
    cases.push(("truncated.png", png[..png.len() / 2].to_vec()));
    let mut scribbled = png.clone();
    let middle = scribbled.len() / 2;
    scribbled[middle..middle + 16].fill(0xA5);
    cases.push(("scribbled.png", scribbled));
    // A PNG signature and nothing else, and a JPEG whose header is cut after its start marker.
    cases.push(("signature.png", png[..8].to_vec()));
    cases.push(("header.jpg", jpeg[..20].to_vec()));
    // A JPEG with its markers overwritten after the start of image.
    let mut broken = jpeg.clone();
    broken[2..200].fill(0x00);
    cases.push(("markers.jpg", broken));
    for (name, bytes) in cases {
        let path = dir.file(name);
        write(&path, &bytes);
        let Some(reason) = fallback_reason(&path) else {
            return;
        };
        assert!(reason.contains("cannot be decoded"), "{name}: {reason}");
    }
}

#[test]
fn a_one_pixel_image_is_a_real_texture() {
    let dir = TempDir::new("one");
    for channels in [1, 3, 4] {
        let path = dir.file(&format!("1x1-{channels}.png"));
        let expected = write_png(&path, (1, 1), channels, 8);
        assert_samples(&path, (1, 1), &expected, 0);
    }
}

#[test]
fn a_folder_as_a_texture_path_falls_back_and_says_so() {
    let dir = TempDir::new("folder");
    let folder = dir.file("textures.png");
    std::fs::create_dir(&folder).unwrap_or_else(|e| panic!("cannot create a folder: {e}"));
    let Some(reason) = fallback_reason(&folder) else {
        return;
    };
    assert!(reason.contains("is a folder"), "{reason}");
}

/// The standard CRC-32 of PNG chunks, so a test can write a header by hand.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// A tiny PNG whose header claims `w` x `h` RGBA8 pixels (no pixel data follows).
fn png_claiming(w: u32, h: u32) -> Vec<u8> {
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut chunk = |kind: &[u8], data: &[u8]| {
        png.extend_from_slice(&(data.len() as u32).to_be_bytes());
        let body: Vec<u8> = kind.iter().chain(data).copied().collect();
        png.extend_from_slice(&body);
        png.extend_from_slice(&crc32(&body).to_be_bytes());
    };
    let mut header = Vec::new();
    header.extend_from_slice(&w.to_be_bytes());
    header.extend_from_slice(&h.to_be_bytes());
    header.extend_from_slice(&[8, 6, 0, 0, 0]);
    chunk(b"IHDR", &header);
    // The decoder looks for pixel data before it checks the size: an empty zlib stream.
    chunk(b"IDAT", &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01]);
    chunk(b"IEND", &[]);
    png
}

#[test]
fn an_image_too_large_for_memory_falls_back_and_gives_its_size() {
    let dir = TempDir::new("huge");
    // 16384x16384 RGBA8 is 1 GiB, beyond the decoder's limit: refused from the header alone, so
    // the test costs nothing. The same holds for a small file claiming 100000x100000.
    for (w, h) in [(16384, 16384), (100_000, 100_000)] {
        let path = dir.file(&format!("{w}x{h}.png"));
        write(&path, &png_claiming(w, h));
        let Some(reason) = fallback_reason(&path) else {
            return;
        };
        assert!(
            reason.contains(&format!("is {w}x{h}, too large to decode")),
            "{reason}"
        );
    }
}

/// `GL_MAX_TEXTURE_SIZE` of the driver the tests run on.
fn max_texture_size() -> Option<u32> {
    let run = testing::run_with_model::<TexturedQuad>(Some((1, 1)), None, "")?;
    // SAFETY: plain query on the run's current context.
    let max = unsafe { run.ctx().gl().get_parameter_i32(glow::MAX_TEXTURE_SIZE) };
    Some(max as u32)
}

#[test]
fn an_image_wider_than_the_driver_allows_is_scaled_down_keeping_its_picture() {
    let Some(max) = max_texture_size() else {
        return;
    };
    let dir = TempDir::new("wide");
    let path = dir.file("wide.png");
    let (w, h) = (max + 1, 2);
    // Left half red, right half blue on the top row; green and white below: a scaled image that
    // lost its orientation or its rows shows.
    let quadrant = |x: u32, y: u32| -> [u8; 3] {
        match (x < w / 2, y == 0) {
            (true, true) => [255, 0, 0],
            (false, true) => [0, 0, 255],
            (true, false) => [0, 255, 0],
            (false, false) => [255, 255, 255],
        }
    };
    ImageBuffer::from_fn(w, h, |x, y| Rgb(quadrant(x, y)))
        .save(&path)
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    let Some(run) = testing::run_with_model::<TexturedQuad>(Some((64, 8)), Some(path.clone()), "")
    else {
        return;
    };
    let texture = &run.exercise().texture;
    assert_eq!(texture.fallback_reason(), None);
    assert_eq!(texture.size(), (max, 2), "scaled to the limit, aspect kept");
    assert_eq!(texture.scaled_from(), Some((w, h)));
    for (x, y, want) in [
        (4, 1, [255, 0, 0]),
        (60, 1, [0, 0, 255]),
        (4, 6, [0, 255, 0]),
        (60, 6, [255, 255, 255]),
    ] {
        let got = run.pixel(x, y);
        assert_eq!(got[..3], want, "pixel ({x},{y})");
    }
    assert_eq!(run.gl_errors(), 0);
}

/// A flat grey PNG of `side` x `side`, written beside `path` and then moved there, so a test
/// that is stopped half way never leaves a broken file for the next run to trust.
fn write_grey_png(path: &Path, side: u32) {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    let partial = path.with_extension(format!("{}.partial", std::process::id()));
    let file = std::fs::File::create(&partial)
        .unwrap_or_else(|e| panic!("cannot create {}: {e}", partial.display()));
    let pixels = vec![200u8; side as usize * side as usize];
    PngEncoder::new_with_quality(
        std::io::BufWriter::new(file),
        CompressionType::Fast,
        // Sub turns each row into 200 and zeros, which the fast compressor squeezes (it encodes
        // runs of zeros only): a small file, written in about a second.
        FilterType::Sub,
    )
    .write_image(&pixels, side, side, image::ExtendedColorType::L8)
    .unwrap_or_else(|e| panic!("cannot write {}: {e}", partial.display()));
    std::fs::rename(&partial, path)
        .unwrap_or_else(|e| panic!("cannot move {} into place: {e}", partial.display()));
}

#[test]
fn an_image_at_the_driver_limit_uploads_as_it_is() {
    let Some(max) = max_texture_size() else {
        return;
    };
    // Grey (one byte a pixel) keeps a 16384x16384 image at 256 MiB; the file is kept in cargo's
    // temporary folder, so it is written once per build folder.
    let side = max.min(16384);
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("grey-{side}.png"));
    let started = std::time::Instant::now();
    if !path.is_file() {
        write_grey_png(&path, side);
    }
    eprintln!("{side}x{side} written in {:?}", started.elapsed());
    let Some(run) = testing::run_with_model::<TexturedQuad>(Some((8, 8)), Some(path.clone()), "")
    else {
        return;
    };
    eprintln!("with the run: {:?}", started.elapsed());
    let texture = &run.exercise().texture;
    assert_eq!(texture.fallback_reason(), None);
    assert_eq!(texture.size(), (side, side));
    assert_eq!(texture.scaled_from(), None);
    assert_eq!(run.pixel(4, 4), [200, 200, 200, 255]);
    assert_eq!(run.gl_errors(), 0);
}
