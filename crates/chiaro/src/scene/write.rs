//! `Scene` → TOML text in the format of docs/scene-format.md, so that a scene
//! built or changed in code can be saved, and parsing the text back (with the
//! same base folder) gives an equal `Scene`. Every key is written, defaults
//! included; numbers in the shortest form that reads back to the same f32;
//! meshes given as arrays inline (`positions`, `triangles` ...). The words
//! come from the parser's own tables, so the two agree on every name.

use super::arrays::{KEY_COLORS, KEY_FACE_IDS, KEY_NORMALS, KEY_POSITIONS, KEY_TRIANGLES, KEY_UVS};
use super::model::*;
use super::names::*;
use super::parse::{absolute_dir, TERMS};
use glam::{Vec2, Vec3};
use std::path::Path;
use toml_edit::{Array, ArrayOfTables, DocumentMut, InlineTable, Item, Table, Value};

impl Scene {
    /// The scene as TOML, file paths absolute (as the parser stores them).
    pub fn to_toml(&self) -> String {
        Writer { base: None }.scene(self)
    }

    /// The scene as TOML, file paths under `dir` written relative to it (others
    /// absolute): parse it back with `dir` as the base folder.
    pub fn to_toml_relative_to(&self, dir: &Path) -> String {
        Writer { base: Some(absolute_dir(dir)) }.scene(self)
    }
}

/// Arrays longer than this are written one item a line.
const ITEMS_PER_LINE: usize = 4;

struct Writer {
    /// The folder relative paths start from.
    base: Option<std::path::PathBuf>,
}

impl Writer {
    fn scene(&self, scene: &Scene) -> String {
        let mut doc = DocumentMut::new();
        doc.insert("image", Item::Table(image(&scene.image)));
        doc.insert("camera", Item::Table(camera(&scene.camera)));
        doc.insert("render", Item::Table(render(&scene.render)));
        doc.insert("shadows", Item::Table(shadows(&scene.shadows)));
        doc.insert("lights", list(scene.lights.iter().map(light)));
        let mut materials = Table::new();
        materials.set_implicit(true);
        for (name, m) in &scene.materials {
            materials.insert(name, Item::Table(self.material(m)));
        }
        doc.insert("materials", Item::Table(materials));
        doc.insert("objects", list(scene.objects.iter().map(|o| self.object(o))));
        doc.insert("sections", list(scene.sections.iter().map(section)));
        doc.to_string()
    }

    /// A path relative to the base folder when it lies under it.
    fn path(&self, path: &Path) -> Value {
        let shown = self.base.as_deref().and_then(|base| path.strip_prefix(base).ok()).unwrap_or(path);
        Value::from(shown.to_string_lossy().as_ref())
    }

    fn material(&self, m: &Material) -> Table {
        let mut t = Table::new();
        t.insert("color", vec3(m.color));
        t.insert("ka", number(m.ka));
        t.insert("kd", number(m.kd));
        t.insert("ks", number(m.ks));
        t.insert("shininess", number(m.shininess));
        t.insert("specular_color", vec3(m.specular_color));
        t.insert("specular", word(&SPECULAR_MODELS, m.specular));
        t.insert("specular_weight", word(&SPECULAR_WEIGHTS, m.specular_weight));
        t.insert("opacity", number(m.opacity));
        match &m.texture {
            Some(TextureSpec::File(file)) => _ = t.insert("texture", Item::Value(self.path(file))),
            Some(TextureSpec::Pattern(p)) => _ = t.insert("texture", Item::Value(pattern(p).into())),
            None => {}
        }
        let map = &m.mapping;
        t.insert("uv", word(&UV_PROJECTIONS, map.projection));
        t.insert("uv_scale", vec2(map.scale));
        t.insert("uv_offset", vec2(map.offset));
        t.insert("uv_rotation", number(map.rotation_deg));
        t.insert("wrap", word(&WRAPS, map.wrap));
        t.insert("filter", word(&FILTERS, map.filter));
        t.insert("anisotropy", whole(map.anisotropy));
        if let Some(cutoff) = m.alpha_cutoff {
            t.insert("alpha_cutoff", number(cutoff));
        }
        if let Some(bump) = &m.bump {
            t.insert("bump", Item::Value(self.path(bump)));
        }
        t.insert("bump_strength", number(m.bump_strength));
        if let Some(normal_map) = &m.normal_map {
            t.insert("normal_map", Item::Value(self.path(normal_map)));
        }
        t
    }

