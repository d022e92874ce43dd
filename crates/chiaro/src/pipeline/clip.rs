//! Clipping: consumes a triangle in clip space; produces the convex polygon of
//! its part in front of the near plane and inside the guard band, each vertex
//! with its barycentric coordinates in the original triangle, so attributes
//! are always interpolated from the original vertices.

use glam::{Vec3, Vec4};

/// The most vertices a triangle clipped by 5 planes can have.
pub const MAX_CLIPPED: usize = 8;

/// A clip-space vertex and where it lies in the original triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipVertex {
    pub clip: Vec4,
    pub bary: Vec3,
}

/// A clipped polygon: `len` vertices in order.
pub struct ClipPolygon {
    pub verts: [ClipVertex; MAX_CLIPPED + 1],
    pub len: usize,
}

/// The planes, as functions that are ≥ 0 inside: near: w − z ≥ 0 (reversed
/// depth puts the near plane at z = w); guard band: g·w ∓ x ≥ 0, g·w ∓ y ≥ 0.
#[derive(Clone, Copy, Debug)]
pub struct ClipPlanes {
    pub guard_x: f32,
    pub guard_y: f32,
}

/// Half-width of the guard band in pixels: the fixed-point range it needs.
pub const GUARD_BAND_PX: f32 = 32768.0;

impl ClipPlanes {
    /// The guard band of a `width` × `height` viewport, in clip-space units of w.
    pub fn for_viewport(width: u32, height: u32) -> ClipPlanes {
        ClipPlanes { guard_x: 2.0 * GUARD_BAND_PX / width as f32, guard_y: 2.0 * GUARD_BAND_PX / height as f32 }
    }

    /// True when `c` is inside every plane.
    #[inline]
    pub fn contains_point(&self, c: Vec4) -> bool {
        self.distances(c).iter().all(|&d| d >= 0.0)
    }

    #[inline]
    fn distances(&self, c: Vec4) -> [f32; 5] {
        [c.w - c.z, self.guard_x * c.w - c.x, self.guard_x * c.w + c.x, self.guard_y * c.w - c.y, self.guard_y * c.w + c.y]
    }
}

/// Sutherland–Hodgman against each plane; a vertex on an edge a→b at
/// t = d_a / (d_a − d_b) gets clip = a + t(b − a) and bary likewise.
pub fn clip_triangle(tri: &[Vec4; 3], planes: &ClipPlanes) -> ClipPolygon {
    let start = [Vec3::X, Vec3::Y, Vec3::Z];
    let mut poly = ClipPolygon { verts: [ClipVertex { clip: Vec4::ZERO, bary: Vec3::ZERO }; MAX_CLIPPED + 1], len: 3 };
    for i in 0..3 {
        poly.verts[i] = ClipVertex { clip: tri[i], bary: start[i] };
    }
    for plane in 0..5 {
        poly = clip_against(&poly, |c| planes.distances(c)[plane]);
        if poly.len < 3 {
            poly.len = 0;
            break;
        }
    }
    poly
}

fn clip_against(poly: &ClipPolygon, distance: impl Fn(Vec4) -> f32) -> ClipPolygon {
    let mut out = ClipPolygon { verts: poly.verts, len: 0 };
    for i in 0..poly.len {
        let a = poly.verts[i];
        let b = poly.verts[(i + 1) % poly.len];
        let (da, db) = (distance(a.clip), distance(b.clip));
        if da >= 0.0 && out.len < MAX_CLIPPED + 1 {
            out.verts[out.len] = a;
            out.len += 1;
        }
        if (da >= 0.0) != (db >= 0.0) && out.len < MAX_CLIPPED + 1 {
            let t = da / (da - db);
            out.verts[out.len] = ClipVertex { clip: a.clip.lerp(b.clip, t), bary: a.bary.lerp(b.bary, t) };
            out.len += 1;
        }
    }
    out
}
