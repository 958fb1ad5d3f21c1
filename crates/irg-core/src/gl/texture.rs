//! 2D textures from image files (PNG, JPEG) or generated pixels.
//!
//! The v convention is decided here, once: the import keeps OBJ's UVs (`v` up, origin at the
//! bottom-left of the image, see [`crate::assets::import`]), so every upload flips the rows and
//! texture row 0 is the image's bottom row. `texture(sampler, uv)` then needs no `1 - v`, and the
//! image's top-left pixel is sampled at UV (0, 1).

use std::fmt;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use glow::HasContext;
use image::imageops::FilterType;
use image::{ColorType, DynamicImage, ImageError, ImageReader, RgbaImage};

use super::{flip_rows, GlError, GlObject};

/// Why a texture could not be made. Every message names the file (or says it was generated data).
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    /// Nothing exists at the path.
    #[error("texture file not found: {path} (check the name and folder; .mtl paths are relative to the model)")]
    NotFound {
        /// The path that was tried.
        path: PathBuf,
    },
    /// The path exists but cannot be opened (a folder, no permission).
    #[error("cannot open texture file {path}: {source}")]
    Unreadable {
        /// The path that was tried.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
    /// The path is a folder: a `.mtl` or a lab named a folder where it meant a file in it.
    #[error("texture path {path} is a folder, not an image file")]
    Folder {
        /// The path that was tried.
        path: PathBuf,
    },
    /// The decoded pixels would need more memory than the decoder allows (a guard against files
    /// that claim a huge size); GL could not hold such a texture either.
    #[error("texture file {path} is {width}x{height}, too large to decode in memory; scale it down (a lab needs at most 4096x4096)")]
    TooLargeToDecode {
        /// The path of the file.
        path: PathBuf,
        /// Width in pixels, from the file's header.
        width: u32,
        /// Height in pixels, from the file's header.
        height: u32,
    },
    /// The file is not an image `image` can decode.
    #[error("texture file {path} cannot be decoded: {source} (PNG and JPEG are supported)")]
    Decode {
        /// The path of the file.
        path: PathBuf,
        /// The decoder's message.
        #[source]
        source: image::ImageError,
    },
    /// A width or height of zero: GL would make an incomplete texture that samples as black.
    #[error("texture {what} has no pixels ({width}x{height})")]
    Empty {
        /// The file, or "generated data".
        what: String,
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    /// Larger than `GL_MAX_TEXTURE_SIZE` of this driver. Files and generated data are scaled down
    /// to fit before the upload, so this only guards the upload itself.
    #[error("texture {what} is {width}x{height}, larger than this GPU's limit of {max}x{max}; scale it down")]
    TooLarge {
        /// The file, or "generated data".
        what: String,
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
        /// `GL_MAX_TEXTURE_SIZE`.
        max: u32,
    },
    /// Generated pixel data whose length does not match its size.
    #[error("{len} bytes given for a {width}x{height} RGBA8 texture, which needs {expected}")]
    WrongLength {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
        /// Bytes given.
        len: usize,
        /// Bytes needed (width * height * 4).
        expected: usize,
    },
    /// GL refused to create the texture object (typically a lost context).
    #[error(transparent)]
    Gl(#[from] GlError),
}

/// How one kind of pixel goes to `glTexImage2D`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct PixelLayout {
    internal_format: u32,
    format: u32,
    ty: u32,
    bytes_per_pixel: usize,
    /// Where sampling takes R, G, B and A from; one- and two-channel formats would otherwise
    /// sample as red (and green) instead of grey.
    swizzle: Option<[u32; 4]>,
}

impl PixelLayout {
    const RGBA8: Self = Self::new(glow::RGBA8, glow::RGBA, glow::UNSIGNED_BYTE, 4);

    const fn new(internal_format: u32, format: u32, ty: u32, bytes_per_pixel: usize) -> Self {
        PixelLayout {
            internal_format,
            format,
            ty,
            bytes_per_pixel,
            swizzle: None,
        }
    }

    /// The layout of an image `image` decoded; `None` for kinds that are converted to RGBA8 first.
    fn for_color(color: ColorType) -> Option<Self> {
        let grey = Some([glow::RED, glow::RED, glow::RED, glow::ONE]);
        let grey_alpha = Some([glow::RED, glow::RED, glow::RED, glow::GREEN]);
        let (b, s) = (glow::UNSIGNED_BYTE, glow::UNSIGNED_SHORT);
        let layout = match color {
            ColorType::L8 => PixelLayout {
                swizzle: grey,
                ..Self::new(glow::R8, glow::RED, b, 1)
            },
            ColorType::La8 => PixelLayout {
                swizzle: grey_alpha,
                ..Self::new(glow::RG8, glow::RG, b, 2)
            },
            ColorType::Rgb8 => Self::new(glow::RGB8, glow::RGB, b, 3),
            ColorType::Rgba8 => Self::new(glow::RGBA8, glow::RGBA, b, 4),
            ColorType::L16 => PixelLayout {
                swizzle: grey,
                ..Self::new(glow::R16, glow::RED, s, 2)
            },
            ColorType::La16 => PixelLayout {
                swizzle: grey_alpha,
                ..Self::new(glow::RG16, glow::RG, s, 4)
            },
            ColorType::Rgb16 => Self::new(glow::RGB16, glow::RGB, s, 6),
            ColorType::Rgba16 => Self::new(glow::RGBA16, glow::RGBA, s, 8),
            _ => return None,
        };
        Some(layout)
    }
}

/// A 2D texture: mipmapped, repeating, linearly filtered. Deleted when dropped.
pub struct Texture {
    gl: Rc<glow::Context>,
    raw: glow::Texture,
    size: (u32, u32),
    fallback_reason: Option<String>,
    scaled_from: Option<(u32, u32)>,
}

impl fmt::Debug for Texture {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Texture")
            .field("raw", &self.raw)
            .field("size", &self.size)
            .field("fallback_reason", &self.fallback_reason)
            .field("scaled_from", &self.scaled_from)
            .finish()
    }
}

