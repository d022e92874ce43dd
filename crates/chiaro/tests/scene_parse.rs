//! Scene parsing: TOML and JSON text (and the fixtures in tests/scenes/parse)
//! with overrides → the typed `Scene`, or one error line that says where and why.

mod common;

use chiaro::scene::*;
use common::{repo, strings};
use glam::{Vec2, Vec3};
use std::path::{Path, PathBuf};

/// Where relative paths of in-memory test scenes start.
const BASE: &str = "/scenes";

fn fixtures() -> PathBuf {
    repo().join("tests/scenes/parse")
}

fn parse_with(text: &str, overrides: &[&str]) -> chiaro::Result<Scene> {
    parse_scene(text, SceneFormat::Toml, Path::new(BASE), "test.toml", &strings(overrides))
}

fn parse(text: &str) -> Scene {
    parse_with(text, &[]).unwrap_or_else(|e| panic!("scene should parse, got: {e}"))
}

/// The error of a scene that must fail: one line, containing every part.
fn error_with(text: &str, overrides: &[&str], parts: &[&str]) -> String {
    let message = match parse_with(text, overrides) {
        Ok(scene) => panic!("scene should fail with {parts:?}, parsed to {scene:?}"),
        Err(e) => e.to_string(),
    };
    assert!(!message.contains('\n'), "error is not one line: {message:?}");
    for part in parts {
        assert!(message.contains(part), "error {message:?} does not contain {part:?}");
    }
    message
}

fn parse_json(text: &str) -> chiaro::Result<Scene> {
    parse_scene(text, SceneFormat::Json, Path::new(BASE), "s.json", &[])
}

fn error(text: &str, parts: &[&str]) -> String {
    error_with(text, &[], parts)
}

fn object(text: &str) -> Object {
    let scene = parse(&format!("[materials.m]\n[[objects]]\n{text}"));
    scene.objects[0].clone()
}

fn light(text: &str) -> Light {
    parse(&format!("[[lights]]\n{text}")).lights[0].clone()
}

// ---------------------------------------------------------------- full scene

/// tests/scenes/parse/full.toml, every key set to a value that is not its default.
fn expected_full_scene(base: &Path) -> Scene {
    Scene {
        origin: fixtures().join("full.toml").display().to_string(),
        image: ImageSettings { width: 640, height: 360, background: Vec3::new(0.1, 0.2, 0.3), samples: 8, output: OutputEncoding::Srgb },
        camera: CameraSettings {
            eye: Vec3::new(1.0, 2.0, 3.0),
            target: Vec3::new(0.0, 1.0, 0.0),
            up: Vec3::Z,
            projection: Projection::Orthographic,
            fov_y_deg: 55.0,
            view_height: 4.5,
            near: Some(0.5),
            far: Some(50.0),
            fit: true,
        },
        render: RenderSettings {
            shading: Shading::Gouraud,
            cull_backfaces: true,
            transparency: Transparency::ScreenDoor,
            xray: true,
            xray_opacity: 0.5,
            lines: LineSettings {
                style: LineStyle::HiddenLine,
                edges: EdgeModes::FEATURE.union(EdgeModes::BOUNDARY),
                color: Vec3::new(0.2, 0.1, 0.0),
                width: 2.5,
                angle_deg: 25.0,
                hidden: HiddenEdges::Faint,
            },
            terms: TermSet { ambient: false, diffuse: true, specular: true },
        },
        shadows: ShadowSettings { method: ShadowMethod::Ray, resolution: 1024, softness: 2.0, samples: 8 },
        lights: vec![
            Light::Ambient { intensity: Vec3::splat(0.1) },
            Light::Point {
                position: Vec3::new(5.0, 8.0, 5.0),
                intensity: Vec3::new(0.9, 0.8, 0.7),
                diffuse: None,
                specular: None,
                shadows: true,
                radius: 0.25,
            },
            Light::Directional {
                direction: Vec3::new(-1.0, -2.0, -1.0),
                intensity: Vec3::splat(0.5),
                diffuse: None,
                specular: None,
                shadows: true,
                angle_deg: 1.5,
            },
        ],
        materials: expected_full_materials(base),
        objects: expected_full_objects(base),
        sections: vec![
            SectionPlane {
                point: Vec3::new(0.5, 0.0, 0.0),
                normal: Vec3::Z,
                objects: Some(vec![0, 4]),
                cap: false,
                cap_color: Some(Vec3::new(0.8, 0.2, 0.2)),
                hatch: true,
                hatch_spacing: 0.05,
                hatch_angle_deg: 30.0,
            },
            SectionPlane {
                point: Vec3::ZERO,
                normal: Vec3::X,
                objects: None,
                cap: true,
                cap_color: None,
                hatch: false,
                hatch_spacing: 0.1,
                hatch_angle_deg: 45.0,
            },
        ],
    }
}

