//! `render.terms`: images of the ambient, diffuse and specular terms of eq. 7
//! alone add up to the full render (linear output, nothing clamped), for each
//! shading algorithm, with textures, Fresnel weights and a shadow-casting
//! light; bad values are one-line errors.

mod common;

use chiaro::RgbImage;
use common::image::differing_channels;

/// A coarse sphere (Fresnel highlights) on a checker-textured floor, a
/// shadow-casting point light, a directional light and a rim light, black
/// background.
/// The brightest pixel stays below 1, so no term is clamped.
const SCENE: &str = r#"
[image]
width = 96
height = 72
background = [0, 0, 0]
output = "linear"
[camera]
eye = [2.5, 2.0, 3.5]
target = [0, 0.4, 0]
fov = 45
[shadows]
resolution = 256
[[lights]]
type = "ambient"
intensity = [0.3, 0.3, 0.3]
[[lights]]
type = "point"
position = [3, 4, 2]
intensity = [0.5, 0.45, 0.4]
shadows = true
[[lights]]
type = "directional"
direction = [1, -1, -0.5]
intensity = [0.25, 0.3, 0.35]
# A rim light from behind: Fresnel highlights at grazing angles.
[[lights]]
type = "directional"
direction = [0.5, -0.2, 0.8]
intensity = [0.3, 0.3, 0.3]
[materials.shiny]
color = [0.8, 0.4, 0.2]
ka = 0.3
kd = 0.5
ks = 0.4
shininess = 12
specular_weight = "fresnel"
[materials.floor]
texture = { pattern = "checker", scale = 2.0, colors = [[0.9, 0.9, 0.9], [0.2, 0.3, 0.6]] }
ka = 0.3
kd = 0.6
ks = 0.2
shininess = 8
[[objects]]
shape = "sphere"
radius = 0.6
segments = 12
position = [0, 0.6, 0]
material = "shiny"
[[objects]]
shape = "plane"
size = [4, 4]
material = "floor"
"#;

fn render(overrides: &[&str]) -> RgbImage {
    common::render(SCENE, overrides)
}

fn with_terms(shading: &str, terms: &str) -> RgbImage {
    render(&[&format!("render.shading={shading}"), &format!("render.terms={terms}")])
}

/// The largest |a + b + c − full| over all channels, in 8-bit levels.
fn sum_error(parts: [&RgbImage; 3], full: &RgbImage) -> i32 {
    (0..full.pixels.len())
        .map(|i| {
            let sum: i32 = parts.iter().map(|p| p.pixels[i] as i32).sum();
            (sum - full.pixels[i] as i32).abs()
        })
        .max()
        .unwrap_or(0)
}

#[test]
fn the_three_terms_add_up_to_the_full_render_for_every_shading() {
    for shading in ["flat", "gouraud", "phong"] {
        let full = render(&[&format!("render.shading={shading}")]);
        assert!(full.pixels.iter().all(|&p| p < 255), "{shading}: the scene must not clamp");
        let ambient = with_terms(shading, r#"["ambient"]"#);
        let diffuse = with_terms(shading, r#"["diffuse"]"#);
        let specular = with_terms(shading, r#"["specular"]"#);
        let error = sum_error([&ambient, &diffuse, &specular], &full);
        assert!(error <= 2, "{shading}: ambient + diffuse + specular is off the full render by {error} levels");
        for (name, part) in [("ambient", &ambient), ("diffuse", &diffuse), ("specular", &specular)] {
            // Channels that differ by more than 2 levels.
            let differ = differing_channels(&part.pixels, &full.pixels, 2);
            assert!(differ > 500, "{shading}: {name} alone differs from the full render in only {differ} channels");
        }
    }
}

#[test]
fn listing_every_term_is_the_default_and_pairs_add_up_too() {
    let full = render(&[]);
    assert_eq!(with_terms("phong", r#"["specular", "ambient", "diffuse"]"#).pixels, full.pixels);
    let ambient_diffuse = with_terms("phong", r#"["ambient", "diffuse"]"#);
    let specular = with_terms("phong", r#"["specular"]"#);
    let black = RgbImage { width: full.width, height: full.height, pixels: vec![0; full.pixels.len()] };
    assert!(sum_error([&ambient_diffuse, &specular, &black], &full) <= 1);
}

fn error_of(terms: &str) -> String {
    match common::parse(SCENE, &[&format!("render.terms={terms}")]) {
        Ok(_) => panic!("render.terms={terms} should be an error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_terms_are_one_line_errors_naming_the_key() {
    for (terms, says) in [
        (r#"["ambient", "glow"]"#, "unknown term `glow`"),
        ("[]", "expected a non-empty list of terms"),
        ("ambient", "expected a non-empty list of terms"),
        ("[1]", "expected term names"),
        (r#"["diffuse", "diffuse"]"#, "names a term twice"),
    ] {
        let message = error_of(terms);
        assert!(!message.contains('\n'), "not one line: {message:?}");
        assert!(message.contains("render.terms") && message.contains(says), "render.terms={terms}: {message}");
    }
}