impl Texture {
    /// Loads a PNG or JPEG file (the format is guessed from the content, not the extension).
    ///
    /// Grey and grey+alpha images become one- and two-channel textures that sample as grey;
    /// 16-bit images keep their 16 bits. An image larger than `GL_MAX_TEXTURE_SIZE` is scaled
    /// down to fit, keeping its aspect ratio, with a warning ([`Texture::scaled_from`]).
    pub fn from_file(gl: &Rc<glow::Context>, path: &Path) -> Result<Texture, TextureError> {
        // A folder opens as a file on Unix and only fails when read, with a message about
        // decoding; say what is wrong instead.
        if path.is_dir() {
            return Err(TextureError::Folder {
                path: path.to_path_buf(),
            });
        }
        let image = decode(path)?;
        let what = path.display().to_string();
        // Float images (not produced by PNG or JPEG) are narrowed to what the labs sample.
        let image = match PixelLayout::for_color(image.color()) {
            Some(_) => image,
            None => DynamicImage::ImageRgba8(image.to_rgba8()),
        };
        Self::fit_and_upload(gl, &what, image)
    }

    /// A texture from generated RGBA8 pixels, rows top first as in an image file (the layout of
    /// `image::RgbaImage::as_raw`), so generated data and a saved PNG of it sample the same.
    pub fn from_rgba8(
        gl: &Rc<glow::Context>,
        width: u32,
        height: u32,
        rgba: &[u8],
    ) -> Result<Texture, TextureError> {
        let expected = width as usize * height as usize * 4;
        if rgba.len() != expected {
            return Err(TextureError::WrongLength {
                width,
                height,
                len: rgba.len(),
                expected,
            });
        }
        if fitted_size((width, height), max_texture_size(gl)).is_some() {
            // Rare (a generated texture beyond the driver's limit), so the copy is affordable.
            if let Some(image) = RgbaImage::from_raw(width, height, rgba.to_vec()) {
                let image = DynamicImage::ImageRgba8(image);
                return Self::fit_and_upload(gl, "generated data", image);
            }
        }
        Self::upload(
            gl,
            "generated data",
            (width, height),
            PixelLayout::RGBA8,
            rgba,
        )
    }

