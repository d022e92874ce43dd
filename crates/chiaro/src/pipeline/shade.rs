//! Shading of one tile: consumes the visibility buffer, the set-up triangles
//! and the vertex-stage output; produces the tile's RGB8 pixels. Each visible
//! triangle is shaded once per pixel (samples of a pixel that the same
//! triangle covers share the result), so cost follows pixels × lights, not
//! overdraw. Phong samples are lit eight at a time (lane types); flat
//! triangles once per run of samples; Gouraud interpolates vertex results.

use super::assemble::SetupChunk;
use super::frame::{Draw, Frame};
use super::raster::{TileBuffers, TileRect, NO_TRIANGLE};
use super::resolve::resolve_tile;
use super::samples::SUBPIXEL;
use super::setup::{TriSetup, NOT_CLIPPED};
use super::vertex::DrawVertices;
use crate::lanes::{F32x8, Vec3x8, LANES};
use crate::lighting::{illuminate, illuminate_lanes};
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

/// Up to eight Phong samples of one draw and material, waiting to be lit.
struct PhongBatch {
    key: (u32, u32),
    len: usize,
    slots: [usize; LANES],
    p: Vec3x8,
    n: Vec3x8,
}

impl PhongBatch {
    fn new() -> PhongBatch {
        PhongBatch { key: (u32::MAX, 0), len: 0, slots: [0; LANES], p: Vec3x8::default(), n: Vec3x8::default() }
    }

    #[inline(always)]
    fn push(&mut self, slot: usize, p: Vec3, n: Vec3) {
        self.p.set_lane(self.len, p);
        self.n.set_lane(self.len, n);
        self.slots[self.len] = slot;
        self.len += 1;
    }

    /// Lights the waiting samples and stores their intensities.
    #[inline(always)]
    fn flush(&mut self, inputs: &ShadeInputs, colors: &mut [Vec3]) {
        if self.len == 0 {
            return;
        }
        for i in self.len..LANES {
            self.p.set_lane(i, self.p.lane(0));
            self.n.set_lane(i, self.n.lane(0));
        }
        let frame = inputs.frame;
        let draw = &frame.draws[self.key.0 as usize];
        let v = frame.camera.to_viewer_lanes(self.p);
        let lit = illuminate_lanes(self.p, self.n, v, &draw.materials[self.key.1 as usize], &frame.lights);
        for i in 0..self.len {
            colors[self.slots[i]] = lit.lane(i);
        }
        self.len = 0;
    }
}

/// Shades every visible sample of the tile into `buf.colors`, then resolves
/// the pixels into `out` (RGB8, rect-sized rows).
#[inline(always)]
pub fn shade_tile<const N: usize>(
    inputs: &ShadeInputs,
    rect: &TileRect,
    offsets: &[(i32, i32); N],
    buf: &mut TileBuffers,
    out: &mut [u8],
) {
    let mut batch = PhongBatch::new();
    let mut tri = TriangleCache::EMPTY;
    let origin = (rect.x0 as i64 * SUBPIXEL, rect.y0 as i64 * SUBPIXEL);
    for y in rect.y0..rect.y1 {
        let row = ((y - rect.y0) * rect.pitch) as usize;
        let mut x = rect.x0;
        while x < rect.x1 {
            let base = (row + (x - rect.x0) as usize) * N;
            if x + LANES as u32 <= rect.x1 && is_phong_span(inputs, &buf.ids[base..base + LANES * N], &mut tri, origin) {
                let (ox, oy) = offsets[0];
                let start = (((x - rect.x0) as i64 * SUBPIXEL + ox as i64) as f32, ((y - rect.y0) as i64 * SUBPIXEL + oy as i64) as f32);
                let lit = shade_span(inputs, &tri, start);
                for k in 0..LANES {
                    buf.colors[base + k * N] = lit.lane(k);
                }
                x += LANES as u32;
                continue;
            }
            for s in 0..N {
                let id = buf.ids[base + s];
                if id == NO_TRIANGLE || buf.ids[base..base + s].contains(&id) {
                    continue;
                }
                if tri.id != id {
                    tri = TriangleCache::new(inputs, id, origin);
                }
                let (ox, oy) = offsets[s];
                let sample = (((x - rect.x0) as i64 * SUBPIXEL + ox as i64) as f32, ((y - rect.y0) as i64 * SUBPIXEL + oy as i64) as f32);
                let slot = base + s;
                match tri.shading {
                    Shading::Flat => buf.colors[slot] = tri.flat,
                    Shading::Gouraud => buf.colors[slot] = tri.interpolate(&tri.color, sample),
                    Shading::Phong => {
                        if batch.key != tri.key || batch.len == LANES {
                            batch.flush(inputs, &mut buf.colors);
                            batch.key = tri.key;
                        }
                        let b = tri.barycentrics(sample);
                        let n = b.x * tri.n[0] + b.y * tri.n[1] + b.z * tri.n[2];
                        batch.push(slot, b.x * tri.p[0] + b.y * tri.p[1] + b.z * tri.p[2], n.normalize_or_zero());
                    }
                }
            }
            x += 1;
        }
    }
    batch.flush(inputs, &mut buf.colors);
    resolve_tile::<N>(&inputs.frame.target, rect, buf, out);
}

/// True when every sample of the next LANES pixels (`ids`) is on one Phong
/// triangle; `tri` is then that triangle.
#[inline(always)]
fn is_phong_span(inputs: &ShadeInputs, ids: &[u32], tri: &mut TriangleCache, origin: (i64, i64)) -> bool {
    let id = ids[0];
    if id == NO_TRIANGLE || ids.iter().any(|&i| i != id) {
        return false;
    }
    if tri.id != id {
        *tri = TriangleCache::new(inputs, id, origin);
    }
    tri.shading == Shading::Phong
}

