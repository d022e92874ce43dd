//! PLY (Stanford polygon file) import: ascii, binary_little_endian and
//! binary_big_endian, read with the `ply-rs-bw` crate.
//!
//! Consumes a .ply file; produces a `TriMesh` from its `vertex` element
//! (x, y, z as any numeric type; optional nx, ny, nz; optional UVs named
//! u/v, s/t, texture_u/texture_v or texture_s/texture_t) and its `face`
//! element (`vertex_indices` or `vertex_index`, a list of any integer type),
//! polygons triangulated (fanned when convex, cut into ears when not). Other elements and properties are ignored.
//!
//! Before any payload is read the header is checked against the limits and
//! against the file size, so a header that declares billions of elements
//! fails at once instead of looping or allocating.

use super::ply_binary::{size, Entries};
use super::{too_many_triangles, too_many_vertices, Warning, MAX_TRIANGLES, MAX_VERTICES};
use crate::geometry::polygon::triangulate_polygon;
use crate::geometry::TriMesh;
use crate::{Error, Result};
use glam::{Vec2, Vec3};
use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{BeginList, ElementDef, Encoding, Header, Property, PropertyAccess, PropertyAccessResult, PropertyType, ScalarType};
use std::io::{BufRead, BufReader};
use std::path::Path;

/// The read buffer: binary entries are decoded in place from it.
const READ_BUFFER_BYTES: usize = 1 << 16;
/// The names a face's index list may have.
const INDEX_LISTS: [&str; 2] = ["vertex_indices", "vertex_index"];
/// The (u, v) property name pairs accepted for texture coordinates.
const UV_NAMES: [(&str, &str); 4] = [("u", "v"), ("s", "t"), ("texture_u", "texture_v"), ("texture_s", "texture_t")];

/// Reads the PLY file at `path`.
pub(super) fn read_ply(path: &Path, warnings: &mut Vec<Warning>) -> Result<TriMesh> {
    let (file, file_len) = crate::files::open_regular(path, super::MODEL_FILE_LIMIT).map_err(|r| r.at(path))?;
    let mut reader = Reader::new(BufReader::with_capacity(READ_BUFFER_BYTES, file));
    check_magic(path, &mut reader)?;
    let header = Parser::<Skip>::new().read_header(&mut reader).map_err(|e| ply_error(path, e))?;
    let layout = Layout::from_header(path, &header, file_len)?;
    let mut reader = reader.into_inner();
    let mut mesh = TriMesh::default();
    let mut read = [false, false]; // vertex, face
    for (name, def) in &header.elements {
        let input = Input { path, encoding: &header.encoding, def };
        match name.as_str() {
            "vertex" => read_vertices(&input, &mut reader, &layout, &mut mesh)?,
            "face" => read_faces(&input, &mut reader, &layout, &mut mesh)?,
            _ => for_each_entry(&input, &mut reader, |_, _: Skip| Ok(()))?,
        }
        read[0] |= name == "vertex";
        read[1] |= name == "face";
        if read == [true, true] {
            break; // What follows (edges, materials ...) is not needed.
        }
    }
    check_normals(path, &mut mesh, warnings);
    Ok(mesh)
}

/// Where the entries of one element come from.
struct Input<'a> {
    path: &'a Path,
    encoding: &'a Encoding,
    def: &'a ElementDef,
}

/// Reads the entries of one element one by one (nothing is collected), in
/// the file's encoding, and hands each to `each` with its index.
fn for_each_entry<E: PropertyAccess>(
    input: &Input,
    reader: &mut BufReader<std::fs::File>,
    mut each: impl FnMut(usize, E) -> Result<()>,
) -> Result<()> {
    let parser = Parser::<E>::new();
    let mut line = String::new();
    let name = &input.def.name;
    for index in 0..input.def.count {
        let entry = match input.encoding {
            Encoding::Ascii => {
                line.clear();
                match reader.read_line(&mut line) {
                    Ok(0) => Err(format!("the file ends before {name} {index} (truncated?)")),
                    Ok(_) => parser.read_ascii_element(&line, input.def).map_err(|e| e.to_string()),
                    Err(e) => Err(e.to_string()),
                }
            }
            Encoding::BinaryLittleEndian => parser.read_little_endian_element(reader, input.def).map_err(|e| e.to_string()),
            Encoding::BinaryBigEndian => parser.read_big_endian_element(reader, input.def).map_err(|e| e.to_string()),
        };
        let entry = entry.map_err(|why| ply_error(input.path, format!("{name} {index} (counting from 0): {why}")))?;
        each(index, entry)?;
    }
    Ok(())
}