    /// A 1x1 texture of one colour, e.g. white to stand in for a missing map.
    pub fn solid(gl: &Rc<glow::Context>, rgba: [u8; 4]) -> Result<Texture, TextureError> {
        Self::from_rgba8(gl, 1, 1, &rgba)
    }

    /// [`Texture::from_file`], or a 1x1 white stand-in when the file is missing or unreadable, so
    /// the model still renders with its material colour (white times Kd is Kd). The failure is
    /// logged as a warning naming the path and kept in [`Texture::fallback_reason`].
    ///
    /// # Panics
    /// Only if GL cannot create even the 1x1 texture, which means the context is gone.
    pub fn load_or_fallback(gl: &Rc<glow::Context>, path: &Path) -> Texture {
        match Self::from_file(gl, path) {
            Ok(texture) => texture,
            Err(e) => {
                let reason = format!("{e}; using a 1x1 white texture instead");
                log::warn!("{reason}");
                let mut texture = Self::solid(gl, [255; 4])
                    .unwrap_or_else(|e| panic!("no stand-in texture for {}: {e}", path.display()));
                texture.fallback_reason = Some(reason);
                texture
            }
        }
    }

    /// The image's own size when it was larger than `GL_MAX_TEXTURE_SIZE` and was scaled down to
    /// [`Texture::size`]; `None` when it is uploaded at its own size.
    pub fn scaled_from(&self) -> Option<(u32, u32)> {
        self.scaled_from
    }

    /// Why this is a stand-in ([`Texture::load_or_fallback`] failed to load the file), or `None`
    /// for a real texture.
    pub fn fallback_reason(&self) -> Option<&str> {
        self.fallback_reason.as_deref()
    }

    /// Binds the texture to texture unit `unit` (`glActiveTexture(GL_TEXTURE0 + unit)`); set the
    /// sampler uniform to the same `unit`.
    pub fn bind(&self, unit: u32) {
        // SAFETY: binds a live texture of this context.
        unsafe {
            self.gl.active_texture(glow::TEXTURE0 + unit);
            self.gl.bind_texture(glow::TEXTURE_2D, Some(self.raw));
        }
    }

    /// The GL object, for calls this wrapper does not offer (other filters, `glTexSubImage2D`).
    pub fn raw(&self) -> glow::Texture {
        self.raw
    }

    /// Width and height in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Scales `image` down to the driver's limit if it is larger, with a warning naming `what`,
    /// and uploads it. `image` has a [`PixelLayout`].
    fn fit_and_upload(
        gl: &Rc<glow::Context>,
        what: &str,
        image: DynamicImage,
    ) -> Result<Texture, TextureError> {
        let layout = PixelLayout::for_color(image.color()).unwrap_or(PixelLayout::RGBA8);
        let original = (image.width(), image.height());
        let max = max_texture_size(gl);
        let (image, scaled_from) = match fitted_size(original, max) {
            Some(fitted) => {
                log::warn!("{}", scaled_message(what, original, fitted, max));
                // Triangle: averages the texels it drops, unlike Nearest, at a fraction of the
                // cost of Lanczos on images this large.
                let scaled = image.resize_exact(fitted.0, fitted.1, FilterType::Triangle);
                (scaled, Some(original))
            }
            None => (image, None),
        };
        let mut texture = Self::upload(
            gl,
            what,
            (image.width(), image.height()),
            layout,
            image.as_bytes(),
        )?;
        texture.scaled_from = scaled_from;
        Ok(texture)
    }

