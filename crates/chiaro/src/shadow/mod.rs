//! Shadows: for every light with `shadows = true`, which points of the scene
//! it reaches. One `LightShadow` per shadow-casting light, asked per shaded
//! sample for the fraction of the light that arrives there. The pipeline
//! builds them (`pipeline::shadows`, with its own depth pass); this module
//! only answers lookups.
//!
//! `map` solves the hidden-surface problem from each light with depth maps
//! (made by a depth pass it is given), percentage-closer filtered; `ray`
//! casts rays to the light through a BVH of the casters' triangles
//! (`crate::ray`).

pub mod map;
pub mod ray;

use crate::lighting::SourceLight;
use glam::Vec3;
pub use map::{cube_windows, directional_window, CubeWindows, DirectionalWindow, LightMap};
pub use ray::RayScene;
use std::sync::Arc;

/// How one light finds what it reaches.
pub enum LightShadow {
    Map(Arc<LightMap>),
    /// Rays through the scene's BVH towards a light of this size (0: hard).
    Ray {
        extent: f32,
    },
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

impl Shadows {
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
