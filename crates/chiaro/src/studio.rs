//! A studio for a model alone, so that `chiaro render part.stl` needs no
//! scene file. Consumes a model path, `StudioOptions` (view, up axis, floor,
//! image size and the common render knobs) and `ModelFacts` (the model's
//! bounds and whether it brings materials); produces the text of a complete
//! TOML scene. That text is read by the normal parser, so what
//! `--print-scene` prints is exactly what is rendered, and `--set` overrides
//! apply on top of it as on any scene.
//!
//! The studio (DESIGN.md §1 terms): the camera fitted to the model from the
//! view direction (perspective, fov 30°); an ambient light Ia = 0.05, a key
//! light IL = 0.8 from the upper left in front of the camera and a fill light
//! IL = 0.25 from the right, a little below, both directional and placed
//! relative to the view so every view is lit alike; sRGB output. A model
//! without materials of its own gets a neutral light grey; every mesh keeps
//! its file's normals, and one without gets a 30° crease angle. The floor
//! (`ground`) is a matte mid grey plane just below the model, ten times its
//! largest side, and the key light casts shadows.

use crate::camera::{fitted, Bounds};
use crate::scene::names::{EDGE_MODES, SHADINGS, STYLES};
use crate::scene::{CameraSettings, EdgeModes, LineStyle, Shading};
use crate::{Error, Result};
use glam::Vec3;
use std::fmt::Write;
use std::path::Path;

/// Where the camera looks from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum View {
    Front,
    Back,
    Top,
    Bottom,
    Left,
    Right,
    /// From the front, the right and above at once: the direction (1, 1, 1).
    #[default]
    Iso,
}

impl View {
    /// The unit direction from the model towards the eye, and the image's
    /// up: +Y, except from the top (−Z, the front at the bottom of the
    /// image) and from the bottom (+Z).
    pub fn eye_direction_and_up(self) -> (Vec3, Vec3) {
        match self {
            View::Front => (Vec3::Z, Vec3::Y),
            View::Back => (Vec3::NEG_Z, Vec3::Y),
            View::Top => (Vec3::Y, Vec3::NEG_Z),
            View::Bottom => (Vec3::NEG_Y, Vec3::Z),
            View::Left => (Vec3::NEG_X, Vec3::Y),
            View::Right => (Vec3::X, Vec3::Y),
            View::Iso => (Vec3::ONE.normalize(), Vec3::Y),
        }
    }
}

/// The axis of the model file that points up: y (the scene's up), or z
/// (most CAD files), which the studio turns by −90° about x to stand up.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum UpAxis {
    #[default]
    Y,
    Z,
}

/// The names of the option values, as the command line and the scene format spell them.
pub const VIEW_NAMES: [(&str, View); 7] = [
    ("front", View::Front),
    ("back", View::Back),
    ("top", View::Top),
    ("bottom", View::Bottom),
    ("left", View::Left),
    ("right", View::Right),
    ("iso", View::Iso),
];
pub const UP_NAMES: [(&str, UpAxis); 2] = [("y", UpAxis::Y), ("z", UpAxis::Z)];
pub const SHADING_NAMES: [(&str, Shading); 3] = SHADINGS;
pub const STYLE_NAMES: [(&str, LineStyle); 3] = STYLES;
pub const EDGE_NAMES: [(&str, EdgeModes); 5] = EDGE_MODES;

