//! Analytic primitives: sphere, cylinder, cone, torus, box, plane, revolution.
//!
//! Consumes shape parameters (validated by `build`; here `segments` below 3
//! is raised to 3 so nothing can divide by zero); produces the shape as a list
//! of *parts*, one `TriMesh` per smooth piece of surface (a cylinder's side
//! and each cap, each box face...). Every part carries exact unit normals and
//! parametric UVs in [0, 1]; appending the parts gives the whole shape, and
//! averaging normals per part keeps the sharp edges between parts sharp.
//!
//! Conventions: y is up, shapes are centred on their own origin, triangles
//! are counter-clockwise seen from outside. Round shapes are swept about y:
//! the point at angle φ on a circle of radius r is (r cos φ, y, −r sin φ), so
//! u = φ / 2π grows to the right when the surface is seen from outside. A
//! circle has `segments + 1` vertices (the seam is doubled for the UVs, with
//! bitwise-equal positions); a point on the axis (a pole, an apex) becomes
//! one vertex per segment at that segment's mid-angle, so a fan has no
//! zero-area triangle and every vertex has a well-defined normal.

use crate::geometry::mesh::TriMesh;
use crate::{Error, Result};
use glam::{Vec2, Vec3};
use std::f32::consts::{PI, TAU};

/// A revolution profile turns sharply (the surface gets an edge there and
/// the profile splits into parts) where its direction changes by more than this.
pub const PROFILE_SHARP_TURN_DEG: f32 = 30.0;

/// The fewest segments around a circle.
const MIN_SEGMENTS: u32 = 3;

/// One point of a profile in the (r, y) half-plane: its outward unit normal
/// (n_r, n_y) and its texture coordinate v along the profile.
#[derive(Clone, Copy, Debug)]
struct ProfilePoint {
    r: f32,
    y: f32,
    normal: Vec2,
    v: f32,
}

/// φ_j = 2π j / segments, with j = segments mapped back to 0 so that the
/// seam vertices are bitwise equal to the first ones.
fn angle(j: u32, segments: u32) -> f32 {
    TAU * (j % segments) as f32 / segments as f32
}

/// (r cos φ, y, −r sin φ): a point of the circle of radius r at height y.
fn around(r: f32, y: f32, phi: f32) -> Vec3 {
    let (sin, cos) = phi.sin_cos();
    Vec3::new(r * cos, y, -r * sin)
}

/// Sweeps a profile once around the y axis: a ring of vertices per point
/// with r > 0, a per-segment fan vertex per point with r = 0.
fn lathe(profile: &[ProfilePoint], segments: u32) -> TriMesh {
    let segments = segments.max(MIN_SEGMENTS);
    let mut mesh = TriMesh::default();
    let mut starts = Vec::with_capacity(profile.len());
    for p in profile {
        starts.push(mesh.positions.len() as u32);
        let (count, offset) = if p.r > 0.0 { (segments + 1, 0.0) } else { (segments, 0.5) };
        for j in 0..count {
            let u = (j as f32 + offset) / segments as f32;
            let phi = if p.r > 0.0 { angle(j, segments) } else { TAU * u };
            mesh.positions.push(around(p.r, p.y, phi));
            mesh.normals.push(around(p.normal.x, p.normal.y, phi));
            mesh.uvs.push(Vec2::new(u, p.v));
        }
    }
    for i in 0..profile.len().saturating_sub(1) {
        let (a, b) = (starts[i], starts[i + 1]);
        let (a_ring, b_ring) = (profile[i].r > 0.0, profile[i + 1].r > 0.0);
        for j in 0..segments {
            // Quad (a_j, a_j+1, b_j, b_j+1) as (a_j, a_j+1, b_j) + (a_j+1, b_j+1, b_j);
            // next to the axis the one zero-area half is left out.
            match (a_ring, b_ring) {
                (true, true) => {
                    mesh.triangles.push([a + j, a + j + 1, b + j]);
                    mesh.triangles.push([a + j + 1, b + j + 1, b + j]);
                }
                (false, true) => mesh.triangles.push([a + j, b + j + 1, b + j]),
                (true, false) => mesh.triangles.push([a + j, a + j + 1, b + j]),
                (false, false) => {}
            }
        }
    }
    mesh
}

/// A flat disc of `radius` at height `y`, facing +y (`up`) or −y: a centre
/// vertex and a ring. UVs are planar, seen from the side it faces: u along
/// +x, v along −z when facing up and along +z when facing down.
fn disc(radius: f32, y: f32, up: bool, segments: u32) -> TriMesh {
    let segments = segments.max(MIN_SEGMENTS);
    let normal = if up { Vec3::Y } else { Vec3::NEG_Y };
    let v_sign = if up { 1.0 } else { -1.0 };
    let mut mesh =
        TriMesh { positions: vec![Vec3::new(0.0, y, 0.0)], normals: vec![normal], uvs: vec![Vec2::splat(0.5)], ..TriMesh::default() };
    for j in 0..segments {
        let (sin, cos) = angle(j, segments).sin_cos();
        mesh.positions.push(around(radius, y, angle(j, segments)));
        mesh.normals.push(normal);
        mesh.uvs.push(Vec2::new(0.5 + 0.5 * cos, 0.5 + 0.5 * v_sign * sin));
    }
    for j in 0..segments {
        let (ring_j, ring_next) = (1 + j, 1 + (j + 1) % segments);
        let tri = if up { [0, ring_j, ring_next] } else { [0, ring_next, ring_j] };
        mesh.triangles.push(tri);
    }
    mesh
}