fn expected_full_materials(base: &Path) -> std::collections::BTreeMap<String, Material> {
    let red_plastic = Material {
        color: Vec3::new(0.8, 0.1, 0.1),
        ka: 0.1,
        kd: 0.6,
        ks: 0.5,
        shininess: 40.0,
        specular_color: Vec3::new(0.9, 0.9, 1.0),
        specular: SpecularModel::Blinn,
        specular_weight: SpecularWeight::Fresnel,
        opacity: 0.5,
        texture: Some(TextureSpec::Pattern(Pattern {
            kind: PatternKind::Grid,
            scale: 4.0,
            colors: [Vec3::ONE, Vec3::new(0.0, 0.0, 0.5)],
            line_width: 0.1,
        })),
        mapping: TextureMapping {
            projection: UvProjection::Cylindrical,
            scale: Vec2::new(2.0, 3.0),
            offset: Vec2::new(0.5, 0.25),
            rotation_deg: 45.0,
            wrap: TextureWrap::Mirror,
            filter: TextureFilter::Bilinear,
            anisotropy: 4,
        },
        alpha_cutoff: Some(0.5),
        bump: Some(base.join("textures/height.png")),
        bump_strength: 2.0,
        normal_map: Some(base.join("textures/normals.png")),
    };
    let matte = Material {
        color: Vec3::splat(0.5),
        ks: 0.0,
        texture: Some(TextureSpec::File(base.join("textures/wood.png"))),
        ..Material::DEFAULT
    };
    [("red_plastic".to_string(), red_plastic), ("matte".to_string(), matte)].into()
}

fn expected_full_objects(base: &Path) -> Vec<Object> {
    let placed = |shape| Object {
        shape,
        material: None,
        shading: None,
        position: Vec3::ZERO,
        rotation_deg: Vec3::ZERO,
        scale: Vec3::ONE,
        normals: NormalMode::Average,
        crease_angle_deg: None,
        casts_shadows: true,
        receives_shadows: true,
        edges: None,
        placements: Vec::new(),
    };
    let profile = vec![Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 2.0)];
    vec![
        Object {
            material: Some("red_plastic".into()),
            shading: Some(Shading::Flat),
            position: Vec3::new(1.0, 0.5, 0.0),
            rotation_deg: Vec3::new(10.0, 20.0, 30.0),
            scale: Vec3::splat(2.0),
            normals: NormalMode::Exact,
            crease_angle_deg: Some(30.0),
            casts_shadows: false,
            receives_shadows: false,
            ..placed(Shape::Sphere { radius: 0.5, segments: 24 })
        },
        Object {
            material: Some("matte".into()),
            scale: Vec3::new(1.0, 2.0, 3.0),
            ..placed(Shape::Cylinder { radius: 0.4, height: 1.5, segments: 16, caps: false })
        },
        placed(Shape::Cone { radius: 0.3, height: 1.0, segments: 12, cap: false }),
        Object { shading: Some(Shading::Phong), ..placed(Shape::Torus { radius: 2.0, tube: 0.5, segments: 64 }) },
        Object { normals: NormalMode::Area, ..placed(Shape::Box { size: Vec3::new(1.0, 2.0, 3.0) }) },
        Object { normals: NormalMode::Flat, ..placed(Shape::Plane { size: Vec2::new(10.0, 20.0) }) },
        placed(Shape::Teapot { segments: 6 }),
        placed(Shape::Bezier { file: base.join("patches/teacup.bpt"), segments: 4 }),
        placed(Shape::Revolution { profile, segments: 20 }),
        Object { normals: NormalMode::File, crease_angle_deg: Some(40.0), ..placed(Shape::Mesh { file: base.join("models/part.stl") }) },
    ]
}

#[test]
fn full_example_parses_to_the_expected_values() {
    let scene = load_scene(&fixtures().join("full.toml"), &[]).unwrap();
    let base = std::path::absolute(fixtures()).unwrap();
    assert_eq!(scene, expected_full_scene(&base));
}

#[test]
fn json_gives_the_same_scene_as_toml() {
    let from_toml = load_scene(&fixtures().join("full.toml"), &[]).unwrap();
    let from_json = load_scene(&fixtures().join("full.json"), &[]).unwrap();
    assert!(from_json.origin.ends_with("full.json"), "origin {}", from_json.origin);
    assert_eq!(Scene { origin: from_toml.origin.clone(), ..from_json }, from_toml);
}

#[test]
fn json_errors_name_key_and_line() {
    let text = "{\n  \"camera\": {\n    \"fov\": 30,\n    \"fovv\": 30\n  }\n}\n";
    let e = parse_json(text).unwrap_err();
    assert_eq!(
        e.to_string(),
        "scene s.json line 4: unknown key `fovv` in [camera], expected one of: \
         eye, target, up, projection, fov, view_height, near, far, fit"
    );
    let e = parse_json("{\"image\": {\"width\": 10,}}").unwrap_err().to_string();
    assert!(e.starts_with("scene s.json line 1: invalid JSON"), "{e}");
    let null = "{\"camera\": {\"near\": null}}";
    let scene = parse_json(null).unwrap();
    assert_eq!(scene.camera.near, None);
}

// ------------------------------------------------------------------ defaults

#[test]
fn an_empty_scene_has_every_default() {
    let scene = parse("");
    assert_eq!(scene.image, ImageSettings::DEFAULT);
    assert_eq!(scene.camera, CameraSettings::DEFAULT);
    assert_eq!(scene.render, RenderSettings::DEFAULT);
    assert!(scene.lights.is_empty() && scene.materials.is_empty() && scene.objects.is_empty());
    // The documented values, spelled out once more.
    let image = &scene.image;
    assert_eq!((image.width, image.height, image.samples), (800, 600, 1));
    assert_eq!((image.background, image.output), (Vec3::new(0.08, 0.09, 0.11), OutputEncoding::Linear));
    let camera = &scene.camera;
    assert_eq!((camera.eye, camera.target, camera.up), (Vec3::new(4.0, 3.0, 5.0), Vec3::new(0.0, 0.5, 0.0), Vec3::Y));
    assert_eq!((camera.projection, camera.fov_y_deg, camera.view_height), (Projection::Perspective, 40.0, 3.0));
    assert_eq!((camera.near, camera.far, camera.fit), (None, None, false));
    assert_eq!((scene.render.shading, scene.render.cull_backfaces), (Shading::Phong, false));
}

