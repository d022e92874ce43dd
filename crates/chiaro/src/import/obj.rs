//! Wavefront OBJ import.
//!
//! Consumes an .obj text file (and, through `mtl`, the material libraries it
//! names); produces a `TriMesh` with one vertex per distinct (v, vt, vn)
//! corner, polygons triangulated (fanned when convex, cut into ears when not), and one material id per triangle.
//!
//! - Indices may be positive (1-based) or negative (relative to the vertices
//!   read so far); a corner may omit vt or vn (`v`, `v/vt`, `v//vn`).
//! - `uvs` is filled when any corner has a vt (corners without one get (0, 0));
//!   `normals` only when every corner has a vn (normalised), else left empty.
//! - Materials: every material of the libraries, in file order, then a default
//!   grey for each `usemtl` name no library defines (with a warning), then one
//!   unnamed default grey for faces before any `usemtl`, when needed.
//! - Points (`p`), lines (`l`), groups, smoothing groups and free-form
//!   geometry are ignored, and so are vertices no face uses (with a warning).
//!   Line continuations (`\`) are not supported.
//!
//! Errors name the line. (tobj was evaluated and not used: with mixed `v/vt`
//! and `v//vn` faces its single-index mode misaligns UVs, and it panics on a
//! short `Kd` line and on an out-of-range relative texture index.)

use super::mtl::{load_libraries, MtlLib};
use super::Warning;
use super::{read_bytes, too_many_triangles, too_many_vertices, MAX_TRIANGLES, MAX_VERTICES};
use crate::geometry::polygon::triangulate_polygon;
use crate::geometry::{FileMaterial, TriMesh};
use crate::{Error, Result};
use glam::{Vec2, Vec3};
use rustc_hash::FxHashMap;
use std::collections::HashMap;
use std::path::Path;

/// Marks a corner without vt or vn, and a face without a material.
const NONE: u32 = u32::MAX;
/// How many leading bytes are searched for NUL to reject binary files.
const BINARY_SNIFF_BYTES: usize = 8192;

/// One face corner: 0-based indices into positions, uvs and normals.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct Corner {
    v: u32,
    vt: u32,
    vn: u32,
}

/// One polygon: its corners are `corners[start..next face's start]`.
struct Face {
    start: usize,
    /// Index into `usemtl_names`, or NONE.
    usemtl: u32,
    line: usize,
}

/// Everything the OBJ statements define, before the mesh is built.
#[derive(Default)]
struct ObjData {
    positions: Vec<Vec3>,
    uvs: Vec<Vec2>,
    normals: Vec<Vec3>,
    corners: Vec<Corner>,
    faces: Vec<Face>,
    triangles: usize,
    /// The names given to `usemtl`, in order of first use, and their slots.
    usemtl_names: Vec<String>,
    usemtl_slot: HashMap<String, u32>,
    current_usemtl: Option<u32>,
    /// `mtllib` arguments with their line numbers.
    mtllibs: Vec<(String, usize)>,
    /// Lines with statements this reader does not know: count and first one.
    unknown: (usize, Option<(usize, String)>),
}

/// Reads the OBJ file at `path` and the material libraries it names.
pub(super) fn read_obj(path: &Path, warnings: &mut Vec<Warning>) -> Result<TriMesh> {
    let bytes = read_bytes(path)?;
    if bytes[..bytes.len().min(BINARY_SNIFF_BYTES)].contains(&0) {
        return Err(Error::file(path, "binary data, not an OBJ text file"));
    }
    let text = String::from_utf8_lossy(&bytes);
    let mut data = ObjData::default();
    for (index, line) in text.lines().enumerate() {
        let line_no = index + 1;
        parse_line(&mut data, line, line_no).map_err(|why| Error::file(path, format!("line {line_no}: {why}")))?;
        if data.triangles > MAX_TRIANGLES {
            return Err(too_many_triangles(path, format!("more than {MAX_TRIANGLES}")));
        }
        if data.positions.len().max(data.corners.len()) > MAX_VERTICES {
            return Err(too_many_vertices(path, format!("more than {MAX_VERTICES}")));
        }
    }
    if data.faces.is_empty() {
        return Err(Error::file(path, no_faces_reason(&data)));
    }
    if let (count, Some((line, word))) = &data.unknown {
        warnings.push(format!("{}: ignored {count} line(s) with unknown statements, the first at line {line}: {word:?}", path.display()));
    }
    let library = load_libraries(path, &data.mtllibs, warnings);
    build_mesh(path, &data, &library, warnings)
}

