//! Geometry tests: primitives, Bézier patches and the teapot, vertex
//! normals, placement transforms. Expected values are closed forms (volumes,
//! areas, exact normals) or hand-made cases with a known answer. Test data
//! lives in `tests/data/` at the workspace root, so a fresh clone passes.

mod common;

#[path = "geometry/bezier.rs"]
mod bezier;
#[path = "geometry/normals.rs"]
mod normals;
#[path = "geometry/primitives.rs"]
mod primitives;
#[path = "geometry/transform.rs"]
mod transform;

use chiaro::geometry::normals::weld_positions;
use chiaro::geometry::TriMesh;
use chiaro::scene::NormalMode;
use glam::{DVec3, Vec3};
use std::collections::HashMap;
use std::path::PathBuf;

/// A file under the workspace's `tests/data/`.
pub fn data_path(relative: &str) -> PathBuf {
    common::data().join(relative)
}

/// Every way of computing vertex normals.
pub const ALL_MODES: [NormalMode; 6] =
    [NormalMode::Average, NormalMode::Area, NormalMode::Angle, NormalMode::File, NormalMode::Exact, NormalMode::Flat];

/// A triangle's corners in f64.
pub fn corners(mesh: &TriMesh, t: usize) -> [DVec3; 3] {
    mesh.triangles[t].map(|i| mesh.positions[i as usize].as_dvec3())
}

/// Σ a · (b × c) / 6: the enclosed volume of a closed CCW-outward mesh.
pub fn signed_volume(mesh: &TriMesh) -> f64 {
    (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = corners(mesh, t);
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

/// Σ |(b − a) × (c − a)| / 2.
pub fn surface_area(mesh: &TriMesh) -> f64 {
    (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = corners(mesh, t);
            0.5 * (b - a).cross(c - a).length()
        })
        .sum()
}

/// The unit face normal of triangle t.
pub fn face_normal(mesh: &TriMesh, t: usize) -> Vec3 {
    mesh.face_normal_area2(t).normalize_or_zero()
}

/// The centroid of triangle t.
pub fn centroid(mesh: &TriMesh, t: usize) -> Vec3 {
    mesh.triangles[t].iter().map(|&i| mesh.positions[i as usize]).sum::<Vec3>() / 3.0
}

/// How often each directed edge (between welded positions) is used.
pub fn directed_edges(mesh: &TriMesh) -> HashMap<(u32, u32), u32> {
    let (welded, _) = weld_positions(&mesh.positions);
    let mut edges = HashMap::new();
    for tri in &mesh.triangles {
        let w = tri.map(|i| welded[i as usize]);
        for k in 0..3 {
            *edges.entry((w[k], w[(k + 1) % 3])).or_insert(0) += 1;
        }
    }
    edges
}

/// Closed and consistently wound: after welding, every edge is used by
/// exactly two triangles, once in each direction.
pub fn assert_closed(mesh: &TriMesh, what: &str) {
    let edges = directed_edges(mesh);
    for (&(a, b), &count) in &edges {
        assert_eq!(count, 1, "{what}: edge {a}→{b} used {count} times in the same direction");
        assert!(edges.contains_key(&(b, a)), "{what}: edge {a}→{b} has no opposite (a hole)");
    }
}

/// No triangle has zero area.
pub fn assert_no_zero_area(mesh: &TriMesh, what: &str) {
    for t in 0..mesh.triangles.len() {
        let area2 = mesh.face_normal_area2(t).length();
        assert!(area2 > 0.0, "{what}: triangle {t} has zero area");
    }
}

/// Every normal is finite and of unit length, and agrees with the winding of
/// every triangle that uses its vertex (n · face normal > 0).
pub fn assert_normals_sane(mesh: &TriMesh, what: &str) {
    assert_eq!(mesh.normals.len(), mesh.positions.len(), "{what}: one normal per vertex");
    for (v, n) in mesh.normals.iter().enumerate() {
        assert!(n.is_finite() && (n.length() - 1.0).abs() < 1e-4, "{what}: normal {v} = {n} is not unit");
    }
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let face = face_normal(mesh, t);
        for &v in tri {
            let dot = mesh.normals[v as usize].dot(face);
            assert!(dot > 0.0, "{what}: vertex {v} normal disagrees with triangle {t} (n·f = {dot})");
        }
    }
}

/// |actual − expected| ≤ rel · |expected|, printing both numbers.
pub fn assert_close(actual: f64, expected: f64, rel: f64, what: &str) {
    let err = (actual - expected).abs() / expected.abs().max(1e-30);
    assert!(err <= rel, "{what}: got {actual}, expected {expected} (relative error {err:.2e} > {rel:.0e})");
}
