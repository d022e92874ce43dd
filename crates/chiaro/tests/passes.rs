//! Render passes against what the geometry says: depth of planes and of a
//! sphere, object and triangle ids where their projections lie, normals
//! towards the eye, alpha = coverage at an MSAA edge, the RGBA colour that
//! the 8-bit image encodes, and the same bits for any number of threads.

mod common;

use chiaro::output::encode_linear;
use chiaro::scene::Scene;
use chiaro::Renderer;
use chiaro::RgbImage;
use chiaro::{PassSet, Passes, PixelId};
use common::image::differing_channels;
use common::snippets::{ortho_from_y, ortho_from_z, AMBIENT};
use common::{demo, pool, scene};

fn passes(scene: &Scene, set: PassSet) -> (RgbImage, Passes) {
    let (image, passes, _) = Renderer::new(scene).expect("scene loads").render_with_passes(set).expect("renders");
    (image, passes)
}

/// A 1×1 plane at height y = 1.25 seen from straight above at y = 10 with
/// an orthographic camera 2 units high: it fills the middle 32×32 pixels
/// of the 64×64 image, and x grows to the right, z downwards.
fn plane_from_above() -> String {
    format!(
        r#"
    [image]
    width = 64
    height = 64
    {camera}{AMBIENT}
    [[objects]]
    shape = "plane"
    size = [1, 1]
    position = [0, 1.25, 0]
"#,
        camera = ortho_from_y(2.0)
    )
}

#[test]
fn an_orthographic_plane_has_its_distance_as_depth_and_inf_outside() {
    let (_, p) = passes(&scene(&plane_from_above(), &[]), PassSet { depth: true, ..PassSet::NONE });
    let depth = p.depth.expect("depth pass");
    assert_eq!(depth.len(), 64 * 64);
    let mut covered = 0;
    for y in 0..64 {
        for x in 0..64 {
            let d = depth[y * 64 + x];
            if (16..48).contains(&x) && (16..48).contains(&y) {
                assert!((d - 8.75).abs() <= 8.75 * 1e-4, "pixel ({x}, {y}): depth {d}, not 8.75");
                covered += 1;
            } else {
                assert_eq!(d, f32::INFINITY, "pixel ({x}, {y}) shows no surface, yet depth {d}");
            }
        }
    }
    assert_eq!(covered, 32 * 32);
}

/// The plane's two triangles, [0, 1, 2] and [0, 2, 3], meet on the diagonal
/// x = −z: triangle 0 holds the corner (+x, +z), that is pixel x + y > 63.
#[test]
fn triangle_ids_are_the_mesh_triangles_either_side_of_the_diagonal() {
    let (_, p) = passes(&scene(&plane_from_above(), &[]), PassSet { ids: true, ..PassSet::NONE });
    let ids = p.ids.expect("id pass");
    let (mut zero, mut one) = (0, 0);
    for y in 16..48usize {
        for x in 16..48usize {
            let id = ids[y * 64 + x];
            assert_eq!(id.object, 0, "pixel ({x}, {y})");
            if x + y > 63 {
                assert_eq!(id.triangle, 0, "pixel ({x}, {y}) lies on triangle 0");
                zero += 1;
            } else if x + y < 63 {
                assert_eq!(id.triangle, 1, "pixel ({x}, {y}) lies on triangle 1");
                one += 1;
            }
        }
    }
    assert!(zero > 400 && one > 400);
    assert_eq!(ids[0], PixelId::NONE);
}

/// Seen in perspective, a plane facing the camera has one depth at every
/// pixel: depth is view-space z, not the length of the ray.
#[test]
fn perspective_depth_is_view_space_z() {
    let toml = r#"
        [image]
        width = 48
        height = 32
        [camera]
        eye = [0, 0, 6]
        target = [0, 0, 0]
        fov = 60
        [[lights]]
        type = "ambient"
        [[objects]]
        shape = "plane"
        size = [100, 100]
        rotation = [90, 0, 0]
    "#;
    let (_, p) = passes(&scene(toml, &[]), PassSet { depth: true, ..PassSet::NONE });
    for (i, &d) in p.depth.expect("depth").iter().enumerate() {
        assert!((d - 6.0).abs() <= 6.0 * 1e-4, "pixel {i}: depth {d}, not 6");
    }
}

