//! Geometry: the triangle mesh type and everything that builds one.

pub mod mesh;
pub mod normals;
pub mod primitives;

pub use mesh::{FileMaterial, TriMesh};
pub use normals::compute_normals;
