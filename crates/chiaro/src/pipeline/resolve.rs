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
    let width = (rect.x1 - rect.x0) as usize;
    let (resolved, ids, colors) = (&mut buf.resolved, &buf.ids, &buf.colors);
    resolved.resize(3 * width * (rect.y1 - rect.y0) as usize, 0.0);
    for (r, out_row) in resolved.chunks_exact_mut(3 * width).enumerate() {
        let row = r * rect.pitch as usize;
        for (x, out) in out_row.chunks_exact_mut(3).enumerate() {
            let base = (row + x) * N;
            let ids = &ids[base..base + N];
            let mut sum = Vec3::ZERO;
            for s in 0..N {
                sum += if ids[s] == NO_TRIANGLE {
                    background
                } else if N == 1 || ids[s] == COMPOSITED {
                    clamp_sample(colors[base + s])
                } else {
                    let first = ids.iter().position(|&i| i == ids[s]).unwrap_or(s);
                    clamp_sample(colors[base + first])
                };
            }
            out.copy_from_slice(&(sum * (1.0 / N as f32)).to_array());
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
    let (mut blocks, mut bytes) = (values.chunks_exact(LANES), out.chunks_exact_mut(LANES));
    for (v, o) in (&mut blocks).zip(&mut bytes) {
        o.copy_from_slice(&levels(f(F32x8(v.try_into().expect("a block of LANES values")))));
    }
    let (rest, rest_out) = (blocks.remainder(), bytes.into_remainder());
    if !rest.is_empty() {
        let mut block = F32x8::ZERO;
        block.0[..rest.len()].copy_from_slice(rest);
        rest_out.copy_from_slice(&levels(f(block))[..rest.len()]);
    }
}

/// ⌊255·v + ½⌋ held to 0..=255 (NaN: 0), as bytes.
#[inline(always)]
fn levels(v: F32x8) -> [u8; LANES] {
    let q = v * F32x8::splat(255.0) + F32x8::splat(0.5);
    let mut out = [0u8; LANES];
    for (byte, &q) in out.iter_mut().zip(&q.0) {
        let low = if q > 0.0 { q } else { 0.0 };
        *byte = (if low < 255.0 { low } else { 255.0 }) as i32 as u8;
    }
    out
}

/// The sRGB transfer curve: 12.92·c up to 0.0031308, else 1.055·c^(1/2.4) − 0.055.
#[inline(always)]
fn srgb(c: F32x8) -> F32x8 {
    let curve = F32x8::splat(1.055) * c.powf(1.0 / 2.4) - F32x8::splat(0.055);
    F32x8::select(c.gt(F32x8::splat(0.003_130_8)), curve, c * F32x8::splat(12.92))
}
