//! Output: consumes a rendered `RgbImage` or a line drawing; produces a PNG
//! or SVG file, written to a temporary file beside the target and renamed
//! into place, so a failure never leaves a half-written file.

/// A line view as vectors: polylines in pixels and their 8-bit colours.
#[derive(Clone, Debug, PartialEq)]
pub struct LineDrawing {
    pub width: u32,
    pub height: u32,
    pub background: [u8; 3],
    pub color: [u8; 3],
    pub line_width: f32,
    /// The colour of hidden lines and their dashes (on, off), when they are drawn.
    pub hidden: Option<([u8; 3], Option<(f32, f32)>)>,
    pub paths: Vec<LinePath>,
}

use crate::pipeline::overlay::LinePath;
use crate::pipeline::RgbImage;
use crate::{Error, Result};
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};
use std::io::{BufWriter, Write};
use std::path::Path;

/// Writes `image` as an 8-bit RGB PNG at `path`, atomically.
pub fn write_png(image: &RgbImage, path: &Path) -> Result<()> {
    write_atomically(path, "png", "PNG images", |writer| {
        PngEncoder::new_with_quality(writer, CompressionType::Fast, FilterType::Adaptive)
            .write_image(&image.pixels, image.width, image.height, ExtendedColorType::Rgb8)
            .map_err(|e| format!("cannot encode PNG: {e}"))
    })
}

/// Writes a line view as SVG at `path`, atomically: one path per polyline,
/// hidden ones (if drawn) under visible ones.
pub fn write_svg(drawing: &LineDrawing, path: &Path) -> Result<()> {
    write_atomically(path, "svg", "SVG drawings", |writer| {
        writer.write_all(svg_text(drawing).as_bytes()).map_err(|e| format!("cannot write: {e}"))
    })
}

/// The SVG document of `drawing`.
pub fn svg_text(d: &LineDrawing) -> String {
    let hex = |c: [u8; 3]| format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]);
    let mut out = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"{bg}\"/>\n",
        w = d.width,
        h = d.height,
        bg = hex(d.background)
    );
    let group = |out: &mut String, id: &str, color: [u8; 3], dashes: &str, visible: bool| {
        out.push_str(&format!(
            "<g id=\"{id}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linecap=\"round\" stroke-linejoin=\"round\"{dashes}>\n",
            hex(color),
            d.line_width
        ));
        for path in d.paths.iter().filter(|p| p.visible == visible) {
            let points: Vec<String> = path.points.iter().map(|p| format!("{:.2} {:.2}", p.x, p.y)).collect();
            out.push_str(&format!("<path d=\"M{}\"/>\n", points.join(" L")));
        }
        out.push_str("</g>\n");
    };
    if let Some((color, dashes)) = d.hidden {
        let dashes = dashes.map_or(String::new(), |(on, off)| format!(" stroke-dasharray=\"{on} {off}\""));
        group(&mut out, "hidden", color, &dashes, false);
    }
    group(&mut out, "visible", d.color, "", true);
    out.push_str("</svg>\n");
    out
}

/// Writes `path` (which must end in `.ext`) through a temporary file beside
/// it, renamed into place only once `write` succeeded.
fn write_atomically(
    path: &Path,
    ext: &str,
    what: &str,
    write: impl FnOnce(&mut BufWriter<&std::fs::File>) -> std::result::Result<(), String>,
) -> Result<()> {
    if !path.extension().is_some_and(|e| e.eq_ignore_ascii_case(ext)) {
        return Err(Error::file(path, format!("cannot write: chiaro writes {what}, so the name must end in .{ext}")));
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
        .suffix(&format!(".{ext}.tmp"))
        .tempfile_in(dir)
        .map_err(|e| Error::file(path, format!("cannot write: {e}")))?;
    {
        let mut writer = BufWriter::new(tmp.as_file());
        write(&mut writer).map_err(|why| Error::file(path, why))?;
        writer.flush().map_err(|e| Error::file(path, format!("cannot write: {e}")))?;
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
