//! Primitive assembly: consumes a draw's triangles and their vertex-stage
//! output; produces `SetupChunk`s — triangles culled against the view,
//! clipped where they cross the near plane or the guard band, set up and
//! binned into tiles. Chunks have a fixed size (a chunk may hold several
//! small draws), so the result is the same for any number of threads and
//! the number of chunks follows the triangles, not the draws.

use super::bin::{bin_triangles, TileBins, TileGrid};
use super::clip::{clip_triangle, ClipPlanes};
use super::setup::{project, setup_triangle, TriSetup, Viewport, NOT_CLIPPED};
use super::vertex::{DrawVertices, NEEDS_CLIP};
use glam::{Vec3, Vec4};

/// Triangles per chunk: a clipped triangle yields at most 6 pieces, so a
/// chunk's pieces are always indexable by u16.
pub const TRI_CHUNK: usize = 8192;

/// The set-up triangles of one chunk and their tile lists.
#[derive(Default)]
pub struct SetupChunk {
    pub tris: Vec<TriSetup>,
    /// Barycentric rows (in setup vertex order) of clipped pieces.
    pub clipped: Vec<[Vec3; 3]>,
    pub bins: TileBins,
}

/// Which triangles of one draw a chunk covers.
#[derive(Clone, Copy, Debug)]
pub struct ChunkRange {
    /// The chunk: the frame's triangles, all draws in order, cut every TRI_CHUNK.
    pub chunk: u32,
    pub draw: u32,
    pub first: u32,
    pub end: u32,
}

/// Cuts the draws, whose triangle counts `counts` gives in order, into
/// chunks of TRI_CHUNK consecutive triangles of the whole frame (a chunk
/// may span several small draws), as one range per draw and chunk, in order.
/// So there are ⌈total / TRI_CHUNK⌉ chunks, however the triangles are grouped.
pub fn chunk_ranges(counts: impl Iterator<Item = usize>) -> Vec<ChunkRange> {
    let mut ranges = Vec::new();
    let mut before = 0;
    for (d, n) in counts.enumerate() {
        let mut first = 0;
        while first < n {
            let at = before + first;
            let end = (first + TRI_CHUNK - at % TRI_CHUNK).min(n);
            ranges.push(ChunkRange { chunk: (at / TRI_CHUNK) as u32, draw: d as u32, first: first as u32, end: end as u32 });
            first = end;
        }
        before += n;
    }
    ranges
}

/// The ranges of each chunk, chunk by chunk.
pub fn chunk_groups(ranges: &[ChunkRange]) -> impl Iterator<Item = &[ChunkRange]> {
    ranges.chunk_by(|a, b| a.chunk == b.chunk)
}

/// Culls, clips, sets up and bins the triangles of `range` as a chunk of
/// their own; `layer(t)` is the `frame::Layer` of triangle t.
pub fn assemble_chunk(
    range: ChunkRange,
    triangles: &[[u32; 3]],
    verts: &DrawVertices,
    vp: &Viewport,
    grid: &TileGrid,
    layer: impl Fn(usize) -> u8,
) -> SetupChunk {
    let mut chunk = SetupChunk::default();
    assemble_range(range, triangles, verts, vp, layer, &mut chunk);
    chunk.bins = bin_triangles(&chunk.tris, grid);
    chunk
}

/// Culls, clips and sets up the triangles of `range` into `chunk` (not yet
/// binned); `layer(t)` is the `frame::Layer` of triangle t.
pub fn assemble_range(
    range: ChunkRange,
    triangles: &[[u32; 3]],
    verts: &DrawVertices,
    vp: &Viewport,
    layer: impl Fn(usize) -> u8,
    chunk: &mut SetupChunk,
) {
    let planes = ClipPlanes::for_viewport(vp.width, vp.height);
    for t in range.first..range.end {
        let [i0, i1, i2] = triangles[t as usize].map(|i| i as usize);
        let codes = [verts.outcode[i0], verts.outcode[i1], verts.outcode[i2]];
        let first_piece = chunk.tris.len();
        // All three vertices beyond one plane: nothing of it can be seen.
        if codes[0] & codes[1] & codes[2] & !NEEDS_CLIP != 0 {
            continue;
        }
        if (codes[0] | codes[1] | codes[2]) & NEEDS_CLIP == 0 {
            let screen = [verts.screen[i0], verts.screen[i1], verts.screen[i2]];
            chunk.tris.extend(setup_triangle(&screen, vp, range.draw, t, NOT_CLIPPED));
        } else {
            let clip = [verts.clip[i0], verts.clip[i1], verts.clip[i2]];
            assemble_clipped(&clip, &planes, vp, range.draw, t, chunk);
        }
        let l = layer(t as usize);
        for piece in &mut chunk.tris[first_piece..] {
            piece.layer = l;
        }
    }
}

/// Clips a triangle and sets up the fan of its polygon.
fn assemble_clipped(tri: &[Vec4; 3], planes: &ClipPlanes, vp: &Viewport, draw: u32, t: u32, chunk: &mut SetupChunk) {
    let poly = clip_triangle(tri, planes);
    for k in 1..poly.len.saturating_sub(1) {
        let piece = [poly.verts[0], poly.verts[k], poly.verts[k + 1]];
        let screen = piece.map(|v| project(v.clip, vp.width, vp.height));
        if let Some(mut setup) = setup_triangle(&screen, vp, draw, t, chunk.clipped.len() as u32) {
            chunk.clipped.push(setup.corner.map(|c| piece[c as usize].bary));
            setup.corner = [0, 1, 2];
            chunk.tris.push(setup);
        }
    }
}
