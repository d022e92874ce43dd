//! The illumination model of DESIGN.md §1 (eq. 7), evaluated at one point.
//! Consumes the scene's lights and materials; produces `LightSet` and
//! `ShadeMaterial`, the forms the vertex and shading stages evaluate.

use crate::geometry::FileMaterial;
use crate::lanes::{F32x8, Lane, V3};
use crate::scene::{Light, Material, SpecularModel, SpecularWeight};
use glam::Vec3;

/// A light that has a direction: a point light, or a directional one, with
/// the intensities of its diffuse and specular terms (both IL unless the
/// scene gives them apart).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SourceLight {
    Point {
        position: Vec3,
        diffuse: Vec3,
        specular: Vec3,
    },
    /// `to_light` is the unit vector towards the light (−direction).
    Directional {
        to_light: Vec3,
        diffuse: Vec3,
        specular: Vec3,
    },
}

impl SourceLight {
    /// The intensities of its diffuse and its specular term.
    #[inline]
    pub fn intensities(&self) -> (Vec3, Vec3) {
        match *self {
            SourceLight::Point { diffuse, specular, .. } | SourceLight::Directional { diffuse, specular, .. } => (diffuse, specular),
        }
    }

    /// l: the unit vector from `p` towards the light.
    #[inline]
    pub fn to_light(self, p: Vec3) -> Vec3 {
        match self {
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
    /// The j-th shadow-casting source's place in `sources`.
    pub shadow_sources: Vec<usize>,
    /// Per source: its size for soft ray-traced shadows (a point light's
    /// radius, a directional light's angular radius in radians).
    pub extent: Vec<f32>,
}

impl LightSet {
    pub fn new(lights: &[Light]) -> LightSet {
        let mut set = LightSet::default();
        for light in lights {
            let (diffuse, specular) = light.source_intensities().unwrap_or_default();
            let (source, shadows, extent) = match *light {
                Light::Ambient { intensity } => {
                    set.ambient += intensity;
                    continue;
                }
                Light::Point { position, shadows, radius, .. } => (SourceLight::Point { position, diffuse, specular }, shadows, radius),
                Light::Directional { direction, shadows, angle_deg, .. } => {
                    let to_light = -direction.normalize_or_zero();
                    (SourceLight::Directional { to_light, diffuse, specular }, shadows, angle_deg.to_radians())
                }
            };
            set.sources.push(source);
            set.extent.push(extent);
            set.shadow_index.push(shadows.then_some(set.shadowed));
            if shadows {
                set.shadow_sources.push(set.sources.len() - 1);
            }
            set.shadowed += shadows as usize;
        }
        set
    }

    /// The j-th shadow-casting source.
    #[inline]
    pub fn shadow_source(&self, j: usize) -> &SourceLight {
        &self.sources[self.shadow_sources[j]]
    }
}

/// Eq. 7 split by what shading scales separately: `diffuse` is the part a
/// texture's colour multiplies (the ambient and diffuse terms), `specular`
/// the highlights, which keep the light's colour. For one point (`Terms`)
/// or eight (`Terms<F32x8>`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Terms<L = f32> {
    pub diffuse: V3<L>,
    pub specular: V3<L>,
}

impl<L: Lane> Terms<L> {
    /// I = T·diffuse + specular, T the texel colour (1 without a texture).
    #[inline(always)]
    pub fn combine(&self, albedo: V3<L>) -> V3<L> {
        albedo * self.diffuse + self.specular
    }

    /// Both parts scaled by `s`.
    #[inline(always)]
    pub fn scale(&self, s: L) -> Terms<L> {
        Terms { diffuse: self.diffuse.scale(s), specular: self.specular.scale(s) }
    }
}

impl<L: Lane> std::ops::Add for Terms<L> {
    type Output = Terms<L>;
    #[inline(always)]
    fn add(self, o: Terms<L>) -> Terms<L> {
        Terms { diffuse: self.diffuse + o.diffuse, specular: self.specular + o.specular }
    }
}

impl Terms<F32x8> {
    /// Lane `i` as one point's terms.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Terms {
        Terms { diffuse: self.diffuse.lane(i).into(), specular: self.specular.lane(i).into() }
    }
}

/// I = Σ_g vis_g · (T·diffuse_g + specular_g) over the `count` groups of
/// `illuminate` (`group(g)`), with vis_0 = 1 and vis_(1+j) = `vis(j, light)`
/// the visibility of the j-th shadow-casting light, `light` its share.
#[inline(always)]
pub fn combine_groups<L: Lane>(
    count: usize,
    group: impl Fn(usize) -> Terms<L>,
    albedo: V3<L>,
    mut vis: impl FnMut(usize, V3<L>) -> L,
) -> V3<L> {
    let mut c = group(0).combine(albedo);
    for j in 0..count - 1 {
        let light = group(1 + j).combine(albedo);
        c = c + light.scale(vis(j, light));
    }
    c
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
    #[inline(always)]
    fn specular_weight<L: Lane>(&self, n_dot_l: L) -> L {
        let ks = L::splat(self.ks);
        match self.weight {
            SpecularWeight::Constant => ks,
            SpecularWeight::Fresnel => {
                let m = L::splat(1.0) - n_dot_l;
                let m2 = m * m;
                ks + L::splat(1.0 - self.ks) * m2 * m2 * m
            }
        }
    }
}