    fn object(&self, o: &Object) -> Table {
        let mut t = self.shape(&o.shape);
        if let Some(name) = &o.material {
            t.insert("material", Item::Value(name.as_str().into()));
        }
        if let Some(shading) = o.shading {
            t.insert("shading", word(&SHADINGS, shading));
        }
        t.insert("position", vec3(o.position));
        t.insert("rotation", vec3(o.rotation_deg));
        t.insert("scale", vec3(o.scale));
        t.insert("normals", word(&NORMAL_MODES, o.normals));
        if let Some(angle) = o.crease_angle_deg {
            t.insert("crease_angle", number(angle));
        }
        t.insert("casts_shadows", Item::Value(o.casts_shadows.into()));
        t.insert("receives_shadows", Item::Value(o.receives_shadows.into()));
        if let Some(edges) = o.edges {
            t.insert("edges", edge_modes(edges));
        }
        if !o.placements.is_empty() {
            t.insert("placements", lines(o.placements.iter().map(placement)));
        }
        t
    }

    /// `shape` and the keys of its parameters.
    fn shape(&self, shape: &Shape) -> Table {
        let mut t = Table::new();
        let mut put = |key: &str, item: Item| _ = t.insert(key, item);
        let name = match shape {
            Shape::Sphere { .. } => "sphere",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Cone { .. } => "cone",
            Shape::Torus { .. } => "torus",
            Shape::Box { .. } => "box",
            Shape::Plane { .. } => "plane",
            Shape::Teapot { .. } => "teapot",
            Shape::Bezier { .. } => "bezier",
            Shape::Revolution { .. } => "revolution",
            Shape::Mesh { .. } | Shape::Arrays(_) => "mesh",
        };
        put("shape", Item::Value(name.into()));
        match shape {
            Shape::Sphere { radius, segments } => {
                put("radius", number(*radius));
                put("segments", whole(*segments));
            }
            Shape::Cylinder { radius, height, segments, caps } => {
                put("radius", number(*radius));
                put("height", number(*height));
                put("segments", whole(*segments));
                put("caps", Item::Value((*caps).into()));
            }
            Shape::Cone { radius, height, segments, cap } => {
                put("radius", number(*radius));
                put("height", number(*height));
                put("segments", whole(*segments));
                put("cap", Item::Value((*cap).into()));
            }
            Shape::Torus { radius, tube, segments } => {
                put("radius", number(*radius));
                put("tube", number(*tube));
                put("segments", whole(*segments));
            }
            Shape::Box { size } => put("size", vec3(*size)),
            Shape::Plane { size } => put("size", vec2(*size)),
            Shape::Teapot { segments } => put("segments", whole(*segments)),
            Shape::Bezier { file, segments } => {
                put("file", Item::Value(self.path(file)));
                put("segments", whole(*segments));
            }
            Shape::Revolution { profile, segments } => {
                put("profile", lines(profile.iter().map(|p| floats(&p.to_array()))));
                put("segments", whole(*segments));
            }
            Shape::Mesh { file } => put("file", Item::Value(self.path(file))),
            Shape::Arrays(mesh) => {
                let points = |key: &str, items: &[Vec3], put: &mut dyn FnMut(&str, Item)| {
                    if !items.is_empty() {
                        put(key, lines(items.iter().map(|p| floats(&p.to_array()))));
                    }
                };
                points(KEY_POSITIONS, mesh.positions(), &mut put);
                let triangle = |tri: &[u32; 3]| Value::Array(tri.iter().map(|&i| i64::from(i)).collect());
                put(KEY_TRIANGLES, lines(mesh.triangles().iter().map(triangle)));
                points(KEY_NORMALS, mesh.normals(), &mut put);
                if !mesh.uvs().is_empty() {
                    put(KEY_UVS, lines(mesh.uvs().iter().map(|uv| floats(&uv.to_array()))));
                }
                points(KEY_COLORS, mesh.colors(), &mut put);
                if !mesh.face_ids().is_empty() {
                    put(KEY_FACE_IDS, Item::Value(Value::Array(mesh.face_ids().iter().map(|&f| i64::from(f)).collect())));
                }
            }
        }
        t
    }
}

