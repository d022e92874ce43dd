//! Mesh import: a model file (OBJ + MTL, STL, PLY, glTF) becomes a `TriMesh`.
//!
//! Consumes a path; produces a validated `TriMesh` (finite positions, every
//! index in range, at least one triangle) plus a list of warnings for things
//! that were tolerated (a missing .mtl, a malformed MTL line, a missing texture,
//! a glTF primitive of points or lines).
//! The extension chooses the format, case-insensitively. Files are only read.
//! A program embedding chiaro may add formats of its own (`register_reader`:
//! the Python package reads STEP and IGES parts through OpenCASCADE).
//!
//! Every failure is one `Error::File` line: the path, then what is wrong, with
//! the line, vertex or facet number where there is one. Limits keep memory and
//! time bounded on hostile input: `MAX_FILE_BYTES`, `MAX_TRIANGLES` and
//! `MAX_VERTICES`.
//!
//! `info` computes the model statistics behind `chiaro info MODEL`.

mod gltf;
mod info;
mod mtl;
mod obj;
mod ply;
mod ply_binary;
mod stl;

pub use info::{mesh_info, weld_positions, Defects, MeshInfo, WELD_TOLERANCE};

use crate::files::{read_limited, Limit};
use crate::geometry::TriMesh;
use crate::{Error, Result};
use glam::Vec3;
use std::path::Path;
use std::sync::{Arc, RwLock};

/// The largest model file read, in bytes (2 GiB).
pub const MAX_FILE_BYTES: u64 = 2 << 30;
/// The most triangles one model may have, after polygons are triangulated.
pub const MAX_TRIANGLES: usize = 50_000_000;
/// The most vertices (positions, or OBJ/PLY vertex records) one model may have.
pub const MAX_VERTICES: usize = 3 * MAX_TRIANGLES;
/// The extensions `load_mesh` understands (compared case-insensitively).
pub const SUPPORTED_EXTENSIONS: [&str; 5] = ["obj", "stl", "ply", "gltf", "glb"];

/// A reader of a model format chiaro does not read itself: a path in, a
/// mesh or a one-line error out. Its mesh is validated like every other.
pub type ModelReader = Arc<dyn Fn(&Path) -> Result<TriMesh> + Send + Sync>;

/// The readers added by `register_reader`, by lower-case extension.
static READERS: RwLock<Vec<(String, ModelReader)>> = RwLock::new(Vec::new());

/// Reads models with extension `extensions` (without the dot, any case)
/// through `reader` from now on, in this process; it replaces a reader
/// registered before for one of them. A built-in format cannot be replaced.
pub fn register_reader(extensions: &[&str], reader: ModelReader) -> Result<()> {
    let mut readers = READERS.write().unwrap_or_else(|e| e.into_inner());
    for ext in extensions.iter().map(|e| e.to_ascii_lowercase()) {
        if SUPPORTED_EXTENSIONS.contains(&ext.as_str()) {
            return Err(Error::invalid(format!("register_reader: .{ext} is read by chiaro itself")));
        }
        readers.retain(|(e, _)| *e != ext);
        readers.push((ext, reader.clone()));
    }
    Ok(())
}

/// The reader registered for `ext` (lower case), if any.
fn registered(ext: &str) -> Option<ModelReader> {
    READERS.read().unwrap_or_else(|e| e.into_inner()).iter().find(|(e, _)| e == ext).map(|(_, r)| r.clone())
}

/// Every extension a model file may have: the built-in ones, then the registered.
pub fn model_extensions() -> Vec<String> {
    let readers = READERS.read().unwrap_or_else(|e| e.into_inner());
    SUPPORTED_EXTENSIONS.iter().map(|e| e.to_string()).chain(readers.iter().map(|(e, _)| e.clone())).collect()
}

/// One tolerated problem, as a line "path: what" (like an `Error` line).
pub type Warning = String;

/// Reads the model at `path`, choosing the format from its extension.
///
/// Warnings (a missing .mtl, malformed MTL lines, a missing texture) are
/// dropped; use `load_mesh_with_warnings` to show them.
pub fn load_mesh(path: &Path) -> Result<TriMesh> {
    load_mesh_with_warnings(path).map(|(mesh, _warnings)| mesh)
}

