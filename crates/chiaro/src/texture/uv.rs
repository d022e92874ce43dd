//! Texture coordinates: a material's uv transform, and projections that make
//! uvs from positions for meshes that have none.

use crate::geometry::mesh::TriMesh;
use crate::scene::UvProjection;
use glam::{Mat2, Vec2, Vec3};
use rustc_hash::FxHashMap;
use std::f32::consts::{PI, TAU};

/// uv' = R(θ)·(uv ⊙ scale) + offset: scale first, then rotate by θ
/// counter-clockwise about uv (0, 0), then offset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    pub scale: Vec2,
    pub offset: Vec2,
    pub rotation_deg: f32,
}

impl UvTransform {
    pub const IDENTITY: UvTransform = UvTransform { scale: Vec2::ONE, offset: Vec2::ZERO, rotation_deg: 0.0 };

    /// The linear part R(θ)·diag(scale), to hoist out of inner loops:
    /// uv' = matrix·uv + offset, and derivatives d' = matrix·d.
    pub fn matrix(&self) -> Mat2 {
        Mat2::from_angle(self.rotation_deg.to_radians()) * Mat2::from_diagonal(self.scale)
    }

    /// The transformed uv.
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        self.matrix() * uv + self.offset
    }

    /// A transformed uv derivative (∂uv/∂x or ∂uv/∂y): the offset drops out.
    pub fn apply_derivative(&self, d: Vec2) -> Vec2 {
        self.matrix() * d
    }
}

impl Default for UvTransform {
    fn default() -> UvTransform {
        UvTransform::IDENTITY
    }
}

/// `mesh` with its `uvs` made by `projection` from the object-space
/// positions, normalised to the mesh's bounds: every uv lies in [0, 1]².
/// Box, cylindrical and spherical split vertices where faces need different
/// uvs, and cut each triangle that crosses the cylindrical or spherical seam
/// in two, so that none smears across the texture. `Mesh` (and an empty
/// mesh) returns the mesh as it is.
pub fn project_uvs(mesh: &TriMesh, projection: UvProjection) -> TriMesh {
    let Some(bounds) = Bounds::of(mesh) else {
        return mesh.clone();
    };
    match projection {
        UvProjection::Mesh => mesh.clone(),
        UvProjection::Planar => {
            // Planar: (u, v) = ((x − lo.x)/(hi.x − lo.x), (y − lo.y)/(hi.y − lo.y)).
            let uvs = mesh.positions.iter().map(|&p| bounds.unit(p).truncate()).collect();
            TriMesh { uvs, ..mesh.clone() }
        }
        UvProjection::Box => rebuild(mesh, |b, t| {
            let corners = box_uvs(mesh, &bounds, t);
            b.polygon(t, &corners);
        }),
        UvProjection::Cylindrical => rebuild(mesh, |b, t| wrapped(b, t, |p| bounds.cylindrical(p))),
        UvProjection::Spherical => rebuild(mesh, |b, t| wrapped(b, t, |p| bounds.spherical(p))),
    }
}

/// The mesh's bounds, as the projections use them.
struct Bounds {
    lo: Vec3,
    /// 1/(hi − lo) per axis, 0 along a flat axis.
    inv_extent: Vec3,
    centre: Vec3,
    /// Within this distance of the y axis through the centre a point has no
    /// longitude of its own.
    axis_tolerance: f32,
}

impl Bounds {
    fn of(mesh: &TriMesh) -> Option<Bounds> {
        let (lo, hi) = mesh.bounds()?;
        let extent = hi - lo;
        let inv_extent = Vec3::select(extent.cmpgt(Vec3::ZERO), extent.recip(), Vec3::ZERO);
        let centre = 0.5 * (lo + hi);
        Some(Bounds { lo, inv_extent, centre, axis_tolerance: 1e-6 * extent.length() })
    }

    /// `p` as a fraction of the bounds, in [0, 1]³.
    fn unit(&self, p: Vec3) -> Vec3 {
        ((p - self.lo) * self.inv_extent).clamp(Vec3::ZERO, Vec3::ONE)
    }

    // Cylindrical, about the y axis through the centre c:
    // u = ½ + atan2(x − c.x, z − c.z)/2π (growing to the right seen from
    // outside, the seam u = 0 | 1 facing −z), v = (y − lo.y)/(hi.y − lo.y).
    fn cylindrical(&self, p: Vec3) -> Angular {
        let d = p - self.centre;
        let uv = Vec2::new(0.5 + d.x.atan2(d.z) / TAU, self.unit(p).y);
        Angular { uv, on_axis: d.x.hypot(d.z) <= self.axis_tolerance }
    }

