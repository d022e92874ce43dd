//! Vertex normals: eq. 8 and its weighted variants on hand-made cases with a
//! known answer, crease angles, flat normals, seams, unshared (STL-style)
//! vertices, degenerate triangles, file normals, and speed.

use super::*;
use chiaro::geometry::compute_normals;
use chiaro::geometry::primitives::sphere;
use chiaro::scene::NormalMode;
use glam::{Vec2, Vec3};
use std::time::Instant;

const SMOOTH_MODES: [NormalMode; 3] = [NormalMode::Average, NormalMode::Area, NormalMode::Angle];

/// The cube [−1, 1]³ from 8 shared corners and 12 CCW triangles. With
/// `parity`, every face is split along the diagonal joining its two corners
/// with an even number of +1 coordinates, so each corner touches the same
/// number of triangles (1 or 2) on each of its 3 faces; otherwise every face
/// is split from its (−u, −v) corner.
fn cube(parity: bool) -> TriMesh {
    let corner = |p: Vec3| (((p.x > 0.0) as u32) << 2) | (((p.y > 0.0) as u32) << 1) | (p.z > 0.0) as u32;
    let positions: Vec<Vec3> = (0..8)
        .map(|k| Vec3::new(if k & 4 != 0 { 1.0 } else { -1.0 }, if k & 2 != 0 { 1.0 } else { -1.0 }, if k & 1 != 0 { 1.0 } else { -1.0 }))
        .collect();
    let faces = [
        (Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_X, Vec3::Z),
        (Vec3::Y, Vec3::X),
        (Vec3::NEG_Y, Vec3::X),
        (Vec3::Z, Vec3::X),
        (Vec3::NEG_Z, Vec3::NEG_X),
    ];
    let mut triangles = Vec::new();
    for (n, u) in faces {
        let v = n.cross(u);
        let quad = [n - u - v, n + u - v, n + u + v, n - u + v].map(corner);
        let even = |k: u32| k.count_ones() & 1 == 0;
        let s = if parity && !even(quad[0]) { 1 } else { 0 };
        let q = |i: usize| quad[(i + s) % 4];
        triangles.push([q(0), q(1), q(2)]);
        triangles.push([q(0), q(2), q(3)]);
    }
    TriMesh { positions, triangles, ..TriMesh::default() }
}

/// The same triangles with 3 unshared vertices each, as STL stores them.
fn unshared(mesh: &TriMesh) -> TriMesh {
    let positions: Vec<Vec3> = mesh.triangles.iter().flat_map(|t| t.map(|i| mesh.positions[i as usize])).collect();
    let triangles = (0..mesh.triangles.len() as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    TriMesh { positions, triangles, ..TriMesh::default() }
}

fn assert_vec_close(a: Vec3, b: Vec3, what: &str) {
    assert!((a - b).length() < 1e-6, "{what}: got {a}, expected {b}");
}

#[test]
fn cube_average_gives_the_corner_diagonals() {
    let cube = cube(true);
    assert_closed(&cube, "cube");
    let mesh = compute_normals(&cube, NormalMode::Average, None);
    assert_eq!(mesh.positions.len(), 8);
    for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
        assert_vec_close(*n, *p / 3f32.sqrt(), "average normal");
    }
}

#[test]
fn cube_with_crease_40_gives_face_normals() {
    for parity in [true, false] {
        for mode in SMOOTH_MODES {
            let mesh = compute_normals(&cube(parity), mode, Some(40.0));
            assert_eq!(mesh.positions.len(), 24, "each corner splits in 3");
            for t in 0..12 {
                for &v in &mesh.triangles[t] {
                    assert_vec_close(mesh.normals[v as usize], face_normal(&mesh, t), "crease normal");
                }
            }
        }
    }
}

#[test]
fn flat_gives_every_triangle_its_own_vertices_and_face_normal() {
    let mut cube = cube(false);
    cube.uvs = (0..8).map(|k| Vec2::new(k as f32 / 8.0, 0.5)).collect();
    let mesh = compute_normals(&cube, NormalMode::Flat, None);
    assert_eq!((mesh.positions.len(), mesh.triangles.len()), (36, 12));
    for (t, tri) in mesh.triangles.iter().enumerate() {
        assert_eq!(*tri, [3 * t as u32, 3 * t as u32 + 1, 3 * t as u32 + 2]);
        for (k, &v) in tri.iter().enumerate() {
            assert_eq!(mesh.normals[v as usize], face_normal(&mesh, t));
            assert_eq!(mesh.uvs[v as usize], cube.uvs[cube.triangles[t][k] as usize], "UVs kept");
        }
    }
}

#[test]
fn area_and_angle_weighting_on_a_hand_made_corner() {
    // At O: face A (area 1/2, angle 90°, normal +z), face B (area 2, angle 45°, normal +x).
    let mesh = TriMesh {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(0.0, 2.0, 0.0), Vec3::new(0.0, 2.0, 2.0)],
        triangles: vec![[0, 1, 2], [0, 3, 4]],
        ..TriMesh::default()
    };
    let at_o = |mode| compute_normals(&mesh, mode, None).normals[0];
    assert_vec_close(at_o(NormalMode::Average), Vec3::new(1.0, 0.0, 1.0).normalize(), "eq. 8");
    assert_vec_close(at_o(NormalMode::Area), Vec3::new(2.0, 0.0, 0.5).normalize(), "area-weighted");
    assert_vec_close(at_o(NormalMode::Angle), Vec3::new(0.25, 0.0, 0.5).normalize(), "angle-weighted");
}

