//! Geometry: the triangle mesh type and everything that builds one.

pub mod bezier;
pub mod edges;
pub mod mesh;
pub mod normals;
pub(crate) mod partition;
pub mod polygon;
pub mod primitives;
pub mod solid;
pub mod teapot;
pub mod topology;
pub mod transform;

pub use bezier::{read_patches, BezierPatch};
pub use mesh::{AlphaMode, FileMaterial, TextureSource, TriMesh};
pub use normals::compute_normals;
pub use transform::{check_placement, flips_winding, normal_matrix, object_transform};
