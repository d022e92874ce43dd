//! STL import, ASCII and binary.
//!
//! Consumes the bytes of an .stl file; produces a `TriMesh` with positions and
//! triangles only. STL stores a soup of facets with unshared corners; corners
//! that are equal up to exporter noise are welded into one vertex (with
//! `weld_positions`, which keeps the first exact value), so smooth shading and
//! the topology report see a connected surface. Facet normals are
//! not vertex normals, so `normals` stays empty (the renderer computes them).
//!
//! The format is decided by size, never by the first word: a file is binary
//! iff its length is 84 + 50·n, with n the u32 facet count at byte 80 (real
//! binary files often have a header that begins with "solid"). Otherwise it
//! must be ASCII text starting with "solid".

use super::{read_bytes, too_many_triangles, weld_positions, MAX_TRIANGLES, MODEL_FILE_LIMIT};
use crate::files::open_regular;
use crate::geometry::TriMesh;
use crate::{Error, Result};
use glam::Vec3;
use std::fs::File;
use std::io::Read;
use std::path::Path;

/// Bytes of the binary header: an 80-byte comment and the u32 facet count.
const BINARY_HEADER_BYTES: usize = 84;
/// Bytes of one binary facet: normal and 3 corners (12 f32) and a u16 attribute.
const BINARY_FACET_BYTES: usize = 50;

/// Binary facets read from the file at a time (3.2 MB).
const CHUNK_FACETS: usize = 65536;

/// Reads the STL file at `path`: a binary one streamed in chunks, an ASCII
/// one (or a file that is neither) read whole.
pub(super) fn read_stl(path: &Path) -> Result<TriMesh> {
    let (mut file, len) = open_regular(path, MODEL_FILE_LIMIT).map_err(|r| r.at(path))?;
    let mut header = [0u8; BINARY_HEADER_BYTES];
    let binary = file.read_exact(&mut header).ok().and_then(|()| binary_facet_count(&header, len));
    let corners = match binary {
        Some(n) => read_binary(path, file, n)?,
        None => {
            let bytes = read_bytes(path)?;
            if starts_with_solid(&bytes) && !bytes.contains(&0) {
                read_ascii(path, &bytes)?
            } else {
                return Err(Error::file(path, not_stl_reason(&bytes)));
            }
        }
    };
    let (positions, remap) = weld_positions(&corners);
    let triangles = remap.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    Ok(TriMesh { positions, triangles, ..TriMesh::default() })
}

/// The facet count n when a file of `len` bytes beginning with `header` is
/// exactly a binary STL of n facets.
fn binary_facet_count(header: &[u8], len: u64) -> Option<usize> {
    let n = header_facet_count(header)? as usize;
    let expected = BINARY_HEADER_BYTES as u64 + BINARY_FACET_BYTES as u64 * n as u64;
    (len == expected).then_some(n)
}

/// The u32 at byte 80, when the file is long enough to have one.
fn header_facet_count(bytes: &[u8]) -> Option<u32> {
    let field = bytes.get(80..BINARY_HEADER_BYTES)?;
    Some(u32::from_le_bytes([field[0], field[1], field[2], field[3]]))
}

/// True when the text begins (after a BOM and blanks) with "solid".
fn starts_with_solid(bytes: &[u8]) -> bool {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let start = bytes.iter().position(|b| !b.is_ascii_whitespace()).unwrap_or(bytes.len());
    bytes[start..].get(..5).is_some_and(|w| w.eq_ignore_ascii_case(b"solid"))
}

/// Why a file that is neither kind of STL was refused.
fn not_stl_reason(bytes: &[u8]) -> String {
    let Some(n) = header_facet_count(bytes) else {
        return format!(
            "not an STL file: too short for binary STL ({} bytes, the header alone is {} bytes) \
             and not ASCII STL (it does not start with \"solid\")",
            bytes.len(),
            BINARY_HEADER_BYTES
        );
    };
    let expected = BINARY_HEADER_BYTES as u64 + BINARY_FACET_BYTES as u64 * n as u64;
    let size = format!(
        "the facet count at byte 80 says {n} facets, so {expected} bytes are expected, \
         but the file has {} bytes",
        bytes.len()
    );
    if starts_with_solid(bytes) {
        format!("truncated or corrupt binary STL: {size} (it starts with \"solid\" but holds binary data)")
    } else {
        format!("not an STL file: not ASCII STL (it does not start with \"solid\") and not binary STL ({size})")
    }
}

