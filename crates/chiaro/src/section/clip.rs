//! Clipping by section planes: consumes an object-space `TriMesh` and the
//! planes that apply to it; produces the part on the kept side of every
//! plane. Each triangle is clipped Sutherland–Hodgman style, plane after
//! plane; a new vertex lies where an edge crosses a plane, with the normal and
//! UV of its edge's ends interpolated; triangles keep their material ids, and
//! vertices that no kept triangle uses are dropped.
//!
//! The sign rule: a point is kept when d(p) ≤ 0, so a vertex exactly on a
//! plane stays and is a vertex of the cut itself, and an edge is split only
//! where its ends lie strictly on opposite sides (no slivers, no doubled
//! points). Cut points are computed from the edge's ends in a fixed order, so
//! an edge gives the same bits from either of its triangles, and the caps
//! (`cap`) find the very same points.

use super::Plane;
use crate::geometry::TriMesh;
use glam::Vec3;
use rustc_hash::FxHashMap;

/// A point with signed distance `d` is on the kept side.
#[inline]
pub fn kept(d: f64) -> bool {
    d <= 0.0
}

/// Ends with distances `da`, `db` lie strictly on opposite sides.
#[inline]
fn crosses(da: f64, db: f64) -> bool {
    (da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)
}

/// Where `plane` crosses the segment a–b, and the parameter t from a.
// x = p + t·(q − p), t = d(p) / (d(p) − d(q)), with (p, q) = (a, b) ordered
// so that p < q lexicographically: the same bits whichever way it is walked.
pub fn crossing(plane: &Plane, a: Vec3, b: Vec3) -> (Vec3, f32) {
    let swap = b.to_array() < a.to_array();
    let (p, q) = if swap { (b, a) } else { (a, b) };
    let (dp, dq) = (plane.distance(p), plane.distance(q));
    let t = (dp / (dp - dq)).clamp(0.0, 1.0);
    let x = (p.as_dvec3() + (q.as_dvec3() - p.as_dvec3()) * t).as_vec3();
    (x, if swap { 1.0 - t as f32 } else { t as f32 })
}

/// The vertices of the clipped mesh being built: the input's first, then the
/// cut points, each made once per edge (of vertex ids) and plane.
struct Vertices {
    out: TriMesh,
    made: FxHashMap<(u32, u32, usize), u32>,
}

impl Vertices {
    /// The vertex where plane `k` crosses the edge between vertices a and b.
    fn cut(&mut self, k: usize, plane: &Plane, a: u32, b: u32) -> u32 {
        let key = (a.min(b), a.max(b), k);
        if let Some(&v) = self.made.get(&key) {
            return v;
        }
        let out = &mut self.out;
        let (ia, ib) = (a as usize, b as usize);
        let (x, t) = crossing(plane, out.positions[ia], out.positions[ib]);
        out.positions.push(x);
        if !out.normals.is_empty() {
            let (na, nb) = (out.normals[ia], out.normals[ib]);
            out.normals.push(na.lerp(nb, t).normalize_or(na));
        }
        if !out.uvs.is_empty() {
            let uv = out.uvs[ia].lerp(out.uvs[ib], t);
            out.uvs.push(uv);
        }
        if !out.colors.is_empty() {
            let c = out.colors[ia].lerp(out.colors[ib], t);
            out.colors.push(c);
        }
        let v = (out.positions.len() - 1) as u32;
        self.made.insert(key, v);
        v
    }

    fn distance(&self, plane: &Plane, v: u32) -> f64 {
        plane.distance(self.out.positions[v as usize])
    }
}

/// `mesh` clipped by every plane of `planes`.
pub fn clip_mesh(mesh: &TriMesh, planes: &[Plane]) -> TriMesh {
    let inside: Vec<bool> = mesh.positions.iter().map(|&p| planes.iter().all(|pl| kept(pl.distance(p)))).collect();
    let out = TriMesh {
        positions: mesh.positions.clone(),
        normals: mesh.normals.clone(),
        uvs: mesh.uvs.clone(),
        colors: mesh.colors.clone(),
        materials: mesh.materials.clone(),
        ..TriMesh::default()
    };
    let mut v = Vertices { out, made: FxHashMap::default() };
    let (mut poly, mut next) = (Vec::with_capacity(8), Vec::with_capacity(8));
    for (t, tri) in mesh.triangles.iter().enumerate() {
        if tri.iter().all(|&i| inside[i as usize]) {
            v.out.push_triangle_of(*tri, mesh, t);
            continue;
        }
        poly.clear();
        poly.extend_from_slice(tri);
        for (k, plane) in planes.iter().enumerate() {
            clip_polygon(&mut v, k, plane, &poly, &mut next);
            std::mem::swap(&mut poly, &mut next);
        }
        for i in 2..poly.len() {
            v.out.push_triangle_of([poly[0], poly[i - 1], poly[i]], mesh, t);
        }
    }
    v.finish()
}

// Sutherland–Hodgman against one plane: for each edge a → b, a is kept when
// d(a) ≤ 0, and the crossing is added when a and b are strictly apart.
fn clip_polygon(v: &mut Vertices, k: usize, plane: &Plane, poly: &[u32], next: &mut Vec<u32>) {
    next.clear();
    for (i, &a) in poly.iter().enumerate() {
        let b = poly[(i + 1) % poly.len()];
        let (da, db) = (v.distance(plane, a), v.distance(plane, b));
        if kept(da) {
            next.push(a);
        }
        if crosses(da, db) {
            next.push(v.cut(k, plane, a, b));
        }
    }
}

impl Vertices {
    /// The mesh with only the vertices its triangles use, in their order.
    fn finish(self) -> TriMesh {
        let mut out = self.out;
        let mut new_id = vec![u32::MAX; out.positions.len()];
        for &i in out.triangles.iter().flatten() {
            new_id[i as usize] = 0;
        }
        for (id, n) in new_id.iter_mut().filter(|id| **id == 0).zip(0..) {
            *id = n;
        }
        keep_used(&mut out.positions, &new_id);
        keep_used(&mut out.normals, &new_id);
        keep_used(&mut out.uvs, &new_id);
        keep_used(&mut out.colors, &new_id);
        for tri in &mut out.triangles {
            *tri = tri.map(|i| new_id[i as usize]);
        }
        out
    }
}

/// Keeps the values whose vertex has a new id (an empty list stays empty).
fn keep_used<T>(values: &mut Vec<T>, new_id: &[u32]) {
    let mut ids = new_id.iter();
    values.retain(|_| ids.next().is_some_and(|&id| id != u32::MAX));
}
