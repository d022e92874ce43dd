//! `[[sections]]` → `Vec<SectionPlane>`: each plane's point and normal (which
//! must not be zero), the objects it cuts (indices that must exist), and its
//! cap: on or off, its colour, and its hatch lines.

use super::checks::no_object;
use super::limits::MAX_SECTIONS;
use super::model::SectionPlane;
use super::read::Section;
use super::tree::At;
use super::validate::{check_section, check_section_count};
use crate::Result;
use glam::Vec3;

const SECTION_KEYS: [&str; 8] = ["point", "normal", "objects", "cap", "cap_color", "hatch", "hatch_spacing", "hatch_angle"];

/// Reads every section plane of a scene with `object_count` objects.
pub(crate) fn read_sections(sections: &[Section], object_count: usize) -> Result<Vec<SectionPlane>> {
    if let Some(extra) = sections.get(MAX_SECTIONS) {
        extra.check(check_section_count(sections.len()))?;
    }
    sections.iter().map(|s| read_section(s, object_count)).collect()
}

fn read_section(s: &Section, object_count: usize) -> Result<SectionPlane> {
    s.check_keys(&SECTION_KEYS)?;
    let normal = s.required("normal", "a section plane needs the direction it cuts away")?;
    let normal = super::read::vector::<3>(s.ctx, normal, &s.key_path("normal")).map(Vec3::from)?;
    let d = SectionPlane::new(s.vec3("point", Vec3::ZERO)?, normal);
    let plane = SectionPlane {
        objects: read_object_list(s, object_count)?,
        cap: s.boolean("cap", d.cap)?,
        cap_color: s.node("cap_color").map(|_| s.vec3("cap_color", Vec3::ZERO)).transpose()?,
        hatch: s.boolean("hatch", d.hatch)?,
        hatch_spacing: s.number("hatch_spacing", d.hatch_spacing)?,
        hatch_angle_deg: s.number("hatch_angle", d.hatch_angle_deg)?,
        ..d
    };
    s.check(check_section(&plane, &s.path, object_count))?;
    Ok(SectionPlane { normal: unit(plane.normal), ..plane })
}

/// |v|² within this of 1 counts as unit length already.
const UNIT_TOLERANCE: f32 = 4.0 * f32::EPSILON;

/// `v` scaled to unit length unless it is already unit (to rounding), so that
/// the normal of a written scene reads back bit for bit.
fn unit(v: Vec3) -> Vec3 {
    if (v.length_squared() - 1.0).abs() <= UNIT_TOLERANCE {
        v
    } else {
        v.normalize()
    }
}

/// `objects = [0, 2]`: indices into `[[objects]]` (whether they exist is `check_section`'s).
fn read_object_list(s: &Section, object_count: usize) -> Result<Option<Vec<usize>>> {
    let Some(numbers) = s.whole_numbers("objects", "an array of object indices [0, 2, ...]", "an object index (a whole number)")? else {
        return Ok(None);
    };
    // A negative index is reported as any index past the end would be.
    let index = |(n, key, at): (i64, String, At)| usize::try_from(n).map_err(|_| s.error(at, no_object(&key, n, object_count).why));
    numbers.into_iter().map(index).collect::<Result<_>>().map(Some)
}