    // Spherical, about the centre c: u as cylindrical (longitude), and
    // v = ½ + atan2(y − c.y, √((x − c.x)² + (z − c.z)²))/π (latitude: 0 at the
    // bottom pole, 1 at the top).
    fn spherical(&self, p: Vec3) -> Angular {
        let d = p - self.centre;
        let r = d.x.hypot(d.z);
        let uv = Vec2::new(0.5 + d.x.atan2(d.z) / TAU, 0.5 + d.y.atan2(r) / PI);
        Angular { uv, on_axis: r <= self.axis_tolerance }
    }
}

/// A cylindrical or spherical uv; on the axis (a pole, a cap's centre) the
/// longitude u is arbitrary.
struct Angular {
    uv: Vec2,
    on_axis: bool,
}

// Box: each face projected along the axis its normal is closest to, with
// q = the position as a fraction of the bounds and u to the right seen from
// outside: +x (1 − q.z, q.y), −x (q.z, q.y), +y (q.x, 1 − q.z), −y (q.x, q.z),
// +z (q.x, q.y), −z (1 − q.x, q.y).
fn box_uvs(mesh: &TriMesh, bounds: &Bounds, t: usize) -> [Corner; 3] {
    let n = mesh.face_normal_area2(t);
    let a = n.abs();
    mesh.triangles[t].map(|i| {
        let q = bounds.unit(mesh.positions[i as usize]);
        let uv = if a.x >= a.y && a.x >= a.z {
            Vec2::new(if n.x > 0.0 { 1.0 - q.z } else { q.z }, q.y)
        } else if a.y >= a.z {
            Vec2::new(q.x, if n.y > 0.0 { 1.0 - q.z } else { q.z })
        } else {
            Vec2::new(if n.z >= 0.0 { q.x } else { 1.0 - q.x }, q.y)
        };
        Corner::vertex(i, uv)
    })
}

/// Triangle `t` with cylindrical or spherical uvs, cut at the seam.
fn wrapped(b: &mut Builder, t: usize, angular: impl Fn(Vec3) -> Angular) {
    let src = b.src;
    let corners = src.triangles[t].map(|i| (i, angular(src.positions[i as usize])));
    let corners = unwrap_seam(corners);
    split_at_seam(b, t, corners);
}

// A triangle whose u values (off the axis) span more than ½ crosses the
// seam: those below ½ get +1, so it spans u' ∈ [½, 3/2) continuously. Corners
// on the axis take the mean u' of the others, or 1 (the seam) when the
// triangle crosses it, so that the cut runs through them.
fn unwrap_seam(corners: [(u32, Angular); 3]) -> [Corner; 3] {
    let off_axis = || corners.iter().filter(|(_, a)| !a.on_axis).map(|(_, a)| a.uv.x);
    let (lo, hi) = off_axis().fold((f32::MAX, f32::MIN), |(lo, hi), u| (lo.min(u), hi.max(u)));
    let crosses = hi - lo > 0.5;
    let unwrapped = |u: f32| if crosses && u < 0.5 { u + 1.0 } else { u };
    let count = off_axis().count();
    let axis_u = match (crosses, count) {
        (true, _) => 1.0,
        (false, 0) => 0.5,
        (false, n) => off_axis().sum::<f32>() / n as f32,
    };
    corners.map(|(i, a)| {
        let u = if a.on_axis { axis_u } else { unwrapped(a.uv.x) };
        Corner::vertex(i, Vec2::new(u, a.uv.y))
    })
}

// Sutherland–Hodgman at u' = 1: the part with u' ≤ 1 keeps its u, the part
// with u' ≥ 1 gets u' − 1; an edge crossing the seam gets a vertex there,
// at t = (1 − u'_a)/(u'_b − u'_a) from its lower-numbered end a, so both
// triangles on the edge cut it at the same point.
fn split_at_seam(b: &mut Builder, t: usize, c: [Corner; 3]) {
    let (lo, hi) = c.iter().fold((f32::MAX, f32::MIN), |(lo, hi), c| (lo.min(c.uv.x), hi.max(c.uv.x)));
    if hi <= 1.0 {
        return b.polygon(t, &c);
    }
    if lo >= 1.0 {
        return b.polygon(t, &c.map(Corner::past_seam));
    }
    let (mut left, mut right) = (Vec::with_capacity(4), Vec::with_capacity(4));
    for k in 0..3 {
        let (p, q) = (c[k], c[(k + 1) % 3]);
        if p.uv.x <= 1.0 {
            left.push(p);
        }
        if p.uv.x >= 1.0 {
            right.push(p.past_seam());
        }
        if (p.uv.x - 1.0) * (q.uv.x - 1.0) < 0.0 {
            let on_seam = Corner::on_seam(p, q);
            left.push(on_seam);
            right.push(on_seam.past_seam());
        }
    }
    b.polygon(t, &left);
    b.polygon(t, &right);
}