/// Why a file without faces was refused: it holds no OBJ, or only points.
fn no_faces_reason(data: &ObjData) -> String {
    if data.positions.is_empty() {
        "no vertices and no faces: not an OBJ model".to_string()
    } else {
        format!("{} vertices but no faces (\"f\" lines): nothing to render", data.positions.len())
    }
}

/// Applies one line of OBJ to `data`.
fn parse_line(data: &mut ObjData, line: &str, line_no: usize) -> Result<(), String> {
    // Everything after '#' is a comment.
    let line = line.split('#').next().unwrap_or("");
    let mut words = line.split_whitespace();
    let Some(keyword) = words.next() else { return Ok(()) };
    let rest = line.trim_start()[keyword.len()..].trim();
    match keyword {
        "v" => {
            let p = Vec3::from(parse_floats::<3>(words, 3, "vertex")?);
            if !p.is_finite() {
                let n = data.positions.len() + 1;
                return Err(format!("vertex {n} has a non-finite coordinate {p}"));
            }
            data.positions.push(p);
        }
        "vt" => {
            let [u, v] = parse_floats::<2>(words, 1, "texture coordinate")?;
            if !(u.is_finite() && v.is_finite()) {
                return Err(format!("texture coordinate ({u}, {v}) is not finite"));
            }
            data.uvs.push(Vec2::new(u, v));
        }
        "vn" => {
            let n = Vec3::from(parse_floats::<3>(words, 3, "normal")?);
            if !n.is_finite() {
                return Err(format!("normal {n} is not finite"));
            }
            data.normals.push(n);
        }
        "f" => parse_face(data, words, line_no)?,
        "usemtl" => set_usemtl(data, rest),
        "mtllib" if !rest.is_empty() => data.mtllibs.push((rest.to_string(), line_no)),
        "o" | "g" | "s" | "l" | "p" | "mtllib" | "vp" | "cstype" | "deg" | "bmat" | "step" | "curv" | "curv2" | "surf" | "parm"
        | "trim" | "hole" | "scrv" | "sp" | "end" | "con" | "mg" | "bevel" | "c_interp" | "d_interp" | "lod" | "usemap" | "maplib"
        | "shadow_obj" | "trace_obj" | "ctech" | "stech" => {}
        _ => {
            data.unknown.0 += 1;
            if data.unknown.1.is_none() {
                data.unknown.1 = Some((line_no, crate::error::one_line(keyword)));
            }
        }
    }
    Ok(())
}

/// Up to N floats; at least `required` of them; missing ones are 0.
/// Extra numbers (a `w`, vertex colours) are ignored.
fn parse_floats<'a, const N: usize>(words: impl Iterator<Item = &'a str>, required: usize, what: &str) -> Result<[f32; N], String> {
    let mut out = [0.0f32; N];
    let mut found = 0;
    for (slot, word) in out.iter_mut().zip(words) {
        *slot = word.parse().map_err(|_| format!("bad {what} number {:?}", crate::error::one_line(word)))?;
        found += 1;
    }
    if found < required {
        return Err(format!("a {what} needs {required} numbers, found {found}"));
    }
    Ok(out)
}

/// Records the material of the faces that follow.
fn set_usemtl(data: &mut ObjData, name: &str) {
    let next = data.usemtl_names.len() as u32;
    let slot = *data.usemtl_slot.entry(name.to_string()).or_insert(next);
    if slot == next {
        data.usemtl_names.push(name.to_string());
    }
    data.current_usemtl = Some(slot);
}