/// The name of `value` in `table`.
pub fn name_of<T: PartialEq>(table: &[(&'static str, T)], value: T) -> &'static str {
    table.iter().find(|(_, v)| *v == value).map_or("", |(name, _)| name)
}

/// The value `name` stands for in `table`.
pub fn value_of<T: Copy>(table: &[(&str, T)], name: &str) -> Option<T> {
    table.iter().find(|(n, _)| *n == name).map(|(_, v)| *v)
}

/// `["feature", "silhouette"]`: each kind in `edges`, in the order of `EDGE_NAMES`.
fn edge_list(edges: EdgeModes) -> String {
    let names: Vec<String> =
        EDGE_NAMES.iter().filter(|(_, m)| !m.is_empty() && edges.contains(*m)).map(|(name, _)| format!("\"{name}\"")).collect();
    if names.is_empty() {
        "\"none\"".to_string()
    } else {
        format!("[{}]", names.join(", "))
    }
}

/// The knobs a model and a scene file share: each one `None` when not
/// chosen. Written into the studio scene, or given to a scene file as
/// `--set` overrides (`knob_overrides`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Knobs {
    pub shading: Option<Shading>,
    pub style: Option<LineStyle>,
    pub edges: Option<EdgeModes>,
    pub samples: Option<u32>,
}

/// The `PATH=VALUE` overrides that set the chosen knobs on any scene.
pub fn knob_overrides(knobs: &Knobs) -> Vec<String> {
    let mut out = Vec::new();
    out.extend(knobs.shading.map(|s| format!("render.shading=\"{}\"", name_of(&SHADING_NAMES, s))));
    out.extend(knobs.style.map(|s| format!("render.style=\"{}\"", name_of(&STYLE_NAMES, s))));
    out.extend(knobs.edges.map(|e| format!("render.edges={}", edge_list(e))));
    out.extend(knobs.samples.map(|n| format!("image.samples={n}")));
    out
}

/// The overrides that turn `camera` to look from `view`: the eye moved round
/// the target to the view direction at the same distance, and the view's up.
pub fn view_overrides(camera: &CameraSettings, view: View) -> Vec<String> {
    let (direction, up) = view.eye_direction_and_up();
    let eye = camera.target + direction * camera.eye.distance(camera.target);
    vec![format!("camera.eye={}", vector(eye)), format!("camera.up={}", vector(up))]
}

/// What the studio sets up for a model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StudioOptions {
    pub view: View,
    pub up: UpAxis,
    /// A floor under the model, with shadows from the key light.
    pub ground: bool,
    pub width: u32,
    pub height: u32,
    pub knobs: Knobs,
}

impl StudioOptions {
    /// An isometric view of a Y-up model, 960 × 720, no floor, the default knobs.
    pub const DEFAULT: StudioOptions = StudioOptions {
        view: View::Iso,
        up: UpAxis::Y,
        ground: false,
        width: 960,
        height: 720,
        knobs: Knobs { shading: None, style: None, edges: None, samples: None },
    };
}

impl Default for StudioOptions {
    fn default() -> Self {
        StudioOptions::DEFAULT
    }
}

/// What the studio needs to know of a model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelFacts {
    /// The box of its positions, in the file's own axes.
    pub bounds: Bounds,
    /// The file brings materials (MTL, glTF): they are kept.
    pub has_materials: bool,
}

impl ModelFacts {
    /// Reads the model (through `import::load_mesh`).
    pub fn read(path: &Path) -> Result<ModelFacts> {
        let mesh = crate::import::load_mesh(path)?;
        let (min, max) = mesh.bounds().ok_or_else(|| Error::file(path, "the model has no vertices"))?;
        Ok(ModelFacts { bounds: Bounds { min, max }, has_materials: !mesh.materials.is_empty() })
    }
}

/// Whether `path` names a model file (by extension, case-insensitively;
/// registered formats included).
pub fn is_model_file(path: &Path) -> bool {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    crate::import::model_extensions().contains(&ext)
}

/// The studio's settings (see the module comment).
const FOV_DEG: f32 = 30.0;
const SAMPLES: u32 = 4;
const AMBIENT: f32 = 0.05;
const KEY: f32 = 0.8;
const FILL: f32 = 0.25;
/// Towards the key and the fill light, in the camera's (right, up, back) axes.
const KEY_FROM: Vec3 = Vec3::new(-0.42, 0.65, 0.63);
const FILL_FROM: Vec3 = Vec3::new(0.36, -0.31, 0.88);
const CREASE_ANGLE_DEG: f32 = 30.0;
/// The floor: its side in the model's largest sides, and its gap below the
/// model in the model's diagonals.
const FLOOR_SIDES: f32 = 10.0;
const FLOOR_GAP: f32 = 1e-3;

