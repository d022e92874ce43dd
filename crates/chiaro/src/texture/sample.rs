//! Sampling: wrap modes per texel index, nearest, bilinear and trilinear
//! filtering across the mip chain, and anisotropic probes along the major
//! axis of the pixel's footprint.

use super::mip::{Level, UNIT};
use super::Texture;
use crate::scene::{TextureFilter, TextureWrap};
use glam::{Vec2, Vec4};

pub use crate::scene::limits::MAX_ANISOTROPY;

/// How a texture is read: the same texture can be sampled several ways.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sampler {
    /// Along u, then v. Patterns ignore it: they always repeat.
    pub wrap: [TextureWrap; 2],
    /// Nearest and Bilinear read the full-size image (no mipmaps, as GL's
    /// NEAREST and LINEAR); Trilinear blends the two mip levels around the
    /// footprint's LOD (and takes anisotropic probes).
    pub filter: TextureFilter,
    /// Most probes along the footprint's major axis: 1 is isotropic, up to
    /// [`MAX_ANISOTROPY`] (larger values are clamped).
    pub anisotropy: u32,
}

impl Default for Sampler {
    /// Repeat, trilinear, isotropic.
    fn default() -> Sampler {
        Sampler { wrap: [TextureWrap::Repeat; 2], filter: TextureFilter::Trilinear, anisotropy: 1 }
    }
}

impl Texture {
    /// Filtered linear RGBA (straight alpha) at `uv`, for a pixel whose
    /// footprint spans `duv_dx` and `duv_dy` (uv per pixel step along x and
    /// y; zero derivatives read level 0).
    pub fn sample(&self, s: &Sampler, uv: Vec2, duv_dx: Vec2, duv_dy: Vec2) -> Vec4 {
        let (uv, dx, dy) = (uv * self.uv_scale, duv_dx * self.uv_scale, duv_dy * self.uv_scale);
        let wrap = self.wrap(s);
        let level0 = &self.levels[0];
        match s.filter {
            TextureFilter::Nearest => return self.unpremultiply(self.nearest(level0, wrap, uv)),
            TextureFilter::Bilinear => return self.unpremultiply(self.bilinear(level0, wrap, uv)),
            TextureFilter::Trilinear => {}
        }
        let (px, py) = self.footprint(dx, dy);
        let (major, p_max, p_min) = if px >= py { (dx, px, py) } else { (dy, py, px) };
        let n = probe_count(p_max, p_min, s.anisotropy.clamp(1, MAX_ANISOTROPY));
        // Isotropic LOD: λ = log2 ρ, ρ = max(|∂uv/∂x ⊙ size|, |∂uv/∂y ⊙ size|).
        let lod = 0.5 * p_max.log2();
        let texel = if n == 1 { self.trilinear(wrap, uv, lod) } else { self.anisotropic(wrap, uv, major, n, lod) };
        self.unpremultiply(texel)
    }

    /// The wrap modes in force: the sampler's, or repeat for patterns.
    #[inline]
    pub(super) fn wrap(&self, s: &Sampler) -> [TextureWrap; 2] {
        if self.always_repeat {
            [TextureWrap::Repeat; 2]
        } else {
            s.wrap
        }
    }

    /// Squared lengths, in level-0 texels, of the footprint's two axes.
    #[inline]
    pub(super) fn footprint(&self, dx: Vec2, dy: Vec2) -> (f32, f32) {
        let size = self.levels[0].size;
        ((dx * size).length_squared(), (dy * size).length_squared())
    }

    // Anisotropic filtering (as GL's EXT_texture_filter_anisotropic): with
    // P ≥ Q the footprint's axis lengths in texels, N = min(⌈P/Q⌉, N_max)
    // trilinear probes at uv + ((k + ½)/N − ½)·major, k = 0..N,
    // each at λ = log2(P/N) (the minor axis's LOD while P/Q ≤ N_max), averaged.
    fn anisotropic(&self, wrap: [TextureWrap; 2], uv: Vec2, major: Vec2, n: u32, lod: f32) -> Vec4 {
        let inv_n = 1.0 / n as f32;
        let step = major * inv_n;
        let start = uv - 0.5 * major + 0.5 * step;
        let lod = lod - (n as f32).log2();
        let sum = (0..n).fold(Vec4::ZERO, |acc, k| acc + self.trilinear(wrap, start + step * k as f32, lod));
        sum * inv_n
    }