const SPHERE: &str = r#"
    [image]
    width = 65
    height = 65
    [camera]
    eye = [0.5, -0.25, 5.5]
    target = [0.5, -0.25, 0]
    fov = 30
    [[lights]]
    type = "point"
    position = [3, 3, 5]
    [[objects]]
    shape = "sphere"
    radius = 1.5
    segments = 256
    position = [0.5, -0.25, 0]
"#;

/// The centre pixel of a sphere seen straight on: depth = distance − radius,
/// and the normal there is the unit vector towards the eye.
#[test]
fn a_spheres_centre_pixel_has_depth_distance_minus_radius_and_faces_the_eye() {
    for shading in ["flat", "gouraud", "phong"] {
        let s = scene(SPHERE, &[&format!("render.shading={shading}")]);
        let (_, p) = passes(&s, PassSet { depth: true, normal: true, ..PassSet::NONE });
        let centre = 32 * 65 + 32;
        let d = p.depth.expect("depth")[centre];
        assert!((d - 4.0).abs() <= 4.0 * 1e-4, "{shading}: centre depth {d}, not 5.5 − 1.5");
        let n = glam::Vec3::from(p.normal.expect("normal")[centre]);
        assert!((n.length() - 1.0).abs() < 1e-5, "{shading}: |n| = {}", n.length());
        // A facet of the 256-segment sphere is 1.4° wide: its normal is within that of the eye's direction.
        let cos = if shading == "flat" { 0.9997 } else { 0.99999 };
        assert!(n.z > cos, "{shading}: the centre normal {n} does not point to the eye");
    }
}

#[test]
fn normals_are_unit_on_the_surface_and_zero_where_empty() {
    let (_, p) = passes(&scene(SPHERE, &[]), PassSet { normal: true, ids: true, ..PassSet::NONE });
    let (normals, ids) = (p.normal.expect("normal"), p.ids.expect("ids"));
    for (n, id) in normals.iter().zip(&ids) {
        let n = glam::Vec3::from(*n);
        if *id == PixelId::NONE {
            assert_eq!(n, glam::Vec3::ZERO);
        } else {
            assert!((n.length() - 1.0).abs() < 1e-5, "|n| = {}", n.length());
            assert!(n.z > 0.0, "a visible normal {n} faces away from the eye");
        }
    }
    assert_eq!(ids[0], PixelId::NONE);
}

/// Three unit boxes, objects 0, 1, 2 at x = 2, −2, 0, seen front on by an
/// orthographic camera 3 units high (20 pixels per unit, x = 0 at pixel 60).
#[test]
fn object_ids_are_where_each_objects_projected_box_is() {
    let toml = &format!(
        r#"
        [image]
        width = 120
        height = 60
        {camera}
        [[lights]]
        type = "ambient"
        [[objects]]
        shape = "box"
        position = [2, 0, 0]
        [[objects]]
        shape = "box"
        position = [-2, 0, 0]
        [[objects]]
        shape = "sphere"
        radius = 0.5
        position = [0, 0, 0]
    "#,
        camera = ortho_from_z(3.0)
    );
    let (_, p) = passes(&scene(toml, &[]), PassSet { ids: true, ..PassSet::NONE });
    let ids = p.ids.expect("id pass");
    let centres = [2.0f32, -2.0, 0.0];
    let mut seen = [0; 3];
    for py in 0..60 {
        for px in 0..120 {
            let (x, y) = ((px as f32 + 0.5 - 60.0) / 20.0, (30.0 - (py as f32 + 0.5)) / 20.0);
            let inside = |c: f32, margin: f32| (x - c).abs() < 0.5 - margin && y.abs() < 0.5 - margin;
            let id = ids[py * 120 + px];
            match centres.iter().position(|&c| inside(c, 0.06)) {
                // The sphere fills only the disc inside its box.
                Some(2) if (x * x + y * y).sqrt() > 0.44 => {}
                Some(i) => {
                    assert_eq!(id.object, i as u32, "pixel ({px}, {py})");
                    seen[i] += 1;
                }
                None if centres.iter().all(|&c| !inside(c, -0.06)) => assert_eq!(id, PixelId::NONE, "pixel ({px}, {py})"),
                None => {}
            }
        }
    }
    assert!(seen.iter().all(|&n| n > 200), "pixels seen per object: {seen:?}");
    // A box's front face (+z) is two of its twelve triangles.
    let front: Vec<u32> = [(100, 30), (20, 30)].iter().map(|&(x, y)| ids[y * 120 + x].triangle).collect();
    assert!(front.iter().all(|&t| t < 12), "{front:?}");
}