/// The studio scene for `model` (its path as given, relative to the folder
/// the scene is read from) as TOML text.
pub fn studio_scene_toml(model: &Path, options: &StudioOptions, facts: &ModelFacts) -> Result<String> {
    let file = model.to_str().ok_or_else(|| Error::file(model, "the model path is not valid UTF-8"))?;
    if options.ground && options.view == View::Bottom {
        return Err(Error::invalid("--ground hides the model from --view bottom: choose another view"));
    }
    let rotation = match options.up {
        UpAxis::Y => Vec3::ZERO,
        UpAxis::Z => Vec3::new(-90.0, 0.0, 0.0),
    };
    let bounds = upright(facts.bounds, options.up);
    let mut t = String::new();
    let k = &options.knobs;
    let _ = writeln!(t, "# chiaro studio scene for {file}: edit it and render it with `chiaro render`.");
    let _ = writeln!(t, "\n[image]\nwidth = {}\nheight = {}", options.width, options.height);
    commented(&mut t, &format!("samples = {}", k.samples.unwrap_or(SAMPLES)), "1, 4, 8 or 16");
    commented(&mut t, "output = \"srgb\"", "encoded for display");
    write_camera(&mut t, options, bounds);
    let _ = writeln!(t, "\n[render]");
    let shading = name_of(&SHADING_NAMES, k.shading.unwrap_or(Shading::Phong));
    commented(&mut t, &format!("shading = \"{shading}\""), "flat | gouraud | phong");
    let style = name_of(&STYLE_NAMES, k.style.unwrap_or(LineStyle::Shaded));
    commented(&mut t, &format!("style = \"{style}\""), "shaded | wireframe | hidden-line");
    if let Some(edges) = k.edges {
        commented(&mut t, &format!("edges = {}", edge_list(edges)), "none, all, feature, silhouette, boundary");
    }
    write_lights(&mut t, options);
    write_materials(&mut t, options.ground, facts.has_materials);
    let _ = writeln!(t, "\n[[objects]]\nshape = \"mesh\"\nfile = {}", toml::Value::String(file.to_string()));
    if !facts.has_materials {
        let _ = writeln!(t, "material = \"studio\"");
    }
    commented(&mut t, "normals = \"file\"", "the file's normals where it has them,");
    commented(&mut t, &format!("crease_angle = {CREASE_ANGLE_DEG:.1}"), "else smooth, keeping edges sharper than this sharp");
    if options.up == UpAxis::Z {
        commented(&mut t, &format!("rotation = {}", vector(rotation)), "z up in the file, y up here");
    }
    if options.ground {
        write_floor(&mut t, bounds);
    }
    Ok(t)
}

/// `b` once the studio has turned the model upright: −90° about x maps
/// (x, y, z) to (x, z, −y).
fn upright(b: Bounds, up: UpAxis) -> Bounds {
    match up {
        UpAxis::Y => b,
        UpAxis::Z => Bounds { min: Vec3::new(b.min.x, b.min.z, -b.max.y), max: Vec3::new(b.max.x, b.max.z, -b.min.y) },
    }
}

/// The camera looks from the view direction. Without a floor it is `fit`
/// (framed by the renderer, whatever the model becomes); with one it is
/// fitted here to the model alone, so the floor does not shrink it.
fn write_camera(t: &mut String, options: &StudioOptions, bounds: Bounds) {
    let (direction, up) = options.view.eye_direction_and_up();
    let center = bounds.center();
    let settings = CameraSettings { eye: center + direction, target: center, up, fov_y_deg: FOV_DEG, fit: true, ..CameraSettings::DEFAULT };
    let _ = writeln!(t, "\n[camera]");
    if options.ground {
        let aspect = options.width as f32 / options.height.max(1) as f32;
        let s = fitted(&settings, aspect, Some(bounds));
        let _ = writeln!(t, "eye = {}", vector(s.eye));
        commented(t, &format!("target = {}", vector(s.target)), "fitted to the model alone, for this image size");
    } else {
        let _ = writeln!(t, "eye = {}\ntarget = {}", vector(settings.eye), vector(settings.target));
        commented(t, "fit = true", "framed from the target → eye direction");
    }
    let _ = writeln!(t, "up = {}\nfov = {FOV_DEG:.1}", vector(up));
}