/// Eq. 7 in groups, at one point or eight (`L`): `out[0]` holds Ia·Ka·C
/// and every source that casts no shadow, `out[1 + j]` the j-th
/// shadow-casting source — or, when `out.len() == 1`, everything is in
/// `out[0]`. The texel colour T later multiplies the diffuse parts
/// (`Terms::combine`), the visibility of each source its group
/// (`combine_groups`).
#[inline(always)]
pub fn illuminate<L: Lane>(p: V3<L>, n: V3<L>, v: V3<L>, m: &ShadeMaterial, lights: &LightSet, out: &mut [Terms<L>]) {
    out.fill(Terms::default());
    out[0].diffuse = V3::splat(lights.ambient * m.ambient);
    for (light, shadow) in lights.sources.iter().zip(&lights.shadow_index) {
        let group = if out.len() > 1 { shadow.map_or(0, |j| 1 + j) } else { 0 };
        out[group] = out[group] + source_terms(light, p, n, v, m);
    }
}

/// One source's IL_d·Kd·C·max(0, n·l) and IL_s·W·S·max(0, r·v)^n (IL_d and
/// IL_s its diffuse and specular intensities, both IL by default), with
/// r = 2(n·l)n − l (Phong) or, for Blinn, n·h in place of r·v with
/// h = (l + v)/|l + v|; the highlight is 0 where n·l ≤ 0.
#[inline(always)]
fn source_terms<L: Lane>(light: &SourceLight, p: V3<L>, n: V3<L>, v: V3<L>, m: &ShadeMaterial) -> Terms<L> {
    let l = match *light {
        SourceLight::Point { position, .. } => (V3::splat(position) - p).normalize_or_zero(),
        SourceLight::Directional { to_light, .. } => V3::splat(to_light),
    };
    let n_dot_l = n.dot(l);
    let highlight = match m.specular {
        SpecularModel::Phong => (n.scale(n_dot_l + n_dot_l) - l).dot(v),
        SpecularModel::Blinn => n.dot((l + v).normalize_or_zero()),
    };
    let zero = L::splat(0.0);
    let specular = n_dot_l.where_positive(highlight.pow_positive(m.shininess), zero);
    let (il_d, il_s) = light.intensities();
    Terms {
        diffuse: V3::splat(il_d) * V3::splat(m.diffuse).scale(n_dot_l.max(zero)),
        specular: V3::splat(il_s) * V3::splat(m.specular_color).scale(m.specular_weight(n_dot_l) * specular),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes::{Vec3x8, LANES};

    /// Eq. 7 of DESIGN.md §1 written out for one point, term by term.
    fn closed_form(p: Vec3, n: Vec3, v: Vec3, m: &Material, lights: &[Light]) -> Vec3 {
        let mut i = Vec3::ZERO;
        for light in lights {
            let l = match *light {
                Light::Ambient { intensity } => {
                    i += intensity * m.ka * m.color;
                    continue;
                }
                Light::Point { position, .. } => (position - p).normalize(),
                Light::Directional { direction, .. } => -direction.normalize(),
            };
            let (il_d, il_s) = light.source_intensities().unwrap();
            let cos = n.dot(l);
            if cos <= 0.0 {
                continue;
            }
            let highlight = match m.specular {
                SpecularModel::Phong => (2.0 * cos * n - l).dot(v),
                SpecularModel::Blinn => n.dot((l + v).normalize()),
            };
            let w = match m.specular_weight {
                SpecularWeight::Constant => m.ks,
                SpecularWeight::Fresnel => m.ks + (1.0 - m.ks) * (1.0 - cos).powi(5),
            };
            i += il_d * m.kd * m.color * cos + il_s * w * m.specular_color * highlight.max(0.0).powf(m.shininess);
        }
        i
    }

    /// Four lights; the directional one and the second point light have
    /// diffuse and specular intensities of their own.
    fn lights() -> Vec<Light> {
        vec![
            Light::Ambient { intensity: Vec3::new(0.2, 0.25, 0.3) },
            Light::point(Vec3::new(2.0, 3.0, 4.0), Vec3::new(0.9, 0.8, 0.7)).with_shadows(),
            Light::directional(Vec3::new(-1.0, -0.5, -2.0), Vec3::new(0.4, 0.5, 0.6))
                .with_split(Vec3::new(0.1, 0.6, 0.2), Vec3::new(0.8, 0.1, 0.4)),
            Light::point(Vec3::new(-3.0, 0.5, 1.0), Vec3::new(0.3, 0.3, 0.5))
                .with_shadows()
                .with_split(Vec3::new(0.7, 0.2, 0.1), Vec3::ZERO),
        ]
    }

    fn materials() -> Vec<Material> {
        let base = Material {
            color: Vec3::new(0.8, 0.5, 0.3),
            ka: 0.3,
            kd: 0.6,
            ks: 0.5,
            shininess: 20.0,
            specular_color: Vec3::new(1.0, 0.9, 0.8),
            ..Material::DEFAULT
        };
        let mut all = Vec::new();
        for specular in [SpecularModel::Phong, SpecularModel::Blinn] {
            for specular_weight in [SpecularWeight::Constant, SpecularWeight::Fresnel] {
                all.push(Material { specular, specular_weight, ..base.clone() });
            }
        }
        all
    }

    /// Points on a unit sphere seen from (0, 0, 5): normals facing every light and none.
    fn points() -> impl Iterator<Item = (Vec3, Vec3, Vec3)> {
        (0..64).map(|k| {
            let (theta, phi) = (k as f32 * 0.41, k as f32 * 0.23 - 1.2);
            let n = Vec3::new(phi.cos() * theta.cos(), phi.sin(), phi.cos() * theta.sin());
            (n, n, (Vec3::new(0.0, 0.0, 5.0) - n).normalize())
        })
    }

    #[test]
    fn one_lane_is_eq_7_in_closed_form() {
        let lights = lights();
        let set = LightSet::new(&lights);
        for material in materials() {
            let m = ShadeMaterial::from_scene(&material);
            for (p, n, v) in points() {
                let mut one = [Terms::default()];
                illuminate(p.into(), n.into(), v.into(), &m, &set, &mut one);
                let got = Vec3::from(one[0].combine(V3::splat(Vec3::ONE)));
                let want = closed_form(p, n, v, &material, &lights);
                assert!(
                    (got - want).abs().max_element() < 1e-5,
                    "{:?} {:?} at n = {n}: {got} ≠ {want}",
                    material.specular,
                    material.specular_weight
                );
            }
        }
    }

    #[test]
    fn groups_sum_to_the_whole_and_keep_the_texel_off_the_highlights() {
        let set = LightSet::new(&lights());
        let m = ShadeMaterial::from_scene(&materials()[0]);
        let t = V3::from(Vec3::new(0.5, 0.25, 1.0));
        for (p, n, v) in points() {
            let (mut whole, mut groups) = ([Terms::default()], [Terms::default(); 3]);
            illuminate(p.into(), n.into(), v.into(), &m, &set, &mut whole);
            illuminate(p.into(), n.into(), v.into(), &m, &set, &mut groups);
            let all = Vec3::from(combine_groups(3, |g| groups[g], t, |_, _| 1.0));
            assert!((all - Vec3::from(whole[0].combine(t))).abs().max_element() < 1e-6);
            // Light 1 in shadow: exactly its group is gone.
            let lit = Vec3::from(combine_groups(3, |g| groups[g], t, |j, _| if j == 0 { 0.0 } else { 1.0 }));
            assert_eq!(lit, Vec3::from(groups[0].combine(t) + groups[2].combine(t)));
            // T multiplies the ambient and diffuse parts only.
            let plain = whole[0].combine(V3::splat(Vec3::ONE));
            let change = Vec3::from(whole[0].combine(t) - plain) - Vec3::from((t - V3::splat(Vec3::ONE)) * whole[0].diffuse);
            assert!(change.abs().max_element() < 1e-6, "{change}");
        }
    }

    #[test]
    fn eight_lanes_are_eight_single_points() {
        let set = LightSet::new(&lights());
        let all: Vec<_> = points().collect();
        for material in materials() {
            let m = ShadeMaterial::from_scene(&material);
            for chunk in all.chunks(LANES) {
                let (mut p, mut n, mut v) = (Vec3x8::default(), Vec3x8::default(), Vec3x8::default());
                for (k, (pk, nk, vk)) in chunk.iter().enumerate() {
                    p.set_lane(k, *pk);
                    n.set_lane(k, *nk);
                    v.set_lane(k, *vk);
                }
                let mut lanes = [Terms::<F32x8>::default(); 3];
                illuminate(p, n, v, &m, &set, &mut lanes);
                for (k, (pk, nk, vk)) in chunk.iter().enumerate() {
                    let mut one = [Terms::default(); 3];
                    illuminate((*pk).into(), (*nk).into(), (*vk).into(), &m, &set, &mut one);
                    for g in 0..3 {
                        let (a, b) = (lanes[g].lane(k), one[g]);
                        let d = (Vec3::from(a.diffuse) - Vec3::from(b.diffuse))
                            .abs()
                            .max_element()
                            .max((Vec3::from(a.specular) - Vec3::from(b.specular)).abs().max_element());
                        // The lanes' power is a polynomial approximation (`F32x8::powf`).
                        assert!(d < 2e-5, "lane {k} group {g}: {a:?} ≠ {b:?}");
                    }
                }
            }
        }
    }
}