fn image(im: &ImageSettings) -> Table {
    let mut t = Table::new();
    t.insert("width", whole(im.width));
    t.insert("height", whole(im.height));
    t.insert("background", vec3(im.background));
    t.insert("samples", whole(im.samples));
    t.insert("output", word(&OUTPUTS, im.output));
    t
}

fn camera(c: &CameraSettings) -> Table {
    let mut t = Table::new();
    t.insert("eye", vec3(c.eye));
    t.insert("target", vec3(c.target));
    t.insert("up", vec3(c.up));
    t.insert("projection", word(&PROJECTIONS, c.projection));
    t.insert("fov", number(c.fov_y_deg));
    t.insert("view_height", number(c.view_height));
    if let Some(near) = c.near {
        t.insert("near", number(near));
    }
    if let Some(far) = c.far {
        t.insert("far", number(far));
    }
    t.insert("fit", Item::Value(c.fit.into()));
    t
}

fn render(r: &RenderSettings) -> Table {
    let mut t = Table::new();
    t.insert("shading", word(&SHADINGS, r.shading));
    t.insert("cull_backfaces", Item::Value(r.cull_backfaces.into()));
    t.insert("transparency", word(&TRANSPARENCIES, r.transparency));
    t.insert("xray", Item::Value(r.xray.into()));
    t.insert("xray_opacity", number(r.xray_opacity));
    let l = &r.lines;
    t.insert("style", word(&STYLES, l.style));
    t.insert("edges", edge_modes(l.edges));
    t.insert("edge_color", vec3(l.color));
    t.insert("edge_width", number(l.width));
    t.insert("edge_angle", number(l.angle_deg));
    t.insert("hidden_edges", word(&HIDDEN_EDGES, l.hidden));
    let on = [r.terms.ambient, r.terms.diffuse, r.terms.specular];
    let terms = TERMS.iter().zip(on).filter(|(_, on)| *on).map(|(name, _)| *name);
    t.insert("terms", Item::Value(Value::Array(terms.collect())));
    t
}

fn shadows(s: &ShadowSettings) -> Table {
    let mut t = Table::new();
    t.insert("method", word(&SHADOW_METHODS, s.method));
    t.insert("resolution", whole(s.resolution));
    t.insert("softness", number(s.softness));
    t.insert("samples", whole(s.samples));
    t
}

fn light(light: &Light) -> Table {
    let mut t = Table::new();
    match light {
        Light::Ambient { intensity } => {
            t.insert("type", Item::Value("ambient".into()));
            t.insert("intensity", vec3(*intensity));
        }
        Light::Point { position, intensity, diffuse, specular, shadows, radius } => {
            t.insert("type", Item::Value("point".into()));
            t.insert("position", vec3(*position));
            t.insert("intensity", vec3(*intensity));
            split_intensities(&mut t, *diffuse, *specular);
            t.insert("shadows", Item::Value((*shadows).into()));
            t.insert("radius", number(*radius));
        }
        Light::Directional { direction, intensity, diffuse, specular, shadows, angle_deg } => {
            t.insert("type", Item::Value("directional".into()));
            t.insert("direction", vec3(*direction));
            t.insert("intensity", vec3(*intensity));
            split_intensities(&mut t, *diffuse, *specular);
            t.insert("shadows", Item::Value((*shadows).into()));
            t.insert("angle", number(*angle_deg));
        }
    }
    t
}

/// A light's `diffuse` and `specular` keys, only where the scene gave them
/// (so a light without them keeps following its `intensity`).
fn split_intensities(t: &mut Table, diffuse: Option<Vec3>, specular: Option<Vec3>) {
    for (name, value) in [("diffuse", diffuse), ("specular", specular)] {
        if let Some(v) = value {
            t.insert(name, vec3(v));
        }
    }
}

