//! A triangle mesh given as arrays instead of a file: built in code
//! (`MeshArrays::new`) or written inline in a scene (`positions`, `triangles`
//! ...). Its arrays are checked once, when it is made, so a `MeshArrays` is
//! always usable: indices in range, finite numbers, one normal, UV and colour
//! per position when given, one face id per triangle when given.

use super::checks::{components, Bounds, Checked, Problem};
use crate::{Error, Result};
use glam::{Vec2, Vec3};

/// Indexed triangles with optional per-vertex normals, texture coordinates
/// and linear RGB colours, and optional per-triangle model face ids (an
/// empty array: none).
#[derive(Clone, Debug, PartialEq)]
pub struct MeshArrays {
    positions: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    normals: Vec<Vec3>,
    uvs: Vec<Vec2>,
    colors: Vec<Vec3>,
    face_ids: Vec<u32>,
}

impl MeshArrays {
    /// Checks and wraps the arrays. `triangles` index `positions`, counter-clockwise
    /// seen from outside, each with three distinct vertices, at least one;
    /// `normals` (non-zero), `uvs` and `colors` (each channel >= 0) are empty or
    /// one per position. Every number must be finite. The error is one line
    /// naming the array item, e.g. "mesh arrays: `triangles.4.2` = 9: there is no vertex 9 ...".
    pub fn new(
        positions: Vec<Vec3>,
        triangles: Vec<[u32; 3]>,
        normals: Vec<Vec3>,
        uvs: Vec<Vec2>,
        colors: Vec<Vec3>,
    ) -> Result<MeshArrays> {
        MeshArrays { positions, triangles, normals, uvs, colors, face_ids: Vec::new() }.checked()
    }

    /// The same mesh with `face_ids`: per triangle, the model face it
    /// tessellates (a CAD part's B-rep face), one per triangle. Feature edges
    /// are then exactly the edges between two faces (`TriMesh::face_ids`).
    pub fn with_face_ids(self, face_ids: Vec<u32>) -> Result<MeshArrays> {
        MeshArrays { face_ids, ..self }.checked()
    }

    fn checked(self) -> Result<MeshArrays> {
        self.check("").map_err(|p| Error::invalid(format!("mesh arrays: {}", p.why)))?;
        Ok(self)
    }

    /// `new` for the parser: the problem names its key under `path` (`objects.2`).
    pub(crate) fn checked_at(
        path: &str,
        [positions, normals, colors]: [Vec<Vec3>; 3],
        triangles: Vec<[u32; 3]>,
        face_ids: Vec<u32>,
        uvs: Vec<Vec2>,
    ) -> std::result::Result<MeshArrays, Problem> {
        let mesh = MeshArrays { positions, triangles, normals, uvs, colors, face_ids };
        mesh.check(path)?;
        Ok(mesh)
    }

    /// Positions and triangles only.
    pub fn from_triangles(positions: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Result<MeshArrays> {
        MeshArrays::new(positions, triangles, Vec::new(), Vec::new(), Vec::new())
    }

    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Per-vertex normals as given (empty: made by the object's `normals` mode).
    pub fn normals(&self) -> &[Vec3] {
        &self.normals
    }

    pub fn uvs(&self) -> &[Vec2] {
        &self.uvs
    }

    /// Per-vertex linear RGB colours; they replace the material colour C.
    pub fn colors(&self) -> &[Vec3] {
        &self.colors
    }

    /// Per-triangle model face ids (empty: none; see `with_face_ids`).
    pub fn face_ids(&self) -> &[u32] {
        &self.face_ids
    }

    /// The checks of `new`, keys under `path` (`objects.2`, or "" alone).
    pub(crate) fn check(&self, path: &str) -> Checked {
        let key = |k: &str| if path.is_empty() { k.to_string() } else { format!("{path}.{k}") };
        let n = self.positions.len();
        for (i, p) in self.positions.iter().enumerate() {
            components(&format!("{}.{i}", key(KEY_POSITIONS)), &p.to_array(), Bounds::Any)?;
        }
        if self.triangles.is_empty() {
            let k = key(KEY_TRIANGLES);
            return Err(Problem::new(&k, format!("`{k}` is empty: a mesh needs at least one triangle")));
        }
        for (t, tri) in self.triangles.iter().enumerate() {
            let tri_key = format!("{}.{t}", key(KEY_TRIANGLES));
            for (k, &v) in tri.iter().enumerate() {
                if v as usize >= n {
                    return Err(no_vertex(&format!("{tri_key}.{k}"), v.into(), n));
                }
            }
            if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
                let why = format!("`{tri_key}` = {tri:?} repeats a vertex: a triangle needs three distinct ones");
                return Err(Problem::new(&tri_key, why));
            }
        }
        let normals = self.normals.iter().map(|v| v.to_array());
        per_vertex(&key(KEY_NORMALS), n, normals, Bounds::Any)?;
        if let Some(i) = self.normals.iter().position(|v| *v == Vec3::ZERO) {
            let k = format!("{}.{i}", key(KEY_NORMALS));
            return Err(Problem::new(&k, format!("`{k}` is zero: a normal needs a direction")));
        }
        per_vertex(&key(KEY_UVS), n, self.uvs.iter().map(|v| v.to_array()), Bounds::Any)?;
        per_vertex(&key(KEY_COLORS), n, self.colors.iter().map(|v| v.to_array()), Bounds::COLOR)?;
        let (ids, triangles) = (self.face_ids.len(), self.triangles.len());
        if ids != 0 && ids != triangles {
            let k = key(KEY_FACE_IDS);
            return Err(Problem::new(&k, format!("`{k}` has {ids} items for {triangles} triangles: give one per triangle, or none")));
        }
        Ok(())
    }
}

/// The scene keys of the arrays, inline in an object with `shape = "mesh"`.
pub(crate) const KEY_POSITIONS: &str = "positions";
pub(crate) const KEY_TRIANGLES: &str = "triangles";
pub(crate) const KEY_NORMALS: &str = "vertex_normals";
pub(crate) const KEY_UVS: &str = "uvs";
pub(crate) const KEY_COLORS: &str = "vertex_colors";
pub(crate) const KEY_FACE_IDS: &str = "face_ids";

/// An optional per-vertex array: empty or `n` items, each component within `bounds`.
fn per_vertex<const N: usize>(key: &str, n: usize, items: impl ExactSizeIterator<Item = [f32; N]>, bounds: Bounds) -> Checked {
    let len = items.len();
    if len != 0 && len != n {
        let why = format!("`{key}` has {len} items for {n} positions: give one per position, or none");
        return Err(Problem::new(key, why));
    }
    for (i, item) in items.enumerate() {
        components(&format!("{key}.{i}"), &item, bounds)?;
    }
    Ok(())
}

/// "`triangles.4.2` = 9: there is no vertex 9 (the mesh has 8 positions, 0..=7)".
pub(crate) fn no_vertex(key: &str, index: i64, count: usize) -> Problem {
    let have = match count {
        0 => "the mesh has no positions".to_string(),
        n => format!("the mesh has {n} positions, 0..={}", n - 1),
    };
    Problem::new(key, format!("`{key}` = {index}: there is no vertex {index} ({have})"))
}
