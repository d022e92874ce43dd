//! `[[objects]]` → `Vec<Object>`: the shape and its parameters (the keys that
//! apply to that shape only, with their defaults), the common placement keys,
//! the material (which must be defined in `[materials]`) and the normal
//! settings; then the checks of `validate`. File paths are joined to the
//! scene's folder; a mesh is a `file` or inline arrays (`positions` ...).

use super::arrays::{self, MeshArrays, KEY_COLORS, KEY_FACE_IDS, KEY_NORMALS, KEY_POSITIONS, KEY_TRIANGLES, KEY_UVS};
use super::checks::{number, Bounds, PATCH_SEGMENTS, SEGMENTS};
use super::model::*;
use super::names::{NORMAL_MODES, SHADINGS};
use super::read::{choice_of, number_in, read_edge_modes, type_error, vector, Section};
use super::tree::{At, Node, Value};
use super::validate::check_object;
use crate::Result;
use glam::{Vec2, Vec3};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Keys every object takes, whatever its shape.
const COMMON_KEYS: [&str; 12] = [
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
    "placements",
];

/// The keys of one placement (`placements = [{ position = ..., ... }]`).
const PLACEMENT_KEYS: [&str; 3] = ["position", "rotation", "scale"];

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
    ("mesh", &["file", KEY_POSITIONS, KEY_TRIANGLES, KEY_NORMALS, KEY_UVS, KEY_COLORS, KEY_FACE_IDS]),
];

/// Reads every object; `materials` are the defined ones, `base_dir` the
/// absolute folder that relative `file` paths start from.
pub(crate) fn read_objects(sections: &[Section], materials: &BTreeMap<String, Material>, base_dir: &Path) -> Result<Vec<Object>> {
    sections.iter().map(|s| read_object(s, materials, base_dir)).collect()
}

fn read_object(s: &Section, materials: &BTreeMap<String, Material>, base_dir: &Path) -> Result<Object> {
    let shape_name = read_shape_name(s)?;
    check_object_keys(s, shape_name)?;
    let d = Object::new(read_shape(s, shape_name, base_dir)?);
    let object = Object {
        material: s.opt_string("material")?.map(str::to_string),
        shading: s.opt_choice("shading", &SHADINGS)?,
        position: s.vec3("position", d.position)?,
        rotation_deg: s.vec3("rotation", d.rotation_deg)?,
        scale: read_scale(s, d.scale)?,
        normals: s.choice("normals", &NORMAL_MODES, d.normals)?,
        crease_angle_deg: s.opt_number("crease_angle")?,
        casts_shadows: s.boolean("casts_shadows", d.casts_shadows)?,
        receives_shadows: s.boolean("receives_shadows", d.receives_shadows)?,
        edges: read_edge_modes(s, "edges")?,
        placements: read_placements(s)?,
        ..d
    };
    s.check(check_object(&object, &s.path, materials))?;
    Ok(object)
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
    let radius = || s.number("radius", Shape::DEFAULT_RADIUS);
    let height = || s.number("height", Shape::DEFAULT_HEIGHT);
    let segments = || s.integer("segments", Shape::DEFAULT_SEGMENTS, SEGMENTS);
    let patch_segments = || s.integer("segments", Shape::DEFAULT_PATCH_SEGMENTS, PATCH_SEGMENTS);
    let shape = match shape {
        "sphere" => Shape::Sphere { radius: radius()?, segments: segments()? },
        "cylinder" => Shape::Cylinder { radius: radius()?, height: height()?, segments: segments()?, caps: s.boolean("caps", true)? },
        "cone" => Shape::Cone { radius: radius()?, height: height()?, segments: segments()?, cap: s.boolean("cap", true)? },
        "torus" => Shape::Torus { radius: radius()?, tube: s.number("tube", Shape::DEFAULT_TUBE)?, segments: segments()? },
        "box" => Shape::Box { size: s.vec3("size", Shape::DEFAULT_BOX_SIZE)? },
        "plane" => Shape::Plane { size: s.vec2("size", Shape::DEFAULT_PLANE_SIZE)? },
        "teapot" => Shape::Teapot { segments: patch_segments()? },
        "bezier" => {
            let file = read_file(s, base_dir, "this shape is read from a file: give its path")?;
            Shape::Bezier { file, segments: patch_segments()? }
        }
        "revolution" => Shape::Revolution { profile: read_profile(s)?, segments: segments()? },
        "mesh" => read_mesh(s, base_dir)?,
        other => unreachable!("shape `{other}` passed read_shape_name"),
    };
    Ok(shape)
}

