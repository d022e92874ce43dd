//! A short fixed-seed mutation run of the readers the mesh tests do not
//! cover (those are in import.rs and gltf.rs): Bézier patch files, PNG and
//! JPEG textures, and scenes in TOML and JSON with `--set` overrides. Each
//! valid file is mutated 40 times as a fuzzer would (`Lcg::mutate`); every
//! mutant must give a clean `Ok` or `Err`, never a panic or a hang, and
//! what reads is used (tessellated, sampled, rendered small). The cargo
//! fuzz targets in fuzz/ run the same readers for hours.

mod common;

use chiaro::geometry::{read_patches, TextureSource};
use chiaro::scene::{NormalMode, SceneFormat, Shape, TextureFilter};
use chiaro::shapes::build_shape;
use chiaro::texture::{ColorSpace, Sampler, Texture};
use chiaro::{parse_scene, Renderer};
use common::{data, repo, toml_files, Lcg, Scratch};
use glam::Vec2;

const ROUNDS: usize = 40;

/// `ROUNDS` mutants of each of `originals`, written to a scratch file named
/// `name` and given to `try_one`.
fn mutants(seed: u64, originals: &[Vec<u8>], name: &str, mut try_one: impl FnMut(&std::path::Path, &[u8])) {
    let dir = Scratch::new();
    let mut rng = Lcg(seed);
    for original in originals {
        for _ in 0..ROUNDS {
            let mut bytes = original.clone();
            rng.mutate(&mut bytes);
            let path = dir.write(name, &bytes);
            try_one(&path, &bytes);
        }
    }
}

#[test]
fn mutated_patch_files_read_or_fail_cleanly() {
    let originals = [std::fs::read(data().join("teapot/teapot")).unwrap(), std::fs::read(data().join("teapot/teapot.bpt")).unwrap()];
    let mut read = 0;
    mutants(5, &originals, "patches.bpt", |path, _| {
        if read_patches(path).is_ok() {
            read += 1;
            let shape = Shape::Bezier { file: path.to_path_buf(), segments: 2 };
            let _ = build_shape(&shape, NormalMode::Average, Some(60.0));
        }
    });
    eprintln!("{read} of {} mutated patch files read", originals.len() * ROUNDS);
    assert!(read > 0, "no mutant read: the run tried nothing but errors");
}

#[test]
fn mutated_textures_decode_or_fail_cleanly() {
    let originals: Vec<Vec<u8>> = ["textures/Piney.jpg", "textures/studs_height.png", "models/textured/mcguire_cube/default.png"]
        .iter()
        .map(|f| std::fs::read(data().join(f)).unwrap())
        .collect();
    let mut decoded = 0;
    mutants(9, &originals, "texture", |path, bytes| {
        let named = path.with_extension(if bytes.starts_with(b"\x89PNG") { "png" } else { "jpg" });
        std::fs::rename(path, &named).unwrap();
        if let Ok(texture) = Texture::load(&TextureSource::File(named), ColorSpace::Srgb) {
            decoded += 1;
            for filter in [TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear] {
                let sampler = Sampler { filter, anisotropy: 4, ..Sampler::default() };
                let c = texture.sample(&sampler, Vec2::new(0.3, -2.7), Vec2::new(0.05, 0.0), Vec2::new(0.0, 0.2));
                assert!(c.is_finite(), "a decoded texture samples to {c:?}");
            }
        }
    });
    eprintln!("{decoded} of {} mutated textures decoded", originals.len() * ROUNDS);
    assert!(decoded > 0, "no mutant decoded: the run tried nothing but errors");
}

#[test]
fn mutated_scenes_parse_or_fail_cleanly() {
    let scenes = repo().join("tests/scenes");
    let mut originals: Vec<(SceneFormat, Vec<u8>)> =
        toml_files(&scenes).iter().map(|p| (SceneFormat::Toml, std::fs::read(p).unwrap())).collect();
    originals.push((SceneFormat::Json, std::fs::read(scenes.join("parse/full.json")).unwrap()));
    let overrides = ["camera.fov=30", "objects.0.position=[1,2,3]", "image.samples=4", "render.shading=\"flat\"", "lights.0.intensity=2"];
    let (mut rng, mut parsed) = (Lcg(13), 0);
    for (format, original) in &originals {
        for _ in 0..ROUNDS / 4 {
            let mut bytes = original.clone();
            rng.mutate(&mut bytes);
            let set: Vec<String> = overrides.get(rng.below(2 * overrides.len())).map(|o| o.to_string()).into_iter().collect();
            let text = String::from_utf8_lossy(&bytes);
            // The scene's own folder: its models and textures are found.
            let Ok(mut scene) = parse_scene(&text, *format, &scenes, "mutant", &set) else { continue };
            parsed += 1;
            // Made small so a mutant that asks for much renders in a moment;
            // models are left out (the mesh readers have their own tests).
            scene.make_draft(16);
            if scene.objects.iter().any(|o| matches!(o.shape, Shape::Mesh { .. })) {
                continue;
            }
            if let Ok(renderer) = Renderer::with_threads(&scene, 1) {
                let _ = renderer.render();
            }
        }
    }
    eprintln!("{parsed} of {} mutated scenes parsed", originals.len() * ROUNDS / 4);
    assert!(parsed > originals.len(), "only {parsed} mutants parsed: the run tried little but errors");
}
