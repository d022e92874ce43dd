//! Scene text → `Scene`. Consumes a TOML or JSON scene (DESIGN.md §2) and a
//! list of `PATH=VALUE` overrides; produces the typed, validated `Scene` of
//! `model.rs` with every default applied and every path made absolute.
//!
//! The steps: text → document tree with lines (`tree`, `json`) → overrides
//! applied to the tree (`overrides`) → each section read and checked
//! (`image`, `camera`, `render`, `lights`, `materials` here, `objects` in
//! `objects.rs`, `sections` in `sections.rs`). Errors are one line: "scene FILE line N: why".

use super::checks::{IMAGE_SIDE, SAMPLES, SHADOW_MAP, SHADOW_SAMPLES};
use super::model::*;
use super::names::*;
use super::read::{choice_of, read_edge_modes, type_error, vector, Ctx, Section};
use super::tree::{At, Value};
use super::validate as check;
use super::{json, materials, objects, overrides, sections, tree};
use crate::{Error, Result};
use glam::Vec3;
use std::path::{Path, PathBuf};

/// Which text format a scene is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SceneFormat {
    Toml,
    Json,
}

impl SceneFormat {
    /// The format named by a file's extension: `.toml` or `.json`.
    pub fn from_path(path: &Path) -> Result<SceneFormat> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("toml") => Ok(SceneFormat::Toml),
            Some("json") => Ok(SceneFormat::Json),
            _ => Err(Error::scene(path.display().to_string(), "unknown scene format: the file name must end in .toml or .json")),
        }
    }
}

/// Reads a scene file (format from extension: .toml, .json; otherwise error),
/// applies overrides (in order), resolves paths relative to the file's folder,
/// validates.
pub fn load_scene(path: &Path, overrides: &[String]) -> Result<Scene> {
    let format = SceneFormat::from_path(path)?;
    let limit = crate::files::Limit { bytes: super::limits::MAX_SCENE_FILE_BYTES, name: "MAX_SCENE_FILE_BYTES" };
    let bytes = crate::files::read_limited(path, limit).map_err(|r| r.at(path))?;
    let text =
        String::from_utf8(bytes).map_err(|e| Error::file(path, format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to())))?;
    let base_dir = path.parent().unwrap_or(Path::new(""));
    parse_scene(&text, format, base_dir, &path.display().to_string(), overrides)
}

/// The same from text; `origin` names the source in errors (a file name,
/// "demo scene"); relative paths in the scene are taken from `base_dir`.
pub fn parse_scene(text: &str, format: SceneFormat, base_dir: &Path, origin: &str, overrides: &[String]) -> Result<Scene> {
    let ctx = Ctx { origin, overrides };
    let parsed = match format {
        SceneFormat::Toml => tree::parse_toml(text),
        SceneFormat::Json => json::parse_json(text),
    };
    let mut root = parsed.map_err(|e| ctx.syntax_error(e))?;
    for (index, text) in overrides.iter().enumerate() {
        overrides::apply_override(&mut root, text, index).map_err(|why| ctx.error(At::Override(index), why))?;
    }
    let top = Section::of(&ctx, &root, String::new())?;
    let scene = read_scene(&top, &absolute_dir(base_dir))?;
    Ok(Scene { origin: origin.to_string(), ..scene })
}

const TOP_KEYS: [&str; 8] = ["image", "camera", "render", "shadows", "lights", "materials", "objects", "sections"];

fn read_scene(top: &Section, base_dir: &Path) -> Result<Scene> {
    top.check_keys(&TOP_KEYS)?;
    let materials = materials::read_materials(&top.section("materials")?, base_dir)?;
    let (image_section, render) = (top.section("image")?, read_render(&top.section("render")?)?);
    let mut image = read_image(&image_section)?;
    // A line view is a drawing: on white unless a background is given.
    if render.lines.style != LineStyle::Shaded && image_section.node("background").is_none() {
        image.background = Vec3::ONE;
    }
    let objects = objects::read_objects(&top.list("objects")?, &materials, base_dir)?;
    Ok(Scene {
        origin: String::new(),
        image,
        camera: read_camera(&top.section("camera")?)?,
        render,
        shadows: read_shadows(&top.section("shadows")?)?,
        lights: top.list("lights")?.iter().map(read_light).collect::<Result<_>>()?,
        sections: sections::read_sections(&top.list("sections")?, objects.len())?,
        objects,
        materials,
    })
}

/// `dir` made absolute (the current folder when empty), without touching files.
pub(crate) fn absolute_dir(dir: &Path) -> PathBuf {
    let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
    std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf())
}