/// The corners of the `n` facets of a binary STL, 3 per facet, read from
/// `file` (past its header) in chunks of `CHUNK_FACETS`.
fn read_binary(path: &Path, mut file: File, n: usize) -> Result<Vec<Vec3>> {
    if n > MAX_TRIANGLES {
        return Err(too_many_triangles(path, n));
    }
    let mut corners = Vec::with_capacity(3 * n);
    let mut chunk = vec![0u8; CHUNK_FACETS.min(n) * BINARY_FACET_BYTES];
    for start in (0..n).step_by(CHUNK_FACETS) {
        let bytes = &mut chunk[..(n - start).min(CHUNK_FACETS) * BINARY_FACET_BYTES];
        file.read_exact(bytes).map_err(|e| Error::file(path, format!("cannot read facet {}: {e} (did the file change?)", start + 1)))?;
        for (index, facet) in bytes.chunks_exact(BINARY_FACET_BYTES).enumerate() {
            // Bytes 0..12 are the facet normal, 48..50 the attribute word: unused.
            let f32_at = |at: usize| f32::from_le_bytes([facet[at], facet[at + 1], facet[at + 2], facet[at + 3]]);
            for corner in 0..3 {
                let at = 12 + 12 * corner;
                let p = Vec3::new(f32_at(at), f32_at(at + 4), f32_at(at + 8));
                if !p.is_finite() {
                    return Err(Error::file(path, format!("facet {} has a non-finite vertex coordinate {p}", start + index + 1)));
                }
                corners.push(p);
            }
        }
    }
    Ok(corners)
}

/// Where an ASCII STL parser is: between facets or inside one.
struct AsciiState {
    in_facet: bool,
    /// Corners of the facet being read.
    loop_corners: Vec<Vec3>,
    /// Corners of all finished facets, 3 per triangle.
    corners: Vec<Vec3>,
}

/// The corners of an ASCII STL; facets with more than 3 corners are fanned.
fn read_ascii(path: &Path, bytes: &[u8]) -> Result<Vec<Vec3>> {
    let text = String::from_utf8_lossy(bytes);
    let mut state = AsciiState { in_facet: false, loop_corners: Vec::new(), corners: Vec::new() };
    for (index, line) in text.lines().enumerate() {
        let line_no = index + 1;
        ascii_line(&mut state, line).map_err(|why| Error::file(path, format!("line {line_no}: {why}")))?;
        if state.corners.len() > 3 * MAX_TRIANGLES {
            return Err(too_many_triangles(path, format!("more than {MAX_TRIANGLES}")));
        }
    }
    if state.in_facet {
        return Err(Error::file(path, "the file ends inside a facet (truncated?)"));
    }
    Ok(state.corners)
}

/// Applies one line of ASCII STL to `state`.
fn ascii_line(state: &mut AsciiState, line: &str) -> Result<(), String> {
    let mut words = line.split_whitespace();
    let Some(keyword) = words.next() else { return Ok(()) };
    let inside = |wanted: bool| {
        if state.in_facet == wanted {
            Ok(())
        } else if wanted {
            Err(format!("\"{keyword}\" outside a facet"))
        } else {
            Err(format!("\"{keyword}\" inside a facet (missing \"endfacet\")"))
        }
    };
    match keyword.to_ascii_lowercase().as_str() {
        "solid" | "endsolid" => inside(false)?,
        "facet" => {
            inside(false)?;
            state.in_facet = true;
            state.loop_corners.clear();
        }
        "outer" | "endloop" => inside(true)?,
        "vertex" => {
            inside(true)?;
            if state.loop_corners.len() > MAX_TRIANGLES {
                return Err(format!("a facet with more than {MAX_TRIANGLES} vertices"));
            }
            state.loop_corners.push(parse_vertex(words)?);
        }
        "endfacet" => {
            inside(true)?;
            state.in_facet = false;
            let c = &state.loop_corners;
            if c.len() < 3 {
                return Err(format!("a facet with {} vertices (3 needed)", c.len()));
            }
            for i in 1..c.len() - 1 {
                state.corners.extend_from_slice(&[c[0], c[i], c[i + 1]]);
            }
        }
        _ => return Err(format!("unexpected {:?}: not ASCII STL", crate::error::one_line(keyword))),
    }
    Ok(())
}

/// The three finite numbers after "vertex".
fn parse_vertex<'a>(mut words: impl Iterator<Item = &'a str>) -> Result<Vec3, String> {
    let mut xyz = [0.0f32; 3];
    for c in &mut xyz {
        let word = words.next().ok_or("a vertex needs 3 coordinates")?;
        *c = word.parse().map_err(|_| format!("bad vertex coordinate {:?}", crate::error::one_line(word)))?;
    }
    if words.next().is_some() {
        return Err("a vertex has more than 3 coordinates".into());
    }
    let p = Vec3::from(xyz);
    if !p.is_finite() {
        return Err(format!("non-finite vertex coordinate {p}"));
    }
    Ok(p)
}
