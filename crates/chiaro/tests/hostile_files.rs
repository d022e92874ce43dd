//! Files that try to make chiaro read forever or outside a model's folder are
//! refused with one line, before anything is read: special files (devices,
//! FIFOs) named as scenes, patch files, models, glTF buffers or textures;
//! glTF URIs that climb out of the model's folder; buffers longer than their
//! byteLength. And polygon faces cover exactly their own area, concave or not.

mod common;

use chiaro::geometry::TriMesh;
use chiaro::import::load_mesh;
use chiaro::scene::load_scene;
use common::mesh::corners;
use common::{one_line_error, Scratch};
use std::path::Path;

/// A named pipe at `path`: opening it for reading would wait for a writer.
fn fifo(path: &Path) {
    let status = std::process::Command::new("mkfifo").arg(path).status().expect("mkfifo runs");
    assert!(status.success(), "mkfifo {}", path.display());
}

#[test]
fn special_files_are_refused_as_scenes_patches_and_models() {
    let dir = Scratch::new();
    one_line_error(load_scene(Path::new("/dev/zero.toml"), &[]), &["not found"]);
    let scene_fifo = dir.path("pipe.toml");
    fifo(&scene_fifo);
    one_line_error(load_scene(&scene_fifo, &[]), &["pipe.toml", "not a regular file"]);
    let model_fifo = dir.path("pipe.stl");
    fifo(&model_fifo);
    one_line_error(load_mesh(&model_fifo), &["pipe.stl", "not a regular file"]);
    let patch_fifo = dir.path("pipe.bpt");
    fifo(&patch_fifo);
    let scene = dir.write("patches.toml", "[[objects]]\nshape = \"bezier\"\nfile = \"pipe.bpt\"\n");
    let loaded = load_scene(&scene, &[]).expect("the scene itself is fine");
    one_line_error(chiaro::Renderer::new(&loaded), &["pipe.bpt", "not a regular file"]);
    let texture_fifo = dir.path("pipe.png");
    fifo(&texture_fifo);
    let scene = dir.write("texture.toml", "[materials.m]\ntexture = \"pipe.png\"\n[[objects]]\nshape = \"sphere\"\nmaterial = \"m\"\n");
    let loaded = load_scene(&scene, &[]).expect("the scene itself is fine");
    one_line_error(chiaro::Renderer::new(&loaded), &["pipe.png", "not a regular file"]);
}

#[test]
fn a_scene_file_over_its_size_limit_is_refused_before_it_is_read() {
    let dir = Scratch::new();
    let big = dir.path("big.toml");
    let file = std::fs::File::create(&big).unwrap();
    file.set_len(chiaro::scene::limits::MAX_SCENE_FILE_BYTES + 1).unwrap();
    one_line_error(load_scene(&big, &[]), &["big.toml", "over the limit", "MAX_SCENE_FILE_BYTES"]);
}

/// A glTF document with one triangle whose only buffer has `uri`, of
/// `length` bytes: 3 positions (36 bytes) and 3 u16 indices (6, padded to 8).
fn gltf_with_buffer(uri: &str, length: usize) -> String {
    format!(
        r#"{{"asset": {{"version": "2.0"}},
  "buffers": [{{"uri": "{uri}", "byteLength": {length}}}],
  "bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": 6}}],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}},
    {{"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1}}]}}],
  "nodes": [{{"mesh": 0}}], "scenes": [{{"nodes": [0]}}], "scene": 0}}"#
    )
}

/// The bytes of that buffer: the triangle (0,0,0), (1,0,0), (0,1,0).
fn triangle_buffer() -> Vec<u8> {
    let mut bytes: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0].iter().flat_map(|f| f.to_le_bytes()).collect();
    bytes.extend([0u16, 1, 2, 0].iter().flat_map(|i| i.to_le_bytes()));
    bytes
}

#[test]
fn gltf_buffers_are_read_only_from_regular_files_inside_the_models_folder() {
    let dir = Scratch::new();
    let sub = dir.path("model");
    dir.write("outside.bin", triangle_buffer());
    dir.write("model/tri.bin", triangle_buffer());
    let ok = dir.write("model/ok.gltf", gltf_with_buffer("tri.bin", 44));
    let mesh: TriMesh = load_mesh(&ok).expect("a buffer beside the model loads");
    assert_eq!(mesh.triangles.len(), 1);
    for (name, uri, why) in [
        ("zero.gltf", "/dev/zero", "not a relative path inside the model's folder"),
        ("up.gltf", "../outside.bin", "not a relative path inside the model's folder"),
        ("up2.gltf", "a/%2E%2E/%2E%2E/outside.bin", "not a relative path inside the model's folder"),
    ] {
        let path = dir.write(&format!("model/{name}"), gltf_with_buffer(uri, 44));
        one_line_error(load_mesh(&path), &[name, why]);
    }
    fifo(&sub.join("pipe.bin"));
    let path = dir.write("model/pipe.gltf", gltf_with_buffer("pipe.bin", 44));
    one_line_error(load_mesh(&path), &["pipe.bin", "not a regular file"]);
}

#[test]
fn a_gltf_buffer_file_is_read_only_up_to_its_byte_length() {
    let dir = Scratch::new();
    let mut long = triangle_buffer();
    long.resize(1 << 20, 0xAB);
    dir.write("long.bin", long);
    let path = dir.write("long.gltf", gltf_with_buffer("long.bin", 44));
    let mesh = load_mesh(&path).expect("a longer buffer file is fine");
    assert_eq!(mesh.positions.len(), 3);
    let path = dir.write("short.gltf", gltf_with_buffer("long.bin", 4 << 20));
    one_line_error(load_mesh(&path), &["fewer than its byteLength"]);
}

