//! The per-frame pipeline, one module per stage (data flows one way):
//!
//! frame (prepared draws, camera, lights)
//!   → shadows (a depth map from each shadow-casting light, by this same pipeline)
//!   → vertex (transform; Gouraud lighting)
//!   → assemble (cull, clip against near plane and guard band, setup, bin)
//!   → per tile, in parallel: raster (coverage, depth → triangle ids; opaque,
//!     then tested, then transparent fragments) → shade (eq. 7 once per
//!     visible triangle and pixel) → composite (transparent fragments in
//!     depth order) → resolve (AA, encoding)
//!   → image
//!
//! Every stage runs over fixed-size work items in a fixed order, so the
//! image is bit-identical for any number of threads.

pub mod assemble;
pub mod bin;
pub mod clip;
pub mod composite;
pub mod depth;
pub mod frame;
pub mod raster;
pub mod resolve;
pub mod samples;
pub mod setup;
pub mod shade;
pub mod surface;
pub mod sample_test;
pub mod vertex;

use assemble::{assemble_chunk, chunk_ranges, SetupChunk};
use bin::{TileGrid, TILE};
use crate::shadow::Shadows;
use frame::Frame;
use composite::composite_tile;
use raster::{collect_fragments, rasterize_tested, rasterize_triangle, TileBuffers, TileRect};
use resolve::resolve_tile;
use sample_test::SampleTest;
use rayon::prelude::*;
use samples::SamplePattern;
use setup::Viewport;
use shade::{shade_tile, triangle_id, ShadeInputs};
use std::time::{Duration, Instant};
use vertex::{run_vertex_stage, DrawVertices};

/// How long each stage took, and how much work there was.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameStats {
    pub triangles: usize,
    /// Triangles (and clipped pieces) that reached rasterisation.
    pub triangles_setup: usize,
    /// Shadow maps (or the rays' BVH) of every shadow-casting light.
    pub shadow_ms: f64,
    pub vertex_ms: f64,
    pub setup_ms: f64,
    /// Wall time of the tile pass (raster + shade + resolve).
    pub tiles_ms: f64,
    /// CPU time summed over threads inside the tile pass.
    pub raster_cpu_ms: f64,
    pub shade_cpu_ms: f64,
    pub total_ms: f64,
}

/// An 8-bit RGB image, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RgbImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<u8>,
}

