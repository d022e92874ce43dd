//! Helpers shared by the fuzz targets: a fresh scratch folder per input (the
//! library reads files), input splitting, and one rayon thread.

use chiaro::{parse_scene, Renderer, SceneFormat};
use std::path::{Path, PathBuf};
use std::sync::Once;
use tempfile::TempDir;

/// Separates the parts of one input (OBJ text from MTL text, a scene from its
/// overrides). A NUL never belongs in these text formats.
pub const SEPARATOR: u8 = 0;

/// A new, empty folder, removed with everything in it when dropped.
pub fn scratch() -> TempDir {
    one_thread();
    tempfile::Builder::new().prefix("chiaro-fuzz-").tempdir().expect("scratch folder")
}

/// Writes `bytes` to `dir/name` and returns the path.
pub fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).expect("write fuzz input");
    path
}

/// Writes `bytes` as `name` in a fresh scratch folder (kept alive by the
/// returned guard) and returns both.
pub fn input_file(name: &str, bytes: &[u8]) -> (TempDir, PathBuf) {
    let dir = scratch();
    let path = write(dir.path(), name, bytes);
    (dir, path)
}

/// The input cut at `SEPARATOR` into at most `n` parts.
pub fn split(data: &[u8], n: usize) -> Vec<&[u8]> {
    data.splitn(n, |&b| b == SEPARATOR).collect()
}

/// Rayon's global pool with one thread: libFuzzer runs one input at a time.
pub fn one_thread() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = rayon::ThreadPoolBuilder::new().num_threads(1).build_global();
    });
}

/// The scene targets: `data` is the scene text in `format`, then up to two
/// `--set` overrides (PATH=VALUE), each after a NUL. A scene that parses is
/// shrunk (tiny image, coarse tessellation) and rendered.
pub fn scene_input(data: &[u8], format: SceneFormat, name: &str) {
    let parts = split(data, 3);
    let text = String::from_utf8_lossy(parts[0]);
    let overrides: Vec<String> = parts[1..].iter().map(|p| String::from_utf8_lossy(p).into_owned()).collect();
    // An empty folder: relative model paths resolve here and find nothing.
    let dir = scratch();
    let Ok(mut scene) = parse_scene(&text, format, dir.path(), name, &overrides) else {
        return;
    };
    scene.make_draft(24);
    if let Ok(renderer) = Renderer::with_threads(&scene, 1) {
        let _ = renderer.render();
    }
}