/// A square turned by 17° at 4 samples per pixel: alpha is the covered
/// fraction of each pixel's samples, so edges ramp through quarters and the
/// mean is the covered area (a quarter of the image).
#[test]
fn alpha_is_the_coverage_of_the_samples() {
    let toml = &format!(
        r#"
        [image]
        width = 64
        height = 64
        samples = 4
        {camera}
        [[lights]]
        type = "ambient"
        [[objects]]
        shape = "box"
        size = [1, 1, 1]
        rotation = [0, 0, 17]
    "#,
        camera = ortho_from_z(2.0)
    );
    let (_, p) = passes(&scene(toml, &[]), PassSet { rgba: true, ..PassSet::NONE });
    let alpha: Vec<f32> = p.rgba.expect("rgba").iter().map(|c| c[3]).collect();
    for &a in &alpha {
        assert!([0.0, 0.25, 0.5, 0.75, 1.0].contains(&a), "alpha {a} is not a number of samples out of 4");
    }
    // At 17° the rotated-grid pattern's samples pair up across the edges, so
    // a half-covered pixel is rare (4 of 100 edge pixels), quarters common.
    let count = |q: f32| alpha.iter().filter(|&&a| a == q).count();
    assert!(count(0.25) >= 20 && count(0.5) >= 1 && count(0.75) >= 20, "{:?}", [0.25, 0.5, 0.75].map(count));
    let mean = alpha.iter().sum::<f32>() / alpha.len() as f32;
    assert!((mean - 0.25).abs() < 0.004, "mean alpha {mean}");
}

/// The RGBA pass's colour is what the image encodes, with edges drawn over
/// it too, for linear and sRGB output; passes leave the image as it was.
#[test]
fn rgba_encodes_to_the_image_bytes() {
    for overrides in [vec!["image.samples=1", "image.output=\"linear\""], vec!["image.output=\"srgb\"", "render.edges=\"feature\""]] {
        let s = demo(&[&["image.width=160", "image.height=100"][..], &overrides[..]].concat());
        let renderer = Renderer::new(&s).expect("loads");
        let (image, p, _) = renderer.render_with_passes(PassSet::ALL).expect("renders");
        assert_eq!(image, renderer.render().expect("renders").0, "{overrides:?}: passes changed the image");
        let linear: Vec<f32> = p.rgba.expect("rgba").iter().flat_map(|c| [c[0], c[1], c[2]]).collect();
        let bytes = encode_linear(&linear, s.image.output);
        let differing = differing_channels(&bytes, &image.pixels, 0);
        assert_eq!(differing, 0, "{overrides:?}: encode(rgba) differs from the image in {differing} bytes");
    }
}

/// A transparent pane in front of a box: the pane is the nearest surface,
/// so the passes show it, and it counts as covering.
#[test]
fn a_transparent_surface_in_front_is_the_one_the_passes_show() {
    let toml = &format!(
        r#"
        [image]
        width = 32
        height = 32
        {camera}
        [[lights]]
        type = "ambient"
        [materials.glass]
        opacity = 0.4
        [[objects]]
        shape = "box"
        [[objects]]
        shape = "plane"
        size = [3, 3]
        rotation = [90, 0, 0]
        position = [0, 0, 2]
        material = "glass"
    "#,
        camera = ortho_from_z(4.0)
    );
    let (_, p) = passes(&scene(toml, &[]), PassSet::ALL);
    let centre = 16 * 32 + 16;
    assert_eq!(p.ids.as_ref().expect("ids")[centre].object, 1, "the pane is in front of the box");
    assert!((p.depth.as_ref().expect("depth")[centre] - 8.0).abs() < 8.0 * 1e-4);
    assert_eq!(p.rgba.as_ref().expect("rgba")[centre][3], 1.0);
    assert_eq!(p.ids.expect("ids")[0], PixelId::NONE);
}

