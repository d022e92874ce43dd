//! Primitives: exact positions and normals, counts, closedness, outward
//! winding, and volumes / areas that converge to their closed forms.

use super::*;
use chiaro::geometry::primitives::{self, revolution};
use chiaro::scene::{NormalMode, Shape};
use chiaro::shapes::build_shape;
use glam::{Vec2, Vec3};
use std::f64::consts::PI;

/// A shape with its exact normals.
fn exact(shape: Shape) -> TriMesh {
    build_shape(&shape, NormalMode::Exact, None).expect("valid shape")
}

fn sphere(radius: f32, segments: u32) -> TriMesh {
    exact(Shape::Sphere { radius, segments })
}

/// Every face normal points away from `centre` (for convex shapes).
fn assert_outward_from(mesh: &TriMesh, centre: Vec3, what: &str) {
    for t in 0..mesh.triangles.len() {
        let dot = face_normal(mesh, t).dot(centroid(mesh, t) - centre);
        assert!(dot > 0.0, "{what}: triangle {t} faces inwards");
    }
}

#[test]
fn sphere_vertices_lie_on_the_radius_with_normal_position_over_r() {
    let r = 2.5;
    let mesh = sphere(r, 48);
    for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
        assert!((p.length() - r).abs() < 1e-5, "|p| = {} for r = {r}", p.length());
        assert!((*p / r - *n).length() < 1e-6, "normal {n} ≠ position / r = {}", *p / r);
    }
}

#[test]
fn sphere_triangle_count_is_2_segments_rings_minus_1() {
    for segments in [3, 4, 5, 8, 17, 48] {
        let rings = (segments / 2).max(2) as usize;
        let mesh = sphere(1.0, segments);
        assert_eq!(mesh.triangles.len(), 2 * segments as usize * (rings - 1), "segments = {segments}");
        assert_no_zero_area(&mesh, "sphere");
    }
}

#[test]
fn sphere_is_closed_and_faces_outwards() {
    for segments in [4, 7, 48] {
        let mesh = sphere(1.0, segments);
        assert_closed(&mesh, "sphere");
        assert_outward_from(&mesh, Vec3::ZERO, "sphere");
        assert_normals_sane(&mesh, "sphere");
    }
}

#[test]
fn sphere_volume_converges_to_four_thirds_pi_r_cubed() {
    let r = 1.5f64;
    let expected = 4.0 / 3.0 * PI * r.powi(3);
    let errors: Vec<f64> = [16, 64, 256].iter().map(|&s| (signed_volume(&sphere(r as f32, s)) - expected).abs() / expected).collect();
    assert!(errors[0] > errors[1] && errors[1] > errors[2], "errors do not shrink: {errors:?}");
    assert!(errors[2] < 5e-4, "256 segments: relative error {}", errors[2]);
}

#[test]
fn cylinder_volume_and_area_converge_and_it_is_closed() {
    let (r, h) = (0.75f64, 2.0f64);
    let mesh = exact(Shape::Cylinder { radius: r as f32, height: h as f32, segments: 512, caps: true });
    assert_closed(&mesh, "cylinder");
    assert_outward_from(&mesh, Vec3::ZERO, "cylinder");
    assert_normals_sane(&mesh, "cylinder");
    assert_close(signed_volume(&mesh), PI * r * r * h, 1e-4, "cylinder volume");
    assert_close(surface_area(&mesh), 2.0 * PI * r * h + 2.0 * PI * r * r, 1e-4, "cylinder area");
    let (lo, hi) = mesh.bounds().unwrap();
    assert!((lo.y + 1.0).abs() < 1e-6 && (hi.y - 1.0).abs() < 1e-6, "y from −h/2 to +h/2");
}

#[test]
fn cone_volume_area_and_slant_normals() {
    let (r, h) = (1.0f64, 2.0f64);
    let mesh = exact(Shape::Cone { radius: r as f32, height: h as f32, segments: 512, cap: true });
    assert_closed(&mesh, "cone");
    assert_no_zero_area(&mesh, "cone");
    assert_outward_from(&mesh, Vec3::ZERO, "cone");
    assert_normals_sane(&mesh, "cone");
    assert_close(signed_volume(&mesh), PI * r * r * h / 3.0, 1e-4, "cone volume");
    assert_close(surface_area(&mesh), PI * r * (r + (r * r + h * h).sqrt()), 1e-4, "cone area");
    // Side normals make the slant angle: n_y / n_r = r / h.
    let slant_y = (r / (r * r + h * h).sqrt()) as f32;
    let apex: Vec<Vec3> = mesh.positions.iter().zip(&mesh.normals).filter(|(p, _)| p.y > 0.99).map(|(_, n)| *n).collect();
    assert_eq!(apex.len(), 512, "one apex vertex per segment");
    for n in apex {
        assert!((n.y - slant_y).abs() < 1e-6, "apex normal {n} is not the slant normal");
    }
}

