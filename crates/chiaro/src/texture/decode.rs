//! Reading texels: PNG and JPEG files or embedded bytes (8 or 16 bits; gray,
//! gray + alpha, RGB, RGBA or palette), and raw RGBA8, into linear-light
//! level-0 texels, within the size limits checked from the header first.

use super::mip::{quantize, Level};
use super::{ColorSpace, Texture, MAX_TEXTURE_SIDE, MAX_TEXTURE_TEXELS};
use crate::error::one_line;
use crate::error::{Error, Result};
use crate::files::{read_limited, Limit};
use crate::geometry::mesh::TextureSource;
use image::{DynamicImage, ImageReader};
use std::io::Cursor;
use std::path::Path;

/// The largest texture file read, in bytes (256 MiB: far more than the
/// largest image within the texel limits takes compressed).
pub const MAX_TEXTURE_FILE_BYTES: u64 = 256 << 20;
const TEXTURE_FILE_LIMIT: Limit = Limit { bytes: MAX_TEXTURE_FILE_BYTES, name: "MAX_TEXTURE_FILE_BYTES" };

impl Texture {
    /// Reads a PNG or JPEG image; `space` says how its colour channels are
    /// encoded (alpha is always linear). Fails with one line naming the file
    /// (an embedded image by its name) when it is missing, unreadable,
    /// corrupt, empty or over the size limits.
    pub fn load(source: &TextureSource, space: ColorSpace) -> Result<Texture> {
        let base = match source {
            TextureSource::File(path) => {
                let bytes = read_limited(path, TEXTURE_FILE_LIMIT).map_err(|r| r.at(path))?;
                decode(path, &bytes, space)?
            }
            TextureSource::Embedded { name, bytes } => decode(Path::new(name), bytes, space)?,
        };
        Ok(Texture::new(base, 1.0, false))
    }

    /// A texture of `width` × `height` RGBA8 texels, row by row from the top
    /// row down as in an image file; `space` encodes the colour channels.
    pub fn from_rgba8(width: u32, height: u32, texels: &[u8], space: ColorSpace) -> Result<Texture> {
        check_size(width, height).map_err(Error::invalid)?;
        let expected = width as usize * height as usize * 4;
        if texels.len() != expected {
            return Err(Error::invalid(format!("texture of {width}x{height} needs {expected} bytes of RGBA8, not {}", texels.len())));
        }
        let curves = Curves::new(space, 8);
        let base = Level::new(width, height, expand(texels, width, 4, &curves));
        Ok(Texture::new(base, 1.0, false))
    }
}

/// Decodes the encoded image `bytes`, after checking the size its header gives.
fn decode(path: &Path, bytes: &[u8], space: ColorSpace) -> Result<Level> {
    if bytes.is_empty() {
        return Err(Error::file(path, "the texture file is empty"));
    }
    if is_truncated_jpeg(bytes) {
        return Err(Error::file(path, "a truncated JPEG texture: its last scan has no end-of-image marker"));
    }
    let cannot = |e: std::io::Error| Error::file(path, format!("cannot read the texture: {e}"));
    let reader = || ImageReader::new(Cursor::new(bytes)).with_guessed_format().map_err(cannot);
    let bad = |e: image::ImageError| Error::file(path, one_line(&format!("not a readable PNG or JPEG texture: {e}")));
    let (width, height) = reader()?.into_dimensions().map_err(bad)?;
    check_size(width, height).map_err(|why| Error::file(path, why))?;
    let mut full = reader()?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_TEXTURE_SIDE);
    limits.max_image_height = Some(MAX_TEXTURE_SIDE);
    // 16-bit RGBA at the largest size, plus the decoders' working rows.
    limits.max_alloc = Some(MAX_TEXTURE_TEXELS * 8 + (64 << 20));
    full.limits(limits);
    Ok(level_of(full.decode().map_err(bad)?, space))
}