/// Phong for LANES pixels side by side on one triangle, starting at sample
/// position `start` (1/SUBPIXEL pixel from the tile origin): barycentrics,
/// interpolation and eq. 7 all eight lanes at once.
#[inline(always)]
fn shade_span(inputs: &ShadeInputs, tri: &TriangleCache, start: (f32, f32)) -> Vec3x8 {
    let mut x = F32x8::splat(start.0);
    for k in 0..LANES {
        x.0[k] += (k as i64 * SUBPIXEL) as f32;
    }
    let plane = |q: [f32; 3]| x * F32x8::splat(q[0]) + F32x8::splat(q[1] * start.1 + q[2]);
    let (q0, q1, q2) = (plane(tri.q[0]), plane(tri.q[1]), plane(tri.q[2]));
    let inv = F32x8::ONE / (q0 + q1 + q2);
    let (b0, b1, b2) = (q0 * inv, q1 * inv, q2 * inv);
    let blend = |a: &[Vec3; 3]| Vec3x8::splat(a[0]).scale(b0) + Vec3x8::splat(a[1]).scale(b1) + Vec3x8::splat(a[2]).scale(b2);
    let p = blend(&tri.p);
    let n = blend(&tri.n).normalize_or_zero();
    let frame = inputs.frame;
    let material = &frame.draws[tri.key.0 as usize].materials[tri.key.1 as usize];
    illuminate_lanes(p, n, frame.camera.to_viewer_lanes(p), material, &frame.lights)
}

/// What shading needs of the triangle it is on, gathered once per run of
/// samples: the vertex attributes in setup order (clipping and reordering
/// folded in) and q_i = E_i / w_i as planes over the tile's sample positions.
struct TriangleCache {
    id: u32,
    shading: Shading,
    /// (draw, material): Phong samples batch by it.
    key: (u32, u32),
    /// q_i(x, y) = q[i][0]·x + q[i][1]·y + q[i][2], x and y in 1/SUBPIXEL
    /// pixel from the tile origin.
    q: [[f32; 3]; 3],
    p: [Vec3; 3],
    /// Normals turned to the seen side.
    n: [Vec3; 3],
    /// Gouraud: vertex intensities of the seen side.
    color: [Vec3; 3],
    /// Flat: the triangle's one intensity.
    flat: Vec3,
}

impl TriangleCache {
    const EMPTY: TriangleCache = TriangleCache {
        id: NO_TRIANGLE,
        shading: Shading::Flat,
        key: (u32::MAX, 0),
        q: [[0.0; 3]; 3],
        p: [Vec3::ZERO; 3],
        n: [Vec3::ZERO; 3],
        color: [Vec3::ZERO; 3],
        flat: Vec3::ZERO,
    };

    fn new(inputs: &ShadeInputs, id: u32, origin: (i64, i64)) -> TriangleCache {
        let chunk = &inputs.chunks[(id >> 16) as usize];
        let tri = &chunk.tris[(id & 0xffff) as usize];
        let draw = &inputs.frame.draws[tri.draw as usize];
        let verts = &inputs.verts[tri.draw as usize];
        let corners = draw.mesh.triangles[tri.tri as usize].map(|i| i as usize);
        let material = draw.material_of_triangle(tri.tri as usize);
        let mut cache = TriangleCache { id, shading: draw.shading, key: (tri.draw, material as u32), ..Self::EMPTY };
        for i in 0..3 {
            let (e, w) = (&tri.edges[i], tri.inv_w[i] as f64);
            cache.q[i] = [(e.a as f64 * w) as f32, (e.b as f64 * w) as f32, (e.at(origin.0, origin.1) as f64 * w) as f32];
        }
        // Each setup vertex: an original vertex, or (clipped) a blend of the three.
        let clipped = (tri.clipped != NOT_CLIPPED).then(|| chunk.clipped[tri.clipped as usize]);
        let gather = |a: &[Vec3]| match clipped {
            None => tri.corner.map(|c| a[corners[c as usize]]),
            Some(rows) => rows.map(|r| r.x * a[corners[0]] + r.y * a[corners[1]] + r.z * a[corners[2]]),
        };
        match draw.shading {
            Shading::Flat => cache.flat = shade_flat(inputs.frame, draw, verts, tri, corners),
            Shading::Gouraud => cache.color = gather(if tri.back_facing { &verts.color_back } else { &verts.color_front }),
            Shading::Phong => {
                let side = if tri.back_facing { -1.0 } else { 1.0 };
                cache.p = gather(&verts.p_world);
                cache.n = gather(&verts.n_world).map(|n| side * n);
            }
        }
        cache
    }

    /// Perspective-correct barycentrics b_i = q_i / Σ_j q_j, q_i = λ_i / w_i.
    #[inline(always)]
    fn barycentrics(&self, (x, y): (f32, f32)) -> Vec3 {
        let q = Vec3::new(
            self.q[0][0] * x + self.q[0][1] * y + self.q[0][2],
            self.q[1][0] * x + self.q[1][1] * y + self.q[1][2],
            self.q[2][0] * x + self.q[2][1] * y + self.q[2][2],
        );
        q / (q.x + q.y + q.z)
    }

    #[inline(always)]
    fn interpolate(&self, a: &[Vec3; 3], sample: (f32, f32)) -> Vec3 {
        let b = self.barycentrics(sample);
        b.x * a[0] + b.y * a[1] + b.z * a[2]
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