/// Appends the vertex element's positions, normals and UVs to `mesh`.
fn read_vertices(input: &Input, reader: &mut BufReader<std::fs::File>, layout: &Layout, mesh: &mut TriMesh) -> Result<()> {
    let Some(big_endian) = binary(input.encoding) else {
        return for_each_entry(input, reader, |i, v: PlyVertex| add_vertex(input.path, layout, mesh, i, &v));
    };
    let mut entries = Entries::new(reader, big_endian, input.def, vertex_slot);
    let (mut values, mut list) = ([0.0f64; 8], Vec::new());
    for i in 0..input.def.count {
        entries.read(&mut values, &mut list).map_err(|e| binary_error(input, i, e))?;
        let v = values.map(|x| x as f32);
        let v = PlyVertex { position: [v[0], v[1], v[2]], normal: [v[3], v[4], v[5]], uv: [v[6], v[7]] };
        add_vertex(input.path, layout, mesh, i, &v)?;
    }
    Ok(())
}

/// Vertex `i` checked and appended to `mesh`.
fn add_vertex(path: &Path, layout: &Layout, mesh: &mut TriMesh, i: usize, v: &PlyVertex) -> Result<()> {
    let p = Vec3::from(v.position);
    let uv = Vec2::from(v.uv);
    if !p.is_finite() || !uv.is_finite() {
        let what = if p.is_finite() { "texture coordinate" } else { "coordinate" };
        let why = format!("vertex {i} (counting from 0) has a non-finite {what}");
        return Err(Error::file(path, why));
    }
    mesh.positions.push(p);
    if layout.has_normals {
        mesh.normals.push(Vec3::from(v.normal).normalize_or_zero());
    }
    if layout.uv_names.is_some() {
        mesh.uvs.push(uv);
    }
    Ok(())
}

/// Appends the face element's polygons, triangulated (`geometry::polygon`),
/// to `mesh` (whose vertices are read already).
fn read_faces(input: &Input, reader: &mut BufReader<std::fs::File>, layout: &Layout, mesh: &mut TriMesh) -> Result<()> {
    let mut face = Face::default();
    let Some(big_endian) = binary(input.encoding) else {
        return for_each_entry(input, reader, |f, entry: PlyFace| {
            let ids: Vec<i64> = match entry.signed.is_empty() {
                true => entry.unsigned.iter().map(|&i| i64::from(i)).collect(),
                false => entry.signed.iter().map(|&i| i64::from(i)).collect(),
            };
            face.add(input.path, layout, mesh, f, &ids)
        });
    };
    let index_list = |name: &str| INDEX_LISTS.contains(&name).then_some(0);
    let mut entries = Entries::new(reader, big_endian, input.def, index_list);
    let mut list = Vec::new();
    let mut ids = Vec::new();
    for f in 0..input.def.count {
        entries.read(&mut [], &mut list).map_err(|e| binary_error(input, f, e))?;
        ids.clear();
        ids.extend(list.iter().map(|&i| i as i64));
        face.add(input.path, layout, mesh, f, &ids)?;
    }
    Ok(())
}

/// A face's indices and corners, kept between faces (no allocation per face).
#[derive(Default)]
struct Face {
    ids: Vec<u32>,
    corners: Vec<Vec3>,
}

impl Face {
    /// Face `f` (its vertex indices `ids`) checked and triangulated into `mesh`.
    fn add(&mut self, path: &Path, layout: &Layout, mesh: &mut TriMesh, f: usize, ids: &[i64]) -> Result<()> {
        checked_indices(ids, layout.vertex_count, &mut self.ids)
            .map_err(|why| Error::file(path, format!("face {f} (counting from 0): {why}")))?;
        self.corners.clear();
        self.corners.extend(self.ids.iter().map(|&i| mesh.positions.get(i as usize).copied().unwrap_or_default()));
        triangulate_polygon(&self.corners, &self.ids, &mut mesh.triangles);
        if mesh.triangles.len() > MAX_TRIANGLES {
            return Err(too_many_triangles(path, format!("more than {MAX_TRIANGLES}")));
        }
        Ok(())
    }
}

/// Some(big endian) for the binary encodings, None for ASCII.
fn binary(encoding: &Encoding) -> Option<bool> {
    match encoding {
        Encoding::Ascii => None,
        Encoding::BinaryLittleEndian => Some(false),
        Encoding::BinaryBigEndian => Some(true),
    }
}

