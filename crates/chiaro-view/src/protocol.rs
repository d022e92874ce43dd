//! The page's messages (docs/viewer.md): JSON objects with a `type`, read
//! into `ClientMessage`; the changes among them applied to a `ViewState`
//! (`apply`), checked by the scene's own rules before they are kept; and the
//! state sent back to the page (`state_json`).

use crate::state::ViewState;
use chiaro::scene::{
    CameraSettings, EdgeModes, HiddenEdges, Light, Projection, Scene, SectionPlane, ShadowMethod, SpecularWeight, TermSet, Transparency,
};
use chiaro::studio::{name_of, value_of, EDGE_NAMES, SHADING_NAMES, STYLE_NAMES, VIEW_NAMES};
use glam::Vec3;
use serde::Deserialize;
use serde_json::{json, Value};

/// The largest message the page may send, in bytes.
pub const MAX_MESSAGE_BYTES: usize = 1 << 20;
/// The largest canvas side, in pixels.
pub const MAX_CANVAS_SIDE: u32 = 4096;

pub const PROJECTION_NAMES: [(&str, Projection); 2] =
    [("perspective", Projection::Perspective), ("orthographic", Projection::Orthographic)];
pub const TRANSPARENCY_NAMES: [(&str, Transparency); 2] = [("sorted", Transparency::Sorted), ("screen-door", Transparency::ScreenDoor)];
pub const HIDDEN_NAMES: [(&str, HiddenEdges); 3] =
    [("none", HiddenEdges::None), ("dashed", HiddenEdges::Dashed), ("faint", HiddenEdges::Faint)];
pub const WEIGHT_NAMES: [(&str, SpecularWeight); 2] = [("constant", SpecularWeight::Constant), ("fresnel", SpecularWeight::Fresnel)];
pub const METHOD_NAMES: [(&str, ShadowMethod); 2] = [("map", ShadowMethod::Map), ("ray", ShadowMethod::Ray)];

/// One message of the page.
#[derive(Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ClientMessage {
    /// The canvas in device pixels; the fraction of it moving frames use.
    Viewport {
        width: u32,
        height: u32,
        preview: Option<f32>,
    },
    Camera {
        eye: Option<[f32; 3]>,
        target: Option<[f32; 3]>,
        up: Option<[f32; 3]>,
        projection: Option<String>,
        fov: Option<f32>,
        view_height: Option<f32>,
    },
    /// Frame everything, from a standard view's direction or the current one.
    Fit {
        view: Option<String>,
    },
    Lights {
        lights: Vec<LightMessage>,
    },
    Material {
        name: String,
        color: Option<[f32; 3]>,
        ka: Option<f32>,
        kd: Option<f32>,
        ks: Option<f32>,
        shininess: Option<f32>,
        specular_weight: Option<String>,
        opacity: Option<f32>,
        texture: Option<bool>,
    },
    Render {
        shading: Option<String>,
        terms: Option<[bool; 3]>,
        xray: Option<bool>,
        transparency: Option<String>,
        style: Option<String>,
        edges: Option<Vec<String>>,
        hidden: Option<String>,
    },
    Shadows {
        method: Option<String>,
        softness: Option<f32>,
        samples: Option<u32>,
    },
    Object {
        index: usize,
        visible: Option<bool>,
        /// A shading name, or "default" for the scene's.
        shading: Option<String>,
        position: Option<[f32; 3]>,
        rotation: Option<[f32; 3]>,
        scale: Option<[f32; 3]>,
        casts_shadows: Option<bool>,
        receives_shadows: Option<bool>,
    },
    Sections {
        sections: Vec<SectionMessage>,
    },
    /// A split view: the left half as the view is, the right half with
    /// `right` (change messages) applied on top.
    Compare {
        on: bool,
        #[serde(default)]
        right: Vec<Value>,
    },
    Pick {
        x: f32,
        y: f32,
    },
    Save {
        what: String,
        name: String,
    },
    Reload {},
    /// The page has received frame `frame`: the next may be sent.
    Ack {
        frame: u64,
    },
}

