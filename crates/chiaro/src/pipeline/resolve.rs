//! Resolve: consumes the shaded samples of a pixel; produces its 8-bit
//! RGB value — each sample clamped to [0, 1] (eq. 7 output is min(I, 1)),
//! averaged in linear light, then encoded linearly or with the sRGB curve.

use crate::scene::OutputEncoding;
use glam::Vec3;

/// Clamps one sample's intensity to the displayable range: min(I, 1).
#[inline]
pub fn clamp_sample(c: Vec3) -> Vec3 {
    c.clamp(Vec3::ZERO, Vec3::ONE)
}

/// Encodes a linear value in [0, 1] as 8 bits, rounding to nearest.
#[inline]
pub fn encode(c: Vec3, output: OutputEncoding) -> [u8; 3] {
    let c = match output {
        OutputEncoding::Linear => c,
        OutputEncoding::Srgb => Vec3::new(srgb(c.x), srgb(c.y), srgb(c.z)),
    };
    let q = (c * 255.0 + Vec3::splat(0.5)).clamp(Vec3::ZERO, Vec3::splat(255.0));
    [q.x as u8, q.y as u8, q.z as u8]
}

/// The sRGB transfer curve: 12.92·c below 0.0031308, else 1.055·c^(1/2.4) − 0.055.
#[inline]
fn srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}
