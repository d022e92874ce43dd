//! A Bézier patch file (Newell or .bpt), read by the geometry API and
//! tessellated as a scene's `shape = "bezier"` object is.
#![no_main]

use chiaro::geometry::read_patches;
use chiaro::scene::{NormalMode, Shape};
use chiaro::shapes::build_shape;
use chiaro_fuzz::input_file;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let (_dir, path) = input_file("patches.bpt", data);
    if read_patches(&path).is_ok() {
        let normals = if data.len() % 2 == 0 { NormalMode::Exact } else { NormalMode::Average };
        let _ = build_shape(&Shape::Bezier { file: path, segments: 2 }, normals, Some(60.0));
    }
});
