//! `Scene::to_toml`: every scene of the repository, the demo and a scene with
//! every key set away from its default parse back from the written text to an
//! equal `Scene`; and the constructors give the parser's own defaults.

mod common;

use chiaro::scene::*;
use common::repo;
use glam::{Vec2, Vec3};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Every scene file (TOML or JSON) under `dir`, in subfolders too.
fn scene_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for path in entries.filter_map(|e| e.ok().map(|e| e.path())) {
        if path.is_dir() {
            scene_files(&path, out);
        } else if path.extension().is_some_and(|x| x == "toml" || x == "json") {
            out.push(path);
        }
    }
}

/// Writes `scene` and parses it back with `base` as the scene folder.
fn reparse(text: &str, base: &Path, origin: &str) -> Scene {
    parse_scene(text, SceneFormat::Toml, base, origin, &[]).unwrap_or_else(|e| panic!("written scene does not parse: {e}\n{text}"))
}

fn assert_round_trip(scene: &Scene, base: &Path) {
    let absolute = scene.to_toml();
    assert_eq!(&reparse(&absolute, Path::new("/elsewhere"), &scene.origin), scene, "{absolute}");
    let relative = scene.to_toml_relative_to(base);
    assert_eq!(&reparse(&relative, base, &scene.origin), scene, "{relative}");
}

#[test]
fn every_scene_file_round_trips() {
    let mut files = Vec::new();
    for dir in ["examples", "tests/scenes", "tests/golden"] {
        scene_files(&repo().join(dir), &mut files);
    }
    assert!(files.len() >= 40, "found only {} scene files", files.len());
    for path in &files {
        let scene = load_scene(path, &[]).unwrap_or_else(|e| panic!("{e}"));
        assert_round_trip(&scene, path.parent().unwrap());
    }
}

#[test]
fn the_demo_scene_round_trips() {
    assert_round_trip(&demo_scene(&[]).unwrap(), Path::new("."));
}

#[test]
fn relative_paths_are_written_relative_and_others_absolute() {
    let base = Path::new("/scenes/a");
    let mut scene = Scene::new();
    scene.objects.push(Object::new(Shape::Mesh { file: PathBuf::from("/scenes/a/models/part.stl") }));
    scene.objects.push(Object::new(Shape::Mesh { file: PathBuf::from("/models/b.obj") }));
    let text = scene.to_toml_relative_to(base);
    assert!(text.contains("file = \"models/part.stl\""), "{text}");
    assert!(text.contains("file = \"/models/b.obj\""), "{text}");
    assert_eq!(reparse(&text, base, ""), scene);
}

#[test]
fn sections_are_written_in_the_usual_order() {
    let scene = every_key_set();
    let text = scene.to_toml();
    let order = ["[image]", "[camera]", "[render]", "[shadows]", "[[lights]]", "[materials.", "[[objects]]", "[[sections]]"];
    let at: Vec<usize> = order.iter().map(|s| text.find(s).unwrap_or_else(|| panic!("no {s} in\n{text}"))).collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "{text}");
    // Short numbers stay short: 0.1 is written as 0.1, not as its f64 expansion.
    assert!(text.contains("hatch_spacing = 0.3\n"), "{text}");
}

