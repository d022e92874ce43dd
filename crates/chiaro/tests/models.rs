//! Real models end to end: every model in tests/data/models (and the PLY
//! conversions in tests/data/ply) loads through `chiaro::import::load_mesh`,
//! `mesh_info` reports the counts that tests/data/models/SOURCES.md records,
//! and the model renders through `chiaro::Renderer` in a small scene
//! framed with `camera.fit`: it covers a sensible part of the image, stays
//! inside the frame, and every shading algorithm covers the same pixels.

mod common;

use chiaro::import::{load_mesh, mesh_info, MeshInfo};
use chiaro::RgbImage;
use common::image::{colours, rgb};
use common::mesh::corners;
use common::{data, render};
use glam::Vec3;

/// What SOURCES.md (and, for vertex records, a count of the file's distinct
/// v/vt/vn corners) says about one model.
struct Expected {
    file: &'static str,
    triangles: usize,
    /// Vertex records after import (OBJ: distinct v/vt/vn corners).
    vertices: usize,
    /// Distinct positions.
    welded: usize,
    materials: usize,
    normals: bool,
    uvs: bool,
    components: usize,
    boundary_edges: usize,
    /// None where SOURCES.md does not state it.
    euler: Option<i64>,
    watertight: bool,
}

#[rustfmt::skip]
const MODELS: [Expected; 10] = [
    Expected { file: "models/teapot/mcguire/teapot.obj", triangles: 15_704, vertices: 8_334, welded: 7_850, materials: 1, normals: false, uvs: true, components: 2, boundary_edges: 0, euler: Some(-2), watertight: true },
    Expected { file: "models/spot/spot_triangulated.obj", triangles: 5_856, vertices: 3_225, welded: 2_930, materials: 0, normals: false, uvs: true, components: 1, boundary_edges: 0, euler: Some(2), watertight: true },
    Expected { file: "models/scenes/cornell_box/CornellBox-Original.obj", triangles: 36, vertices: 64, welded: 28, materials: 8, normals: false, uvs: false, components: 4, boundary_edges: 14, euler: None, watertight: false },
    Expected { file: "models/textured/mcguire_cube/cube.obj", triangles: 12, vertices: 24, welded: 8, materials: 1, normals: true, uvs: true, components: 1, boundary_edges: 0, euler: Some(2), watertight: true },
    Expected { file: "models/classic/mori_knob/testObj.obj", triangles: 11_970, vertices: 6_589, welded: 6_091, materials: 5, normals: true, uvs: true, components: 45, boundary_edges: 44, euler: None, watertight: false },
    Expected { file: "models/cad/trimesh_parts/featuretype.STL", triangles: 3_476, vertices: 1_722, welded: 1_722, materials: 0, normals: false, uvs: false, components: 1, boundary_edges: 0, euler: Some(-16), watertight: true },
    Expected { file: "models/cad/trimesh_parts/angle_block.STL", triangles: 704, vertices: 352, welded: 352, materials: 0, normals: false, uvs: false, components: 1, boundary_edges: 0, euler: Some(0), watertight: true },
    Expected { file: "models/cad/trimesh_parts/1002_tray_bottom.STL", triangles: 4_520, vertices: 2_216, welded: 2_216, materials: 0, normals: false, uvs: false, components: 1, boundary_edges: 0, euler: Some(-44), watertight: true },
    Expected { file: "ply/angle_block_ascii.ply", triangles: 704, vertices: 352, welded: 352, materials: 0, normals: false, uvs: false, components: 1, boundary_edges: 0, euler: Some(0), watertight: true },
    Expected { file: "ply/angle_block_binary.ply", triangles: 704, vertices: 352, welded: 352, materials: 0, normals: false, uvs: false, components: 1, boundary_edges: 0, euler: Some(0), watertight: true },
];

fn info_of(file: &str) -> MeshInfo {
    let path = data().join(file);
    let mesh = load_mesh(&path).unwrap_or_else(|e| panic!("{file} should load: {e}"));
    mesh_info(&mesh)
}

#[test]
fn every_model_loads_with_the_counts_of_its_sources() {
    for m in &MODELS {
        let info = info_of(m.file);
        let what = |field: &str| format!("{}: {field}\n{info}", m.file);
        assert_eq!(info.triangles, m.triangles, "{}", what("triangles"));
        assert_eq!(info.vertices, m.vertices, "{}", what("vertex records"));
        assert_eq!(info.welded_vertices, m.welded, "{}", what("distinct positions"));
        assert_eq!(info.materials.len(), m.materials, "{}", what("materials"));
        assert_eq!((info.has_normals, info.has_uvs), (m.normals, m.uvs), "{}", what("normals, uvs"));
        assert_eq!(info.components, m.components, "{}", what("components"));
        assert_eq!(info.defects.boundary_edges, m.boundary_edges, "{}", what("boundary edges"));
        assert_eq!(info.is_watertight(), m.watertight, "{}", what("watertight"));
        assert_eq!(info.defects.degenerate_triangles, 0, "{}", what("degenerate triangles"));
        if let Some(euler) = m.euler {
            assert_eq!(info.euler_characteristic, euler, "{}", what("Euler characteristic"));
        }
    }
}

