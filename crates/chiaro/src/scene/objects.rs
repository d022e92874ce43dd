//! `[[objects]]` → `Vec<Object>`: the shape and its parameters (the keys that
//! apply to that shape only, with their defaults and limits), the common
//! placement keys, the material (which must be defined in `[materials]`) and
//! the normal settings. File paths are joined to the scene's folder.

use super::limits::*;
use super::model::*;
use super::parse::{read_edge_modes, SHADINGS};
use super::read::{choice_of, number_in, type_error, vector, Bounds, Section};
use super::tree::{At, Node, Value};
use crate::Result;
use glam::{Vec2, Vec3};
use std::collections::BTreeMap;
use std::path::Path;

/// Keys every object takes, whatever its shape.
const COMMON_KEYS: [&str; 11] = [
    "shape",
    "material",
    "shading",
    "position",
    "rotation",
    "scale",
    "normals",
    "crease_angle",
    "casts_shadows",
    "receives_shadows",
    "edges",
];

/// Every shape with the keys that apply to it (besides the common ones).
const SHAPE_KEYS: [(&str, &[&str]); 10] = [
    ("sphere", &["radius", "segments"]),
    ("cylinder", &["radius", "height", "segments", "caps"]),
    ("cone", &["radius", "height", "segments", "cap"]),
    ("torus", &["radius", "tube", "segments"]),
    ("box", &["size"]),
    ("plane", &["size"]),
    ("teapot", &["segments"]),
    ("bezier", &["file", "segments"]),
    ("revolution", &["profile", "segments"]),
    ("mesh", &["file"]),
];

const NORMAL_MODES: [(&str, NormalMode); 6] = [
    ("average", NormalMode::Average),
    ("area", NormalMode::Area),
    ("angle", NormalMode::Angle),
    ("file", NormalMode::File),
    ("exact", NormalMode::Exact),
    ("flat", NormalMode::Flat),
];

/// Shape defaults (DESIGN.md §2).
const DEFAULT_RADIUS: f32 = 1.0;
const DEFAULT_HEIGHT: f32 = 2.0;
const DEFAULT_TUBE: f32 = 0.25;
const DEFAULT_SEGMENTS: u32 = 48;
const DEFAULT_PATCH_SEGMENTS: u32 = 12;
const DEFAULT_BOX_SIZE: Vec3 = Vec3::ONE;
const DEFAULT_PLANE_SIZE: Vec2 = Vec2::ONE;

/// Reads every object; `materials` are the defined ones, `base_dir` the
/// absolute folder that relative `file` paths start from.
pub(crate) fn read_objects(
    sections: &[Section],
    materials: &BTreeMap<String, Material>,
    base_dir: &Path,
) -> Result<Vec<Object>> {
    sections.iter().map(|s| read_object(s, materials, base_dir)).collect()
}

fn read_object(
    s: &Section,
    materials: &BTreeMap<String, Material>,
    base_dir: &Path,
) -> Result<Object> {
    let shape_name = read_shape_name(s)?;
    check_object_keys(s, shape_name)?;
    Ok(Object {
        shape: read_shape(s, shape_name, base_dir)?,
        material: read_material_name(s, materials)?,
        shading: s.opt_choice("shading", &SHADINGS)?,
        position: s.vec3("position", Vec3::ZERO, Bounds::Any)?,
        rotation_deg: s.vec3("rotation", Vec3::ZERO, Bounds::Any)?,
        scale: read_scale(s)?,
        normals: s.choice("normals", &NORMAL_MODES, NormalMode::Average)?,
        crease_angle_deg: s
            .opt_number("crease_angle", Bounds::Closed(0.0, MAX_CREASE_ANGLE_DEG))?,
        casts_shadows: s.boolean("casts_shadows", true)?,
        receives_shadows: s.boolean("receives_shadows", true)?,
        edges: read_edge_modes(s, "edges")?,
    })
}

fn shape_names() -> Vec<&'static str> {
    SHAPE_KEYS.iter().map(|(name, _)| *name).collect()
}

/// The `shape` word, checked against the known shapes.
fn read_shape_name(s: &Section) -> Result<&'static str> {
    let names = shape_names();
    let node = s.required("shape", &format!("every object needs a shape: {}", names.join(", ")))?;
    let options: Vec<(&str, &'static str)> = names.iter().map(|n| (*n, *n)).collect();
    choice_of(s.ctx, node, &s.key_path("shape"), &options)
}

/// Common keys plus the keys of this shape; another shape's key "does not apply".
fn check_object_keys(s: &Section, shape: &str) -> Result<()> {
    let own = SHAPE_KEYS.iter().find(|(name, _)| *name == shape).map_or(&[][..], |(_, keys)| *keys);
    let allowed: Vec<&str> = own.iter().chain(&COMMON_KEYS).copied().collect();
    let mut known: Vec<&str> = COMMON_KEYS.to_vec();
    known.extend(SHAPE_KEYS.iter().flat_map(|(_, keys)| keys.iter().copied()));
    s.check_keys_for(&allowed, &known, &format!("shape `{shape}`"))
}

