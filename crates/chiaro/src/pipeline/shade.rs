//! Shading of one tile: consumes the visibility buffer, the set-up triangles
//! and the vertex-stage output; produces the tile's RGB8 pixels. Each visible
//! triangle is shaded once per pixel (samples of a pixel that the same
//! triangle covers share the result), so cost follows pixels × lights, not
//! overdraw; flat triangles are shaded once per run of samples.

use super::assemble::SetupChunk;
use super::frame::{Draw, Frame};
use super::raster::{TileBuffers, TileRect, NO_TRIANGLE};
use super::resolve::{clamp_sample, encode};
use super::samples::SUBPIXEL;
use super::setup::{TriSetup, NOT_CLIPPED};
use super::vertex::DrawVertices;
use crate::lighting::illuminate;
use crate::scene::Shading;
use glam::Vec3;

/// Where to find a triangle id's setup: chunk (high 16 bits), index (low 16).
#[inline]
pub fn triangle_id(chunk: usize, index: usize) -> u32 {
    ((chunk as u32) << 16) | index as u32
}

/// Everything shading reads, bundled.
pub struct ShadeInputs<'a> {
    pub frame: &'a Frame,
    pub chunks: &'a [SetupChunk],
    pub verts: &'a [DrawVertices],
}

/// Shades and resolves every pixel of the tile into `out` (RGB8, rect-sized rows).
pub fn shade_tile<const N: usize>(
    inputs: &ShadeInputs,
    rect: &TileRect,
    offsets: &[(i32, i32); N],
    buf: &TileBuffers,
    out: &mut [u8],
) {
    let background = clamp_sample(inputs.frame.target.background);
    let output = inputs.frame.target.output;
    let width = (rect.x1 - rect.x0) as usize;
    let mut flat_cache = (NO_TRIANGLE, Vec3::ZERO);
    for y in rect.y0..rect.y1 {
        let row = ((y - rect.y0) * rect.pitch) as usize;
        for x in rect.x0..rect.x1 {
            let base = (row + (x - rect.x0) as usize) * N;
            let mut sum = Vec3::ZERO;
            let mut shaded = [(NO_TRIANGLE, Vec3::ZERO); N];
            for s in 0..N {
                let id = buf.ids[base + s];
                let colour = if id == NO_TRIANGLE {
                    background
                } else if let Some(&(_, c)) = shaded[..s].iter().find(|e| e.0 == id) {
                    c
                } else {
                    let (ox, oy) = offsets[s];
                    let sample = (x as i64 * SUBPIXEL + ox as i64, y as i64 * SUBPIXEL + oy as i64);
                    clamp_sample(shade_visible(inputs, id, sample, &mut flat_cache))
                };
                shaded[s] = (id, colour);
                sum += colour;
            }
            let o = ((y - rect.y0) as usize * width + (x - rect.x0) as usize) * 3;
            out[o..o + 3].copy_from_slice(&encode(sum / N as f32, output));
        }
    }
}

/// Eq. 7 for triangle `id` at the fixed-point sample position.
fn shade_visible(inputs: &ShadeInputs, id: u32, sample: (i64, i64), flat_cache: &mut (u32, Vec3)) -> Vec3 {
    let chunk = &inputs.chunks[(id >> 16) as usize];
    let tri = &chunk.tris[(id & 0xffff) as usize];
    let draw = &inputs.frame.draws[tri.draw as usize];
    let verts = &inputs.verts[tri.draw as usize];
    let corners = draw.mesh.triangles[tri.tri as usize].map(|i| i as usize);
    match draw.shading {
        Shading::Flat => {
            if flat_cache.0 != id {
                *flat_cache = (id, shade_flat(inputs.frame, draw, verts, tri, corners));
            }
            flat_cache.1
        }
        Shading::Gouraud => {
            let b = barycentrics(tri, chunk, sample);
            let colors = if tri.back_facing { &verts.color_back } else { &verts.color_front };
            b.x * colors[corners[0]] + b.y * colors[corners[1]] + b.z * colors[corners[2]]
        }
        Shading::Phong => {
            let b = barycentrics(tri, chunk, sample);
            let m = &draw.materials[draw.material_of_triangle(tri.tri as usize)];
            let p = b.x * verts.p_world[corners[0]] + b.y * verts.p_world[corners[1]] + b.z * verts.p_world[corners[2]];
            let n = b.x * verts.n_world[corners[0]] + b.y * verts.n_world[corners[1]] + b.z * verts.n_world[corners[2]];
            let n = if tri.back_facing { -n } else { n }.normalize_or_zero();
            illuminate(p, n, inputs.frame.camera.to_viewer(p), m, &inputs.frame.lights)
        }
    }
}

/// Flat: eq. 7 once per triangle, at its centroid, with its face normal
/// turned towards the side that is seen.
fn shade_flat(frame: &Frame, draw: &Draw, verts: &DrawVertices, tri: &TriSetup, corners: [usize; 3]) -> Vec3 {
    let [p0, p1, p2] = corners.map(|i| verts.p_world[i]);
    let centroid = (p0 + p1 + p2) / 3.0;
    let outward = if draw.flips_winding { -1.0 } else { 1.0 };
    let side = if tri.back_facing { -outward } else { outward };
    let n = side * (p1 - p0).cross(p2 - p0).normalize_or_zero();
    let m = &draw.materials[draw.material_of_triangle(tri.tri as usize)];
    illuminate(centroid, n, frame.camera.to_viewer(centroid), m, &frame.lights)
}

/// Perspective-correct barycentrics in the original triangle:
/// λ_i = E_i / area (screen), b_i = (λ_i / w_i) / Σ_j (λ_j / w_j).
#[inline]
fn barycentrics(tri: &TriSetup, chunk: &SetupChunk, (x, y): (i64, i64)) -> Vec3 {
    let q = Vec3::new(
        tri.edges[0].at(x, y) as f32 * tri.inv_w[0],
        tri.edges[1].at(x, y) as f32 * tri.inv_w[1],
        tri.edges[2].at(x, y) as f32 * tri.inv_w[2],
    );
    let b = q / (q.x + q.y + q.z);
    if tri.clipped == NOT_CLIPPED {
        let mut orig = [0.0f32; 3];
        for i in 0..3 {
            orig[tri.corner[i] as usize] = b[i];
        }
        Vec3::from(orig)
    } else {
        let rows = &chunk.clipped[tri.clipped as usize];
        b.x * rows[0] + b.y * rows[1] + b.z * rows[2]
    }
}