fn section(p: &SectionPlane) -> Table {
    let mut t = Table::new();
    t.insert("point", vec3(p.point));
    t.insert("normal", vec3(p.normal));
    if let Some(objects) = &p.objects {
        let indices = objects.iter().map(|&i| i as i64);
        t.insert("objects", Item::Value(Value::Array(indices.collect())));
    }
    t.insert("cap", Item::Value(p.cap.into()));
    if let Some(color) = p.cap_color {
        t.insert("cap_color", vec3(color));
    }
    t.insert("hatch", Item::Value(p.hatch.into()));
    t.insert("hatch_spacing", number(p.hatch_spacing));
    t.insert("hatch_angle", number(p.hatch_angle_deg));
    t
}

fn pattern(p: &Pattern) -> InlineTable {
    let mut t = InlineTable::new();
    t.insert("pattern", word_value(&PATTERNS, p.kind));
    t.insert("scale", float(p.scale));
    t.insert("colors", Value::Array(p.colors.iter().map(|c| floats(&c.to_array())).collect()));
    t.insert("line_width", float(p.line_width));
    t
}

/// `"none"`, or the list of the kinds in the set.
fn edge_modes(modes: EdgeModes) -> Item {
    if modes.is_empty() {
        return word(&EDGE_MODES, EdgeModes::NONE);
    }
    let names = EDGE_MODES.iter().filter(|(_, m)| !m.is_empty() && modes.contains(*m));
    Item::Value(Value::Array(names.map(|(name, _)| *name).collect()))
}

/// `{ position = [...], rotation = [...], scale = [...] }`.
fn placement(p: &Placement) -> Value {
    let mut t = InlineTable::new();
    t.insert("position", floats(&p.position.to_array()));
    t.insert("rotation", floats(&p.rotation_deg.to_array()));
    t.insert("scale", floats(&p.scale.to_array()));
    Value::InlineTable(t)
}

/// A list of tables (`[[objects]]`).
fn list(tables: impl Iterator<Item = Table>) -> Item {
    let mut array = ArrayOfTables::new();
    tables.for_each(|t| array.push(t));
    Item::ArrayOfTables(array)
}

/// The word naming `value` in the parser's `options`.
fn word<T: PartialEq + Copy>(options: &[(&str, T)], value: T) -> Item {
    Item::Value(word_value(options, value))
}

fn word_value<T: PartialEq + Copy>(options: &[(&str, T)], value: T) -> Value {
    let name = options.iter().find(|(_, v)| *v == value).map_or("", |(name, _)| *name);
    Value::from(name)
}

fn whole(n: u32) -> Item {
    Item::Value(Value::from(i64::from(n)))
}

fn number(x: f32) -> Item {
    Item::Value(float(x))
}

/// x as the shortest decimal that reads back (decimal → f64 → f32, as the
/// parser reads it) to exactly x; x's exact f64 value where no shorter one does.
fn float(x: f32) -> Value {
    let short: f64 = x.to_string().parse().unwrap_or(f64::from(x));
    let exact = if (short as f32).to_bits() == x.to_bits() { short } else { f64::from(x) };
    Value::from(exact)
}

fn floats(xs: &[f32]) -> Value {
    Value::Array(xs.iter().map(|&x| float(x)).collect())
}

fn vec3(v: Vec3) -> Item {
    Item::Value(floats(&v.to_array()))
}

fn vec2(v: Vec2) -> Item {
    Item::Value(floats(&v.to_array()))
}

/// An array of `items`, one a line when there are many.
fn lines(items: impl Iterator<Item = Value>) -> Item {
    let mut array: Array = items.collect();
    if array.len() > ITEMS_PER_LINE {
        for item in array.iter_mut() {
            item.decor_mut().set_prefix("\n    ");
        }
        array.set_trailing_comma(true);
        array.set_trailing("\n");
    }
    Item::Value(Value::Array(array))
}
