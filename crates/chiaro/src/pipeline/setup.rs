//! Triangle setup: consumes one clip-space triangle (whole or a clipped
//! piece); produces a `TriSetup`: vertices snapped to fixed point, facing,
//! edge functions with the top-left rule, the pixel box it may cover, its
//! depth plane and the 1/w of its vertices — or nothing when it is culled.

use super::samples::{SamplePattern, SUBPIXEL};
use glam::Vec4;

/// E(X, Y) = a·X + b·Y + c over fixed-point sample positions; a sample is
/// inside when E ≥ 0 for all three edges (c carries the top-left bias).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EdgeFn {
    pub a: i32,
    pub b: i32,
    pub c: i64,
}

impl EdgeFn {
    #[inline(always)]
    pub fn at(&self, x: i64, y: i64) -> i64 {
        self.a as i64 * x + self.b as i64 * y + self.c
    }
}

impl TriSetup {
    /// The inclusive pixel box x0, y0, x1, y1.
    #[inline(always)]
    pub fn pixel_box(&self) -> [u32; 4] {
        self.bbox.map(u32::from)
    }
}

/// No clipped-barycentrics entry: the piece is the whole triangle.
pub const NOT_CLIPPED: u32 = u32::MAX;

/// A triangle ready to rasterise and to interpolate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriSetup {
    pub edges: [EdgeFn; 3],
    /// Inclusive pixel box: x0, y0, x1, y1 (see `pixel_box`).
    pub bbox: [u16; 4],
    /// Depth at the centre-less corner (x0, y0) of the box, and its slopes per pixel.
    pub z_origin: f32,
    pub dz_dx: f32,
    pub dz_dy: f32,
    pub inv_w: [f32; 3],
    /// Which vertex of the original triangle each setup vertex is (0, 1, 2),
    /// for unclipped triangles; the order may be swapped to make area > 0.
    pub corner: [u8; 3],
    pub back_facing: bool,
    /// Index of the piece's barycentric rows in its chunk, or NOT_CLIPPED.
    pub clipped: u32,
    pub draw: u32,
    pub tri: u32,
    /// The triangle's `frame::Layer`, as u8.
    pub layer: u8,
}

/// What setup needs to know about the target.
#[derive(Clone, Copy, Debug)]
pub struct Viewport {
    pub width: u32,
    pub height: u32,
    pub cull_backfaces: bool,
    pub flips_winding: bool,
    /// One sample per pixel, at its centre.
    pub single_sample: bool,
    /// Sample offsets' extent inside a pixel: ((min_x, max_x), (min_y, max_y)).
    pub sample_extent: ((i32, i32), (i32, i32)),
}

impl Viewport {
    pub fn new(width: u32, height: u32, pattern: &SamplePattern) -> Viewport {
        Viewport {
            width,
            height,
            cull_backfaces: false,
            flips_winding: false,
            single_sample: pattern.len() == 1,
            sample_extent: pattern.extent(),
        }
    }
}

/// A vertex on the screen: position in fixed point, depth, 1/w.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ScreenVertex {
    pub x: i32,
    pub y: i32,
    pub z: f32,
    pub inv_w: f32,
}

/// Projects a clip-space position (w > 0, inside the guard band) to the
/// screen: x_px = (x/w + 1)·W/2, y_px = (1 − y/w)·H/2, z = z/w, in fixed point.
#[inline]
pub fn project(c: Vec4, width: u32, height: u32) -> ScreenVertex {
    let inv_w = 1.0 / c.w;
    let x_px = (c.x * inv_w + 1.0) * 0.5 * width as f32;
    let y_px = (1.0 - c.y * inv_w) * 0.5 * height as f32;
    ScreenVertex { x: (x_px * SUBPIXEL as f32).round() as i32, y: (y_px * SUBPIXEL as f32).round() as i32, z: c.z * inv_w, inv_w }
}

/// Sets up the triangle `v` (barycentric rows `clipped` when it is a
/// piece); None when it is degenerate, culled or covers no sample.
pub fn setup_triangle(v: &[ScreenVertex; 3], vp: &Viewport, draw: u32, tri: u32, clipped: u32) -> Option<TriSetup> {
    let mut xy = v.map(|p| (p.x as i64, p.y as i64));
    let mut inv_w = v.map(|p| p.inv_w);
    let mut z = v.map(|p| p.z);
    let mut corner = [0u8, 1, 2];
    // Twice the signed area on the y-down screen: a face counter-clockwise
    // seen from the front (y up) turns clockwise here, so its area is < 0.
    let mut area = (xy[1].0 - xy[0].0) * (xy[2].1 - xy[0].1) - (xy[2].0 - xy[0].0) * (xy[1].1 - xy[0].1);
    if area == 0 {
        return None;
    }
    let back_facing = (area > 0) != vp.flips_winding;
    if back_facing && vp.cull_backfaces {
        return None;
    }
    if area < 0 {
        xy.swap(1, 2);
        inv_w.swap(1, 2);
        z.swap(1, 2);
        corner.swap(1, 2);
        area = -area;
    }
    let bbox = pixel_box(&xy, vp)?;
    let edges = [0, 1, 2].map(|i| edge_function(xy[(i + 1) % 3], xy[(i + 2) % 3]));
    if vp.single_sample && misses_every_centre(&edges, bbox) {
        return None;
    }
    let (z_origin, dz_dx, dz_dy) = depth_plane(&edges, &z, area, bbox);
    Some(TriSetup { edges, bbox: bbox.map(|v| v as u16), z_origin, dz_dx, dz_dy, inv_w, corner, back_facing, clipped, draw, tri, layer: 0 })
}

