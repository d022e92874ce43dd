//! Render passes: consumes a tile's visibility buffer (opaque samples and
//! transparent fragments, before compositing) and its resolved colour;
//! produces per pixel the linear RGBA colour (alpha = coverage), the depth,
//! the object and triangle ids and the world normal of the nearest surface.
//!
//! A pixel's depth, ids and normal come from one sample: the nearest one
//! that shows a surface (greatest reversed depth; ties to the lower sample
//! index, and to the opaque surface over a fragment). They are not averaged.
//! A transparent surface in front counts as the nearest surface, so picking
//! a pane of glass picks the glass. The surface point is where the
//! sample's ray meets the plane of the original (unclipped) triangle.

use super::buffers::TileBuffers;
use super::samples::SUBPIXEL;
use super::setup::TriSetup;
use super::tile::{TileRect, NO_TRIANGLE};
use super::triangle::ShadeInputs;
use crate::frame::Frame;
use crate::scene::Shading;
use crate::{Error, Result};
use glam::{DMat4, DVec3, DVec4, Vec3};

/// Which extra outputs a render produces besides the 8-bit image.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PassSet {
    /// Linear RGBA: the resolved colour before encoding, alpha = coverage.
    pub rgba: bool,
    /// View-space depth of the nearest surface.
    pub depth: bool,
    /// Object and triangle of the nearest surface.
    pub ids: bool,
    /// Unit world-space shading normal of the nearest surface.
    pub normal: bool,
}

impl PassSet {
    /// No extra output: a plain render.
    pub const NONE: PassSet = PassSet { rgba: false, depth: false, ids: false, normal: false };
    /// Every pass.
    pub const ALL: PassSet = PassSet { rgba: true, depth: true, ids: true, normal: true };
    /// The names `parse` accepts, in the order they are listed.
    pub const NAMES: [&'static str; 4] = ["rgba", "depth", "id", "normal"];

    /// True when at least one pass is asked for.
    pub fn any(&self) -> bool {
        self.rgba || self.depth || self.ids || self.normal
    }

    /// The passes named in a comma-separated list, e.g. "depth,id,normal".
    pub fn parse(list: &str) -> Result<PassSet> {
        let mut set = PassSet::NONE;
        for name in list.split(',').map(str::trim) {
            match name {
                "rgba" => set.rgba = true,
                "depth" => set.depth = true,
                "id" => set.ids = true,
                "normal" => set.normal = true,
                _ => return Err(Error::invalid(format!("--pass: unknown pass `{name}`; the passes are {}", PassSet::NAMES.join(", ")))),
            }
        }
        Ok(set)
    }
}

/// Which object (index into `Scene::objects`), which of its placements
/// (`Object::placements`, 0 for an object without any) and which triangle
/// of its mesh a pixel shows; `PixelId::NONE` where it shows no surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PixelId {
    pub object: u32,
    pub instance: u32,
    pub triangle: u32,
}

impl PixelId {
    /// A pixel without a surface.
    pub const NONE: PixelId = PixelId { object: u32::MAX, instance: u32::MAX, triangle: u32::MAX };
}

impl Default for PixelId {
    fn default() -> PixelId {
        PixelId::NONE
    }
}

/// The extra outputs of one frame, rows top to bottom, one value per pixel;
/// a pass not asked for is None.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Passes {
    pub width: u32,
    pub height: u32,
    /// Linear colour (what is encoded into the 8-bit image) and the fraction
    /// of the pixel's samples that show a surface (transparent ones count fully).
    pub rgba: Option<Vec<[f32; 4]>>,
    /// View-space depth: distance from the eye along the view direction,
    /// (p − eye)·forward; `f32::INFINITY` where no surface is seen.
    pub depth: Option<Vec<f32>>,
    pub ids: Option<Vec<PixelId>>,
    /// The normal eq. 7 is evaluated with, turned to the seen side (flat:
    /// the face normal; Gouraud, Phong: the interpolated vertex normal,
    /// without bump or normal maps); zero where no surface is seen.
    pub normal: Option<Vec<[f32; 3]>>,
}

/// One tile's passes, rect-sized rows; the vectors of passes not asked for stay empty.
#[derive(Default)]
pub struct TilePasses {
    pub rgba: Vec<[f32; 4]>,
    pub depth: Vec<f32>,
    pub ids: Vec<PixelId>,
    pub normal: Vec<[f32; 3]>,
}

/// The sample of a pixel whose surface the passes show.
#[derive(Clone, Copy)]
struct Nearest {
    z: f32,
    id: u32,
    sample: usize,
}

impl TilePasses {
    /// Depth, ids, normals and coverage of the tile, from the visibility
    /// buffer before compositing (which overwrites the ids); the colour is
    /// added by `set_colour` once it is resolved.
    pub fn gather<const N: usize>(
        inputs: &ShadeInputs,
        set: PassSet,
        rect: &TileRect,
        offsets: &[(i32, i32); N],
        buf: &TileBuffers,
    ) -> TilePasses {
        let w = (rect.x1 - rect.x0) as usize;
        let (nearest, covered) = nearest_samples::<N>(rect, buf);
        let mut out = TilePasses::default();
        if set.rgba {
            out.rgba = covered.iter().map(|m| [0.0, 0.0, 0.0, m.count_ones() as f32 / N as f32]).collect();
        }
        if !(set.depth || set.ids || set.normal) {
            return out;
        }
        let rays = Rays::new(inputs.frame);
        for (k, near) in nearest.iter().enumerate() {
            let (x, y) = (rect.x0 + (k % w) as u32, rect.y0 + (k / w) as u32);
            let hit = near.map(|n| {
                let (o, tri) = (offsets[n.sample], inputs.setup(n.id));
                let at = (x as f64 + o.0 as f64 / SUBPIXEL as f64, y as f64 + o.1 as f64 / SUBPIXEL as f64);
                (tri, surface_at(inputs, tri, rays.through(at)))
            });
            if set.depth {
                out.depth.push(hit.map_or(f32::INFINITY, |(_, s)| s.depth));
            }
            if set.ids {
                out.ids.push(hit.map_or(PixelId::NONE, |(t, _)| PixelId { object: t.draw, instance: 0, triangle: t.tri }));
            }
            if set.normal {
                out.normal.push(hit.map_or([0.0; 3], |(_, s)| s.normal.to_array()));
            }
        }
        out
    }

