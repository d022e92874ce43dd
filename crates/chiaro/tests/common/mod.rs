//! Helpers shared by the feature tests: the repository's files, scenes
//! given as TOML text parsed, loaded or rendered, thread pools and scratch
//! folders; pixels and image comparisons in `image`, pieces of scene text
//! in `snippets`.

#![allow(dead_code)]

pub mod image;
pub mod snippets;

#[allow(unused_imports)]
pub use image::{level, pixel, red};

use chiaro::scene::{demo_scene, parse_scene, Scene, SceneFormat};
use chiaro::RgbImage;
use chiaro::Renderer;
use std::path::{Path, PathBuf};

// ------------------------------------------------------------------ files

/// The repository's root folder.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The repository's `tests/data` folder.
pub fn data() -> PathBuf {
    repo().join("tests/data")
}

/// `path` as a scene file writes it: forward slashes on every system.
pub fn scene_path(path: &Path) -> String {
    path.display().to_string().replace('\\', "/")
}

// ----------------------------------------------------------------- scenes

/// Owned copies of `overrides`, as the parser takes them.
pub fn strings(overrides: &[&str]) -> Vec<String> {
    overrides.iter().map(|s| s.to_string()).collect()
}

/// Parses `toml` (relative paths from `tests/data`) with `overrides`.
pub fn parse(toml: &str, overrides: &[&str]) -> chiaro::Result<Scene> {
    parse_scene(toml, SceneFormat::Toml, &data(), "test scene", &strings(overrides))
}

/// The scene `toml` with `overrides`, which must parse.
pub fn scene(toml: &str, overrides: &[&str]) -> Scene {
    parse(toml, overrides).expect("scene parses")
}

/// A renderer of `toml` with `overrides`.
pub fn load(toml: &str, overrides: &[&str]) -> Renderer {
    Renderer::new(&scene(toml, overrides)).expect("scene loads")
}

/// Renders `toml` (relative paths from `tests/data`) with `overrides`.
pub fn render(toml: &str, overrides: &[&str]) -> RgbImage {
    load(toml, overrides).render().expect("renders").0
}

/// Renders `scene` with a renderer of its own.
pub fn render_scene(scene: &Scene) -> RgbImage {
    Renderer::new(scene).expect("scene loads").render().expect("renders").0
}

/// The built-in demo scene with `overrides`.
pub fn demo(overrides: &[&str]) -> Scene {
    demo_scene(&strings(overrides)).expect("demo parses")
}

/// A thread pool of `threads` threads, for `pool(n).install(|| ...)`.
pub fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool")
}

// ---------------------------------------------------------------- scratch

/// A scratch folder for files written by a test, removed when dropped.
pub struct Scratch(pub tempfile::TempDir);

impl Scratch {
    /// A new, empty scratch folder.
    pub fn new() -> Scratch {
        Scratch(tempfile::tempdir().expect("a scratch folder"))
    }

    /// Where `name` (a relative path) is in the folder.
    pub fn path(&self, name: &str) -> PathBuf {
        self.0.path().join(name)
    }

    /// Writes `bytes` to `name`, making its folders; its path.
    pub fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
        let path = self.path(name);
        std::fs::create_dir_all(path.parent().expect("a file in the folder")).expect("scratch folders made");
        std::fs::write(&path, bytes).expect("scratch file written");
        path
    }
}
