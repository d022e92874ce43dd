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
use crate::memory::{bytes_of, Budget, Use};
use crate::ray::Occluders;
use crate::scene::ShadowMethod;
use crate::shadow::{cube_windows, directional_window, CubeWindows, DirectionalWindow, LightMap, LightShadow, RayScene, Shadows};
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
    /// The map made from `key` in an earlier frame.
    fn find(&self, key: &MapKey) -> Option<Arc<LightMap>> {
        self.maps.iter().find(|(k, _)| k == key).map(|(_, m)| m.clone())
    }
}

/// How a frame gets a light's map.
enum Plan {
    /// From an earlier frame.
    Kept(Arc<LightMap>),
    /// As an earlier light of this frame (the same key).
    Same,
    Directional(Option<DirectionalWindow>),
    Point(CubeWindows),
}

impl Plan {
    /// The bytes the map holds once made.
    fn bytes(&self) -> u64 {
        match self {
            Plan::Kept(map) => map.bytes(),
            Plan::Same => 0,
            Plan::Directional(window) => window.as_ref().map_or(0, |w| LightMap::bytes_for(w.texels())),
            Plan::Point(windows) => LightMap::bytes_for(windows.texels()),
        }
    }
}

/// The maps (or rays' BVH) of every shadow-casting light of `frame`:
/// those of `cache` whose light and casters (version `casters`) are
/// unchanged, the others built (stopping when `cancel` is set), each
/// counted against `budget` before it is made. The cache then holds the
/// maps this frame uses, and the last BVH.
pub fn build_shadows(
    frame: &Frame,
    casters_version: u64,
    cache: &mut ShadowCache,
    budget: &mut Budget,
    cancel: &CancelToken,
) -> Result<(Shadows, ShadowWork)> {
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
                let triangles = casters.iter().map(|d| d.mesh.triangles.len()).sum();
                budget.take(Use::Shadows, Occluders::bytes_for(triangles), || format!("the shadow rays' BVH of {triangles} triangles"))?;
                work.bvh_built = true;
                let scene = Arc::new(RayScene::build(&casters, settings.samples));
                cache.occluders = Some((key, scene.clone()));
                scene
            }
        };
        out.occluders = Some(scene);
    }
    // Every map is planned, and counted against the budget, before any is rendered.
    let mut plans: Vec<(MapKey, Plan)> = Vec::new();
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
        let plan = match (cache.find(&key), key) {
            (Some(map), _) => Plan::Kept(map),
            _ if plans.iter().any(|(k, _)| *k == key) => Plan::Same,
            (None, MapKey::Directional { window, .. }) => Plan::Directional(window),
            (None, MapKey::Point { position, .. }) => Plan::Point(cube_windows(&casters, position, resolution, softness)),
        };
        plans.push((key, plan));
    }
    let bytes: u64 = plans.iter().map(|(_, plan)| plan.bytes()).sum();
    budget.take(Use::Shadows, bytes, || format!("the shadow maps of {} lights", plans.len()))?;
    let mut kept: Vec<(MapKey, Arc<LightMap>)> = Vec::new();
    for (key, plan) in plans {
        let softness = settings.softness;
        // A face's tiles while its depth is rendered (the placed copy is counted above).
        let mut depth = |clip_from_world, width: u32, height: u32| {
            let tiles = bytes_of::<f32>(width as usize * height as usize);
            budget.take(Use::Shadows, tiles, || format!("the tiles of a {width}×{height} shadow map face"))?;
            let depth = render_depth(&casters, clip_from_world, width, height);
            budget.release(Use::Shadows, tiles);
            Ok(depth)
        };
        let map = match plan {
            Plan::Kept(map) => map,
            Plan::Same => kept.iter().find(|(k, _)| *k == key).map(|(_, m)| m.clone()).expect("planned before"),
            Plan::Directional(window) => {
                cancel.check()?;
                work.maps_rendered += 1;
                Arc::new(LightMap::directional(window.as_ref(), softness, &mut depth)?)
            }
            Plan::Point(windows) => {
                cancel.check()?;
                work.maps_rendered += 1;
                Arc::new(LightMap::point(&windows, softness, &mut depth)?)
            }
        };
        kept.push((key, map.clone()));
        out.lights.push(LightShadow::Map(map));
    }
    cache.maps = kept;
    Ok((out, work))
}
