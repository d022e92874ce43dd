//! Rasterisation of one tile: consumes the tile's binned triangles in
//! submission order; produces the tile's visibility buffer — for every
//! sample the depth and the id of the nearest triangle covering it.
//! Coverage is exact (integer edge functions, top-left rule); depth is a
//! plane per triangle, nearer = greater (reversed depth).

use super::buffers::{Fragment, TileBuffers, MAX_TILE_FRAGMENTS};
use super::samples::SUBPIXEL;
use super::setup::TriSetup;
use super::tile::TileRect;

/// Rasterises `tri` (id `id`) into the tile: the depth test keeps the
/// nearest (greatest) depth; ties go to the triangle drawn first.
#[inline(always)]
pub fn rasterize_triangle<const N: usize>(tri: &TriSetup, id: u32, rect: &TileRect, offsets: &[(i32, i32); N], buf: &mut TileBuffers) {
    cover_samples(tri, rect, offsets, |slot, z| {
        if z > buf.depth[slot] && z <= 1.0 {
            buf.depth[slot] = z;
            buf.ids[slot] = id;
        }
    });
}

/// Rasterises a tested triangle: as `rasterize_triangle`, where
/// `keep(slot)` also holds.
#[inline(always)]
pub fn rasterize_tested<const N: usize>(
    tri: &TriSetup,
    id: u32,
    rect: &TileRect,
    offsets: &[(i32, i32); N],
    buf: &mut TileBuffers,
    keep: impl Fn(usize) -> bool,
) {
    cover_samples(tri, rect, offsets, |slot, z| {
        if z > buf.depth[slot] && z <= 1.0 && keep(slot) {
            buf.depth[slot] = z;
            buf.ids[slot] = id;
        }
    });
}

/// Collects the samples of a transparent triangle that lie in front of the
/// opaque surfaces and where `keep(slot)` holds (the depth buffer is left as it is).
#[inline(always)]
pub fn collect_fragments<const N: usize>(
    tri: &TriSetup,
    id: u32,
    rect: &TileRect,
    offsets: &[(i32, i32); N],
    buf: &mut TileBuffers,
    keep: impl Fn(usize) -> bool,
) {
    let (depth, frags) = (&buf.depth, &mut buf.frags);
    cover_samples(tri, rect, offsets, |slot, z| {
        if z > depth[slot] && z <= 1.0 && frags.len() < MAX_TILE_FRAGMENTS && keep(slot) {
            frags.push(Fragment { slot: slot as u32, id, z, color: glam::Vec3::ZERO, k: 1.0 });
        }
    });
}

/// Boxes at least this wide (one sample per pixel) are walked as spans.
const SPAN_MIN_PX: u32 = 12;

/// One sample per pixel, wide triangles: on each row the covered pixels are
/// the interval where all three E(x) = E(x0) + a·S·(x − x0) are ≥ 0, found
/// exactly with integer division, so only covered pixels are visited.
#[inline(always)]
fn cover_spans(tri: &TriSetup, rect: &TileRect, (ox, oy): (i32, i32), [x0, y0, x1, y1]: [u32; 4], mut visit: impl FnMut(usize, f32)) {
    let bbox = tri.pixel_box();
    let depth_offset = (tri.dz_dx * ox as f32 + tri.dz_dy * oy as f32) / SUBPIXEL as f32;
    for y in y0..=y1 {
        let sample_y = y as i64 * SUBPIXEL + oy as i64;
        let sample_x0 = x0 as i64 * SUBPIXEL + ox as i64;
        let (mut lo, mut hi) = (0i64, (x1 - x0) as i64);
        for e in &tri.edges {
            let (v, step) = (e.at(sample_x0, sample_y), e.a as i64 * SUBPIXEL);
            if step > 0 && v < 0 {
                // v + step·k ≥ 0 ⇔ k ≥ ⌈−v / step⌉
                lo = lo.max((-v + step - 1) / step);
            } else if step < 0 {
                // v + step·k ≥ 0 ⇔ k ≤ ⌊v / −step⌋ (none when v < 0)
                hi = hi.min(if v < 0 { -1 } else { v / -step });
            } else if step == 0 && v < 0 {
                hi = -1;
            }
        }
        let z_row = tri.z_origin + tri.dz_dy * (y - bbox[1]) as f32 + depth_offset;
        let row = ((y - rect.y0) * rect.pitch) as usize;
        for k in lo..=hi {
            let x = x0 + k as u32;
            visit(row + (x - rect.x0) as usize, z_row + tri.dz_dx * (x - bbox[0]) as f32);
        }
    }
}

/// Calls `visit(slot, z)` for every sample of the tile that `tri` covers,
/// for a pattern of N samples whose offsets from the pixel corner are
/// `offsets`; slot = (row · pitch + column) · N + sample.
#[inline(always)]
pub fn cover_samples<const N: usize>(tri: &TriSetup, rect: &TileRect, offsets: &[(i32, i32); N], mut visit: impl FnMut(usize, f32)) {
    let bbox = tri.pixel_box();
    let x0 = bbox[0].max(rect.x0);
    let y0 = bbox[1].max(rect.y0);
    let x1 = bbox[2].min(rect.x1 - 1);
    let y1 = bbox[3].min(rect.y1 - 1);
    if x0 > x1 || y0 > y1 {
        return;
    }
    if N == 1 && x1 - x0 >= SPAN_MIN_PX {
        cover_spans(tri, rect, offsets[0], [x0, y0, x1, y1], visit);
        return;
    }
    // E at sample s of a pixel = E at the pixel corner + a·ox_s + b·oy_s.
    let mut edge_offset = [[0i64; 3]; N];
    let mut depth_offset = [0f32; N];
    for (s, &(ox, oy)) in offsets.iter().enumerate() {
        for (i, e) in tri.edges.iter().enumerate() {
            edge_offset[s][i] = e.a as i64 * ox as i64 + e.b as i64 * oy as i64;
        }
        depth_offset[s] = (tri.dz_dx * ox as f32 + tri.dz_dy * oy as f32) / SUBPIXEL as f32;
    }
    let step = tri.edges.map(|e| e.a as i64 * SUBPIXEL);
    for y in y0..=y1 {
        let y_fixed = y as i64 * SUBPIXEL;
        let mut e_row = tri.edges.map(|e| e.at(x0 as i64 * SUBPIXEL, y_fixed));
        let z_row = tri.z_origin + tri.dz_dy * (y - bbox[1]) as f32;
        let row = ((y - rect.y0) * rect.pitch) as usize;
        for x in x0..=x1 {
            let z_pixel = z_row + tri.dz_dx * (x - bbox[0]) as f32;
            let base = (row + (x - rect.x0) as usize) * N;
            for s in 0..N {
                let e0 = e_row[0] + edge_offset[s][0];
                let e1 = e_row[1] + edge_offset[s][1];
                let e2 = e_row[2] + edge_offset[s][2];
                // Inside when no edge function is negative (sign bit of the OR).
                if (e0 | e1 | e2) >= 0 {
                    visit(base + s, z_pixel + depth_offset[s]);
                }
            }
            for i in 0..3 {
                e_row[i] += step[i];
            }
        }
    }
}