/// A JPEG (it starts with the SOI marker FF D8) whose last scan (after the
/// last SOS marker FF DA) has no EOI marker FF D9 after it: the file was cut
/// short. Inside a scan a literal FF is stuffed as FF 00, so neither marker
/// can appear there by chance; JPEG decoders fill the missing rows in grey.
fn is_truncated_jpeg(bytes: &[u8]) -> bool {
    let marker = |m: u8| move |w: &[u8]| w == [0xFF, m];
    let Some(last_scan) = bytes.windows(2).rposition(marker(0xDA)) else {
        return false;
    };
    bytes.starts_with(&[0xFF, 0xD8]) && !bytes[last_scan..].windows(2).any(marker(0xD9))
}

/// Empty images and images over the limits, as the reason they are refused.
fn check_size(width: u32, height: u32) -> std::result::Result<(), String> {
    if width == 0 || height == 0 {
        return Err(format!("texture of {width}x{height} is empty"));
    }
    let texels = width as u64 * height as u64;
    if width > MAX_TEXTURE_SIDE || height > MAX_TEXTURE_SIDE || texels > MAX_TEXTURE_TEXELS {
        return Err(format!(
            "texture of {width}x{height} is larger than {MAX_TEXTURE_SIDE} texels a side \
             or {MAX_TEXTURE_TEXELS} texels in all"
        ));
    }
    Ok(())
}

/// Level-0 texels of a decoded image (palette images arrive as RGB or RGBA).
fn level_of(image: DynamicImage, space: ColorSpace) -> Level {
    let (w, h) = (image.width(), image.height());
    let (c8, c16) = (|| Curves::new(space, 8), || Curves::new(space, 16));
    let texels = match image {
        DynamicImage::ImageLuma8(b) => expand(b.as_raw(), w, 1, &c8()),
        DynamicImage::ImageLumaA8(b) => expand(b.as_raw(), w, 2, &c8()),
        DynamicImage::ImageRgb8(b) => expand(b.as_raw(), w, 3, &c8()),
        DynamicImage::ImageRgba8(b) => expand(b.as_raw(), w, 4, &c8()),
        DynamicImage::ImageLuma16(b) => expand(b.as_raw(), w, 1, &c16()),
        DynamicImage::ImageLumaA16(b) => expand(b.as_raw(), w, 2, &c16()),
        DynamicImage::ImageRgb16(b) => expand(b.as_raw(), w, 3, &c16()),
        DynamicImage::ImageRgba16(b) => expand(b.as_raw(), w, 4, &c16()),
        other => expand(other.into_rgba16().as_raw(), w, 4, &c16()),
    };
    Level::new(w, h, texels)
}

/// Stored channel values for every code of a channel: `color` by the colour
/// space, `alpha` always linear.
struct Curves {
    color: Vec<u16>,
    alpha: Vec<u16>,
}

impl Curves {
    fn new(space: ColorSpace, bits: u32) -> Curves {
        let max = ((1u32 << bits) - 1) as f64;
        let linear: Vec<u16> = (0..=max as u32).map(|c| quantize((c as f64 / max) as f32)).collect();
        let color = match space {
            ColorSpace::Linear => linear.clone(),
            ColorSpace::Srgb => (0..=max as u32).map(|c| quantize(srgb_to_linear(c as f64 / max))).collect(),
        };
        Curves { color, alpha: linear }
    }
}

/// The exact sRGB decoding curve: c/12.92 up to 0.04045, else ((c + 0.055)/1.055)^2.4.
fn srgb_to_linear(c: f64) -> f32 {
    (if c <= 0.040_45 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }) as f32
}

/// Texels of `channels`-channel rows (gray, gray + alpha, RGB, RGBA), the top
/// row first, as RGBA with the bottom row first.
fn expand<T: Copy + Into<usize>>(raw: &[T], width: u32, channels: usize, curves: &Curves) -> Vec<[u16; 4]> {
    let (color, alpha) = (&curves.color, &curves.alpha);
    raw.chunks_exact(width as usize * channels)
        .rev()
        .flat_map(|row| row.chunks_exact(channels))
        .map(|p| {
            let c = |k: usize| color[p[k].into()];
            match channels {
                1 => [c(0), c(0), c(0), u16::MAX],
                2 => [c(0), c(0), c(0), alpha[p[1].into()]],
                3 => [c(0), c(1), c(2), u16::MAX],
                _ => [c(0), c(1), c(2), alpha[p[3].into()]],
            }
        })
        .collect()
}