/// Ambient, key and fill, the key and fill placed in the camera's axes.
fn write_lights(t: &mut String, options: &StudioOptions) {
    let (back, up) = options.view.eye_direction_and_up();
    let right = up.cross(back).normalize();
    let up = back.cross(right);
    let world = |v: Vec3| (v.x * right + v.y * up + v.z * back).normalize();
    let gray = |i: f32| vector(Vec3::splat(i));
    let _ = writeln!(t, "\n# Lights: a faint ambient, a key light from the upper left and a fill from the right.");
    let _ = writeln!(t, "[[lights]]\ntype = \"ambient\"\nintensity = {}", gray(AMBIENT));
    let _ = writeln!(t, "\n[[lights]]\ntype = \"directional\"\ndirection = {}\nintensity = {}", vector(-world(KEY_FROM)), gray(KEY));
    if options.ground {
        let _ = writeln!(t, "shadows = true");
    }
    let _ = writeln!(t, "\n[[lights]]\ntype = \"directional\"\ndirection = {}\nintensity = {}", vector(-world(FILL_FROM)), gray(FILL));
}

/// The neutral material (for a model without its own) and the floor's.
fn write_materials(t: &mut String, ground: bool, has_materials: bool) {
    if !has_materials {
        let _ = writeln!(t, "\n# A light grey for a model without materials; ka = kd = 1 as for glTF's.");
        let _ = writeln!(t, "[materials.studio]\ncolor = [0.72, 0.72, 0.7]\nka = 1.0\nkd = 1.0\nks = 0.25\nshininess = 40.0");
    }
    if ground {
        let _ = writeln!(t, "\n[materials.floor]\ncolor = [0.45, 0.45, 0.45]\nka = 1.0\nkd = 1.0\nks = 0.0");
    }
}

/// A square floor centred under the model, just below its lowest point.
fn write_floor(t: &mut String, bounds: Bounds) {
    let size = bounds.max - bounds.min;
    let side = FLOOR_SIDES * size.max_element().max(f32::MIN_POSITIVE);
    let gap = FLOOR_GAP * size.length();
    let center = bounds.center();
    let position = Vec3::new(center.x, bounds.min.y - gap, center.z);
    let _ = writeln!(t, "\n# The floor, just below the model.\n[[objects]]\nshape = \"plane\"");
    let _ =
        writeln!(t, "size = [{}, {}]\nposition = {}\nmaterial = \"floor\"\nedges = \"none\"", number(side), number(side), vector(position));
}

/// A line `text` with `# comment` after it, the comments of a section aligned.
fn commented(t: &mut String, text: &str, comment: &str) {
    let _ = writeln!(t, "{text:<32} # {comment}");
}

/// `[x, y, z]` in TOML.
fn vector(v: Vec3) -> String {
    format!("[{}, {}, {}]", number(v.x), number(v.y), number(v.z))
}