/// A vertex of the new mesh: the point at `t` from source vertex `a` to `b`
/// (a source vertex itself when a = b), with its uv.
#[derive(Clone, Copy)]
struct Corner {
    a: u32,
    b: u32,
    t: f32,
    uv: Vec2,
}

impl Corner {
    fn vertex(i: u32, uv: Vec2) -> Corner {
        Corner { a: i, b: i, t: 0.0, uv }
    }

    /// Where the edge p–q crosses u' = 1, measured from its lower vertex.
    fn on_seam(p: Corner, q: Corner) -> Corner {
        let (s, e) = if p.a <= q.a { (p, q) } else { (q, p) };
        let t = (1.0 - s.uv.x) / (e.uv.x - s.uv.x);
        Corner { a: s.a, b: e.a, t, uv: Vec2::new(1.0, s.uv.y + (e.uv.y - s.uv.y) * t) }
    }

    /// u' − 1, for the part past the seam.
    fn past_seam(self) -> Corner {
        Corner { uv: Vec2::new(self.uv.x - 1.0, self.uv.y), ..self }
    }
}

/// A new mesh built polygon by polygon from a source mesh, sharing a vertex
/// between polygons wherever both point and uv agree.
struct Builder<'m> {
    src: &'m TriMesh,
    out: TriMesh,
    index: FxHashMap<(u32, u32, u32, [u32; 2]), u32>,
}

fn rebuild(src: &TriMesh, mut emit: impl FnMut(&mut Builder, usize)) -> TriMesh {
    let out = TriMesh { materials: src.materials.clone(), ..TriMesh::default() };
    let mut b = Builder { src, out, index: FxHashMap::default() };
    for t in 0..src.triangles.len() {
        emit(&mut b, t);
    }
    b.out
}

impl Builder<'_> {
    /// The convex polygon `corners` of source triangle `t`, as a fan.
    fn polygon(&mut self, t: usize, corners: &[Corner]) {
        for k in 1..corners.len().saturating_sub(1) {
            let triangle = [corners[0], corners[k], corners[k + 1]].map(|c| self.vertex(c));
            self.out.push_triangle_of(triangle, self.src, t);
        }
    }

    fn vertex(&mut self, c: Corner) -> u32 {
        let uv = c.uv.clamp(Vec2::ZERO, Vec2::ONE);
        let key = (c.a, c.b, c.t.to_bits(), uv.to_array().map(f32::to_bits));
        if let Some(&i) = self.index.get(&key) {
            return i;
        }
        let (a, b) = (c.a as usize, c.b as usize);
        let i = self.out.positions.len() as u32;
        self.out.positions.push(self.src.positions[a].lerp(self.src.positions[b], c.t));
        if let (Some(&na), Some(&nb)) = (self.src.normals.get(a), self.src.normals.get(b)) {
            self.out.normals.push(na.lerp(nb, c.t).normalize_or(na));
        }
        self.out.uvs.push(uv);
        self.index.insert(key, i);
        i
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn angular(u: f32, on_axis: bool) -> Angular {
        Angular { uv: Vec2::new(u, 0.5), on_axis }
    }

    #[test]
    fn seam_triangles_unwrap_and_poles_take_their_neighbours_u() {
        let us = |c: [Corner; 3]| c.map(|c| c.uv.x);
        let crossing = [(0, angular(0.9, false)), (1, angular(0.1, false)), (2, angular(0.3, true))];
        assert_eq!(us(unwrap_seam(crossing)), [0.9, 1.1, 1.0]);
        let fan = [(0, angular(0.2, false)), (1, angular(0.4, false)), (2, angular(0.9, true))];
        assert_eq!(us(unwrap_seam(fan)), [0.2, 0.4, 0.3]);
        let all_axis = [(0, angular(0.2, true)), (1, angular(0.4, true)), (2, angular(0.9, true))];
        assert_eq!(us(unwrap_seam(all_axis)), [0.5; 3]);
    }
}
