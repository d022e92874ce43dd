//! Per-sample coverage tests of the triangles drawn after the opaque ones:
//! alpha cut-out (a texture's alpha below the cutoff covers nothing) and the
//! screen door (a stipple whose density is K, times the texture's alpha
//! where it blends). Consumes a set-up triangle and its material; decides
//! for each sample it covers whether it counts.

use super::samples::screen_door;
use super::tile::{sample_pos, TileRect};
use super::triangle::{ShadeInputs, TriangleCache};
use crate::frame::surface::AlphaUse;
use crate::frame::Layer;

/// What one triangle's samples must pass.
pub struct SampleTest {
    draw: u32,
    cutoff: Option<f32>,
    /// The screen door's density K (None: no stipple).
    stipple: Option<f32>,
    /// Alpha multiplies the stipple's density.
    blend: bool,
    /// The texture's alpha is needed (the cache then holds the triangle).
    needs_alpha: bool,
}

impl SampleTest {
    /// The test of triangle `id`; loads it into `cache` when its texture must be read.
    pub fn new(inputs: &ShadeInputs, id: u32, cache: &mut TriangleCache, origin: (i64, i64)) -> SampleTest {
        let tri = inputs.setup(id);
        let draw = &inputs.frame.draws[tri.draw as usize];
        let material = draw.material_of_triangle(tri.tri as usize);
        let maps = draw.maps_of(material);
        let alpha = maps.map_or(AlphaUse::Ignore, |m| m.alpha);
        let cutoff = match alpha {
            AlphaUse::Cutout(c) => Some(c),
            _ => None,
        };
        let tested = tri.layer == Layer::Tested as u8;
        let k = draw.view_opacity.get(material).copied().unwrap_or(1.0);
        let blend = alpha == AlphaUse::Blend && maps.is_some_and(|m| m.has_alpha());
        let stipple = (tested && (k < 1.0 || blend)).then_some(k);
        let needs_alpha = cutoff.is_some() || (stipple.is_some() && blend);
        if needs_alpha && cache.id != id {
            cache.load(inputs, id, origin);
        }
        SampleTest { draw: tri.draw, cutoff, stipple, blend, needs_alpha }
    }

    /// Sample `slot` of the tile counts.
    #[inline(always)]
    pub fn keep<const N: usize>(
        &self,
        inputs: &ShadeInputs,
        cache: &TriangleCache,
        rect: &TileRect,
        offsets: &[(i32, i32); N],
        slot: usize,
    ) -> bool {
        let pixel = (slot / N) as u32;
        let (x, y) = (rect.x0 + pixel % rect.pitch, rect.y0 + pixel / rect.pitch);
        let alpha = if self.needs_alpha { cache.albedo_alpha(inputs, sample_pos(rect, x, y, offsets[slot % N])).1 } else { 1.0 };
        if self.cutoff.is_some_and(|c| alpha < c) {
            return false;
        }
        match self.stipple {
            Some(k) => screen_door(x, y, slot % N, self.draw) < if self.blend { k * alpha } else { k },
            None => true,
        }
    }
}