    /// Sets the colour of the RGBA pass (when asked for) from the tile's
    /// resolved linear RGB, rect-sized rows.
    pub fn set_colour(&mut self, linear: &[f32]) {
        for (px, c) in self.rgba.iter_mut().zip(linear.chunks_exact(3)) {
            px[..3].copy_from_slice(c);
        }
    }
}

/// Per pixel of the tile (rect-sized rows): the nearest sample showing a
/// surface, opaque or a transparent fragment, and the mask of samples
/// showing one.
fn nearest_samples<const N: usize>(rect: &TileRect, buf: &TileBuffers) -> (Vec<Option<Nearest>>, Vec<u32>) {
    let (w, h) = ((rect.x1 - rect.x0) as usize, (rect.y1 - rect.y0) as usize);
    let (mut nearest, mut covered) = (vec![None::<Nearest>; w * h], vec![0u32; w * h]);
    let mut offer = |k: usize, s: usize, z: f32, id: u32| {
        covered[k] |= 1 << s;
        if nearest[k].is_none_or(|n| z > n.z) {
            nearest[k] = Some(Nearest { z, id, sample: s });
        }
    };
    for k in 0..w * h {
        let base = ((k / w) * rect.pitch as usize + k % w) * N;
        for s in 0..N {
            if buf.ids[base + s] != NO_TRIANGLE {
                offer(k, s, buf.depth[base + s], buf.ids[base + s]);
            }
        }
    }
    for f in &buf.frags {
        let (pixel, s) = (f.slot as usize / N, f.slot as usize % N);
        let (px, py) = (pixel % rect.pitch as usize, pixel / rect.pitch as usize);
        offer(py * w + px, s, f.z, f.id);
    }
    (nearest, covered)
}

/// Turns pixel positions into world-space rays (f64, from the near plane).
struct Rays {
    world_from_ndc: DMat4,
    size: (f64, f64),
}

/// A world-space ray: origin on the near plane, unit direction.
#[derive(Clone, Copy)]
struct Ray {
    origin: DVec3,
    dir: DVec3,
}

impl Rays {
    fn new(frame: &Frame) -> Rays {
        let t = &frame.target;
        Rays { world_from_ndc: frame.camera.clip_from_world.as_dmat4().inverse(), size: (t.width as f64, t.height as f64) }
    }

    /// The ray through pixel position (x, y): ndc = (2x/W − 1, 1 − 2y/H),
    /// from depth 1 (near) towards depth 0 (far).
    fn through(&self, (x, y): (f64, f64)) -> Ray {
        let ndc = (2.0 * x / self.size.0 - 1.0, 1.0 - 2.0 * y / self.size.1);
        let point = |z: f64| {
            let p = self.world_from_ndc * DVec4::new(ndc.0, ndc.1, z, 1.0);
            p.truncate() / p.w
        };
        let (near, far) = (point(1.0), point(0.0));
        Ray { origin: near, dir: (far - near).normalize() }
    }
}

/// What the passes show of one surface point.
#[derive(Clone, Copy)]
struct Surface {
    depth: f32,
    normal: Vec3,
}

/// Where `ray` meets the plane of `tri`'s original triangle: its view-space
/// depth and shading normal.
fn surface_at(inputs: &ShadeInputs, tri: &TriSetup, ray: Ray) -> Surface {
    let frame = inputs.frame;
    let draw = &frame.draws[tri.draw as usize];
    let verts = &inputs.verts[tri.draw as usize];
    let corners = draw.mesh.triangles[tri.tri as usize].map(|i| i as usize);
    let [p0, p1, p2] = corners.map(|i| verts.p_world[i].as_dvec3());
    let n = (p1 - p0).cross(p2 - p0);
    // p = o + t·d with n·(p − p0) = 0: t = n·(p0 − o) / n·d.
    let t = n.dot(p0 - ray.origin) / n.dot(ray.dir);
    let p = if t.is_finite() { ray.origin + t * ray.dir } else { (p0 + p1 + p2) / 3.0 };
    let camera = &frame.camera;
    let depth = (p - camera.eye.as_dvec3()).dot(camera.forward.as_dvec3()) as f32;
    let normal = match draw.shading {
        // The seen side of a face is the one facing the ray's origin.
        Shading::Flat => (if n.dot(ray.dir) > 0.0 { -n } else { n }).normalize_or_zero().as_vec3(),
        Shading::Gouraud | Shading::Phong => {
            // Barycentrics by areas: b1 = ((p − p0) × (p2 − p0))·n / n·n, b2 = ((p1 − p0) × (p − p0))·n / n·n.
            let nn = n.length_squared();
            let b1 = (p - p0).cross(p2 - p0).dot(n) / nn;
            let b2 = (p1 - p0).cross(p - p0).dot(n) / nn;
            let [n0, n1, n2] = corners.map(|i| verts.n_world[i].as_dvec3());
            let side = if tri.back_facing { -1.0 } else { 1.0 };
            (side * ((1.0 - b1 - b2) * n0 + b1 * n1 + b2 * n2)).normalize_or_zero().as_vec3()
        }
    };
    Surface { depth, normal }
}
