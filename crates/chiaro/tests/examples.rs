//! The example scenes keep working: every `examples/*.toml` loads, renders
//! (small and with one sample, so the test is quick) and shows something —
//! a good part of the image differs from the same scene with no objects, and
//! it is shaded, not one flat colour.

mod common;

use chiaro::scene::load_scene;
use chiaro::Renderer;
use chiaro::RgbImage;
use common::image::{colours, differing_pixels};
use common::{repo, toml_files};
use std::path::{Path, PathBuf};

/// Small and fast: what CI can afford for every example.
const QUICK: [&str; 3] = ["image.width=160", "image.height=120", "image.samples=1"];
/// At least this fraction of the pixels must show an object.
const MIN_COVERED_FRACTION: f64 = 0.05;
/// And the image must hold at least this many distinct colours (shading).
const MIN_DISTINCT_COLOURS: usize = 32;

fn examples_dir() -> PathBuf {
    repo().join("examples")
}

fn render(path: &Path, extra: &[&str]) -> Result<RgbImage, String> {
    let overrides: Vec<String> = QUICK.iter().chain(extra).map(|s| s.to_string()).collect();
    let scene = load_scene(path, &overrides).map_err(|e| e.to_string())?;
    Ok(Renderer::new(&scene).map_err(|e| e.to_string())?.render().map_err(|e| e.to_string())?.0)
}

/// What is wrong with the example at `path`, if anything.
fn check(path: &Path) -> Result<(), String> {
    let image = render(path, &[])?;
    // Without objects, section planes would name objects that do not exist.
    let empty = render(path, &["objects=[]", "sections=[]"])?;
    let covered = differing_pixels(&image, &empty, 0);
    let fraction = covered as f64 / (image.width * image.height) as f64;
    if fraction < MIN_COVERED_FRACTION {
        return Err(format!("only {:.1}% of the pixels show an object (want >= {:.0}%)", fraction * 100.0, MIN_COVERED_FRACTION * 100.0));
    }
    let colours = colours(&image, |_| true);
    if colours.len() < MIN_DISTINCT_COLOURS {
        return Err(format!("only {} distinct colours (want >= {MIN_DISTINCT_COLOURS})", colours.len()));
    }
    Ok(())
}

#[test]
fn every_example_renders_something() {
    let scenes = toml_files(&examples_dir());
    assert!(!scenes.is_empty(), "no scenes in {}", examples_dir().display());
    let failures: Vec<String> =
        scenes.iter().filter_map(|p| check(p).err().map(|e| format!("{}: {e}", p.file_name().unwrap().to_string_lossy()))).collect();
    assert!(failures.is_empty(), "{} of {} examples fail:\n{}", failures.len(), scenes.len(), failures.join("\n"));
}