/// A light as the page lists it.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightMessage {
    pub kind: String,
    pub intensity: [f32; 3],
    /// The light's own diffuse and specular intensities (scene keys `diffuse`, `specular`), kept as the scene gave them.
    #[serde(default)]
    pub diffuse: Option<[f32; 3]>,
    #[serde(default)]
    pub specular: Option<[f32; 3]>,
    pub position: Option<[f32; 3]>,
    pub direction: Option<[f32; 3]>,
    #[serde(default)]
    pub shadows: bool,
    #[serde(default)]
    pub radius: f32,
    #[serde(default)]
    pub angle: f32,
}

/// A section plane as the page lists it.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionMessage {
    pub point: [f32; 3],
    pub normal: [f32; 3],
    #[serde(default = "yes")]
    pub cap: bool,
    #[serde(default)]
    pub hatch: bool,
    pub cap_color: Option<[f32; 3]>,
    pub hatch_spacing: Option<f32>,
}

fn yes() -> bool {
    true
}

/// A message read from `text`, and the page's sequence number of it (its
/// `seq`, 0 when absent); when it is not one, a one-line reason and the
/// `seq` it had if that much could be read (a well-formed change with a
/// bad field), else 0.
pub fn parse(text: &str) -> Result<(ClientMessage, u64), (String, u64)> {
    if text.len() > MAX_MESSAGE_BYTES {
        return Err((format!("message of {} bytes is larger than the limit of {MAX_MESSAGE_BYTES}", text.len()), 0));
    }
    let mut value: Value = serde_json::from_str(text).map_err(|e| (format!("malformed JSON: {e}"), 0))?;
    let seq = match value.as_object_mut().and_then(|o| o.remove("seq")) {
        None => 0,
        Some(v) => v.as_u64().ok_or(("seq must be a whole number".to_string(), 0))?,
    };
    let message = serde_json::from_value(value).map_err(|e| (format!("bad message: {e}"), seq))?;
    Ok((message, seq))
}

/// Whether `message` changes what the view shows (and so is applied by `apply`).
pub fn is_change(message: &ClientMessage) -> bool {
    !matches!(
        message,
        ClientMessage::Fit { .. }
            | ClientMessage::Compare { .. }
            | ClientMessage::Pick { .. }
            | ClientMessage::Save { .. }
            | ClientMessage::Reload {}
            | ClientMessage::Ack { .. }
    )
}

/// `state` with the change `message` made, if the scene's rules allow it;
/// otherwise a one-line reason and `state` as it was.
pub fn apply(state: &mut ViewState, message: &ClientMessage) -> Result<(), String> {
    let mut next = state.clone();
    change(&mut next, message)?;
    next.scene.validate().map_err(|e| e.to_string())?;
    *state = next;
    Ok(())
}

fn change(state: &mut ViewState, message: &ClientMessage) -> Result<(), String> {
    let scene = &mut state.scene;
    match message {
        ClientMessage::Viewport { width, height, preview } => {
            for side in [*width, *height] {
                if !(16..=MAX_CANVAS_SIDE).contains(&side) {
                    return Err(format!("viewport side {side} is outside 16..={MAX_CANVAS_SIDE}"));
                }
            }
            (scene.image.width, scene.image.height) = (*width, *height);
            if let Some(p) = preview {
                state.preview_scale = in_range("preview", *p, 0.1, 1.0)?;
            }
        }
        ClientMessage::Camera { eye, target, up, projection, fov, view_height } => {
            let c = &mut scene.camera;
            set_vec(&mut c.eye, eye, "eye")?;
            set_vec(&mut c.target, target, "target")?;
            set_vec(&mut c.up, up, "up")?;
            set_name(&mut c.projection, projection, &PROJECTION_NAMES, "projection")?;
            c.fov_y_deg = fov.unwrap_or(c.fov_y_deg);
            c.view_height = view_height.unwrap_or(c.view_height);
            c.fit = false;
        }
        ClientMessage::Lights { lights } => {
            scene.lights = lights.iter().map(light_of).collect::<Result<_, _>>()?;
        }
        ClientMessage::Material { .. } => change_material(state, message)?,
        ClientMessage::Render { .. } => change_render(scene, message)?,
        ClientMessage::Shadows { method, softness, samples } => {
            let s = &mut scene.shadows;
            set_name(&mut s.method, method, &METHOD_NAMES, "method")?;
            s.softness = softness.unwrap_or(s.softness);
            s.samples = samples.unwrap_or(s.samples);
        }
        ClientMessage::Object { .. } => change_object(state, message)?,
        ClientMessage::Sections { sections } => {
            scene.sections = sections.iter().map(section_of).collect::<Result<_, _>>()?;
        }
        _ => {}
    }
    Ok(())
}

