//! Defects found in review, each pinned by a test that failed before its fix:
//! anti-aliasing where transparency composited, flat shading of clipped
//! triangles, triangle ids of scenes with very many objects; and vertex
//! colours, which replace C of eq. 7.

mod common;

use chiaro::scene::{parse_scene, SceneFormat};
use common::image::{colours, count_pixels, differing_pixels, red_stats};
use common::snippets::{black_image, flat_material, ortho_from_y, ortho_from_z, AMBIENT, NEAR_FAR};
use common::{render, render_scene, scene_path, Scratch};

/// An orthographic view straight down −z of a 2 × 2 square, black
/// background, ambient light only (Ia = 1, Ka = 1: a surface shows C),
/// with `objects` (TOML) in it.
fn flat_view(objects: &str) -> String {
    format!("{}{}{NEAR_FAR}{AMBIENT}{objects}\n", black_image(64, 64), ortho_from_z(2.0))
}

/// How many pixels have a red channel in 2..126, strictly between the black
/// and the ½ of a staircase, and the mean red in [0, 1].
fn red_stats_of(toml: &str, samples: u32) -> (usize, f64) {
    red_stats(&render(toml, &[&format!("image.samples={samples}")]), 2..126)
}

/// Anti-aliasing must survive compositing: every sample keeps its own
/// composited colour. Seen through a blue pane of K = ½ that fills the
/// view, a white opaque unit square at a slant shows red = ½·coverage, so
/// its edge pixels ramp through intermediate reds and the mean red is
/// ½ · ¼; likewise the edge of a red pane of K = ½ over the black
/// background (red = ½·coverage).
#[test]
fn composited_samples_keep_their_own_colour() {
    let through_pane = flat_view(&format!(
        "{}{}\
         [[objects]]\nshape = \"box\"\nsize = [1, 1, 1]\nrotation = [0, 0, 17]\nmaterial = \"white\"\n\
         [[objects]]\nshape = \"plane\"\nsize = [4, 4]\nposition = [0, 0, 2]\nrotation = [90, 0, 0]\nmaterial = \"glass\"\n",
        flat_material("white", [1.0, 1.0, 1.0], 1.0),
        flat_material("glass", [0.0, 0.0, 1.0], 0.5),
    ));
    let pane_edge = flat_view(&format!(
        "{}[[objects]]\nshape = \"plane\"\nsize = [1, 1]\nrotation = [90, 0, 17]\nmaterial = \"glass\"\n",
        flat_material("glass", [1.0, 0.0, 0.0], 0.5),
    ));
    for (what, toml) in [("box through a pane", &through_pane), ("edge of a pane", &pane_edge)] {
        // One sample per pixel: only 0 and ½ (a staircase), over a quarter of the image.
        let (partial, mean) = red_stats_of(toml, 1);
        assert_eq!(partial, 0, "{what}, 1 sample: {partial} pixels between 0 and ½");
        assert!((mean - 0.125).abs() < 0.006, "{what}, 1 sample: mean red {mean}");
        for samples in [4, 16] {
            let (partial, mean) = red_stats_of(toml, samples);
            assert!(partial > 60, "{what}, {samples} samples: only {partial} edge pixels are blended");
            assert!((mean - 0.125).abs() < 0.003, "{what}, {samples} samples: mean red {mean}, expected ½ · ¼");
        }
    }
}

/// A scene of one flat-shaded triangle (written as an OBJ file) under an
/// ambient and a point light, seen by `camera` (TOML keys).
fn one_triangle(dir: &Scratch, corners: [[f32; 3]; 3], camera: &str, light: [f32; 3]) -> String {
    let obj: String = corners.iter().map(|p| format!("v {} {} {}\n", p[0], p[1], p[2])).collect::<String>() + "f 1 2 3\n";
    let path = dir.write("triangle.obj", obj);
    format!(
        r#"
{image}[camera]
{camera}
[[lights]]
type = "ambient"
intensity = [0.2, 0.2, 0.2]
[[lights]]
type = "point"
position = [{}, {}, {}]
intensity = [0.6, 0.6, 0.6]
[materials.m]
color = [0.9, 0.8, 0.7]
ka = 1
kd = 1
ks = 0
[[objects]]
shape = "mesh"
file = "{}"
material = "m"
shading = "flat"
"#,
        light[0],
        light[1],
        light[2],
        scene_path(&path),
        image = black_image(96, 64)
    )
}

/// The distinct colours of the pixels that are not background, and how many pixels have one.
fn covered_colours(img: &chiaro::RgbImage) -> (Vec<[u8; 3]>, usize) {
    (colours(img, |p| p != [0, 0, 0]), count_pixels(img, |p| p != [0, 0, 0]))
}

