//! Geometry: the triangle mesh type and everything that builds one.

pub mod mesh;

pub use mesh::{FileMaterial, TriMesh};
