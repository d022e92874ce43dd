//! `[materials.NAME]` → `Material`: the coefficients of eq. 7, opacity, and
//! the texture keys (an image file or a pattern table, how it is laid on the
//! surface, alpha cut-out, bump and normal maps). Texture paths are joined to
//! the scene's folder; whether the files exist is the texture loader's business.

use super::checks::ANISOTROPY;
use super::model::*;
use super::names::*;
use super::read::{type_error, Section};
use super::tree::Value;
use super::validate::check_material;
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
    let material = Material {
        color: s.vec3("color", d.color)?,
        ka: s.number("ka", d.ka)?,
        kd: s.number("kd", d.kd)?,
        ks: s.number("ks", d.ks)?,
        shininess: s.number("shininess", d.shininess)?,
        specular_color: s.vec3("specular_color", d.specular_color)?,
        specular: s.choice("specular", &SPECULAR_MODELS, d.specular)?,
        specular_weight: s.choice("specular_weight", &SPECULAR_WEIGHTS, d.specular_weight)?,
        opacity: s.number("opacity", d.opacity)?,
        texture: read_texture(s, base_dir)?,
        mapping: read_mapping(s)?,
        alpha_cutoff: s.opt_number("alpha_cutoff")?,
        bump: path("bump")?,
        bump_strength: s.number("bump_strength", d.bump_strength)?,
        normal_map: path("normal_map")?,
    };
    s.check(check_material(&material, &s.path))?;
    Ok(material)
}

fn read_mapping(s: &Section) -> Result<TextureMapping> {
    let d = TextureMapping::DEFAULT;
    Ok(TextureMapping {
        projection: s.choice("uv", &UV_PROJECTIONS, d.projection)?,
        scale: s.vec2("uv_scale", d.scale)?,
        offset: s.vec2("uv_offset", d.offset)?,
        rotation_deg: s.number("uv_rotation", d.rotation_deg)?,
        wrap: s.choice("wrap", &WRAPS, d.wrap)?,
        filter: s.choice("filter", &FILTERS, d.filter)?,
        anisotropy: s.integer("anisotropy", d.anisotropy, ANISOTROPY)?,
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
            let d = Pattern::new(kind);
            Ok(Some(TextureSpec::Pattern(Pattern {
                kind,
                colors: read_colors(&t, d.colors)?,
                scale: t.number("scale", d.scale)?,
                line_width: t.number("line_width", d.line_width)?,
            })))
        }
        _ => Err(type_error(s.ctx, node, &s.key_path("texture"), "an image file name or a pattern table")),
    }
}

/// `colors = [[r, g, b], [r, g, b]]`.
fn read_colors(t: &Section, default: [Vec3; 2]) -> Result<[Vec3; 2]> {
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
    let color = |i: usize| -> Result<Vec3> { super::read::vector::<3>(t.ctx, &items[i], &format!("{key}.{i}")).map(Vec3::from) };
    Ok([color(0)?, color(1)?])
}
