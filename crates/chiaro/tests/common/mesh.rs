//! Model files loaded, or refused, by `chiaro::import`; triangles of meshes.

use chiaro::geometry::TriMesh;
use chiaro::import::load_mesh;
use glam::Vec3;
use std::path::Path;

/// The mesh of the model file at `path`, which must load.
pub fn load_model(path: &Path) -> TriMesh {
    load_mesh(path).unwrap_or_else(|e| panic!("{} should load: {e}", path.display()))
}

/// The error message of a load that must fail: one line naming the file (printed too).
pub fn load_err(path: &Path) -> String {
    match load_mesh(path) {
        Ok(m) => {
            panic!("{} loaded ({} triangles) but should fail", path.display(), m.triangles.len())
        }
        Err(e) => {
            let msg = e.to_string();
            println!("{msg}");
            let name = path.file_name().unwrap().to_string_lossy();
            assert!(msg.contains(&*name), "{msg:?} should name the file {name:?}");
            assert!(!msg.contains('\n'), "{msg:?} should be one line");
            msg
        }
    }
}

/// The corner positions of triangle `t`.
pub fn corners(mesh: &TriMesh, t: usize) -> [Vec3; 3] {
    mesh.triangles[t].map(|i| mesh.positions[i as usize])
}