    /// The level nearest `lod`: 0 when magnified, the last when beyond it.
    #[inline]
    pub(super) fn nearest_level(&self, lod: f32) -> &Level {
        let level = ((lod + 0.5).max(0.0) as i32).min(self.levels.len() as i32 - 1);
        &self.levels[level as usize]
    }

    // Trilinear: bilinear in levels ⌊λ⌋ and ⌊λ⌋ + 1, blended by λ − ⌊λ⌋, with
    // λ clamped to the chain (level 0 when magnified).
    #[inline]
    fn trilinear(&self, wrap: [TextureWrap; 2], uv: Vec2, lod: f32) -> Vec4 {
        let last = self.levels.len() as i32 - 1;
        let lod = lod.max(0.0).min(last as f32);
        let l0 = lod as i32;
        let fine = self.bilinear(&self.levels[l0 as usize], wrap, uv);
        let t = lod - l0 as f32;
        if t == 0.0 {
            return fine;
        }
        fine.lerp(self.bilinear(&self.levels[l0 as usize + 1], wrap, uv), t)
    }

    /// The texel whose area holds `uv`, premultiplied.
    #[inline]
    fn nearest(&self, level: &Level, wrap: [TextureWrap; 2], uv: Vec2) -> Vec4 {
        let x = floor(fold(uv.x, wrap[0]) * level.size.x) as i32;
        let y = floor(fold(uv.y, wrap[1]) * level.size.y) as i32;
        self.fetch(level, wrap_index(x, level.width, wrap[0]), wrap_index(y, level.height, wrap[1]))
    }

    // Bilinear: with (x, y) = uv ⊙ size − ½ in texels, (x0, y0) = ⌊(x, y)⌋ and
    // (fx, fy) = (x, y) − (x0, y0), blend texels x0, x0 + 1 by fx and rows
    // y0, y0 + 1 by fy; each index wrapped on its own, so a footprint across
    // an edge reads the texels the wrap mode puts there.
    #[inline]
    pub(super) fn bilinear(&self, level: &Level, wrap: [TextureWrap; 2], uv: Vec2) -> Vec4 {
        let (i0, i1, fx) = pair(uv.x, level.width, level.size.x, wrap[0]);
        let (j0, j1, fy) = pair(uv.y, level.height, level.size.y, wrap[1]);
        let bottom = self.fetch(level, i0, j0).lerp(self.fetch(level, i1, j0), fx);
        let top = self.fetch(level, i0, j1).lerp(self.fetch(level, i1, j1), fx);
        bottom.lerp(top, fy)
    }

    /// Texel (i, j) in 0..=1, premultiplied when the texture has alpha.
    #[inline(always)]
    fn fetch(&self, level: &Level, i: usize, j: usize) -> Vec4 {
        let t = Vec4::from_array(level.texel(i, j).map(f32::from)) * UNIT;
        if self.has_alpha {
            (t.truncate() * t.w).extend(t.w)
        } else {
            t
        }
    }

    /// Straight alpha back from a premultiplied filtered value.
    #[inline]
    pub(super) fn unpremultiply(&self, v: Vec4) -> Vec4 {
        if self.has_alpha && v.w > 0.0 {
            (v.truncate() / v.w).extend(v.w)
        } else {
            v
        }
    }
}

/// Probes for a footprint with squared axis lengths p_max ≥ p_min:
/// ⌈√(p_max/p_min)⌉, at most `n_max`, at least 1.
#[inline]
fn probe_count(p_max: f32, p_min: f32, n_max: u32) -> u32 {
    if n_max == 1 || p_max <= p_min {
        1
    } else if p_max >= p_min * (n_max * n_max) as f32 {
        n_max
    } else {
        ((p_max / p_min).sqrt().ceil() as u32).clamp(1, n_max)
    }
}