/// A sphere of `radius`: `segments` around, max(segments / 2, 2) rings from
/// pole to pole; 2 · segments · (rings − 1) triangles. Normal = position / r.
pub fn sphere(radius: f32, segments: u32) -> Vec<TriMesh> {
    let rings = (segments / 2).max(2);
    // θ_k = −π/2 + π k / rings; the profile point is r (cos θ, sin θ).
    let profile: Vec<ProfilePoint> = (0..=rings)
        .map(|k| {
            let theta = -0.5 * PI + PI * k as f32 / rings as f32;
            let (sin, cos) = theta.sin_cos();
            let normal = match k {
                0 => Vec2::NEG_Y,
                k if k == rings => Vec2::Y,
                _ => Vec2::new(cos, sin),
            };
            ProfilePoint { r: radius * normal.x, y: radius * normal.y, normal, v: k as f32 / rings as f32 }
        })
        .collect();
    vec![lathe(&profile, segments)]
}

/// A cylinder along y from −h/2 to +h/2: the side, and two discs with `caps`.
pub fn cylinder(radius: f32, height: f32, segments: u32, caps: bool) -> Vec<TriMesh> {
    let half = 0.5 * height;
    let side =
        [ProfilePoint { r: radius, y: -half, normal: Vec2::X, v: 0.0 }, ProfilePoint { r: radius, y: half, normal: Vec2::X, v: 1.0 }];
    let mut parts = vec![lathe(&side, segments)];
    if caps {
        parts.push(disc(radius, -half, false, segments));
        parts.push(disc(radius, half, true, segments));
    }
    parts
}

/// A cone with its base of `radius` at y = −h/2 and its apex at +h/2.
/// The side's exact normal is the slant normal (h, r) / √(h² + r²) in the
/// (r, y) plane; at the apex each segment has its own vertex at mid-angle.
pub fn cone(radius: f32, height: f32, segments: u32, cap: bool) -> Vec<TriMesh> {
    let half = 0.5 * height;
    let slant = Vec2::new(height, radius).normalize_or(Vec2::Y);
    let side = [ProfilePoint { r: radius, y: -half, normal: slant, v: 0.0 }, ProfilePoint { r: 0.0, y: half, normal: slant, v: 1.0 }];
    let mut parts = vec![lathe(&side, segments)];
    if cap {
        parts.push(disc(radius, -half, false, segments));
    }
    parts
}

/// Segments around the tube of a torus: as many as around the ring, so the
/// angular step 2π / segments is the same both ways (as on the sphere).
pub fn torus_tube_segments(segments: u32) -> u32 {
    segments.max(MIN_SEGMENTS)
}

/// A torus in the xz-plane around y: the tube's centre circle has `radius`,
/// the tube has radius `tube` (< radius). Tube angle α starts at the outer
/// equator and goes up: point (R + t cos α, t sin α), normal (cos α, sin α).
pub fn torus(radius: f32, tube: f32, segments: u32) -> Vec<TriMesh> {
    let tube_segments = torus_tube_segments(segments);
    let profile: Vec<ProfilePoint> = (0..=tube_segments)
        .map(|k| {
            let (sin, cos) = angle(k, tube_segments).sin_cos();
            let v = k as f32 / tube_segments as f32;
            ProfilePoint { r: radius + tube * cos, y: tube * sin, normal: Vec2::new(cos, sin), v }
        })
        .collect();
    vec![lathe(&profile, segments)]
}

/// One face of a box: centre c, unit axes u and v with u × v = the outward
/// normal, half extents; corners (−,−), (+,−), (+,+), (−,+) get UVs 0..1.
fn box_face(centre: Vec3, u: Vec3, v: Vec3, half_u: f32, half_v: f32) -> TriMesh {
    let normal = u.cross(v);
    let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    TriMesh {
        positions: corners.iter().map(|&(a, b)| centre + a * half_u * u + b * half_v * v).collect(),
        normals: vec![normal; 4],
        uvs: corners.iter().map(|&(a, b)| Vec2::new(0.5 + 0.5 * a, 0.5 + 0.5 * b)).collect(),
        triangles: vec![[0, 1, 2], [0, 2, 3]],
        ..TriMesh::default()
    }
}