fn change_material(state: &mut ViewState, message: &ClientMessage) -> Result<(), String> {
    let ClientMessage::Material { name, color, ka, kd, ks, shininess, specular_weight, opacity, texture } = message else {
        return Ok(());
    };
    let original = state.textures.get(name).cloned();
    let m = state.scene.materials.get_mut(name).ok_or_else(|| format!("no material named `{name}`"))?;
    set_vec(&mut m.color, color, "color")?;
    m.ka = ka.unwrap_or(m.ka);
    m.kd = kd.unwrap_or(m.kd);
    m.ks = ks.unwrap_or(m.ks);
    m.shininess = shininess.unwrap_or(m.shininess);
    m.opacity = opacity.unwrap_or(m.opacity);
    set_name(&mut m.specular_weight, specular_weight, &WEIGHT_NAMES, "specular_weight")?;
    if let Some(on) = texture {
        m.texture = if *on { original } else { None };
    }
    Ok(())
}

fn change_render(scene: &mut Scene, message: &ClientMessage) -> Result<(), String> {
    let ClientMessage::Render { shading, terms, xray, transparency, style, edges, hidden } = message else {
        return Ok(());
    };
    let r = &mut scene.render;
    set_name(&mut r.shading, shading, &SHADING_NAMES, "shading")?;
    if let Some([ambient, diffuse, specular]) = *terms {
        r.terms = TermSet { ambient, diffuse, specular };
    }
    r.xray = xray.unwrap_or(r.xray);
    set_name(&mut r.transparency, transparency, &TRANSPARENCY_NAMES, "transparency")?;
    set_name(&mut r.lines.style, style, &STYLE_NAMES, "style")?;
    set_name(&mut r.lines.hidden, hidden, &HIDDEN_NAMES, "hidden")?;
    if let Some(list) = edges {
        r.lines.edges = edge_modes(list)?;
    }
    Ok(())
}

fn change_object(state: &mut ViewState, message: &ClientMessage) -> Result<(), String> {
    let ClientMessage::Object { index, visible, shading, position, rotation, scale, casts_shadows, receives_shadows } = message else {
        return Ok(());
    };
    let count = state.scene.objects.len();
    let o = state.scene.objects.get_mut(*index).ok_or_else(|| format!("objects.{index} does not exist: the scene has {count}"))?;
    if let Some(name) = shading {
        o.shading = match name.as_str() {
            "default" => None,
            _ => Some(value_of(&SHADING_NAMES, name).ok_or_else(|| unknown("shading", name, &SHADING_NAMES))?),
        };
    }
    set_vec(&mut o.position, position, "position")?;
    set_vec(&mut o.rotation_deg, rotation, "rotation")?;
    set_vec(&mut o.scale, scale, "scale")?;
    o.casts_shadows = casts_shadows.unwrap_or(o.casts_shadows);
    o.receives_shadows = receives_shadows.unwrap_or(o.receives_shadows);
    state.visible[*index] = visible.unwrap_or(state.visible[*index]);
    Ok(())
}

fn in_range(what: &str, v: f32, lo: f32, hi: f32) -> Result<f32, String> {
    if (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{what} = {v} is outside {lo}..={hi}"))
    }
}

fn set_vec(slot: &mut Vec3, value: &Option<[f32; 3]>, what: &str) -> Result<(), String> {
    if let Some(v) = value {
        if !v.iter().all(|x| x.is_finite()) {
            return Err(format!("{what} must be three finite numbers"));
        }
        *slot = Vec3::from_array(*v);
    }
    Ok(())
}

