//! Inputs that the fuzz targets (fuzz/, `cargo +nightly fuzz`) found to
//! crash, hang or exhaust memory, minimised into tests/data/fuzz/. Each goes
//! through the same API as its target and must end, without a panic, in an
//! `Ok` or a one-line `Err`.

use chiaro::geometry::compute_normals;
use chiaro::import::load_mesh;
use chiaro::scene::NormalMode;
use std::path::PathBuf;
use std::sync::mpsc;
use std::time::Duration;

fn fuzz_file(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz").join(name)
}

/// Runs `work` on its own thread and fails if it takes longer than `limit`
/// (the fuzzer's finding was a hang), instead of hanging the test run.
fn within<T: Send + 'static>(limit: Duration, work: impl FnOnce() -> T + Send + 'static) -> T {
    let (send, receive) = mpsc::channel();
    std::thread::spawn(move || send.send(work()));
    receive.recv_timeout(limit).expect("finishes in time (it hung before the fix)")
}

/// gltf target, a timeout: an index accessor without a bufferView (all
/// zeros, as the spec says) made 200 000 zero-area triangles at one vertex,
/// and creased normals cost the square of that vertex's 600 000 corners.
#[test]
fn many_degenerate_triangles_at_one_vertex_get_normals_in_linear_time() {
    let mesh = load_mesh(&fuzz_file("degenerate_fan.gltf")).expect("a valid, if degenerate, glTF");
    assert_eq!(mesh.triangles.len(), 200_000);
    let normals = within(Duration::from_secs(60), move || {
        let creased = compute_normals(&mesh, NormalMode::Area, Some(40.0));
        let smooth = compute_normals(&mesh, NormalMode::Average, Some(120.0));
        (creased.normals.len(), smooth.normals.len())
    });
    assert!(normals.0 > 0 && normals.1 > 0);
}

/// Found by the `raster` fuzz target: edges drawn over a mesh with a corner
/// at y = −1.7e38. Clipping its edges to the view left an end whose screen
/// position rounded far off the image, its step count saturated, and the
/// frame's count of edge steps overflowed: an index out of bounds. Now such
/// a segment is dropped, and the frame renders.
#[test]
#[allow(clippy::excessive_precision)] // the fuzz input's floats (subnormals among them) as it holds them
fn an_edge_to_a_corner_at_minus_1e38_does_not_overflow_the_edge_steps() {
    use chiaro::scene::{EdgeModes, ImageSettings, Light, MeshArrays, Object, Scene, Shape};
    use glam::Vec3;
    let corners = [
        [4.0, 0.0, 0.2],
        [0.0, 0.0, 1.0],
        [2.802_597e-45, 0.1, 0.0],
        [0.0, 10.0, 0.0],
        [5.831_554e-39, -1.701_411_8e38, 2.350_988_6e-38],
        [0.0, 1.363_183e-41, -7.282_268e-41],
        [1.864_260_6e-38, 0.0, 2.336_245e-41],
        [0.0, 1.175_523e-38, 0.0],
        [0.0, -1.0, 1.0],
    ];
    let positions: Vec<Vec3> = corners.iter().map(|&c| Vec3::from_array(c)).collect();
    let mesh = MeshArrays::from_triangles(positions, vec![[0, 1, 2], [3, 4, 5], [6, 7, 8]]).unwrap();
    let mut scene = Scene::new();
    scene.image = ImageSettings { width: 32, height: 32, samples: 1, ..ImageSettings::DEFAULT };
    scene.camera.eye = Vec3::new(2.514_494e-29, 0.5, 1.0);
    scene.camera.target = Vec3::ZERO;
    scene.lights.push(Light::ambient(Vec3::splat(0.1)));
    scene.lights.push(Light::point(Vec3::new(2.0, 3.0, 4.0), Vec3::splat(0.9)));
    scene.render.lines.edges = EdgeModes::ALL.union(EdgeModes::FEATURE).union(EdgeModes::SILHOUETTE);
    scene.objects.push(Object::new(Shape::arrays(mesh)));
    let renderer = chiaro::Renderer::with_threads(&scene, 1).expect("the scene is valid");
    renderer.render().expect("renders");
}