    /// Flips `top_first` and uploads it with mipmaps; `what` names the source in errors.
    fn upload(
        gl: &Rc<glow::Context>,
        what: &str,
        (width, height): (u32, u32),
        layout: PixelLayout,
        top_first: &[u8],
    ) -> Result<Texture, TextureError> {
        if width == 0 || height == 0 {
            return Err(TextureError::Empty {
                what: what.to_owned(),
                width,
                height,
            });
        }
        let max = max_texture_size(gl);
        if width > max || height > max {
            return Err(TextureError::TooLarge {
                what: what.to_owned(),
                width,
                height,
                max,
            });
        }
        let row_len = width as usize * layout.bytes_per_pixel;
        let pixels = flip_rows(top_first, row_len);
        // SAFETY: `pixels` holds exactly width * height pixels of `layout` with rows of `row_len`
        // bytes and no padding, which UNPACK_ALIGNMENT 1 tells GL when rows are not 4-aligned.
        // The previous binding and alignment are restored so the caller's state is untouched.
        unsafe {
            let raw = gl
                .create_texture()
                .map_err(GlError::creating(GlObject::Texture))?;
            let previous = gl.get_parameter_texture(glow::TEXTURE_BINDING_2D);
            let alignment = gl.get_parameter_i32(glow::UNPACK_ALIGNMENT);
            gl.bind_texture(glow::TEXTURE_2D, Some(raw));
            if !row_len.is_multiple_of(4) {
                gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 1);
            }
            gl.tex_image_2d(
                glow::TEXTURE_2D,
                0,
                layout.internal_format as i32,
                width as i32,
                height as i32,
                0,
                layout.format,
                layout.ty,
                glow::PixelUnpackData::Slice(Some(&pixels)),
            );
            gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, alignment);
            if let Some(swizzle) = layout.swizzle {
                gl.tex_parameter_i32_slice(
                    glow::TEXTURE_2D,
                    glow::TEXTURE_SWIZZLE_RGBA,
                    &swizzle.map(|c| c as i32),
                );
            }
            gl.generate_mipmap(glow::TEXTURE_2D);
            gl.tex_parameter_i32(glow::TEXTURE_2D, glow::TEXTURE_WRAP_S, glow::REPEAT as i32);
            gl.tex_parameter_i32(glow::TEXTURE_2D, glow::TEXTURE_WRAP_T, glow::REPEAT as i32);
            gl.tex_parameter_i32(
                glow::TEXTURE_2D,
                glow::TEXTURE_MIN_FILTER,
                glow::LINEAR_MIPMAP_LINEAR as i32,
            );
            gl.tex_parameter_i32(
                glow::TEXTURE_2D,
                glow::TEXTURE_MAG_FILTER,
                glow::LINEAR as i32,
            );
            gl.bind_texture(glow::TEXTURE_2D, previous);
            Ok(Texture {
                gl: Rc::clone(gl),
                raw,
                size: (width, height),
                fallback_reason: None,
                scaled_from: None,
            })
        }
    }
}

/// Decodes `path`, telling a file too large for memory apart from one that is not an image.
fn decode(path: &Path) -> Result<DynamicImage, TextureError> {
    let open = || {
        ImageReader::open(path).map_err(|source| match source.kind() {
            std::io::ErrorKind::NotFound => TextureError::NotFound {
                path: path.to_path_buf(),
            },
            _ => TextureError::Unreadable {
                path: path.to_path_buf(),
                source,
            },
        })
    };
    let decode_error = |source| TextureError::Decode {
        path: path.to_path_buf(),
        source,
    };
    let image = open()?
        .with_guessed_format()
        .map_err(|e| decode_error(ImageError::IoError(e)))?
        .decode();
    match image {
        Ok(image) => Ok(image),
        // The decoder's own limit (512 MiB) keeps a small file that claims a huge size from
        // exhausting memory; the header it read is enough to say how large it is.
        Err(ImageError::Limits(limit)) => {
            let header = open()?
                .with_guessed_format()
                .map_err(|e| decode_error(ImageError::IoError(e)))?;
            match header.into_dimensions() {
                Ok((width, height)) => Err(TextureError::TooLargeToDecode {
                    path: path.to_path_buf(),
                    width,
                    height,
                }),
                Err(_) => Err(decode_error(ImageError::Limits(limit))),
            }
        }
        Err(e) => Err(decode_error(e)),
    }
}

/// `GL_MAX_TEXTURE_SIZE`, at least 1 so a broken driver cannot make every size "too large" by 0.
fn max_texture_size(gl: &glow::Context) -> u32 {
    // SAFETY: plain query.
    let max = unsafe { gl.get_parameter_i32(glow::MAX_TEXTURE_SIZE) };
    u32::try_from(max).unwrap_or(0).max(1)
}

