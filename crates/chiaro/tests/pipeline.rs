//! Whole-pipeline properties: the image does not depend on the number of
//! threads, triangles crossing the near plane render without holes, and
//! `fit` frames the scene.

mod common;

use common::image::{differing_channels, red_stats, rgb};
use common::snippets::{black_image, flat_material, ortho_from_z, AMBIENT};
use common::{demo, pool, red, render, render_scene};

#[test]
fn one_thread_equals_n_threads_bitwise() {
    for samples in ["1", "4", "16"] {
        let scene = demo(&[&format!("image.samples={samples}"), "image.width=320", "image.height=200"]);
        let one = pool(1).install(|| render_scene(&scene));
        for n in [2, 3, 8] {
            let many = pool(n).install(|| render_scene(&scene));
            let differing = differing_channels(&one.pixels, &many.pixels, 0);
            assert_eq!(differing, 0, "{samples} samples: 1 thread and {n} threads differ in {differing} bytes");
        }
    }
}

/// A floor that reaches far behind the eye and to the horizon: the camera
/// looks level, so every row below the horizon is floor and every row above
/// is sky, whatever crosses the near plane.
#[test]
fn triangles_crossing_the_near_plane_leave_no_holes() {
    let toml = &format!(
        r#"
        [image]
        width = 320
        height = 240
        background = [0, 0, 1]
        [camera]
        eye = [0.3, 1, 0.2]
        target = [0.3, 1, -10]
        fov = 60
        near = 0.05
        far = 5000
        {AMBIENT}{floor}
        [[objects]]
        shape = "plane"
        size = [4000, 4000]
        material = "floor"
    "#,
        floor = flat_material("floor", [1.0, 0.0, 0.0], 1.0)
    );
    for shading in ["flat", "gouraud", "phong"] {
        let img = render(toml, &[&format!("render.shading={shading}")]);
        let red = |x: u32, y: u32| {
            let [r, _, b] = rgb(&img, x, y);
            (r, b)
        };
        // The horizon is the middle row; the far edge of the floor lies less than a pixel below it.
        for y in 0..img.height {
            for x in 0..img.width {
                let expected = if y > img.height / 2 {
                    (255, 0)
                } else if y < img.height / 2 - 1 {
                    (0, 255)
                } else {
                    continue;
                };
                assert_eq!(red(x, y), expected, "{shading}: pixel ({x}, {y})");
            }
        }
    }
}

#[test]
fn fit_frames_every_object() {
    let toml = r#"
        [image]
        width = 200
        height = 100
        background = [0, 0, 0]
        [camera]
        eye = [10, 4, 30]
        target = [0, 0, 0]
        fit = true
        [[lights]]
        type = "ambient"
        intensity = [1, 1, 1]
        [materials.white]
        color = [1, 1, 1]
        ka = 1
        [[objects]]
        shape = "sphere"
        radius = 0.5
        position = [40, 3, -2]
        material = "white"
        [[objects]]
        shape = "box"
        size = [1, 2, 1]
        position = [35, 0, 1]
        material = "white"
    "#;
    let img = render(toml, &[]);
    let lit: Vec<(u32, u32)> =
        (0..img.height).flat_map(|y| (0..img.width).map(move |x| (x, y))).filter(|&(x, y)| red(&img, x, y) > 0).collect();
    assert!(!lit.is_empty(), "fit must bring the objects into view");
    let (x0, x1) = (lit.iter().map(|p| p.0).min().unwrap(), lit.iter().map(|p| p.0).max().unwrap());
    let (y0, y1) = (lit.iter().map(|p| p.1).min().unwrap(), lit.iter().map(|p| p.1).max().unwrap());
    assert!(x0 > 0 && y0 > 0 && x1 < img.width - 1 && y1 < img.height - 1, "objects touch the border: {x0}..{x1} x {y0}..{y1}");
    let (w, h) = (x1 - x0 + 1, y1 - y0 + 1);
    assert!(w as f32 > 0.6 * img.width as f32 || h as f32 > 0.6 * img.height as f32, "objects fill too little: {w}x{h}");
}

/// A white box edge at a slant on black: with one sample per pixel every
/// pixel is black or white (a staircase); with 4, 8 or 16 samples the edge
/// pixels take intermediate values, and the image's mean brightness matches
/// the covered area.
#[test]
fn multisampling_smooths_edges() {
    let toml = &format!(
        r#"
        {image}{camera}{AMBIENT}{white}
        [[objects]]
        shape = "box"
        size = [1, 1, 1]
        rotation = [0, 0, 17]
        material = "white"
    "#,
        camera = ortho_from_z(2.0),
        white = flat_material("white", [1.0, 1.0, 1.0], 1.0),
        image = black_image(64, 64)
    );
    // Pixels strictly between black and white, and the mean grey.
    let stats = |samples: u32| red_stats(&render(toml, &[&format!("image.samples={samples}")]), 1..255);
    // The unit square seen in a 2×2 view covers a quarter of the image.
    let (partial, mean) = stats(1);
    assert_eq!(partial, 0, "one sample per pixel gives only black and white");
    assert!((mean - 0.25).abs() < 0.01, "1 sample: covered fraction {mean}");
    for samples in [4, 8, 16] {
        let (partial, mean) = stats(samples);
        assert!(partial > 60, "{samples} samples: only {partial} edge pixels are blended");
        assert!((mean - 0.25).abs() < 0.004, "{samples} samples: covered fraction {mean}");
    }
}

/// Closed solids seen from outside skip their back faces; that must never
/// change what is seen: from inside a closed box its walls are still drawn.
#[test]
fn closed_solids_are_detected_and_still_seen_from_inside() {
    use chiaro::geometry::{solid, topology::Topology, TriMesh};
    use chiaro::scene::{NormalMode, Shape};
    use chiaro::shapes::build_shape;
    let is_closed_solid = |m: &TriMesh| solid::is_closed_solid(m, &Topology::new(m));
    let build = |s: Shape| build_shape(&s, NormalMode::Average, None).expect("shape builds");
    assert!(is_closed_solid(&build(Shape::Sphere { radius: 1.0, segments: 24 })));
    assert!(is_closed_solid(&build(Shape::Box { size: glam::Vec3::ONE })));
    assert!(!is_closed_solid(&build(Shape::Plane { size: glam::Vec2::ONE })));
    let open = build(Shape::Cylinder { radius: 1.0, height: 2.0, segments: 24, caps: false });
    assert!(!is_closed_solid(&open));
    let mut inside_out = build(Shape::Sphere { radius: 1.0, segments: 24 });
    inside_out.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    assert!(!is_closed_solid(&inside_out), "inward-facing faces are not a solid seen from outside");

    let toml = &format!(
        r#"
        [image]
        width = 32
        height = 32
        background = [0, 0, 1]
        [camera]
        eye = [0, 0, 0]
        target = [0, 0, -1]
        fov = 60
        {AMBIENT}{wall}
        [[objects]]
        shape = "box"
        size = [4, 4, 4]
        material = "wall"
    "#,
        wall = flat_material("wall", [1.0, 0.0, 0.0], 1.0)
    );
    let img = render(toml, &[]);
    assert!(img.pixels.chunks(3).all(|p| p == [255, 0, 0]), "every pixel sees a wall of the box around the eye");
}