/// Reads the model at `path` and also returns what was tolerated on the way.
pub fn load_mesh_with_warnings(path: &Path) -> Result<(TriMesh, Vec<Warning>)> {
    let format = Format::from_path(path)?;
    let mut warnings = Vec::new();
    let mesh = match format {
        Format::Obj => obj::read_obj(path, &mut warnings)?,
        Format::Stl => stl::read_stl(path)?,
        Format::Ply => ply::read_ply(path, &mut warnings)?,
        Format::Gltf => gltf::read_gltf(path, &mut warnings)?,
        Format::Registered(reader) => reader(path)?,
    };
    validate(path, &mesh)?;
    Ok((mesh, warnings))
}

/// The model formats, chosen by extension.
enum Format {
    Obj,
    Stl,
    Ply,
    /// glTF 2.0: JSON (.gltf) or binary (.glb), told apart by content.
    Gltf,
    /// A format added by `register_reader`.
    Registered(ModelReader),
}

impl Format {
    fn from_path(path: &Path) -> Result<Format> {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        match ext.to_ascii_lowercase().as_str() {
            "obj" => Ok(Format::Obj),
            "stl" => Ok(Format::Stl),
            "ply" => Ok(Format::Ply),
            "gltf" | "glb" => Ok(Format::Gltf),
            other => registered(other).map(Format::Registered).ok_or_else(|| {
                Error::file(path, format!("unknown model format {:?}; supported extensions: .{}", ext, model_extensions().join(", .")))
            }),
        }
    }
}

/// The limit of a model file's size, as `files` takes it.
pub(crate) const MODEL_FILE_LIMIT: Limit = Limit { bytes: MAX_FILE_BYTES, name: "MAX_FILE_BYTES" };

/// Reads the whole model file at `path`, within `MAX_FILE_BYTES`.
pub(crate) fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    read_limited(path, MODEL_FILE_LIMIT).map_err(|r| r.at(path))
}

/// The error for a model with more than `MAX_TRIANGLES` triangles.
pub(crate) fn too_many_triangles(path: &Path, count: impl std::fmt::Display) -> Error {
    Error::file(path, format!("{count} triangles, over the limit of {MAX_TRIANGLES} (MAX_TRIANGLES)"))
}

/// The error for a model with more than `MAX_VERTICES` vertices.
pub(crate) fn too_many_vertices(path: &Path, count: impl std::fmt::Display) -> Error {
    Error::file(path, format!("{count} vertices, over the limit of {MAX_VERTICES} (MAX_VERTICES)"))
}

/// The invariants every importer must deliver, checked once for all formats.
fn validate(path: &Path, mesh: &TriMesh) -> Result<()> {
    if mesh.triangles.is_empty() {
        return Err(Error::file(path, "the model contains no triangles"));
    }
    if mesh.triangles.len() > MAX_TRIANGLES {
        return Err(too_many_triangles(path, mesh.triangles.len()));
    }
    if let Some(i) = mesh.positions.iter().position(|p| !p.is_finite()) {
        return Err(Error::file(path, format!("vertex {} has a non-finite coordinate", i + 1)));
    }
    let n = mesh.positions.len();
    if let Some(t) = mesh.triangles.iter().position(|t| t.iter().any(|&i| i as usize >= n)) {
        return Err(Error::file(path, format!("triangle {} has a vertex index out of range", t + 1)));
    }
    let per_vertex_ok = |len: usize| len == 0 || len == n;
    let faces_ok = mesh.face_ids.is_empty() || mesh.face_ids.len() == mesh.triangles.len();
    let materials_ok = mesh.triangle_materials.is_empty()
        || (mesh.triangle_materials.len() == mesh.triangles.len()
            && mesh.triangle_materials.iter().all(|&m| (m as usize) < mesh.materials.len()));
    if !per_vertex_ok(mesh.normals.len())
        || !per_vertex_ok(mesh.uvs.len())
        || !per_vertex_ok(mesh.colors.len())
        || !materials_ok
        || !faces_ok
    {
        return Err(Error::file(path, "internal error: the importer built an inconsistent mesh"));
    }
    Ok(())
}

/// Makes file normals unit length; drops them all (with a warning) when one
/// is zero or not finite, so the renderer computes normals instead.
pub(crate) fn normalise_normals(path: &Path, mesh: &mut TriMesh, warnings: &mut Vec<Warning>) {
    let usable = |n: &Vec3| n.length_squared() > 0.0 && n.is_finite();
    let bad = mesh.normals.iter().filter(|n| !usable(n)).count();
    if bad > 0 {
        warnings.push(format!("{}: {bad} zero-length or non-finite normal(s); ignoring the file's normals", path.display()));
        mesh.normals.clear();
        return;
    }
    for n in &mut mesh.normals {
        *n = n.normalize();
    }
}