/// Flat shading lights a triangle once, at its own centroid: a triangle cut
/// by the near plane into several pieces is still one colour, even under a
/// point light so close to it that each piece's own centroid would be lit
/// differently.
#[test]
fn flat_triangle_cut_by_the_near_plane_is_one_colour() {
    let dir = Scratch::new();
    // A floor triangle with one corner behind the eye, a light just above its centroid.
    let corners = [[0.0, 0.0, 2.0], [-3.0, 0.0, -8.0], [3.0, 0.0, -8.0]];
    let camera = "eye = [0, 0.5, 0]\ntarget = [0, 0.3, -1]\nnear = 0.1\nfar = 50";
    let img = render(&one_triangle(&dir, corners, camera, [0.0, 0.3, -14.0 / 3.0]), &[]);
    let (distinct, covered) = covered_colours(&img);
    assert!(covered > 500, "the triangle covers only {covered} pixels");
    assert_eq!(distinct.len(), 1, "a flat triangle shows {} colours: {distinct:?}", distinct.len());
}

/// Likewise for a triangle so large that the guard band cuts it: its
/// centroid is in the middle of the view, the guard band's square (cut in
/// two along a diagonal through the view's centre) lies inside it, and the
/// light is off to one side.
#[test]
fn flat_triangle_cut_by_the_guard_band_is_one_colour() {
    let dir = Scratch::new();
    let r = 1e5;
    let corners = [[0.0, 0.0, -r], [-0.866 * r, 0.0, 0.5 * r], [0.866 * r, 0.0, 0.5 * r]];
    let camera = "eye = [0, 2, 0]\ntarget = [0, 0, 0]\nup = [0, 0, -1]\nnear = 0.5\nfar = 10";
    let img = render(&one_triangle(&dir, corners, camera, [400.0, 300.0, -150.0]), &[]);
    let (distinct, covered) = covered_colours(&img);
    assert_eq!(covered, (img.width * img.height) as usize, "the triangle must fill the view");
    assert_eq!(distinct.len(), 1, "a flat triangle shows {} colours: {distinct:?}", distinct.len());
}

/// OBJ text of tetrahedra with their right-angled corner ⅜ below `centres`
/// on every axis and legs ¾ long along +x, +y and +z (outward, counter-clockwise).
fn tetrahedra_obj(centres: &[[f32; 3]]) -> String {
    let (h, faces) = (0.375, [[1, 3, 2], [1, 2, 4], [1, 4, 3], [2, 3, 4]]);
    let mut text = String::new();
    for (k, c) in centres.iter().enumerate() {
        let [x, y, z] = c.map(|v| v - h);
        for p in [[x, y, z], [x + 2.0 * h, y, z], [x, y + 2.0 * h, z], [x, y, z + 2.0 * h]] {
            text += &format!("v {} {} {}\n", p[0], p[1], p[2]);
        }
        for f in faces {
            text += &format!("f {} {} {}\n", 4 * k + f[0], 4 * k + f[1], 4 * k + f[2]);
        }
    }
    text
}

/// Renders a JSON scene (faster to read than TOML at 70,000 objects).
fn render_json(json: &str) -> chiaro::RgbImage {
    render_scene(&parse_scene(json, SceneFormat::Json, &common::data(), "test scene", &[]).expect("scene parses"))
}

/// Triangle ids hold for any number of objects: 70,000 tetrahedra (more
/// draws than a 16-bit chunk number counts) as separate objects render
/// exactly as the same solids merged into one mesh. A point light close
/// over the grid lights each solid differently, so one shaded as another
/// would show. Every position is a multiple of 1/8, so the object
/// transforms place the vertices exactly where the merged mesh has them.
#[test]
fn seventy_thousand_objects_render_as_one_merged_mesh() {
    let (columns, rows) = (350, 200);
    let centres: Vec<[f32; 3]> = (0..rows).flat_map(|r| (0..columns).map(move |c| [c as f32, 0.0, -(r as f32)])).collect();
    let dir = Scratch::new();
    let file = |name: &str, text: String| scene_path(&dir.write(name, text));
    let (one, all) = (file("one.obj", tetrahedra_obj(&[[0.0; 3]])), file("all.obj", tetrahedra_obj(&centres)));
    let object = |path: &str, c: [f32; 3]| {
        format!(r#"{{"shape": "mesh", "file": "{path}", "position": [{}, {}, {}], "material": "m", "shading": "flat"}}"#, c[0], c[1], c[2])
    };
    let scene = |objects: Vec<String>| {
        format!(
            r#"{{
  "image": {{ "width": 700, "height": 400, "background": [0, 0, 0] }},
  "camera": {{ "eye": [175, 60, 40], "target": [175, 0, -100], "far": 1000 }},
  "lights": [
    {{ "type": "ambient", "intensity": [0.1, 0.1, 0.1] }},
    {{ "type": "point", "position": [120, 8, -60], "intensity": [1, 1, 1] }}
  ],
  "materials": {{ "m": {{ "color": [0.9, 0.8, 0.7], "ka": 1, "kd": 1, "ks": 0 }} }},
  "objects": [{}]
}}"#,
            objects.join(",\n")
        )
    };
    let merged = render_json(&scene(vec![object(&all, [0.0; 3])]));
    let apart = render_json(&scene(centres.iter().map(|&c| object(&one, c)).collect()));
    let lit = count_pixels(&merged, |p| p[0] > 30);
    assert!(lit > 30_000, "the solids cover only {lit} lit pixels");
    let differing = differing_pixels(&merged, &apart, 0);
    assert_eq!(differing, 0, "70,000 objects and their merged mesh differ in {differing} pixels");
}