/// Where a vertex property goes in the values of `PlyVertex` order: x y z, nx ny nz, u v.
fn vertex_slot(name: &str) -> Option<usize> {
    match name {
        "x" => Some(0),
        "y" => Some(1),
        "z" => Some(2),
        "nx" => Some(3),
        "ny" => Some(4),
        "nz" => Some(5),
        _ => UV_NAMES.iter().find_map(|(u, v)| (*u == name).then_some(6).or((*v == name).then_some(7))),
    }
}

/// A binary entry that could not be read, as a one-line error with its place.
fn binary_error(input: &Input, index: usize, e: std::io::Error) -> Error {
    let name = &input.def.name;
    let why =
        if e.kind() == std::io::ErrorKind::UnexpectedEof { "the file ends inside it (truncated?)".to_string() } else { e.to_string() };
    ply_error(input.path, format!("{name} {index} (counting from 0): {why}"))
}

/// Drops the file's normals (with a warning) when one is zero or not finite,
/// so the renderer computes normals instead.
fn check_normals(path: &Path, mesh: &mut TriMesh, warnings: &mut Vec<Warning>) {
    let bad = mesh.normals.iter().filter(|n| **n == Vec3::ZERO).count();
    if bad > 0 {
        warnings.push(format!("{}: {bad} zero-length or non-finite normal(s); ignoring the file's normals", path.display()));
        mesh.normals.clear();
    }
}

/// Refuses files that do not begin with the line "ply".
fn check_magic(path: &Path, reader: &mut Reader<BufReader<std::fs::File>>) -> Result<()> {
    let start = reader.get_mut().fill_buf().map_err(|e| Error::file(path, format!("cannot read file: {e}")))?;
    if start.starts_with(b"ply\n") || start.starts_with(b"ply\r") {
        Ok(())
    } else {
        Err(Error::file(path, "not a PLY file: it does not start with the line \"ply\""))
    }
}

/// A parser error as one line.
fn ply_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::file(path, format!("invalid PLY: {}", crate::error::one_line(&e.to_string())))
}

/// What the header says about the vertex and face elements.
struct Layout {
    vertex_count: usize,
    has_normals: bool,
    /// The accepted (u, v) names present, if any.
    uv_names: Option<(&'static str, &'static str)>,
}

impl Layout {
    fn from_header(path: &Path, header: &Header, file_len: u64) -> Result<Layout> {
        let fail = |why: String| Error::file(path, why);
        let vertex = header.elements.get("vertex").ok_or_else(|| fail("no \"vertex\" element".into()))?;
        let face = header.elements.get("face").ok_or_else(|| fail("no \"face\" element: a point cloud, nothing to render".into()))?;
        let scalar = |name: &str| matches!(vertex.properties.get(name).map(|p| &p.data_type), Some(PropertyType::Scalar(_)));
        if !["x", "y", "z"].iter().all(|n| scalar(n)) {
            return Err(fail("the vertex element has no x, y, z properties".into()));
        }
        check_index_list(face).map_err(fail)?;
        if vertex.count > MAX_VERTICES || vertex.count > u32::MAX as usize {
            return Err(too_many_vertices(path, vertex.count));
        }
        if face.count > MAX_TRIANGLES {
            return Err(too_many_triangles(path, format!("at least {}", face.count)));
        }
        check_data_size(header, file_len).map_err(fail)?;
        Ok(Layout {
            vertex_count: vertex.count,
            has_normals: ["nx", "ny", "nz"].iter().all(|n| scalar(n)),
            uv_names: UV_NAMES.into_iter().find(|(u, v)| scalar(u) && scalar(v)),
        })
    }
}

/// The face element must hold an integer list of vertex indices.
fn check_index_list(face: &ElementDef) -> Result<(), String> {
    let list = INDEX_LISTS.iter().find_map(|n| face.properties.get(*n));
    match list.map(|p| &p.data_type) {
        Some(PropertyType::List(_, ScalarType::Float | ScalarType::Double)) => {
            Err("the face vertex indices are floating-point, not integers".into())
        }
        Some(PropertyType::List(_, _)) => Ok(()),
        _ => Err("the face element has no \"vertex_indices\" list".into()),
    }
}