/// The keys of a mesh given as arrays.
const ARRAY_KEYS: [&str; 6] = [KEY_POSITIONS, KEY_TRIANGLES, KEY_NORMALS, KEY_UVS, KEY_COLORS, KEY_FACE_IDS];

/// A mesh: a `file`, or arrays (`positions`, `triangles` ...), not both.
fn read_mesh(s: &Section, base_dir: &Path) -> Result<Shape> {
    let array_key = ARRAY_KEYS.into_iter().find(|key| s.node(key).is_some());
    match (s.node("file"), array_key) {
        (Some(_), Some(key)) => {
            let why = format!("{}: a mesh is a `file` or arrays (`{key}` ...), not both", s.path);
            Err(s.error(s.at_of(key), why))
        }
        (None, Some(_)) => read_arrays(s),
        _ => {
            let why = "a mesh is read from a file, or given as arrays `positions` and `triangles`";
            Ok(Shape::Mesh { file: read_file(s, base_dir, why)? })
        }
    }
}

/// `file`, required, joined to the scene's folder (existence is the
/// importer's business); an empty one stays empty, for `validate` to report.
fn read_file(s: &Section, base_dir: &Path, why: &str) -> Result<PathBuf> {
    let file = s.required_string("file", why)?;
    Ok(if file.is_empty() { PathBuf::new() } else { base_dir.join(file) })
}

/// `profile = [[r, y], ...]`.
fn read_profile(s: &Section) -> Result<Vec<Vec2>> {
    let node = s.required("profile", "a revolution needs a profile [[r, y], ...] to turn")?;
    points::<2>(s, "profile", node, "an array of points [[r, y], ...]").map(|points| points.into_iter().map(Vec2::from).collect())
}

/// An inline mesh: `positions` and `triangles`, optional `vertex_normals`, `uvs`, `vertex_colors`, `face_ids`.
fn read_arrays(s: &Section) -> Result<Shape> {
    let vec3s = |key: &str| -> Result<Vec<Vec3>> {
        let Some(node) = s.node(key) else { return Ok(Vec::new()) };
        Ok(points::<3>(s, key, node, "an array of [x, y, z]")?.into_iter().map(Vec3::from).collect())
    };
    s.required(KEY_POSITIONS, "a mesh given as arrays needs `positions` [[x, y, z], ...]")?;
    let positions = vec3s(KEY_POSITIONS)?;
    let uvs = match s.node(KEY_UVS) {
        Some(node) => points::<2>(s, KEY_UVS, node, "an array of [u, v]")?.into_iter().map(Vec2::from).collect(),
        None => Vec::new(),
    };
    let triangles = read_triangles(s, positions.len())?;
    let parts = [positions, vec3s(KEY_NORMALS)?, vec3s(KEY_COLORS)?];
    let mesh = MeshArrays::checked_at(&s.path, parts, triangles, read_face_ids(s)?, uvs);
    Ok(Shape::arrays(mesh.map_err(|p| s.error(s.at_key(&p.key), p.why))?))
}

