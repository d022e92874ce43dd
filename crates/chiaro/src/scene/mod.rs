//! Scenes: the typed model (`model`), and reading it from TOML or JSON with
//! overrides (`parse`, with the document tree in `tree` and `json`, the
//! `--set` edits in `overrides`, typed reading in `read`, `objects` and `sections`), the
//! limits a scene must respect (`limits`) and the rules every scene is checked
//! by, parsed or built in code (`validate`), meshes given as arrays
//! (`arrays`), writing a scene back as TOML (`write`), the built-in demo
//! (`demo`) and the studio scene of a model alone (`studio`).

mod arrays;
mod checks;
mod demo;
mod json;
pub mod limits;
mod materials;
pub mod model;
pub(crate) mod names;
mod objects;
mod overrides;
mod parse;
mod read;
mod sections;
mod tree;
mod validate;
mod write;

pub use demo::{demo_scene, DEMO_SCENE_TOML};
pub use model::*;
pub use parse::{load_scene, parse_scene, SceneFormat};