fn set_name<T: Copy>(slot: &mut T, name: &Option<String>, table: &[(&str, T)], what: &str) -> Result<(), String> {
    if let Some(name) = name {
        *slot = value_of(table, name).ok_or_else(|| unknown(what, name, table))?;
    }
    Ok(())
}

fn unknown<T>(what: &str, name: &str, table: &[(&str, T)]) -> String {
    let names: Vec<&str> = table.iter().map(|(n, _)| *n).collect();
    format!("{what} = \"{name}\": expected one of {}", names.join(", "))
}

fn edge_modes(list: &[String]) -> Result<EdgeModes, String> {
    list.iter().try_fold(EdgeModes::NONE, |all, name| {
        value_of(&EDGE_NAMES, name).map(|m| all.union(m)).ok_or_else(|| unknown("edges", name, &EDGE_NAMES))
    })
}

fn light_of(l: &LightMessage) -> Result<Light, String> {
    let intensity = Vec3::from_array(l.intensity);
    let vector = |v: Option<[f32; 3]>, what: &str| {
        v.map(Vec3::from_array).filter(|v| v.is_finite()).ok_or_else(|| format!("a {} light needs a finite {what}", l.kind))
    };
    let (diffuse, specular) = (l.diffuse.map(Vec3::from_array), l.specular.map(Vec3::from_array));
    match l.kind.as_str() {
        "ambient" => Ok(Light::Ambient { intensity }),
        "point" => {
            let position = vector(l.position, "position")?;
            Ok(Light::Point { position, intensity, diffuse, specular, shadows: l.shadows, radius: l.radius })
        }
        "directional" => {
            let direction = vector(l.direction, "direction")?;
            Ok(Light::Directional { direction, intensity, diffuse, specular, shadows: l.shadows, angle_deg: l.angle })
        }
        other => Err(format!("light kind \"{other}\": expected ambient, point or directional")),
    }
}

fn section_of(s: &SectionMessage) -> Result<SectionPlane, String> {
    let mut plane = SectionPlane::new(Vec3::from_array(s.point), Vec3::from_array(s.normal));
    if !plane.point.is_finite() || !plane.normal.is_finite() || plane.normal.length() < 1e-6 {
        return Err("a section needs a finite point and a non-zero normal".into());
    }
    plane.normal = plane.normal.normalize();
    (plane.cap, plane.hatch) = (s.cap, s.hatch);
    plane.cap_color = s.cap_color.map(Vec3::from_array);
    plane.hatch_spacing = s.hatch_spacing.unwrap_or(plane.hatch_spacing);
    Ok(plane)
}

/// The eye and up of standard view `name` (front, top, iso ...) around the current target.
pub fn standard_view(camera: &CameraSettings, name: &str) -> Result<CameraSettings, String> {
    let view = value_of(&VIEW_NAMES, name).ok_or_else(|| unknown("view", name, &VIEW_NAMES))?;
    let (direction, up) = view.eye_direction_and_up();
    Ok(CameraSettings { eye: camera.target + direction * camera.eye.distance(camera.target), up, ..camera.clone() })
}

fn v3(v: Vec3) -> Value {
    json!([v.x, v.y, v.z])
}

