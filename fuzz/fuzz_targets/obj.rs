//! OBJ with an MTL beside it: the input is the OBJ text, a NUL, the MTL text.
//! The MTL is written under the name of the OBJ's first `mtllib` when that is
//! a plain file name (so real models work as seeds), else as `model.mtl`.
#![no_main]

use chiaro::geometry::compute_normals;
use chiaro::import::{load_mesh_with_warnings, mesh_info};
use chiaro::scene::NormalMode;
use chiaro_fuzz::{scratch, split, write};
use libfuzzer_sys::fuzz_target;

fn mtl_name(obj: &[u8]) -> Option<String> {
    let text = String::from_utf8_lossy(obj);
    let name = text.lines().find_map(|l| l.trim().strip_prefix("mtllib "))?.trim();
    let plain = !name.is_empty()
        && name.len() < 64
        && name.bytes().all(|b| b.is_ascii_alphanumeric() || b"._-".contains(&b))
        && !name.starts_with('.')
        && name.to_ascii_lowercase().ends_with(".mtl");
    plain.then(|| name.to_string())
}

fuzz_target!(|data: &[u8]| {
    let parts = split(data, 2);
    let obj = parts[0];
    let dir = scratch();
    let path = write(dir.path(), "model.obj", obj);
    if let Some(mtl) = parts.get(1) {
        let name = mtl_name(obj).unwrap_or_else(|| "model.mtl".to_string());
        write(dir.path(), &name, mtl);
    }
    if let Ok((mesh, _warnings)) = load_mesh_with_warnings(&path) {
        let _ = mesh_info(&mesh);
        let _ = compute_normals(&mesh, NormalMode::Angle, Some(40.0));
    }
});
