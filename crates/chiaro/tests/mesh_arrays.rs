//! Meshes given as arrays (`Shape::Arrays`, inline `positions`/`triangles` in
//! a scene): they render exactly as the same mesh read from a file, carry
//! their colours through the normal computation, and bad arrays are one-line
//! errors, in code and in the scene text alike.

mod common;

use chiaro::scene::*;
use chiaro::shapes::build_shape;
use chiaro::Error;
use common::{render_scene, Scratch};
use glam::{Vec2, Vec3};
use std::fmt::Write;
use std::path::Path;

/// A wavy 9 × 9 height field (shared vertices, so averaged normals vary
/// smoothly) standing on a cube's top face.
fn wavy() -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let n = 9u32;
    let mut positions = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (x, z) = (i as f32 / 4.0 - 1.0, j as f32 / 4.0 - 1.0);
            positions.push(Vec3::new(x, 0.3 * (2.0 * x).sin() * (1.5 * z).cos(), z));
        }
    }
    let mut triangles = Vec::new();
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let v = j * n + i;
            triangles.push([v, v + n, v + 1]);
            triangles.push([v + 1, v + n, v + n + 1]);
        }
    }
    (positions, triangles)
}

/// Normals that are not the averaged ones, so `normals = "file"` shows them.
fn tilted_normals(positions: &[Vec3]) -> Vec<Vec3> {
    positions.iter().map(|p| Vec3::new(p.x, 2.0, p.z * 0.5).normalize()).collect()
}

fn obj_text(positions: &[Vec3], triangles: &[[u32; 3]]) -> String {
    let mut text = String::new();
    for p in positions {
        writeln!(text, "v {:?} {:?} {:?}", p.x, p.y, p.z).unwrap();
    }
    for t in triangles {
        writeln!(text, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1).unwrap();
    }
    text
}

fn ply_text(positions: &[Vec3], normals: &[Vec3], triangles: &[[u32; 3]]) -> String {
    let mut text = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n\
         property float nx\nproperty float ny\nproperty float nz\nelement face {}\n\
         property list uchar int vertex_indices\nend_header\n",
        positions.len(),
        triangles.len()
    );
    for (p, n) in positions.iter().zip(normals) {
        writeln!(text, "{:?} {:?} {:?} {:?} {:?} {:?}", p.x, p.y, p.z, n.x, n.y, n.z).unwrap();
    }
    for t in triangles {
        writeln!(text, "3 {} {} {}", t[0], t[1], t[2]).unwrap();
    }
    text
}

/// A small lit scene of one object with `shape`, `normals` and `crease`.
fn scene_of(shape: Shape, normals: NormalMode, crease: Option<f32>) -> Scene {
    let mut scene = Scene::new();
    scene.image = ImageSettings { width: 96, height: 72, samples: 4, ..ImageSettings::DEFAULT };
    scene.camera.eye = Vec3::new(1.5, 2.0, 2.5);
    scene.camera.target = Vec3::ZERO;
    scene.lights.push(Light::ambient(Vec3::splat(0.1)));
    scene.lights.push(Light::point(Vec3::new(-2.0, 3.0, 1.5), Vec3::splat(0.9)));
    scene.materials.insert("m".into(), Material { ks: 0.6, shininess: 20.0, ..Material::DEFAULT });
    let object = Object { material: Some("m".into()), normals, crease_angle_deg: crease, ..Object::new(shape) };
    scene.objects.push(object);
    scene
}

fn pixels(scene: &Scene) -> Vec<u8> {
    render_scene(scene).pixels
}

