//! A Toml scene: the input is the scene text, then up to two `--set`
//! overrides (PATH=VALUE), each after a NUL. A scene that parses is shrunk
//! (tiny image, coarse tessellation) and rendered.
#![no_main]

use chiaro::{parse_scene, Renderer, SceneFormat};
use chiaro_fuzz::{scratch, shrink, split};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let parts = split(data, 3);
    let text = String::from_utf8_lossy(parts[0]);
    let overrides: Vec<String> =
        parts[1..].iter().map(|p| String::from_utf8_lossy(p).into_owned()).collect();
    // An empty folder: relative model paths resolve here and find nothing.
    let dir = scratch();
    let Ok(mut scene) = parse_scene(&text, SceneFormat::Toml, dir.path(), "fuzz.toml", &overrides) else {
        return;
    };
    shrink(&mut scene);
    if let Ok(renderer) = Renderer::with_threads(&scene, 1) {
        let _ = renderer.render();
    }
});