#[test]
fn angle_weighting_ignores_how_faces_are_split() {
    let cube = cube(false);
    let angle = compute_normals(&cube, NormalMode::Angle, None);
    for (p, n) in angle.positions.iter().zip(&angle.normals) {
        assert_vec_close(*n, *p / 3f32.sqrt(), "angle-weighted normal");
    }
    // The plain mean does depend on the split: some corner leans to a face.
    let average = compute_normals(&cube, NormalMode::Average, None);
    let worst = average.positions.iter().zip(&average.normals).map(|(p, n)| (*p / 3f32.sqrt()).dot(*n)).fold(1.0, f32::min);
    assert!(worst < 0.99, "eq. 8 should lean on an unevenly split cube");
}

#[test]
fn uv_seam_vertices_get_equal_normals_and_keep_their_uvs() {
    let mut mesh = TriMesh::default();
    for part in sphere(1.0, 16) {
        mesh.append(&part);
    }
    for mode in SMOOTH_MODES {
        let smooth = compute_normals(&mesh, mode, None);
        assert_eq!(smooth.positions.len(), mesh.positions.len(), "no vertex merged or split");
        assert_eq!(smooth.uvs, mesh.uvs);
        let seam: Vec<usize> = (0..mesh.positions.len()).filter(|&v| mesh.uvs[v].x == 1.0).collect();
        assert!(seam.len() >= 7);
        for v in seam {
            let twin = (0..mesh.positions.len()).find(|&w| mesh.uvs[w].x == 0.0 && mesh.positions[w] == mesh.positions[v]).unwrap();
            assert_eq!(smooth.normals[v], smooth.normals[twin], "seam vertex {v} ({mode:?})");
        }
        assert_normals_sane(&smooth, "smooth sphere");
    }
}

#[test]
fn unshared_stl_style_triangles_weld_by_position() {
    let shared = cube(true);
    let loose = unshared(&shared);
    for crease in [None, Some(40.0)] {
        let a = compute_normals(&shared, NormalMode::Average, crease);
        let b = compute_normals(&loose, NormalMode::Average, crease);
        for t in 0..12 {
            for k in 0..3 {
                let (na, nb) = (a.normals[a.triangles[t][k] as usize], b.normals[b.triangles[t][k] as usize]);
                assert_vec_close(nb, na, "unshared vs shared");
            }
        }
    }
    // −0 and +0 weld too.
    let mut signed_zero = loose.clone();
    signed_zero.positions[0].x = -0.0;
    let n = compute_normals(&signed_zero, NormalMode::Average, None);
    assert!(n.normals.iter().all(|n| n.is_finite()));
}

#[test]
fn degenerate_triangles_give_no_nan() {
    let mesh = TriMesh {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(2.0, 0.0, 0.0), Vec3::ZERO, Vec3::new(5.0, 5.0, 5.0)],
        // A good triangle, a collinear one sharing two of its corners, and
        // an isolated one with a repeated vertex.
        triangles: vec![[0, 1, 2], [0, 1, 3], [5, 5, 4]],
        ..TriMesh::default()
    };
    for mode in ALL_MODES {
        for crease in [None, Some(30.0)] {
            let out = compute_normals(&mesh, mode, crease);
            for n in &out.normals {
                assert!(n.is_finite() && (n.length() - 1.0).abs() < 1e-5, "{mode:?} {crease:?}: {n}");
            }
            let good_corner = out.normals[out.triangles[0][0] as usize];
            assert_vec_close(good_corner, Vec3::Z, "the zero-area face contributes nothing");
        }
    }
}

#[test]
fn file_normals_are_kept_renormalised_and_repaired() {
    let mut mesh = cube(true);
    mesh.normals = vec![Vec3::new(0.0, 0.0, 2.0); 8];
    mesh.normals[3] = Vec3::ZERO;
    mesh.normals[5] = Vec3::NAN;
    for mode in [NormalMode::File, NormalMode::Exact] {
        let out = compute_normals(&mesh, mode, None);
        assert_eq!(out.normals[0], Vec3::Z, "kept and renormalised");
        assert_vec_close(out.normals[3], out.positions[3] / 3f32.sqrt(), "zero replaced by the average");
        assert_vec_close(out.normals[5], out.positions[5] / 3f32.sqrt(), "NaN replaced by the average");
    }
    // Without normals, File falls back to Average.
    let bare = compute_normals(&cube(true), NormalMode::File, None);
    assert_vec_close(bare.normals[7], Vec3::ONE / 3f32.sqrt(), "fallback to eq. 8");
}

#[test]
fn a_million_triangles_get_normals_quickly() {
    let mut mesh = TriMesh::default();
    for part in sphere(1.0, 1000) {
        mesh.append(&part);
    }
    assert!(mesh.triangles.len() > 990_000);
    let loose = unshared(&mesh);
    for (what, input) in [("indexed", &mesh), ("unshared", &loose)] {
        for crease in [None, Some(40.0)] {
            let start = Instant::now();
            let out = compute_normals(input, NormalMode::Average, crease);
            let seconds = start.elapsed().as_secs_f64();
            println!("{what} {} triangles, crease {crease:?}: {seconds:.3} s", out.triangles.len());
            // A loose bound: tests run unoptimised on a shared machine; the
            // release build takes a fraction of this.
            assert!(seconds < 10.0, "{what}, crease {crease:?}: {seconds} s");
        }
    }
}
