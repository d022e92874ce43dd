//! `[[sections]]` → `Vec<SectionPlane>`: each plane's point and normal (which
//! must not be zero), the objects it cuts (indices that must exist), and its
//! cap: on or off, its colour, and its hatch lines.

use super::limits::MAX_SECTIONS;
use super::model::SectionPlane;
use super::parse::show;
use super::read::{type_error, Bounds, Section};
use super::tree::{At, Value};
use crate::Result;
use glam::Vec3;

const SECTION_KEYS: [&str; 8] =
    ["point", "normal", "objects", "cap", "cap_color", "hatch", "hatch_spacing", "hatch_angle"];
/// Scene units between hatch lines when `hatch_spacing` is absent.
pub const DEFAULT_HATCH_SPACING: f32 = 0.1;
/// Degrees from the plane's u axis when `hatch_angle` is absent.
pub const DEFAULT_HATCH_ANGLE_DEG: f32 = 45.0;

/// Reads every section plane of a scene with `object_count` objects.
pub(crate) fn read_sections(sections: &[Section], object_count: usize) -> Result<Vec<SectionPlane>> {
    if let Some(extra) = sections.get(MAX_SECTIONS) {
        let why = format!("{} section planes, more than the limit of {MAX_SECTIONS}", sections.len());
        return Err(extra.error(extra.first_line(), why));
    }
    sections.iter().map(|s| read_section(s, object_count)).collect()
}

fn read_section(s: &Section, object_count: usize) -> Result<SectionPlane> {
    s.check_keys(&SECTION_KEYS)?;
    let point = s.vec3("point", Vec3::ZERO, Bounds::Any)?;
    let normal = s.vec3("normal", Vec3::ZERO, Bounds::Any)?;
    let Some(unit) = normal.try_normalize() else {
        let why = if s.node("normal").is_some() {
            format!("`{}` must be a non-zero direction, got {}", s.key_path("normal"), show(normal))
        } else {
            format!("missing key `normal` in {}: a section plane needs the direction it cuts away", s.label())
        };
        return Err(s.error(s.at_of("normal"), why));
    };
    Ok(SectionPlane {
        point,
        normal: unit,
        objects: read_object_list(s, object_count)?,
        cap: s.boolean("cap", true)?,
        cap_color: s.node("cap_color").map(|_| s.vec3("cap_color", Vec3::ZERO, Bounds::NonNegative)).transpose()?,
        hatch: s.boolean("hatch", false)?,
        hatch_spacing: s.number("hatch_spacing", DEFAULT_HATCH_SPACING, Bounds::Positive)?,
        hatch_angle_deg: s.number("hatch_angle", DEFAULT_HATCH_ANGLE_DEG, Bounds::Any)?,
    })
}

/// `objects = [0, 2]`: indices into `[[objects]]`, each of an object that exists.
fn read_object_list(s: &Section, object_count: usize) -> Result<Option<Vec<usize>>> {
    let Some(node) = s.node("objects") else {
        return Ok(None);
    };
    let key = s.key_path("objects");
    let Value::Array(items) = &node.value else {
        return Err(type_error(s.ctx, node, &key, "an array of object indices [0, 2, ...]"));
    };
    let mut list = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let item_key = format!("{key}.{i}");
        let at = if item.at == At::Unknown { node.at } else { item.at };
        let index = match item.value {
            Value::Int(n) => n,
            _ => return Err(type_error(s.ctx, item, &item_key, "an object index (a whole number)")),
        };
        match usize::try_from(index) {
            Ok(n) if n < object_count => list.push(n),
            _ => {
                let have = match object_count {
                    0 => "the scene has no objects".to_string(),
                    n => format!("the scene has {n} objects, 0..={}", n - 1),
                };
                return Err(s.error(at, format!("`{item_key}` = {index}: there is no object {index} ({have})")));
            }
        }
    }
    Ok(Some(list))
}