/// Each element needs a minimum number of bytes per entry; the declared counts
/// must fit in the file (this also rejects entries without properties).
fn check_data_size(header: &Header, file_len: u64) -> Result<(), String> {
    let mut needed: u64 = 0;
    for (name, def) in &header.elements {
        let per_entry: u64 = def
            .properties
            .values()
            .map(|p| match (&header.encoding, &p.data_type) {
                // At least one digit and one separator per value.
                (Encoding::Ascii, _) => 2,
                (_, PropertyType::Scalar(t)) | (_, PropertyType::List(t, _)) => size(t) as u64,
            })
            .sum();
        if per_entry == 0 && def.count > 0 {
            return Err(format!("element \"{name}\" declares {} entries but no properties", def.count));
        }
        needed = needed.saturating_add(per_entry.saturating_mul(def.count as u64));
    }
    if needed > file_len {
        return Err(format!("the header declares at least {needed} bytes of data, but the file has only {file_len} bytes (truncated?)"));
    }
    Ok(())
}

/// The vertex indices of one face (PLY indices are 0-based) into `out`, checked.
fn checked_indices(ids: &[i64], vertex_count: usize, out: &mut Vec<u32>) -> Result<(), String> {
    if ids.len() < 3 {
        return Err(format!("a face needs at least 3 vertices, found {}", ids.len()));
    }
    if let Some(&bad) = ids.iter().find(|&&i| i < 0 || i >= vertex_count as i64) {
        return Err(format!("vertex index {bad} is out of range (the file has {vertex_count} vertices)"));
    }
    out.clear();
    out.extend(ids.iter().map(|&i| i as u32));
    Ok(())
}

/// An element whose entries are read and dropped.
struct Skip;

impl PropertyAccess for Skip {
    fn new() -> Self {
        Skip
    }
}

/// One entry of the vertex element (doubles are stored as f32, like the mesh).
#[derive(Default)]
struct PlyVertex {
    position: [f32; 3],
    normal: [f32; 3],
    uv: [f32; 2],
}

impl PlyVertex {
    fn set(&mut self, name: &str, value: f32) -> PropertyAccessResult {
        let slot = match name {
            "x" => &mut self.position[0],
            "y" => &mut self.position[1],
            "z" => &mut self.position[2],
            "nx" => &mut self.normal[0],
            "ny" => &mut self.normal[1],
            "nz" => &mut self.normal[2],
            _ => match UV_NAMES.iter().find(|(u, v)| *u == name || *v == name) {
                Some((u, _)) if *u == name => &mut self.uv[0],
                Some(_) => &mut self.uv[1],
                None => return PropertyAccessResult::Ignored,
            },
        };
        *slot = value;
        PropertyAccessResult::Set
    }
}

impl PropertyAccess for PlyVertex {
    fn new() -> Self {
        PlyVertex::default()
    }
    fn set_float(&mut self, name: &str, value: f32) -> PropertyAccessResult {
        self.set(name, value)
    }
    fn set_double(&mut self, name: &str, value: f64) -> PropertyAccessResult {
        // A double beyond f32 becomes infinite and is refused as non-finite.
        self.set(name, value as f32)
    }
    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        let value = match property {
            Property::Char(v) => v as f32,
            Property::UChar(v) => v as f32,
            Property::Short(v) => v as f32,
            Property::UShort(v) => v as f32,
            Property::Int(v) => v as f32,
            Property::UInt(v) => v as f32,
            Property::Float(v) => v,
            Property::Double(v) => v as f32,
            _ => return PropertyAccessResult::Ignored,
        };
        self.set(name, value)
    }
}

/// One entry of the face element: its index list, signed or unsigned.
#[derive(Default)]
struct PlyFace {
    signed: Vec<i32>,
    unsigned: Vec<u32>,
}

impl PropertyAccess for PlyFace {
    fn new() -> Self {
        PlyFace::default()
    }
    fn begin_list_int(&mut self, name: &str, _len: usize) -> BeginList<'_, i32> {
        if INDEX_LISTS.contains(&name) {
            BeginList::Fill(&mut self.signed)
        } else {
            BeginList::UseSetter
        }
    }
    fn begin_list_uint(&mut self, name: &str, _len: usize) -> BeginList<'_, u32> {
        if INDEX_LISTS.contains(&name) {
            BeginList::Fill(&mut self.unsigned)
        } else {
            BeginList::UseSetter
        }
    }
    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        if !INDEX_LISTS.contains(&name) {
            return PropertyAccessResult::Ignored;
        }
        self.signed = match property {
            Property::ListChar(v) => v.into_iter().map(i32::from).collect(),
            Property::ListUChar(v) => v.into_iter().map(i32::from).collect(),
            Property::ListShort(v) => v.into_iter().map(i32::from).collect(),
            Property::ListUShort(v) => v.into_iter().map(i32::from).collect(),
            _ => return PropertyAccessResult::Ignored,
        };
        PropertyAccessResult::Set
    }
}
