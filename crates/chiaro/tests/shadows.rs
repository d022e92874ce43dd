//! Shadows: against closed-form projections (an occluder over a floor under
//! a directional light), at contacts, on curved and thin surfaces (no acne),
//! and from many lights at once. Every scene is seen straight down by an
//! orthographic camera: image x = 50·(x + 4), image y = 50·(z + 4).

mod common;

use common::snippets::{black_image, ortho_from_y, ortho_from_z, NEAR_FAR};
use common::{pixel, red, render};

/// The white floor, 8 × 8 at y = 0 (object 0), and its material.
const FLOOR: &str = r#"[materials.floor]
color = [1, 1, 1]
ka = 0.4
kd = 0.6
ks = 0
[[objects]]
shape = "plane"
size = [8, 8]
material = "floor"
"#;

/// A white floor seen from above; `{objects}` and `{lights}` are filled in.
fn floor_scene(method: &str, lights: &str, objects: &str) -> String {
    format!(
        r#"
{image}{camera}{NEAR_FAR}[shadows]
method = "{method}"
[[lights]]
type = "ambient"
intensity = [0.2, 0.2, 0.2]
{lights}
{FLOOR}{objects}
"#,
        camera = ortho_from_y(8.0),
        image = black_image(400, 400)
    )
}

/// The directional light of the occluder tests: 45° down towards +x (or −x).
fn sun(direction: &str) -> String {
    format!("[[lights]]\ntype = \"directional\"\ndirection = {direction}\nintensity = [0.8, 0.8, 0.8]\nshadows = true\n")
}

/// Ambient: 255·0.2·0.4 = 20.4; lit: 20.4 + 255·0.8·0.6·cos 45° = 106.95.
const AMBIENT: u8 = 20;
const LIT: u8 = 107;

