//! Texture mapping in rendered images: a checker on a plane against its
//! analytic pattern (orthographic) and a closed-form ray–plane reference
//! (perspective), filtering of a floor receding to the horizon against a
//! supersampled reference, alpha cut-outs, textured models, and bad input.
//! Lighting is ambient only (Ia = 1, Ka = 1, output linear), so a pixel is T.

mod common;

use chiaro::Renderer;
use chiaro::RgbImage;
use common::snippets::{ortho_from_y, AMBIENT};
use common::{pixel, render, scene_path, Scratch};
use glam::{Vec2, Vec3};

/// A 4 × 4 plane (u = 0.5 + x/4, v = 0.5 − z/4) with a black-and-white
/// checker of `scale` pairs per unit of uv, filtered by `filter`, seen by
/// `camera` (a `[camera]` table).
fn checker_scene(camera: &str, width: u32, height: u32, samples: u32, scale: f32, filter: &str) -> String {
    format!(
        r#"
[image]
width = {width}
height = {height}
samples = {samples}
background = [0.5, 0, 0]
{camera}
{AMBIENT}[materials.c]
texture = {{ pattern = "checker", scale = {scale}, colors = [[1, 1, 1], [0, 0, 0]] }}
filter = "{filter}"
ka = 1
kd = 0
ks = 0
[[objects]]
shape = "plane"
size = [4, 4]
material = "c"
"#
    )
}

/// The checker's colour at uv: colors[(⌊2su⌋ + ⌊2sv⌋) mod 2], white first.
fn checker(uv: Vec2, scale: f32) -> f32 {
    let (a, b) = ((2.0 * scale * uv.x).floor() as i64, (2.0 * scale * uv.y).floor() as i64);
    if (a + b).rem_euclid(2) == 0 {
        1.0
    } else {
        0.0
    }
}

/// The plane's uv at a floor point.
fn plane_uv(p: Vec3) -> Vec2 {
    Vec2::new(0.5 + p.x / 4.0, 0.5 - p.z / 4.0)
}

#[test]
fn a_checker_on_an_orthographic_plane_matches_the_pattern() {
    let camera = ortho_from_y(4.0);
    let size = 256;
    for filter in ["nearest", "bilinear", "trilinear"] {
        let img = render(&checker_scene(&camera, size, size, 1, 2.0, filter), &[]);
        let floor_at = |x: f32, y: f32| Vec3::new(x / size as f32 * 4.0 - 2.0, 0.0, y / size as f32 * 4.0 - 2.0);
        let mut checked = 0;
        for y in 0..size {
            for x in 0..size {
                // Pixels whose neighbourhood lies in one square must be exactly its colour.
                let corners = [(-1.0, -1.0), (2.0, -1.0), (-1.0, 2.0), (2.0, 2.0)]
                    .map(|(dx, dy)| checker(plane_uv(floor_at(x as f32 + dx, y as f32 + dy)), 2.0));
                if corners.iter().all(|&c| c == corners[0]) {
                    assert_eq!(pixel(&img, x, y).x, corners[0], "{filter}: pixel ({x}, {y})");
                    checked += 1;
                }
            }
        }
        assert!(checked > size * size * 8 / 10, "{filter}: only {checked} interior pixels");
    }
}

#[test]
fn a_checker_in_perspective_matches_a_ray_plane_reference() {
    let (eye, target, fov) = (Vec3::new(0.0, 2.0, 3.0), Vec3::new(0.0, 0.0, 0.0), 50.0f32);
    let camera = format!("[camera]\neye = [{}, {}, {}]\ntarget = [0, 0, 0]\nfov = {fov}", eye.x, eye.y, eye.z);
    let size = 256;
    let img = render(&checker_scene(&camera, size, size, 1, 2.0, "trilinear"), &[]);
    let forward = (target - eye).normalize();
    let right = forward.cross(Vec3::Y).normalize();
    let up = right.cross(forward);
    let t = (0.5 * fov.to_radians()).tan();
    // The floor point seen through image position (x, y), if the ray meets the plane.
    let hit = |x: f32, y: f32| -> Option<Vec3> {
        let (nx, ny) = (2.0 * x / size as f32 - 1.0, 1.0 - 2.0 * y / size as f32);
        let dir = forward + right * (nx * t) + up * (ny * t);
        let s = -eye.y / dir.y;
        let p = eye + dir * s;
        (s > 0.0 && p.x.abs() < 2.0 && p.z.abs() < 2.0).then_some(p)
    };
    let (mut checked, mut wrong) = (0, 0);
    for y in 0..size {
        for x in 0..size {
            let corners = [(-1.0, -1.0), (2.0, -1.0), (-1.0, 2.0), (2.0, 2.0)].map(|(dx, dy)| hit(x as f32 + dx, y as f32 + dy));
            let Some(colors) = corners.iter().map(|p| p.map(|p| checker(plane_uv(p), 2.0))).collect::<Option<Vec<_>>>() else {
                continue;
            };
            if colors.iter().all(|&c| c == colors[0]) {
                checked += 1;
                if (pixel(&img, x, y).x - colors[0]).abs() > 1.5 / 255.0 {
                    wrong += 1;
                }
            }
        }
    }
    assert!(checked > 20_000, "only {checked} pixels away from checker edges");
    assert_eq!(wrong, 0, "{wrong} of {checked} pixels away from checker edges differ from the ray-plane reference");
}

/// Mean absolute difference of two images of the same size, per channel value.
fn mean_difference(a: &RgbImage, b: &RgbImage) -> f64 {
    a.pixels.iter().zip(&b.pixels).map(|(&x, &y)| (x as f64 - y as f64).abs()).sum::<f64>() / (a.pixels.len() as f64 * 255.0)
}

