//! Golden images: every scene in tests/scenes is rendered and compared with
//! tests/golden/NAME.png, per channel with a tolerance, counting the pixels
//! that differ. A failure writes expected | diff | actual to
//! target/golden-failures/NAME.png. `CHIARO_BLESS=1 cargo test --test golden`
//! re-blesses (look at every image before committing it).

mod common;

use chiaro::output::write_png;
use chiaro::scene::load_scene;
use chiaro::Renderer;
use chiaro::RgbImage;
use common::image::differing_pixels;
use common::{repo, toml_files};
use std::path::{Path, PathBuf};

/// Largest per-channel difference that still counts as equal (of 255).
const CHANNEL_TOLERANCE: u8 = 3;
/// Fraction of pixels allowed to differ by more than the tolerance.
const MAX_DIFFERING_FRACTION: f64 = 0.002;

fn read_png(path: &Path) -> Option<RgbImage> {
    let img = image::open(path).ok()?.to_rgb8();
    Some(RgbImage { width: img.width(), height: img.height(), pixels: img.into_raw() })
}

/// expected | diff (differences ×8 on black) | actual, side by side.
fn triptych(expected: &RgbImage, actual: &RgbImage) -> RgbImage {
    let (w, h) = (actual.width as usize, actual.height as usize);
    let mut pixels = vec![0u8; w * 3 * h * 3];
    for y in 0..h {
        for x in 0..w {
            for c in 0..3 {
                let i = (y * w + x) * 3 + c;
                let (e, a) = (expected.pixels.get(i).copied().unwrap_or(0), actual.pixels[i]);
                let row = y * w * 3 * 3;
                pixels[row + x * 3 + c] = e;
                pixels[row + (w + x) * 3 + c] = (e.abs_diff(a) as u32 * 8).min(255) as u8;
                pixels[row + (2 * w + x) * 3 + c] = a;
            }
        }
    }
    RgbImage { width: (w * 3) as u32, height: h as u32, pixels }
}

fn check(name: &str, scene_path: &Path) -> Result<(), String> {
    let scene = load_scene(scene_path, &[]).map_err(|e| format!("{name}: {e}"))?;
    let (actual, _) = Renderer::new(&scene).map_err(|e| format!("{name}: {e}"))?.render().map_err(|e| format!("{name}: {e}"))?;
    let golden = repo().join("tests/golden").join(format!("{name}.png"));
    if std::env::var_os("CHIARO_BLESS").is_some() {
        write_png(&actual, &golden).map_err(|e| e.to_string())?;
        return Ok(());
    }
    let expected = read_png(&golden).ok_or_else(|| format!("{name}: no golden image {}", golden.display()))?;
    let same_size = expected.width == actual.width && expected.height == actual.height;
    // Pixels whose largest channel difference exceeds the tolerance.
    let differing = if same_size { differing_pixels(&expected, &actual, CHANNEL_TOLERANCE) } else { usize::MAX };
    let allowed = (MAX_DIFFERING_FRACTION * (actual.width * actual.height) as f64) as usize;
    if differing <= allowed {
        return Ok(());
    }
    let dir = repo().join("target/golden-failures");
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let out = dir.join(format!("{name}.png"));
    if same_size {
        write_png(&triptych(&expected, &actual), &out).map_err(|e| e.to_string())?;
    } else {
        write_png(&actual, &out).map_err(|e| e.to_string())?;
    }
    Err(format!("{name}: {differing} pixels differ by more than {CHANNEL_TOLERANCE}/255 (allowed {allowed}); see {}", out.display()))
}

#[test]
fn golden_images() {
    let dir = repo().join("tests/scenes");
    let scenes: Vec<PathBuf> = toml_files(&dir);
    assert!(!scenes.is_empty(), "no scenes in {}", dir.display());
    let failures: Vec<String> = scenes.iter().filter_map(|p| check(&p.file_stem().unwrap().to_string_lossy(), p).err()).collect();
    assert!(failures.is_empty(), "{} of {} golden images differ:\n{}", failures.len(), scenes.len(), failures.join("\n"));
}