/// Parses the corners of an `f` statement into `data`.
fn parse_face<'a>(data: &mut ObjData, words: impl Iterator<Item = &'a str>, line_no: usize) -> Result<(), String> {
    let start = data.corners.len();
    for word in words {
        if data.corners.len() >= MAX_VERTICES {
            return Err(format!("more than {MAX_VERTICES} face corners (MAX_VERTICES)"));
        }
        let corner = parse_corner(data, word).map_err(|why| {
            data.corners.truncate(start);
            format!("face corner {:?}: {why}", crate::error::one_line(word))
        })?;
        data.corners.push(corner);
    }
    let count = data.corners.len() - start;
    if count < 3 {
        data.corners.truncate(start);
        return Err(format!("a face needs at least 3 vertices, found {count}"));
    }
    data.triangles += count - 2;
    let usemtl = data.current_usemtl.unwrap_or(NONE);
    data.faces.push(Face { start, usemtl, line: line_no });
    Ok(())
}

/// `v`, `v/vt`, `v//vn` or `v/vt/vn`, resolved to 0-based indices.
fn parse_corner(data: &ObjData, word: &str) -> Result<Corner, String> {
    let mut parts = word.split('/');
    let v = parts.next().unwrap_or("");
    let vt = parts.next().unwrap_or("");
    let vn = parts.next().unwrap_or("");
    if parts.next().is_some() {
        return Err("more than 3 indices".into());
    }
    if v.is_empty() {
        return Err("no vertex index".into());
    }
    Ok(Corner {
        v: resolve_index(v, data.positions.len(), "vertex")?,
        vt: resolve_index(vt, data.uvs.len(), "texture coordinate")?,
        vn: resolve_index(vn, data.normals.len(), "normal")?,
    })
}

/// A 1-based or negative (relative) index as 0-based; "" is NONE. Positive
/// indices are range-checked once the whole file is read.
fn resolve_index(text: &str, count_so_far: usize, what: &str) -> Result<u32, String> {
    if text.is_empty() {
        return Ok(NONE);
    }
    let raw: i64 = text.parse().map_err(|_| format!("bad {what} index {text:?}"))?;
    let index = match raw {
        0 => return Err(format!("{what} index 0 (OBJ indices start at 1)")),
        r if r > 0 => r - 1,
        r => count_so_far as i64 + r,
    };
    if index < 0 {
        return Err(format!("{what} index {raw} points before the first {what}"));
    }
    u32::try_from(index).ok().filter(|&i| i != NONE).ok_or_else(|| format!("{what} index {raw} is too large"))
}

