//! Bézier patches: evaluation, derivatives, both readers, the teapot, and
//! bad patch files (an error naming the line, never a panic).

use super::*;
use chiaro::geometry::bezier::{parse_patches, read_patches, tessellate, BezierPatch};
use chiaro::geometry::normals::weld_positions;
use chiaro::geometry::teapot::{teapot, teapot_patches, z_up_to_y_up, TEAPOT_PATCH_COUNT};
use chiaro::scene::{NormalMode, Shape};
use chiaro::shapes::build_shape;
use glam::Vec3;
use std::path::Path;

/// The top of the teapot's lid knob (a pole of four patches), y-up.
const KNOB_TOP_Y: f32 = 3.15;

/// P_ij = (i / 3, j / 3, 0) · size: a flat square, P(u, v) = (u, v, 0) · size.
fn flat_patch(size: f32) -> BezierPatch {
    let mut points = [Vec3::ZERO; 16];
    for (k, p) in points.iter_mut().enumerate() {
        *p = Vec3::new((k / 4) as f32 / 3.0, (k % 4) as f32 / 3.0, 0.0) * size;
    }
    BezierPatch { points }
}

/// A wavy, non-planar patch.
fn wavy_patch() -> BezierPatch {
    let mut patch = flat_patch(2.0);
    for (k, p) in patch.points.iter_mut().enumerate() {
        p.z = ((k * 7 % 5) as f32 - 2.0) * 0.4;
        p.x += 0.1 * (k % 3) as f32;
    }
    patch
}

#[test]
fn a_flat_patch_evaluates_linearly_with_normal_z() {
    let patch = flat_patch(2.0);
    for (u, v) in [(0.0, 0.0), (0.25, 0.5), (1.0, 0.3), (0.7, 1.0)] {
        let p = patch.evaluate(u, v);
        assert!((p - Vec3::new(2.0 * u, 2.0 * v, 0.0)).length() < 1e-6, "P({u}, {v}) = {p}");
        let (du, dv) = patch.derivatives(u, v);
        assert!((du - Vec3::new(2.0, 0.0, 0.0)).length() < 1e-5 && (dv - Vec3::new(0.0, 2.0, 0.0)).length() < 1e-5);
        assert!((patch.normal(u, v) - Vec3::Z).length() < 1e-6);
    }
}

#[test]
fn derivatives_match_finite_differences() {
    let patch = wavy_patch();
    let h = 1e-3f32;
    for (u, v) in [(0.1, 0.2), (0.5, 0.5), (0.8, 0.35), (0.3, 0.9)] {
        let (du, dv) = patch.derivatives(u, v);
        let fd_u = (patch.evaluate(u + h, v) - patch.evaluate(u - h, v)) / (2.0 * h);
        let fd_v = (patch.evaluate(u, v + h) - patch.evaluate(u, v - h)) / (2.0 * h);
        assert!((du - fd_u).length() < 2e-3 * du.length().max(1.0), "∂u {du} vs {fd_u}");
        assert!((dv - fd_v).length() < 2e-3 * dv.length().max(1.0), "∂v {dv} vs {fd_v}");
        let n = patch.normal(u, v);
        assert!(n.dot(du).abs() < 1e-4 && n.dot(dv).abs() < 1e-4 && (n.length() - 1.0).abs() < 1e-6);
    }
}

#[test]
fn a_degenerate_row_still_has_a_normal() {
    // Row i = 0 collapsed to one point: a pole at u = 0.
    let mut patch = flat_patch(1.0);
    for j in 0..4 {
        patch.points[j] = Vec3::new(0.0, 0.5, 0.0);
    }
    for v in [0.0, 0.5, 1.0] {
        let n = patch.normal(0.0, v);
        assert!((n - Vec3::Z).length() < 1e-3, "normal at the pole, v = {v}: {n}");
    }
    let mesh = tessellate(&[patch], 6);
    assert_no_zero_area(&mesh, "pole patch");
    assert!(mesh.normals.iter().all(|n| n.is_finite() && (n.length() - 1.0).abs() < 1e-5));
}

