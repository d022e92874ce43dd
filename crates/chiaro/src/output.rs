//! Output: consumes a rendered `RgbImage` or a line drawing; produces a PNG
//! or SVG file, written to a temporary file beside the target and renamed
//! into place (`PendingFile`, also for the command's other files), so a
//! failure never leaves a half-written file. Render passes go beside the
//! image: float ones as OpenEXR or 32-bit float TIFF, ids as a 16-bit PNG
//! and a 32-bit integer TIFF (`write_passes`).

use crate::pipeline::overlay::LinePath;
use crate::pipeline::passes::{Passes, PixelId};
use crate::pipeline::RgbImage;
use crate::{Error, Result};
use image::codecs::openexr::OpenExrEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Linear values in [0, 1] (such as the RGBA pass's colour channels)
/// encoded as 8 bits each, linearly or with the sRGB curve, exactly as the
/// image of a frame is.
pub fn encode_linear(values: &[f32], encoding: crate::scene::OutputEncoding) -> Vec<u8> {
    let mut out = vec![0u8; values.len()];
    crate::pipeline::resolve::encode(values, encoding, &mut out);
    out
}

/// Writes `image` as an 8-bit RGB PNG at `path`, atomically.
pub fn write_png(image: &RgbImage, path: &Path) -> Result<()> {
    let is_png = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !is_png {
        return Err(Error::file(path, "cannot write: chiaro writes PNG images, so the name must end in .png"));
    }
    let file = PendingFile::create(path)?;
    let mut out = file.writer()?;
    encode_png(image, &mut out, path)?;
    out.flush().map_err(|e| Error::io(path, "cannot write", e))?;
    drop(out);
    file.commit()
}

/// The colour of hidden lines and their dashes (on, off; None: solid).
pub type HiddenLines = ([u8; 3], Option<(f32, f32)>);

/// A line view as vectors: polylines in pixels and their 8-bit colours.
#[derive(Clone, Debug, PartialEq)]
pub struct LineDrawing {
    pub width: u32,
    pub height: u32,
    pub background: [u8; 3],
    pub color: [u8; 3],
    pub line_width: f32,
    /// How hidden lines are drawn, when they are.
    pub hidden: Option<HiddenLines>,
    pub paths: Vec<LinePath>,
}

/// Writes a line view as SVG at `path`, atomically.
pub fn write_svg(drawing: &LineDrawing, path: &Path) -> Result<()> {
    if !path.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg")) {
        return Err(Error::file(path, "cannot write: a drawing is written as SVG, so the name must end in .svg"));
    }
    let file = PendingFile::create(path)?;
    let mut out = file.writer()?;
    out.write_all(svg_text(drawing).as_bytes()).and_then(|()| out.flush()).map_err(|e| Error::io(path, "cannot write", e))?;
    drop(out);
    file.commit()
}

/// The SVG document of `drawing`: one path per polyline, hidden ones (if
/// drawn) in the group `hidden` under the visible ones in `visible`.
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

/// Encodes `image` as an 8-bit RGB PNG into `out`; errors name `path`.
pub fn encode_png(image: &RgbImage, out: &mut impl Write, path: &Path) -> Result<()> {
    PngEncoder::new_with_quality(out, CompressionType::Fast, FilterType::Adaptive)
        .write_image(&image.pixels, image.width, image.height, ExtendedColorType::Rgb8)
        .map_err(|e| Error::file(path, format!("cannot encode PNG: {e}")))
}

/// The id PNG's value where no object is seen; object indices must be below it.
pub const NO_OBJECT_16: u16 = u16::MAX;

/// Writes the passes of `passes` beside the image `image_path` (out.png →
/// out.rgba.exr, out.depth.tiff, out.id.png, out.triangle.tiff,
/// out.normal.exr): every file is encoded first and all are renamed into
/// place at the end, so a failure leaves none. Returns the paths written.
pub fn write_passes(passes: &Passes, image_path: &Path) -> Result<Vec<PathBuf>> {
    let (w, h) = (passes.width, passes.height);
    let beside = |suffix: &str| image_path.with_extension(suffix);
    let mut files = Vec::new();
    if let Some(rgba) = &passes.rgba {
        files.push(write_pending(&beside("rgba.exr"), |out, path| {
            write_exr(out, path, w, h, rgba.as_flattened(), ExtendedColorType::Rgba32F)
        })?);
    }
    if let Some(depth) = &passes.depth {
        files.push(write_pending(&beside("depth.tiff"), |out, path| {
            tiff_result(
                path,
                tiff::encoder::TiffEncoder::new(out).and_then(|mut e| e.write_image::<tiff::encoder::colortype::Gray32Float>(w, h, depth)),
            )
        })?);
    }
    if let Some(ids) = &passes.ids {
        let objects = object_ids_16(ids).map_err(|m| Error::file(&beside("id.png"), m))?;
        let bytes: Vec<u8> = objects.iter().flat_map(|v| v.to_ne_bytes()).collect();
        files.push(write_pending(&beside("id.png"), |out, path| {
            PngEncoder::new_with_quality(out, CompressionType::Fast, FilterType::Adaptive)
                .write_image(&bytes, w, h, ExtendedColorType::L16)
                .map_err(|e| Error::file(path, format!("cannot encode PNG: {e}")))
        })?);
        let triangles: Vec<u32> = ids.iter().map(|id| id.triangle).collect();
        files.push(write_pending(&beside("triangle.tiff"), |out, path| {
            tiff_result(
                path,
                tiff::encoder::TiffEncoder::new(out).and_then(|mut e| e.write_image::<tiff::encoder::colortype::Gray32>(w, h, &triangles)),
            )
        })?);
    }
    if let Some(normal) = &passes.normal {
        files.push(write_pending(&beside("normal.exr"), |out, path| {
            write_exr(out, path, w, h, normal.as_flattened(), ExtendedColorType::Rgb32F)
        })?);
    }
    let paths = files.iter().map(|f| f.path().to_path_buf()).collect();
    for f in files {
        f.commit()?;
    }
    Ok(paths)
}

