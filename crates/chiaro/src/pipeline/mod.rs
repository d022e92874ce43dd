//! The per-frame pipeline, one module per stage (data flows one way):
//!
//! frame (prepared draws, camera, lights)
//!   → shadows (a depth map from each shadow-casting light, by this same
//!     pipeline's depth pass; `crate::shadow` answers the lookups)
//!   → vertex (transform; Gouraud lighting)
//!   → assemble (cull, clip against near plane and guard band, setup, bin)
//!   → edges (chosen edges clipped, projected, chained, cut in steps, binned)
//!   → per tile, in parallel: raster (coverage, depth → triangle ids; opaque,
//!     then tested, then transparent fragments) → edge visibility (each
//!     step against the ids and depth planes) → shade (eq. 7 once per
//!     visible triangle and pixel) → composite (transparent fragments in
//!     depth order) → resolve (AA) → encoding; render passes, when asked,
//!     from the visibility buffer before compositing and the resolved colour
//!   → with edges, per tile again: overlay (anti-aliased lines) → encoding
//!   → image
//!
//! Every stage runs over fixed-size work items in a fixed order, so the
//! image is bit-identical for any number of threads.

pub mod assemble;
pub mod bin;
pub mod buffers;
pub mod clip;
pub mod composite;
pub mod depth;
pub mod edges;
pub mod overlay;
pub mod passes;
pub mod raster;
#[cfg(test)]
mod raster_tests;
pub mod resolve;
pub mod sample_test;
pub mod samples;
pub mod setup;
pub mod shade;
pub mod shadows;
pub mod tile;
pub mod triangle;
pub mod vertex;

use crate::cancel::CancelToken;
use crate::frame::{Frame, Target};
use crate::memory::{bytes_of, Budget, Use};
use crate::scene::LineStyle;
use crate::shadow::Shadows;
use crate::simd;
use crate::{Error, Result};
use assemble::{assemble_range, chunk_groups, chunk_ranges, ChunkRange, SetupChunk};
use bin::{bin_triangles, TileGrid, TILE};
use buffers::TileBuffers;
use composite::composite_tile;
use edges::{prepare_edges, ScreenEdges};
use overlay::{decide_visibility, draw_lines, line_paths, settle_short_runs, LineCoverage, LinePath};
use passes::{PassSet, Passes, PixelId, TilePasses};
use raster::{collect_fragments, rasterize_tested, rasterize_triangle};
use rayon::prelude::*;
use resolve::{encode, resolve_background, resolve_tile};
use sample_test::SampleTest;
use samples::SamplePattern;
use setup::Viewport;
use shade::shade_tile;
use std::time::{Duration, Instant};
use tile::{triangle_id, TileRect};
use triangle::ShadeInputs;
pub use vertex::VertexBuffers;
use vertex::{run_vertex_stage, DrawVertices};

/// How long each stage took, and how much work there was.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameStats {
    pub triangles: usize,
    /// Triangles (and clipped pieces) that reached rasterisation.
    pub triangles_setup: usize,
    /// Shadow maps (or the rays' BVH) of every shadow-casting light.
    pub shadow_ms: f64,
    /// Shadow maps rendered for this frame (the others were kept from earlier frames).
    pub shadow_maps_rendered: usize,
    /// The shadow rays' BVH was built for this frame (not kept from an earlier one).
    pub bvh_built: bool,
    pub vertex_ms: f64,
    pub setup_ms: f64,
    /// Wall time of the tile pass (raster + shade + resolve).
    pub tiles_ms: f64,
    /// CPU time summed over threads inside the tile pass.
    pub raster_cpu_ms: f64,
    pub shade_cpu_ms: f64,
    /// Choosing and projecting edges, and drawing them over the tiles.
    pub edges_ms: f64,
    pub total_ms: f64,
    /// The bytes the frame was counted to hold against its memory limit
    /// (`memory`): its meshes, buffers and shadows, an upper bound of its peak.
    pub memory_bytes: u64,
}

/// An 8-bit RGB image, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RgbImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<u8>,
}

/// Renders one frame with the lights' `shadows`; fails with
/// `Error::Cancelled` when `cancel` is set before the frame is done.
pub fn render_frame(frame: &Frame, buffers: &VertexBuffers, shadows: &Shadows, cancel: &CancelToken) -> Result<(RgbImage, FrameStats)> {
    let (image, _, _, stats) = render(frame, buffers, shadows, cancel, false, PassSet::NONE)?;
    Ok((image, stats))
}