#[test]
fn newell_and_bpt_readers_give_identical_tessellations() {
    let newell = read_patches(&data_path("teapot/teapot")).unwrap();
    let bpt = read_patches(&data_path("teapot/teapot.bpt")).unwrap();
    assert_eq!(newell.len(), 32);
    assert_eq!(newell, bpt);
    assert_eq!(tessellate(&newell, 7), tessellate(&bpt, 7));
    // The built-in teapot is the same data turned y-up.
    let turned: Vec<BezierPatch> = newell.iter().map(|p| BezierPatch { points: p.points.map(z_up_to_y_up) }).collect();
    assert_eq!(turned, teapot_patches().unwrap());
}

#[test]
fn the_teapot_stands_y_up_on_y_0_about_6_wide_and_3_15_tall() {
    assert_eq!(teapot_patches().unwrap().len(), TEAPOT_PATCH_COUNT);
    let mesh = teapot(12).unwrap();
    let (lo, hi) = mesh.bounds().unwrap();
    assert!(lo.y.abs() < 1e-6, "base at y = {}", lo.y);
    assert!((hi.y - KNOB_TOP_Y).abs() < 1e-5, "top at y = {}", hi.y);
    let width = hi.x - lo.x;
    assert!((5.5..6.6).contains(&width), "width {width}");
    assert!((lo.z + 2.0).abs() < 0.05 && (hi.z - 2.0).abs() < 0.05, "depth {lo} {hi}");
}

#[test]
fn the_teapot_is_wound_outwards_consistently() {
    let mesh = teapot(12).unwrap();
    assert_no_zero_area(&mesh, "teapot");
    assert!(signed_volume(&mesh) > 0.0, "teapot volume {}", signed_volume(&mesh));
    // Consistent winding: no edge is used twice in the same direction.
    for (&(a, b), &count) in &directed_edges(&mesh) {
        assert_eq!(count, 1, "teapot edge {a}→{b} used {count} times in the same direction");
    }
    // Body points face away from the axis; the lid faces up, the bottom down.
    for t in 0..mesh.triangles.len() {
        let c = centroid(&mesh, t);
        let n = face_normal(&mesh, t);
        if c.y < 1e-3 {
            assert!(n.y < -0.99, "bottom triangle {t} faces {n}");
        }
        if c.y > KNOB_TOP_Y - 0.01 {
            assert!(n.y > 0.95, "knob top triangle {t} faces {n}");
        }
    }
}

#[test]
fn teapot_normals_are_finite_unit_and_agree_with_the_winding() {
    for mode in [NormalMode::Exact, NormalMode::Average, NormalMode::Angle, NormalMode::Flat] {
        for crease in [None, Some(40.0)] {
            let mesh = build_shape(&Shape::Teapot { segments: 8 }, mode, crease).unwrap();
            assert_normals_sane(&mesh, &format!("teapot {mode:?} {crease:?}"));
        }
    }
}

#[test]
fn teapot_patch_seams_share_one_normal() {
    let mesh = teapot(12).unwrap();
    let (welded, groups) = weld_positions(&mesh.positions);
    let mut first: Vec<Option<Vec3>> = vec![None; groups];
    let mut seams = 0;
    for (v, &g) in welded.iter().enumerate() {
        let n = mesh.normals[v];
        match first[g as usize] {
            None => first[g as usize] = Some(n),
            Some(m) => {
                seams += 1;
                let angle = m.cross(n).length().atan2(m.dot(n)).to_degrees();
                assert!(!(1e-3..=30.0).contains(&angle), "seam vertex {v}: twins differ by {angle}°");
            }
        }
    }
    assert!(seams > 100, "only {seams} seam vertices welded");
}

#[test]
fn bezier_shape_reads_a_file_as_written() {
    let shape = Shape::Bezier { file: data_path("teapot/teapot"), segments: 8 };
    let mesh = build_shape(&shape, NormalMode::Exact, None).unwrap();
    let (lo, hi) = mesh.bounds().unwrap();
    assert!(lo.z.abs() < 1e-6 && (hi.z - 3.15).abs() < 1e-5, "z-up as written: {lo} {hi}");
    assert_normals_sane(&mesh, "bezier teapot");
}

/// 16 `.bpt` point lines of a flat patch.
fn bpt_points() -> String {
    (0..16).map(|k| format!("{} {} 0\n", k / 4, k % 4)).collect()
}

/// The 16 Newell point lines and their count.
fn newell_points() -> String {
    let points: String = (0..16).map(|k| format!("{},{},0\n", k / 4, k % 4)).collect();
    format!("16\n{points}")
}