#[test]
fn light_and_material_defaults() {
    assert_eq!(light("type = \"ambient\""), Light::Ambient { intensity: Vec3::splat(0.2) });
    let point = light("type = \"point\"\nposition = [1, 2, 3]");
    assert_eq!(
        point,
        Light::Point {
            position: Vec3::new(1.0, 2.0, 3.0),
            intensity: Vec3::ONE,
            diffuse: None,
            specular: None,
            shadows: false,
            radius: 0.0
        }
    );
    let sun = light("type = \"directional\"\ndirection = [0, -1, 0]");
    assert_eq!(
        sun,
        Light::Directional { direction: -Vec3::Y, intensity: Vec3::ONE, diffuse: None, specular: None, shadows: false, angle_deg: 0.0 }
    );
    let material = &parse("[materials.plain]").materials["plain"];
    assert_eq!(*material, Material::DEFAULT);
    assert_eq!((material.color, material.ka, material.kd, material.ks), (Vec3::splat(0.7), 0.2, 0.7, 0.3));
    assert_eq!((material.shininess, material.specular_color), (32.0, Vec3::ONE));
    assert_eq!((material.specular, material.specular_weight), (SpecularModel::Phong, SpecularWeight::Constant));
}

#[test]
fn object_and_shape_defaults() {
    let sphere = object("shape = \"sphere\"");
    assert_eq!(sphere.shape, Shape::Sphere { radius: 1.0, segments: 48 });
    assert_eq!((sphere.material, sphere.shading), (None, None));
    assert_eq!((sphere.position, sphere.rotation_deg, sphere.scale), (Vec3::ZERO, Vec3::ZERO, Vec3::ONE));
    assert_eq!((sphere.normals, sphere.crease_angle_deg), (NormalMode::Average, None));
    let shapes = [
        ("cylinder", Shape::Cylinder { radius: 1.0, height: 2.0, segments: 48, caps: true }),
        ("cone", Shape::Cone { radius: 1.0, height: 2.0, segments: 48, cap: true }),
        ("torus", Shape::Torus { radius: 1.0, tube: 0.25, segments: 48 }),
        ("box", Shape::Box { size: Vec3::ONE }),
        ("plane", Shape::Plane { size: Vec2::ONE }),
        ("teapot", Shape::Teapot { segments: 12 }),
    ];
    for (name, expected) in shapes {
        assert_eq!(object(&format!("shape = \"{name}\"")).shape, expected, "{name}");
    }
    let bezier = object("shape = \"bezier\"\nfile = \"a.bpt\"");
    assert_eq!(bezier.shape, Shape::Bezier { file: PathBuf::from(BASE).join("a.bpt"), segments: 12 });
    let revolution = object("shape = \"revolution\"\nprofile = [[1, 0], [1, 1]]");
    let profile = vec![Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0)];
    assert_eq!(revolution.shape, Shape::Revolution { profile, segments: 48 });
}

#[test]
fn integers_are_accepted_where_numbers_are_expected() {
    let scene = parse("[camera]\nfov = 40\neye = [4, 3, 5]\n[materials.m]\nshininess = 10");
    assert_eq!((scene.camera.fov_y_deg, scene.camera.eye), (40.0, Vec3::new(4.0, 3.0, 5.0)));
    assert_eq!(scene.materials["m"].shininess, 10.0);
    // ... and whole floats where integers are (JSON writers emit 800.0).
    assert_eq!(parse("[image]\nwidth = 640.0").image.width, 640);
    error("[image]\nwidth = 640.5", &["line 2", "`image.width`", "whole number"]);
}

// -------------------------------------------------------- errors: structure

#[test]
fn unknown_key_names_the_key_and_its_line() {
    let e = error("[image]\nwidth = 10\n\n[camera]\nfov = 30\nfovv = 30\n", &["`fovv`", "[camera]"]);
    assert!(e.starts_with("scene test.toml line 6: unknown key `fovv` in [camera]"), "{e}");
    error("[camra]\nfov = 30", &["line 1", "unknown key `camra`", "top level"]);
    error("[[objects]]\nshape = \"box\"\n\n[[objects]]\nshape = \"box\"\nsise = [1, 1, 1]", &["line 6", "`sise`", "objects.1"]);
    error("[materials.m]\nshiny = 3", &["line 2", "`shiny`", "[materials.m]"]);
}

#[test]
fn syntax_errors_are_one_line_with_a_line_number() {
    error("[image]\nwidth = 10\nheight = = 3\n", &["scene test.toml line 3: invalid TOML"]);
    error("[image]\nwidth = 1\nwidth = 2\n", &["test.toml line 3", "invalid TOML"]);
}