#[test]
fn torus_volume_area_and_outward_winding() {
    let (big_r, t) = (1.0f64, 0.25f64);
    let mesh = exact(Shape::Torus { radius: big_r as f32, tube: t as f32, segments: 256 });
    assert_closed(&mesh, "torus");
    assert_normals_sane(&mesh, "torus");
    assert_close(signed_volume(&mesh), 2.0 * PI * PI * big_r * t * t, 5e-4, "torus volume");
    assert_close(surface_area(&mesh), 4.0 * PI * PI * big_r * t, 5e-4, "torus area");
    for tri in 0..mesh.triangles.len() {
        let c = centroid(&mesh, tri);
        let ring = Vec3::new(c.x, 0.0, c.z).normalize() * big_r as f32;
        assert!(face_normal(&mesh, tri).dot(c - ring) > 0.0, "torus triangle {tri} faces inwards");
    }
    assert_eq!(primitives::torus_tube_segments(256), 256);
}

#[test]
fn box_has_12_triangles_24_vertices_and_its_volume() {
    let mesh = exact(Shape::Box { size: Vec3::new(1.0, 2.0, 3.0) });
    assert_eq!(mesh.triangles.len(), 12);
    assert_eq!(mesh.positions.len(), 24);
    assert_closed(&mesh, "box");
    assert_outward_from(&mesh, Vec3::ZERO, "box");
    assert_normals_sane(&mesh, "box");
    assert_close(signed_volume(&mesh), 6.0, 1e-6, "box volume");
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for &v in tri {
            assert_eq!(mesh.normals[v as usize], face_normal(&mesh, t), "box normals are face normals");
        }
    }
}

#[test]
fn plane_faces_up_with_u_along_x_and_v_along_minus_z() {
    let mesh = exact(Shape::Plane { size: Vec2::new(4.0, 2.0) });
    assert_eq!(mesh.triangles.len(), 2);
    for t in 0..2 {
        assert_eq!(face_normal(&mesh, t), Vec3::Y);
    }
    assert!(mesh.normals.iter().all(|&n| n == Vec3::Y));
    assert_eq!(mesh.bounds(), Some((Vec3::new(-2.0, 0.0, -1.0), Vec3::new(2.0, 0.0, 1.0))));
    for (p, uv) in mesh.positions.iter().zip(&mesh.uvs) {
        assert_eq!(uv.x, (p.x + 2.0) / 4.0, "u along +x");
        assert_eq!(uv.y, (1.0 - p.z) / 2.0, "v along −z");
    }
}

#[test]
fn uvs_are_in_the_unit_square() {
    let shapes = [
        Shape::Sphere { radius: 1.0, segments: 12 },
        Shape::Cylinder { radius: 1.0, height: 2.0, segments: 12, caps: true },
        Shape::Cone { radius: 1.0, height: 2.0, segments: 12, cap: true },
        Shape::Torus { radius: 1.0, tube: 0.25, segments: 12 },
        Shape::Box { size: Vec3::ONE },
    ];
    for shape in shapes {
        let mesh = exact(shape.clone());
        assert_eq!(mesh.uvs.len(), mesh.positions.len(), "{shape:?}");
        let inside = mesh.uvs.iter().all(|uv| (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y));
        assert!(inside, "{shape:?}: UV outside [0, 1]");
    }
}

#[test]
fn revolution_of_a_cylinder_profile_is_the_cylinder() {
    let profile = vec![Vec2::new(0.0, -1.0), Vec2::new(1.0, -1.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0)];
    let cylinder = exact(Shape::Cylinder { radius: 1.0, height: 2.0, segments: 64, caps: true });
    let expected = signed_volume(&cylinder);
    for points in [profile.clone(), profile.iter().rev().copied().collect()] {
        let mesh = exact(Shape::Revolution { profile: points, segments: 64 });
        assert_closed(&mesh, "revolution");
        assert_no_zero_area(&mesh, "revolution");
        assert_normals_sane(&mesh, "revolution");
        assert_close(signed_volume(&mesh), expected, 1e-6, "revolution volume");
    }
    // Three parts: the 90° turns are sharp edges.
    assert_eq!(revolution(&profile, 64).unwrap().len(), 3);
}