/// `img` averaged over `k` × `k` blocks.
fn downsample(img: &RgbImage, k: u32) -> RgbImage {
    let (w, h) = (img.width / k, img.height / k);
    let mut pixels = Vec::with_capacity((w * h * 3) as usize);
    for y in 0..h {
        for x in 0..w {
            for c in 0..3 {
                let mut sum = 0u32;
                for j in 0..k {
                    for i in 0..k {
                        sum += img.pixels[(((y * k + j) * img.width + x * k + i) * 3 + c) as usize] as u32;
                    }
                }
                pixels.push(((sum as f32 / (k * k) as f32) + 0.5) as u8);
            }
        }
    }
    RgbImage { width: w, height: h, pixels }
}

#[test]
fn trilinear_filtering_of_a_receding_floor_is_close_to_a_supersampled_reference() {
    // A floor 4 × 4 with 64 squares a side, seen at a grazing angle.
    let camera = "[camera]\neye = [0, 0.25, 2.1]\ntarget = [0, 0, -2]\nfov = 40";
    let (w, h) = (160, 120);
    // 64 samples per pixel: 16 per pixel at twice the size, then 2 × 2 averaged, of the unfiltered texture.
    let reference = downsample(&render(&checker_scene(camera, 2 * w, 2 * h, 16, 16.0, "nearest"), &[]), 2);
    let nearest = render(&checker_scene(camera, w, h, 1, 16.0, "nearest"), &[]);
    let trilinear = render(&checker_scene(camera, w, h, 1, 16.0, "trilinear"), &[]);
    let (e_nearest, e_trilinear) = (mean_difference(&nearest, &reference), mean_difference(&trilinear, &reference));
    assert!(e_trilinear < 0.5 * e_nearest, "trilinear error {e_trilinear} is not far below nearest's {e_nearest}");
}

#[test]
fn alpha_below_the_cutoff_cuts_the_surface_away() {
    // A 2 × 1 texture: left texel opaque white, right texel transparent.
    let dir = Scratch::new();
    let file = dir.path("half.png");
    image::RgbaImage::from_raw(2, 1, vec![255, 255, 255, 255, 255, 255, 255, 0]).expect("image").save(&file).expect("png");
    let scene = format!(
        r#"
[image]
width = 64
height = 64
background = [0, 0, 1]
{}{AMBIENT}[materials.m]
texture = "{}"
filter = "nearest"
alpha_cutoff = 0.5
ka = 1
kd = 0
ks = 0
[[objects]]
shape = "plane"
size = [4, 4]
material = "m"
"#,
        ortho_from_y(4.0),
        scene_path(&file)
    );
    let img = render(&scene, &[]);
    assert_eq!(pixel(&img, 16, 32), Vec3::ONE, "the opaque half is drawn");
    assert_eq!(pixel(&img, 48, 32), Vec3::new(0.0, 0.0, 1.0), "the cut-out half shows the background");
}

#[test]
fn textured_models_render_their_textures() {
    // BoxTextured (glTF, embedded PNG) fills the view with its texture's colours, not one grey.
    let scene = r#"
[image]
width = 96
height = 96
[camera]
eye = [1.5, 1.2, 2.0]
target = [0, 0, 0]
fit = true
[[lights]]
type = "ambient"
intensity = [1, 1, 1]
[[objects]]
shape = "mesh"
file = "models/gltf/BoxTextured/BoxTextured.glb"
"#;
    let img = render(scene, &[]);
    let mut colours: Vec<[u8; 3]> = img.pixels.chunks(3).map(|p| [p[0] & 0xf0, p[1] & 0xf0, p[2] & 0xf0]).collect();
    colours.sort();
    colours.dedup();
    assert!(colours.len() > 8, "BoxTextured shows {} colours", colours.len());
}

#[test]
fn a_missing_or_corrupt_scene_texture_is_a_one_line_error() {
    let dir = Scratch::new();
    dir.write("bad.png", b"\x89PNG\r\n\x1a\nnot really");
    for name in ["missing.png", "bad.png"] {
        let file = dir.path(name);
        let scene = format!("[materials.m]\ntexture = \"{}\"\n[[objects]]\nshape = \"sphere\"\nmaterial = \"m\"\n", scene_path(&file));
        let parsed = common::scene(&scene, &[]);
        let err = Renderer::new(&parsed).err().expect("a bad texture fails").to_string();
        assert!(err.contains(name) && !err.contains('\n'), "error: {err}");
    }
}

#[test]
fn blended_texture_alpha_multiplies_opacity() {
    // A texture of alpha 0.5 on a plane of K = 0.8 over a blue background:
    // eq. 12 with K = 0.4.
    let dir = Scratch::new();
    let file = dir.path("half.png");
    image::RgbaImage::from_raw(1, 1, vec![255, 255, 255, 128]).expect("image").save(&file).expect("png");
    let scene = format!(
        "[image]\nwidth = 16\nheight = 16\nbackground = [0, 0, 1]\n{}{AMBIENT}\
         [materials.m]\ntexture = \"{}\"\nopacity = 0.8\nka = 1\nkd = 0\nks = 0\n[[objects]]\nshape = \"plane\"\nsize = [4, 4]\nmaterial = \"m\"\n",
        ortho_from_y(2.0),
        scene_path(&file)
    );
    let k = 0.8 * 128.0 / 255.0;
    let want = Vec3::new(k, k, k + (1.0 - k));
    let got = pixel(&render(&scene, &[]), 8, 8);
    assert!((got - want).abs().max_element() <= 1.0 / 255.0, "got {got}, expected {want}");
}
