#![doc = include_str!("../../../docs/library.md")]
// `unsafe` only where `simd` calls the code it compiled for the CPU it found.
#![deny(unsafe_code)]

mod camera;
mod cancel;
mod error;
mod files;
mod frame;
pub mod geometry;
pub mod import;
mod lanes;
mod lighting;
mod materials;
pub mod memory;
pub mod output;
mod pipeline;
pub mod ray;
mod render;
pub mod scene;
mod section;
mod shadow;
pub mod shapes;
pub mod simd;
pub mod studio;
pub mod texture;

pub use camera::Bounds;
pub use cancel::CancelToken;
pub use error::{Error, Result};
pub use pipeline::passes::{PassSet, Passes, PixelId};
pub use pipeline::{FrameStats, RgbImage};
pub use render::{DrawnObject, Renderer, MAX_SCENE_TRIANGLES, MAX_THREADS};
pub use scene::{demo_scene, load_scene, parse_scene, Scene, SceneFormat};

/// The README's Rust example, compiled and run by `cargo test` (doc tests).
#[doc = include_str!("../../../README.md")]
#[cfg(doctest)]
pub struct ReadmeExamples;
