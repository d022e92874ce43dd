//! Transparency: consumes a tile's transparent fragments (every sample of a
//! transparent triangle in front of the opaque surface there) and the
//! shaded opaque samples; produces each such sample's composited intensity.
//! Fragments are shaded once per pixel and triangle, then each sample's are
//! sorted by depth (an A-buffer) and laid over the opaque one from back to
//! front with eq. 12, so the result does not depend on triangle order.

use super::buffers::{Fragment, TileBuffers};
use super::resolve::clamp_sample;
use super::samples::SUBPIXEL;
use super::tile::{sample_pos, TileRect, COMPOSITED, NO_TRIANGLE};
use super::triangle::ShadeInputs;
use glam::Vec3;

/// Shades and composites the tile's fragments into `buf.colors`; every
/// sample of a pixel that has fragments is then marked `COMPOSITED`.
pub fn composite_tile<const N: usize>(inputs: &ShadeInputs, rect: &TileRect, offsets: &[(i32, i32); N], buf: &mut TileBuffers) {
    if buf.frags.is_empty() {
        return;
    }
    let mut frags = std::mem::take(&mut buf.frags);
    shade_fragments::<N>(inputs, rect, offsets, buf, &mut frags);
    // Per sample, farthest first (reversed depth: smaller is farther); ties by id.
    frags.sort_unstable_by_key(|f| (f.slot, f.z.to_bits(), f.id));
    let background = clamp_sample(inputs.frame.target.background);
    let mut i = 0;
    while i < frags.len() {
        let pixel = frags[i].slot as usize / N;
        let end = i + frags[i..].iter().take_while(|f| f.slot as usize / N == pixel).count();
        // The opaque colour of every sample of the pixel, before any is overwritten.
        let base = pixel * N;
        let mut colors = [Vec3::ZERO; N];
        for (s, color) in colors.iter_mut().enumerate() {
            let id = buf.ids[base + s];
            *color = match id {
                NO_TRIANGLE => background,
                COMPOSITED => buf.colors[base + s],
                _ => clamp_sample(buf.colors[base + buf.ids[base..base + s].iter().position(|&j| j == id).unwrap_or(s)]),
            };
        }
        // I = K·I_front + (1 − K)·I_back, layer by layer from the back.
        for f in &frags[i..end] {
            let c = &mut colors[f.slot as usize - base];
            *c = f.k * clamp_sample(f.color) + (1.0 - f.k) * *c;
        }
        buf.colors[base..base + N].copy_from_slice(&colors);
        buf.ids[base..base + N].fill(COMPOSITED);
        i = end;
    }
    buf.frags = frags;
}

/// Shades every fragment, once per pixel and triangle: fragments are
/// grouped by (pixel, triangle), the first of each group is shaded at its
/// sample and the rest of the group copies it.
fn shade_fragments<const N: usize>(
    inputs: &ShadeInputs,
    rect: &TileRect,
    offsets: &[(i32, i32); N],
    buf: &mut TileBuffers,
    frags: &mut [Fragment],
) {
    frags.sort_unstable_by_key(|f| (f.slot as usize / N, f.id, f.slot));
    let origin = (rect.x0 as i64 * SUBPIXEL, rect.y0 as i64 * SUBPIXEL);
    let (tri, batch, lit) = (&mut buf.cache, &mut buf.batch, &mut buf.frag_colors);
    tri.id = NO_TRIANGLE;
    lit.clear();
    lit.resize(frags.len(), Vec3::ZERO);
    for i in 0..frags.len() {
        let f = frags[i];
        if is_repeat::<N>(frags, i) {
            continue;
        }
        if tri.id != f.id {
            tri.load(inputs, f.id, origin);
        }
        let pixel = f.slot as usize / N;
        let (x, y) = (rect.x0 + (pixel as u32 % rect.pitch), rect.y0 + (pixel as u32 / rect.pitch));
        let sample = sample_pos(rect, x, y, offsets[f.slot as usize % N]);
        let (c, alpha) = tri.shade(inputs, sample, i, batch, lit);
        frags[i].k = tri.opacity * alpha;
        if let Some(c) = c {
            lit[i] = c;
        }
    }
    batch.flush(inputs, lit);
    for i in 0..frags.len() {
        if is_repeat::<N>(frags, i) {
            (frags[i].color, frags[i].k) = (frags[i - 1].color, frags[i - 1].k);
        } else {
            frags[i].color = lit[i];
        }
    }
}

/// Fragment i is on the same pixel and triangle as fragment i − 1.
#[inline]
fn is_repeat<const N: usize>(frags: &[Fragment], i: usize) -> bool {
    i > 0 && frags[i - 1].id == frags[i].id && frags[i - 1].slot as usize / N == frags[i].slot as usize / N
}
