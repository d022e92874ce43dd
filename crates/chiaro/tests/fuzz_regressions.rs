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
