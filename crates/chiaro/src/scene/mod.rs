//! Scenes: the typed model (`model`), and the untyped document it is read
//! from (`tree`, `json`) with the `--set` edits (`overrides`).

mod json;
pub mod model;
mod overrides;
mod tree;

pub use model::*;