const IMAGE_KEYS: [&str; 5] = ["width", "height", "background", "samples", "output"];

fn read_image(s: &Section) -> Result<ImageSettings> {
    s.check_keys(&IMAGE_KEYS)?;
    let d = ImageSettings::DEFAULT;
    let image = ImageSettings {
        width: s.integer("width", d.width, IMAGE_SIDE)?,
        height: s.integer("height", d.height, IMAGE_SIDE)?,
        background: s.vec3("background", d.background)?,
        samples: s.integer("samples", d.samples, SAMPLES)?,
        output: s.choice("output", &OUTPUTS, d.output)?,
    };
    s.check(check::check_image(&image, &|key| s.node(key).is_some()))?;
    Ok(image)
}

const CAMERA_KEYS: [&str; 9] = ["eye", "target", "up", "projection", "fov", "view_height", "near", "far", "fit"];
fn read_camera(s: &Section) -> Result<CameraSettings> {
    s.check_keys(&CAMERA_KEYS)?;
    let d = CameraSettings::DEFAULT;
    let camera = CameraSettings {
        eye: s.vec3("eye", d.eye)?,
        target: s.vec3("target", d.target)?,
        up: s.vec3("up", d.up)?,
        projection: s.choice("projection", &PROJECTIONS, d.projection)?,
        fov_y_deg: s.number("fov", d.fov_y_deg)?,
        view_height: s.number("view_height", d.view_height)?,
        near: s.opt_number("near")?,
        far: s.opt_number("far")?,
        fit: s.boolean("fit", d.fit)?,
    };
    s.check(check::check_camera(&camera, &|key| s.node(key).is_some()))?;
    Ok(camera)
}

const RENDER_KEYS: [&str; 12] = [
    "shading",
    "cull_backfaces",
    "transparency",
    "xray",
    "xray_opacity",
    "style",
    "edges",
    "edge_color",
    "edge_width",
    "edge_angle",
    "hidden_edges",
    "terms",
];

fn read_render(s: &Section) -> Result<RenderSettings> {
    s.check_keys(&RENDER_KEYS)?;
    let d = RenderSettings::DEFAULT;
    let render = RenderSettings {
        shading: s.choice("shading", &SHADINGS, d.shading)?,
        cull_backfaces: s.boolean("cull_backfaces", d.cull_backfaces)?,
        transparency: s.choice("transparency", &TRANSPARENCIES, d.transparency)?,
        xray: s.boolean("xray", d.xray)?,
        xray_opacity: s.number("xray_opacity", d.xray_opacity)?,
        lines: read_lines(s)?,
        terms: read_terms(s, d.terms)?,
    };
    s.check(check::check_render(&render))?;
    Ok(render)
}

/// The edge keys of `[render]`. Without `edges`, a wireframe shows all
/// edges, a hidden-line view its feature edges and silhouettes.
fn read_lines(s: &Section) -> Result<LineSettings> {
    let d = LineSettings::DEFAULT;
    let style = s.choice("style", &STYLES, d.style)?;
    let implied = match style {
        LineStyle::Shaded => EdgeModes::NONE,
        LineStyle::Wireframe => EdgeModes::ALL,
        LineStyle::HiddenLine => EdgeModes::FEATURE.union(EdgeModes::SILHOUETTE),
    };
    Ok(LineSettings {
        style,
        edges: read_edge_modes(s, "edges")?.unwrap_or(implied),
        color: s.vec3("edge_color", d.color)?,
        width: s.number("edge_width", d.width)?,
        angle_deg: s.number("edge_angle", d.angle_deg)?,
        hidden: s.choice("hidden_edges", &HIDDEN_EDGES, d.hidden)?,
    })
}

pub(crate) const TERMS: [&str; 3] = ["ambient", "diffuse", "specular"];

