//! Output: consumes a rendered `RgbImage`; produces a PNG file, written to
//! a temporary file beside the target and renamed into place, so a failure
//! never leaves a half-written image.

use crate::pipeline::RgbImage;
use crate::{Error, Result};
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};
use std::io::BufWriter;
use std::path::Path;

/// Writes `image` as an 8-bit RGB PNG at `path`, atomically.
pub fn write_png(image: &RgbImage, path: &Path) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        return Err(Error::file(path, "cannot write: its folder does not exist"));
    }
    let tmp = tempfile::Builder::new()
        .prefix(".chiaro-")
        .suffix(".png.tmp")
        .tempfile_in(dir)
        .map_err(|e| Error::file(path, format!("cannot write: {e}")))?;
    {
        let mut writer = BufWriter::new(tmp.as_file());
        PngEncoder::new_with_quality(&mut writer, CompressionType::Fast, FilterType::Adaptive)
            .write_image(&image.pixels, image.width, image.height, ExtendedColorType::Rgb8)
            .map_err(|e| Error::file(path, format!("cannot encode PNG: {e}")))?;
    }
    tmp.persist(path).map_err(|e| Error::file(path, format!("cannot write: {}", e.error)))?;
    Ok(())
}
