//! Analytic tests of the illumination model and the shading algorithms:
//! rendered pixels against eq. 7 computed in closed form from the true
//! surface normal (DESIGN.md §1), on orthographic views of spheres and planes.

mod common;

use chiaro::RgbImage;
use common::snippets::{black_image, eq7, eq7_split, ortho_from_z, LIT, NEAR_FAR};
use common::{pixel, render};
use glam::Vec3;

/// A unit sphere seen along −z by an orthographic camera whose image is
/// 2.5 units high, lit by one directional light (and an ambient one).
fn sphere() -> String {
    format!(
        r#"
{image}{camera}{NEAR_FAR}{LIT}[[objects]]
shape = "sphere"
radius = 1.0
segments = 256
material = "m"
normals = "exact"
"#,
        camera = ortho_from_z(2.5),
        image = black_image(200, 200)
    )
}

/// The sphere's colour C.
const SPHERE_C: Vec3 = Vec3::new(0.8, 0.5, 0.3);

/// Eq. 7 in closed form for the sphere scene at the unit normal n.
fn sphere_expected(n: Vec3) -> Vec3 {
    eq7(SPHERE_C, n, Vec3::Z, true)
}

/// Mean and max absolute error (per channel, in [0, 1]) over the pixels
/// whose centre sees the sphere at least 2 pixels inside its outline.
fn sphere_error(img: &RgbImage) -> (f32, f32) {
    sphere_error_against(img, sphere_expected)
}

/// `sphere_error` against the closed form `expected` of the unit normal.
fn sphere_error_against(img: &RgbImage, expected: impl Fn(Vec3) -> Vec3) -> (f32, f32) {
    let (mut sum, mut max, mut count) = (0.0f32, 0.0f32, 0);
    let scale = 2.5 / img.height as f32;
    for y in 0..img.height {
        for x in 0..img.width {
            let px = (x as f32 + 0.5 - img.width as f32 / 2.0) * scale;
            let py = (img.height as f32 / 2.0 - y as f32 - 0.5) * scale;
            let rho = (px * px + py * py).sqrt();
            if rho > 1.0 - 2.0 * scale {
                continue;
            }
            let n = Vec3::new(px, py, (1.0 - rho * rho).sqrt());
            let err = (pixel(img, x, y) - expected(n)).abs();
            sum += err.x + err.y + err.z;
            max = max.max(err.max_element());
            count += 3;
        }
    }
    (sum / count as f32, max)
}

#[test]
fn phong_sphere_matches_eq7_from_the_true_normal() {
    let (mean, max) = sphere_error(&render(&sphere(), &["render.shading=phong"]));
    eprintln!("phong sphere vs eq. 7: mean error {:.3}/255, max {:.2}/255", mean * 255.0, max * 255.0);
    assert!(mean < 1.0 / 255.0, "mean error {:.3}/255 (max {:.1}/255)", mean * 255.0, max * 255.0);
    assert!(max < 6.0 / 255.0, "max error {:.1}/255", max * 255.0);
}

/// Issue 14: a light's own `diffuse` and `specular` intensities enter eq. 7's
/// diffuse and specular terms, each its own (red-orange diffuse, blue
/// highlights), under Phong and Gouraud shading; the same image with the two
/// swapped, or with IL in both, is far off; and keys equal to IL change no bit.
#[test]
fn a_light_s_diffuse_and_specular_intensities_enter_their_own_terms() {
    let (il_d, il_s) = (Vec3::new(0.9, 0.3, 0.0), Vec3::new(0.0, 0.2, 1.0));
    let split = ["lights.1.diffuse=[0.9, 0.3, 0.0]", "lights.1.specular=[0.0, 0.2, 1.0]"];
    for shading in ["phong", "gouraud"] {
        let mut o = split.to_vec();
        let s = format!("render.shading={shading}");
        o.push(&s);
        let img = render(&sphere(), &o);
        let (mean, max) = sphere_error_against(&img, |n| eq7_split(SPHERE_C, n, Vec3::Z, true, il_d, il_s));
        let (swapped, _) = sphere_error_against(&img, |n| eq7_split(SPHERE_C, n, Vec3::Z, true, il_s, il_d));
        let (plain, _) = sphere_error(&img);
        eprintln!(
            "{shading}, split intensities vs eq. 7: mean {:.3}/255, max {:.2}/255; swapped {:.1}/255, IL {:.1}/255",
            mean * 255.0,
            max * 255.0,
            swapped * 255.0,
            plain * 255.0
        );
        assert!(mean < 1.0 / 255.0, "{shading}: mean error {:.3}/255", mean * 255.0);
        assert!(max < 6.0 / 255.0, "{shading}: max error {:.1}/255", max * 255.0);
        assert!(swapped > 8.0 / 255.0 && plain > 8.0 / 255.0, "{shading}: swapped {swapped}, IL {plain}");
    }
    let same = render(&sphere(), &["lights.1.diffuse=[0.9, 0.8, 0.7]", "lights.1.specular=[0.9, 0.8, 0.7]"]);
    assert!(same.pixels == render(&sphere(), &[]).pixels, "diffuse = specular = IL must be the image without them");
}

