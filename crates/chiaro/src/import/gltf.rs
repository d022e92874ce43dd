//! glTF 2.0 import (`.gltf` JSON with its buffers, or binary `.glb`).
//!
//! Consumes the file and the buffers and images it names; produces one
//! `TriMesh` in world space: every mesh instance of the default scene (or,
//! without one, of every root node) placed by its node's world transform, its
//! normals by the inverse transpose, and the winding of mirrored instances
//! flipped. Triangles, strips and fans are read; points and lines are skipped.
//!
//! - Normals when every primitive has NORMAL, UVs when every one has
//!   TEXCOORD_0 (else the renderer computes normals and projects UVs).
//! - One `FileMaterial` per glTF material used (see `material`), and an
//!   opaque default grey for primitives without one.
//! - Images stay encoded: `TextureSource::Embedded` for data URIs and buffer
//!   views, `TextureSource::File` for files next to the .gltf.
//!
//! The `gltf` crate supplies the JSON types only: its document API indexes
//! without checks, its validation panics on an out-of-range POSITION accessor
//! and its GLB and accessor readers can underflow on hostile lengths. So the
//! GLB container, buffers and accessors are read here with every reference,
//! offset and length checked: a file that cannot be used is one `Error` line,
//! and optional parts that are missing or unknown become warnings.

mod accessor;
mod buffers;
mod material;
mod primitive;

use super::{read_bytes, too_many_triangles, too_many_vertices, Warning};
use super::{MAX_TRIANGLES, MAX_VERTICES};
use crate::geometry::{flips_winding, normal_matrix, TriMesh};
use crate::{Error, Result};
use ::gltf::json;
use glam::{Affine3A, Mat4, Quat, Vec3};
use std::borrow::Cow;
use std::path::Path;

/// Required extensions that change how geometry is stored: such a file
/// cannot be read. Other unsupported required extensions are warnings.
const GEOMETRY_EXTENSIONS: [&str; 3] = ["KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_meshopt_compression"];
/// Required extensions this reader handles (any component type is read).
const SUPPORTED_EXTENSIONS: [&str; 1] = ["KHR_mesh_quantization"];

/// A parsed glTF file: where it is, its JSON and the bytes of its buffers.
struct Doc<'a> {
    path: &'a Path,
    root: json::Root,
    buffers: Vec<Cow<'a, [u8]>>,
}

impl Doc<'_> {
    /// A warning about this file.
    fn warn(&self, warnings: &mut Vec<Warning>, what: impl std::fmt::Display) {
        warnings.push(format!("{}: {what}", self.path.display()));
    }
}

/// Reads the glTF or GLB file at `path`.
pub(super) fn read_gltf(path: &Path, warnings: &mut Vec<Warning>) -> Result<TriMesh> {
    let bytes = read_bytes(path)?;
    let fail = |why: String| Error::file(path, why);
    let (json_bytes, bin) = if bytes.starts_with(b"glTF") { buffers::split_glb(&bytes).map_err(fail)? } else { (&bytes[..], None) };
    let root: json::Root =
        serde_json::from_slice(json_bytes).map_err(|e| fail(format!("invalid glTF JSON: {}", crate::error::one_line(&e.to_string()))))?;
    check_asset(&root, path, warnings).map_err(fail)?;
    let buffers = buffers::load_buffers(path, &root, bin).map_err(fail)?;
    let doc = Doc { path, root, buffers };
    let mut materials = material::Materials::default();
    let mut meshes: Vec<Option<Vec<TriMesh>>> = vec![None; doc.root.meshes.len()];
    let mut out = TriMesh::default();
    for (mesh, world) in instances(&doc, warnings).map_err(fail)? {
        let slot = meshes.get_mut(mesh).ok_or_else(|| fail(format!("mesh {mesh} does not exist")))?;
        if slot.is_none() {
            *slot = Some(primitive::read_mesh(&doc, mesh, &mut materials, warnings).map_err(fail)?);
        }
        for piece in slot.iter().flatten() {
            append_placed(path, &mut out, piece, &world)?;
        }
    }
    out.materials = materials.into_list();
    super::normalise_normals(path, &mut out, warnings);
    Ok(out)
}

/// Refuses glTF 1.0 and files that need a geometry extension; warns about
/// other required extensions, which are ignored.
fn check_asset(root: &json::Root, path: &Path, warnings: &mut Vec<Warning>) -> Result<(), String> {
    let version = &root.asset.version;
    if !version.starts_with("2.") {
        return Err(format!("glTF version {version:?} is not supported (only 2.x)"));
    }
    for name in &root.extensions_required {
        if GEOMETRY_EXTENSIONS.contains(&name.as_str()) {
            return Err(format!("requires the extension {name}, which is not supported"));
        }
        if !SUPPORTED_EXTENSIONS.contains(&name.as_str()) {
            warnings.push(format!("{}: requires the extension {name}, which is not supported; ignored", path.display()));
        }
    }
    Ok(())
}