/// Σ over `rect` of the shadowed fraction (LIT − v) / (LIT − AMBIENT) per
/// pixel, and its centroid.
fn shadow_area(img: &chiaro::RgbImage, [x0, y0, x1, y1]: [u32; 4]) -> (f64, f64, f64) {
    let (mut area, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for y in y0..y1 {
        for x in x0..x1 {
            let f = (LIT as f64 - red(img, x, y) as f64) / (LIT - AMBIENT) as f64;
            area += f;
            cx += f * (x as f64 + 0.5);
            cy += f * (y as f64 + 0.5);
        }
    }
    (area, cx / area, cy / area)
}

const SQUARE_OCCLUDER: &str = "[[objects]]\nshape = \"plane\"\nsize = [1, 1]\nposition = [-1, 2, 0]\nmaterial = \"floor\"\n";

#[test]
fn a_square_occluder_casts_its_projection() {
    // The unit square at height 2, light along (1, −1, 0): its shadow is the
    // square moved 2 along +x, x ∈ [0.5, 1.5], z ∈ [−0.5, 0.5] → pixels [225, 275) × [175, 225).
    for method in ["map", "ray"] {
        let img = render(&floor_scene(method, &sun("[1, -1, 0]"), SQUARE_OCCLUDER), &[]);
        let (area, cx, cy) = shadow_area(&img, [190, 140, 310, 260]);
        assert!((area - 2500.0).abs() < 25.0, "{method}: shadow area {area} px, expected 2500");
        assert!((cx - 250.0).abs() < 0.25 && (cy - 200.0).abs() < 0.25, "{method}: centroid ({cx}, {cy}), expected (250, 200)");
        for y in 178..222 {
            for x in 228..272 {
                assert_eq!(red(&img, x, y), AMBIENT, "{method}: umbra pixel ({x}, {y}) is not the ambient term");
            }
        }
        assert_eq!(red(&img, 300, 200), LIT, "{method}: floor beside the shadow is lit");
    }
}

#[test]
fn a_box_on_the_floor_touches_its_shadow() {
    // A unit cube on the floor, light along (−1, −1, 0): the shadow spans
    // x ∈ [−1.5, −0.5] right up to the cube's left face (pixel 175).
    let cube = "[[objects]]\nshape = \"box\"\nsize = [1, 1, 1]\nposition = [0, 0.5, 0]\nmaterial = \"floor\"\n";
    for method in ["map", "ray"] {
        let img = render(&floor_scene(method, &sun("[-1, -1, 0]"), cube), &[]);
        for y in [180, 200, 220] {
            for x in 127..175 {
                assert_eq!(red(&img, x, y), AMBIENT, "{method}: gap between the cube and its shadow at ({x}, {y})");
            }
            assert_eq!(red(&img, 200, y), LIT, "{method}: the cube's top is lit");
        }
    }
}

/// Pixels that differ by more than one level between `a` and `b`, among
/// those where `b` (rendered without shadows) is brighter than `floor`.
fn acne(a: &chiaro::RgbImage, b: &chiaro::RgbImage, floor: u8) -> (usize, usize) {
    let (mut bad, mut lit) = (0, 0);
    for (pa, pb) in a.pixels.chunks(3).zip(b.pixels.chunks(3)) {
        if pb[0] > floor {
            lit += 1;
            if pa.iter().zip(pb).any(|(&x, &y)| x.abs_diff(y) > 1) {
                bad += 1;
            }
        }
    }
    (bad, lit)
}

#[test]
fn a_finely_tessellated_sphere_shows_no_acne() {
    let scene = |method: &str| {
        format!(
            r#"
{image}{camera}[shadows]
method = "{method}"
[[lights]]
type = "ambient"
intensity = [0.2, 0.2, 0.2]
[[lights]]
type = "directional"
direction = [-1, -1, -2]
intensity = [0.9, 0.8, 0.7]
shadows = true
[[lights]]
type = "point"
position = [3, 1, 4]
intensity = [0.5, 0.5, 0.5]
shadows = true
[materials.m]
color = [0.8, 0.5, 0.3]
[[objects]]
shape = "sphere"
radius = 1.0
segments = 256
material = "m"
"#,
            camera = ortho_from_z(2.5),
            image = black_image(300, 300)
        )
    };
    for method in ["map", "ray"] {
        let with = render(&scene(method), &[]);
        let without = render(&scene(method), &["lights.1.shadows=false", "lights.2.shadows=false"]);
        // Clearly lit pixels (more than 0.1 above the ambient term) must not change.
        let ambient_red = (255.0f32 * 0.2 * 0.2 * 0.8) as u8;
        let (bad, lit) = acne(&with, &without, ambient_red + 26);
        assert!(lit > 20_000, "{method}: the sphere covers {lit} lit pixels");
        assert_eq!(bad, 0, "{method}: {bad} of {lit} lit pixels of a convex sphere are shadowed");
    }
}

#[test]
fn a_thin_plate_shows_no_acne_on_either_side() {
    // The tray bottom: 355.6 × 3.175 × 355.6 mm, holes through it; seen from
    // above lit from above, and from below lit from below.
    let scene = |side: f32| {
        format!(
            r#"
{image}[camera]
eye = [177.8, {eye}, -177.8]
target = [177.8, 1.5, -177.8]
up = [0, 0, -1]
projection = "orthographic"
view_height = 380
[[lights]]
type = "ambient"
intensity = [0.2, 0.2, 0.2]
[[lights]]
type = "directional"
direction = [0.3, {dir}, 0.2]
shadows = true
[materials.m]
color = [0.6, 0.7, 0.8]
[[objects]]
shape = "mesh"
file = "models/cad/trimesh_parts/1002_tray_bottom.STL"
crease_angle = 30
material = "m"
"#,
            eye = 500.0 * side,
            dir = -side,
            image = black_image(300, 300)
        )
    };
    for side in [1.0, -1.0] {
        for method in ["map", "ray"] {
            let set = format!("shadows.method=\"{method}\"");
            let with = render(&scene(side), &[&set]);
            let without = render(&scene(side), &["lights.1.shadows=false"]);
            let (bad, lit) = acne(&with, &without, 60);
            assert!(lit > 30_000, "side {side}: the plate covers {lit} lit pixels");
            assert_eq!(bad, 0, "side {side}, {method}: {bad} of {lit} lit pixels of the flat plate are shadowed");
        }
    }
}

#[test]
fn each_of_eight_lights_makes_its_own_shadow() {
    // A pole at the centre; eight point lights on a circle of radius 3 at height 4.
    // The floor point 1.5 from the pole opposite light i is blocked from light i only.
    let pole = "[[objects]]\nshape = \"cylinder\"\nradius = 0.2\nheight = 2\nposition = [0, 1, 0]\nmaterial = \"floor\"\n";
    let angle = |i: usize| i as f32 * std::f32::consts::TAU / 8.0;
    let light = |i: usize, shadows: bool| {
        let (s, c) = angle(i).sin_cos();
        format!(
            "[[lights]]\ntype = \"point\"\nposition = [{}, 4, {}]\nintensity = [0.1, 0.1, 0.1]\nshadows = {shadows}\n",
            3.0 * c,
            3.0 * s
        )
    };
    let lights =
        |skip: Option<usize>, shadows: bool| -> String { (0..8).filter(|&i| Some(i) != skip).map(|i| light(i, shadows)).collect() };
    for method in ["map", "ray"] {
        let all = render(&floor_scene(method, &lights(None, true), pole), &[]);
        let unshadowed = render(&floor_scene(method, &lights(None, false), pole), &[]);
        for i in 0..8 {
            let (s, c) = angle(i).sin_cos();
            let (x, y) = ((50.0 * (4.0 - 1.5 * c)) as u32, (50.0 * (4.0 - 1.5 * s)) as u32);
            let without_i = render(&floor_scene(method, &lights(Some(i), true), pole), &[]);
            let (a, b) = (pixel(&all, x, y), pixel(&without_i, x, y));
            assert!((a - b).abs().max_element() <= 1.0 / 255.0, "{method}: light {i}'s shadow at ({x}, {y}) is {a}, without light {i} {b}");
            assert!(pixel(&unshadowed, x, y).x > a.x + 5.0 / 255.0, "{method}: light {i} casts no shadow at ({x}, {y})");
        }
    }
}

#[test]
fn transparent_casters_let_through_one_minus_k() {
    // The square occluder with K = 0.4: its shadow gets 0.6 of the light —
    // exactly with rays; with maps, through a stipple covering 0.4 of the texels.
    let occluder =
        SQUARE_OCCLUDER.replace("material = \"floor\"", "material = \"glass\"") + "[materials.glass]\ncolor = [1, 1, 1]\nopacity = 0.4\n";
    let want = AMBIENT as f32 + 0.6 * (LIT - AMBIENT) as f32;
    for (method, tolerance) in [("ray", 1.0), ("map", 4.0)] {
        let img = render(&floor_scene(method, &sun("[1, -1, 0]"), &occluder), &[]);
        let mean = (230..270).flat_map(|y| (230..270).map(move |x| (x, y))).map(|(x, y)| red(&img, x, y - 50) as f32).sum::<f32>() / 1600.0;
        assert!((mean - want).abs() <= tolerance, "{method}: shadow of a K = 0.4 surface is {mean}, expected {want}");
    }
}

#[test]
fn shadow_maps_and_rays_agree_except_at_shadow_edges() {
    let scene = std::fs::read_to_string(common::data().join("../scenes/shadows_map.toml")).expect("scene");
    let set = ["image.samples=1", "shadows.resolution=4096", "shadows.softness=0.5"];
    let map = render(&scene, &set);
    let ray = render(&scene, &[&set[..], &["shadows.method=\"ray\""]].concat());
    let (w, h) = (map.width as i64, map.height as i64);
    let at = |img: &chiaro::RgbImage, x: i64, y: i64| red(img, x.clamp(0, w - 1) as u32, y.clamp(0, h - 1) as u32) as i32;
    let (mut differ, mut off_edge) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            if (at(&map, x, y) - at(&ray, x, y)).abs() <= 3 {
                continue;
            }
            differ += 1;
            // An edge: the exact image changes by more than 5 levels within 2 pixels.
            let edge = (-2..=2).any(|dy| (-2..=2).any(|dx| (at(&ray, x + dx, y + dy) - at(&ray, x, y)).abs() > 5));
            if !edge {
                off_edge += 1;
            }
        }
    }
    assert!(differ < (w * h / 50) as usize, "{differ} pixels differ between map and ray");
    assert_eq!(off_edge, 0, "{off_edge} of {differ} differing pixels are more than 2 pixels from a shadow edge");
}

