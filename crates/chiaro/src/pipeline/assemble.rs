//! Primitive assembly: consumes a draw's triangles and their vertex-stage
//! output; produces `SetupChunk`s — triangles culled against the view,
//! clipped where they cross the near plane or the guard band, set up and
//! binned into tiles. Chunks have a fixed size, so the result is the same
//! for any number of threads.

use super::bin::{bin_triangles, TileBins, TileGrid};
use super::clip::{clip_triangle, ClipPlanes};
use super::setup::{setup_triangle, TriSetup, Viewport, NOT_CLIPPED};
use super::vertex::DrawVertices;
use glam::{Vec3, Vec4};

/// Triangles per chunk: a clipped triangle yields at most 6 pieces, so a
/// chunk's pieces are always indexable by u16.
pub const TRI_CHUNK: usize = 8192;

/// Half-width of the guard band in pixels: the fixed-point range it needs.
pub const GUARD_BAND_PX: f32 = 32768.0;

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

/// The guard-band planes for a viewport.
pub fn clip_planes(vp: &Viewport) -> ClipPlanes {
    ClipPlanes {
        guard_x: 2.0 * GUARD_BAND_PX / vp.width as f32,
        guard_y: 2.0 * GUARD_BAND_PX / vp.height as f32,
    }
}

/// True when all three vertices are outside one of the view planes.
#[inline]
fn outside_view(c: &[Vec4; 3]) -> bool {
    let all = |f: &dyn Fn(Vec4) -> bool| c.iter().all(|&v| f(v));
    all(&|v| v.x > v.w) || all(&|v| v.x < -v.w) || all(&|v| v.y > v.w) || all(&|v| v.y < -v.w)
        || all(&|v| v.z < 0.0) || all(&|v| v.z > v.w)
}

/// Culls, clips, sets up and bins the triangles of `range`.
pub fn assemble_chunk(
    range: ChunkRange,
    triangles: &[[u32; 3]],
    verts: &DrawVertices,
    vp: &Viewport,
    grid: &TileGrid,
) -> SetupChunk {
    let planes = clip_planes(vp);
    let mut chunk = SetupChunk::default();
    for t in range.first..range.end {
        let tri = triangles[t as usize].map(|i| verts.clip[i as usize]);
        if outside_view(&tri) {
            continue;
        }
        if planes.contains(&tri) {
            chunk.tris.extend(setup_triangle(&tri, vp, range.draw, t, NOT_CLIPPED));
        } else {
            assemble_clipped(&tri, &planes, vp, range.draw, t, &mut chunk);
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
        let clip = piece.map(|v| v.clip);
        if let Some(mut setup) = setup_triangle(&clip, vp, draw, t, chunk.clipped.len() as u32) {
            chunk.clipped.push(setup.corner.map(|c| piece[c as usize].bary));
            setup.corner = [0, 1, 2];
            chunk.tris.push(setup);
        }
    }
}