/// `key = [[a, b, ...], ...]`: an array of N-number points.
fn points<const N: usize>(s: &Section, key: &str, node: &Node, expected: &str) -> Result<Vec<[f32; N]>> {
    let path = s.key_path(key);
    let Value::Array(items) = &node.value else {
        return Err(type_error(s.ctx, node, &path, expected));
    };
    let point = |(i, item): (usize, &Node)| vector::<N>(s.ctx, &located(item, node), &format!("{path}.{i}"));
    items.iter().enumerate().map(point).collect()
}

/// `face_ids = [0, 0, 1, ...]`: per triangle, whole numbers from 0 (none: empty).
fn read_face_ids(s: &Section) -> Result<Vec<u32>> {
    let Some(numbers) = s.whole_numbers(KEY_FACE_IDS, "an array of face ids [0, 0, 1, ...]", "a face id (a whole number)")? else {
        return Ok(Vec::new());
    };
    let id = |(v, key, at): (i64, String, At)| {
        u32::try_from(v).map_err(|_| s.error(at, format!("`{key}` = {v}: a face id is a whole number from 0 to {}", u32::MAX)))
    };
    numbers.into_iter().map(id).collect()
}

/// `triangles = [[0, 1, 2], ...]`: vertex indices, whole numbers from 0.
fn read_triangles(s: &Section, vertex_count: usize) -> Result<Vec<[u32; 3]>> {
    let node = s.required(KEY_TRIANGLES, "a mesh given as arrays needs `triangles` [[i, j, k], ...]")?;
    let path = s.key_path(KEY_TRIANGLES);
    let expected = "an array of triangles [[i, j, k], ...]";
    let Value::Array(items) = &node.value else {
        return Err(type_error(s.ctx, node, &path, expected));
    };
    let mut triangles = Vec::with_capacity(items.len());
    for (t, item) in items.iter().enumerate() {
        let item = located(item, node);
        let tri_path = format!("{path}.{t}");
        let corners = match &item.value {
            Value::Array(corners) if corners.len() == 3 => corners,
            _ => return Err(type_error(s.ctx, &item, &tri_path, "three vertex indices [i, j, k]")),
        };
        let mut tri = [0u32; 3];
        for (k, corner) in corners.iter().enumerate() {
            let key = format!("{tri_path}.{k}");
            let Value::Int(index) = corner.value else {
                return Err(type_error(s.ctx, &located(corner, &item), &key, "a vertex index (a whole number)"));
            };
            tri[k] = u32::try_from(index).map_err(|_| s.error(item.at, arrays::no_vertex(&key, index, vertex_count).why))?;
        }
        triangles.push(tri);
    }
    Ok(triangles)
}

/// `item` placed at `parent`'s place when it has none of its own.
fn located(item: &Node, parent: &Node) -> Node {
    match item.at {
        At::Unknown => Node::new(item.value.clone(), parent.at),
        _ => item.clone(),
    }
}

/// `placements = [{ position, rotation, scale }, ...]`, each key as the
/// object's own and with its default; none when absent.
fn read_placements(s: &Section) -> Result<Vec<Placement>> {
    let d = Placement::IDENTITY;
    let read = |p: Section| -> Result<Placement> {
        p.check_keys(&PLACEMENT_KEYS)?;
        Ok(Placement {
            position: p.vec3("position", d.position)?,
            rotation_deg: p.vec3("rotation", d.rotation_deg)?,
            scale: read_scale(&p, d.scale)?,
        })
    };
    s.list("placements")?.into_iter().map(read).collect()
}

/// `scale`: one number for all axes (checked as one) or [sx, sy, sz].
fn read_scale(s: &Section, default: Vec3) -> Result<Vec3> {
    let Some(node) = s.node("scale") else {
        return Ok(default);
    };
    let key = s.key_path("scale");
    match node.value {
        Value::Int(_) | Value::Float(_) => {
            let x = number_in(s.ctx, node, &key)?;
            s.check(number(&key, x, Bounds::SCALE))?;
            Ok(Vec3::splat(x))
        }
        _ => vector::<3>(s.ctx, node, &key).map(Vec3::from),
    }
}