/// What the page lists: camera, lights, materials, objects (with their
/// triangle counts from `triangles`), render settings, sections, bounds.
pub fn state_json(state: &ViewState, triangles: &[usize], bounds: Option<(Vec3, Vec3)>) -> Value {
    let s = &state.scene;
    json!({
        "type": "state",
        "origin": s.origin,
        "camera": camera_json(&s.camera),
        "lights": s.lights.iter().map(light_json).collect::<Vec<_>>(),
        "materials": s.materials.iter().map(|(name, m)| json!({
            "name": name, "color": v3(m.color), "ka": m.ka, "kd": m.kd, "ks": m.ks, "shininess": m.shininess,
            "specular_weight": name_of(&WEIGHT_NAMES, m.specular_weight), "opacity": m.opacity,
            "texture": state.textures.contains_key(name).then_some(m.texture.is_some()),
        })).collect::<Vec<_>>(),
        "objects": s.objects.iter().enumerate().map(|(i, o)| json!({
            "index": i, "label": object_label(s, i), "material": o.material,
            "shading": o.shading.map(|sh| name_of(&SHADING_NAMES, sh)), "visible": state.visible[i],
            "position": v3(o.position), "rotation": v3(o.rotation_deg), "scale": v3(o.scale),
            "casts_shadows": o.casts_shadows, "receives_shadows": o.receives_shadows,
            "triangles": triangles.get(i).copied().unwrap_or(0),
        })).collect::<Vec<_>>(),
        "render": render_json(s),
        "shadows": {"method": name_of(&METHOD_NAMES, s.shadows.method), "softness": s.shadows.softness, "samples": s.shadows.samples},
        "sections": s.sections.iter().map(|p| json!({
            "point": v3(p.point), "normal": v3(p.normal), "cap": p.cap, "hatch": p.hatch,
            "cap_color": p.cap_color.map(v3), "hatch_spacing": p.hatch_spacing,
        })).collect::<Vec<_>>(),
        "bounds": bounds.map(|(lo, hi)| json!({"min": v3(lo), "max": v3(hi)})),
        "samples": s.image.samples,
        "preview": state.preview_scale,
    })
}

pub fn camera_json(c: &CameraSettings) -> Value {
    json!({
        "eye": v3(c.eye), "target": v3(c.target), "up": v3(c.up),
        "projection": name_of(&PROJECTION_NAMES, c.projection), "fov": c.fov_y_deg, "view_height": c.view_height,
    })
}

fn light_json(l: &Light) -> Value {
    let mut json = match l {
        Light::Ambient { intensity } => json!({"kind": "ambient", "intensity": v3(*intensity)}),
        Light::Point { position, intensity, shadows, radius, .. } => {
            json!({"kind": "point", "intensity": v3(*intensity), "position": v3(*position), "shadows": shadows, "radius": radius})
        }
        Light::Directional { direction, intensity, shadows, angle_deg, .. } => {
            json!({"kind": "directional", "intensity": v3(*intensity), "direction": v3(*direction), "shadows": shadows, "angle": angle_deg})
        }
    };
    if let Light::Point { diffuse, specular, .. } | Light::Directional { diffuse, specular, .. } = l {
        for (name, value) in [("diffuse", diffuse), ("specular", specular)] {
            if let Some(v) = value {
                json[name] = v3(*v);
            }
        }
    }
    json
}

fn render_json(s: &Scene) -> Value {
    let r = &s.render;
    let t = r.terms;
    let edges: Vec<&str> = EDGE_NAMES.iter().filter(|(_, m)| !m.is_empty() && r.lines.edges.contains(*m)).map(|(n, _)| *n).collect();
    json!({
        "shading": name_of(&SHADING_NAMES, r.shading), "terms": [t.ambient, t.diffuse, t.specular], "xray": r.xray,
        "transparency": name_of(&TRANSPARENCY_NAMES, r.transparency), "style": name_of(&STYLE_NAMES, r.lines.style),
        "edges": edges, "hidden": name_of(&HIDDEN_NAMES, r.lines.hidden),
    })
}

/// How the page names object `i`: its index and shape (a mesh by its file name).
pub fn object_label(scene: &Scene, i: usize) -> String {
    use chiaro::scene::Shape;
    let kind = match &scene.objects[i].shape {
        Shape::Mesh { file } | Shape::Bezier { file, .. } => {
            file.file_name().map_or("mesh".to_string(), |n| n.to_string_lossy().into_owned())
        }
        Shape::Sphere { .. } => "sphere".into(),
        Shape::Cylinder { .. } => "cylinder".into(),
        Shape::Cone { .. } => "cone".into(),
        Shape::Torus { .. } => "torus".into(),
        Shape::Box { .. } => "box".into(),
        Shape::Plane { .. } => "plane".into(),
        Shape::Teapot { .. } => "teapot".into(),
        Shape::Revolution { .. } => "revolution".into(),
        Shape::Arrays(_) => "mesh".into(),
    };
    format!("{i}: {kind}")
}