fn indices(last: &str) -> String {
    let first: Vec<String> = (1..16).map(|i| i.to_string()).collect();
    format!("{},{last}\n", first.join(","))
}

#[test]
fn good_patch_text_parses_in_both_formats() {
    let path = Path::new("inline");
    let bpt = format!("# comment\n1\n3 3\n{}", bpt_points());
    let newell = format!("1\n{}{}", indices("16"), newell_points());
    let a = parse_patches(&bpt, path).unwrap();
    let b = parse_patches(&newell, path).unwrap();
    assert_eq!(a, b);
    assert_eq!(a[0].points[5], Vec3::new(1.0, 1.0, 0.0));
}

/// Bad patch texts and the message each must give.
fn bad_patch_cases() -> Vec<(String, &'static str)> {
    let pts = bpt_points();
    vec![
        (String::new(), "file is empty"),
        ("   \n".into(), "line 2: unexpected end"),
        ("abc\n".into(), "line 1: expected the patch count"),
        ("0\n".into(), "line 1: patch count 0"),
        ("1\n".into(), "line 2: unexpected end"),
        (format!("2\n3 3\n{pts}"), "line 19: unexpected end"),
        (format!("1\n2 3\n{pts}"), "line 2: patch 1 has degree 2 3"),
        (format!("1\nthree three\n{pts}"), "line 2: expected the degree line"),
        (format!("1\n3 3\n{}nan 0 0\n", &pts[..pts.len() - 6]), "line 18: coordinate 'nan' is not a finite"),
        (format!("1\n3 3\n1 x 0\n{pts}"), "line 3: 'x' is not a number"),
        (format!("1\n3 3\n1 0\n{pts}"), "line 3: expected 3 coordinates"),
        (format!("1\n3 3\n{pts}extra\n"), "line 19: unexpected content"),
        (format!("1\n{}{}", indices("17"), newell_points()), "line 2: point index 17 is out of range"),
        (format!("1\n{}{}", indices("0"), newell_points()), "line 2: point index 0 is out of range"),
        (format!("1\n{}{}", indices("-3"), newell_points()), "line 2: '-3' is not a point index"),
        (format!("1\n1,2,3\n{}", newell_points()), "line 2: patch 1 has 3 indices"),
        (format!("1\n{}16\n0,0,0\n", indices("16")), "line 5: unexpected end"),
        (format!("1\n{}16\n0,inf,0\n", indices("16")), "line 4: coordinate 'inf' is not a finite"),
        (format!("1\n{}sixteen\n", indices("16")), "line 3: expected the point count"),
    ]
}

#[test]
fn bad_patch_files_name_the_line() {
    let cases = bad_patch_cases();
    let dir = tempfile::tempdir().unwrap();
    for (k, (text, expected)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("case{k}.bpt"));
        std::fs::write(&path, text).unwrap();
        let message = read_patches(&path).expect_err(expected).to_string();
        assert!(message.contains(expected), "case {k}: '{message}' lacks '{expected}'");
        assert!(message.contains(&format!("case{k}.bpt")) && !message.contains('\n'), "{message}");
    }
}

#[test]
fn missing_and_binary_patch_files_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nope.bpt");
    assert!(read_patches(&missing).unwrap_err().to_string().contains("nope.bpt"));
    let binary = dir.path().join("binary.bpt");
    std::fs::write(&binary, [0xff, 0xfe, 0x00, 0x80]).unwrap();
    assert!(read_patches(&binary).unwrap_err().to_string().contains("UTF-8"));
    let shape = Shape::Bezier { file: missing, segments: 8 };
    assert!(build_shape(&shape, NormalMode::Average, None).is_err());
}

#[test]
fn a_patch_file_too_big_to_tessellate_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("many.bpt");
    let patch = format!("3 3\n{}", bpt_points());
    std::fs::write(&path, format!("300\n{}", patch.repeat(300))).unwrap();
    assert_eq!(read_patches(&path).unwrap().len(), 300);
    let shape = Shape::Bezier { file: path, segments: 256 };
    let message = build_shape(&shape, NormalMode::Average, None).unwrap_err().to_string();
    assert!(message.contains("many.bpt") && message.contains("triangles"), "{message}");
}