/// A TOML float with six significant digits (exact zeros stay "0.0").
fn number(x: f32) -> String {
    if x == 0.0 {
        return "0.0".to_string();
    }
    let magnitude = x.abs().log10().floor() as i32;
    if (-4..15).contains(&magnitude) {
        let decimals = (5 - magnitude).max(1) as usize;
        let text = format!("{x:.decimals$}");
        let trimmed = text.trim_end_matches('0');
        if trimmed.ends_with('.') {
            format!("{trimmed}0")
        } else {
            trimmed.to_string()
        }
    } else {
        format!("{x:.5e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{parse_scene, Light, SceneFormat};

    fn facts() -> ModelFacts {
        ModelFacts { bounds: Bounds { min: Vec3::new(-1.0, 0.0, -2.0), max: Vec3::new(3.0, 2.0, 2.0) }, has_materials: false }
    }

    fn parsed(options: &StudioOptions, facts: &ModelFacts) -> crate::scene::Scene {
        let text = studio_scene_toml(Path::new("part.stl"), options, facts).unwrap();
        parse_scene(&text, SceneFormat::Toml, Path::new("."), "studio", &[]).unwrap_or_else(|e| panic!("{e}\n{text}"))
    }

    #[test]
    fn numbers_are_toml_floats_that_read_back_closely() {
        for x in [1.0f32, -0.5, 123456.78, 3.0e-7, 2.5e20, 0.1, -17.25] {
            let text = number(x);
            let back: f64 = toml::from_str::<toml::Table>(&format!("x = {text}")).unwrap()["x"].as_float().unwrap();
            assert!(((back as f32 - x) / x).abs() < 1e-5, "{x} → {text} → {back}");
        }
        assert_eq!(number(2.0), "2.0");
        assert_eq!(number(0.0), "0.0");
    }

    #[test]
    fn the_knob_names_are_the_scene_formats() {
        let text = |shading, style, edges| {
            let knobs = Knobs { shading: Some(shading), style: Some(style), edges: Some(edges), samples: Some(8) };
            let options = StudioOptions { knobs, ..StudioOptions::DEFAULT };
            let scene = parsed(&options, &facts());
            assert_eq!(
                (scene.render.shading, scene.render.lines.style, scene.render.lines.edges, scene.image.samples),
                (shading, style, edges, 8)
            );
        };
        for (_, shading) in SHADING_NAMES {
            for (_, style) in STYLE_NAMES {
                text(shading, style, EdgeModes::FEATURE.union(EdgeModes::BOUNDARY));
            }
        }
        for (_, edges) in EDGE_NAMES {
            text(Shading::Flat, LineStyle::Shaded, edges);
        }
    }

    #[test]
    fn the_studio_has_a_key_a_fill_and_an_ambient_light_and_shadows_only_with_a_floor() {
        for ground in [false, true] {
            let scene = parsed(&StudioOptions { ground, ..StudioOptions::DEFAULT }, &facts());
            let shadows: Vec<bool> = scene.lights.iter().map(|l| matches!(l, Light::Directional { shadows: true, .. })).collect();
            assert!(matches!(scene.lights[0], Light::Ambient { .. }));
            assert_eq!(shadows, [false, ground, false]);
            assert_eq!(scene.objects.len(), 1 + ground as usize);
        }
    }

    #[test]
    fn every_view_is_lit_from_in_front_by_key_and_fill() {
        for (name, view) in VIEW_NAMES {
            let scene = parsed(&StudioOptions { view, ..StudioOptions::DEFAULT }, &facts());
            let (to_eye, _) = view.eye_direction_and_up();
            for light in &scene.lights[1..] {
                let Light::Directional { direction, .. } = light else { panic!("{name}: not directional") };
                assert!(direction.dot(to_eye) < -0.6, "{name}: light travels {direction} away from the eye side {to_eye}");
            }
        }
    }

    #[test]
    fn the_floor_lies_just_below_the_upright_model_and_the_camera_frames_the_model() {
        let options = StudioOptions { ground: true, up: UpAxis::Z, ..StudioOptions::DEFAULT };
        let scene = parsed(&options, &facts());
        // z up: the file's z (-2..2) becomes y, its y (0..2) becomes −z (−2..0).
        let floor = &scene.objects[1];
        assert!(floor.position.y < -2.0 && floor.position.y > -2.01, "{}", floor.position);
        assert_eq!(scene.objects[0].rotation_deg, Vec3::new(-90.0, 0.0, 0.0));
        assert!(!scene.camera.fit);
        assert!((scene.camera.target - Vec3::new(1.0, 0.0, -1.0)).length() < 1e-4, "{}", scene.camera.target);
    }

    #[test]
    fn a_floor_under_the_bottom_view_is_refused() {
        let options = StudioOptions { ground: true, view: View::Bottom, ..StudioOptions::DEFAULT };
        let e = studio_scene_toml(Path::new("a.stl"), &options, &facts()).unwrap_err();
        assert!(e.to_string().contains("--view bottom"), "{e}");
    }

    #[test]
    fn a_model_with_materials_keeps_them() {
        let scene = parsed(&StudioOptions::DEFAULT, &ModelFacts { has_materials: true, ..facts() });
        assert_eq!(scene.objects[0].material, None);
        assert!(scene.materials.is_empty());
        let scene = parsed(&StudioOptions::DEFAULT, &facts());
        assert_eq!(scene.objects[0].material.as_deref(), Some("studio"));
    }
}
