//! Reading files: every file chiaro reads — scenes, models and their MTL
//! files, patch files, textures, glTF buffers — is opened here. Only regular
//! files are read (a FIFO, a device such as /dev/zero or a folder is refused
//! before it is opened), and never more than a limit of bytes, whatever the
//! file's size turns out to be while it is read; every failure is one line.

use crate::Error;
use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};

/// Why a file cannot be read: one line, without the path (the caller names
/// it), and the operating system's error where one caused it.
#[derive(Debug)]
pub struct Refused {
    pub why: String,
    pub source: Option<std::io::Error>,
}

impl Refused {
    fn io(what: &str, e: std::io::Error) -> Refused {
        Refused { why: format!("{what}: {e}"), source: Some(e) }
    }

    /// The error naming the file at `path`.
    pub fn at(self, path: &Path) -> Error {
        let mut e = Error::file(path, self.why);
        if let Error::File { source, .. } = &mut e {
            *source = self.source;
        }
        e
    }
}

impl From<&str> for Refused {
    fn from(why: &str) -> Refused {
        Refused { why: why.to_string(), source: None }
    }
}

impl From<String> for Refused {
    fn from(why: String) -> Refused {
        Refused { why, source: None }
    }
}

impl std::fmt::Display for Refused {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.why)
    }
}

/// Why a file cannot be read, as `open_regular` and `read_limited` say it.
pub type Why = Refused;

/// The most bytes a kind of file may have, and the constant that sets it
/// (named in the message when a file is larger).
#[derive(Clone, Copy, Debug)]
pub struct Limit {
    pub bytes: u64,
    pub name: &'static str,
}

/// Opens `path` for reading after checking that it is a non-empty regular
/// file within `limit`; returns the file and its size.
pub fn open_regular(path: &Path, limit: Limit) -> Result<(File, u64), Why> {
    // Checked before opening: opening a FIFO would wait for a writer.
    let meta = std::fs::metadata(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => Refused { why: "file not found".into(), source: Some(e) },
        _ => Refused::io("cannot read file", e),
    })?;
    if meta.is_dir() {
        return Err("is a directory, not a file".into());
    }
    if !meta.is_file() {
        return Err("is not a regular file".into());
    }
    let file = File::open(path).map_err(|e| Refused::io("cannot read file", e))?;
    let len = file.metadata().map_err(|e| Refused::io("cannot read file", e))?.len();
    if len == 0 {
        return Err("file is empty".into());
    }
    if len > limit.bytes {
        return Err(format!("file is {len} bytes, over the limit of {} bytes ({})", limit.bytes, limit.name).into());
    }
    Ok((file, len))
}

/// The bytes of the regular file at `path`, within `limit` (a file that
/// grows past the limit while it is read is refused too).
pub fn read_limited(path: &Path, limit: Limit) -> Result<Vec<u8>, Why> {
    let (file, len) = open_regular(path, limit)?;
    let mut bytes = Vec::with_capacity(len as usize);
    file.take(limit.bytes.saturating_add(1)).read_to_end(&mut bytes).map_err(|e| Refused::io("cannot read file", e))?;
    if bytes.len() as u64 > limit.bytes {
        return Err(format!("file grew past the limit of {} bytes ({}) while it was read", limit.bytes, limit.name).into());
    }
    Ok(bytes)
}

/// `name` (a relative path a model file gives, already decoded) resolved
/// against `folder`, refused unless it stays inside `folder`: a model may
/// name files beside it or below it, not elsewhere on the machine.
pub fn inside_folder(folder: &Path, name: &str) -> Result<PathBuf, String> {
    let relative = Path::new(name);
    let escapes = relative.is_absolute()
        || relative.components().any(|c| matches!(c, std::path::Component::ParentDir | std::path::Component::Prefix(_)));
    if escapes {
        return Err(format!(
            "{:?} is not a relative path inside the model's folder; only such files are read",
            crate::error::one_line(name)
        ));
    }
    Ok(folder.join(relative))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEN: Limit = Limit { bytes: 10, name: "TEN" };
    const NINE: Limit = Limit { bytes: 9, name: "NINE" };

    #[test]
    fn special_files_folders_and_oversized_files_are_refused() {
        assert_eq!(read_limited(Path::new("/dev/zero"), TEN).unwrap_err().why, "is not a regular file");
        let dir = tempfile::tempdir().unwrap();
        assert!(read_limited(dir.path(), TEN).unwrap_err().why.contains("directory"));
        let file = dir.path().join("f.txt");
        std::fs::write(&file, b"0123456789").unwrap();
        assert_eq!(read_limited(&file, TEN).unwrap(), b"0123456789");
        assert_eq!(read_limited(&file, NINE).unwrap_err().why, "file is 10 bytes, over the limit of 9 bytes (NINE)");
        std::fs::write(&file, b"").unwrap();
        assert_eq!(read_limited(&file, NINE).unwrap_err().why, "file is empty");
        let missing = read_limited(&dir.path().join("none"), NINE).unwrap_err();
        assert_eq!(missing.why, "file not found");
        assert_eq!(missing.source.map(|e| e.kind()), Some(std::io::ErrorKind::NotFound), "the io::Error is kept");
    }

    #[test]
    fn only_relative_names_inside_the_folder_are_resolved() {
        let folder = Path::new("models");
        assert_eq!(inside_folder(folder, "a/b.bin").unwrap(), Path::new("models/a/b.bin"));
        for bad in ["/etc/passwd", "../secret.bin", "a/../../b.bin"] {
            assert!(inside_folder(folder, bad).is_err(), "{bad} must be refused");
        }
    }
}