/// Renders one frame and the extra outputs `set` asks for.
pub fn render_frame_with_passes(
    frame: &Frame,
    buffers: &VertexBuffers,
    shadows: &Shadows,
    cancel: &CancelToken,
    set: PassSet,
) -> Result<(RgbImage, Passes, FrameStats)> {
    let (image, _, passes, stats) = render(frame, buffers, shadows, cancel, false, set)?;
    Ok((image, passes, stats))
}

/// Renders one frame, and the visible (and hidden) runs of its edges as
/// polylines in pixels, for vector output.
pub fn render_frame_with_lines(
    frame: &Frame,
    buffers: &VertexBuffers,
    shadows: &Shadows,
    cancel: &CancelToken,
) -> Result<(RgbImage, Vec<LinePath>, FrameStats)> {
    let (image, paths, _, stats) = render(frame, buffers, shadows, cancel, true, PassSet::NONE)?;
    Ok((image, paths, stats))
}

/// Counts the frame's own buffers against `budget` before they are made:
/// per vertex its transformed copies (and Gouraud's terms), per triangle
/// its setup and a bin entry; per pixel the tiles' and the image's bytes,
/// the linear copy edges are drawn over and the passes; per thread its
/// tile buffers.
pub fn take_frame_memory(frame: &Frame, set: PassSet, budget: &mut Budget) -> Result<()> {
    let groups = 1 + frame.lights.shadowed;
    let (mut vertex_bytes, mut triangles) = (0u64, 0usize);
    for d in &frame.draws {
        let terms = if d.shading == crate::scene::Shading::Gouraud { 2 * groups } else { 0 };
        let per_vertex =
            bytes_of::<(glam::Vec3, glam::Vec3, glam::Vec4, setup::ScreenVertex, u8)>(1) + bytes_of::<crate::lighting::Terms>(terms);
        vertex_bytes += per_vertex * d.mesh.positions.len() as u64;
        triangles += d.mesh.triangles.len();
    }
    let setup = bytes_of::<(setup::TriSetup, u32)>(triangles);
    budget.take(Use::Geometry, vertex_bytes + setup, || format!("the vertex and setup buffers of {triangles} triangles"))?;
    let target = &frame.target;
    let pixels = target.width as usize * target.height as usize;
    let lines =
        if frame.draws.iter().any(|d| d.edges.is_some()) || frame.lines.style != LineStyle::Shaded { bytes_of::<f32>(3) } else { 0 };
    let passes = set.rgba as u64 * bytes_of::<[f32; 4]>(1)
        + set.depth as u64 * bytes_of::<f32>(1)
        + set.ids as u64 * bytes_of::<PixelId>(1)
        + set.normal as u64 * bytes_of::<[f32; 3]>(1);
    // Tiles, then the whole image: each byte twice.
    let per_pixel = 2 * (3 + passes) + lines;
    let threads = TileBuffers::bytes(TILE, target.samples as usize) * rayon::current_num_threads() as u64;
    let (w, h) = (target.width, target.height);
    budget.take(Use::Image, per_pixel * pixels as u64 + threads, || format!("a {w}×{h} image"))
}

fn render(
    frame: &Frame,
    buffers: &VertexBuffers,
    shadows: &Shadows,
    cancel: &CancelToken,
    with_paths: bool,
    set: PassSet,
) -> Result<(RgbImage, Vec<LinePath>, Passes, FrameStats)> {
    cancel.check()?;
    let start = Instant::now();
    let mut stats = FrameStats { triangles: frame.draws.iter().map(|d| d.mesh.triangles.len()).sum(), ..Default::default() };
    let mut reuse = buffers.take().into_iter();
    let verts: Vec<DrawVertices> = frame.draws.iter().map(|d| run_vertex_stage(frame, d, reuse.next().unwrap_or_default())).collect();
    let t_vertex = Instant::now();
    let pattern = SamplePattern::new(frame.target.samples);
    let grid = TileGrid::new(frame.target.width, frame.target.height);
    let chunks = if frame.lines.style == LineStyle::Wireframe { Vec::new() } else { assemble_frame(frame, &verts, &pattern, &grid) };
    stats.triangles_setup = chunks.iter().map(|c| c.tris.len()).sum();
    let t_setup = Instant::now();
    let edges = prepare_edges(frame, &verts, &grid, with_paths);
    let t_edges = Instant::now();
    cancel.check()?;
    let inputs = ShadeInputs { frame, shadows, chunks: &chunks, verts: &verts };
    let edges_ref = edges.as_ref();
    let (mut tiles, raster, shade) = match pattern.len() {
        4 => render_tiles::<4>(&inputs, edges_ref, &grid, &pattern, set, cancel),
        8 => render_tiles::<8>(&inputs, edges_ref, &grid, &pattern, set, cancel),
        16 => render_tiles::<16>(&inputs, edges_ref, &grid, &pattern, set, cancel),
        _ => render_tiles::<1>(&inputs, edges_ref, &grid, &pattern, set, cancel),
    }
    .ok_or(Error::Cancelled)?;
    let t_tiles = Instant::now();
    if let Some(e) = edges.as_ref().filter(|e| e.test_visibility) {
        settle_short_runs(e);
    }
    let (pixels, paths) = match &edges {
        Some(e) => (overlay_tiles(&frame.target, e, &grid, &mut tiles), if with_paths { line_paths(e) } else { Vec::new() }),
        None => (grid.place(tiles.iter().map(|t| t.rgb8.as_slice()), 3), Vec::new()),
    };
    let passes = place_passes(set, &grid, &tiles);
    drop(edges);
    buffers.give(verts);
    let end = Instant::now();
    stats.vertex_ms = ms(t_vertex - start);
    stats.setup_ms = ms(t_setup - t_vertex);
    stats.tiles_ms = ms(t_tiles - t_edges);
    stats.raster_cpu_ms = ms(raster);
    stats.shade_cpu_ms = ms(shade);
    stats.edges_ms = ms(t_edges - t_setup) + ms(end - t_tiles);
    stats.total_ms = ms(end - start);
    Ok((RgbImage { width: grid.width, height: grid.height, pixels }, paths, passes, stats))
}

