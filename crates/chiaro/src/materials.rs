//! Materials made ready to draw: consumes a scene material (or the
//! materials a model file brings) and the render settings; produces the
//! coefficients eq. 7 multiplies out (`ShadeMaterial`), the textures with
//! their sampler and UV transform (`SurfaceMaps`), the opacity K it is drawn
//! with and the visibility `Layer` that follows from them. Textures are
//! decoded once per renderer (`TextureCache`): a material prepared again
//! after a change reuses those it still names.

use crate::frame::surface::{AlphaUse, SurfaceMaps};
use crate::frame::Layer;
use crate::geometry::{AlphaMode, FileMaterial, TextureSource};
use crate::lighting::ShadeMaterial;
use crate::scene::{Material, Pattern, RenderSettings, TermSet, TextureMapping, TextureSpec, Transparency};
use crate::texture::{ColorSpace, Sampler, Texture, UvTransform};
use crate::{Error, Result};
use glam::{Mat2, Vec2, Vec3};
use std::sync::{Arc, Mutex, MutexGuard};

/// The textures a renderer has decoded, by where they came from and how
/// their channels are encoded.
#[derive(Default)]
pub struct TextureCache {
    loaded: Mutex<Vec<(TextureKey, ColorSpace, Arc<Texture>)>>,
}

#[derive(Clone, PartialEq)]
enum TextureKey {
    Source(TextureSource),
    Pattern(Pattern),
}

impl TextureCache {
    fn lock(&self) -> MutexGuard<'_, Vec<(TextureKey, ColorSpace, Arc<Texture>)>> {
        self.loaded.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The texture of `key`, made by `make` the first time it is asked for.
    fn get<E>(&self, key: TextureKey, space: ColorSpace, make: impl FnOnce() -> Result<Texture, E>) -> Result<Arc<Texture>, E> {
        let found = self.lock().iter().find(|(k, s, _)| *s == space && *k == key).map(|(_, _, t)| t.clone());
        if let Some(texture) = found {
            return Ok(texture);
        }
        let texture = Arc::new(make()?);
        self.lock().push((key, space, texture.clone()));
        Ok(texture)
    }

    /// The image of `source`, read and decoded the first time it is asked for.
    pub fn load(&self, source: &TextureSource, space: ColorSpace) -> Result<Arc<Texture>> {
        self.get(TextureKey::Source(source.clone()), space, || Texture::load(source, space))
    }

    /// Forgets the textures that no material holds any more.
    pub fn prune(&self) {
        self.lock().retain(|(_, _, t)| Arc::strong_count(t) > 1);
    }
}

/// One material, ready to draw.
pub struct Prepared {
    pub shade: ShadeMaterial,
    pub maps: Option<SurfaceMaps>,
    /// K as drawn: the material's own, or at most the x-ray opacity.
    pub view_opacity: f32,
    pub layer: Layer,
}

/// A scene material: its texture replaces C (so C counts as white where
/// there is one). A texture that cannot be read is an error: the scene asked for it.
pub fn prepare_scene_material(m: &Material, render: &RenderSettings, at: &str, textures: &TextureCache) -> Result<Prepared> {
    let load = |source: TextureSource, space| textures.load(&source, space).map_err(|e| Error::scene(at.to_string(), e.to_string()));
    let albedo = match &m.texture {
        None => None,
        Some(TextureSpec::File(path)) => Some(load(TextureSource::File(path.clone()), ColorSpace::Srgb)?),
        Some(TextureSpec::Pattern(p)) => {
            Some(textures.get(TextureKey::Pattern(*p), ColorSpace::Linear, || Ok::<_, Error>(Texture::from_pattern(p)))?)
        }
    };
    let bump = match &m.bump {
        Some(path) => Some((load(TextureSource::File(path.clone()), ColorSpace::Linear)?, m.bump_strength)),
        None => None,
    };
    let normal = match &m.normal_map {
        Some(path) => Some(load(TextureSource::File(path.clone()), ColorSpace::Linear)?),
        None => None,
    };
    let mapping = &m.mapping;
    let uv = UvTransform { scale: mapping.scale, offset: mapping.offset, rotation_deg: mapping.rotation_deg };
    let maps = SurfaceMaps {
        albedo,
        opacity: None,
        bump,
        normal,
        sampler: Sampler { wrap: [mapping.wrap; 2], filter: mapping.filter, anisotropy: mapping.anisotropy },
        uv_matrix: uv.matrix(),
        uv_offset: uv.offset,
        alpha: m.alpha_cutoff.map_or(AlphaUse::Blend, AlphaUse::Cutout),
    };
    let shade = ShadeMaterial::from_scene(&Material { color: if maps.albedo.is_some() { Vec3::ONE } else { m.color }, ..m.clone() });
    Ok(finish(shade, Some(maps).filter(SurfaceMaps::any), render))
}