/// A square of two triangles 51/32 wide in the plane y = 0, seen straight
/// down (orthographic, 2 units in 64 pixels, so each triangle's centroid at
/// ±51/192 is a pixel centre), with four vertex colours, a grey material
/// (the colours replace its C) and `extra` TOML after it.
fn coloured_square(shading: &str, extra: &str) -> String {
    format!(
        r#"
{image}{camera}{NEAR_FAR}[[lights]]
type = "ambient"
intensity = [0.3, 0.3, 0.3]
[[lights]]
type = "directional"
direction = [-1, -2, -1]
intensity = [0.8, 0.8, 0.8]
[materials.m]
color = [0.5, 0.5, 0.5]
ka = 0.5
kd = 0.7
ks = 0
[[objects]]
shape = "mesh"
positions = [[-0.796875, 0, -0.796875], [0.796875, 0, -0.796875], [0.796875, 0, 0.796875], [-0.796875, 0, 0.796875]]
triangles = [[0, 3, 2], [0, 2, 1]]
vertex_colors = [[0.9, 0.1, 0.2], [0.2, 0.8, 0.1], [0.1, 0.3, 0.9], [0.7, 0.6, 0.1]]
material = "m"
shading = "{shading}"
{extra}
"#,
        camera = ortho_from_y(2.0),
        image = black_image(64, 64)
    )
}

/// At the centroid of each triangle, under flat, Gouraud and Phong alike,
/// the pixel is eq. 7 with C the mean of the triangle's three colours:
/// I = Ia·Ka·C + IL·Kd·C·(n·l) (the material's own grey C plays no part).
#[test]
fn vertex_colours_are_c_of_eq_7() {
    let colors = [[0.9, 0.1, 0.2], [0.2, 0.8, 0.1], [0.1, 0.3, 0.9], [0.7, 0.6, 0.1]].map(glam::Vec3::from);
    let positions = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]].map(|p: [f32; 2]| glam::Vec2::from(p) * 0.796875);
    let l = glam::Vec3::new(1.0, 2.0, 1.0).normalize();
    for shading in ["flat", "gouraud", "phong"] {
        let img = render(&coloured_square(shading, ""), &[]);
        for tri in [[0, 3, 2], [0, 2, 1]] {
            let centroid = tri.iter().map(|&v: &usize| positions[v]).sum::<glam::Vec2>() / 3.0;
            let c = tri.iter().map(|&v| colors[v]).sum::<glam::Vec3>() / 3.0;
            let want = 0.3 * 0.5 * c + 0.8 * 0.7 * c * l.y;
            let (x, y) = (((centroid.x + 1.0) * 32.0) as u32, ((centroid.y + 1.0) * 32.0) as u32);
            let got = common::pixel(&img, x, y) * 255.0;
            for k in 0..3 {
                let level = common::level(want[k]) as f32;
                assert!((got[k] - level).abs() <= 1.0, "{shading}, pixel ({x}, {y}), channel {k}: {}, eq. 7 gives {level}", got[k]);
            }
        }
    }
}

/// A coloured closed mesh cut by a capped section: the cut keeps colours
/// (its new vertices interpolate them) and the cap draws in its own material.
#[test]
fn a_coloured_solid_is_cut_and_capped() {
    let toml = r#"
[image]
width = 64
height = 64
background = [0, 0, 0]
[camera]
eye = [2, 3, 4]
target = [0.25, 0.25, 0.25]
fit = true
[[lights]]
type = "ambient"
intensity = [1, 1, 1]
[[objects]]
shape = "mesh"
positions = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
triangles = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
vertex_colors = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]]
[[sections]]
point = [0.2, 0.2, 0.2]
normal = [1, 1, 1]
cap_color = [1, 1, 0]
"#;
    let img = render(toml, &[]);
    let covered = count_pixels(&img, |p| p != [0, 0, 0]);
    // Ambient only: the cap is Ia·Ka·cap_color = 0.2·(1, 1, 0) everywhere.
    let cap = count_pixels(&img, |p| p == [51, 51, 0]);
    assert!(covered > 200 && cap > 20, "the cut tetrahedron shows ({covered} pixels), with its yellow cap ({cap})");
}