#[test]
fn revolution_smooth_profile_is_one_part_with_averaged_normals() {
    // A quarter circle from the bottom pole to the equator, in 10° steps.
    let profile: Vec<Vec2> = (0..=9)
        .map(|k| {
            let a = (-90.0 + 10.0 * k as f32).to_radians();
            Vec2::new(a.cos(), a.sin())
        })
        .map(|p| if p.x.abs() < 1e-6 { Vec2::new(0.0, p.y) } else { p })
        .collect();
    let parts = revolution(&profile, 36).unwrap();
    assert_eq!(parts.len(), 1);
    let mesh = &parts[0];
    assert_no_zero_area(mesh, "quarter sphere");
    assert_normals_sane(mesh, "quarter sphere");
    for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
        let interior = p.y > -0.99 && p.y < -1e-3;
        if interior {
            assert!(p.normalize().dot(*n) > 0.9999, "interior normal {n} is not radial at {p}");
        }
    }
}

#[test]
fn revolution_rejects_bad_profiles() {
    let bad = [
        vec![Vec2::new(1.0, 0.0)],
        vec![Vec2::new(1.0, 0.0), Vec2::new(1.0, 0.0)],
        vec![Vec2::new(0.0, 0.0), Vec2::new(0.0, 1.0)],
        vec![Vec2::new(-1.0, 0.0), Vec2::new(1.0, 1.0)],
        vec![Vec2::new(f32::NAN, 0.0), Vec2::new(1.0, 1.0)],
    ];
    for profile in bad {
        let result = build_shape(&Shape::Revolution { profile: profile.clone(), segments: 8 }, NormalMode::Exact, None);
        let message = result.expect_err("bad profile").to_string();
        assert!(message.starts_with("revolution:") && !message.contains('\n'), "{profile:?}: {message}");
    }
}

#[test]
fn sharp_edges_stay_sharp_under_smooth_normals() {
    let shape = Shape::Cylinder { radius: 1.0, height: 2.0, segments: 24, caps: true };
    for mode in [NormalMode::Average, NormalMode::Area, NormalMode::Angle] {
        let mesh = build_shape(&shape, mode, None).unwrap();
        assert_normals_sane(&mesh, "cylinder");
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            let on_cap = n.y.abs() > 0.5;
            if on_cap {
                assert!((n.y.abs() - 1.0).abs() < 1e-6 && n.y.signum() == p.y.signum(), "cap normal {n}");
            } else {
                assert!(n.y.abs() < 1e-6, "side normal {n} is not horizontal ({mode:?})");
            }
        }
    }
}

#[test]
fn every_mode_gives_sane_normals_on_every_primitive() {
    let shapes = [
        Shape::Sphere { radius: 1.0, segments: 9 },
        Shape::Cylinder { radius: 1.0, height: 2.0, segments: 9, caps: false },
        Shape::Cone { radius: 1.0, height: 0.5, segments: 9, cap: true },
        Shape::Torus { radius: 1.0, tube: 0.5, segments: 9 },
        Shape::Box { size: Vec3::new(1.0, 0.1, 3.0) },
        Shape::Plane { size: Vec2::ONE },
    ];
    for shape in &shapes {
        for mode in ALL_MODES {
            for crease in [None, Some(40.0)] {
                let mesh = build_shape(shape, mode, crease).unwrap();
                assert_normals_sane(&mesh, &format!("{shape:?} {mode:?} {crease:?}"));
            }
        }
    }
}

/// Shapes whose parameters `build_shape` must refuse.
fn bad_shapes() -> Vec<Shape> {
    vec![
        Shape::Sphere { radius: -1.0, segments: 48 },
        Shape::Sphere { radius: f32::NAN, segments: 48 },
        Shape::Sphere { radius: 1.0, segments: 0 },
        Shape::Sphere { radius: 1.0, segments: 1_000_000 },
        Shape::Cylinder { radius: 1.0, height: 0.0, segments: 48, caps: true },
        Shape::Cone { radius: f32::INFINITY, height: 1.0, segments: 48, cap: true },
        Shape::Torus { radius: 1.0, tube: 1.0, segments: 48 },
        Shape::Box { size: Vec3::new(1.0, -1.0, 1.0) },
        Shape::Plane { size: Vec2::new(1.0, 0.0) },
        Shape::Teapot { segments: 0 },
        Shape::Teapot { segments: 100_000 },
        Shape::Revolution { profile: vec![Vec2::ZERO, Vec2::ONE], segments: 2 },
    ]
}

#[test]
fn bad_parameters_are_one_line_errors() {
    let bad = bad_shapes();
    for shape in &bad {
        let message = build_shape(shape, NormalMode::Average, None).expect_err("bad shape").to_string();
        assert!(!message.is_empty() && !message.contains('\n'), "{shape:?}: {message}");
    }
    let sphere = Shape::Sphere { radius: 1.0, segments: 8 };
    for crease in [-1.0, 181.0, f32::NAN] {
        assert!(build_shape(&sphere, NormalMode::Average, Some(crease)).is_err(), "crease {crease}");
    }
}
