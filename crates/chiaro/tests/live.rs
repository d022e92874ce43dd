//! Live updates: every change between two frames of one renderer gives the
//! very image (bit for bit) that a renderer built afresh from the equally
//! changed scene gives, and redoes only what it invalidates: shadow maps
//! (counted in `FrameStats`), the rays' BVH, geometry (the draws' meshes
//! stay the same allocations).

mod common;

use chiaro::scene::{EdgeModes, Light, LineStyle, Scene, SectionPlane, Shading, ShadowMethod, Shape, Transparency};
use chiaro::Renderer;
use chiaro::{FrameStats, RgbImage};
// What a renderer built afresh from a scene shows.
use common::render_scene as fresh;
use glam::Vec3;
use std::sync::Arc;

/// The demo scene, small, with `overrides`.
fn demo(overrides: &[&str]) -> Scene {
    common::demo(&[&["image.width=192", "image.height=108", "shadows.resolution=512"][..], overrides].concat())
}

fn frame(r: &Renderer) -> (RgbImage, FrameStats) {
    r.render().expect("renders")
}

/// `r` after a change shows what a fresh renderer of `scene` shows, and not
/// what it showed before (`before`); the frame's stats.
fn assert_as_fresh(r: &Renderer, scene: &Scene, before: &RgbImage, what: &str) -> FrameStats {
    let (image, stats) = frame(r);
    assert!(image != *before, "{what}: the change shows");
    assert!(image == fresh(scene), "{what}: the changed renderer differs from a fresh one");
    stats
}

fn meshes(r: &Renderer) -> Vec<usize> {
    (0..r.scene().objects.len()).filter_map(|i| r.drawn(i)).map(|d| d.mesh as *const _ as usize).collect()
}

#[test]
fn camera_moves_keep_every_shadow_map_and_the_bvh() {
    let sun = Light::Directional {
        direction: Vec3::new(-1.0, -0.6, -0.6),
        intensity: Vec3::splat(0.3),
        diffuse: None,
        specular: None,
        shadows: true,
        angle_deg: 0.0,
    };
    for method in ["map", "ray"] {
        let mut scene = demo(&[&format!("shadows.method=\"{method}\"")]);
        scene.lights.push(sun.clone());
        let mut r = Renderer::new(&scene).expect("loads");
        let (before, first) = frame(&r);
        if method == "map" {
            assert_eq!(first.shadow_maps_rendered, 2, "the point light's and the sun's map");
        } else {
            assert!(first.bvh_built, "the first frame builds the BVH");
        }
        let (again, second) = frame(&r);
        assert!(again == before && second.shadow_maps_rendered == 0 && !second.bvh_built, "{method}: a second frame reuses everything");
        scene.camera.eye = Vec3::new(-3.0, 4.0, 7.0);
        r.set_camera(&scene.camera).expect("camera");
        let stats = assert_as_fresh(&r, &scene, &before, &format!("{method}: camera"));
        assert_eq!((stats.shadow_maps_rendered, stats.bvh_built), (0, false), "{method}: a camera move rebuilds no shadow");
    }
}

