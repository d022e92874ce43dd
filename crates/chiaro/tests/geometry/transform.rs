//! Placement: world_from_object = T · Rz · Ry · Rx · S, its normal matrix
//! under non-uniform scale, and the winding flip of mirrors.

use super::*;
use chiaro::geometry::check_placement;
use chiaro::geometry::{flips_winding, normal_matrix, object_transform};
use chiaro::scene::{NormalMode, Shape};
use chiaro::shapes::build_shape;
use glam::Vec3;

#[test]
fn non_uniform_scale_keeps_sphere_normals_perpendicular() {
    let sphere = build_shape(&Shape::Sphere { radius: 1.0, segments: 32 }, NormalMode::Exact, None).unwrap();
    let scale = Vec3::new(2.0, 0.5, 1.0);
    let m = object_transform(Vec3::new(1.0, 2.0, 3.0), Vec3::new(10.0, 20.0, 30.0), scale);
    let n_m = normal_matrix(&m);
    let rotation_only = object_transform(Vec3::ZERO, Vec3::new(10.0, 20.0, 30.0), Vec3::ONE);
    for (p, n) in sphere.positions.iter().zip(&sphere.normals) {
        // The ellipsoid x²/a² + y²/b² + z²/c² = 1 has normal ∝ (x/a², y/b², z/c²)
        // in its own frame; then rotated.
        let q = *p * scale;
        let expected = rotation_only.transform_vector3(q / (scale * scale)).normalize();
        let got = (n_m * *n).normalize();
        assert!((got - expected).length() < 1e-5, "normal {got} vs {expected}");
        // Naively transforming the normal with M is wrong (the test can fail).
        let naive = m.transform_vector3(*n).normalize();
        let tilted = p.x.abs() > 0.3 && p.y.abs() > 0.3;
        if tilted {
            assert!((naive - expected).length() > 1e-2);
        }
    }
    for t in 0..sphere.triangles.len() {
        let [a, b, c] = sphere.triangles[t].map(|i| m.transform_point3(sphere.positions[i as usize]));
        let n = (n_m * face_normal(&sphere, t)).normalize();
        assert!(n.dot(b - a).abs() < 1e-5 && n.dot(c - a).abs() < 1e-5, "face normal not perpendicular");
    }
}

#[test]
fn rotation_turns_about_x_first_then_y_then_z() {
    let m = object_transform(Vec3::ZERO, Vec3::new(90.0, 90.0, 0.0), Vec3::ONE);
    // Rx(90°): y → z; then Ry(90°): z → x.
    assert!((m.transform_vector3(Vec3::Y) - Vec3::X).length() < 1e-6);
    let m = object_transform(Vec3::ZERO, Vec3::new(0.0, 90.0, 90.0), Vec3::ONE);
    // Ry(90°): z → x; then Rz(90°): x → y.
    assert!((m.transform_vector3(Vec3::Z) - Vec3::Y).length() < 1e-6);
    // Scale first, translation last.
    let m = object_transform(Vec3::new(5.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 90.0), Vec3::new(2.0, 1.0, 1.0));
    assert!((m.transform_point3(Vec3::X) - Vec3::new(5.0, 2.0, 0.0)).length() < 1e-6);
}

#[test]
fn mirrors_flip_the_winding() {
    assert!(!flips_winding(&object_transform(Vec3::ONE, Vec3::new(30.0, 60.0, 90.0), Vec3::new(1.0, 2.0, 3.0))));
    assert!(flips_winding(&object_transform(Vec3::ZERO, Vec3::ZERO, Vec3::new(-1.0, 1.0, 1.0))));
    assert!(!flips_winding(&object_transform(Vec3::ZERO, Vec3::ZERO, Vec3::new(-1.0, -1.0, 1.0))));
    assert!(check_placement(Vec3::ZERO, Vec3::ZERO, Vec3::new(1.0, 0.0, 1.0)).is_err());
    assert!(check_placement(Vec3::NAN, Vec3::ZERO, Vec3::ONE).is_err());
    assert!(check_placement(Vec3::ZERO, Vec3::ZERO, Vec3::new(-1.0, 2.0, 1.0)).is_ok());
}
