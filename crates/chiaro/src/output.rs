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
    let is_png = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !is_png {
        return Err(Error::file(path, "cannot write: chiaro writes PNG images, so the name must end in .png"));
    }
    if path.is_dir() {
        return Err(Error::file(path, "cannot write: it is a directory"));
    }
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
    set_new_file_permissions(tmp.as_file());
    tmp.persist(path).map_err(|e| Error::file(path, format!("cannot write: {}", e.error)))?;
    Ok(())
}

/// The temporary file is private (0600); an image is an ordinary file, so it
/// gets the usual rw-r--r-- less the process's umask.
#[cfg(unix)]
fn set_new_file_permissions(file: &std::fs::File) {
    use std::os::unix::fs::PermissionsExt;
    let umask = current_umask();
    // Best effort: an image that stays private is still a correct image.
    let _ = file.set_permissions(std::fs::Permissions::from_mode(0o666 & !umask));
}

#[cfg(not(unix))]
fn set_new_file_permissions(_file: &std::fs::File) {}

/// The umask, read from /proc where it is there, else the common 022.
#[cfg(unix)]
fn current_umask() -> u32 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| s.lines().find_map(|l| l.strip_prefix("Umask:").map(|v| v.trim().to_string())))
        .and_then(|v| u32::from_str_radix(&v, 8).ok())
        .unwrap_or(0o022)
}
