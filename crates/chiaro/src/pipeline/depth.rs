//! Depth pass: the hidden-surface problem solved from somewhere else than
//! the eye (a light). Consumes draws and a clip transform; produces a depth
//! map (reversed depth, 0 where nothing is seen) made by the same vertex,
//! assembly and rasterisation stages as the image, one sample per texel.
//! Surfaces with opacity K < 1 cover a fraction K of the texels (a fixed
//! stipple), so a filtered lookup lets through about 1 − K of the light.

use super::assemble::{assemble_chunk, chunk_ranges, SetupChunk};
use super::bin::TileGrid;
use super::raster::cover_samples;
use super::samples::SamplePattern;
use super::setup::Viewport;
use super::tile::TileRect;
use super::vertex::{transform_vertices, DrawVertices};
use crate::frame::Draw;
use crate::simd;
use glam::Mat4;
use rayon::prelude::*;

/// Renders the nearest depth of every caster through `clip_from_world`.
pub fn render_depth(casters: &[&Draw], clip_from_world: Mat4, width: u32, height: u32) -> Vec<f32> {
    let verts: Vec<DrawVertices> =
        casters.iter().map(|d| transform_vertices(d, clip_from_world, width, height, false, DrawVertices::default())).collect();
    let pattern = SamplePattern::new(1);
    let grid = TileGrid::new(width, height);
    let vp = Viewport::new(width, height, &pattern);
    let chunks: Vec<SetupChunk> = chunk_ranges(casters.iter().map(|d| d.mesh.triangles.len()))
        .par_iter()
        .map(|r| {
            let draw = casters[r.draw as usize];
            let vp = Viewport { flips_winding: draw.flips_winding, ..vp };
            assemble_chunk(*r, &draw.mesh.triangles, &verts[r.draw as usize], &vp, &grid, |_| 0)
        })
        .collect();
    let offsets: [(i32, i32); 1] = [pattern.offsets[0]];
    let tiles: Vec<Vec<f32>> = (0..grid.count())
        .into_par_iter()
        .map(|t| {
            simd::wide(
                #[inline(always)]
                || depth_tile(casters, &chunks, &grid, t, &offsets),
            )
        })
        .collect();
    grid.place(tiles.iter().map(Vec::as_slice), 1)
}

/// The depth of tile `t`: the greatest (nearest) depth per texel. Inlined
/// into each of `simd::wide`'s copies.
#[inline(always)]
fn depth_tile(casters: &[&Draw], chunks: &[SetupChunk], grid: &TileGrid, t: usize, offsets: &[(i32, i32); 1]) -> Vec<f32> {
    let [x0, y0, x1, y1] = grid.rect(t);
    let w = x1 - x0;
    let rect = TileRect { x0, y0, x1, y1, pitch: w };
    let mut depth = vec![0.0f32; (w * (y1 - y0)) as usize];
    for chunk in chunks {
        for &i in chunk.bins.tile(t) {
            let tri = &chunk.tris[i as usize];
            let draw = casters[tri.draw as usize];
            let k = draw.materials[draw.material_of_triangle(tri.tri as usize)].opacity;
            cover_samples(tri, &rect, offsets, |slot, z| {
                if z > depth[slot] && z <= 1.0 && (k >= 1.0 || stipple(x0 + slot as u32 % w, y0 + slot as u32 / w) < k) {
                    depth[slot] = z;
                }
            });
        }
    }
    depth
}

/// A threshold in [0, 1) per texel, evenly spread over every 4 × 4 block
/// (the Bayer matrix): a surface kept where its K exceeds it covers K of them.
#[inline]
pub fn stipple(x: u32, y: u32) -> f32 {
    const BAYER: [u8; 16] = [0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5];
    (BAYER[((y & 3) * 4 + (x & 3)) as usize] as f32 + 0.5) / 16.0
}
