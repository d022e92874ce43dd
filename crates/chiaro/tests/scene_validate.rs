//! `Scene::validate` checks a scene built in code by exactly the rules of the
//! parser: for each bad value, the typed scene changed in code fails with the
//! same reason as the scene text given that value, and names the key where
//! the parser names the line or override. `Renderer::new` validates.

mod common;

use chiaro::scene::*;
use chiaro::Error;
use chiaro::Renderer;
use common::{repo, strings, toml_files};
use glam::{Vec2, Vec3};
use std::path::{Path, PathBuf};

const BASE: &str = r#"
[camera]
eye = [0, 2, 8]
target = [0, 0, 0]
near = 1.0
far = 100.0

[[lights]]
type = "ambient"

[[lights]]
type = "directional"
direction = [0, -1, 0]

[[lights]]
type = "point"
position = [2, 5, 2]

[materials.red]
color = [0.8, 0.1, 0.1]

[materials.tex]
texture = { pattern = "grid" }

[[objects]]
shape = "sphere"
material = "red"

[[objects]]
shape = "box"

[[objects]]
shape = "torus"

[[objects]]
shape = "revolution"
profile = [[0, 0], [1, 0.5], [0.5, 1]]

[[sections]]
normal = [0, 0, 1]
"#;

fn parse(overrides: &[&str]) -> chiaro::Result<Scene> {
    parse_scene(BASE, SceneFormat::Toml, Path::new("/b"), "test.toml", &strings(overrides))
}

/// (where, why) of a scene error.
fn parts(e: Error) -> (String, String) {
    match e {
        Error::Scene { where_, why } => (where_, why),
        other => panic!("not a scene error: {other}"),
    }
}

fn shape(scene: &mut Scene, i: usize) -> &mut Shape {
    &mut scene.objects[i].shape
}

fn sphere(s: &mut Scene) -> (&mut f32, &mut u32) {
    match shape(s, 0) {
        Shape::Sphere { radius, segments } => (radius, segments),
        other => panic!("{other:?}"),
    }
}

fn material<'a>(s: &'a mut Scene, name: &str) -> &'a mut Material {
    s.materials.get_mut(name).unwrap()
}

type Mutation = fn(&mut Scene);

/// A bad value: as overrides of the scene text, as a change to the typed
/// scene, and the key both must name.
const CASES: &[(&[&str], Mutation, &str)] = &[
    (&["objects.0.radius=-1"], |s| *sphere(s).0 = -1.0, "objects.0.radius"),
    (&["objects.0.radius=0"], |s| *sphere(s).0 = 0.0, "objects.0.radius"),
    (&["objects.0.segments=2"], |s| *sphere(s).1 = 2, "objects.0.segments"),
    (&["objects.0.segments=5000"], |s| *sphere(s).1 = 5000, "objects.0.segments"),
    (&["objects.0.material=chrome"], |s| s.objects[0].material = Some("chrome".into()), "objects.0.material"),
    (&["objects.1.position=[0, nan, 0]"], |s| s.objects[1].position.y = f32::NAN, "objects.1.position.1"),
    (&["objects.1.rotation=[inf, 0, 0]"], |s| s.objects[1].rotation_deg.x = f32::INFINITY, "objects.1.rotation.0"),
    (&["objects.1.scale=[1, 0, 1]"], |s| s.objects[1].scale.y = 0.0, "objects.1.scale.1"),
    (&["objects.1.size=[1, -1, 1]"], |s| *shape(s, 1) = Shape::Box { size: Vec3::new(1.0, -1.0, 1.0) }, "objects.1.size.1"),
    (&["objects.1.crease_angle=200"], |s| s.objects[1].crease_angle_deg = Some(200.0), "objects.1.crease_angle"),
    (&["objects.2.tube=-0.5"], |s| *shape(s, 2) = Shape::Torus { radius: 1.0, tube: -0.5, segments: 48 }, "objects.2.tube"),
    (&["objects.3.profile=[[1, 0]]"], |s| *shape(s, 3) = Shape::Revolution { profile: vec![Vec2::X], segments: 48 }, "objects.3.profile"),
    (
        &["objects.3.profile=[[0, 0], [-1, 1]]"],
        |s| *shape(s, 3) = Shape::Revolution { profile: vec![Vec2::ZERO, Vec2::new(-1.0, 1.0)], segments: 48 },
        "objects.3.profile.1",
    ),
    (&["sections.0.normal=[0, 0, 0]"], |s| s.sections[0].normal = Vec3::ZERO, "sections.0.normal"),
    (&["sections.0.objects=[0, 7]"], |s| s.sections[0].objects = Some(vec![0, 7]), "sections.0.objects.1"),
    (&["sections.0.hatch_spacing=0"], |s| s.sections[0].hatch_spacing = 0.0, "sections.0.hatch_spacing"),
    (&["image.samples=3"], |s| s.image.samples = 3, "image.samples"),
    (&["image.width=0"], |s| s.image.width = 0, "image.width"),
    (&["image.height=20000"], |s| s.image.height = 20_000, "image.height"),
    (&["image.width=16384", "image.height=16384"], |s| (s.image.width, s.image.height) = (16_384, 16_384), "image.width"),
    (&["image.background=[0, -0.5, 0]"], |s| s.image.background.y = -0.5, "image.background.1"),
    (&["materials.red.opacity=2"], |s| material(s, "red").opacity = 2.0, "materials.red.opacity"),
    (&["materials.red.shininess=-1"], |s| material(s, "red").shininess = -1.0, "materials.red.shininess"),
    (&["materials.red.ka=1.5"], |s| material(s, "red").ka = 1.5, "materials.red.ka"),
    (&["materials.red.uv_scale=[0, 1]"], |s| material(s, "red").mapping.scale.x = 0.0, "materials.red.uv_scale.0"),
    (&["materials.red.anisotropy=17"], |s| material(s, "red").mapping.anisotropy = 17, "materials.red.anisotropy"),
    (&["materials.red.alpha_cutoff=-0.1"], |s| material(s, "red").alpha_cutoff = Some(-0.1), "materials.red.alpha_cutoff"),
    (
        &["materials.tex.texture={ pattern = \"grid\", line_width = 1.5 }"],
        |s| {
            let Some(TextureSpec::Pattern(p)) = &mut material(s, "tex").texture else { panic!() };
            p.line_width = 1.5;
        },
        "materials.tex.texture.line_width",
    ),
    (&["camera.fov=180"], |s| s.camera.fov_y_deg = 180.0, "camera.fov"),
    (&["camera.view_height=-1"], |s| s.camera.view_height = -1.0, "camera.view_height"),
    (&["camera.far=0.5"], |s| s.camera.far = Some(0.5), "camera.far"),
    (&["camera.target=[0, 2, 8]"], |s| s.camera.target = s.camera.eye, "camera.target"),
    (&["camera.up=[0, -1, -4]"], |s| s.camera.up = Vec3::new(0.0, -1.0, -4.0), "camera.up"),
    (&["lights.0.intensity=[-1, 0, 0]"], |s| s.lights[0] = Light::ambient(Vec3::new(-1.0, 0.0, 0.0)), "lights.0.intensity.0"),
    (&["lights.1.direction=[0, 0, 0]"], |s| s.lights[1] = Light::directional(Vec3::ZERO, Vec3::ONE), "lights.1.direction"),
    (
        &["lights.1.angle=50"],
        |s| {
            s.lights[1] = Light::Directional {
                direction: Vec3::NEG_Y,
                intensity: Vec3::ONE,
                diffuse: None,
                specular: None,
                shadows: false,
                angle_deg: 50.0,
            }
        },
        "lights.1.angle",
    ),
    (
        &["lights.2.radius=-0.5"],
        |s| {
            s.lights[2] = Light::Point {
                position: Vec3::new(2.0, 5.0, 2.0),
                intensity: Vec3::ONE,
                diffuse: None,
                specular: None,
                shadows: false,
                radius: -0.5,
            }
        },
        "lights.2.radius",
    ),
    (&["shadows.resolution=8"], |s| s.shadows.resolution = 8, "shadows.resolution"),
    (&["shadows.softness=20"], |s| s.shadows.softness = 20.0, "shadows.softness"),
    (&["shadows.samples=0"], |s| s.shadows.samples = 0, "shadows.samples"),
    (&["render.edge_width=0.1"], |s| s.render.lines.width = 0.1, "render.edge_width"),
    (&["render.xray_opacity=1.5"], |s| s.render.xray_opacity = 1.5, "render.xray_opacity"),
    (&["render.edge_angle=-1"], |s| s.render.lines.angle_deg = -1.0, "render.edge_angle"),
];