/// Along one axis of n texels: the wrapped indices of the texels either side
/// of t·n − ½, and the fraction of the way from the first to the second.
#[inline(always)]
fn pair(t: f32, n: u32, size: f32, wrap: TextureWrap) -> (usize, usize, f32) {
    let x = fold(t, wrap) * size - 0.5;
    let x0 = floor(x);
    let i = x0 as i32;
    (wrap_index(i, n, wrap), wrap_index(i + 1, n, wrap), x - x0)
}

/// A coordinate folded into one period of `wrap` (exactly: a float minus its
/// floor is representable), so that the texel indices made from it lie in
/// −1..=2n and `wrap_index` needs no division.
#[inline(always)]
fn fold(t: f32, wrap: TextureWrap) -> f32 {
    match wrap {
        TextureWrap::Repeat => t - floor(t),
        TextureWrap::Mirror => t - 2.0 * floor(0.5 * t),
        TextureWrap::Clamp => t.clamp(-1.0, 2.0),
    }
}

/// ⌊t⌋ without a libm call (baseline x86-64 has no rounding instruction);
/// from 2²³ on every f32 is an integer, and NaN stays NaN.
#[inline(always)]
fn floor(t: f32) -> f32 {
    if t.abs() < 8_388_608.0 {
        let i = t as i32 as f32;
        if i > t {
            i - 1.0
        } else {
            i
        }
    } else {
        t
    }
}

// Texel index i of n, folded by the wrap: repeat i mod n; clamp to 0..n;
// mirror i mod 2n, reflected to 2n − 1 − i past n (…, 1, 0, 0, 1, …, n−1,
// n−1, …). `fold` keeps i within −1..=2n, so one add or subtract suffices.
#[inline(always)]
fn wrap_index(i: i32, n: u32, wrap: TextureWrap) -> usize {
    let n = n as i32;
    let i = match wrap {
        TextureWrap::Clamp => i.clamp(0, n - 1),
        TextureWrap::Repeat => {
            if i < 0 {
                i + n
            } else if i >= n {
                i - n
            } else {
                i
            }
        }
        TextureWrap::Mirror => {
            let i = if i < 0 {
                i + 2 * n
            } else if i >= 2 * n {
                i - 2 * n
            } else {
                i
            };
            if i >= n {
                2 * n - 1 - i
            } else {
                i
            }
        }
    };
    i.clamp(0, n - 1) as usize
}

#[cfg(test)]
mod tests {
    use super::*;
    use TextureWrap::{Clamp, Mirror, Repeat};

    #[test]
    fn wrap_index_matches_the_modular_definitions() {
        for n in 1..6u32 {
            let (n_i, period) = (n as i32, 2 * n as i32);
            for i in -1..=period {
                let m = i.rem_euclid(period);
                let mirror = if m >= n_i { period - 1 - m } else { m };
                if i <= n_i {
                    // Repeat folds into one period, mirror and clamp into two.
                    assert_eq!(wrap_index(i, n, Repeat), i.rem_euclid(n_i) as usize);
                }
                assert_eq!(wrap_index(i, n, Clamp), i.clamp(0, n_i - 1) as usize);
                assert_eq!(wrap_index(i, n, Mirror), mirror as usize, "mirror {i} of {n}");
            }
        }
    }

    #[test]
    fn folded_coordinates_keep_texel_indices_near_one_period() {
        for k in -2000..2000 {
            let t = k as f32 * 0.013_7;
            for (wrap, hi) in [(Repeat, 1.0), (Mirror, 2.0), (Clamp, 2.0)] {
                let f = fold(t, wrap);
                assert!((-1.0..=hi).contains(&f), "{wrap:?} folds {t} to {f}");
            }
        }
    }

    #[test]
    fn probe_count_is_the_axis_ratio_rounded_up_and_clamped() {
        assert_eq!(probe_count(16.0, 1.0, 16), 4);
        assert_eq!(probe_count(2.25, 1.0, 16), 2);
        assert_eq!(probe_count(100.0, 1.0, 4), 4);
        assert_eq!(probe_count(4.0, 4.0, 16), 1);
        assert_eq!(probe_count(0.0, 0.0, 16), 1);
        assert_eq!(probe_count(1.0, 0.0, 16), 16);
        assert_eq!(probe_count(16.0, 1.0, 1), 1);
    }
}
