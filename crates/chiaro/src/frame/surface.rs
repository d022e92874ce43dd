//! Surface detail of one material: the textures that replace C (the
//! "wallpaper"), scale its opacity, and perturb its shading normal, with
//! the sampler and UV transform they are read through. Consumed by shading
//! and by the tested and transparent passes; produced by the renderer from
//! the scene's and the model file's materials.

use crate::texture::{bump_normal, normal_map_normal, Sampler, Texture};
use glam::{Mat2, Vec2, Vec3, Vec4};
use std::sync::Arc;

/// What the alpha of a material's textures does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AlphaUse {
    /// Ignored: the surface is as opaque as its K says.
    Ignore,
    /// Samples with alpha below the cutoff are not covered at all.
    Cutout(f32),
    /// Alpha multiplies K.
    Blend,
}

/// A material's textures (each optional) and how they are laid on the surface.
#[derive(Clone, Debug)]
pub struct SurfaceMaps {
    /// Replaces C in the ambient and diffuse terms; its alpha per `alpha`.
    pub albedo: Option<Arc<Texture>>,
    /// A scalar opacity map (red channel) multiplying K.
    pub opacity: Option<Arc<Texture>>,
    /// A height map and its strength.
    pub bump: Option<(Arc<Texture>, f32)>,
    /// A tangent-space normal map.
    pub normal: Option<Arc<Texture>>,
    pub sampler: Sampler,
    /// uv' = M·uv + offset.
    pub uv_matrix: Mat2,
    pub uv_offset: Vec2,
    pub alpha: AlphaUse,
}

impl SurfaceMaps {
    /// Some map is there.
    pub fn any(&self) -> bool {
        self.albedo.is_some() || self.opacity.is_some() || self.bump.is_some() || self.normal.is_some()
    }

    /// The normal is perturbed (which needs tangent frames).
    pub fn perturbs_normal(&self) -> bool {
        self.bump.is_some() || self.normal.is_some()
    }

    /// Some texture has an alpha (or opacity) that matters.
    pub fn has_alpha(&self) -> bool {
        self.alpha != AlphaUse::Ignore && (self.albedo.as_ref().is_some_and(|t| t.has_alpha()) || self.opacity.is_some())
    }

    /// The texel colour T and its alpha (times the opacity map) at `uv`
    /// (already transformed); what the alpha means is `alpha`'s business.
    #[inline]
    pub fn albedo_alpha(&self, uv: Vec2, duv_dx: Vec2, duv_dy: Vec2) -> (Vec3, f32) {
        let (mut t, mut a) = (Vec3::ONE, 1.0);
        if let Some(tex) = &self.albedo {
            let texel = tex.sample(&self.sampler, uv, duv_dx, duv_dy);
            (t, a) = (texel.truncate(), texel.w);
        }
        if let Some(tex) = &self.opacity {
            a *= tex.sample(&self.sampler, uv, duv_dx, duv_dy).x;
        }
        (t, a)
    }

    /// The factor alpha puts on K: alpha itself when blended, else 1.
    #[inline]
    pub fn blend(&self, alpha: f32) -> f32 {
        if self.alpha == AlphaUse::Blend {
            alpha
        } else {
            1.0
        }
    }

    /// The shading normal `n` (front side) perturbed by the bump and normal maps.
    #[inline]
    pub fn perturb(&self, n: Vec3, tangent: Vec4, uv: Vec2, duv_dx: Vec2, duv_dy: Vec2) -> Vec3 {
        let mut n = n;
        if let Some(map) = &self.normal {
            n = normal_map_normal(map, &self.sampler, uv, duv_dx, duv_dy, n, tangent);
        }
        if let Some((height, strength)) = &self.bump {
            n = bump_normal(height, &self.sampler, uv, duv_dx, duv_dy, n, tangent, *strength);
        }
        n
    }

    /// uv' = M·uv + offset.
    #[inline]
    pub fn transform(&self, uv: Vec2) -> Vec2 {
        self.uv_matrix * uv + self.uv_offset
    }
}