/// Every mesh instance to draw, as (mesh index, world transform): the nodes
/// of the default scene, or every root node, each with its descendants.
/// A node reached a second time (not allowed: nodes form trees) is skipped.
fn instances(doc: &Doc, warnings: &mut Vec<Warning>) -> Result<Vec<(usize, Affine3A)>, String> {
    let mut stack: Vec<(usize, Affine3A)> = scene_roots(doc, warnings).into_iter().rev().map(|n| (n, Affine3A::IDENTITY)).collect();
    let mut visited = vec![false; doc.root.nodes.len()];
    let mut out = Vec::new();
    while let Some((index, parent)) = stack.pop() {
        let node = doc.root.nodes.get(index).ok_or_else(|| format!("node {index} does not exist"))?;
        let seen = visited.get_mut(index).map(|v| std::mem::replace(v, true)).unwrap_or(true);
        if seen {
            doc.warn(warnings, format_args!("node {index} is reached twice (nodes must form trees); drawn once"));
            continue;
        }
        let world = parent * local_transform(node).map_err(|why| format!("node {index}: {why}"))?;
        if let Some(mesh) = node.mesh {
            if node.skin.is_some() {
                doc.warn(warnings, format_args!("node {index}: skin ignored, the mesh is drawn unposed"));
            }
            out.push((mesh.value(), world));
        }
        let children = node.children.iter().flatten().rev();
        stack.extend(children.map(|child| (child.value(), world)));
    }
    Ok(out)
}

/// The nodes of the default scene; without one (or with a bad index), every
/// node that is no node's child.
fn scene_roots(doc: &Doc, warnings: &mut Vec<Warning>) -> Vec<usize> {
    let root = &doc.root;
    if let Some(index) = root.scene {
        match root.get(index) {
            Some(scene) => return scene.nodes.iter().map(|n| n.value()).collect(),
            None => doc.warn(warnings, format_args!("scene {} does not exist; drawing every root node", index.value())),
        }
    }
    let mut is_child = vec![false; root.nodes.len()];
    for child in root.nodes.iter().flat_map(|n| n.children.iter().flatten()) {
        if let Some(flag) = is_child.get_mut(child.value()) {
            *flag = true;
        }
    }
    is_child.iter().enumerate().filter(|(_, &child)| !child).map(|(n, _)| n).collect()
}

/// A node's transform: its column-major matrix, else T·R·S.
fn local_transform(node: &json::Node) -> Result<Affine3A, String> {
    let matrix = match node.matrix {
        Some(m) => Mat4::from_cols_array(&m),
        None => Mat4::from_scale_rotation_translation(
            Vec3::from(node.scale.unwrap_or([1.0; 3])),
            node.rotation.map_or(Quat::IDENTITY, |r| Quat::from_array(r.0).normalize()),
            Vec3::from(node.translation.unwrap_or([0.0; 3])),
        ),
    };
    if !matrix.is_finite() {
        return Err("its transform is not finite (a zero rotation quaternion?)".into());
    }
    Ok(Affine3A::from_mat4(matrix))
}

/// Appends `piece` (in its mesh's space) placed by `world`: positions by the
/// matrix, normals by its inverse transpose, winding swapped by a mirror.
fn append_placed(path: &Path, out: &mut TriMesh, piece: &TriMesh, world: &Affine3A) -> Result<()> {
    if out.positions.len() + piece.positions.len() > MAX_VERTICES {
        return Err(too_many_vertices(path, format!("more than {MAX_VERTICES}")));
    }
    if out.triangles.len() + piece.triangles.len() > MAX_TRIANGLES {
        return Err(too_many_triangles(path, format!("more than {MAX_TRIANGLES}")));
    }
    let normal = normal_matrix(world);
    let flip = flips_winding(world);
    let placed = TriMesh {
        positions: piece.positions.iter().map(|&p| world.transform_point3(p)).collect(),
        normals: piece.normals.iter().map(|&n| normal * n).collect(),
        uvs: piece.uvs.clone(),
        colors: piece.colors.clone(),
        triangles: piece.triangles.iter().map(|&[a, b, c]| if flip { [a, c, b] } else { [a, b, c] }).collect(),
        triangle_materials: piece.triangle_materials.clone(),
        ..TriMesh::default()
    };
    out.append(&placed);
    Ok(())
}
