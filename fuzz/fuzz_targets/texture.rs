//! A PNG or JPEG texture (the extension follows the content), loaded by the
//! texture API and sampled at a few points with each filter.
#![no_main]

use chiaro::geometry::TextureSource;
use chiaro::scene::TextureFilter;
use chiaro::texture::{ColorSpace, Sampler, Texture, MAX_TEXTURE_SIDE, MAX_TEXTURE_TEXELS};
use chiaro_fuzz::input_file;
use glam::Vec2;
use image::ImageReader;
use libfuzzer_sys::fuzz_target;
use std::io::Cursor;

/// Images within the library's limits but large enough to make an iteration
/// slow (up to 8192 x 8192 texels) are skipped; the ones over the limits are
/// still loaded, to check that they are refused.
const FUZZ_MAX_TEXELS: u64 = 1 << 20;

fn too_slow(data: &[u8]) -> bool {
    let reader = ImageReader::new(Cursor::new(data)).with_guessed_format();
    let Ok(Ok((w, h))) = reader.map(|r| r.into_dimensions()) else { return false };
    let texels = w as u64 * h as u64;
    let within = w <= MAX_TEXTURE_SIDE && h <= MAX_TEXTURE_SIDE && texels <= MAX_TEXTURE_TEXELS;
    within && texels > FUZZ_MAX_TEXELS
}

fuzz_target!(|data: &[u8]| {
    if too_slow(data) {
        return;
    }
    let name = if data.starts_with(b"\x89PNG") { "texture.png" } else { "texture.jpg" };
    let (_dir, path) = input_file(name, data);
    let space = if data.len() % 2 == 0 { ColorSpace::Srgb } else { ColorSpace::Linear };
    let Ok(texture) = Texture::load(&TextureSource::File(path), space) else { return };
    for filter in [TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear] {
        let sampler = Sampler { filter, anisotropy: 4, ..Sampler::default() };
        for (uv, d) in [(0.5, 0.001), (-3.25, 0.3), (1.0, 40.0)] {
            let _ = texture.sample(&sampler, Vec2::splat(uv), Vec2::new(d, 0.0), Vec2::new(0.0, d * 0.5));
        }
    }
});