#[test]
fn unknown_shape_lists_the_valid_ones() {
    error(
        "[[objects]]\nshape = \"sphear\"",
        &["line 2", "`objects.0.shape`", "`sphear`", "sphere, cylinder, cone, torus, box, plane, teapot, bezier, revolution, mesh"],
    );
    error("[[objects]]\nposition = [0, 0, 0]", &["line 1", "missing key `shape`", "objects.0"]);
}

#[test]
fn a_key_of_another_shape_does_not_apply() {
    let text = "[[objects]]\nshape = \"sphere\"\nradius = 2\ntube = 0.5\n";
    error(text, &["line 4", "`tube`", "does not apply to shape `sphere`", "objects.0", "radius, segments"]);
    error("[[objects]]\nshape = \"mesh\"\nfile = \"a.obj\"\nsegments = 8", &["line 4", "`segments`", "shape `mesh`"]);
    error("[[objects]]\nshape = \"cylinder\"\ncap = false", &["line 3", "`cap`", "shape `cylinder`"]);
}

/// Issue 14: point and directional lights may carry their own diffuse and
/// specular intensities, in TOML, JSON and overrides; without them both
/// follow `intensity`; they are colours, and an ambient light has neither.
#[test]
fn a_light_s_own_diffuse_and_specular_intensities() {
    let toml = "[[lights]]\ntype = \"point\"\nposition = [0, 5, 0]\nintensity = [0.5, 0.5, 0.5]\ndiffuse = [1, 0.5, 0]\n\n\
                [[lights]]\ntype = \"directional\"\ndirection = [0, -1, 0]\nspecular = [0, 0, 2]\n";
    let scene = parse(toml);
    let Light::Point { diffuse, specular, .. } = scene.lights[0] else { panic!("a point light") };
    assert_eq!((diffuse, specular), (Some(Vec3::new(1.0, 0.5, 0.0)), None));
    assert_eq!(scene.lights[0].source_intensities(), Some((Vec3::new(1.0, 0.5, 0.0), Vec3::splat(0.5))));
    assert_eq!(scene.lights[1].source_intensities(), Some((Vec3::ONE, Vec3::new(0.0, 0.0, 2.0))));
    let json = r#"{"lights": [{"type": "point", "position": [0, 5, 0], "intensity": [0.5, 0.5, 0.5], "diffuse": [1, 0.5, 0]},
                             {"type": "directional", "direction": [0, -1, 0], "specular": [0, 0, 2]}]}"#;
    assert_eq!(parse_json(json).unwrap().lights, scene.lights);
    // An override gives them, and an intensity changed later moves only the terms without their own.
    let changed = parse_with(toml, &["lights.0.specular=[0.1, 0.2, 0.3]", "lights.0.intensity=[2, 2, 2]"]).unwrap();
    assert_eq!(changed.lights[0].source_intensities(), Some((Vec3::new(1.0, 0.5, 0.0), Vec3::new(0.1, 0.2, 0.3))));
    assert_eq!(
        parse(&toml.replace("diffuse = [1, 0.5, 0]\n", "")).lights[0].source_intensities(),
        Some((Vec3::splat(0.5), Vec3::splat(0.5)))
    );
    // Written and read back.
    let again = parse(&scene.to_toml());
    assert_eq!(again.lights, scene.lights);
    assert!(!scene.to_toml().contains("specular = [0.5"), "an absent key is not written: {}", scene.to_toml());
    // Bad values: one line naming the key; an ambient light takes neither.
    error(&toml.replace("diffuse = [1, 0.5, 0]", "diffuse = [1, -0.5, 0]"), &["line 5", "`lights.0.diffuse.1` must be >= 0"]);
    error(&toml.replace("specular = [0, 0, 2]", "specular = \"white\""), &["line 10", "`lights.1.specular`"]);
    error_with(toml, &["lights.1.diffuse=[1, 1]"], &["--set lights.1.diffuse=[1, 1]", "`lights.1.diffuse`"]);
    error("[[lights]]\ntype = \"ambient\"\ndiffuse = [1, 1, 1]", &["line 3", "`diffuse`", "does not apply to an ambient light"]);
}

#[test]
fn a_key_of_another_light_type_does_not_apply() {
    let text = "[[lights]]\ntype = \"point\"\nposition = [0, 5, 0]\n\n[[lights]]\ntype = \"ambient\"\nposition = [1, 2, 3]\n";
    error(text, &["line 7", "`position`", "does not apply to an ambient light", "lights.1"]);
    error("[[lights]]\ntype = \"point\"\ndirection = [0, -1, 0]", &["line 3", "`direction`", "point light"]);
    error("[[lights]]\ntype = \"spot\"", &["line 2", "`spot`", "ambient, point, directional"]);
    error("[[lights]]\nintensity = [1, 1, 1]", &["line 1", "missing key `type`", "lights.0"]);
    error("\n[[lights]]\ntype = \"point\"", &["line 2", "missing key `position`", "lights.0"]);
    error("[[lights]]\ntype = \"directional\"", &["missing key `direction`"]);
    error(
        "[[lights]]\ntype = \"directional\"\ndirection = [0, 0, 0]",
        &["line 3", "`lights.0.direction` must be a non-zero direction, got [0, 0, 0]"],
    );
}

