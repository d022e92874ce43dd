//! The rules a scene must meet, written once: every range of every key (with
//! the limits of `limits`), the camera's view, the materials objects name, the
//! objects sections cut. The parser calls these checks on each section it has
//! read (and points at the line of the key); `Scene::validate` calls them on a
//! scene built in code (and names the key). So both give the same one-line
//! reasons. The parser alone checks what a typed `Scene` cannot hold: types,
//! unknown and missing keys, numbers too large for an f32.

use super::checks::*;
use super::limits::*;
use super::model::*;
use crate::{Error, Result};
use glam::Vec3;
use std::collections::BTreeMap;

impl Scene {
    /// Checks the scene by exactly the rules the parser applies, with the
    /// same one-line reasons; the error names the key (`objects.3.radius`)
    /// where the parser's names the line. `Renderer::new` calls it.
    pub fn validate(&self) -> Result<()> {
        check_scene(self).map_err(|p| {
            let where_ = if self.origin.is_empty() { p.key } else { format!("{}, {}", self.origin, p.key) };
            Error::scene(where_, p.why)
        })
    }
}

fn check_scene(scene: &Scene) -> Checked {
    let given = |_: &str| true;
    check_image(&scene.image, &given)?;
    check_camera(&scene.camera, &given)?;
    check_render(&scene.render)?;
    check_shadows(&scene.shadows)?;
    for (i, light) in scene.lights.iter().enumerate() {
        check_light(light, &format!("lights.{i}"))?;
    }
    for (name, material) in &scene.materials {
        check_material(material, &format!("materials.{name}"))?;
    }
    for (i, object) in scene.objects.iter().enumerate() {
        check_object(object, &format!("objects.{i}"), &scene.materials)?;
    }
    check_section_count(scene.sections.len())?;
    for (i, plane) in scene.sections.iter().enumerate() {
        check_section(plane, &format!("sections.{i}"), scene.objects.len())?;
    }
    Ok(())
}

// ----------------------------------------------------------------- sections

/// `[image]`; `given(key)` says whether the file wrote the key (always, in memory).
pub(crate) fn check_image(im: &ImageSettings, given: &dyn Fn(&str) -> bool) -> Checked {
    IMAGE_SIDE.check("image.width", im.width.into())?;
    IMAGE_SIDE.check("image.height", im.height.into())?;
    let pixels = u64::from(im.width) * u64::from(im.height);
    if pixels > MAX_IMAGE_PIXELS {
        let key = if given("width") { "image.width" } else { "image.height" };
        let mpx = MAX_IMAGE_PIXELS >> 20;
        let why = format!("image {} × {} has {pixels} pixels, more than the limit of {MAX_IMAGE_PIXELS} ({mpx} Mpx)", im.width, im.height);
        return Err(Problem::new(key, why));
    }
    SAMPLES.check("image.samples", im.samples.into())?;
    vec3("image.background", im.background, Bounds::COLOR)
}

/// `up` counts as parallel to the view direction when the sine of the angle
/// between them is below this.
const PARALLEL_SIN_TOLERANCE: f32 = 1e-4;

/// `[camera]`; `given` as for `check_image`.
pub(crate) fn check_camera(c: &CameraSettings, given: &dyn Fn(&str) -> bool) -> Checked {
    vec3("camera.eye", c.eye, Bounds::Any)?;
    vec3("camera.target", c.target, Bounds::Any)?;
    vec3("camera.up", c.up, Bounds::Any)?;
    number("camera.fov", c.fov_y_deg, Bounds::Open(0.0, MAX_FOV_Y_DEG))?;
    number("camera.view_height", c.view_height, Bounds::Positive)?;
    optional("camera.near", c.near, Bounds::Positive)?;
    optional("camera.far", c.far, Bounds::Positive)?;
    if let (Some(near), Some(far)) = (c.near, c.far) {
        if far <= near {
            let why = format!("`camera.far` ({far}) must be greater than `camera.near` ({near})");
            return Err(Problem::new("camera.far", why));
        }
    }
    check_view(c, given)
}

/// The camera must look somewhere, with an `up` that is not along the view.
fn check_view(c: &CameraSettings, given: &dyn Fn(&str) -> bool) -> Checked {
    let view = c.target - c.eye;
    let Some(view_dir) = view.try_normalize() else {
        let why = if view == Vec3::ZERO {
            format!("`camera.eye` and `camera.target` are the same point {}", show(c.eye))
        } else {
            format!("`camera.target` − `camera.eye` = {} is too large", show(view))
        };
        return Err(Problem::new("camera.target", format!("{why}: the camera has no view direction")));
    };
    if c.up.try_normalize().is_some_and(|up| up.cross(view_dir).length() > PARALLEL_SIN_TOLERANCE) {
        return Ok(());
    }
    // Point at `up` when given, else at what made the default one wrong.
    let (key, default) = match given("up") {
        true => ("camera.up", ""),
        false => (if given("target") { "camera.target" } else { "camera.eye" }, " (the default)"),
    };
    let why = format!(
        "`camera.up` {}{default} is zero or parallel to the view direction target − eye = {}; \
         set another `camera.up`",
        show(c.up),
        show(view)
    );
    Err(Problem::new(key, why))
}