/// The edge j → k as E(p) = (Yj − Yk)·X + (Xk − Xj)·Y + (Xj·Yk − Xk·Yj).
/// Top-left rule: on a top edge (dy = 0, dx > 0) or a left edge (dy < 0)
/// E = 0 counts as inside; elsewhere c is lowered by one so it does not.
fn edge_function(j: (i64, i64), k: (i64, i64)) -> EdgeFn {
    let a = j.1 - k.1;
    let b = k.0 - j.0;
    let top_left = a > 0 || (a == 0 && b > 0);
    let c = j.0 * k.1 - k.0 * j.1 - if top_left { 0 } else { 1 };
    // Snapped coordinates lie within the guard band (±2^23), so a and b fit.
    EdgeFn { a: a as i32, b: b as i32, c }
}

/// Largest pixel box (in pixels) whose centres are tested at setup.
const SMALL_BOX_PIXELS: u32 = 4;

/// For a small pixel box, true when no pixel centre in it is inside: such
/// slivers and specks (most triangles of a dense mesh) never reach a bin.
fn misses_every_centre(edges: &[EdgeFn; 3], bbox: [u32; 4]) -> bool {
    let [x0, y0, x1, y1] = bbox;
    if (x1 - x0 + 1) * (y1 - y0 + 1) > SMALL_BOX_PIXELS {
        return false;
    }
    let half = SUBPIXEL / 2;
    !(y0..=y1).any(|y| {
        (x0..=x1).any(|x| {
            let (sx, sy) = (x as i64 * SUBPIXEL + half, y as i64 * SUBPIXEL + half);
            edges.iter().all(|e| e.at(sx, sy) >= 0)
        })
    })
}

/// Pixels whose samples can fall inside the vertices' box, clamped to the
/// image; None when no sample can.
fn pixel_box(xy: &[(i64, i64); 3], vp: &Viewport) -> Option<[u32; 4]> {
    let ((sx0, sx1), (sy0, sy1)) = vp.sample_extent;
    let (min_x, max_x) = (xy.iter().map(|p| p.0).min()?, xy.iter().map(|p| p.0).max()?);
    let (min_y, max_y) = (xy.iter().map(|p| p.1).min()?, xy.iter().map(|p| p.1).max()?);
    // Pixel p holds samples at p·S + o: it can be inside when min ≤ p·S + o ≤ max.
    let x0 = (min_x - sx1 as i64 + SUBPIXEL - 1).div_euclid(SUBPIXEL).max(0);
    let y0 = (min_y - sy1 as i64 + SUBPIXEL - 1).div_euclid(SUBPIXEL).max(0);
    let x1 = (max_x - sx0 as i64).div_euclid(SUBPIXEL).min(vp.width as i64 - 1);
    let y1 = (max_y - sy0 as i64).div_euclid(SUBPIXEL).min(vp.height as i64 - 1);
    (x0 <= x1 && y0 <= y1).then_some([x0 as u32, y0 as u32, x1 as u32, y1 as u32])
}

/// z = Σ λ_i z_i with λ_i = E_i / area: a plane in pixel coordinates, given
/// at the box origin with its slopes ∂z/∂x = Σ z_i a_i S / area (likewise y).
fn depth_plane(edges: &[EdgeFn; 3], z: &[f32; 3], area: i64, bbox: [u32; 4]) -> (f32, f32, f32) {
    let (ox, oy) = (bbox[0] as i64 * SUBPIXEL, bbox[1] as i64 * SUBPIXEL);
    let (mut z0, mut dx, mut dy) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..3 {
        z0 += z[i] as f64 * edges[i].at(ox, oy) as f64;
        dx += z[i] as f64 * edges[i].a as f64;
        dy += z[i] as f64 * edges[i].b as f64;
    }
    let inv_area = 1.0 / area as f64;
    let s = SUBPIXEL as f64 * inv_area;
    ((z0 * inv_area) as f32, (dx * s) as f32, (dy * s) as f32)
}
