//! Shadows: for every light with `shadows = true`, which points of the scene
//! it reaches. Consumes the frame's draws (those that cast shadows), lights
//! and camera; produces one `LightShadow` per shadow-casting light, asked
//! per shaded sample for the fraction of the light that arrives there.
//!
//! Maps and the BVH are kept between frames (`ShadowCache`): a map is made
//! again only when its light or the casters changed (a directional map is
//! fitted to the casters, never to the view), the BVH only when the
//! casters did.
//!
//! `map` solves the hidden-surface problem from each light with the
//! rasteriser (depth maps, percentage-closer filtered); `ray` casts rays to
//! the light through a BVH of the casters' triangles (`crate::ray`).

pub mod map;
pub mod ray;

use crate::cancel::CancelToken;
use crate::lighting::SourceLight;
use crate::pipeline::frame::{Draw, Frame};
use crate::scene::ShadowMethod;
use crate::Result;
use glam::Vec3;
pub use map::{DirectionalWindow, LightMap};
pub use ray::RayScene;
use std::sync::Arc;

/// How one light finds what it reaches.
pub enum LightShadow {
    Map(Arc<LightMap>),
    /// Rays through the scene's BVH towards a light of this size (0: hard).
    Ray { extent: f32 },
}

/// The shadow data of every shadow-casting light, indexed as
/// `LightSet::shadow_index` numbers them.
#[derive(Default)]
pub struct Shadows {
    pub lights: Vec<LightShadow>,
    /// The casters' triangles, for `Ray` lights.
    pub occluders: Option<Arc<RayScene>>,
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

/// The maps and the BVH of earlier frames, each with what it was made
/// from; `casters` is a version number that the owner changes whenever a
/// caster's geometry, placement, visibility or opacity changes.
#[derive(Default)]
pub struct ShadowCache {
    occluders: Option<(OccluderKey, Arc<RayScene>)>,
    maps: Vec<(MapKey, Arc<LightMap>)>,
}

#[derive(Clone, Copy, PartialEq)]
struct OccluderKey {
    casters: u64,
    samples: u32,
}

/// Everything a light's map depends on.
#[derive(Clone, Copy, PartialEq)]
enum MapKey {
    Point { casters: u64, position: Vec3, resolution: u32, softness: f32 },
    Directional { casters: u64, window: Option<DirectionalWindow>, softness: f32 },
}

/// What building a frame's shadows cost: maps rendered (not reused) and
/// whether the rays' BVH was built.
#[derive(Clone, Copy, Debug, Default)]
pub struct ShadowWork {
    pub maps_rendered: usize,
    pub bvh_built: bool,
}

impl ShadowCache {
    /// The map made from `key`, from this frame's maps or the cache.
    fn find(&self, kept: &[(MapKey, Arc<LightMap>)], key: &MapKey) -> Option<Arc<LightMap>> {
        kept.iter().chain(&self.maps).find(|(k, _)| k == key).map(|(_, m)| m.clone())
    }
}

impl Shadows {
    /// The maps (or rays' BVH) of every shadow-casting light of `frame`:
    /// those of `cache` whose light and casters (version `casters`) are
    /// unchanged, the others built (stopping when `cancel` is set). The
    /// cache then holds the maps this frame uses, and the last BVH.
    pub fn build(frame: &Frame, casters_version: u64, cache: &mut ShadowCache, cancel: &CancelToken) -> Result<(Shadows, ShadowWork)> {
        let (settings, lights) = (&frame.shadow_settings, &frame.lights);
        let mut work = ShadowWork::default();
        if frame.bounds.is_none() {
            return Ok((Shadows::default(), work));
        }
        let casters: Vec<&Draw> = frame.draws.iter().filter(|d| d.casts_shadows && d.bounds.is_some()).collect();
        let mut out = Shadows::default();
        if settings.method == ShadowMethod::Ray && lights.shadowed > 0 {
            let key = OccluderKey { casters: casters_version, samples: settings.samples };
            let scene = match &cache.occluders {
                Some((k, scene)) if *k == key => scene.clone(),
                _ => {
                    cancel.check()?;
                    work.bvh_built = true;
                    let scene = Arc::new(RayScene::build(&casters, settings.samples));
                    cache.occluders = Some((key, scene.clone()));
                    scene
                }
            };
            out.occluders = Some(scene);
        }
        let mut kept: Vec<(MapKey, Arc<LightMap>)> = Vec::new();
        for ((source, shadow), &extent) in lights.sources.iter().zip(&lights.shadow_index).zip(&lights.extent) {
            if shadow.is_none() {
                continue;
            }
            let (resolution, softness) = (settings.resolution, settings.softness);
            let key = match (settings.method, *source) {
                (ShadowMethod::Ray, _) => {
                    out.lights.push(LightShadow::Ray { extent });
                    continue;
                }
                (ShadowMethod::Map, SourceLight::Directional { to_light, .. }) => {
                    let window = map::directional_window(&casters, -to_light, resolution);
                    MapKey::Directional { casters: casters_version, window, softness }
                }
                (ShadowMethod::Map, SourceLight::Point { position, .. }) => {
                    MapKey::Point { casters: casters_version, position, resolution, softness }
                }
            };
            let map = match cache.find(&kept, &key) {
                Some(map) => map,
                None => {
                    cancel.check()?;
                    work.maps_rendered += 1;
                    Arc::new(match key {
                        MapKey::Directional { window, .. } => LightMap::directional(&casters, window.as_ref(), softness),
                        MapKey::Point { position, .. } => LightMap::point(&casters, position, resolution, softness),
                    })
                }
            };
            kept.push((key, map.clone()));
            out.lights.push(LightShadow::Map(map));
        }
        cache.maps = kept;
        Ok((out, work))
    }

    /// Rays are cast (so shading should find `ShadowPoint::origin` with care).
    pub fn casts_rays(&self) -> bool {
        self.occluders.is_some()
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
