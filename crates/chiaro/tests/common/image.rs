//! Pixels of rendered images and comparisons of images.

use chiaro::RgbImage;
use glam::{Vec2, Vec3};
use std::ops::Range;

/// The pixel at (x, y) in [0, 1] per channel.
pub fn pixel(img: &RgbImage, x: u32, y: u32) -> Vec3 {
    let i = ((y * img.width + x) * 3) as usize;
    Vec3::new(img.pixels[i] as f32, img.pixels[i + 1] as f32, img.pixels[i + 2] as f32) / 255.0
}

/// The pixel holding image point `p` (in pixels), in [0, 1] per channel.
pub fn pixel_at(img: &RgbImage, p: Vec2) -> Vec3 {
    pixel(img, p.x as u32, p.y as u32)
}

/// The 8-bit red channel at (x, y).
pub fn red(img: &RgbImage, x: u32, y: u32) -> u8 {
    img.pixels[((y * img.width + x) * 3) as usize]
}

/// The 8-bit channels at (x, y).
pub fn rgb(img: &RgbImage, x: u32, y: u32) -> [u8; 3] {
    let i = ((y * img.width + x) * 3) as usize;
    [img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]]
}

/// round(255·v), the 8-bit value a linear intensity v in [0, 1] is written as.
pub fn level(v: f32) -> u8 {
    (255.0 * v + 0.5).floor() as u8
}

/// How many pixels satisfy `keep`.
pub fn count_pixels(img: &RgbImage, keep: impl Fn([u8; 3]) -> bool) -> usize {
    img.pixels.chunks(3).filter(|p| keep([p[0], p[1], p[2]])).count()
}

/// The distinct colours of the pixels that satisfy `keep`, sorted.
pub fn colours(img: &RgbImage, keep: impl Fn([u8; 3]) -> bool) -> Vec<[u8; 3]> {
    let mut colours: Vec<[u8; 3]> = img.pixels.chunks(3).map(|p| [p[0], p[1], p[2]]).filter(|p| keep(*p)).collect();
    colours.sort_unstable();
    colours.dedup();
    colours
}

/// How many bytes (channels) of `a` and `b` differ by more than `tolerance`.
pub fn differing_channels(a: &[u8], b: &[u8], tolerance: u8) -> usize {
    a.iter().zip(b).filter(|(x, y)| x.abs_diff(**y) > tolerance).count()
}

/// How many pixels of `a` and `b` differ by more than `tolerance` in some channel.
pub fn differing_pixels(a: &RgbImage, b: &RgbImage, tolerance: u8) -> usize {
    a.pixels.chunks(3).zip(b.pixels.chunks(3)).filter(|(p, q)| p.iter().zip(q.iter()).any(|(x, y)| x.abs_diff(*y) > tolerance)).count()
}

/// How many pixels have a red channel in `partial`, and the mean red in [0, 1].
pub fn red_stats(img: &RgbImage, partial: Range<u8>) -> (usize, f64) {
    let reds: Vec<u8> = img.pixels.chunks(3).map(|p| p[0]).collect();
    let count = reds.iter().filter(|r| partial.contains(r)).count();
    (count, reds.iter().map(|&r| r as f64 / 255.0).sum::<f64>() / reds.len() as f64)
}