/// Every key of every section away from its default, and every shape.
fn every_key_set() -> Scene {
    let file = |name: &str| PathBuf::from("/data").join(name);
    let image = ImageSettings { width: 320, height: 200, background: Vec3::new(0.1, 0.2, 0.3), samples: 8, output: OutputEncoding::Srgb };
    let camera = CameraSettings {
        eye: Vec3::new(1.5, -2.25, 7.0),
        target: Vec3::new(0.1, 0.2, 0.3),
        up: Vec3::new(0.0, 0.0, 1.0),
        projection: Projection::Orthographic,
        fov_y_deg: 22.5,
        view_height: 4.75,
        near: Some(0.01),
        far: Some(1e4),
        fit: true,
    };
    let render = RenderSettings {
        shading: Shading::Gouraud,
        cull_backfaces: true,
        transparency: Transparency::ScreenDoor,
        xray: true,
        xray_opacity: 0.45,
        lines: LineSettings {
            style: LineStyle::HiddenLine,
            edges: EdgeModes::FEATURE.union(EdgeModes::BOUNDARY),
            color: Vec3::new(0.2, 0.0, 0.1),
            width: 2.5,
            angle_deg: 12.0,
            hidden: HiddenEdges::Dashed,
        },
        terms: TermSet { ambient: false, diffuse: true, specular: true },
    };
    let shadows = ShadowSettings { method: ShadowMethod::Ray, resolution: 512, softness: 2.5, samples: 4 };
    let lights = vec![
        Light::ambient(Vec3::new(0.1, 0.11, 0.12)),
        Light::point(Vec3::new(1.0, 5.0, 2.0), Vec3::splat(0.7)).with_split(Vec3::new(0.9, 0.4, 0.1), Vec3::new(0.2, 0.3, 1.5)),
        Light::Point {
            position: Vec3::new(1.0, 5.0, 2.0),
            intensity: Vec3::splat(0.7),
            diffuse: None,
            specular: None,
            shadows: true,
            radius: 0.2,
        },
        Light::Directional {
            direction: Vec3::new(-1.0, -2.0, 0.5),
            intensity: Vec3::ONE,
            diffuse: None,
            specular: Some(Vec3::ZERO),
            shadows: true,
            angle_deg: 0.27,
        },
    ];
    let pattern =
        Pattern { kind: PatternKind::Grid, scale: 3.0, colors: [Vec3::new(0.9, 0.8, 0.7), Vec3::new(0.01, 0.02, 0.03)], line_width: 0.125 };
    let textured = Material {
        color: Vec3::new(0.3, 0.6, 0.9),
        ka: 0.15,
        kd: 0.55,
        ks: 0.95,
        shininess: 77.0,
        specular_color: Vec3::new(1.0, 0.9, 0.5),
        specular: SpecularModel::Blinn,
        specular_weight: SpecularWeight::Fresnel,
        opacity: 0.6,
        texture: Some(TextureSpec::File(file("wood.png"))),
        mapping: TextureMapping {
            projection: UvProjection::Cylindrical,
            scale: Vec2::new(2.0, -3.0),
            offset: Vec2::new(0.25, 0.5),
            rotation_deg: 30.0,
            wrap: TextureWrap::Mirror,
            filter: TextureFilter::Bilinear,
            anisotropy: 4,
        },
        alpha_cutoff: Some(0.5),
        bump: Some(file("bump.png")),
        bump_strength: -2.0,
        normal_map: Some(file("normal.png")),
    };
    let patterned = Material { texture: Some(TextureSpec::Pattern(pattern)), ..Material::DEFAULT };
    let materials = BTreeMap::from([("textured".to_string(), textured), ("odd name.x".to_string(), patterned)]);
    let profile = vec![Vec2::new(0.0, 0.0), Vec2::new(0.5, 0.1), Vec2::new(0.3, 1.0)];
    let arrays = MeshArrays::new(
        vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z, Vec3::new(0.1, 0.2, 0.3)],
        vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3], [4, 1, 2]],
        vec![Vec3::NEG_Y, Vec3::X, Vec3::Y, Vec3::Z, Vec3::new(1.0, 1.0, 1.0)],
        vec![Vec2::ZERO, Vec2::X, Vec2::Y, Vec2::ONE, Vec2::splat(0.5)],
        vec![Vec3::X, Vec3::Y, Vec3::Z, Vec3::ONE, Vec3::splat(0.3)],
    )
    .unwrap();
    let shapes = [
        Shape::Sphere { radius: 0.5, segments: 7 },
        Shape::Cylinder { radius: 0.4, height: 1.5, segments: 16, caps: false },
        Shape::Cone { radius: 0.3, height: 1.1, segments: 12, cap: false },
        Shape::Torus { radius: 2.0, tube: 0.5, segments: 64 },
        Shape::Box { size: Vec3::new(1.0, 2.0, 3.0) },
        Shape::Plane { size: Vec2::new(10.0, 20.0) },
        Shape::Teapot { segments: 6 },
        Shape::Bezier { file: file("teacup.bpt"), segments: 4 },
        Shape::Revolution { profile, segments: 20 },
        Shape::Mesh { file: file("part.stl") },
        Shape::arrays(arrays),
    ];
    let objects = shapes
        .into_iter()
        .enumerate()
        .map(|(i, shape)| Object {
            material: Some(if i % 2 == 0 { "textured" } else { "odd name.x" }.to_string()),
            shading: Some(Shading::Flat),
            position: Vec3::new(i as f32, -0.1, 0.7),
            rotation_deg: Vec3::new(10.0, 20.0, -30.0),
            scale: Vec3::new(1.0, -2.0, 0.001),
            normals: NormalMode::Angle,
            crease_angle_deg: Some(40.0),
            casts_shadows: false,
            receives_shadows: false,
            edges: Some(EdgeModes::SILHOUETTE.union(EdgeModes::ALL)),
            ..Object::new(shape)
        })
        .collect();
    let sections = vec![SectionPlane {
        point: Vec3::new(0.5, 0.25, -1.0),
        normal: Vec3::new(0.0, 0.0, 1.0),
        objects: Some(vec![0, 4]),
        cap: false,
        cap_color: Some(Vec3::new(0.85, 0.55, 0.2)),
        hatch: true,
        hatch_spacing: 0.3,
        hatch_angle_deg: -15.0,
    }];
    Scene { origin: "every key".into(), image, camera, render, shadows, lights, materials, objects, sections }
}