#[test]
fn arrays_render_like_the_same_obj_file() {
    let dir = Scratch::new();
    let (positions, triangles) = wavy();
    let file = dir.write("wavy.obj", obj_text(&positions, &triangles));
    let arrays = Shape::arrays(MeshArrays::from_triangles(positions, triangles).unwrap());
    for (normals, crease) in [(NormalMode::Average, None), (NormalMode::Angle, Some(20.0)), (NormalMode::Flat, None)] {
        let from_file = pixels(&scene_of(Shape::Mesh { file: file.clone() }, normals, crease));
        let from_arrays = pixels(&scene_of(arrays.clone(), normals, crease));
        let lit = from_file.chunks(3).filter(|p| p.iter().any(|&c| c > 60)).count();
        assert!(lit > 500, "the mesh covers only {lit} bright pixels");
        assert!(from_file == from_arrays, "{normals:?}: arrays and OBJ differ");
    }
}

#[test]
fn arrays_with_normals_render_like_the_same_ply_file() {
    let dir = Scratch::new();
    let (positions, triangles) = wavy();
    let normals = tilted_normals(&positions);
    let file = dir.write("wavy.ply", ply_text(&positions, &normals, &triangles));
    let arrays = MeshArrays::new(positions, triangles, normals, Vec::new(), Vec::new()).unwrap();
    let arrays = Shape::arrays(arrays);
    let from_file = pixels(&scene_of(Shape::Mesh { file }, NormalMode::File, None));
    assert!(from_file == pixels(&scene_of(arrays.clone(), NormalMode::File, None)), "arrays and PLY differ");
    // The given normals are used: averaged ones give another picture.
    assert!(from_file != pixels(&scene_of(arrays, NormalMode::Average, None)));
}

#[test]
fn inline_arrays_in_a_scene_file_are_the_arrays_built_in_code() {
    let text = r#"
[[objects]]
shape = "mesh"
positions = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
triangles = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
vertex_normals = [[0, -1, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
uvs = [[0, 0], [1, 0], [0, 1], [1, 1]]
vertex_colors = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.5, 0.5, 0.5]]
normals = "file"
"#;
    let scene = parse_scene(text, SceneFormat::Toml, Path::new("/b"), "s.toml", &[]).unwrap();
    let expected = MeshArrays::new(
        vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
        vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        vec![Vec3::NEG_Y, Vec3::X, Vec3::Y, Vec3::Z],
        vec![Vec2::ZERO, Vec2::X, Vec2::Y, Vec2::ONE],
        vec![Vec3::X, Vec3::Y, Vec3::Z, Vec3::splat(0.5)],
    )
    .unwrap();
    assert_eq!(scene.objects[0].shape, Shape::arrays(expected));
    assert_eq!(scene.objects[0].normals, NormalMode::File);
}

#[test]
fn vertex_colours_follow_their_vertices_through_the_normals() {
    let (positions, triangles) = wavy();
    let colors: Vec<Vec3> = positions.iter().map(|p| Vec3::new(p.x + 1.0, p.y + 1.0, p.z + 1.0) / 2.0).collect();
    let arrays = MeshArrays::new(positions.clone(), triangles, Vec::new(), Vec::new(), colors).unwrap();
    let shape = Shape::arrays(arrays);
    for (mode, crease) in [(NormalMode::Average, None), (NormalMode::Average, Some(10.0)), (NormalMode::Flat, None)] {
        let mesh = build_shape(&shape, mode, crease).unwrap();
        assert_eq!(mesh.colors.len(), mesh.positions.len(), "{mode:?}");
        for (p, c) in mesh.positions.iter().zip(&mesh.colors) {
            assert_eq!(*c, Vec3::new(p.x + 1.0, p.y + 1.0, p.z + 1.0) / 2.0);
        }
    }
    // Flat normals split every vertex: far more vertices, each still coloured.
    assert!(build_shape(&shape, NormalMode::Flat, None).unwrap().positions.len() > positions.len());
}

/// The reason of `MeshArrays::new`'s error, and the error itself.
fn bad(positions: Vec<Vec3>, triangles: Vec<[u32; 3]>, normals: Vec<Vec3>, colors: Vec<Vec3>) -> String {
    let e = MeshArrays::new(positions, triangles, normals, Vec::new(), colors).unwrap_err().to_string();
    assert!(!e.contains('\n') && e.starts_with("mesh arrays: "), "{e}");
    e
}