fn read_shape(s: &Section, shape: &str, base_dir: &Path) -> Result<Shape> {
    let radius = || s.number("radius", DEFAULT_RADIUS, Bounds::Positive);
    let height = || s.number("height", DEFAULT_HEIGHT, Bounds::Positive);
    let segments = || s.integer("segments", DEFAULT_SEGMENTS, MIN_SEGMENTS, MAX_SEGMENTS);
    let patch_segments =
        || s.integer("segments", DEFAULT_PATCH_SEGMENTS, MIN_PATCH_SEGMENTS, MAX_PATCH_SEGMENTS);
    let shape = match shape {
        "sphere" => Shape::Sphere { radius: radius()?, segments: segments()? },
        "cylinder" => Shape::Cylinder {
            radius: radius()?,
            height: height()?,
            segments: segments()?,
            caps: s.boolean("caps", true)?,
        },
        "cone" => Shape::Cone {
            radius: radius()?,
            height: height()?,
            segments: segments()?,
            cap: s.boolean("cap", true)?,
        },
        "torus" => Shape::Torus {
            radius: radius()?,
            tube: s.number("tube", DEFAULT_TUBE, Bounds::Positive)?,
            segments: segments()?,
        },
        "box" => Shape::Box { size: s.vec3("size", DEFAULT_BOX_SIZE, Bounds::Positive)? },
        "plane" => Shape::Plane { size: s.vec2("size", DEFAULT_PLANE_SIZE, Bounds::Positive)? },
        "teapot" => Shape::Teapot { segments: patch_segments()? },
        "bezier" => Shape::Bezier { file: read_file(s, base_dir)?, segments: patch_segments()? },
        "revolution" => Shape::Revolution { profile: read_profile(s)?, segments: segments()? },
        "mesh" => Shape::Mesh { file: read_file(s, base_dir)? },
        other => unreachable!("shape `{other}` passed read_shape_name"),
    };
    Ok(shape)
}

/// `file`, required, joined to the scene's folder (existence is the importer's business).
fn read_file(s: &Section, base_dir: &Path) -> Result<std::path::PathBuf> {
    let file = s.required_string("file", "this shape is read from a file: give its path")?;
    if file.is_empty() {
        return Err(s.error(s.at_of("file"), format!("`{}` is empty", s.key_path("file"))));
    }
    Ok(base_dir.join(file))
}

/// `profile = [[r, y], ...]`: at least two points, radii >= 0.
fn read_profile(s: &Section) -> Result<Vec<Vec2>> {
    let node = s.required("profile", "a revolution needs a profile [[r, y], ...] to turn")?;
    let key = s.key_path("profile");
    let Value::Array(points) = &node.value else {
        return Err(type_error(s.ctx, node, &key, "an array of points [[r, y], ...]"));
    };
    if points.len() < MIN_PROFILE_POINTS {
        let why = format!(
            "`{key}` needs at least {MIN_PROFILE_POINTS} points [r, y], found {}",
            points.len()
        );
        return Err(s.error(node.at, why));
    }
    let mut profile = Vec::with_capacity(points.len());
    for (i, point) in points.iter().enumerate() {
        let point_key = format!("{key}.{i}");
        let point = located(point, node);
        let [r, y] = vector::<2>(s.ctx, &point, &point_key, Bounds::Any)?;
        if r < 0.0 {
            let why = format!("`{point_key}` has r = {r}: a profile radius must be >= 0");
            return Err(s.error(point.at, why));
        }
        profile.push(Vec2::new(r, y));
    }
    Ok(profile)
}

/// `item` placed at `parent`'s place when it has none of its own.
fn located(item: &Node, parent: &Node) -> Node {
    match item.at {
        At::Unknown => Node::new(item.value.clone(), parent.at),
        _ => item.clone(),
    }
}

/// `material`, which must name a material of `[materials]`.
fn read_material_name(
    s: &Section,
    materials: &BTreeMap<String, Material>,
) -> Result<Option<String>> {
    let Some(name) = s.opt_string("material")? else {
        return Ok(None);
    };
    if materials.contains_key(name) {
        return Ok(Some(name.to_string()));
    }
    let defined = if materials.is_empty() {
        "no materials are defined".to_string()
    } else {
        let names: Vec<&str> = materials.keys().map(String::as_str).collect();
        format!("defined: {}", names.join(", "))
    };
    let why = format!("{}: material `{name}` is not defined in [materials] ({defined})", s.path);
    Err(s.error(s.at_of("material"), why))
}

/// `scale`: one number for all axes or [sx, sy, sz]; never zero.
fn read_scale(s: &Section) -> Result<Vec3> {
    let Some(node) = s.node("scale") else {
        return Ok(Vec3::ONE);
    };
    let key = s.key_path("scale");
    match node.value {
        Value::Int(_) | Value::Float(_) => {
            number_in(s.ctx, node, &key, Bounds::NonZero).map(Vec3::splat)
        }
        _ => vector::<3>(s.ctx, node, &key, Bounds::NonZero).map(Vec3::from),
    }
}
