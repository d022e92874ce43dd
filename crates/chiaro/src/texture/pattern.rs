//! Procedural patterns (the scene's, and the hatch lines of section caps)
//! baked into one period of an image texture, so they are filtered and
//! mipmapped like images.

use super::mip::{quantize, Level};
use super::Texture;
use crate::scene::{Pattern, PatternKind};
use glam::Vec3;

/// Texels across one checker square or stripe band: edges stay sharp up to
/// 64× magnification.
const CELL: u32 = 64;

impl Texture {
    /// `p` baked into a texture that repeats `p.scale` times per unit of uv in
    /// u and v, whatever the sampler's wrap. With u' = s·u and v' = s·v:
    /// * checker: `colors[(⌊2u'⌋ + ⌊2v'⌋) mod 2]`, so the square at
    ///   uv ∈ `[0, 1/(2s))²` is `colors[0]`;
    /// * stripes: `colors[⌊2u'⌋ mod 2]`, bands across u;
    /// * grid: `colors[1]` within line_width/2 of an integer u' or v' (lines
    ///   centred on the cell borders, through uv (0, 0)), else `colors[0]`.
    ///
    /// Colours are clamped to 0..=1.
    pub fn from_pattern(p: &Pattern) -> Texture {
        let [c0, c1] = p.colors;
        let base = match p.kind {
            PatternKind::Checker => bake(2 * CELL, 2 * CELL, |i, j| if (i / CELL + j / CELL).is_multiple_of(2) { c0 } else { c1 }),
            // Constant along v, so one row suffices.
            PatternKind::Stripes => bake(2 * CELL, 1, |i, _| if i / CELL == 0 { c0 } else { c1 }),
            PatternKind::Grid => grid(p.line_width, c0, c1),
        };
        Texture::new(base, p.scale, true)
    }
}

impl Texture {
    /// Hatch lines, repeating once per unit of u, constant along v: a line
    /// `line_width` (a fraction of the period) wide centred on every integer
    /// u, of colour `line` on white (so it multiplies a colour into a darker
    /// shade of it). A texel part covered by the line, by c, is white + c·(line − white).
    pub fn hatch(line_width: f32, line: Vec3) -> Texture {
        let half = 0.5 * line_width.clamp(0.0, 1.0);
        let side = grid_side(line_width);
        let base = bake(side, 1, |i, _| Vec3::ONE.lerp(line, line_coverage(i, side, half)));
        Texture::new(base, 1.0, true)
    }
}

/// A width × height level of colour(i, j), j counted up from the bottom.
fn bake(width: u32, height: u32, color: impl Fn(u32, u32) -> Vec3) -> Level {
    let texels =
        (0..height).flat_map(|j| (0..width).map(move |i| (i, j))).map(|(i, j)| color(i, j).extend(1.0).to_array().map(quantize)).collect();
    Level::new(width, height, texels)
}

// A grid cell of `side` texels where a texel's line coverage is
// c = cu + cv − cu·cv, cu (cv) the fraction of its column (row) within
// line_width/2 of a cell border, and its colour c0 + c·(c1 − c0).
fn grid(line_width: f32, c0: Vec3, c1: Vec3) -> Level {
    let half = 0.5 * line_width.clamp(0.0, 1.0);
    let side = grid_side(line_width);
    let cover: Vec<f32> = (0..side).map(|i| line_coverage(i, side, half)).collect();
    bake(side, side, |i, j| {
        let (cu, cv) = (cover[i as usize], cover[j as usize]);
        c0.lerp(c1, cu + cv - cu * cv)
    })
}

/// The smallest power-of-two cell side from 128 up to 1024 texels that makes
/// a line at least 4 texels wide (thinner lines are covered in part).
fn grid_side(line_width: f32) -> u32 {
    let mut side = 2 * CELL;
    while side < 1024 && line_width > 0.0 && (side as f32) * line_width < 4.0 {
        side *= 2;
    }
    side
}

/// The fraction of texel i of `side` within `half` of a cell border (0 or 1).
fn line_coverage(i: u32, side: u32, half: f32) -> f32 {
    let (a, b) = (i as f32 / side as f32, (i + 1) as f32 / side as f32);
    let inside = (b.min(half) - a).max(0.0) + (b - a.max(1.0 - half)).max(0.0);
    (inside * side as f32).min(1.0)
}