/// A box of `size`: six faces (parts) of 4 vertices and 2 triangles each,
/// UVs upright and unmirrored seen from outside (v along +y on the sides).
pub fn cuboid(size: Vec3) -> Vec<TriMesh> {
    let h = 0.5 * size;
    let (x, y, z) = (Vec3::X, Vec3::Y, Vec3::Z);
    vec![
        box_face(h.x * x, -z, y, h.z, h.y),
        box_face(-h.x * x, z, y, h.z, h.y),
        box_face(h.y * y, x, -z, h.x, h.z),
        box_face(-h.y * y, x, z, h.x, h.z),
        box_face(h.z * z, x, y, h.x, h.y),
        box_face(-h.z * z, -x, y, h.x, h.y),
    ]
}

/// A plane of size [sx, sz] in the xz-plane at y = 0, facing +y; u along +x,
/// v along −z; 2 triangles.
pub fn plane(size: Vec2) -> Vec<TriMesh> {
    vec![box_face(Vec3::ZERO, Vec3::X, Vec3::NEG_Z, 0.5 * size.x, 0.5 * size.y)]
}

/// A profile polyline of [r, y] points turned about the y axis: one part per
/// run of the profile between sharp turns (> `PROFILE_SHARP_TURN_DEG`).
///
/// Orientation: the profile may be given either way; it is reversed when its
/// signed swept volume V = Σ π (y₁ − y₀)(r₀² + r₀r₁ + r₁²) / 3 is negative,
/// so the outside is the side away from the axis region it bounds.
/// Consecutive duplicate points are dropped; a segment lying on the axis
/// produces nothing. v runs along the profile by arc length.
pub fn revolution(profile: &[Vec2], segments: u32) -> Result<Vec<TriMesh>> {
    let points = clean_profile(profile)?;
    Ok(profile_runs(&points).iter().map(|run| lathe(run, segments)).collect())
}

/// Checks the profile (finite, r ≥ 0, two distinct points), drops repeated
/// points and orients it.
fn clean_profile(profile: &[Vec2]) -> Result<Vec<Vec2>> {
    let mut points: Vec<Vec2> = Vec::with_capacity(profile.len());
    for (i, &p) in profile.iter().enumerate() {
        if !p.is_finite() {
            return Err(Error::invalid(format!("revolution: profile point {i} is not finite")));
        }
        if p.x < 0.0 {
            return Err(Error::invalid(format!("revolution: profile point {i} has r = {} < 0", p.x)));
        }
        if points.last() != Some(&p) {
            points.push(p);
        }
    }
    if points.len() < 2 || points.windows(2).all(|w| w[0].x == 0.0 && w[1].x == 0.0) {
        return Err(Error::invalid("revolution: the profile needs two distinct points off the axis"));
    }
    // V = Σ π (y₁ − y₀)(r₀² + r₀ r₁ + r₁²) / 3 (a frustum per segment).
    let volume: f32 = points.windows(2).map(|w| PI * (w[1].y - w[0].y) * (w[0].x * w[0].x + w[0].x * w[1].x + w[1].x * w[1].x) / 3.0).sum();
    if volume < 0.0 {
        points.reverse();
    }
    Ok(points)
}

/// Splits a clean profile into smooth runs with per-point normals: a
/// segment's outward normal is its direction (dr, dy) turned clockwise,
/// (dy, −dr); an interior point of a run takes normalize(n₀ + n₁).
fn profile_runs(points: &[Vec2]) -> Vec<Vec<ProfilePoint>> {
    let mut arc = vec![0.0f32];
    for w in points.windows(2) {
        arc.push(arc.last().copied().unwrap_or(0.0) + w[0].distance(w[1]));
    }
    let total = arc.last().copied().unwrap_or(1.0).max(f32::MIN_POSITIVE);
    let on_axis = |s: usize| points[s].x == 0.0 && points[s + 1].x == 0.0;
    let normals: Vec<Option<Vec2>> = (0..points.len() - 1)
        .map(|s| {
            (!on_axis(s)).then(|| {
                let d = points[s + 1] - points[s];
                Vec2::new(d.y, -d.x).normalize_or(Vec2::X)
            })
        })
        .collect();
    let cos_sharp = PROFILE_SHARP_TURN_DEG.to_radians().cos();
    let point = |i: usize, normal: Vec2| ProfilePoint { r: points[i].x, y: points[i].y, normal, v: arc[i] / total };
    let (mut runs, mut run) = (Vec::new(), Vec::new());
    for (s, n) in normals.iter().enumerate() {
        let Some(n) = *n else { continue };
        if run.is_empty() {
            run.push(point(s, n));
        }
        match normals.get(s + 1).copied().flatten() {
            Some(next) if n.dot(next) >= cos_sharp => run.push(point(s + 1, (n + next).normalize_or(n))),
            _ => {
                run.push(point(s + 1, n));
                runs.push(std::mem::take(&mut run));
            }
        }
    }
    runs
}
