//! glTF materials as `FileMaterial`s: the metallic-roughness parameters read
//! as Phong colours, the base colour and normal textures, the sampler's wrap
//! and the alpha mode. Problems with textures are warnings.

use super::buffers::image_source;
use super::{Doc, Warning};
use crate::geometry::{AlphaMode, FileMaterial, TextureSource};
use crate::scene::TextureWrap;
use ::gltf::json::material::AlphaMode as GltfAlpha;
use ::gltf::json::texture::{Texture, WrappingMode};
use ::gltf::json::validation::Checked;
use ::gltf::json::{self, Index};
use glam::Vec3;
use std::collections::HashMap;

/// The materials the primitives use, each made once, in order of first use.
#[derive(Default)]
pub(super) struct Materials {
    list: Vec<FileMaterial>,
    ids: HashMap<Option<usize>, u32>,
}

impl Materials {
    /// The mesh material id of glTF material `index` (None: the default).
    pub(super) fn id(&mut self, doc: &Doc, index: Option<Index<json::Material>>, warnings: &mut Vec<Warning>) -> u32 {
        let key = index.map(|i| i.value());
        if let Some(&id) = self.ids.get(&key) {
            return id;
        }
        let material = match index.map(|i| (i.value(), doc.root.get(i))) {
            None => default_material(),
            Some((i, Some(material))) => file_material(doc, i, material, warnings),
            Some((i, None)) => {
                doc.warn(warnings, format_args!("material {i} does not exist; the default is used"));
                default_material()
            }
        };
        let id = self.list.len() as u32;
        self.list.push(material);
        self.ids.insert(key, id);
        id
    }

    pub(super) fn into_list(self) -> Vec<FileMaterial> {
        self.list
    }
}

/// glTF's default material as chiaro has it: the documented grey, opaque.
fn default_material() -> FileMaterial {
    FileMaterial { alpha: AlphaMode::Opaque, ..FileMaterial::DEFAULT_GREY }
}

/// Material `i` as Phong colours: ambient = diffuse = the base colour.
fn file_material(doc: &Doc, i: usize, m: &json::Material, warnings: &mut Vec<Warning>) -> FileMaterial {
    let pbr = &m.pbr_metallic_roughness;
    let [r, g, b, a] = pbr.base_color_factor.0;
    let base = Vec3::new(r, g, b);
    let metallic = pbr.metallic_factor.0.clamp(0.0, 1.0);
    let alpha = match m.alpha_mode {
        Checked::Valid(GltfAlpha::Opaque) => AlphaMode::Opaque,
        Checked::Valid(GltfAlpha::Mask) => AlphaMode::Mask { cutoff: m.alpha_cutoff.map_or(0.5, |c| c.0) },
        Checked::Valid(GltfAlpha::Blend) => AlphaMode::Blend,
        Checked::Invalid => {
            doc.warn(warnings, format_args!("material {i}: unknown alphaMode; OPAQUE is used"));
            AlphaMode::Opaque
        }
    };
    let mut read_texture = |slot: &str, index, tex_coord| texture(doc, &format!("material {i} {slot}"), index, tex_coord, warnings);
    let base_texture = pbr.base_color_texture.as_ref().and_then(|t| read_texture("baseColorTexture", t.index, t.tex_coord));
    let normal_texture = m.normal_texture.as_ref().and_then(|t| read_texture("normalTexture", t.index, t.tex_coord));
    let wrap = base_texture.as_ref().or(normal_texture.as_ref()).map_or([TextureWrap::Repeat; 2], |t| t.1);
    FileMaterial {
        name: m.name.clone().unwrap_or_else(|| format!("material {i}")),
        ambient: base,
        diffuse: base,
        // specular = mix(0.04, base, metallic): dielectrics reflect 4 %, metals their colour.
        specular: Vec3::splat(0.04).lerp(base, metallic),
        shininess: shininess(pbr.roughness_factor.0.clamp(0.0, 1.0)),
        // OPAQUE ignores the alpha of the base colour.
        opacity: if alpha == AlphaMode::Opaque { 1.0 } else { a.clamp(0.0, 1.0) },
        diffuse_texture: base_texture.map(|t| t.0),
        opacity_texture: None,
        normal_texture: normal_texture.map(|t| t.0),
        bump_texture: None,
        wrap,
        alpha,
    }
}

/// The Phong exponent of a roughness: n = 2/α² − 2 with α = roughness²,
/// clamped to 1..=1000.
fn shininess(roughness: f32) -> f32 {
    let alpha = roughness * roughness;
    (2.0 / (alpha * alpha) - 2.0).clamp(1.0, 1000.0)
}

/// The image and wrap modes of texture `index`; None (with a warning) when
/// the texture or its image is missing.
fn texture(
    doc: &Doc,
    slot: &str,
    index: Index<Texture>,
    tex_coord: u32,
    warnings: &mut Vec<Warning>,
) -> Option<(TextureSource, [TextureWrap; 2])> {
    if tex_coord != 0 {
        doc.warn(warnings, format_args!("{slot}: uses TEXCOORD_{tex_coord}; TEXCOORD_0 is used instead"));
    }
    let Some(texture) = doc.root.get(index) else {
        doc.warn(warnings, format_args!("{slot}: texture {} does not exist; ignored", index.value()));
        return None;
    };
    let source = image_source(doc, texture.source).map_err(|why| doc.warn(warnings, format_args!("{slot}: {why}; ignored"))).ok()?;
    let sampler = texture.sampler.and_then(|s| {
        let found = doc.root.get(s);
        if found.is_none() {
            doc.warn(warnings, format_args!("{slot}: sampler {} does not exist", s.value()));
        }
        found
    });
    let modes = sampler.map_or([Checked::Valid(WrappingMode::Repeat); 2], |s| [s.wrap_s, s.wrap_t]);
    if modes.contains(&Checked::Invalid) {
        doc.warn(warnings, format_args!("{slot}: unknown wrap mode; REPEAT is used"));
    }
    Some((source, modes.map(wrap)))
}

/// A sampler wrap mode (33071 clamp, 33648 mirror, 10497 repeat: the default).
fn wrap(mode: Checked<WrappingMode>) -> TextureWrap {
    match mode {
        Checked::Valid(WrappingMode::ClampToEdge) => TextureWrap::Clamp,
        Checked::Valid(WrappingMode::MirroredRepeat) => TextureWrap::Mirror,
        Checked::Valid(WrappingMode::Repeat) | Checked::Invalid => TextureWrap::Repeat,
    }
}