/// The whole image's passes from the tiles' (the ones `set` asks for).
fn place_passes(set: PassSet, grid: &TileGrid, tiles: &[TilePixels]) -> Passes {
    let of: Vec<&TilePasses> = tiles.iter().filter_map(|t| t.passes.as_ref()).collect();
    Passes {
        width: grid.width,
        height: grid.height,
        rgba: set.rgba.then(|| grid.place(of.iter().map(|p| p.rgba.as_slice()), 1)),
        depth: set.depth.then(|| grid.place(of.iter().map(|p| p.depth.as_slice()), 1)),
        ids: set.ids.then(|| grid.place(of.iter().map(|p| p.ids.as_slice()), 1)),
        normal: set.normal.then(|| grid.place(of.iter().map(|p| p.normal.as_slice()), 1)),
    }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// Cuts the frame's triangles into fixed chunks (a chunk may span several
/// draws) and assembles them in parallel.
fn assemble_frame(frame: &Frame, verts: &[DrawVertices], pattern: &SamplePattern, grid: &TileGrid) -> Vec<SetupChunk> {
    let ranges = chunk_ranges(frame.draws.iter().map(|d| d.mesh.triangles.len()));
    let groups: Vec<&[ChunkRange]> = chunk_groups(&ranges).collect();
    let base = Viewport::new(frame.target.width, frame.target.height, pattern);
    groups
        .par_iter()
        .map(|group| {
            let mut chunk = SetupChunk::default();
            for r in *group {
                let draw = &frame.draws[r.draw as usize];
                let vp = Viewport { cull_backfaces: draw.cull_backfaces, flips_winding: draw.flips_winding, ..base };
                assemble_range(*r, &draw.mesh.triangles, &verts[r.draw as usize], &vp, |t| draw.layer_of_triangle(t) as u8, &mut chunk);
            }
            chunk.bins = bin_triangles(&chunk.tris, grid);
            chunk
        })
        .collect()
}

/// A tile's pixels: encoded, or linear RGB when edges are still to be drawn over them.
#[derive(Default)]
struct TilePixels {
    rgb8: Vec<u8>,
    linear: Vec<f32>,
    /// The tile's render passes, when any is asked for.
    passes: Option<TilePasses>,
}

/// Rasterises, shades and resolves tile `t` (deciding the visibility of the
/// edge steps in it on the way): its pixels, and the time spent rasterising
/// and shading. Inlined into each of `simd::wide`'s copies.
#[inline(always)]
fn render_tile<const N: usize>(
    inputs: &ShadeInputs,
    edges: Option<&ScreenEdges>,
    grid: &TileGrid,
    t: usize,
    offsets: &[(i32, i32); N],
    buf: &mut TileBuffers,
    set: PassSet,
) -> (TilePixels, Duration, Duration) {
    let [x0, y0, x1, y1] = grid.rect(t);
    let rect = TileRect { x0, y0, x1, y1, pitch: TILE };
    let start = Instant::now();
    buf.clear();
    rasterize_tile::<N>(inputs, t, &rect, offsets, buf);
    if let Some(e) = edges.filter(|e| e.test_visibility) {
        decide_visibility::<N>(inputs, e, t, &rect, buf);
    }
    let rastered = Instant::now();
    let mut passes = set.any().then(|| TilePasses::gather::<N>(inputs, set, &rect, offsets, buf));
    let target = &inputs.frame.target;
    if inputs.frame.lines.style == LineStyle::Shaded {
        shade_tile::<N>(inputs, &rect, offsets, buf);
        composite_tile::<N>(inputs, &rect, offsets, buf);
        resolve_tile::<N>(target, &rect, buf);
    } else {
        resolve_background(target, &rect, buf);
    }
    let pixels = if edges.is_some() {
        TilePixels { linear: buf.resolved.clone(), passes, ..Default::default() }
    } else {
        let mut rgb8 = vec![0u8; buf.resolved.len()];
        encode(&buf.resolved, target.output, &mut rgb8);
        if let Some(p) = &mut passes {
            p.set_colour(&buf.resolved);
        }
        TilePixels { rgb8, passes, ..Default::default() }
    };
    (pixels, rastered - start, rastered.elapsed())
}

/// The visibility buffer of tile `t`: opaque triangles first, in order; then
/// the tested ones, then the transparent ones' fragments.
#[inline(always)]
fn rasterize_tile<const N: usize>(inputs: &ShadeInputs, t: usize, rect: &TileRect, offsets: &[(i32, i32); N], buf: &mut TileBuffers) {
    for (c, chunk) in inputs.chunks.iter().enumerate() {
        for &i in chunk.bins.tile(t) {
            let tri = &chunk.tris[i as usize];
            let id = triangle_id(c, i as usize);
            match tri.layer {
                0 => rasterize_triangle::<N>(tri, id, rect, offsets, buf),
                1 => buf.tested.push(id),
                _ => buf.transparent.push(id),
            }
        }
    }
    let (tested, transparent) = (std::mem::take(&mut buf.tested), std::mem::take(&mut buf.transparent));
    let mut cache = std::mem::take(&mut buf.cache);
    let origin = (rect.x0 as i64 * samples::SUBPIXEL, rect.y0 as i64 * samples::SUBPIXEL);
    for &id in &tested {
        let test = SampleTest::new(inputs, id, &mut cache, origin);
        rasterize_tested::<N>(inputs.setup(id), id, rect, offsets, buf, |slot| test.keep::<N>(inputs, &cache, rect, offsets, slot));
    }
    for &id in &transparent {
        let test = SampleTest::new(inputs, id, &mut cache, origin);
        collect_fragments::<N>(inputs.setup(id), id, rect, offsets, buf, |slot| test.keep::<N>(inputs, &cache, rect, offsets, slot));
    }
    (buf.tested, buf.transparent, buf.cache) = (tested, transparent, cache);
}

/// Rasterises and shades every tile in parallel; the tiles' pixels, in
/// order. None when `cancel` was set (it is read before each tile).
fn render_tiles<const N: usize>(
    inputs: &ShadeInputs,
    edges: Option<&ScreenEdges>,
    grid: &TileGrid,
    pattern: &SamplePattern,
    set: PassSet,
    cancel: &CancelToken,
) -> Option<(Vec<TilePixels>, Duration, Duration)> {
    let offsets: [(i32, i32); N] = pattern.offsets[..N].try_into().expect("pattern has N samples");
    let tiles: Vec<(TilePixels, Duration, Duration)> = (0..grid.count())
        .into_par_iter()
        .map_init(
            || TileBuffers::new(TILE, N),
            |buf, t| {
                (!cancel.is_cancelled()).then(|| {
                    simd::wide(
                        #[inline(always)]
                        || render_tile::<N>(inputs, edges, grid, t, &offsets, buf, set),
                    )
                })
            },
        )
        .collect::<Option<_>>()?;
    let (mut raster, mut shade) = (Duration::ZERO, Duration::ZERO);
    for (_, r, s) in &tiles {
        raster += *r;
        shade += *s;
    }
    Some((tiles.into_iter().map(|(p, _, _)| p).collect(), raster, shade))
}

/// Draws the edges over every tile in parallel, encodes, and assembles the image.
fn overlay_tiles(target: &Target, edges: &ScreenEdges, grid: &TileGrid, tiles: &mut [TilePixels]) -> Vec<u8> {
    let background = resolve::clamp_sample(target.background);
    tiles.par_iter_mut().enumerate().for_each_init(
        || LineCoverage::new(TILE),
        |cov, (t, tile)| {
            let [x0, y0, x1, y1] = grid.rect(t);
            let rect = TileRect { x0, y0, x1, y1, pitch: TILE };
            draw_lines(edges, t, &rect, background, &mut tile.linear, cov);
            tile.rgb8 = vec![0u8; tile.linear.len()];
            encode(&tile.linear, target.output, &mut tile.rgb8);
            if let Some(p) = &mut tile.passes {
                p.set_colour(&tile.linear);
            }
        },
    );
    grid.place(tiles.iter().map(|t| t.rgb8.as_slice()), 3)
}
