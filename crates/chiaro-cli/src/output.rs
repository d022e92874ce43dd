//! The PNG files the commands write, each through a temporary file renamed
//! into place (the library's `PendingFile`), so none is ever half-written.

use chiaro::output::{encode_png, PendingFile};
use chiaro::RgbImage;
use chiaro::{Error, Result};
use std::io::Write;
use std::path::Path;

/// Starts writing the PNG `path`: its name must end in .png, its folder exist.
pub fn pending_png(path: &Path) -> Result<PendingFile> {
    if !has_extension(path, "png") {
        return Err(Error::file(path, "cannot write: the name of a PNG image must end in .png"));
    }
    PendingFile::create(path)
}

/// Encodes `image` into `file` and renames it into place.
pub fn finish_png(file: PendingFile, image: &RgbImage) -> Result<()> {
    write_png_into(&file, image)?;
    file.commit()
}

/// Encodes `image` into `file`, not yet renamed into place.
pub fn write_png_into(file: &PendingFile, image: &RgbImage) -> Result<()> {
    let mut out = file.writer()?;
    encode_png(image, &mut out, file.path())?;
    out.flush().map_err(|e| Error::file(file.path(), format!("cannot write: {e}")))
}

/// True when `path`'s extension is `ext`, in any case.
pub fn has_extension(path: &Path, ext: &str) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case(ext))
}
