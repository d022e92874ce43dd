//! A .gltf model file, loaded by the mesh importer.
#![no_main]

use chiaro::geometry::compute_normals;
use chiaro::import::{load_mesh_with_warnings, mesh_info};
use chiaro::scene::NormalMode;
use chiaro_fuzz::input_file;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let (_dir, path) = input_file("model.gltf", data);
    if let Ok((mesh, _warnings)) = load_mesh_with_warnings(&path) {
        let _ = mesh_info(&mesh);
        let _ = compute_normals(&mesh, NormalMode::Area, Some(40.0));
    }
});
