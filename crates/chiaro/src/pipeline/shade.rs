//! Shading of one tile: consumes the visibility buffer (and the tile's
//! transparent fragments), the set-up triangles and the vertex-stage
//! output; produces each visible sample's intensity. Each visible triangle
//! is shaded once per pixel (samples of a pixel that the same triangle
//! covers share the result), so cost follows pixels × lights, not overdraw.
//! Phong samples are lit eight at a time (lane types): eight pixels side by
//! side on one triangle as a span, others in batches, by the same formulas
//! (`triangle`); flat triangles are lit once and Gouraud vertices in the
//! vertex stage, with each shadow-casting light kept apart so that its
//! visibility, found per sample, can scale it.

use super::buffers::TileBuffers;
use super::samples::SUBPIXEL;
use super::tile::{sample_pos, TileRect, NO_TRIANGLE};
use super::triangle::{ShadeInputs, TriangleCache};
use crate::lanes::LANES;

/// Shades every visible opaque sample of the tile into `buf.colors` (for
/// the first sample of each triangle in a pixel).
#[inline(always)]
pub fn shade_tile<const N: usize>(inputs: &ShadeInputs, rect: &TileRect, offsets: &[(i32, i32); N], buf: &mut TileBuffers) {
    let mut batch = std::mem::take(&mut buf.batch);
    let mut tri = std::mem::take(&mut buf.cache);
    tri.id = NO_TRIANGLE;
    let origin = (rect.x0 as i64 * SUBPIXEL, rect.y0 as i64 * SUBPIXEL);
    for y in rect.y0..rect.y1 {
        let row = ((y - rect.y0) * rect.pitch) as usize;
        let mut x = rect.x0;
        while x < rect.x1 {
            let base = (row + (x - rect.x0) as usize) * N;
            if x + LANES as u32 <= rect.x1 && is_phong_span(inputs, &buf.ids[base..base + LANES * N], &mut tri, origin) {
                let lit = tri.shade_span(inputs, sample_pos(rect, x, y, offsets[0]), &mut batch);
                for k in 0..LANES {
                    buf.colors[base + k * N] = lit.lane(k);
                }
                x += LANES as u32;
                continue;
            }
            for (s, &offset) in offsets.iter().enumerate() {
                let id = buf.ids[base + s];
                if id == NO_TRIANGLE || buf.ids[base..base + s].contains(&id) {
                    continue;
                }
                if tri.id != id {
                    tri.load(inputs, id, origin);
                }
                let sample = sample_pos(rect, x, y, offset);
                if let (Some(c), _) = tri.shade(inputs, sample, base + s, &mut batch, &mut buf.colors) {
                    buf.colors[base + s] = c;
                }
            }
            x += 1;
        }
    }
    batch.flush(inputs, &mut buf.colors);
    buf.batch = batch;
    buf.cache = tri;
}

/// True when every sample of the next LANES pixels (`ids`) is on one Phong
/// triangle without textures; `tri` is then that triangle.
#[inline(always)]
fn is_phong_span(inputs: &ShadeInputs, ids: &[u32], tri: &mut TriangleCache, origin: (i64, i64)) -> bool {
    let id = ids[0];
    if id == NO_TRIANGLE || ids.iter().any(|&i| i != id) {
        return false;
    }
    if tri.id != id {
        tri.load(inputs, id, origin);
    }
    tri.spans()
}
