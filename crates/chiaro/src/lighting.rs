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
    /// Per source: its place among the shadow-casting sources, or None.
    pub shadow_index: Vec<Option<usize>>,
    /// How many sources cast shadows.
    pub shadowed: usize,
    /// Per source: its size for soft ray-traced shadows (a point light's
    /// radius, a directional light's angular radius in radians).
    pub extent: Vec<f32>,
}

impl LightSet {
    pub fn new(lights: &[Light]) -> LightSet {
        let mut set = LightSet::default();
        for light in lights {
            let (source, shadows, extent) = match *light {
                Light::Ambient { intensity } => {
                    set.ambient += intensity;
                    continue;
                }
                Light::Point { position, intensity, shadows, radius } => (SourceLight::Point { position, intensity }, shadows, radius),
                Light::Directional { direction, intensity, shadows, angle_deg } => {
                    let to_light = -direction.normalize_or_zero();
                    (SourceLight::Directional { to_light, intensity }, shadows, angle_deg.to_radians())
                }
            };
            set.sources.push(source);
            set.extent.push(extent);
            set.shadow_index.push(shadows.then_some(set.shadowed));
            set.shadowed += shadows as usize;
        }
        set
    }
}

/// Eq. 7 split by what shading scales separately: `diffuse` is the part a
/// texture's colour multiplies (the ambient and diffuse terms), `specular`
/// the highlights, which keep the light's colour.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Terms {
    pub diffuse: Vec3,
    pub specular: Vec3,
}

impl Terms {
    /// I = T·diffuse + specular, T the texel colour (1 without a texture).
    #[inline]
    pub fn combine(&self, albedo: Vec3) -> Vec3 {
        albedo * self.diffuse + self.specular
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
    /// K of eq. 12.
    pub opacity: f32,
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
            opacity: m.opacity,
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
            opacity: m.opacity,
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

/// Eq. 7 in groups: `out[0]` holds Ia·Ka·C and every source that casts no
/// shadow, `out[1 + j]` the j-th shadow-casting source — or, when
/// `out.len() == 1`, everything is in `out[0]`.
#[inline]
pub fn illuminate_terms(p: Vec3, n: Vec3, v: Vec3, m: &ShadeMaterial, lights: &LightSet, out: &mut [Terms]) {
    out.fill(Terms::default());
    out[0].diffuse = lights.ambient * m.ambient;
    for (light, shadow) in lights.sources.iter().zip(&lights.shadow_index) {
        let group = if out.len() > 1 { shadow.map_or(0, |j| 1 + j) } else { 0 };
        let t = source_terms(light, p, n, v, m);
        out[group].diffuse += t.diffuse;
        out[group].specular += t.specular;
    }
}

/// One source's IL·Kd·C·max(0, n·l) and IL·W·S·max(0, r·v)^n.
#[inline]
fn source_terms(light: &SourceLight, p: Vec3, n: Vec3, v: Vec3, m: &ShadeMaterial) -> Terms {
    let l = light.to_light(p);
    let n_dot_l = n.dot(l);
    if n_dot_l <= 0.0 {
        return Terms::default();
    }
    let highlight = match m.specular {
        SpecularModel::Phong => (2.0 * n_dot_l * n - l).dot(v),
        // Blinn: n·h with h = (l + v)/|l + v|.
        SpecularModel::Blinn => n.dot((l + v).normalize_or_zero()),
    };
    let specular = if highlight > 0.0 { highlight.powf(m.shininess) } else { 0.0 };
    let w = m.specular_weight(n_dot_l);
    Terms { diffuse: light.intensity() * m.diffuse * n_dot_l, specular: light.intensity() * (w * specular) * m.specular_color }
}

/// Eq. 7 for eight points at once, with one material: the same formula as
/// `source_terms`, lane by lane, with the texel colour T (`albedo`) in place
/// of C's share and each shadow-casting source j scaled by its visibility
/// `vis[j]` (all 1 when `vis` is empty):
/// I = T·Ia·Ka + Σ_L vis_L·IL·[T·Kd·max(0, n·l) + W·S·max(0, r·v)^n].
#[inline(always)]
pub fn illuminate_lanes(p: Vec3x8, n: Vec3x8, v: Vec3x8, m: &ShadeMaterial, lights: &LightSet, albedo: &Vec3x8, vis: &[F32x8]) -> Vec3x8 {
    let ambient = lights.ambient * m.ambient;
    let mut intensity = *albedo * Vec3x8::splat(ambient);
    for (light, shadow) in lights.sources.iter().zip(&lights.shadow_index) {
        let seen = match shadow {
            Some(j) if !vis.is_empty() => vis[*j],
            _ => F32x8::ONE,
        };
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
        let diffuse = n_dot_l.max(F32x8::ZERO) * seen;
        let il = light.intensity();
        let spec = weight * specular * seen;
        intensity.x += F32x8::splat(il.x) * (albedo.x * F32x8::splat(m.diffuse.x) * diffuse + spec * F32x8::splat(m.specular_color.x));
        intensity.y += F32x8::splat(il.y) * (albedo.y * F32x8::splat(m.diffuse.y) * diffuse + spec * F32x8::splat(m.specular_color.y));
        intensity.z += F32x8::splat(il.z) * (albedo.z * F32x8::splat(m.diffuse.z) * diffuse + spec * F32x8::splat(m.specular_color.z));
    }
    intensity
}