/// A change to the lights: what it is, how it is made, the maps it renders.
type LightChange = (&'static str, fn(&mut Vec<Light>), usize);
/// A change to the scene: what it is, how it is made.
type SceneChange = (&'static str, fn(&mut Scene));

#[test]
fn moving_a_light_renders_only_its_map() {
    let mut scene = demo(&["lights.2.shadows=true"]);
    let mut r = Renderer::new(&scene).expect("loads");
    let (mut before, first) = frame(&r);
    assert_eq!(first.shadow_maps_rendered, 2);
    let changes: [LightChange; 4] = [
        (
            "move the fill light",
            |l| {
                if let Light::Point { position, .. } = &mut l[2] {
                    *position += Vec3::new(-1.0, 1.0, 0.5)
                }
            },
            1,
        ),
        (
            "dim the key light",
            |l| {
                if let Light::Point { intensity, .. } = &mut l[1] {
                    *intensity *= 0.5
                }
            },
            0,
        ),
        (
            "fill light's shadows off",
            |l| {
                if let Light::Point { shadows, .. } = &mut l[2] {
                    *shadows = false
                }
            },
            0,
        ),
        (
            "add a shadowing light",
            |l| {
                l.push(Light::Point {
                    position: Vec3::new(0.0, 5.0, 5.0),
                    intensity: Vec3::splat(0.3),
                    diffuse: None,
                    specular: None,
                    shadows: true,
                    radius: 0.0,
                })
            },
            1,
        ),
    ];
    for (what, change, maps) in changes {
        change(&mut scene.lights);
        r.set_lights(&scene.lights).expect("valid lights");
        let stats = assert_as_fresh(&r, &scene, &before, what);
        assert_eq!(stats.shadow_maps_rendered, maps, "{what}: maps rendered");
        before = frame(&r).0;
    }
    scene.lights.remove(3);
    r.set_lights(&scene.lights).expect("valid lights");
    assert_eq!(assert_as_fresh(&r, &scene, &before, "remove a light").shadow_maps_rendered, 0);
}

#[test]
fn a_material_change_keeps_the_geometry_and_the_textures() {
    let mut scene = demo(&[]);
    let mut r = Renderer::new(&scene).expect("loads");
    let (before, _) = frame(&r);
    let (geometry, checker) = (meshes(&r), r.drawn(0).and_then(|d| d.texture(0)).cloned().expect("a checker"));
    let plastic = scene.materials.get_mut("red_plastic").expect("in the demo");
    (plastic.color, plastic.ks, plastic.shininess, plastic.kd) = (Vec3::new(0.1, 0.5, 0.9), 0.1, 8.0, 0.5);
    r.set_material("red_plastic", &scene.materials["red_plastic"]).expect("material");
    let stats = assert_as_fresh(&r, &scene, &before, "teapot's material");
    assert_eq!(stats.shadow_maps_rendered, 0, "an opaque material's colour casts the same shadow");
    let before = frame(&r).0;
    let floor = scene.materials.get_mut("floor").expect("in the demo");
    floor.ks = 0.5;
    r.set_material("floor", &scene.materials["floor"]).expect("material");
    assert_as_fresh(&r, &scene, &before, "floor's ks");
    let kept = r.drawn(0).and_then(|d| d.texture(0)).cloned().expect("a checker");
    assert!(Arc::ptr_eq(&checker, &kept), "the floor's texture is reused");
    assert_eq!(meshes(&r), geometry, "no mesh was made again");
    let glass = scene.materials.get_mut("glass").expect("in the demo");
    glass.opacity = 0.9;
    let before = frame(&r).0;
    r.set_material("glass", &scene.materials["glass"]).expect("material");
    let stats = assert_as_fresh(&r, &scene, &before, "glass opacity");
    assert!(stats.shadow_maps_rendered == 1, "a caster's opacity changes its shadow");
    assert_eq!(meshes(&r), geometry, "no mesh was made again");
}

#[test]
fn shading_changes_redo_only_that_draw() {
    let mut scene = demo(&[]);
    let mut r = Renderer::new(&scene).expect("loads");
    let mut before = frame(&r).0;
    for (i, shading) in [(1, Shading::Gouraud), (2, Shading::Phong), (3, Shading::Flat), (1, Shading::Phong)] {
        let untouched: Vec<usize> = meshes(&r).into_iter().enumerate().filter(|&(j, _)| j != i).map(|(_, m)| m).collect();
        scene.objects[i].shading = Some(shading);
        r.set_object_shading(i, shading).expect("shading");
        let what = format!("objects.{i} {shading:?}");
        assert_as_fresh(&r, &scene, &before, &what);
        let now: Vec<usize> = meshes(&r).into_iter().enumerate().filter(|&(j, _)| j != i).map(|(_, m)| m).collect();
        assert_eq!(now, untouched, "{what}: the other draws are kept");
        before = frame(&r).0;
    }
}

#[test]
fn a_hidden_object_is_not_drawn_casts_no_shadow_and_is_not_fitted() {
    for fit in ["false", "true"] {
        let scene = demo(&[&format!("camera.fit={fit}")]);
        let mut r = Renderer::new(&scene).expect("loads");
        let before = frame(&r).0;
        r.set_object_visible(1, false).expect("hide");
        assert!(!r.is_visible(1));
        let mut without = scene.clone();
        without.objects.remove(1);
        let stats = assert_as_fresh(&r, &without, &before, &format!("fit = {fit}: teapot hidden"));
        assert_eq!(stats.shadow_maps_rendered, 1, "the teapot's shadow is gone");
        let hidden = frame(&r).0;
        r.set_object_visible(1, true).expect("show");
        assert_as_fresh(&r, &scene, &hidden, &format!("fit = {fit}: teapot shown again"));
    }
}

#[test]
fn a_transform_moves_only_the_matrices_and_the_shadows() {
    let mut scene = demo(&[]);
    let mut r = Renderer::new(&scene).expect("loads");
    let (before, geometry) = (frame(&r).0, meshes(&r));
    let (position, rotation, scale) = (Vec3::new(-1.0, 0.9, 0.5), Vec3::new(10.0, 30.0, 0.0), Vec3::new(1.2, 0.8, 1.0));
    let o = &mut scene.objects[2];
    (o.position, o.rotation_deg, o.scale) = (position, rotation, scale);
    r.set_object_transform(2, position, rotation, scale).expect("transform");
    let stats = assert_as_fresh(&r, &scene, &before, "sphere moved");
    assert_eq!(stats.shadow_maps_rendered, 1, "the casters moved");
    assert_eq!(meshes(&r), geometry, "the meshes are kept");
    assert!(r.set_object_transform(9, position, rotation, scale).is_err(), "no such object");
    assert!(r.set_object_transform(2, position, rotation, Vec3::ZERO).is_err(), "a zero scale");
}

#[test]
fn edges_and_line_styles_change_without_reloading() {
    let mut scene = demo(&[]);
    let mut r = Renderer::new(&scene).expect("loads");
    let geometry = meshes(&r);
    let mut before = frame(&r).0;
    scene.render.lines.edges = EdgeModes::FEATURE.union(EdgeModes::SILHOUETTE);
    r.set_lines(scene.render.lines).expect("valid lines");
    assert_as_fresh(&r, &scene, &before, "feature and silhouette edges");
    before = frame(&r).0;
    scene.objects[1].edges = Some(EdgeModes::ALL);
    r.set_object_edges(1, Some(EdgeModes::ALL)).expect("edges");
    assert_as_fresh(&r, &scene, &before, "every edge of the teapot");
    before = frame(&r).0;
    (scene.render.lines.style, scene.render.lines.width, scene.render.lines.color) = (LineStyle::HiddenLine, 2.0, Vec3::new(0.8, 0.1, 0.1));
    r.set_lines(scene.render.lines).expect("valid lines");
    assert_as_fresh(&r, &scene, &before, "hidden-line view");
    before = frame(&r).0;
    scene.render.lines = demo(&[]).render.lines;
    r.set_lines(scene.render.lines).expect("valid lines");
    assert_as_fresh(&r, &scene, &before, "edges off again");
    assert_eq!(meshes(&r), geometry, "the meshes are kept");
}

#[test]
fn section_planes_are_cut_again_from_the_kept_meshes() {
    let mut scene = demo(&[]);
    let mut r = Renderer::new(&scene).expect("loads");
    let original = frame(&r).0;
    let plane = SectionPlane {
        point: Vec3::new(0.0, 0.0, 0.0),
        normal: Vec3::new(0.0, 0.0, 1.0),
        objects: Some(vec![1, 2, 4]),
        cap: true,
        cap_color: Some(Vec3::new(0.9, 0.7, 0.1)),
        hatch: true,
        hatch_spacing: 0.1,
        hatch_angle_deg: 45.0,
    };
    scene.sections = vec![plane.clone()];
    r.set_sections(&scene.sections).expect("sections");
    assert_as_fresh(&r, &scene, &original, "a capped section");
    let untouched = meshes(&r)[3];
    let before = frame(&r).0;
    scene.sections[0].point = Vec3::new(0.0, 0.0, -0.3);
    scene.sections[0].normal = Vec3::new(0.6, 0.0, 0.8);
    r.set_sections(&scene.sections).expect("sections");
    assert_as_fresh(&r, &scene, &before, "the plane moved");
    assert_eq!(meshes(&r)[3], untouched, "an object the plane does not cut is not cut again");
    let before = frame(&r).0;
    scene.sections.clear();
    r.set_sections(&scene.sections).expect("sections");
    assert_as_fresh(&r, &scene, &before, "no section");
    assert!(frame(&r).0 == original, "as before the cut");
}

#[test]
fn render_and_shadow_settings_change_between_frames() {
    let mut scene = demo(&[]);
    let mut r = Renderer::new(&scene).expect("loads");
    let geometry = meshes(&r);
    let mut before = frame(&r).0;
    let changes: [SceneChange; 7] = [
        ("x-ray", |s| s.render.xray = true),
        ("screen door", |s| s.render.transparency = Transparency::ScreenDoor),
        ("no specular term", |s| s.render.terms.specular = false),
        ("Gouraud by default", |s| s.render.shading = Shading::Gouraud),
        ("cull back faces", |s| s.render.cull_backfaces = true),
        ("softer maps", |s| s.shadows.softness = 4.0),
        ("ray-traced shadows", |s| s.shadows.method = ShadowMethod::Ray),
    ];
    for (what, change) in changes {
        change(&mut scene);
        r.set_render_settings(&scene.render).expect("render settings");
        r.set_shadow_settings(scene.shadows).expect("valid settings");
        if what == "cull back faces" {
            // Culling hides nothing in this closed-solid scene: equal, as it should be.
            assert!(frame(&r).0 == fresh(&scene), "{what}");
            continue;
        }
        assert_as_fresh(&r, &scene, &before, what);
        before = frame(&r).0;
    }
    assert_eq!(meshes(&r).len(), geometry.len());
}

#[test]
fn update_applies_only_what_differs() {
    let scene = demo(&[]);
    let mut r = Renderer::new(&scene).expect("loads");
    let before = frame(&r).0;
    let geometry = meshes(&r);
    let mut next = scene.clone();
    next.camera.eye = Vec3::new(1.5, 2.5, 7.0);
    next.materials.get_mut("gold").expect("in the demo").color = Vec3::new(0.6, 0.6, 0.65);
    next.objects[4].position.x -= 0.3;
    next.objects[3].shading = Some(Shading::Phong);
    r.update(&next).expect("update");
    assert_as_fresh(&r, &next, &before, "camera, material, transform, shading");
    assert_eq!(meshes(&r)[..3], geometry[..3], "untouched objects keep their meshes");
    let before = frame(&r).0;
    let mut reshaped = next.clone();
    if let Shape::Sphere { segments, .. } = &mut reshaped.objects[2].shape {
        *segments = 24;
    }
    r.update(&reshaped).expect("update");
    assert_as_fresh(&r, &reshaped, &before, "a sphere of more segments");
    assert_eq!(meshes(&r)[1], geometry[1], "the teapot is not built again");
    assert_ne!(meshes(&r)[2], geometry[2], "the sphere is built again");
    let before = frame(&r).0;
    let mut more = reshaped.clone();
    more.objects.push(more.objects[2].clone());
    more.objects[6].position = Vec3::new(1.0, 0.75, 2.5);
    r.update(&more).expect("update");
    assert_as_fresh(&r, &more, &before, "an object added");
    let stats = frame(&r).1;
    assert_eq!(stats.shadow_maps_rendered, 0, "a second frame after the update reuses its map");
}

/// A live change is checked by the parser's own rules (`Scene::validate`):
/// a bad value fails with the same one-line reason, and the renderer keeps
/// showing what it showed.
#[test]
fn bad_live_changes_are_refused_with_the_parsers_reasons_and_change_nothing() {
    let scene = demo(&[]);
    let mut r = Renderer::new(&scene).expect("loads");
    let (before, _) = frame(&r);
    let mut lights = scene.lights.clone();
    lights.push(Light::point(Vec3::new(f32::NAN, 1.0, 0.0), Vec3::ONE));
    let mut bad_shadows = scene.shadows;
    bad_shadows.resolution = 3;
    let mut bad_lines = scene.render.lines;
    bad_lines.width = 100.0;
    let mut bad_camera = scene.camera.clone();
    bad_camera.fov_y_deg = 180.0;
    let errors = [
        r.set_lights(&lights).expect_err("a NaN position"),
        r.set_shadow_settings(bad_shadows).expect_err("3 texels"),
        r.set_lines(bad_lines).expect_err("100 px lines"),
        r.set_camera(&bad_camera).expect_err("fov 180"),
        r.set_object_transform(1, Vec3::ZERO, Vec3::ZERO, Vec3::new(1.0, 0.0, 1.0)).expect_err("a zero scale"),
    ];
    for (e, (key, mutate)) in errors.iter().zip([
        ("lights.3.position", Box::new(|s: &mut Scene| s.lights = lights.clone()) as Box<dyn Fn(&mut Scene)>),
        ("shadows.resolution", Box::new(|s: &mut Scene| s.shadows = bad_shadows)),
        ("render.edge_width", Box::new(|s: &mut Scene| s.render.lines = bad_lines)),
        ("camera.fov", Box::new(|s: &mut Scene| s.camera = bad_camera.clone())),
        ("objects.1.scale", Box::new(|s: &mut Scene| s.objects[1].scale = Vec3::new(1.0, 0.0, 1.0))),
    ]) {
        let mut changed = scene.clone();
        mutate(&mut changed);
        let expected = changed.validate().expect_err("validate refuses it too").to_string();
        assert_eq!(e.to_string(), expected, "the setter and validate disagree");
        assert!(expected.contains(key), "{expected} names {key}");
    }
    assert!(frame(&r).0 == before, "the refused changes left the picture as it was");
}
