//! Every SIMD path gives the golden scenes' pictures: each scene of
//! tests/scenes is rendered with the wide loops compiled for AVX2+FMA and
//! with the baseline ones (`chiaro::simd::force`), and the linear RGBA of
//! the two must be equal. (No formula is fused or reassociated differently
//! between the copies, so equal means bit for bit; the CI run of the suite
//! with `CHIARO_SIMD=baseline` checks the baseline against the goldens.)
//! One test only: forcing the instruction set is process-wide.

mod common;

use chiaro::scene::load_scene;
use chiaro::simd::{detected, force, Isa};
use chiaro::{PassSet, Renderer};
use common::{repo, toml_files};

/// The RGBA pass of the scene at `path`, on `isa`.
fn rgba_on(isa: Isa, renderer: &Renderer) -> Vec<[f32; 4]> {
    force(Some(isa));
    let (_, passes, _) = renderer.render_with_passes(PassSet { rgba: true, ..PassSet::default() }).expect("renders");
    force(None);
    passes.rgba.expect("asked for")
}

#[test]
fn wide_and_baseline_paths_render_every_golden_scene_alike() {
    if detected() == Isa::Baseline {
        eprintln!("this CPU has no AVX2+FMA: only the baseline path exists here");
    }
    let mut largest = 0.0f32;
    let scenes = toml_files(&repo().join("tests/scenes"));
    assert!(scenes.len() > 20, "the golden scenes are missing");
    for path in &scenes {
        let scene = load_scene(path, &[]).unwrap_or_else(|e| panic!("{e}"));
        let renderer = Renderer::new(&scene).unwrap_or_else(|e| panic!("{e}"));
        let (wide, base) = (rgba_on(Isa::Avx2Fma, &renderer), rgba_on(Isa::Baseline, &renderer));
        let diff = wide.iter().flatten().zip(base.iter().flatten()).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
        assert!(diff == 0.0, "{}: the paths differ by up to {diff} (linear)", path.display());
        largest = largest.max(diff);
    }
    eprintln!("{} scenes, largest difference between the paths: {largest}", scenes.len());
}