#[test]
fn on_a_coarse_sphere_the_error_orders_flat_gouraud_phong() {
    let coarse = ["objects.0.segments=12", "objects.0.normals=average"];
    let err = |shading: &str| {
        let mut o = coarse.to_vec();
        let s = format!("render.shading={shading}");
        o.push(&s);
        sphere_error(&render(&sphere(), &o)).0
    };
    let (flat, gouraud, phong) = (err("flat"), err("gouraud"), err("phong"));
    eprintln!("coarse sphere mean errors (of 255): flat {:.2}, gouraud {:.2}, phong {:.2}", flat * 255.0, gouraud * 255.0, phong * 255.0);
    assert!(flat > gouraud && gouraud > phong, "mean errors: flat {flat}, gouraud {gouraud}, phong {phong}");
}

/// A plane facing the orthographic camera, lit by a directional light: n, l
/// and v are the same everywhere, so every algorithm gives the same pixels.
const PLANE: &str = r#"
[image]
width = 64
height = 64
background = [0, 0, 0]
[camera]
eye = [0, 5, 0.001]
target = [0, 0, 0]
up = [0, 0, -1]
projection = "orthographic"
view_height = 1.0
[[lights]]
type = "ambient"
intensity = [0.1, 0.1, 0.1]
[[lights]]
type = "directional"
direction = [0.3, -1, 0.2]
intensity = [0.7, 0.7, 0.7]
[materials.m]
color = [0.2, 0.6, 0.9]
ka = 0.5
kd = 0.7
ks = 0.4
shininess = 2
[[objects]]
shape = "plane"
size = [4, 4]
material = "m"
"#;

#[test]
fn a_plane_gives_identical_pixels_in_all_three_algorithms() {
    let flat = render(PLANE, &["render.shading=flat"]);
    let gouraud = render(PLANE, &["render.shading=gouraud"]);
    let phong = render(PLANE, &["render.shading=phong"]);
    assert_eq!(flat.pixels, gouraud.pixels, "flat and Gouraud differ");
    assert_eq!(gouraud.pixels, phong.pixels, "Gouraud and Phong differ");
    let (n, l) = (Vec3::Y, -Vec3::new(0.3, -1.0, 0.2).normalize());
    let v = Vec3::new(0.0, 5.0, 0.001).normalize();
    let c = Vec3::new(0.2, 0.6, 0.9);
    let r = 2.0 * n.dot(l) * n - l;
    let expected = 0.1 * 0.5 * c + 0.7 * (0.7 * c * n.dot(l) + Vec3::splat(0.4 * r.dot(v).powf(2.0)));
    let err = (pixel(&phong, 32, 32) - expected).abs().max_element();
    assert!(err <= 0.5 / 255.0 + 1e-4, "plane pixel {:?} vs eq. 7 {:?}", pixel(&phong, 32, 32), expected);
}

#[test]
fn ambient_only_gives_ia_ka_c_exactly() {
    let img = render(&sphere(), &["lights.0.intensity=[0.5, 0.4, 0.3]", "lights.1.intensity=[0, 0, 0]"]);
    let expected = Vec3::new(0.5, 0.4, 0.3) * 0.3 * Vec3::new(0.8, 0.5, 0.3);
    let q = (expected * 255.0).round();
    let centre = pixel(&img, 100, 100) * 255.0;
    assert_eq!(centre.round(), q, "ambient pixel {centre:?}, expected {q:?}");
}

#[test]
fn two_lights_add() {
    let second = "[[lights]]\ntype = \"directional\"\ndirection = [1, 0.5, -1]\nintensity = [0.5, 0.5, 0.5]\n";
    let two = sphere().replace("[materials.m]", &format!("{second}[materials.m]"));
    let base = ["lights.0.intensity=[0, 0, 0]", "materials.m.ks=0.1", "materials.m.kd=0.4"];
    let both = render(&two, &base);
    let one = render(&two, &[&base[..], &["lights.2.intensity=[0, 0, 0]"]].concat());
    let other = render(&two, &[&base[..], &["lights.1.intensity=[0, 0, 0]"]].concat());
    let mut worst = 0.0f32;
    for y in 0..200 {
        for x in 0..200 {
            let sum = pixel(&one, x, y) + pixel(&other, x, y);
            if sum.max_element() < 0.99 {
                worst = worst.max((pixel(&both, x, y) - sum).abs().max_element());
            }
        }
    }
    assert!(worst <= 1.0 / 255.0 + 1e-4, "I(L1 + L2) differs from I(L1) + I(L2) by {:.1}/255", worst * 255.0);
    assert_ne!(one.pixels, other.pixels, "the two lights must light differently");
}
