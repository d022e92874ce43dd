//! Helpers shared by the feature tests: render a scene given as TOML text,
//! read pixels, find the test data.

#![allow(dead_code)]

use chiaro::RgbImage;
use chiaro::Renderer;
use chiaro::scene::{parse_scene, SceneFormat};
use glam::Vec3;
use std::path::{Path, PathBuf};

/// The repository's `tests/data` folder.
pub fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data")
}

/// Renders `toml` (relative paths from `tests/data`) with `overrides`.
pub fn render(toml: &str, overrides: &[&str]) -> RgbImage {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let scene = parse_scene(toml, SceneFormat::Toml, &data(), "test scene", &overrides).expect("scene parses");
    Renderer::new(&scene).expect("scene loads").render().expect("renders").0
}

/// The pixel at (x, y) in [0, 1] per channel.
pub fn pixel(img: &RgbImage, x: u32, y: u32) -> Vec3 {
    let i = ((y * img.width + x) * 3) as usize;
    Vec3::new(img.pixels[i] as f32, img.pixels[i + 1] as f32, img.pixels[i + 2] as f32) / 255.0
}

/// The 8-bit red channel at (x, y).
pub fn red(img: &RgbImage, x: u32, y: u32) -> u8 {
    img.pixels[((y * img.width + x) * 3) as usize]
}

/// round(255·v), the 8-bit value a linear intensity v in [0, 1] is written as.
pub fn level(v: f32) -> u8 {
    (255.0 * v + 0.5).floor() as u8
}