const TRI: [Vec3; 3] = [Vec3::ZERO, Vec3::X, Vec3::Y];

#[test]
fn bad_arrays_are_one_line_errors() {
    let e = bad(TRI.to_vec(), vec![[0, 1, 5]], vec![], vec![]);
    assert_eq!(e, "mesh arrays: `triangles.0.2` = 5: there is no vertex 5 (the mesh has 3 positions, 0..=2)");
    let e = bad(vec![Vec3::ZERO, Vec3::new(1.0, 0.0, f32::NAN), Vec3::Y], vec![[0, 1, 2]], vec![], vec![]);
    assert_eq!(e, "mesh arrays: `positions.1.2` is NaN: numbers must be finite");
    let e = bad(TRI.to_vec(), vec![[0, 1, 2]], vec![Vec3::Y; 2], vec![]);
    assert_eq!(e, "mesh arrays: `vertex_normals` has 2 items for 3 positions: give one per position, or none");
    let e = bad(TRI.to_vec(), vec![[0, 1, 2]], vec![Vec3::Y, Vec3::ZERO, Vec3::Y], vec![]);
    assert!(e.contains("`vertex_normals.1` is zero"), "{e}");
    let e = bad(TRI.to_vec(), vec![[0, 1, 1]], vec![], vec![]);
    assert!(e.contains("`triangles.0` = [0, 1, 1] repeats a vertex"), "{e}");
    let e = bad(TRI.to_vec(), vec![], vec![], vec![]);
    assert!(e.contains("`triangles` is empty"), "{e}");
    let e = bad(TRI.to_vec(), vec![[0, 1, 2]], vec![], vec![Vec3::ONE, Vec3::ONE, Vec3::new(0.0, -1.0, 0.0)]);
    assert_eq!(e, "mesh arrays: `vertex_colors.2.1` must be >= 0, got -1");
}

fn parse_error(text: &str) -> (String, String) {
    match parse_scene(text, SceneFormat::Toml, Path::new("/b"), "s.toml", &[]).unwrap_err() {
        Error::Scene { where_, why } => (where_, why),
        other => panic!("{other}"),
    }
}

#[test]
fn bad_inline_arrays_name_the_line_and_the_same_reason() {
    let head = "[[objects]]\nshape = \"mesh\"\npositions = [\n  [0, 0, 0],\n  [1, 0, 0],\n  [0, 1, 0],\n]\n";
    let (at, why) = parse_error(&format!("{head}triangles = [\n  [0, 1, 2],\n  [0, 1, 5],\n]\n"));
    assert_eq!(at, "s.toml line 10");
    let in_code = bad(TRI.to_vec(), vec![[0, 1, 2], [0, 1, 5]], vec![], vec![]);
    assert_eq!(why, in_code.replace("mesh arrays: `", "`objects.0."));
    let (at, why) = parse_error(&format!("{head}triangles = [[0, 1, 2]]\nvertex_normals = [[0, 1, 0]]\n"));
    assert_eq!(
        (at.as_str(), why.as_str()),
        ("s.toml line 9", "`objects.0.vertex_normals` has 1 items for 3 positions: give one per position, or none")
    );
    let (at, why) = parse_error(&format!("{head}triangles = [[0, -1, 2]]\n"));
    assert_eq!(at, "s.toml line 8");
    assert!(why.starts_with("`objects.0.triangles.0.1` = -1: there is no vertex -1"), "{why}");
    let (_, why) = parse_error("[[objects]]\nshape = \"mesh\"\npositions = [[0, 0, nan]]\ntriangles = [[0, 0, 0]]");
    assert_eq!(why, "`objects.0.positions.0.2` is NaN: numbers must be finite");
    let (at, why) = parse_error(&format!("{head}file = \"a.obj\"\n"));
    assert_eq!(at, "s.toml line 3");
    assert!(why.contains("a mesh is a `file` or arrays"), "{why}");
    let (_, why) = parse_error(head);
    assert!(why.contains("missing key `triangles`"), "{why}");
}
