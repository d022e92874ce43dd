//! Tangent frames for meshes with uvs, and the normals that bump maps and
//! tangent-space normal maps make from them.

use super::{Sampler, Texture};
use crate::geometry::mesh::TriMesh;
use glam::{Vec2, Vec3, Vec4};

/// Per vertex: the unit tangent T (along +u, orthogonal to the vertex
/// normal n) in xyz, and in w the handedness ±1 that makes the bitangent
/// B = w·(n × T) point along +v. Each triangle adds the directions of its
/// ∂P/∂u and ∂P/∂v to its corners, weighted by the corner's angle (as
/// MikkTSpace does). Triangles with degenerate uvs add nothing, and a vertex
/// left without a tangent gets some unit vector ⟂ n with w = 1. Without
/// normals on the mesh, n is the area-weighted mean of the face normals.
pub fn tangent_frames(mesh: &TriMesh) -> Vec<Vec4> {
    let normals = vertex_normals(mesh);
    let mut sums = vec![(Vec3::ZERO, Vec3::ZERO); mesh.positions.len()];
    if mesh.uvs.len() == mesh.positions.len() {
        for tri in &mesh.triangles {
            add_triangle(mesh, tri, &mut sums);
        }
    }
    normals.iter().zip(&sums).map(|(&n, &(t, b))| frame(n, t, b)).collect()
}

// With edges e1 = P1 − P0, e2 = P2 − P0 and uv edges d1, d2:
// ∂P/∂u = (e1·d2.v − e2·d1.v)/det, ∂P/∂v = (e2·d1.u − e1·d2.u)/det,
// det = d1.u·d2.v − d2.u·d1.v; skipped when |det| ≤ 1e-6·|d1|·|d2|.
fn add_triangle(mesh: &TriMesh, tri: &[u32; 3], sums: &mut [(Vec3, Vec3)]) {
    let [p0, p1, p2] = tri.map(|i| mesh.positions[i as usize]);
    let [w0, w1, w2] = tri.map(|i| mesh.uvs[i as usize]);
    let (e1, e2, d1, d2) = (p1 - p0, p2 - p0, w1 - w0, w2 - w0);
    let det = d1.perp_dot(d2);
    if det.abs() <= 1e-6 * d1.length() * d2.length() {
        return;
    }
    let dp_du = ((e1 * d2.y - e2 * d1.y) / det).normalize_or_zero();
    let dp_dv = ((e2 * d1.x - e1 * d2.x) / det).normalize_or_zero();
    let p = [p0, p1, p2];
    for k in 0..3 {
        let angle = (p[(k + 1) % 3] - p[k]).angle_between(p[(k + 2) % 3] - p[k]);
        if angle.is_finite() {
            let sum = &mut sums[tri[k] as usize];
            sum.0 += dp_du * angle;
            sum.1 += dp_dv * angle;
        }
    }
}

/// The frame at a vertex with normal n from its summed ∂P/∂u and ∂P/∂v.
fn frame(n: Vec3, du: Vec3, dv: Vec3) -> Vec4 {
    let t = orthogonal_tangent(n, du);
    let w = if n.cross(t).dot(dv) < 0.0 { -1.0 } else { 1.0 };
    t.extend(w)
}

/// T made orthogonal to n (Gram–Schmidt) and unit; some unit vector ⟂ n
/// when T is (nearly) parallel to n or zero.
fn orthogonal_tangent(n: Vec3, t: Vec3) -> Vec3 {
    let n = n.normalize_or(Vec3::Z);
    (t - n * n.dot(t)).try_normalize().unwrap_or_else(|| n.any_orthonormal_vector())
}

/// The mesh's normals, or area-weighted face-normal means when it has none.
fn vertex_normals(mesh: &TriMesh) -> Vec<Vec3> {
    if mesh.normals.len() == mesh.positions.len() {
        return mesh.normals.clone();
    }
    let mut sums = vec![Vec3::ZERO; mesh.positions.len()];
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let n = mesh.face_normal_area2(t);
        for &i in tri {
            sums[i as usize] += n;
        }
    }
    sums.iter().map(|n| n.normalize_or(Vec3::Z)).collect()
}

/// T ⟂ n and B = w·(n × T) at a shading point, from an interpolated tangent.
fn basis(n: Vec3, t: Vec4) -> (Vec3, Vec3) {
    let tangent = orthogonal_tangent(n, t.truncate());
    let w = if t.w < 0.0 { -1.0 } else { 1.0 };
    (tangent, w * n.cross(tangent))
}

/// The unit normal of bump map `height` (its red channel, linear) at the
/// shading point with unit normal `n` and tangent `t` (xyz, handedness w).
/// ∂h/∂u and ∂h/∂v come from central differences one texel apart at the
/// level nearest the footprint's LOD, read bilinearly whatever the
/// sampler's filter; they are in height per unit of uv.
#[allow(clippy::too_many_arguments)] // the shading point's uv, footprint and frame
pub fn bump_normal(height: &Texture, s: &Sampler, uv: Vec2, duv_dx: Vec2, duv_dy: Vec2, n: Vec3, t: Vec4, strength: f32) -> Vec3 {
    let (tangent, bitangent) = basis(n, t);
    let dh = height.height_slope(s, uv, duv_dx, duv_dy);
    // Blinn: n' = normalize(n − k·(∂h/∂u·T + ∂h/∂v·B)).
    (n - strength * (dh.x * tangent + dh.y * bitangent)).normalize_or(n)
}

/// The unit normal of tangent-space normal map `map` (linear RGB) at the
/// shading point with unit normal `n` and tangent `t`. OpenGL convention,
/// as glTF: green points along +v (B).
pub fn normal_map_normal(map: &Texture, s: &Sampler, uv: Vec2, duv_dx: Vec2, duv_dy: Vec2, n: Vec3, t: Vec4) -> Vec3 {
    let (tangent, bitangent) = basis(n, t);
    // m = 2·rgb − 1 in tangent space; n' = normalize(m.x·T + m.y·B + m.z·n).
    let m = 2.0 * map.sample(s, uv, duv_dx, duv_dy).truncate() - Vec3::ONE;
    (m.x * tangent + m.y * bitangent + m.z * n).normalize_or(n)
}

impl Texture {
    // ∂h/∂u ≈ (h(u + δu) − h(u − δu))/(2δu), δu = 1/w_ℓ one texel of the level ℓ
    // nearest the isotropic LOD (likewise v), then × the texture's uv scale,
    // so the slope is per unit of the caller's uv.
    fn height_slope(&self, s: &Sampler, uv: Vec2, duv_dx: Vec2, duv_dy: Vec2) -> Vec2 {
        let (uv, dx, dy) = (uv * self.uv_scale, duv_dx * self.uv_scale, duv_dy * self.uv_scale);
        let (px, py) = self.footprint(dx, dy);
        let level = self.nearest_level(0.5 * px.max(py).log2());
        let wrap = self.wrap(s);
        let h = |du: f32, dv: f32| {
            let at = uv + Vec2::new(du, dv) * level.texel_size;
            self.unpremultiply(self.bilinear(level, wrap, at)).x
        };
        Vec2::new(h(1.0, 0.0) - h(-1.0, 0.0), h(0.0, 1.0) - h(0.0, -1.0)) * 0.5 * level.size * self.uv_scale
    }
}