/// The size `size` is scaled down to so that no side exceeds `max`, keeping the aspect ratio and
/// at least one pixel per side; `None` when it already fits.
fn fitted_size((width, height): (u32, u32), max: u32) -> Option<(u32, u32)> {
    let longest = width.max(height);
    if longest <= max {
        return None;
    }
    let side = |v: u32| {
        let scaled = (u64::from(v) * u64::from(max) + u64::from(longest) / 2) / u64::from(longest);
        // The longest side becomes exactly `max`, so the result fits in u32.
        (scaled as u32).clamp(1, max)
    };
    Some((side(width), side(height)))
}

fn scaled_message(what: &str, (w, h): (u32, u32), (nw, nh): (u32, u32), max: u32) -> String {
    format!(
        "texture {what} is {w}x{h}, larger than this driver's limit of {max}x{max}; scaled down to {nw}x{nh}"
    )
}

impl Drop for Texture {
    fn drop(&mut self) {
        // SAFETY: the texture belongs to this context and is not used after this.
        unsafe { self.gl.delete_texture(self.raw) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_decoded_kind_has_a_layout_of_its_channels() {
        let cases = [
            (ColorType::L8, glow::R8, glow::RED, glow::UNSIGNED_BYTE),
            (ColorType::La8, glow::RG8, glow::RG, glow::UNSIGNED_BYTE),
            (ColorType::Rgb8, glow::RGB8, glow::RGB, glow::UNSIGNED_BYTE),
            (
                ColorType::Rgba8,
                glow::RGBA8,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
            ),
            (ColorType::L16, glow::R16, glow::RED, glow::UNSIGNED_SHORT),
            (ColorType::La16, glow::RG16, glow::RG, glow::UNSIGNED_SHORT),
            (
                ColorType::Rgb16,
                glow::RGB16,
                glow::RGB,
                glow::UNSIGNED_SHORT,
            ),
            (
                ColorType::Rgba16,
                glow::RGBA16,
                glow::RGBA,
                glow::UNSIGNED_SHORT,
            ),
        ];
        for (color, internal, format, ty) in cases {
            let l =
                PixelLayout::for_color(color).unwrap_or_else(|| panic!("{color:?} has no layout"));
            assert_eq!(
                (l.internal_format, l.format, l.ty),
                (internal, format, ty),
                "{color:?}"
            );
            assert_eq!(
                l.bytes_per_pixel,
                color.bytes_per_pixel() as usize,
                "{color:?}"
            );
            // One- and two-channel textures must sample as grey, the others as they are.
            assert_eq!(l.swizzle.is_some(), color.channel_count() <= 2, "{color:?}");
        }
        assert_eq!(PixelLayout::for_color(ColorType::Rgb32F), None);
    }

    #[test]
    fn sizes_beyond_the_limit_keep_their_aspect_and_at_least_one_pixel() {
        assert_eq!(fitted_size((16384, 16384), 16384), None);
        assert_eq!(fitted_size((1, 1), 16384), None);
        assert_eq!(fitted_size((32768, 4), 16384), Some((16384, 2)));
        assert_eq!(fitted_size((16385, 2), 16384), Some((16384, 2)));
        assert_eq!(fitted_size((2, 16385), 16384), Some((2, 16384)));
        assert_eq!(fitted_size((100_000, 1), 16384), Some((16384, 1)));
        assert_eq!(fitted_size((1, u32::MAX), 16384), Some((1, 16384)));
        assert_eq!(fitted_size((3000, 2000), 1024), Some((1024, 683)));
        let message = scaled_message("a/b.png", (32768, 4), (16384, 2), 16384);
        assert_eq!(
            message,
            "texture a/b.png is 32768x4, larger than this driver's limit of 16384x16384; scaled down to 16384x2"
        );
    }

    #[test]
    fn rows_are_flipped_and_pixels_kept() {
        let rows = [1u8, 2, 3, 4, 5, 6, 7, 8, 9];
        assert_eq!(flip_rows(&rows, 3), vec![7, 8, 9, 4, 5, 6, 1, 2, 3]);
        assert_eq!(flip_rows(&rows, 9), rows.to_vec());
    }
}
