//! chiaro: a fast CPU renderer for the visual realism of CAD and geometric
//! models. See ARCHITECTURE.md for the pipeline and where each stage lives.

pub mod camera;
pub mod cancel;
pub mod error;
mod files;
pub mod geometry;
pub mod import;
pub mod lanes;
pub mod lighting;
pub mod materials;
pub mod output;
pub mod pipeline;
pub mod ray;
pub mod render;
pub mod scene;
pub mod section;
pub mod shadow;
pub mod texture;

pub use error::{Error, Result};