/// A model file's material: map_Kd multiplies Kd and Ka. A texture that
/// cannot be read is dropped with a warning, as the importer does.
pub fn prepare_file_material(m: &FileMaterial, render: &RenderSettings, warnings: &mut Vec<String>, textures: &TextureCache) -> Prepared {
    let mut load = |source: &Option<TextureSource>, space| {
        let source = source.as_ref()?;
        textures.load(source, space).map_err(|e| warnings.push(format!("{e}; drawn without it"))).ok()
    };
    let maps = SurfaceMaps {
        albedo: load(&m.diffuse_texture, ColorSpace::Srgb),
        opacity: load(&m.opacity_texture, ColorSpace::Linear),
        bump: load(&m.bump_texture, ColorSpace::Linear).map(|t| (t, 1.0)),
        normal: load(&m.normal_texture, ColorSpace::Linear),
        sampler: Sampler { wrap: m.wrap, filter: TextureMapping::DEFAULT.filter, anisotropy: TextureMapping::DEFAULT.anisotropy },
        uv_matrix: Mat2::IDENTITY,
        uv_offset: Vec2::ZERO,
        alpha: match m.alpha {
            AlphaMode::Opaque => AlphaUse::Ignore,
            AlphaMode::Mask { cutoff } => AlphaUse::Cutout(cutoff),
            AlphaMode::Blend => AlphaUse::Blend,
        },
    };
    finish(ShadeMaterial::from_file(m), Some(maps).filter(SurfaceMaps::any), render)
}

/// K as drawn, and the layer: opaque surfaces hide what is behind them;
/// cut-outs are tested per sample; the others are composited (sorted) or
/// stippled (screen door). The terms left out by `render.terms` are zeroed.
fn finish(shade: ShadeMaterial, maps: Option<SurfaceMaps>, render: &RenderSettings) -> Prepared {
    let shade = only_terms(shade, render.terms);
    let view_opacity = if render.xray { shade.opacity.min(render.xray_opacity) } else { shade.opacity };
    let cutout = maps.as_ref().is_some_and(|m| matches!(m.alpha, AlphaUse::Cutout(_)));
    let blends = view_opacity < 1.0 || maps.as_ref().is_some_and(|m| m.alpha == AlphaUse::Blend && m.has_alpha());
    let layer = match (blends, render.transparency) {
        (true, Transparency::Sorted) => Layer::Transparent,
        (true, Transparency::ScreenDoor) => Layer::Tested,
        (false, _) if cutout => Layer::Tested,
        (false, _) => Layer::Opaque,
    };
    Prepared { shade, maps, view_opacity, layer }
}

/// The material with the coefficients of the terms not in `terms` set to
/// zero: Ka·C (ambient), Kd·C (diffuse; a texel multiplies it, so it stays
/// zero with textures) and S (specular, so W·S is zero for any W, Fresnel
/// too). Every shading algorithm reads these, so the split is exact.
fn only_terms(shade: ShadeMaterial, terms: TermSet) -> ShadeMaterial {
    let keep = |on: bool, v: Vec3| if on { v } else { Vec3::ZERO };
    ShadeMaterial {
        ambient: keep(terms.ambient, shade.ambient),
        diffuse: keep(terms.diffuse, shade.diffuse),
        specular_color: keep(terms.specular, shade.specular_color),
        ..shade
    }
}