/// Checks every index against the final counts; names the face's line.
fn check_ranges(path: &Path, data: &ObjData) -> Result<()> {
    let counts = [data.positions.len(), data.uvs.len(), data.normals.len()];
    let names = ["vertex", "texture coordinate", "normal"];
    for (f, face) in data.faces.iter().enumerate() {
        let end = data.faces.get(f + 1).map_or(data.corners.len(), |next| next.start);
        for c in &data.corners[face.start..end] {
            for (k, index) in [c.v, c.vt, c.vn].into_iter().enumerate() {
                if index != NONE && index as usize >= counts[k] {
                    return Err(Error::file(
                        path,
                        format!(
                            "line {}: {} index {} is out of range (the file has {} {}s)",
                            face.line,
                            names[k],
                            index as u64 + 1,
                            counts[k],
                            names[k]
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Builds the indexed mesh: one vertex per distinct corner, polygons
/// triangulated (`geometry::polygon`).
fn build_mesh(path: &Path, data: &ObjData, library: &MtlLib, warnings: &mut Vec<Warning>) -> Result<TriMesh> {
    check_ranges(path, data)?;
    let with_uvs = data.corners.iter().any(|c| c.vt != NONE);
    let with_normals = data.corners.iter().all(|c| c.vn != NONE);
    let mut mesh = TriMesh::default();
    let mut vertex_of: FxHashMap<Corner, u32> = FxHashMap::default();
    let mut vertex = |c: Corner, mesh: &mut TriMesh| -> u32 {
        let key = Corner { v: c.v, vt: if with_uvs { c.vt } else { NONE }, vn: if with_normals { c.vn } else { NONE } };
        *vertex_of.entry(key).or_insert_with(|| {
            mesh.positions.push(data.positions[c.v as usize]);
            if with_uvs {
                mesh.uvs.push(data.uvs.get(c.vt as usize).copied().unwrap_or(Vec2::ZERO));
            }
            if with_normals {
                mesh.normals.push(data.normals[c.vn as usize]);
            }
            (mesh.positions.len() - 1) as u32
        })
    };
    let (materials, material_of_slot) = resolve_materials(path, data, library, warnings);
    mesh.triangles.reserve(data.triangles);
    let (mut ids, mut corners) = (Vec::new(), Vec::new());
    for (f, face) in data.faces.iter().enumerate() {
        let end = data.faces.get(f + 1).map_or(data.corners.len(), |next| next.start);
        ids.clear();
        ids.extend(data.corners[face.start..end].iter().map(|&c| vertex(c, &mut mesh)));
        corners.clear();
        corners.extend(ids.iter().map(|&i| mesh.positions[i as usize]));
        let before = mesh.triangles.len();
        triangulate_polygon(&corners, &ids, &mut mesh.triangles);
        if !materials.is_empty() {
            let m = material_of_slot(face.usemtl);
            mesh.triangle_materials.extend(std::iter::repeat_n(m, mesh.triangles.len() - before));
        }
    }
    mesh.materials = materials;
    super::normalise_normals(path, &mut mesh, warnings);
    warn_unused_vertices(path, data, warnings);
    Ok(mesh)
}

/// The mesh holds only the vertices faces use; say how many the file wasted.
fn warn_unused_vertices(path: &Path, data: &ObjData, warnings: &mut Vec<Warning>) {
    let mut used = vec![false; data.positions.len()];
    for c in &data.corners {
        used[c.v as usize] = true;
    }
    let unused = used.iter().filter(|&&u| !u).count();
    if unused > 0 {
        warnings.push(format!("{}: {unused} of {} vertices are used by no face and were dropped", path.display(), data.positions.len()));
    }
}

/// The mesh's materials and a map from a face's `usemtl` slot to a material id.
fn resolve_materials(
    path: &Path,
    data: &ObjData,
    library: &MtlLib,
    warnings: &mut Vec<Warning>,
) -> (Vec<FileMaterial>, impl Fn(u32) -> u32) {
    let mut materials = library.materials.clone();
    let mut id_of_slot = Vec::with_capacity(data.usemtl_names.len());
    let mut undefined: Vec<&str> = Vec::new();
    for name in &data.usemtl_names {
        let id = library.find(name).unwrap_or_else(|| {
            undefined.push(name);
            materials.push(FileMaterial { name: name.clone(), ..FileMaterial::DEFAULT_GREY });
            materials.len() - 1
        });
        id_of_slot.push(id as u32);
    }
    if !undefined.is_empty() {
        const LISTED: usize = 5;
        let names: Vec<String> = undefined.iter().take(LISTED).map(|n| format!("{n:?}")).collect();
        let more = undefined.len().saturating_sub(LISTED);
        let more = if more > 0 { format!(" and {more} more") } else { String::new() };
        warnings.push(format!(
            "{}: {} material(s) not defined by any material library, given the default grey: {}{more}",
            path.display(),
            undefined.len(),
            names.join(", ")
        ));
    }
    let any_bare_face = data.faces.iter().any(|f| f.usemtl == NONE);
    let default_id = if any_bare_face && !materials.is_empty() {
        materials.push(FileMaterial::DEFAULT_GREY);
        (materials.len() - 1) as u32
    } else {
        0
    };
    let lookup = move |slot: u32| if slot == NONE { default_id } else { id_of_slot[slot as usize] };
    (materials, lookup)
}
