//! glTF mesh primitives as `TriMesh` pieces in their mesh's own space, each
//! triangle with its material id.

use super::accessor::{read_indices, read_vectors};
use super::material::Materials;
use super::{Doc, Warning};
use crate::geometry::TriMesh;
use ::gltf::json::mesh::{Mode, Primitive, Semantic};
use ::gltf::json::validation::Checked;
use ::gltf::json::{accessor::Accessor, Index};
use glam::{Vec2, Vec3};

/// The pieces of mesh `index`: one per primitive with triangles.
pub(super) fn read_mesh(doc: &Doc, index: usize, materials: &mut Materials, warnings: &mut Vec<Warning>) -> Result<Vec<TriMesh>, String> {
    let mesh = doc.root.meshes.get(index).ok_or_else(|| format!("mesh {index} does not exist"))?;
    let mut pieces = Vec::new();
    for (p, primitive) in mesh.primitives.iter().enumerate() {
        let name = format!("mesh {index} primitive {p}");
        let piece = read_primitive(doc, primitive, &name, warnings).map_err(|why| format!("{name}: {why}"))?;
        if let Some(mut piece) = piece {
            let id = materials.id(doc, primitive.material, warnings);
            piece.triangle_materials = vec![id; piece.triangles.len()];
            pieces.push(piece);
        }
    }
    Ok(pieces)
}

/// One primitive's vertices and triangles; None (with a warning) when it
/// draws no triangles.
fn read_primitive(doc: &Doc, primitive: &Primitive, name: &str, warnings: &mut Vec<Warning>) -> Result<Option<TriMesh>, String> {
    let mode = match primitive.mode {
        Checked::Valid(m @ (Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan)) => m,
        Checked::Valid(m) => {
            doc.warn(warnings, format_args!("{name}: mode {m:?} skipped (only triangles are drawn)"));
            return Ok(None);
        }
        Checked::Invalid => {
            doc.warn(warnings, format_args!("{name}: unknown mode, skipped"));
            return Ok(None);
        }
    };
    let attribute = |semantic| primitive.attributes.get(&Checked::Valid(semantic)).copied();
    let Some(position) = attribute(Semantic::Positions) else {
        doc.warn(warnings, format_args!("{name}: no POSITION attribute, skipped"));
        return Ok(None);
    };
    let positions: Vec<Vec3> = read_vectors(doc, position)?.into_iter().map(Vec3::from).collect();
    let n = positions.len();
    let normals = optional::<3>(doc, attribute(Semantic::Normals), n, name, "NORMAL", warnings)?;
    let uvs = optional::<2>(doc, attribute(Semantic::TexCoords(0)), n, name, "TEXCOORD_0", warnings)?;
    let normals = normals.into_iter().map(Vec3::from).collect();
    // glTF's v runs down the image, chiaro's (like OBJ's) up it: v ← 1 − v.
    let uvs = uvs.into_iter().map(|[u, v]| Vec2::new(u, 1.0 - v)).collect();
    let indices = match primitive.indices {
        Some(accessor) => read_indices(doc, accessor)?,
        None => (0..n as u32).collect(),
    };
    if let Some(&bad) = indices.iter().find(|&&i| i as usize >= n) {
        return Err(format!("vertex index {bad} is out of range ({n} vertices)"));
    }
    if mode == Mode::Triangles && indices.len() % 3 != 0 {
        let extra = indices.len() % 3;
        doc.warn(warnings, format_args!("{name}: {} indices, not a multiple of 3; the last {extra} ignored", indices.len()));
    }
    if primitive.targets.as_ref().is_some_and(|t| !t.is_empty()) {
        doc.warn(warnings, format_args!("{name}: morph targets ignored"));
    }
    let triangles = assemble(mode, &indices);
    if triangles.is_empty() {
        doc.warn(warnings, format_args!("{name}: no triangles"));
        return Ok(None);
    }
    Ok(Some(TriMesh { positions, normals, uvs, triangles, ..TriMesh::default() }))
}

/// A per-vertex attribute, or empty when the primitive has none or (with a
/// warning) has a different count of them than vertices.
fn optional<const N: usize>(
    doc: &Doc,
    accessor: Option<Index<Accessor>>,
    vertices: usize,
    name: &str,
    what: &str,
    warnings: &mut Vec<Warning>,
) -> Result<Vec<[f32; N]>, String> {
    let Some(accessor) = accessor else { return Ok(Vec::new()) };
    let values = read_vectors::<N>(doc, accessor)?;
    if values.len() != vertices {
        let count = values.len();
        doc.warn(warnings, format_args!("{name}: {count} {what} values for {vertices} vertices; ignored"));
        return Ok(Vec::new());
    }
    Ok(values)
}

/// The triangles of `indices` in `mode` (glTF 3.7.2.1): strip triangle i is
/// (v_i, v_{i+1+i%2}, v_{i+2−i%2}), fan triangle i is (v_{i+1}, v_{i+2}, v_0).
/// Strip triangles with a repeated vertex (joins between strips) are dropped.
fn assemble(mode: Mode, indices: &[u32]) -> Vec<[u32; 3]> {
    let triple = |w: &[u32]| <[u32; 3]>::try_from(w).ok();
    match mode {
        Mode::TriangleStrip => indices
            .windows(3)
            .enumerate()
            .filter_map(|(i, w)| {
                let [a, b, c] = triple(w)?;
                let distinct = a != b && b != c && a != c;
                distinct.then_some(if i % 2 == 0 { [a, b, c] } else { [a, c, b] })
            })
            .collect(),
        Mode::TriangleFan => match indices.split_first() {
            Some((&first, rest)) => rest.windows(2).filter_map(|w| <[u32; 2]>::try_from(w).ok().map(|[b, c]| [b, c, first])).collect(),
            None => Vec::new(),
        },
        _ => indices.chunks_exact(3).filter_map(triple).collect(),
    }
}
