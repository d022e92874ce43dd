//! Where a tile lies and how its samples and triangles are named: the
//! tile's rectangle, sample positions in it, and triangle ids (which setup
//! chunk and index, or none, or composited). The bottom of the tile pass:
//! rasterisation, shading and the passes all speak of these.

use super::assemble::TRI_CHUNK;
use super::clip::MAX_CLIPPED;
use super::samples::SUBPIXEL;
use crate::scene::limits::MAX_SCENE_TRIANGLES;

/// Id of a sample no triangle covers.
pub const NO_TRIANGLE: u32 = u32::MAX;
/// Id of a sample whose colour transparency composited: it is its own.
pub const COMPOSITED: u32 = u32::MAX - 1;

/// The most chunks a frame has: its at most MAX_SCENE_TRIANGLES triangles
/// cut every TRI_CHUNK, whatever the draws (`assemble::chunk_ranges`).
pub const MAX_CHUNKS: usize = MAX_SCENE_TRIANGLES.div_ceil(TRI_CHUNK);

// Every id of such a frame (chunk < MAX_CHUNKS, piece index below
// (MAX_CLIPPED − 2)·TRI_CHUNK) is below 0xffff_0000, clear of NO_TRIANGLE and COMPOSITED.
const _: () = assert!(MAX_CHUNKS < 0xffff && (MAX_CLIPPED - 2) * TRI_CHUNK <= 0x1_0000 && COMPOSITED >= 0xffff_0000);

/// Where to find a triangle id's setup: chunk (high 16 bits), index (low 16).
#[inline]
pub fn triangle_id(chunk: usize, index: usize) -> u32 {
    debug_assert!(chunk < 0xffff && index < 0x1_0000, "triangle id out of range: chunk {chunk}, index {index}");
    ((chunk as u32) << 16) | index as u32
}

/// Where a tile lies and how its buffers are laid out.
#[derive(Clone, Copy, Debug)]
pub struct TileRect {
    pub x0: u32,
    pub y0: u32,
    /// Exclusive ends.
    pub x1: u32,
    pub y1: u32,
    /// Row pitch of the buffers, in pixels.
    pub pitch: u32,
}

/// A sample position in 1/SUBPIXEL pixel from the tile origin.
pub type SamplePos = (f32, f32);

/// Position of sample `s` of the pixel (x, y) of `rect`.
#[inline(always)]
pub fn sample_pos(rect: &TileRect, x: u32, y: u32, offset: (i32, i32)) -> SamplePos {
    (((x - rect.x0) as i64 * SUBPIXEL + offset.0 as i64) as f32, ((y - rect.y0) as i64 * SUBPIXEL + offset.1 as i64) as f32)
}
