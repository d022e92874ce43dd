//! Ray-traced shadows: the casters' world triangles in a BVH
//! (`crate::ray::Occluders`), each with the transmittance 1 − K of its
//! material; one ray per point towards a hard light, or `samples` rays to
//! points of a light of some size (soft shadows), averaged.

use super::ShadowPoint;
use crate::frame::Draw;
use crate::lighting::SourceLight;
use crate::ray::{light_cone_samples, light_disk_samples, offset_origin, Occluders};
use crate::scene::limits::MAX_SHADOW_SAMPLES;
use glam::Vec3;

/// The scene as shadow rays see it.
pub struct RayScene {
    occluders: Occluders,
    /// Rays per point for lights with an extent.
    samples: u32,
}

impl RayScene {
    pub fn build(casters: &[&Draw], samples: u32) -> RayScene {
        let (mut tris, mut transmittance) = (Vec::new(), Vec::new());
        for d in casters {
            let world: Vec<Vec3> = d.mesh.positions.iter().map(|&p| d.world_from_object.transform_point3(p)).collect();
            for (t, tri) in d.mesh.triangles.iter().enumerate() {
                tris.push(tri.map(|i| world[i as usize]));
                transmittance.push(1.0 - d.materials[d.material_of_triangle(t)].opacity);
            }
        }
        RayScene { occluders: Occluders::build(tris, transmittance), samples: samples.min(MAX_SHADOW_SAMPLES) }
    }

    /// The fraction of `source` (of size `extent`) reaching `at`, whose
    /// geometric normal turned towards the light is `ng`.
    #[inline]
    pub fn visibility(&self, source: &SourceLight, extent: f32, at: &ShadowPoint, ng: Vec3) -> f32 {
        let origin = offset_origin(at.origin, ng);
        if extent <= 0.0 {
            return match *source {
                SourceLight::Point { position, .. } => self.occluders.transmittance(origin, position),
                SourceLight::Directional { to_light, .. } => self.occluders.transmittance_dir(origin, to_light),
            };
        }
        let mut targets = [Vec3::ZERO; MAX_SHADOW_SAMPLES as usize];
        let seed = seed_of(at.p);
        let (count, sum) = match *source {
            SourceLight::Point { position, .. } => {
                let n = light_disk_samples(at.p, position, extent, self.samples, seed, &mut targets);
                (n, targets[..n].iter().map(|&t| self.occluders.transmittance(origin, t)).sum::<f32>())
            }
            SourceLight::Directional { to_light, .. } => {
                let n = light_cone_samples(to_light, extent, self.samples, seed, &mut targets);
                (n, targets[..n].iter().map(|&d| self.occluders.transmittance_dir(origin, d)).sum::<f32>())
            }
        };
        if count == 0 {
            1.0
        } else {
            sum / count as f32
        }
    }
}

/// A hash of the point's coordinates: the same point gets the same rays
/// whatever the thread count, and neighbouring points different ones.
#[inline]
fn seed_of(p: Vec3) -> u32 {
    let mut h = 0x811c_9dc5u32;
    for v in [p.x, p.y, p.z] {
        h = (h ^ v.to_bits()).wrapping_mul(0x0100_0193);
        h ^= h >> 15;
    }
    h
}