#[test]
fn an_undefined_material_is_named_with_its_object() {
    let text = "[materials.gold]\n[materials.red]\n\n[[objects]]\nshape = \"box\"\n\n[[objects]]\nshape = \"box\"\nmaterial = \"chrome\"\n";
    error(text, &["line 9", "objects.1", "material `chrome` is not defined", "defined: gold, red"]);
    error("[[objects]]\nshape = \"box\"\nmaterial = \"x\"", &["objects.0", "`x`", "no materials are defined"]);
}

#[test]
fn required_shape_keys_and_profiles() {
    error("[[objects]]\nshape = \"mesh\"", &["line 1", "missing key `file`", "objects.0"]);
    error("[[objects]]\nshape = \"bezier\"\nfile = \"\"", &["line 3", "`objects.0.file` is empty"]);
    error("[[objects]]\nshape = \"revolution\"", &["missing key `profile`"]);
    error("[[objects]]\nshape = \"revolution\"\nprofile = [[1, 0]]", &["line 3", "at least 2 points", "found 1"]);
    let negative = "[[objects]]\nshape = \"revolution\"\nprofile = [[1, 0],\n  [-1, 1]]";
    error(negative, &["line 4", "`objects.0.profile.1`", "r = -1"]);
    error("[[objects]]\nshape = \"revolution\"\nprofile = [[1, 0], [1]]", &["`objects.0.profile.1`", "2 numbers"]);
}

// ------------------------------------------------------------ errors: values

#[test]
fn nan_and_infinity_are_rejected_naming_the_key() {
    error("[camera]\nfov = nan", &["line 2", "`camera.fov` is NaN", "finite"]);
    error("[camera]\n\neye = [inf, 0, 0]", &["line 3", "`camera.eye.0` is inf"]);
    error("[[lights]]\ntype = \"ambient\"\nintensity = [1, -inf, 1]", &["line 3", "`lights.0.intensity.1`"]);
    error("[[objects]]\nshape = \"revolution\"\nprofile = [[1, 0], [1, nan]]", &["`objects.0.profile.1.1` is NaN"]);
    error("[materials.m]\nks = 1e300", &["`materials.m.ks`", "too large"]);
}

#[test]
fn image_sizes_outside_the_limits_are_rejected() {
    error("[image]\nwidth = 0", &["line 2", "`image.width` must be in 1..=16384, got 0"]);
    error("[image]\nheight = -600", &["line 2", "`image.height` must be in 1..=16384, got -600"]);
    error("[image]\nwidth = 100000", &["`image.width`", "16384"]);
    error("[image]\nwidth = 16384\nheight = 16384", &["line 2", "268435456 pixels", "limit of 67108864"]);
    assert_eq!(parse("[image]\nwidth = 8192\nheight = 8192").image.width, 8192);
}

#[test]
fn samples_must_be_one_of_the_allowed_counts() {
    error("[image]\nsamples = 3", &["line 2", "`image.samples` must be one of [1, 4, 8, 16], got 3"]);
    error("[image]\nsamples = 0", &["`image.samples` must be one of [1, 4, 8, 16], got 0"]);
    error("[image]\nsamples = -4", &["`image.samples` must be one of [1, 4, 8, 16], got -4"]);
    assert_eq!(parse("[image]\nsamples = 16").image.samples, 16);
}

#[test]
fn a_camera_must_look_somewhere() {
    error("[camera]\neye = [1, 2, 3]\ntarget = [1, 2, 3]", &["line 3", "same point [1, 2, 3]"]);
    error("[camera]\neye = [0, 5, 0]\ntarget = [0, 0, 0]", &["line 3", "`camera.up` [0, 1, 0] (the default)", "parallel"]);
    error("[camera]\nup = [0, 2, 0]\neye = [0, 5, 0]\ntarget = [0, 0, 0]", &["line 2", "`camera.up` [0, 2, 0] is", "parallel"]);
    error("[camera]\nup = [0, 0, 0]", &["line 2", "`camera.up`", "zero"]);
    error("[camera]\nfov = 180", &["line 2", "`camera.fov` must be strictly between 0 and 180"]);
    error("[camera]\nfov = 0", &["`camera.fov`"]);
    error("[camera]\nview_height = -1", &["`camera.view_height` must be > 0"]);
    error("[camera]\nnear = 10\nfar = 5", &["line 3", "`camera.far` (5) must be greater than `camera.near` (10)"]);
    error("[camera]\nnear = 0", &["`camera.near` must be > 0"]);
}

#[test]
fn wrong_types_name_the_key_and_line() {
    error("[camera]\nfov = \"wide\"", &["line 2", "`camera.fov`: expected a number, found the string \"wide\""]);
    error("[camera]\neye = [1, 2]", &["line 2", "`camera.eye`: expected an array of 3 numbers"]);
    error("[camera]\neye = [1, \"x\", 2]", &["`camera.eye.1`: expected a number"]);
    error("[camera]\nfit = 1", &["`camera.fit`: expected true or false"]);
    error("[render]\nshading = 2", &["`render.shading`: expected one of flat, gouraud, phong"]);
    error("camera = 3", &["line 1", "`camera` must be a table"]);
    error("lights = 3", &["`lights`: expected a list of tables [[lights]]"]);
    error("[image]\nwidth = 1979-05-27", &["`image.width`", "found a date"]);
    error("[[objects]]\nshape = \"mesh\"\nfile = 3", &["line 3", "`objects.0.file`: expected a string"]);
}

