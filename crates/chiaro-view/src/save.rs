//! Saves the page asks for, and only those: a file name (no folders, no
//! `..`, no hidden files, a known extension) in the save folder, written to
//! a temporary file beside it and renamed into place.

use std::path::{Path, PathBuf};

/// The longest file name accepted.
const MAX_NAME_CHARS: usize = 128;

/// `dir/name` when `name` is a plain file name ending in one of `extensions`.
pub fn target(dir: &Path, name: &str, extensions: &[&str]) -> Result<PathBuf, String> {
    let plain = |c: char| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.' | ' ');
    if name.is_empty() || name.chars().count() > MAX_NAME_CHARS || !name.chars().all(plain) {
        return Err(format!("file name \"{name}\": use 1 to {MAX_NAME_CHARS} letters, digits, spaces, '-', '_' and '.'"));
    }
    if name.starts_with('.') || name.contains("..") {
        return Err(format!("file name \"{name}\" may not start with '.' or hold \"..\""));
    }
    let ext = name.rsplit_once('.').map(|(_, e)| e.to_ascii_lowercase()).unwrap_or_default();
    if !extensions.contains(&ext.as_str()) {
        return Err(format!("file name \"{name}\" must end in .{}", extensions.join(" or .")));
    }
    Ok(dir.join(name))
}

/// Writes `bytes` to `path` through a temporary file beside it.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let temporary = path.with_extension("partial");
    std::fs::write(&temporary, bytes).and_then(|()| std::fs::rename(&temporary, path)).map_err(|e| {
        let _ = std::fs::remove_file(&temporary);
        format!("cannot write {}: {e}", path.display())
    })
}