/// Object indices as 16-bit values, `NO_OBJECT_16` where no object is seen;
/// an error when an index does not fit.
fn object_ids_16(ids: &[PixelId]) -> std::result::Result<Vec<u16>, String> {
    ids.iter()
        .map(|id| match id.object {
            u32::MAX => Ok(NO_OBJECT_16),
            o if o < NO_OBJECT_16 as u32 => Ok(o as u16),
            o => Err(format!("cannot write: object {o} does not fit the 16-bit id image (at most {} objects)", NO_OBJECT_16)),
        })
        .collect()
}

/// Encodes float channels (`color`: Rgb32F or Rgba32F) as OpenEXR.
fn write_exr(out: &mut BufWriter<File>, path: &Path, w: u32, h: u32, values: &[f32], color: ExtendedColorType) -> Result<()> {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_ne_bytes()).collect();
    OpenExrEncoder::new(out).write_image(&bytes, w, h, color).map_err(|e| Error::file(path, format!("cannot encode OpenEXR: {e}")))
}

fn tiff_result(path: &Path, r: tiff::TiffResult<()>) -> Result<()> {
    r.map_err(|e| Error::file(path, format!("cannot encode TIFF: {e}")))
}

/// `path` encoded by `encode` into a pending file, flushed, not yet committed.
fn write_pending(path: &Path, encode: impl FnOnce(&mut BufWriter<File>, &Path) -> Result<()>) -> Result<PendingFile> {
    let file = PendingFile::create(path)?;
    let mut out = file.writer()?;
    encode(&mut out, path)?;
    out.flush().map_err(|e| Error::file(path, format!("cannot write: {e}")))?;
    drop(out);
    Ok(file)
}

/// A file being written: a temporary file beside `path` that `commit`
/// renames onto it. Dropped without `commit` (an error, an interrupt), the
/// temporary file is removed and `path` is left as it was. No file handle is
/// kept open between writes, so many can be pending at once (a PNG sequence).
pub struct PendingFile {
    path: PathBuf,
    tmp: tempfile::TempPath,
}

impl PendingFile {
    /// Starts writing `path`, whose folder must exist.
    pub fn create(path: &Path) -> Result<PendingFile> {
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
        let suffix = format!(".{}.tmp", path.extension().and_then(|e| e.to_str()).unwrap_or("out"));
        let tmp =
            tempfile::Builder::new().prefix(".chiaro-").suffix(&suffix).tempfile_in(dir).map_err(|e| Error::io(path, "cannot write", e))?;
        Ok(PendingFile { path: path.to_path_buf(), tmp: tmp.into_temp_path() })
    }

    /// A buffered writer into the temporary file, from its start (flush it
    /// before `commit`).
    pub fn writer(&self) -> Result<BufWriter<File>> {
        let file = File::options().write(true).truncate(true).open(&self.tmp);
        file.map(BufWriter::new).map_err(|e| Error::io(&self.path, "cannot write", e))
    }

    /// Where the file goes.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Gives the file the permissions of a new file and renames it into place.
    pub fn commit(self) -> Result<()> {
        set_new_file_permissions(&self.tmp);
        self.tmp.persist(&self.path).map_err(|e| Error::io(&self.path, "cannot write", e.error))?;
        Ok(())
    }
}

/// The temporary file is private (0600); an image is an ordinary file, so it
/// gets the usual rw-r--r-- less the process's umask.
#[cfg(unix)]
fn set_new_file_permissions(file: &Path) {
    use std::os::unix::fs::PermissionsExt;
    let umask = current_umask();
    // Best effort: an image that stays private is still a correct image.
    let _ = std::fs::set_permissions(file, std::fs::Permissions::from_mode(0o666 & !umask));
}

#[cfg(not(unix))]
fn set_new_file_permissions(_file: &Path) {}

/// The umask, read from /proc where it is there, else the common 022.
#[cfg(unix)]
fn current_umask() -> u32 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| s.lines().find_map(|l| l.strip_prefix("Umask:").map(|v| v.trim().to_string())))
        .and_then(|v| u32::from_str_radix(&v, 8).ok())
        .unwrap_or(0o022)
}
