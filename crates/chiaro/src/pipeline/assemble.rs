//! Primitive assembly: consumes a draw's triangles and their vertex-stage
//! output; produces `SetupChunk`s — triangles culled against the view,
//! clipped where they cross the near plane or the guard band, set up and
//! binned into tiles. Chunks have a fixed size, so the result is the same
//! for any number of threads.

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

/// Which triangles one chunk covers.
#[derive(Clone, Copy, Debug)]
pub struct ChunkRange {
    pub draw: u32,
    pub first: u32,
    pub end: u32,
}

/// Cuts the draws, whose triangle counts `counts` gives in order, into
/// fixed chunks of at most TRI_CHUNK triangles.
pub fn chunk_ranges(counts: impl Iterator<Item = usize>) -> Vec<ChunkRange> {
    let mut ranges = Vec::new();
    for (d, n) in counts.enumerate() {
        for first in (0..n).step_by(TRI_CHUNK) {
            ranges.push(ChunkRange { draw: d as u32, first: first as u32, end: (first + TRI_CHUNK).min(n) as u32 });
        }
    }
    ranges
}

/// Culls, clips, sets up and bins the triangles of `range`; `layer(t)` is
/// the `frame::Layer` of triangle t.
pub fn assemble_chunk(
    range: ChunkRange,
    triangles: &[[u32; 3]],
    verts: &DrawVertices,
    vp: &Viewport,
    grid: &TileGrid,
    layer: impl Fn(usize) -> u8,
) -> SetupChunk {
    let planes = ClipPlanes::for_viewport(vp.width, vp.height);
    let mut chunk = SetupChunk::default();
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
            assemble_clipped(&clip, &planes, vp, range.draw, t, &mut chunk);
        }
        let l = layer(t as usize);
        for piece in &mut chunk.tris[first_piece..] {
            piece.layer = l;
        }
    }
    chunk.bins = bin_triangles(&chunk.tris, grid);
    chunk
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