/// Σ signed areas (seen from +z) of the triangles, and the smallest one.
fn areas(mesh: &TriMesh) -> (f64, f64) {
    let each: Vec<f64> = (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = corners(mesh, t).map(|p| p.as_dvec3());
            (b - a).cross(c - a).z / 2.0
        })
        .collect();
    (each.iter().sum(), each.iter().copied().fold(f64::INFINITY, f64::min))
}

#[test]
fn concave_polygon_faces_of_obj_and_ply_cover_exactly_their_area() {
    let dir = Scratch::new();
    // An arrowhead of area 2, listed from a tip: a fan from there covers 4.
    let obj = "v 1 -1 0\nv 0 2 0\nv -1 -1 0\nv 0 0 0\nf 1 2 3 4\n";
    let ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
               element face 1\nproperty list uchar int vertex_indices\nend_header\n\
               1 -1 0\n0 2 0\n-1 -1 0\n0 0 0\n4 0 1 2 3\n";
    for path in [dir.write("arrow.obj", obj), dir.write("arrow.ply", ply)] {
        let mesh = load_mesh(&path).expect("the arrowhead loads");
        let (sum, smallest) = areas(&mesh);
        assert_eq!(mesh.triangles.len(), 2, "{}", path.display());
        assert!((sum - 2.0).abs() < 1e-6 && smallest > 0.0, "{}: area {sum}, smallest triangle {smallest}", path.display());
    }
}

/// What a message echoes of the input is escaped and shortened: one line,
/// no terminal codes, no 300-digit numbers, no 200 KB values or names.
#[test]
fn echoed_values_are_escaped_shortened_and_numbers_kept_short() {
    let long = "a".repeat(200_000);
    let cases: Vec<(String, &str)> = vec![
        ("camera.fov=1\n2".into(), "`1\\n2` is not a valid value"),
        ("camera.\u{1b}[31mfov=3".into(), "unknown key `\\u{1b}[31mfov`"),
        ("camera.fov=1e300".into(), "`camera.fov` = 1e300 is too large"),
        ("image.width=-1e-300".into(), "found the number -1e-300"),
        ("materials.blue.ka=-1e-30".into(), "got -1e-30"),
        (format!("camera.fov=\"{long}\""), "the string \"aaaa"),
        // Long names inside key paths and references keep their two ends.
        (format!("materials.{long}.ks=2"), "aaa…aaa"),
        (format!("objects.0.material=\"{long}\""), "aaa…aaa"),
    ];
    for (set, expected) in cases {
        let e = chiaro::demo_scene(std::slice::from_ref(&set)).expect_err("refused").to_string();
        assert!(e.contains(expected), "{set:?}: {e}");
        assert!(!e.chars().any(char::is_control), "{set:?}: control characters in {e:?}");
        assert!(e.len() < 1000, "{set:?}: {} bytes", e.len());
        assert!(!e.contains("00000000000"), "{set:?}: {e}");
    }
}

/// Deeply nested arrays are a clean error in JSON as in TOML, not a stack overflow.
#[test]
fn deeply_nested_scene_files_are_refused_with_one_line() {
    use chiaro::scene::{parse_scene, SceneFormat};
    let deep = 50_000;
    let cases = [
        (format!("{{\"a\": {}{}}}", "[".repeat(deep), "]".repeat(deep)), SceneFormat::Json, "nested deeper than 128"),
        (format!("a = {}{}", "[".repeat(deep), "]".repeat(deep)), SceneFormat::Toml, "recursion limit"),
    ];
    for (text, format, expected) in cases {
        let e = parse_scene(&text, format, Path::new("."), "deep", &[]).expect_err("refused").to_string();
        assert!(e.contains(expected) && !e.contains('\n'), "{e}");
    }
    // 128 levels are still read (and then refused for what they say).
    let fine = format!("{{\"a\": {}{}}}", "[".repeat(127), "]".repeat(127));
    let e = parse_scene(&fine, SceneFormat::Json, Path::new("."), "deep", &[]).expect_err("no key a").to_string();
    assert!(e.contains("unknown key `a`"), "{e}");
}

/// An object so far from the origin that f32 coordinates would collapse it
/// is refused with a reason, placed or moved there, instead of rendering
/// nothing; nearer, the same object renders.
#[test]
fn objects_too_far_for_32_bit_coordinates_are_refused() {
    let scene = |x: &str| {
        format!("[camera]\nfit = true\n[[lights]]\ntype = \"ambient\"\nintensity = [1, 1, 1]\n[[objects]]\nshape = \"sphere\"\nradius = 1.0\nposition = [{x}, 0, 0]\n")
    };
    let far = common::scene(&scene("1e8"), &[]);
    let e = chiaro::Renderer::new(&far).err().expect("refused").to_string();
    assert!(e.contains("objects.0") && e.contains("nearer the origin"), "{e}");
    let near = common::scene(&scene("1e4"), &[]);
    let mut r = chiaro::Renderer::new(&near).expect("renders at 1e4");
    let image = r.render().expect("renders").0;
    let lit = image.pixels.chunks(3).filter(|p| *p != &image.pixels[..3]).count();
    assert!(lit > 10_000, "the sphere fills the fitted view: {lit} pixels");
    let moved = r.set_object_transform(0, glam::Vec3::new(1e8, 0.0, 0.0), glam::Vec3::ZERO, glam::Vec3::ONE);
    assert!(moved.is_err_and(|e| e.to_string().contains("nearer the origin")));
    assert!(r.render().is_ok(), "the refused move left the renderer as it was");
}
