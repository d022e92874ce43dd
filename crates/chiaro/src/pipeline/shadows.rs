//! The shadow stage: the maps (or the rays' BVH) of every shadow-casting
//! light, before the frame is rasterised. Consumes the frame's draws (those
//! that cast shadows) and lights; produces `Shadows`, which shading asks.
//! A map's depth is rendered by this pipeline's own depth pass (`depth`).
//!
//! Maps and the BVH are kept between frames (`ShadowCache`): a map is made
//! again only when its light or the casters changed (a directional map is
//! fitted to the casters, never to the view), the BVH only when the
//! casters did.

use super::depth::render_depth;
use crate::cancel::CancelToken;
use crate::frame::{Draw, Frame};
use crate::lighting::SourceLight;
use crate::scene::ShadowMethod;
use crate::shadow::{directional_window, DirectionalWindow, LightMap, LightShadow, RayScene, Shadows};
use crate::Result;
use glam::Vec3;
use std::sync::Arc;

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

/// The maps (or rays' BVH) of every shadow-casting light of `frame`:
/// those of `cache` whose light and casters (version `casters`) are
/// unchanged, the others built (stopping when `cancel` is set). The
/// cache then holds the maps this frame uses, and the last BVH.
pub fn build_shadows(frame: &Frame, casters_version: u64, cache: &mut ShadowCache, cancel: &CancelToken) -> Result<(Shadows, ShadowWork)> {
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
                let window = directional_window(&casters, -to_light, resolution);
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
                let depth = |clip_from_world, width, height| render_depth(&casters, clip_from_world, width, height);
                Arc::new(match key {
                    MapKey::Directional { window, .. } => LightMap::directional(window.as_ref(), softness, &depth),
                    MapKey::Point { position, .. } => LightMap::point(&casters, position, resolution, softness, &depth),
                })
            }
        };
        kept.push((key, map.clone()));
        out.lights.push(LightShadow::Map(map));
    }
    cache.maps = kept;
    Ok((out, work))
}