#[test]
fn no_pass_asked_gives_none() {
    let s = demo(&["image.width=80", "image.height=50"]);
    let (_, p) = passes(&s, PassSet::NONE);
    assert_eq!((p.rgba, p.depth, p.ids, p.normal), (None, None, None, None));
}

#[test]
fn pass_names_parse_and_a_bad_one_lists_the_valid_ones() {
    assert_eq!(PassSet::parse("depth,id,normal,rgba").expect("valid"), PassSet::ALL);
    assert_eq!(PassSet::parse("depth").expect("valid"), PassSet { depth: true, ..PassSet::NONE });
    let e = PassSet::parse("depth,albedo").expect_err("albedo is no pass").to_string();
    assert!(e.contains("albedo") && e.contains("rgba, depth, id, normal") && !e.contains('\n'), "{e}");
}

/// Every pass as bits, for comparing exactly.
fn bits(p: &Passes) -> Vec<u32> {
    let mut out = Vec::new();
    out.extend(p.rgba.iter().flatten().flatten().map(|v| v.to_bits()));
    out.extend(p.depth.iter().flatten().map(|v| v.to_bits()));
    out.extend(p.ids.iter().flatten().flat_map(|id| [id.object, id.triangle]));
    out.extend(p.normal.iter().flatten().flatten().map(|v| v.to_bits()));
    out
}

#[test]
fn one_thread_equals_two_threads_bitwise_for_every_pass() {
    for samples in ["1", "4", "16"] {
        let s = demo(&[&format!("image.samples={samples}"), "image.width=200", "image.height=130"]);
        let renderer = Renderer::new(&s).expect("loads");
        let run = |threads: usize| pool(threads).install(|| renderer.render_with_passes(PassSet::ALL)).expect("renders");
        let ((a, pa, _), (b, pb, _)) = (run(1), run(2));
        assert_eq!(a, b, "{samples} samples: images differ");
        assert_eq!(bits(&pa), bits(&pb), "{samples} samples: passes differ between 1 and 2 threads");
        assert!(pa.ids.as_ref().expect("ids").iter().any(|id| *id != PixelId::NONE));
    }
}

/// An object index the 16-bit id image cannot hold is a one-line error, and
/// the pass files encoded before it are not left behind.
#[test]
fn an_object_index_beyond_16_bits_is_an_error_and_leaves_no_file() {
    let dir = tempfile::tempdir().expect("scratch");
    let p = Passes {
        width: 2,
        height: 1,
        rgba: Some(vec![[0.0; 4]; 2]),
        ids: Some(vec![PixelId { object: 70_000, instance: 0, triangle: 3 }, PixelId::NONE]),
        ..Passes::default()
    };
    let e = chiaro::output::write_passes(&p, &dir.path().join("out.png")).expect_err("70000 does not fit").to_string();
    assert!(e.contains("70000") && e.contains("out.id.png") && !e.contains('\n'), "{e}");
    assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 0);
    let ok = Passes { ids: Some(vec![PixelId { object: 65_534, instance: 0, triangle: 3 }, PixelId::NONE]), ..p };
    let written = chiaro::output::write_passes(&ok, &dir.path().join("out.png")).expect("65534 fits");
    assert_eq!(written.len(), 3);
}

/// Hiding an object keeps the others' ids: ids name objects, not draws.
#[test]
fn ids_name_scene_objects_also_when_one_before_them_is_hidden() {
    let s = demo(&["image.width=160", "image.height=90"]);
    let mut renderer = Renderer::new(&s).expect("loads");
    let ids_of = |r: &Renderer| r.render_with_passes(PassSet { ids: true, ..PassSet::NONE }).expect("renders").1.ids.expect("ids");
    let before = ids_of(&renderer);
    renderer.set_object_visible(0, false).expect("object 0 exists");
    let after = ids_of(&renderer);
    assert!(after.iter().all(|id| id.object != 0), "the hidden floor is not seen");
    let kept = before.iter().zip(&after).filter(|(b, a)| b.object != 0 && b.object != u32::MAX && b == a).count();
    let others = before.iter().filter(|b| b.object != 0 && b.object != u32::MAX).count();
    assert!(others > 0 && kept == others, "{kept} of {others} pixels of other objects keep their ids");
}