#[test]
fn a_sphere_on_the_floor_touches_its_shadow() {
    // Seen from 8° above the floor, the floor just in front of the contact
    // point shows under the sphere; under a light from straight above it is
    // all in the umbra, so no lit gap may show between sphere and shadow.
    let (s, c) = 8f32.to_radians().sin_cos();
    for method in ["map", "ray"] {
        let scene = format!(
            r#"
{image}[camera]
eye = [0, {}, {}]
target = [0, 0, 0]
projection = "orthographic"
view_height = 1.5
near = 1
far = 30
[shadows]
method = "{method}"
[[lights]]
type = "ambient"
intensity = [0.2, 0.2, 0.2]
[[lights]]
type = "directional"
direction = [0, -1, 0]
intensity = [0.8, 0.8, 0.8]
shadows = true
{FLOOR}[materials.red]
color = [1, 0, 0]
ka = 1
[[objects]]
shape = "sphere"
radius = 1
segments = 192
position = [0, 1, 0]
material = "red"
"#,
            10.0 * s,
            10.0 * c,
            image = black_image(300, 300)
        );
        let img = render(&scene, &[]);
        let is_sphere = |y: u32| {
            let p = pixel(&img, 150, y);
            p.x > p.y + 0.05
        };
        let bottom = (0..300).filter(|&y| is_sphere(y)).max().expect("the sphere is in view");
        for y in bottom + 2..bottom + 12 {
            assert_eq!(red(&img, 150, y), AMBIENT, "{method}: lit gap under the sphere at row {y} (its bottom is row {bottom})");
        }
    }
}

#[test]
fn objects_can_opt_out_of_casting_and_receiving() {
    let base = floor_scene("map", &sun("[1, -1, 0]"), SQUARE_OCCLUDER);
    let img = render(&base, &["objects.1.casts_shadows=false"]);
    assert_eq!(red(&img, 250, 200), LIT, "an object with casts_shadows = false casts none");
    let img = render(&base, &["objects.0.receives_shadows=false"]);
    assert_eq!(red(&img, 250, 200), LIT, "a floor with receives_shadows = false shows none");
    let img = render(&base, &[]);
    assert_eq!(red(&img, 250, 200), AMBIENT, "by default the floor is shadowed");
}
