//! Resolve: consumes a tile's shaded samples; produces its 8-bit RGB
//! pixels — each sample clamped to [0, 1] (eq. 7 output is min(I, 1)),
//! averaged in linear light, then encoded linearly or with the sRGB curve.

use super::buffers::TileBuffers;
use super::tile::{TileRect, COMPOSITED, NO_TRIANGLE};
use crate::frame::Target;
use crate::lanes::{F32x8, LANES};
use crate::scene::OutputEncoding;
use glam::Vec3;

/// Clamps one sample's intensity to the displayable range: min(I, 1).
#[inline(always)]
pub fn clamp_sample(c: Vec3) -> Vec3 {
    c.clamp(Vec3::ZERO, Vec3::ONE)
}

/// Resolves the tile into `buf.resolved` (linear RGB, rect-sized rows). In
/// a pixel, a sample takes the colour of the first sample its triangle
/// covers (only that one was shaded), its own when it was composited, or
/// the background.
#[inline(always)]
pub fn resolve_tile<const N: usize>(target: &Target, rect: &TileRect, buf: &mut TileBuffers) {
    let background = clamp_sample(target.background);
    let resolved = &mut buf.resolved;
    resolved.clear();
    for y in rect.y0..rect.y1 {
        let row = ((y - rect.y0) * rect.pitch) as usize;
        for x in rect.x0..rect.x1 {
            let base = (row + (x - rect.x0) as usize) * N;
            let ids = &buf.ids[base..base + N];
            let mut sum = Vec3::ZERO;
            for s in 0..N {
                sum += if ids[s] == NO_TRIANGLE {
                    background
                } else if N == 1 || ids[s] == COMPOSITED {
                    clamp_sample(buf.colors[base + s])
                } else {
                    let first = ids.iter().position(|&i| i == ids[s]).unwrap_or(s);
                    clamp_sample(buf.colors[base + first])
                };
            }
            let c = sum * (1.0 / N as f32);
            resolved.extend_from_slice(&[c.x, c.y, c.z]);
        }
    }
}

/// Fills `buf.resolved` with the background: a line view shows no surface.
pub fn resolve_background(target: &Target, rect: &TileRect, buf: &mut TileBuffers) {
    let c = clamp_sample(target.background).to_array();
    let pixels = ((rect.x1 - rect.x0) * (rect.y1 - rect.y0)) as usize;
    buf.resolved.clear();
    buf.resolved.extend(std::iter::repeat_n(c, pixels).flatten());
}

/// Encodes linear values in [0, 1] as 8 bits, rounding to nearest.
#[inline(always)]
pub fn encode(values: &[f32], output: OutputEncoding, out: &mut [u8]) {
    match output {
        OutputEncoding::Linear => quantize(values, out, |v| v),
        OutputEncoding::Srgb => quantize(values, out, srgb),
    }
}

/// q = ⌊255·f(v) + ½⌋ for v in [0, 1], eight values at a time.
#[inline(always)]
fn quantize(values: &[f32], out: &mut [u8], f: impl Fn(F32x8) -> F32x8) {
    let mut block = F32x8::ZERO;
    for (o, v) in out.chunks_mut(LANES).zip(values.chunks(LANES)) {
        block.0[..v.len()].copy_from_slice(v);
        let q = f(block) * F32x8::splat(255.0) + F32x8::splat(0.5);
        for (byte, &level) in o.iter_mut().zip(&q.0) {
            *byte = level.clamp(0.0, 255.0) as u8;
        }
    }
}

/// The sRGB transfer curve: 12.92·c up to 0.0031308, else 1.055·c^(1/2.4) − 0.055.
#[inline(always)]
fn srgb(c: F32x8) -> F32x8 {
    let curve = F32x8::splat(1.055) * c.powf(1.0 / 2.4) - F32x8::splat(0.055);
    F32x8::select(c.gt(F32x8::splat(0.003_130_8)), curve, c * F32x8::splat(12.92))
}
