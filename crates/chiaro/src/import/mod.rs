//! Mesh import: a model file (OBJ + MTL, STL, PLY) becomes a `TriMesh`.

use crate::geometry::TriMesh;
use crate::{Error, Result};
use std::path::Path;

/// Reads the model at `path`, choosing the format from its extension.
pub fn load_mesh(path: &Path) -> Result<TriMesh> {
    Err(Error::file(path, "mesh import is not available yet"))
}
