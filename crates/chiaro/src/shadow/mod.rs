//! Shadows: for every light with `shadows = true`, which points of the scene
//! it reaches. Consumes the frame's draws (those that cast shadows), lights
//! and camera; produces one `LightShadow` per shadow-casting light, asked
//! per shaded sample for the fraction of the light that arrives there.
//!
//! `map` solves the hidden-surface problem from each light with the
//! rasteriser (depth maps, percentage-closer filtered); `ray` casts a ray to
//! the light through a BVH of the casters' triangles.

pub mod map;

use crate::lighting::SourceLight;
use crate::pipeline::depth::Caster;
use crate::pipeline::frame::Frame;
use crate::scene::ShadowMethod;
use glam::Vec3;
pub use map::LightMap;

/// How one light finds what it reaches.
pub enum LightShadow {
    Map(LightMap),
}

/// The shadow data of every shadow-casting light, indexed as
/// `LightSet::shadow_index` numbers them.
#[derive(Default)]
pub struct Shadows {
    pub lights: Vec<LightShadow>,
}

/// A point being shaded, as shadow queries need it.
#[derive(Clone, Copy, Debug)]
pub struct ShadowPoint {
    pub p: Vec3,
    /// Unit geometric normal of the side that is seen.
    pub ng: Vec3,
}

impl Shadows {
    /// Builds the maps (or rays' BVH) of every shadow-casting light of `frame`.
    pub fn build(frame: &Frame) -> Shadows {
        let (settings, lights, camera) = (&frame.shadow_settings, &frame.lights, &frame.camera);
        let Some(scene) = frame.bounds else {
            return Shadows::default();
        };
        let mut casters = Vec::new();
        let mut caster_boxes = Vec::new();
        for draw in &frame.draws {
            if let (true, Some(b)) = (draw.casts_shadows, &draw.bounds) {
                casters.push(Caster { draw, opacity: draw.materials.iter().map(|m| m.opacity).collect() });
                caster_boxes.push(*b);
            }
        }
        let mut out = Shadows::default();
        for (source, shadow) in lights.sources.iter().zip(&lights.shadow_index) {
            if shadow.is_none() {
                continue;
            }
            let map = match (settings.method, *source) {
                (ShadowMethod::Map | ShadowMethod::Ray, SourceLight::Directional { to_light, .. }) => {
                    LightMap::directional(&casters, &caster_boxes, -to_light, camera, scene, settings.resolution, settings.softness)
                }
                (ShadowMethod::Map | ShadowMethod::Ray, SourceLight::Point { position, .. }) => {
                    LightMap::point(&casters, &caster_boxes, position, settings.resolution, settings.softness)
                }
            };
            out.lights.push(LightShadow::Map(map));
        }
        out
    }

    pub fn is_empty(&self) -> bool {
        self.lights.is_empty()
    }

    /// The fraction of shadow-casting light `j` (`source`) that reaches `at`.
    #[inline(always)]
    pub fn visibility(&self, j: usize, source: &SourceLight, at: &ShadowPoint) -> f32 {
        let l = source.to_light(at.p);
        let ng = if at.ng.dot(l) < 0.0 { -at.ng } else { at.ng };
        match self.lights.get(j) {
            Some(LightShadow::Map(map)) => map.visibility(at.p, ng, l),
            None => 1.0,
        }
    }
}