/// Renders one frame.
pub fn render_frame(frame: &Frame) -> (RgbImage, FrameStats) {
    let start = Instant::now();
    let mut stats = FrameStats { triangles: frame.draws.iter().map(|d| d.mesh.triangles.len()).sum(), ..Default::default() };
    let shadows = Shadows::build(frame);
    let t_shadows = Instant::now();
    stats.shadow_ms = ms(t_shadows - start);
    let verts: Vec<DrawVertices> = frame.draws.iter().map(|d| run_vertex_stage(frame, d)).collect();
    let t_vertex = Instant::now();
    let pattern = SamplePattern::new(frame.target.samples);
    let grid = TileGrid::new(frame.target.width, frame.target.height);
    let chunks = assemble_frame(frame, &verts, &pattern, &grid);
    stats.triangles_setup = chunks.iter().map(|c| c.tris.len()).sum();
    let t_setup = Instant::now();
    let inputs = ShadeInputs { frame, shadows: &shadows, chunks: &chunks, verts: &verts };
    let (image, raster, shade) = match pattern.len() {
        4 => render_tiles::<4>(&inputs, &grid, &pattern),
        8 => render_tiles::<8>(&inputs, &grid, &pattern),
        16 => render_tiles::<16>(&inputs, &grid, &pattern),
        _ => render_tiles::<1>(&inputs, &grid, &pattern),
    };
    let end = Instant::now();
    stats.vertex_ms = ms(t_vertex - t_shadows);
    stats.setup_ms = ms(t_setup - t_vertex);
    stats.tiles_ms = ms(end - t_setup);
    stats.raster_cpu_ms = ms(raster);
    stats.shade_cpu_ms = ms(shade);
    stats.total_ms = ms(end - start);
    (image, stats)
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// Cuts every draw into fixed chunks of triangles and assembles them in parallel.
fn assemble_frame(frame: &Frame, verts: &[DrawVertices], pattern: &SamplePattern, grid: &TileGrid) -> Vec<SetupChunk> {
    let ranges = chunk_ranges(frame.draws.iter().map(|d| d.mesh.triangles.len()));
    let base = Viewport::new(frame.target.width, frame.target.height, pattern);
    ranges
        .par_iter()
        .map(|r| {
            let draw = &frame.draws[r.draw as usize];
            let vp = Viewport { cull_backfaces: draw.cull_backfaces, flips_winding: draw.flips_winding, ..base };
            assemble_chunk(*r, &draw.mesh.triangles, &verts[r.draw as usize], &vp, grid, |t| draw.layer_of_triangle(t) as u8)
        })
        .collect()
}

/// Rasterises, shades and resolves tile `t`: its RGB8 pixels, and the time
/// spent rasterising and shading. Compiled for wider SIMD too, chosen at run
/// time where the CPU has it.
#[multiversion::multiversion(targets("x86_64+avx2+fma"))]
fn render_tile<const N: usize>(
    inputs: &ShadeInputs,
    grid: &TileGrid,
    t: usize,
    offsets: &[(i32, i32); N],
    buf: &mut TileBuffers,
) -> (Vec<u8>, Duration, Duration) {
    let [x0, y0, x1, y1] = grid.rect(t);
    let rect = TileRect { x0, y0, x1, y1, pitch: TILE };
    let start = Instant::now();
    buf.clear();
    // Opaque triangles first, in order; the others are kept for after them.
    for (c, chunk) in inputs.chunks.iter().enumerate() {
        for &i in chunk.bins.tile(t) {
            let tri = &chunk.tris[i as usize];
            let id = triangle_id(c, i as usize);
            match tri.layer {
                0 => rasterize_triangle::<N>(tri, id, &rect, offsets, buf),
                1 => buf.tested.push(id),
                _ => buf.transparent.push(id),
            }
        }
    }
    let (tested, transparent) = (std::mem::take(&mut buf.tested), std::mem::take(&mut buf.transparent));
    let mut cache = std::mem::take(&mut buf.cache);
    let origin = (x0 as i64 * samples::SUBPIXEL, y0 as i64 * samples::SUBPIXEL);
    for &id in &tested {
        let test = SampleTest::new(inputs, id, &mut cache, origin);
        rasterize_tested::<N>(inputs.setup(id), id, &rect, offsets, buf, |slot| test.keep::<N>(inputs, &cache, &rect, offsets, slot));
    }
    for &id in &transparent {
        let test = SampleTest::new(inputs, id, &mut cache, origin);
        collect_fragments::<N>(inputs.setup(id), id, &rect, offsets, buf, |slot| test.keep::<N>(inputs, &cache, &rect, offsets, slot));
    }
    (buf.tested, buf.transparent, buf.cache) = (tested, transparent, cache);
    let rastered = Instant::now();
    shade_tile::<N>(inputs, &rect, offsets, buf);
    composite_tile::<N>(inputs, &rect, offsets, buf);
    let mut out = vec![0u8; ((x1 - x0) * (y1 - y0) * 3) as usize];
    resolve_tile::<N>(&inputs.frame.target, &rect, buf, &mut out);
    (out, rastered - start, rastered.elapsed())
}

/// Rasterises and shades every tile in parallel, then assembles the image.
fn render_tiles<const N: usize>(
    inputs: &ShadeInputs,
    grid: &TileGrid,
    pattern: &SamplePattern,
) -> (RgbImage, Duration, Duration) {
    let offsets: [(i32, i32); N] = pattern.offsets[..N].try_into().expect("pattern has N samples");
    let tiles: Vec<(Vec<u8>, Duration, Duration)> = (0..grid.count())
        .into_par_iter()
        .map_init(|| TileBuffers::new(TILE, N), |buf, t| render_tile::<N>(inputs, grid, t, &offsets, buf))
        .collect();
    let (mut raster, mut shade) = (Duration::ZERO, Duration::ZERO);
    for (_, r, s) in &tiles {
        raster += *r;
        shade += *s;
    }
    let pixels = grid.place(tiles.iter().map(|(out, _, _)| out.as_slice()), 3);
    (RgbImage { width: grid.width, height: grid.height, pixels }, raster, shade)
}