/// `[render]`.
pub(crate) fn check_render(r: &RenderSettings) -> Checked {
    number("render.xray_opacity", r.xray_opacity, Bounds::UNIT)?;
    vec3("render.edge_color", r.lines.color, Bounds::COLOR)?;
    let width = Bounds::Closed(MIN_EDGE_WIDTH_PX, MAX_EDGE_WIDTH_PX);
    number("render.edge_width", r.lines.width, width)?;
    number("render.edge_angle", r.lines.angle_deg, Bounds::Closed(0.0, 180.0))?;
    let TermSet { ambient, diffuse, specular } = r.terms;
    if !(ambient || diffuse || specular) {
        return Err(Problem::new("render.terms", "`render.terms` must name at least one term"));
    }
    Ok(())
}

/// `[shadows]`.
pub(crate) fn check_shadows(s: &ShadowSettings) -> Checked {
    SHADOW_MAP.check("shadows.resolution", s.resolution.into())?;
    number("shadows.softness", s.softness, Bounds::Closed(0.0, MAX_SHADOW_SOFTNESS))?;
    SHADOW_SAMPLES.check("shadows.samples", s.samples.into())
}

/// One light, at `path` (`lights.2`).
pub(crate) fn check_light(light: &Light, path: &str) -> Checked {
    let key = |k: &str| format!("{path}.{k}");
    match light {
        Light::Ambient { intensity } => vec3(&key("intensity"), *intensity, Bounds::COLOR),
        Light::Point { position, intensity, diffuse, specular, radius, .. } => {
            vec3(&key("position"), *position, Bounds::Any)?;
            vec3(&key("intensity"), *intensity, Bounds::COLOR)?;
            split_intensities(path, *diffuse, *specular)?;
            number(&key("radius"), *radius, Bounds::NonNegative)
        }
        Light::Directional { direction: d, intensity, diffuse, specular, angle_deg, .. } => {
            direction(&key("direction"), *d)?;
            vec3(&key("intensity"), *intensity, Bounds::COLOR)?;
            split_intensities(path, *diffuse, *specular)?;
            number(&key("angle"), *angle_deg, Bounds::Closed(0.0, MAX_LIGHT_ANGLE_DEG))
        }
    }
}

/// A light's own `diffuse` and `specular` intensities, where given: colours.
fn split_intensities(path: &str, diffuse: Option<Vec3>, specular: Option<Vec3>) -> Checked {
    for (name, value) in [("diffuse", diffuse), ("specular", specular)] {
        if let Some(v) = value {
            vec3(&format!("{path}.{name}"), v, Bounds::COLOR)?;
        }
    }
    Ok(())
}

/// One material, at `path` (`materials.gold`).
pub(crate) fn check_material(m: &Material, path: &str) -> Checked {
    let key = |k: &str| format!("{path}.{k}");
    vec3(&key("color"), m.color, Bounds::COLOR)?;
    number(&key("ka"), m.ka, Bounds::UNIT)?;
    number(&key("kd"), m.kd, Bounds::UNIT)?;
    number(&key("ks"), m.ks, Bounds::UNIT)?;
    number(&key("shininess"), m.shininess, Bounds::NonNegative)?;
    vec3(&key("specular_color"), m.specular_color, Bounds::COLOR)?;
    number(&key("opacity"), m.opacity, Bounds::UNIT)?;
    if let Some(TextureSpec::Pattern(p)) = &m.texture {
        let key = |k: &str| format!("{path}.texture.{k}");
        for (i, color) in p.colors.iter().enumerate() {
            vec3(&key(&format!("colors.{i}")), *color, Bounds::COLOR)?;
        }
        number(&key("scale"), p.scale, Bounds::Positive)?;
        number(&key("line_width"), p.line_width, Bounds::Open(0.0, 1.0))?;
    }
    let t = &m.mapping;
    components(&key("uv_scale"), &t.scale.to_array(), Bounds::NonZero)?;
    components(&key("uv_offset"), &t.offset.to_array(), Bounds::Any)?;
    number(&key("uv_rotation"), t.rotation_deg, Bounds::Any)?;
    ANISOTROPY.check(&key("anisotropy"), t.anisotropy.into())?;
    optional(&key("alpha_cutoff"), m.alpha_cutoff, Bounds::UNIT)?;
    number(&key("bump_strength"), m.bump_strength, Bounds::Any)
}

