//! Scenes: the typed model (`model`), and reading it from TOML or JSON with
//! overrides (`parse`).

pub mod model;

pub use model::*;
