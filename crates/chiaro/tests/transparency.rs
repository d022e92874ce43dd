//! Transparency: eq. 12, I = K·I_front + (1 − K)·I_back, through every
//! layer in depth order, whatever the order of objects and triangles; the
//! screen-door stipple covers a fraction K; x-ray makes hidden parts show.
//! Lighting is ambient only (Ia = 1, Ka = 1), so a surface's intensity is C.

mod common;

use common::snippets::{flat_material, ortho_from_y, AMBIENT, NEAR_FAR};
use common::{data, pixel, render, scene_path, Scratch};
use glam::Vec3;

/// Planes seen straight down by an orthographic camera over a background.
fn scene(background: Vec3, render_keys: &str, objects: &str) -> String {
    format!(
        r#"
[image]
width = 64
height = 64
background = [{}, {}, {}]
{camera}{NEAR_FAR}[render]
{render_keys}
{AMBIENT}{objects}
"#,
        background.x,
        background.y,
        background.z,
        camera = ortho_from_y(2.0)
    )
}

/// A plane 4 × 4 at height `y` (tilted by `rx` degrees about x) of colour
/// `c` and opacity `k`, with its own material.
fn plane(name: &str, y: f32, rx: f32, c: Vec3, k: f32) -> String {
    flat_material(name, c.to_array(), k)
        + &format!(
            "[[objects]]\nshape = \"plane\"\nsize = [4, 4]\nposition = [0, {y}, 0]\nrotation = [{rx}, 0, 0]\nmaterial = \"{name}\"\n"
        )
}

fn over(front: (Vec3, f32), back: Vec3) -> Vec3 {
    front.1 * front.0 + (1.0 - front.1) * back
}

fn assert_close(got: Vec3, want: Vec3, what: &str) {
    assert!((got - want).abs().max_element() <= 1.0 / 255.0, "{what}: got {got}, expected {want}");
}

#[test]
fn two_planes_give_eq_12() {
    let b = Vec3::new(0.1, 0.2, 0.3);
    let (front, back) = ((Vec3::new(0.9, 0.2, 0.1), 0.6), (Vec3::new(0.1, 0.8, 0.3), 0.5));
    let objects = plane("front", 1.0, 0.0, front.0, front.1) + &plane("back", 0.0, 0.0, back.0, back.1);
    let img = render(&scene(b, "", &objects), &[]);
    assert_close(pixel(&img, 32, 32), over(front, over(back, b)), "two planes");
}

#[test]
fn three_layers_composite_in_depth_order_whatever_the_object_order() {
    let b = Vec3::ZERO;
    let layers = [(Vec3::new(1.0, 0.0, 0.0), 0.5), (Vec3::new(0.0, 1.0, 0.0), 0.4), (Vec3::new(0.0, 0.0, 1.0), 0.7)];
    let want = over(layers[0], over(layers[1], over(layers[2], b)));
    let p = |i: usize| plane(&format!("m{i}"), 2.0 - i as f32, 0.0, layers[i].0, layers[i].1);
    let orders = [[0, 1, 2], [2, 1, 0], [1, 2, 0]];
    let images: Vec<_> = orders.iter().map(|o| render(&scene(b, "", &(p(o[0]) + &p(o[1]) + &p(o[2]))), &[])).collect();
    assert_close(pixel(&images[0], 32, 32), want, "three layers");
    for img in &images[1..] {
        assert_eq!(img.pixels, images[0].pixels, "the object order changed the image");
    }
}

#[test]
fn intersecting_planes_swap_order_along_their_intersection() {
    // A flat plane at y = 0 and one tilted 30° about x through the same
    // line z = 0: in the top half of the image (z < 0) the tilted one is in front.
    let b = Vec3::ZERO;
    let (flat, tilted) = ((Vec3::new(0.9, 0.1, 0.1), 0.5), (Vec3::new(0.1, 0.1, 0.9), 0.5));
    let objects = plane("flat", 0.0, 0.0, flat.0, flat.1) + &plane("tilted", 0.0, 30.0, tilted.0, tilted.1);
    let img = render(&scene(b, "", &objects), &[]);
    // Rx(30°) takes (0, 0, z) to height −z·sin 30°: above the flat plane where z < 0.
    let (top, bottom) = (tilted, flat);
    assert_close(pixel(&img, 32, 10), over(top, over(bottom, b)), "above the intersection");
    assert_close(pixel(&img, 32, 54), over(bottom, over(top, b)), "below the intersection");
}

