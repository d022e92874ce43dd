//! Phong lights eight pixels of one triangle side by side when it can (a
//! span) and single samples in batches otherwise; both use the same
//! formulas, so a pixel's value must not depend on which path it took.
//! Small boxes in front of a Phong quad break its rows into different
//! spans; every pixel still showing the quad keeps its exact value.

use chiaro::scene::{parse_scene, SceneFormat};
use chiaro::{PassSet, PixelId, Renderer};
use std::path::Path;

/// A Phong quad whose vertex normals lean apart (so the interpolated normal
/// varies from pixel to pixel), under a near point light with a sharp
/// highlight and a directional light that casts shadows, behind a box that
/// casts one; `extra` adds objects.
fn scene(method: &str, extra: &str) -> String {
    format!(
        r#"
[image]
width = 150
height = 90
samples = 1
background = [0, 0, 0]
[camera]
eye = [0, 0, 6]
target = [0, 0, 0]
fov = 40
[shadows]
method = "{method}"
[render]
shading = "phong"
[[lights]]
type = "ambient"
intensity = [0.1, 0.1, 0.1]
[[lights]]
type = "point"
position = [0.7, 0.4, 1.5]
intensity = [0.8, 0.8, 0.8]
[[lights]]
type = "directional"
direction = [0.3, -0.2, -1]
intensity = [0.5, 0.4, 0.3]
shadows = true
[materials.m]
color = [0.8, 0.6, 0.4]
ks = 0.6
shininess = 60
[[objects]]
shape = "mesh"
positions = [[-3, -2, 0], [3, -2, 0], [3, 2, 0], [-3, 2, 0]]
triangles = [[0, 1, 2], [0, 2, 3]]
vertex_normals = [[-0.4, -0.3, 1], [0.5, -0.2, 1], [0.3, 0.4, 1], [-0.2, 0.5, 1]]
normals = "file"
material = "m"
[[objects]]
shape = "box"
size = [0.6, 0.6, 0.6]
position = [-1.2, 0.5, 1.0]
material = "m"
{extra}
"#
    )
}

/// Boxes of a few pixels at uneven places in front of the quad, casting no shadows.
fn breakers() -> String {
    (0..9)
        .map(|i| {
            let (x, y) = (-2.3 + 0.53 * i as f32, -1.1 + 0.27 * (i % 4) as f32);
            format!(
                "[[objects]]\nshape = \"box\"\nsize = [0.03, 0.9, 0.03]\nposition = [{x}, {y}, 2.0]\nmaterial = \"m\"\ncasts_shadows = false\n"
            )
        })
        .collect()
}

fn render(toml: &str) -> (Vec<[f32; 4]>, Vec<PixelId>) {
    let scene = parse_scene(toml, SceneFormat::Toml, Path::new("."), "spans", &[]).expect("scene parses");
    let renderer = Renderer::new(&scene).expect("scene loads");
    let (_, passes, _) = renderer.render_with_passes(PassSet { rgba: true, ids: true, ..PassSet::NONE }).expect("renders");
    (passes.rgba.expect("rgba pass"), passes.ids.expect("id pass"))
}

fn assert_span_independent(method: &str) {
    let (alone, alone_ids) = render(&scene(method, ""));
    let (broken, ids) = render(&scene(method, &breakers()));
    let mut compared = 0;
    let mut covered = 0;
    for (i, id) in ids.iter().enumerate() {
        if id.object != 0 {
            covered += (alone_ids[i].object == 0) as usize;
            continue;
        }
        assert_eq!(alone_ids[i], *id, "pixel {i}: the quad's triangle changed");
        for c in 0..4 {
            let (a, b) = (alone[i][c], broken[i][c]);
            assert!(
                a.to_bits() == b.to_bits(),
                "{method}: pixel ({}, {}) channel {c} is {a} alone but {b} between the boxes",
                i % 150,
                i / 150
            );
        }
        compared += 1;
    }
    assert!(compared > 9000 && covered > 50, "{compared} quad pixels compared, {covered} covered by the boxes");
}

#[test]
fn phong_pixels_are_the_same_in_a_span_and_alone_with_shadow_maps() {
    assert_span_independent("map");
}

#[test]
fn phong_pixels_are_the_same_in_a_span_and_alone_with_shadow_rays() {
    assert_span_independent("ray");
}