/// `terms`: a non-empty list of the names in `TERMS`, each at most once.
fn read_terms(s: &Section, default: TermSet) -> Result<TermSet> {
    let Some(node) = s.node("terms") else {
        return Ok(default);
    };
    let key = s.key_path("terms");
    let expected = format!("a non-empty list of terms, from: {}", TERMS.join(", "));
    let items = match &node.value {
        Value::Array(items) if !items.is_empty() => items,
        _ => return Err(type_error(s.ctx, node, &key, &expected)),
    };
    let mut named = TermSet { ambient: false, diffuse: false, specular: false };
    for item in items {
        let flag = match &item.value {
            Value::Str(word) if word == "ambient" => &mut named.ambient,
            Value::Str(word) if word == "diffuse" => &mut named.diffuse,
            Value::Str(word) if word == "specular" => &mut named.specular,
            Value::Str(word) => {
                let why = format!("`{key}`: unknown term `{word}`, expected: {}", TERMS.join(", "));
                return Err(s.error(node.at, why));
            }
            other => {
                let why = format!("`{key}`: expected term names ({}), found {}", TERMS.join(", "), other.describe());
                return Err(s.error(node.at, why));
            }
        };
        if *flag {
            return Err(s.error(node.at, format!("`{key}` names a term twice")));
        }
        *flag = true;
    }
    Ok(named)
}

const SHADOW_KEYS: [&str; 4] = ["method", "resolution", "softness", "samples"];

fn read_shadows(s: &Section) -> Result<ShadowSettings> {
    s.check_keys(&SHADOW_KEYS)?;
    let d = ShadowSettings::DEFAULT;
    let shadows = ShadowSettings {
        method: s.choice("method", &SHADOW_METHODS, d.method)?,
        resolution: s.integer("resolution", d.resolution, SHADOW_MAP)?,
        softness: s.number("softness", d.softness)?,
        samples: s.integer("samples", d.samples, SHADOW_SAMPLES)?,
    };
    s.check(check::check_shadows(&shadows))?;
    Ok(shadows)
}

#[derive(Clone, Copy)]
enum LightType {
    Ambient,
    Point,
    Directional,
}

const LIGHT_TYPES: [(&str, LightType); 3] =
    [("ambient", LightType::Ambient), ("point", LightType::Point), ("directional", LightType::Directional)];
const AMBIENT_KEYS: [&str; 2] = ["type", "intensity"];
const POINT_KEYS: [&str; 7] = ["type", "intensity", "diffuse", "specular", "position", "shadows", "radius"];
const DIRECTIONAL_KEYS: [&str; 7] = ["type", "intensity", "diffuse", "specular", "direction", "shadows", "angle"];
const LIGHT_KEYS: [&str; 9] = ["type", "intensity", "diffuse", "specular", "position", "direction", "shadows", "radius", "angle"];

fn read_light(s: &Section) -> Result<Light> {
    let type_node = s.required("type", "every light needs a type: ambient, point or directional")?;
    let light_type = choice_of(s.ctx, type_node, &s.key_path("type"), &LIGHT_TYPES)?;
    let vec3_at = |key: &str, why: &str| -> Result<Vec3> { vector::<3>(s.ctx, s.required(key, why)?, &s.key_path(key)).map(Vec3::from) };
    let opt_vec3 = |key: &str| -> Result<Option<Vec3>> { s.node(key).map(|_| s.vec3(key, Vec3::ZERO)).transpose() };
    let light = match light_type {
        LightType::Ambient => {
            s.check_keys_for(&AMBIENT_KEYS, &LIGHT_KEYS, "an ambient light")?;
            Light::ambient(s.vec3("intensity", DEFAULT_AMBIENT_INTENSITY)?)
        }
        LightType::Point => {
            s.check_keys_for(&POINT_KEYS, &LIGHT_KEYS, "a point light")?;
            let position = vec3_at("position", "a point light needs a position [x, y, z]")?;
            let mut light = Light::point(position, s.vec3("intensity", DEFAULT_LIGHT_INTENSITY)?);
            if let Light::Point { diffuse, specular, shadows, radius, .. } = &mut light {
                (*diffuse, *specular) = (opt_vec3("diffuse")?, opt_vec3("specular")?);
                *shadows = s.boolean("shadows", *shadows)?;
                *radius = s.number("radius", *radius)?;
            }
            light
        }
        LightType::Directional => {
            s.check_keys_for(&DIRECTIONAL_KEYS, &LIGHT_KEYS, "a directional light")?;
            let direction = vec3_at("direction", "a directional light needs the direction it travels")?;
            let intensity = s.vec3("intensity", DEFAULT_LIGHT_INTENSITY)?;
            let mut light = Light::directional(direction, intensity);
            if let Light::Directional { diffuse, specular, shadows, angle_deg, .. } = &mut light {
                (*diffuse, *specular) = (opt_vec3("diffuse")?, opt_vec3("specular")?);
                *shadows = s.boolean("shadows", *shadows)?;
                *angle_deg = s.number("angle", *angle_deg)?;
            }
            light
        }
    };
    s.check(check::check_light(&light, &s.path))?;
    Ok(light)
}