#[test]
fn the_ply_files_hold_the_angle_block_stl_exactly() {
    let ascii = load_mesh(&data().join("ply/angle_block_ascii.ply")).unwrap();
    let binary = load_mesh(&data().join("ply/angle_block_binary.ply")).unwrap();
    assert_eq!(ascii, binary, "ascii and binary PLY of the same vertices and faces");
    let stl = load_mesh(&data().join("models/cad/trimesh_parts/angle_block.STL")).unwrap();
    assert_eq!(stl.triangles.len(), binary.triangles.len());
    // Same facets in the same order and winding (corners welded to 1e-4).
    for t in 0..stl.triangles.len() {
        for (a, b) in corners(&stl, t).iter().zip(corners(&binary, t)) {
            assert!((*a - b).abs().max_element() < 1e-4, "triangle {t}: STL {a} vs PLY {b}");
        }
    }
    assert_eq!(mesh_info(&stl).bounds, mesh_info(&binary).bounds);
}

// ------------------------------------------------------------- rendering

/// Background of the test renders: a colour no model here is shaded with.
const BACKGROUND: [u8; 3] = [255, 0, 255];

/// A scene with one mesh `file` (relative to tests/data), framed by `fit`
/// from the direction of `eye`, under an ambient and two point lights.
fn model_scene(file: &str, eye: Vec3, shading: &str) -> String {
    format!(
        r#"
[image]
width = 128
height = 96
background = [1.0, 0.0, 1.0]

[camera]
eye = [{}, {}, {}]
target = [0.0, 0.0, 0.0]
fov = 35.0
fit = true

[render]
shading = "{shading}"

[[lights]]
type = "ambient"
intensity = [0.2, 0.2, 0.2]

[[lights]]
type = "directional"
direction = [-0.4, -1.0, -0.6]
intensity = [0.8, 0.8, 0.8]

[[lights]]
type = "directional"
direction = [0.7, -0.2, 0.5]
intensity = [0.3, 0.3, 0.3]

[[objects]]
shape = "mesh"
file = "{file}"
"#,
        eye.x, eye.y, eye.z
    )
}

/// For every pixel: does something cover it (is it not the background)?
fn coverage(img: &RgbImage) -> Vec<bool> {
    img.pixels.chunks(3).map(|p| p != BACKGROUND).collect()
}

/// The direction each model is seen from: a three-quarter view from above;
/// the thin tray from higher up, so its top face fills the view.
fn view_of(file: &str) -> Vec3 {
    if file.contains("tray") {
        Vec3::new(1.0, 3.0, 1.5)
    } else {
        Vec3::new(1.2, 0.9, 1.6)
    }
}

#[test]
fn every_model_renders_framed_with_a_sensible_coverage() {
    for m in &MODELS {
        let img = render(&model_scene(m.file, view_of(m.file), "phong"), &[]);
        let covered = coverage(&img);
        let fraction = covered.iter().filter(|&&c| c).count() as f64 / covered.len() as f64;
        assert!((0.1..=0.95).contains(&fraction), "{}: the model covers {:.1}% of the image", m.file, 100.0 * fraction);
        // fit frames the whole model: nothing touches the image border.
        let (w, h) = (img.width as usize, img.height as usize);
        let border = (0..w).flat_map(|x| [(x, 0), (x, h - 1)]).chain((0..h).flat_map(|y| [(0, y), (w - 1, y)]));
        let touching = border.filter(|&(x, y)| covered[y * w + x]).count();
        assert_eq!(touching, 0, "{}: {touching} border pixels are covered; fit should frame the model", m.file);
        // Shaded, not one flat colour.
        let colours = colours(&img, |p| p != BACKGROUND);
        assert!(colours.len() >= 20, "{}: only {} distinct colours", m.file, colours.len());
    }
}

#[test]
fn every_shading_algorithm_covers_the_same_pixels() {
    for m in &MODELS {
        let eye = view_of(m.file);
        let phong = render(&model_scene(m.file, eye, "phong"), &[]);
        for shading in ["flat", "gouraud"] {
            let other = render(&model_scene(m.file, eye, shading), &[]);
            assert_eq!(coverage(&other), coverage(&phong), "{}: {shading} and phong cover different pixels", m.file);
            assert_ne!(other.pixels, phong.pixels, "{}: {shading} gives the same pixels as phong", m.file);
        }
    }
}

/// The mean colour of the covered pixels in columns `x0..x1`.
fn mean_colour(img: &RgbImage, x0: u32, x1: u32) -> Vec3 {
    let (mut sum, mut n) = (Vec3::ZERO, 0.0);
    for y in 0..img.height {
        for x in x0..x1 {
            let p = rgb(img, x, y);
            if p != BACKGROUND {
                sum += Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32);
                n += 1.0;
            }
        }
    }
    sum / n
}

#[test]
fn the_cornell_box_shows_its_mtl_colours_on_the_right_sides() {
    // Seen from the open front: the red wall (leftWall, at x = −1) on the
    // left of the image, the green one (rightWall, at x = +1) on the right.
    let img = render(&model_scene("models/scenes/cornell_box/CornellBox-Original.obj", Vec3::new(0.0, 0.0, 1.0), "phong"), &[]);
    let left = mean_colour(&img, 0, img.width / 5);
    let right = mean_colour(&img, img.width * 4 / 5, img.width);
    assert!(left.x > 2.0 * left.y && left.x > 2.0 * left.z, "left strip is not red: {left}");
    assert!(right.y > 1.5 * right.x && right.y > 1.5 * right.z, "right strip is not green: {right}");
}
