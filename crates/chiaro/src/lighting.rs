//! The illumination model of DESIGN.md §1 (eq. 7), evaluated at one point.
//! Consumes the scene's lights and materials; produces `LightSet` and
//! `ShadeMaterial`, the forms the vertex and shading stages evaluate.

use crate::geometry::FileMaterial;
use crate::scene::{Light, Material, SpecularModel, SpecularWeight};
use crate::lanes::{F32x8, Vec3x8};
use glam::Vec3;

/// A light that has a direction: a point light, or a directional one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SourceLight {
    Point { position: Vec3, intensity: Vec3 },
    /// `to_light` is the unit vector towards the light (−direction).
    Directional { to_light: Vec3, intensity: Vec3 },
}

impl SourceLight {
    #[inline]
    pub fn intensity(&self) -> Vec3 {
        match *self {
            SourceLight::Point { intensity, .. } | SourceLight::Directional { intensity, .. } => intensity,
        }
    }

    /// l: the unit vector from `p` towards the light.
    #[inline]
    pub fn to_light(&self, p: Vec3) -> Vec3 {
        match *self {
            SourceLight::Point { position, .. } => (position - p).normalize_or_zero(),
            SourceLight::Directional { to_light, .. } => to_light,
        }
    }
}

/// The lights of a scene: ambient terms summed into one Ia, sources listed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightSet {
    pub ambient: Vec3,
    pub sources: Vec<SourceLight>,
}

impl LightSet {
    pub fn new(lights: &[Light]) -> LightSet {
        let mut set = LightSet::default();
        for light in lights {
            match *light {
                Light::Ambient { intensity } => set.ambient += intensity,
                Light::Point { position, intensity, .. } => {
                    set.sources.push(SourceLight::Point { position, intensity })
                }
                Light::Directional { direction, intensity, .. } => set.sources.push(SourceLight::Directional {
                    to_light: -direction.normalize_or_zero(),
                    intensity,
                }),
            }
        }
        set
    }
}

/// A material in the form eq. 7 multiplies out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadeMaterial {
    /// Ka·C.
    pub ambient: Vec3,
    /// Kd·C.
    pub diffuse: Vec3,
    /// Ks, the specular weight at normal incidence.
    pub ks: f32,
    /// S, the colour of the highlights.
    pub specular_color: Vec3,
    /// The exponent n.
    pub shininess: f32,
    pub specular: SpecularModel,
    pub weight: SpecularWeight,
}

impl ShadeMaterial {
    pub fn from_scene(m: &Material) -> ShadeMaterial {
        ShadeMaterial {
            ambient: m.ka * m.color,
            diffuse: m.kd * m.color,
            ks: m.ks,
            specular_color: m.specular_color,
            shininess: m.shininess,
            specular: m.specular,
            weight: m.specular_weight,
        }
    }

    /// An MTL material: Ka, Kd and Ks are colours; Ks is taken as W·S with W = 1.
    pub fn from_file(m: &FileMaterial) -> ShadeMaterial {
        ShadeMaterial {
            ambient: m.ambient,
            diffuse: m.diffuse,
            ks: 1.0,
            specular_color: m.specular,
            shininess: m.shininess,
            specular: SpecularModel::Phong,
            weight: SpecularWeight::Constant,
        }
    }

    /// W(θ): Ks, or Schlick's W = Ks + (1 − Ks)(1 − cos θ)^5 with cos θ = n·l.
    #[inline]
    fn specular_weight(&self, n_dot_l: f32) -> f32 {
        match self.weight {
            SpecularWeight::Constant => self.ks,
            SpecularWeight::Fresnel => {
                let m = 1.0 - n_dot_l;
                let m2 = m * m;
                self.ks + (1.0 - self.ks) * m2 * m2 * m
            }
        }
    }
}

/// Eq. 7 at a point with unit normal `n` and unit vector `v` to the viewer:
/// I = Ia·Ka·C + Σ_L IL·[Kd·C·max(0, n·l) + W·S·max(0, r·v)^n],
/// r = 2(n·l)n − l; the specular term is 0 where n·l ≤ 0.
#[inline]
pub fn illuminate(p: Vec3, n: Vec3, v: Vec3, m: &ShadeMaterial, lights: &LightSet) -> Vec3 {
    let mut intensity = lights.ambient * m.ambient;
    for light in &lights.sources {
        let l = light.to_light(p);
        let n_dot_l = n.dot(l);
        if n_dot_l <= 0.0 {
            continue;
        }
        let highlight = match m.specular {
            SpecularModel::Phong => (2.0 * n_dot_l * n - l).dot(v),
            // Blinn: n·h with h = (l + v)/|l + v|.
            SpecularModel::Blinn => n.dot((l + v).normalize_or_zero()),
        };
        let specular = if highlight > 0.0 { highlight.powf(m.shininess) } else { 0.0 };
        let w = m.specular_weight(n_dot_l);
        intensity += light.intensity() * (m.diffuse * n_dot_l + w * specular * m.specular_color);
    }
    intensity
}

/// Eq. 7 for eight points at once, with one material: the same formula as
/// `illuminate`, lane by lane.
#[inline(always)]
pub fn illuminate_lanes(p: Vec3x8, n: Vec3x8, v: Vec3x8, m: &ShadeMaterial, lights: &LightSet) -> Vec3x8 {
    let mut intensity = Vec3x8::splat(lights.ambient * m.ambient);
    for light in &lights.sources {
        let l = match *light {
            SourceLight::Point { position, .. } => (Vec3x8::splat(position) - p).normalize_or_zero(),
            SourceLight::Directional { to_light, .. } => Vec3x8::splat(to_light),
        };
        let n_dot_l = n.dot(l);
        let lit = n_dot_l.gt(F32x8::ZERO);
        let highlight = match m.specular {
            SpecularModel::Phong => (n.scale(n_dot_l + n_dot_l) - l).dot(v),
            SpecularModel::Blinn => n.dot((l + v).normalize_or_zero()),
        };
        let specular = F32x8::select(lit, highlight.powf(m.shininess), F32x8::ZERO);
        let weight = match m.weight {
            SpecularWeight::Constant => F32x8::splat(m.ks),
            SpecularWeight::Fresnel => {
                let c = F32x8::ONE - n_dot_l;
                let c2 = c * c;
                F32x8::splat(m.ks) + F32x8::splat(1.0 - m.ks) * c2 * c2 * c
            }
        };
        let diffuse = n_dot_l.max(F32x8::ZERO);
        let il = light.intensity();
        let spec = weight * specular;
        intensity.x += F32x8::splat(il.x) * (F32x8::splat(m.diffuse.x) * diffuse + spec * F32x8::splat(m.specular_color.x));
        intensity.y += F32x8::splat(il.y) * (F32x8::splat(m.diffuse.y) * diffuse + spec * F32x8::splat(m.specular_color.y));
        intensity.z += F32x8::splat(il.z) * (F32x8::splat(m.diffuse.z) * diffuse + spec * F32x8::splat(m.specular_color.z));
    }
    intensity
}