/// One object, at `path` (`objects.3`), whose material must be one of `materials`.
pub(crate) fn check_object(o: &Object, path: &str, materials: &BTreeMap<String, Material>) -> Checked {
    let key = |k: &str| format!("{path}.{k}");
    check_shape(&o.shape, path)?;
    if let Some(name) = o.material.as_deref().filter(|name| !materials.contains_key(*name)) {
        let defined = if materials.is_empty() {
            "no materials are defined".to_string()
        } else {
            let names: Vec<&str> = materials.keys().map(String::as_str).collect();
            format!("defined: {}", names.join(", "))
        };
        let why = format!("{path}: material `{name}` is not defined in [materials] ({defined})");
        return Err(Problem::new(&key("material"), why));
    }
    vec3(&key("position"), o.position, Bounds::Any)?;
    vec3(&key("rotation"), o.rotation_deg, Bounds::Any)?;
    vec3(&key("scale"), o.scale, Bounds::SCALE)?;
    for (k, p) in o.placements.iter().enumerate() {
        let key = |name: &str| key(&format!("placements.{k}.{name}"));
        vec3(&key("position"), p.position, Bounds::Any)?;
        vec3(&key("rotation"), p.rotation_deg, Bounds::Any)?;
        vec3(&key("scale"), p.scale, Bounds::SCALE)?;
    }
    optional(&key("crease_angle"), o.crease_angle_deg, Bounds::Closed(0.0, MAX_CREASE_ANGLE_DEG))
}

/// A shape's parameters, keys under the object's `path`.
fn check_shape(shape: &Shape, path: &str) -> Checked {
    let key = |k: &str| format!("{path}.{k}");
    let positive = |k: &str, x: f32| number(&key(k), x, Bounds::Positive);
    let segments = |n: u32| SEGMENTS.check(&key("segments"), n.into());
    let patch_segments = |n: u32| PATCH_SEGMENTS.check(&key("segments"), n.into());
    match shape {
        Shape::Sphere { radius, segments: n } => {
            positive("radius", *radius)?;
            segments(*n)
        }
        Shape::Cylinder { radius, height, segments: n, .. } | Shape::Cone { radius, height, segments: n, .. } => {
            positive("radius", *radius)?;
            positive("height", *height)?;
            segments(*n)
        }
        Shape::Torus { radius, tube, segments: n } => {
            positive("radius", *radius)?;
            positive("tube", *tube)?;
            segments(*n)
        }
        Shape::Box { size } => vec3(&key("size"), *size, Bounds::Positive),
        Shape::Plane { size } => components(&key("size"), &size.to_array(), Bounds::Positive),
        Shape::Teapot { segments: n } => patch_segments(*n),
        Shape::Bezier { file, segments: n } => {
            check_file(&key("file"), file)?;
            patch_segments(*n)
        }
        Shape::Revolution { profile, segments: n } => {
            check_profile(&key("profile"), profile)?;
            segments(*n)
        }
        Shape::Mesh { file } => check_file(&key("file"), file),
        Shape::Arrays(arrays) => arrays.check(path),
    }
}

fn check_file(key: &str, file: &std::path::Path) -> Checked {
    if file.as_os_str().is_empty() {
        return Err(Problem::new(key, format!("`{key}` is empty")));
    }
    Ok(())
}

/// At least `MIN_PROFILE_POINTS` points [r, y], finite, with r >= 0.
fn check_profile(key: &str, profile: &[glam::Vec2]) -> Checked {
    if profile.len() < MIN_PROFILE_POINTS {
        let why = format!("`{key}` needs at least {MIN_PROFILE_POINTS} points [r, y], found {}", profile.len());
        return Err(Problem::new(key, why));
    }
    for (i, point) in profile.iter().enumerate() {
        let point_key = format!("{key}.{i}");
        components(&point_key, &point.to_array(), Bounds::Any)?;
        if point.x < 0.0 {
            let why = format!("`{point_key}` has r = {}: a profile radius must be >= 0", point.x);
            return Err(Problem::new(&point_key, why));
        }
    }
    Ok(())
}

/// At most `MAX_SECTIONS` section planes.
pub(crate) fn check_section_count(count: usize) -> Checked {
    if count > MAX_SECTIONS {
        let why = format!("{count} section planes, more than the limit of {MAX_SECTIONS}");
        return Err(Problem::new(&format!("sections.{MAX_SECTIONS}"), why));
    }
    Ok(())
}

/// One section plane, at `path` (`sections.0`), in a scene of `object_count` objects.
pub(crate) fn check_section(p: &SectionPlane, path: &str, object_count: usize) -> Checked {
    let key = |k: &str| format!("{path}.{k}");
    vec3(&key("point"), p.point, Bounds::Any)?;
    direction(&key("normal"), p.normal)?;
    for (i, &index) in p.objects.iter().flatten().enumerate() {
        if index >= object_count {
            return Err(no_object(&key(&format!("objects.{i}")), index as i64, object_count));
        }
    }
    if let Some(color) = p.cap_color {
        vec3(&key("cap_color"), color, Bounds::COLOR)?;
    }
    number(&key("hatch_spacing"), p.hatch_spacing, Bounds::Positive)?;
    number(&key("hatch_angle"), p.hatch_angle_deg, Bounds::Any)
}
