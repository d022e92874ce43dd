//! Shadows: for every light with `shadows = true`, which points of the scene
//! it reaches. Consumes the frame's draws (those that cast shadows), lights
//! and camera; produces one `LightShadow` per shadow-casting light, asked
//! per shaded sample for the fraction of the light that arrives there.
//!
//! `map` solves the hidden-surface problem from each light with the
//! rasteriser (depth maps, percentage-closer filtered); `ray` casts rays to
//! the light through a BVH of the casters' triangles (`crate::ray`).

pub mod map;
pub mod ray;

use crate::lighting::SourceLight;
use crate::pipeline::frame::{Draw, Frame};
use crate::scene::ShadowMethod;
use glam::Vec3;
pub use map::LightMap;
pub use ray::RayScene;

/// How one light finds what it reaches.
pub enum LightShadow {
    Map(LightMap),
    /// Rays through the scene's BVH towards a light of this size (0: hard).
    Ray { extent: f32 },
}

/// The shadow data of every shadow-casting light, indexed as
/// `LightSet::shadow_index` numbers them.
#[derive(Default)]
pub struct Shadows {
    pub lights: Vec<LightShadow>,
    /// The casters' triangles, for `Ray` lights.
    pub occluders: Option<RayScene>,
}

/// A point being shaded, as shadow queries need it.
#[derive(Clone, Copy, Debug)]
pub struct ShadowPoint {
    pub p: Vec3,
    /// Unit geometric normal of the side that is seen.
    pub ng: Vec3,
    /// Where shadow rays start: `p` moved off the flat triangle onto the
    /// smooth surface its vertex normals describe (`ray::terminator_point`).
    pub origin: Vec3,
}

impl Shadows {
    /// Builds the maps (or rays' BVH) of every shadow-casting light of `frame`.
    pub fn build(frame: &Frame) -> Shadows {
        let (settings, lights, camera) = (&frame.shadow_settings, &frame.lights, &frame.camera);
        let Some(scene) = frame.bounds else {
            return Shadows::default();
        };
        let casters: Vec<&Draw> = frame.draws.iter().filter(|d| d.casts_shadows && d.bounds.is_some()).collect();
        let mut out = Shadows::default();
        if settings.method == ShadowMethod::Ray && lights.shadowed > 0 {
            out.occluders = Some(RayScene::build(&casters, settings.samples));
        }
        for ((source, shadow), &extent) in lights.sources.iter().zip(&lights.shadow_index).zip(&lights.extent) {
            if shadow.is_none() {
                continue;
            }
            let light = match (settings.method, *source) {
                (ShadowMethod::Ray, _) => LightShadow::Ray { extent },
                (ShadowMethod::Map, SourceLight::Directional { to_light, .. }) => LightShadow::Map(LightMap::directional(
                    &casters,
                    -to_light,
                    camera,
                    scene,
                    settings.resolution,
                    settings.softness,
                )),
                (ShadowMethod::Map, SourceLight::Point { position, .. }) => LightShadow::Map(LightMap::point(
                    &casters,
                    position,
                    settings.resolution,
                    settings.softness,
                )),
            };
            out.lights.push(light);
        }
        out
    }

    /// Rays are cast (so shading should find `ShadowPoint::origin` with care).
    pub fn casts_rays(&self) -> bool {
        self.occluders.is_some()
    }

    pub fn is_empty(&self) -> bool {
        self.lights.is_empty()
    }

    /// The fraction of shadow-casting light `j` (`source`) that reaches `at`.
    #[inline(always)]
    pub fn visibility(&self, j: usize, source: &SourceLight, at: &ShadowPoint) -> f32 {
        let l = source.to_light(at.p);
        let ng = if at.ng.dot(l) < 0.0 { -at.ng } else { at.ng };
        match (self.lights.get(j), &self.occluders) {
            (Some(LightShadow::Map(map)), _) => map.visibility(at.p, ng, l),
            (Some(LightShadow::Ray { extent }), Some(scene)) => scene.visibility(source, *extent, at, ng),
            _ => 1.0,
        }
    }
}
