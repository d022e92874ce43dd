//! Mip levels and the chain below level 0: each level halves the one above
//! (rounding down, at least 1 texel), each texel the box-filtered,
//! alpha-weighted mean of the texels its area covers, for any size.

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

/// One code of a stored channel: stored value × UNIT is the value in 0..=1.
pub(super) const UNIT: f32 = 1.0 / 65535.0;

/// One mip level: texels row by row from the bottom row up.
#[derive(Clone)]
pub(super) struct Level {
    pub width: u32,
    pub height: u32,
    /// (width, height) as f32.
    pub size: Vec2,
    /// (1/width, 1/height): one texel in uv.
    pub texel_size: Vec2,
    pub texels: Vec<[u16; 4]>,
}

impl Level {
    pub fn new(width: u32, height: u32, texels: Vec<[u16; 4]>) -> Level {
        debug_assert_eq!(texels.len(), width as usize * height as usize);
        let size = Vec2::new(width as f32, height as f32);
        Level { width, height, size, texel_size: size.recip(), texels }
    }

    #[inline(always)]
    pub fn texel(&self, i: usize, j: usize) -> [u16; 4] {
        self.texels[j * self.width as usize + i]
    }
}

/// A value in 0..=1 as a stored channel, rounded.
pub(super) fn quantize(v: f32) -> u16 {
    (v.clamp(0.0, 1.0) * 65535.0 + 0.5) as u16
}

/// `base` followed by its mip levels down to 1 × 1.
pub(super) fn mip_chain(base: Level) -> Vec<Level> {
    let mut levels = vec![base];
    while let Some(next) = downsample(levels.last().expect("level 0 is there")) {
        levels.push(next);
    }
    levels
}

/// The next level below `src`, None once `src` is 1 × 1.
fn downsample(src: &Level) -> Option<Level> {
    if src.width == 1 && src.height == 1 {
        return None;
    }
    let (w, h) = ((src.width / 2).max(1), (src.height / 2).max(1));
    let (tx, ty) = (taps(src.width, w), taps(src.height, h));
    let mut texels = vec![[0u16; 4]; w as usize * h as usize];
    texels.par_chunks_mut(w as usize).zip(&ty).for_each(|(row, y)| {
        for (texel, x) in row.iter_mut().zip(&tx) {
            *texel = box_mean(src, x, y);
        }
    });
    Some(Level::new(w, h, texels))
}

/// The source texels one destination texel covers along an axis, and their
/// weights (at most 4, since a destination texel spans at most 3 source ones).
struct Taps {
    first: usize,
    weights: [f32; 4],
    len: usize,
}

// Destination texel i of m covers source [i·r, (i+1)·r), r = n/m; source
// texel s weighs |[s, s+1) ∩ that| / r. The weights sum to 1 and every source
// texel gives 1/r in all, so each level has the mean of the one above.
fn taps(n: u32, m: u32) -> Vec<Taps> {
    let r = n as f64 / m as f64;
    (0..m)
        .map(|i| {
            let (lo, hi) = (i as f64 * r, (i + 1) as f64 * r);
            let first = (i * n / m) as usize;
            let last = ((i + 1) * n).div_ceil(m) as usize;
            let mut weights = [0.0; 4];
            for (k, w) in weights.iter_mut().enumerate().take(last - first) {
                let s = (first + k) as f64;
                *w = ((hi.min(s + 1.0) - lo.max(s)) / r) as f32;
            }
            Taps { first, weights, len: last - first }
        })
        .collect()
}

// Alpha-weighted mean: a = Σ w·a_s, c = Σ w·a_s·c_s / a (the plain Σ w·c_s
// where every alpha is 0, so fully transparent areas keep their colour).
fn box_mean(src: &Level, x: &Taps, y: &Taps) -> [u16; 4] {
    let (mut premul, mut plain) = (Vec4::ZERO, Vec3::ZERO);
    for (dy, wy) in y.weights[..y.len].iter().enumerate() {
        for (dx, wx) in x.weights[..x.len].iter().enumerate() {
            let t = Vec4::from_array(src.texel(x.first + dx, y.first + dy).map(f32::from)) * UNIT;
            let w = wx * wy;
            premul += (t.truncate() * t.w).extend(t.w) * w;
            plain += t.truncate() * w;
        }
    }
    let color = if premul.w > 0.0 { premul.truncate() / premul.w } else { plain };
    color.extend(premul.w).to_array().map(quantize)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn weights(n: u32, m: u32) -> Vec<(usize, Vec<f32>)> {
        taps(n, m).iter().map(|t| (t.first, t.weights[..t.len].to_vec())).collect()
    }

    #[test]
    fn odd_sizes_weigh_source_texels_by_the_area_they_cover() {
        assert_eq!(weights(3, 1), [(0, vec![1.0 / 3.0; 3])]);
        assert_eq!(weights(5, 2), [(0, vec![0.4, 0.4, 0.2]), (2, vec![0.2, 0.4, 0.4])]);
        assert_eq!(weights(4, 2), [(0, vec![0.5, 0.5]), (2, vec![0.5, 0.5])]);
        assert_eq!(weights(1, 1), [(0, vec![1.0])]);
        for n in 2..40 {
            let taps = weights(n, n / 2);
            assert!(taps.iter().all(|(_, w)| (w.iter().sum::<f32>() - 1.0).abs() < 1e-6));
        }
    }
}