#[test]
fn shuffling_the_triangles_of_a_transparent_mesh_changes_no_pixel() {
    let obj = std::fs::read_to_string(data().join("models/teapot/mcguire/teapot.obj")).expect("teapot");
    let (faces, rest): (Vec<&str>, Vec<&str>) = obj.lines().partition(|l| l.starts_with("f "));
    // A fixed permutation: a stride through the faces coprime with their count.
    let n = faces.len();
    let stride = (n / 3..).find(|s| gcd(*s, n) == 1).expect("a coprime stride");
    let shuffled: Vec<&str> = (0..n).map(|i| faces[i * stride % n]).collect();
    let dir = Scratch::new();
    let write = |name: &str, faces: &[&str]| {
        let text = rest.iter().chain(faces).copied().collect::<Vec<_>>().join("\n");
        dir.write(name, text);
    };
    write("a.obj", &faces);
    write("b.obj", &shuffled);
    let teapot = |file: &str| {
        format!(
            r#"
[image]
width = 160
height = 120
samples = 4
[camera]
eye = [0, 150, 300]
target = [0, 40, 0]
[[lights]]
type = "ambient"
[[lights]]
type = "point"
position = [200, 300, 200]
[materials.glass]
color = [0.3, 0.6, 0.9]
opacity = 0.4
[[objects]]
shape = "mesh"
file = "{}"
material = "glass"
"#,
            scene_path(&dir.path(file))
        )
    };
    let (a, b) = (render(&teapot("a.obj"), &[]), render(&teapot("b.obj"), &[]));
    assert_eq!(a.pixels, b.pixels, "shuffled triangles composite differently");
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

#[test]
fn screen_door_coverage_equals_k() {
    for k in [0.25, 0.3, 0.5, 0.7, 0.9] {
        let objects = plane("p", 0.0, 0.0, Vec3::ONE, k);
        let img = render(&scene(Vec3::ZERO, "transparency = \"screen-door\"", &objects), &[]);
        let mean = img.pixels.iter().step_by(3).map(|&v| v as f64).sum::<f64>() / (64.0 * 64.0 * 255.0);
        // Every 8 × 8 block holds each of the 64 thresholds once.
        let want = (k as f64 * 64.0).round() / 64.0;
        assert!((mean - want).abs() < 1e-9, "K = {k}: coverage {mean}, expected {want}");
    }
}

#[test]
fn xray_shows_what_an_opaque_object_hides() {
    let sphere = "[materials.s]\ncolor = [0.9, 0.9, 0.2]\nka = 1\nkd = 0\nks = 0\n\
                  [[objects]]\nshape = \"sphere\"\nradius = 0.5\nposition = [0, 1, 0]\nmaterial = \"s\"\n";
    let (s, p) = (Vec3::new(0.9, 0.9, 0.2), Vec3::new(0.2, 0.3, 0.9));
    let objects = plane("floor", 0.0, 0.0, p, 1.0) + sphere;
    let plain = render(&scene(Vec3::ZERO, "", &objects), &[]);
    assert_close(pixel(&plain, 32, 32), s, "without x-ray the sphere hides the floor");
    let xray = render(&scene(Vec3::ZERO, "xray = true\nxray_opacity = 0.3", &objects), &[]);
    // Through the sphere's front and back walls, then the floor, then the background.
    let want = over((s, 0.3), over((s, 0.3), over((p, 0.3), Vec3::ZERO)));
    assert_close(pixel(&xray, 32, 32), want, "x-ray");
}