#[test]
fn material_and_object_limits() {
    error("[materials.m]\nka = 1.5", &["line 2", "`materials.m.ka` must be in 0..=1, got 1.5"]);
    error("[materials.m]\ncolor = [0.5, -0.1, 0]", &["`materials.m.color.1` must be >= 0"]);
    error("[materials.m]\nshininess = -1", &["`materials.m.shininess`"]);
    error("[materials.m]\nspecular = \"cook\"", &["`cook`", "phong, blinn"]);
    error("[[objects]]\nshape = \"sphere\"\nsegments = 2", &["`objects.0.segments` must be in 3..=4096, got 2"]);
    error("[[objects]]\nshape = \"torus\"\nsegments = 5000", &["3..=4096"]);
    error("[[objects]]\nshape = \"teapot\"\nsegments = 0", &["`objects.0.segments` must be in 1..=256, got 0"]);
    error("[[objects]]\nshape = \"sphere\"\nradius = 0", &["`objects.0.radius` must be > 0"]);
    error("[[objects]]\nshape = \"box\"\nsize = [1, 0, 1]", &["`objects.0.size.1` must be > 0"]);
    error("[[objects]]\nshape = \"box\"\nscale = 0", &["`objects.0.scale` must be non-zero"]);
    error("[[objects]]\nshape = \"box\"\nscale = [1, 0, 1]", &["`objects.0.scale.1`"]);
    error("[[objects]]\nshape = \"box\"\ncrease_angle = 190", &["`objects.0.crease_angle` must be in 0..=180"]);
    error("[[objects]]\nshape = \"box\"\nnormals = \"smooth\"", &["`smooth`", "average, area, angle, file, exact, flat"]);
    assert_eq!(object("shape = \"box\"\nscale = [-1, 1, 1]").scale, Vec3::new(-1.0, 1.0, 1.0));
}

// ----------------------------------------------------------------- overrides

const LIT_SCENE: &str = r#"
[camera]
eye = [0, 2, 6]

[[lights]]
type = "ambient"

[[lights]]
type = "point"
position = [5, 8, 5]

[materials.red_plastic]
ks = 0.5

[[objects]]
shape = "sphere"
material = "red_plastic"
"#;

fn overridden(overrides: &[&str]) -> Scene {
    parse_with(LIT_SCENE, overrides).unwrap_or_else(|e| panic!("overrides {overrides:?} failed: {e}"))
}

#[test]
fn override_a_scalar_and_an_enum_given_as_a_bare_word() {
    let scene = overridden(&["camera.fov=30", "render.shading=flat", "materials.red_plastic.ks=0.8"]);
    assert_eq!(scene.camera.fov_y_deg, 30.0);
    assert_eq!(scene.render.shading, Shading::Flat);
    assert_eq!(scene.materials["red_plastic"].ks, 0.8);
    // A quoted string works too, and later overrides win.
    let scene = overridden(&["render.shading=\"gouraud\"", "image.output=srgb", "render.shading=phong"]);
    assert_eq!((scene.render.shading, scene.image.output), (Shading::Phong, OutputEncoding::Srgb));
}

#[test]
fn override_an_array_and_list_items_by_index() {
    let scene = overridden(&["lights.1.intensity=[0.5,0.5,0.5]", "objects.0.position=[1,0,0]"]);
    match &scene.lights[1] {
        Light::Point { intensity, .. } => assert_eq!(*intensity, Vec3::splat(0.5)),
        other => panic!("lights.1 should stay a point light, got {other:?}"),
    }
    assert_eq!(scene.objects[0].position, Vec3::X);
    let scene = overridden(&["objects.0={shape = \"box\", size = [1, 2, 3]}"]);
    assert_eq!(scene.objects[0].shape, Shape::Box { size: Vec3::new(1.0, 2.0, 3.0) });
    let scene = overridden(&["objects.0.file=models/part.stl", "objects.0.shape=mesh"]);
    assert_eq!(scene.objects[0].shape, Shape::Mesh { file: PathBuf::from(BASE).join("models/part.stl") });
}

#[test]
fn override_creates_missing_keys_and_tables() {
    // No fov key and no [image] table in the scene.
    let scene = overridden(&["camera.fov=30", "image.width=640", "image.height=480"]);
    assert_eq!((scene.camera.fov_y_deg, scene.image.width, scene.image.height), (30.0, 640, 480));
    let scene = overridden(&["materials.blue.color=[0,0,1]", "objects.0.material=blue"]);
    assert_eq!(scene.materials["blue"].color, Vec3::Z);
    assert_eq!(scene.objects[0].material.as_deref(), Some("blue"));
    assert!(parse_with("", &["render.cull_backfaces=true"]).unwrap().render.cull_backfaces);
}

#[test]
fn override_past_the_end_or_into_a_non_list_is_an_error() {
    let e = error_with(LIT_SCENE, &["lights.5.intensity=[1,1,1]"], &["--set lights.5.intensity=[1,1,1]", "`lights` has 2 items"]);
    assert!(e.starts_with("scene test.toml, --set lights.5.intensity"), "{e}");
    error_with(LIT_SCENE, &["objects.1=3"], &["--set objects.1=3", "`objects` has 1 item, so there is no item 1"]);
    error_with(LIT_SCENE, &["lights.x.type=point"], &["`lights` is a list", "`x`"]);
    error_with(LIT_SCENE, &["camera.eye.0.x=1"], &["--set camera.eye.0.x=1", "cannot go into `camera.eye.0`"]);
    error_with("[camera]\nfov = 30", &["camera.fov.x=1"], &["cannot go into `camera.fov`: it is the integer 30"]);
    error_with("", &["objects.0.shape=box"], &["--set objects.0.shape=box", "no list `objects`"]);
}