#[test]
fn validate_gives_the_parsers_reason_for_every_bad_value() {
    let base = parse(&[]).expect("the base scene parses");
    base.validate().expect("the base scene validates");
    assert!(CASES.len() >= 25);
    for (overrides, mutate, key) in CASES {
        let (parsed_where, parsed_why) = parts(parse(overrides).expect_err(key));
        let mut scene = base.clone();
        mutate(&mut scene);
        let (where_, why) = parts(scene.validate().expect_err(key));
        assert_eq!(why, parsed_why, "{key}");
        assert!(parsed_where.starts_with("test.toml, --set "), "{parsed_where}");
        assert_eq!(where_, format!("test.toml, {key}"));
        assert!(!why.contains('\n'));
    }
}

#[test]
fn a_bad_value_in_the_file_points_at_its_line_and_in_memory_at_its_key() {
    let text = "[[objects]]\nshape = \"sphere\"\n\nradius = -2\n";
    let e = parse_scene(text, SceneFormat::Toml, Path::new("/b"), "s.toml", &[]).unwrap_err();
    assert_eq!(e.to_string(), "scene s.toml line 4: `objects.0.radius` must be > 0, got -2");
    let mut scene = Scene::new();
    scene.objects.push(Object::new(Shape::sphere(-2.0)));
    assert_eq!(scene.validate().unwrap_err().to_string(), "scene objects.0.radius: `objects.0.radius` must be > 0, got -2");
}

#[test]
fn the_renderer_validates_a_scene_built_in_code() {
    let mut scene = Scene::new();
    scene.objects.push(Object::new(Shape::sphere(1.0)));
    scene.lights.push(Light::point(Vec3::new(0.0, 0.0, 0.0), Vec3::ONE));
    scene.image.samples = 3;
    let expected = scene.validate().unwrap_err().to_string();
    assert_eq!(Renderer::new(&scene).err().map(|e| e.to_string()), Some(expected));
    scene.image.samples = 4;
    assert!(Renderer::new(&scene).is_ok());
}

#[test]
fn every_example_and_test_scene_validates() {
    let files: Vec<PathBuf> = ["examples", "tests/scenes"].iter().flat_map(|d| toml_files(&repo().join(d))).collect();
    assert!(files.len() >= 40);
    for path in files {
        let scene = load_scene(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
        scene.validate().unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
    demo_scene(&[]).unwrap().validate().unwrap();
}