#[test]
fn a_scene_with_every_key_set_round_trips() {
    let scene = every_key_set();
    scene.validate().unwrap();
    // Every field differs from its default, so a key the writer forgot fails here.
    let d = Scene::new();
    assert_ne!(scene.image, d.image);
    assert_ne!(scene.camera, d.camera);
    assert_ne!(scene.render, d.render);
    assert_round_trip(&scene, Path::new("/data"));
}

#[test]
fn floats_round_trip_exactly() {
    let awkward = [0.1f32, 1.0 / 3.0, 16_777_216.0, 1e-30, 3.4e38, f32::MIN_POSITIVE, 1e-45, -0.0, 123_456.79];
    for x in awkward {
        let mut scene = Scene::new();
        scene.materials.insert("m".into(), Material { bump_strength: x, ..Material::DEFAULT });
        let back = reparse(&scene.to_toml(), Path::new("."), "");
        assert_eq!(back.materials["m"].bump_strength.to_bits(), x.to_bits(), "{x:e}");
    }
}

// ------------------------------------------------------------ constructors

fn parse(text: &str) -> Scene {
    parse_scene(text, SceneFormat::Toml, Path::new("/b"), "", &[]).unwrap()
}

#[test]
fn constructors_give_the_parsers_defaults() {
    assert_eq!(Scene::new(), parse(""));
    assert_eq!(Scene::default(), Scene::new());
    let object = parse("[[objects]]\nshape = \"box\"").objects.remove(0);
    assert_eq!(object, Object::new(Shape::cuboid(Vec3::ONE)));
    let sphere = parse("[[objects]]\nshape = \"sphere\"\nradius = 2").objects.remove(0);
    assert_eq!(sphere, Object::new(Shape::sphere(2.0)));
    let plane = parse("[[objects]]\nshape = \"plane\"").objects.remove(0);
    assert_eq!(plane.shape, Shape::plane(Vec2::ONE));
    let lights = parse(
        "[[lights]]\ntype = \"ambient\"\n[[lights]]\ntype = \"point\"\nposition = [1, 2, 3]\n\
         [[lights]]\ntype = \"directional\"\ndirection = [0, -1, 0]\nshadows = true",
    )
    .lights;
    assert_eq!(
        lights,
        [
            Light::ambient(DEFAULT_AMBIENT_INTENSITY),
            Light::point(Vec3::new(1.0, 2.0, 3.0), DEFAULT_LIGHT_INTENSITY),
            Light::directional(Vec3::NEG_Y, DEFAULT_LIGHT_INTENSITY).with_shadows(),
        ]
    );
    let plane = parse("[[objects]]\nshape = \"box\"\n[[sections]]\nnormal = [0, 0, 1]").sections.remove(0);
    assert_eq!(plane, SectionPlane::new(Vec3::ZERO, Vec3::Z));
    let m = parse("[materials.m]\ntexture = { pattern = \"stripes\" }").materials.remove("m").unwrap();
    assert_eq!(m.texture, Some(TextureSpec::Pattern(Pattern::new(PatternKind::Stripes))));
}
