//! `[materials.NAME]` → `Material`: the coefficients of eq. 7, opacity, and
//! the texture keys (an image file or a pattern table, how it is laid on the
//! surface, alpha cut-out, bump and normal maps). Texture paths are joined to
//! the scene's folder; whether the files exist is the texture loader's business.

use super::limits::MAX_ANISOTROPY;
use super::model::*;
use super::read::{type_error, Bounds, Section};
use super::tree::Value;
use crate::Result;
use glam::Vec3;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const MATERIAL_KEYS: [&str; 21] = [
    "color",
    "ka",
    "kd",
    "ks",
    "shininess",
    "specular_color",
    "specular",
    "specular_weight",
    "opacity",
    "texture",
    "uv",
    "uv_scale",
    "uv_offset",
    "uv_rotation",
    "wrap",
    "filter",
    "anisotropy",
    "alpha_cutoff",
    "bump",
    "bump_strength",
    "normal_map",
];
const SPECULAR_MODELS: [(&str, SpecularModel); 2] =
    [("phong", SpecularModel::Phong), ("blinn", SpecularModel::Blinn)];
const SPECULAR_WEIGHTS: [(&str, SpecularWeight); 2] =
    [("constant", SpecularWeight::Constant), ("fresnel", SpecularWeight::Fresnel)];
const PROJECTIONS: [(&str, UvProjection); 5] = [
    ("mesh", UvProjection::Mesh),
    ("planar", UvProjection::Planar),
    ("box", UvProjection::Box),
    ("cylindrical", UvProjection::Cylindrical),
    ("spherical", UvProjection::Spherical),
];
const WRAPS: [(&str, TextureWrap); 3] =
    [("repeat", TextureWrap::Repeat), ("clamp", TextureWrap::Clamp), ("mirror", TextureWrap::Mirror)];
const FILTERS: [(&str, TextureFilter); 3] = [
    ("nearest", TextureFilter::Nearest),
    ("bilinear", TextureFilter::Bilinear),
    ("trilinear", TextureFilter::Trilinear),
];
const PATTERNS: [(&str, PatternKind); 3] =
    [("checker", PatternKind::Checker), ("grid", PatternKind::Grid), ("stripes", PatternKind::Stripes)];
const PATTERN_KEYS: [&str; 4] = ["pattern", "scale", "colors", "line_width"];

pub(crate) fn read_materials(s: &Section, base_dir: &Path) -> Result<BTreeMap<String, Material>> {
    let mut materials = BTreeMap::new();
    for (name, node) in s.entries() {
        let section = Section::of(s.ctx, node, s.key_path(name))?;
        materials.insert(name.clone(), read_material(&section, base_dir)?);
    }
    Ok(materials)
}

fn read_material(s: &Section, base_dir: &Path) -> Result<Material> {
    s.check_keys(&MATERIAL_KEYS)?;
    let d = Material::DEFAULT;
    let path = |key: &str| -> Result<Option<PathBuf>> { Ok(s.opt_string(key)?.map(|f| base_dir.join(f))) };
    Ok(Material {
        color: s.vec3("color", d.color, Bounds::NonNegative)?,
        ka: s.number("ka", d.ka, Bounds::UNIT)?,
        kd: s.number("kd", d.kd, Bounds::UNIT)?,
        ks: s.number("ks", d.ks, Bounds::UNIT)?,
        shininess: s.number("shininess", d.shininess, Bounds::NonNegative)?,
        specular_color: s.vec3("specular_color", d.specular_color, Bounds::NonNegative)?,
        specular: s.choice("specular", &SPECULAR_MODELS, d.specular)?,
        specular_weight: s.choice("specular_weight", &SPECULAR_WEIGHTS, d.specular_weight)?,
        opacity: s.number("opacity", d.opacity, Bounds::UNIT)?,
        texture: read_texture(s, base_dir)?,
        mapping: read_mapping(s)?,
        alpha_cutoff: s.opt_number("alpha_cutoff", Bounds::UNIT)?,
        bump: path("bump")?,
        bump_strength: s.number("bump_strength", d.bump_strength, Bounds::Any)?,
        normal_map: path("normal_map")?,
    })
}

fn read_mapping(s: &Section) -> Result<TextureMapping> {
    let d = TextureMapping::DEFAULT;
    Ok(TextureMapping {
        projection: s.choice("uv", &PROJECTIONS, d.projection)?,
        scale: s.vec2("uv_scale", d.scale, Bounds::NonZero)?,
        offset: s.vec2("uv_offset", d.offset, Bounds::Any)?,
        rotation_deg: s.number("uv_rotation", d.rotation_deg, Bounds::Any)?,
        wrap: s.choice("wrap", &WRAPS, d.wrap)?,
        filter: s.choice("filter", &FILTERS, d.filter)?,
        anisotropy: s.integer("anisotropy", d.anisotropy, 1, MAX_ANISOTROPY)?,
    })
}

/// `texture = "file.png"` or `texture = { pattern = "checker", scale, colors, line_width }`.
fn read_texture(s: &Section, base_dir: &Path) -> Result<Option<TextureSpec>> {
    let Some(node) = s.node("texture") else {
        return Ok(None);
    };
    match &node.value {
        Value::Str(file) => Ok(Some(TextureSpec::File(base_dir.join(file)))),
        Value::Table(_) => {
            let t = s.section("texture")?;
            t.check_keys(&PATTERN_KEYS)?;
            let kind_node = t.required("pattern", "a texture table needs a pattern: checker, grid or stripes")?;
            let kind = super::read::choice_of(s.ctx, kind_node, &t.key_path("pattern"), &PATTERNS)?;
            let colors = read_colors(&t)?;
            Ok(Some(TextureSpec::Pattern(Pattern {
                kind,
                scale: t.number("scale", 1.0, Bounds::Positive)?,
                colors,
                line_width: t.number("line_width", 0.05, Bounds::Open(0.0, 1.0))?,
            })))
        }
        _ => Err(type_error(s.ctx, node, &s.key_path("texture"), "an image file name or a pattern table")),
    }
}

/// `colors = [[r, g, b], [r, g, b]]`, white and dark grey by default.
fn read_colors(t: &Section) -> Result<[Vec3; 2]> {
    let default = [Vec3::splat(0.9), Vec3::splat(0.1)];
    let Some(node) = t.node("colors") else {
        return Ok(default);
    };
    let key = t.key_path("colors");
    let Value::Array(items) = &node.value else {
        return Err(type_error(t.ctx, node, &key, "two colours [[r, g, b], [r, g, b]]"));
    };
    if items.len() != 2 {
        return Err(type_error(t.ctx, node, &key, "two colours [[r, g, b], [r, g, b]]"));
    }
    let color = |i: usize| -> Result<Vec3> {
        super::read::vector::<3>(t.ctx, &items[i], &format!("{key}.{i}"), Bounds::NonNegative).map(Vec3::from)
    };
    Ok([color(0)?, color(1)?])
}