#[test]
fn override_of_an_unknown_key_is_checked_like_the_file() {
    let e = error_with(LIT_SCENE, &["camera.fov=30", "camera.fovv=30"], &[]);
    assert!(e.starts_with("scene test.toml, --set camera.fovv=30: unknown key `fovv` in [camera]"), "{e}");
    error_with(LIT_SCENE, &["objects.0.tube=1"], &["--set objects.0.tube=1", "does not apply to shape `sphere`"]);
    error_with(LIT_SCENE, &["lights.0.position=[1,2,3]"], &["--set lights.0.position", "ambient light"]);
}

#[test]
fn override_with_a_bad_value_is_an_error_naming_it() {
    error_with(LIT_SCENE, &["camera.fov=[1,"], &["--set camera.fov=[1,", "not a valid value"]);
    error_with(LIT_SCENE, &["camera.fov=wide"], &["--set camera.fov=wide", "`camera.fov`: expected a number, found the string \"wide\""]);
    error_with(LIT_SCENE, &["camera.fov=200"], &["--set camera.fov=200", "strictly between 0 and 180"]);
    error_with(LIT_SCENE, &["camera.fov=nan"], &["--set camera.fov=nan", "NaN"]);
    error_with(LIT_SCENE, &["camera.fov"], &["--set camera.fov", "expected PATH=VALUE"]);
    error_with(LIT_SCENE, &["camera.fov="], &["missing value"]);
    error_with(LIT_SCENE, &["camera..fov=3"], &["not a dotted path"]);
    error_with(LIT_SCENE, &["objects.0.material=chrome"], &["--set objects.0.material=chrome", "`chrome` is not defined"]);
    // An override can also repair the file: the fixed value is the one read.
    assert_eq!(parse_with("[camera]\nfov = 200", &["camera.fov=30"]).unwrap().camera.fov_y_deg, 30.0);
}

// --------------------------------------------------------------- demo scene

#[test]
fn demo_scene_parses_and_shows_every_shading() {
    let scene = demo_scene(&[]).unwrap();
    assert_eq!((scene.image.width, scene.image.height, scene.image.samples), (960, 540, 4));
    let ambient = scene.lights.iter().filter(|l| matches!(l, Light::Ambient { .. })).count();
    let point = scene.lights.iter().filter(|l| matches!(l, Light::Point { .. })).count();
    assert_eq!((ambient, point), (1, 2));
    let has = |wanted: fn(&Shape) -> bool| scene.objects.iter().any(|o| wanted(&o.shape));
    assert!(has(|s| matches!(s, Shape::Teapot { .. })) && has(|s| matches!(s, Shape::Cone { .. })));
    assert!(has(|s| matches!(s, Shape::Sphere { .. })) && has(|s| matches!(s, Shape::Torus { .. })));
    assert!(has(|s| matches!(s, Shape::Plane { .. })));
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        let used = scene.objects.iter().any(|o| o.shading.unwrap_or(scene.render.shading) == shading);
        assert!(used, "the demo should show {shading:?} shading");
    }
    let teapot = scene.objects.iter().find(|o| matches!(o.shape, Shape::Teapot { .. })).unwrap();
    assert_eq!(teapot.position.y, 0.0, "the teapot stands on the floor");
    assert_eq!(scene.materials["red_plastic"].color, Vec3::new(0.75, 0.08, 0.06));
}

#[test]
fn demo_scene_takes_overrides() {
    let scene = demo_scene(&["render.shading=flat".into(), "image.width=320".into(), "objects.1.shading=gouraud".into()]).unwrap();
    assert_eq!((scene.render.shading, scene.image.width), (Shading::Flat, 320));
    assert_eq!(scene.objects[1].shading, Some(Shading::Gouraud));
    let e = demo_scene(&["camera.fovv=1".into()]).unwrap_err().to_string();
    assert_eq!(e.lines().count(), 1);
    assert!(e.starts_with("scene demo scene, --set camera.fovv=1: unknown key `fovv` in [camera]"), "{e}");
    assert!(DEMO_SCENE_TOML.contains("shape = \"teapot\""));
}

// -------------------------------------------------------------------- files

#[test]
fn paths_are_resolved_from_the_scene_folder() {
    let folder = fixtures().join("nested");
    let scene = load_scene(&folder.join("paths.toml"), &[]).unwrap();
    let base = std::path::absolute(&folder).unwrap();
    assert_eq!(scene.objects[0].shape, Shape::Mesh { file: base.join("models/part.stl") });
    let Shape::Bezier { file, .. } = &scene.objects[1].shape else { panic!("objects.1 is a bezier") };
    assert_eq!(*file, base.join("../patches/teacup.bpt"));
    assert!(file.is_absolute());
    // From text: relative to base_dir; an absolute file stays as it is.
    let text = "[[objects]]\nshape = \"mesh\"\nfile = \"/models/a.obj\"";
    let scene = parse_scene(text, SceneFormat::Toml, Path::new("/elsewhere"), "t", &[]).unwrap();
    assert_eq!(scene.objects[0].shape, Shape::Mesh { file: PathBuf::from("/models/a.obj") });
}

