//! Helpers shared by the feature tests: the repository's files, scenes
//! given as TOML text parsed, loaded or rendered, thread pools, scratch
//! folders, one-line errors and a seeded generator; pixels and image
//! comparisons in `image`, model files in `mesh`, pieces of scene text in
//! `snippets`.

#![allow(dead_code)]

pub mod image;
pub mod mesh;
pub mod snippets;

#[allow(unused_imports)]
pub use image::{level, pixel, red};

use chiaro::scene::{demo_scene, parse_scene, Scene, SceneFormat};
use chiaro::Renderer;
use chiaro::RgbImage;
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

/// A file under `tests/data/models`.
pub fn model(relative: &str) -> PathBuf {
    data().join("models").join(relative)
}

/// The `.toml` files directly in `dir`, sorted.
pub fn toml_files(dir: &Path) -> Vec<PathBuf> {
    let entries = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()));
    let mut files: Vec<PathBuf> =
        entries.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.extension().is_some_and(|x| x == "toml")).collect();
    files.sort();
    files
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

    /// Writes `value` as pretty JSON to `name`; its path.
    pub fn json(&self, name: &str, value: &serde_json::Value) -> PathBuf {
        self.write(name, serde_json::to_vec_pretty(value).expect("JSON"))
    }
}

// ----------------------------------------------------------------- errors

/// Asserts that `msg` contains every one of `parts`.
pub fn assert_mentions(msg: &str, parts: &[&str]) {
    for part in parts {
        assert!(msg.contains(part), "{msg:?} should mention {part:?}");
    }
}

/// The message of `result`, which must be an error of one line mentioning every one of `parts`.
pub fn one_line_error<T>(result: chiaro::Result<T>, parts: &[&str]) -> String {
    let msg = match result {
        Ok(_) => panic!("should fail, mentioning {parts:?}"),
        Err(e) => e.to_string(),
    };
    assert!(!msg.contains('\n'), "{msg:?} is more than one line");
    assert_mentions(&msg, parts);
    msg
}

// ------------------------------------------------------------------ random

/// A small deterministic random generator (a 64-bit LCG; no dependency needed).
pub struct Lcg(pub u64);

impl Lcg {
    /// Advances the generator; its new state.
    pub fn step(&mut self) -> u64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        self.0
    }

    /// A number in 0..n (0 when n is 0).
    pub fn below(&mut self, n: usize) -> usize {
        ((self.step() >> 33) as usize) % n.max(1)
    }

    /// A byte: the top 8 bits of the next state.
    pub fn byte(&mut self) -> u8 {
        (self.step() >> 56) as u8
    }

    /// `bytes` mutated once, as a fuzzer would: a few bits flipped, cut
    /// short, one byte retyped as a number's or a line's, or a chunk of up
    /// to 64 bytes copied elsewhere.
    pub fn mutate(&mut self, bytes: &mut Vec<u8>) {
        if bytes.is_empty() {
            return;
        }
        let at = self.below(bytes.len());
        match self.below(4) {
            0 => (0..1 + self.below(8)).for_each(|_| {
                let i = self.below(bytes.len());
                bytes[i] ^= 1 << self.below(8);
            }),
            1 => bytes.truncate(at),
            2 => bytes[at] = b"-9e.0 /\n\xff"[self.below(9)],
            _ => {
                let chunk = bytes[at..(at + self.below(64)).min(bytes.len())].to_vec();
                let to = self.below(bytes.len());
                bytes.splice(to..to, chunk);
            }
        }
    }
}