#[test]
fn the_file_format_comes_from_the_extension() {
    assert_eq!(SceneFormat::from_path(Path::new("a/b.TOML")).unwrap(), SceneFormat::Toml);
    assert_eq!(SceneFormat::from_path(Path::new("b.json")).unwrap(), SceneFormat::Json);
    let e = load_scene(Path::new("scene.yaml"), &[]).unwrap_err().to_string();
    assert!(e.contains("scene.yaml") && e.contains(".toml or .json"), "{e}");
    let missing = fixtures().join("no such scene.toml");
    let e = load_scene(&missing, &[]).unwrap_err().to_string();
    assert!(e.contains("no such scene.toml") && !e.contains('\n'), "{e}");
}

#[test]
fn file_errors_name_the_file() {
    let folder = fixtures();
    let e = load_scene(&folder.join("full.toml"), &["camera.fovv=3".into()]).unwrap_err().to_string();
    assert!(e.contains("full.toml, --set camera.fovv=3: unknown key `fovv`"), "{e}");
}

#[test]
fn the_examples_of_the_reference_parse() {
    let doc_path = repo().join("docs/scene-format.md");
    let whole = std::fs::read_to_string(doc_path).unwrap();
    let doc = &whole[whole.find("## A complete example").unwrap()..];
    let block = |fence: &str| {
        let start = doc.find(fence).unwrap_or_else(|| panic!("no {fence} block")) + fence.len();
        doc[start..].split("\n```").next().unwrap().to_string()
    };
    let scene = parse(&block("```toml\n"));
    assert_eq!((scene.lights.len(), scene.materials.len(), scene.objects.len()), (3, 3, 4));
    assert_eq!(scene.objects[2].shape, Shape::Mesh { file: PathBuf::from(BASE).join("models/part.stl") });
    let json = parse_json(&block("```json\n")).unwrap();
    assert_eq!((json.image, json.camera.fov_y_deg), (scene.image, scene.camera.fov_y_deg));
}

// ---------------------------------------------------------------- sections

const TWO_BOXES: &str = "[[objects]]\nshape = \"box\"\n[[objects]]\nshape = \"box\"\n";

fn section(text: &str) -> SectionPlane {
    parse(&format!("{TWO_BOXES}[[sections]]\n{text}")).sections[0].clone()
}

#[test]
fn a_section_takes_its_defaults_and_a_unit_normal() {
    let s = section("normal = [0, 3, 4]");
    assert_eq!(s.point, Vec3::ZERO);
    assert!((s.normal - Vec3::new(0.0, 0.6, 0.8)).length() < 1e-6, "normal {}", s.normal);
    assert_eq!((&s.objects, s.cap, s.cap_color, s.hatch), (&None, true, None, false));
    assert_eq!((s.hatch_spacing, s.hatch_angle_deg), (0.1, 45.0));
    assert!(s.cuts(0) && s.cuts(1));
    let only = section("normal = [1, 0, 0]\nobjects = [1]");
    assert!(!only.cuts(0) && only.cuts(1));
    let overridden = parse_with(&format!("{TWO_BOXES}[[sections]]\nnormal = [1, 0, 0]"), &["sections.0.cap=false"]).unwrap();
    assert!(!overridden.sections[0].cap);
}

#[test]
fn bad_sections_are_one_line_that_says_where_and_why() {
    let at = |text: &str, parts: &[&str]| error(&format!("{TWO_BOXES}[[sections]]\n{text}"), parts);
    at("point = [0, 0, 0]", &["line 5", "missing key `normal`", "sections.0"]);
    at("normal = [0, 0, 0]", &["line 6", "`sections.0.normal` must be a non-zero direction, got [0, 0, 0]"]);
    at("normal = [nan, 0, 1]", &["line 6", "`sections.0.normal.0` is NaN", "finite"]);
    at("normal = [1, 0, 0]\npoint = [0, \"a\", 0]", &["line 7", "`sections.0.point.1`", "expected a number"]);
    at("normal = [1, 0, 0]\nobjects = [0, 2]", &["line 7", "`sections.0.objects.1` = 2", "no object 2", "2 objects, 0..=1"]);
    at("normal = [1, 0, 0]\nobjects = [-1]", &["line 7", "`sections.0.objects.0` = -1"]);
    at("normal = [1, 0, 0]\nobjects = [\"box\"]", &["line 7", "`sections.0.objects.0`", "an object index"]);
    at("normal = [1, 0, 0]\nobjects = 0", &["line 7", "`sections.0.objects`", "an array of object indices"]);
    at("normal = [1, 0, 0]\nhatch_spacing = 0", &["line 7", "`sections.0.hatch_spacing` must be > 0"]);
    at("normal = [1, 0, 0]\ncap = \"yes\"", &["line 7", "`sections.0.cap`", "true or false"]);
    at("normal = [1, 0, 0]\ncap_color = [1, -1, 0]", &["line 7", "`sections.0.cap_color.1` must be >= 0"]);
    at("normal = [1, 0, 0]\nthickness = 1", &["line 7", "unknown key `thickness`", "sections.0"]);
    error("[[sections]]\nnormal = [1, 0, 0]\nobjects = [0]", &["line 3", "no object 0", "the scene has no objects"]);
}
