//! What each live change costs on the demo scene: the median, over 20
//! frames, of making the change and rendering the frame after it, beside a
//! frame with no change and a renderer built afresh.
//!
//!   cargo run --release -p chiaro --example live_costs

use chiaro::scene::{demo_scene, EdgeModes, Light, Scene, SectionPlane, Shading};
use chiaro::Renderer;
use glam::Vec3;
use std::time::Instant;

const FRAMES: usize = 20;

/// The median time in ms of `FRAMES` runs of `f(k)` (k counts the runs),
/// and of the change alone (the part of `f` before its `mark()`).
fn median_ms(mut f: impl FnMut(usize, &mut dyn FnMut())) -> (f64, f64) {
    let (mut total, mut change): (Vec<f64>, Vec<f64>) = (0..FRAMES)
        .map(|k| {
            let start = Instant::now();
            let mut changed = start;
            f(k, &mut || changed = Instant::now());
            let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
            (ms(start.elapsed()), ms(changed - start))
        })
        .unzip();
    total.sort_by(f64::total_cmp);
    change.sort_by(f64::total_cmp);
    (total[FRAMES / 2], change[FRAMES / 2])
}

/// One of two values, alternating, so that every run is a change.
fn pick<T: Clone>(k: usize, a: &T, b: &T) -> T {
    if k.is_multiple_of(2) {
        a.clone()
    } else {
        b.clone()
    }
}

fn main() {
    let scene: Scene = demo_scene(&[]).expect("demo parses");
    let mut r = Renderer::new(&scene).expect("demo loads");
    let frame = |r: &Renderer| r.render().expect("renders");
    frame(&r);
    let mut rows: Vec<(&str, (f64, f64))> = Vec::new();
    rows.push((
        "fresh Renderer::new + frame",
        median_ms(|_, mark| {
            let fresh = Renderer::new(&scene).expect("loads");
            mark();
            frame(&fresh);
        }),
    ));
    rows.push((
        "frame, no change",
        median_ms(|_, mark| {
            mark();
            mark();
            frame(&r);
        }),
    ));
    let eyes = (scene.camera.clone(), {
        let mut c = scene.camera.clone();
        c.eye = Vec3::new(-2.0, 3.0, 8.0);
        c
    });
    rows.push((
        "camera",
        median_ms(|k, mark| {
            r.set_camera(&pick(k, &eyes.0, &eyes.1)).unwrap();
            mark();
            frame(&r);
        }),
    ));
    let mut moved = scene.lights.clone();
    if let Light::Point { position, .. } = &mut moved[1] {
        *position += Vec3::new(1.0, 0.0, 0.0)
    }
    rows.push((
        "move the shadowing light",
        median_ms(|k, mark| {
            r.set_lights(&pick(k, &scene.lights, &moved)).expect("valid lights");
            mark();
            frame(&r);
        }),
    ));
    let mut dimmed = scene.lights.clone();
    if let Light::Point { intensity, .. } = &mut dimmed[1] {
        *intensity *= 0.5
    }
    rows.push((
        "light intensity",
        median_ms(|k, mark| {
            r.set_lights(&pick(k, &scene.lights, &dimmed)).expect("valid lights");
            mark();
            frame(&r);
        }),
    ));
    let plastic = scene.materials["red_plastic"].clone();
    let blue = chiaro::scene::Material { color: Vec3::new(0.1, 0.3, 0.9), ks: 0.2, ..plastic.clone() };
    rows.push((
        "material colour, ks",
        median_ms(|k, mark| {
            r.set_material("red_plastic", &pick(k, &plastic, &blue)).unwrap();
            mark();
            frame(&r);
        }),
    ));
    let floor = scene.materials["floor"].clone();
    let mut finer = floor.clone();
    finer.mapping.scale *= 2.0;
    rows.push((
        "material texture mapping",
        median_ms(|k, mark| {
            r.set_material("floor", &pick(k, &floor, &finer)).unwrap();
            mark();
            frame(&r);
        }),
    ));
    rows.push((
        "shading of the teapot",
        median_ms(|k, mark| {
            r.set_object_shading(1, pick(k, &Shading::Gouraud, &Shading::Phong)).unwrap();
            mark();
            frame(&r);
        }),
    ));
    rows.push((
        "visibility of the teapot",
        median_ms(|k, mark| {
            r.set_object_visible(1, k % 2 == 1).unwrap();
            mark();
            frame(&r);
        }),
    ));
    let o = &scene.objects[2];
    rows.push((
        "transform of the sphere",
        median_ms(|k, mark| {
            r.set_object_transform(2, o.position + Vec3::X * (k % 2) as f32 * 0.3, o.rotation_deg, o.scale).unwrap();
            mark();
            frame(&r);
        }),
    ));
    let mut edged = scene.render.lines;
    edged.edges = EdgeModes::FEATURE;
    rows.push((
        "feature edges on/off",
        median_ms(|k, mark| {
            r.set_lines(pick(k, &edged, &scene.render.lines)).expect("valid lines");
            mark();
            frame(&r);
        }),
    ));
    let plane = |z: f32| SectionPlane {
        point: Vec3::new(0.0, 0.0, z),
        normal: Vec3::Z,
        objects: None,
        cap: true,
        cap_color: None,
        hatch: false,
        hatch_spacing: 0.1,
        hatch_angle_deg: 45.0,
    };
    rows.push((
        "section plane moved",
        median_ms(|k, mark| {
            r.set_sections(&[plane(0.1 * (k % 2) as f32)]).unwrap();
            mark();
            frame(&r);
        }),
    ));
    r.set_sections(&[]).unwrap();
    let mut xray = scene.render.clone();
    xray.xray = true;
    rows.push((
        "render settings (x-ray)",
        median_ms(|k, mark| {
            r.set_render_settings(&pick(k, &xray, &scene.render)).unwrap();
            mark();
            frame(&r);
        }),
    ));
    let mut softer = scene.shadows;
    softer.softness = 3.0;
    rows.push((
        "shadow settings (softness)",
        median_ms(|k, mark| {
            r.set_shadow_settings(pick(k, &softer, &scene.shadows)).expect("valid settings");
            mark();
            frame(&r);
        }),
    ));
    let mut other = scene.clone();
    other.camera.eye = Vec3::new(-2.0, 3.0, 8.0);
    other.materials.get_mut("gold").unwrap().color = Vec3::splat(0.6);
    rows.push((
        "update(&Scene): camera + material",
        median_ms(|k, mark| {
            r.update(&pick(k, &scene, &other)).unwrap();
            mark();
            frame(&r);
        }),
    ));
    println!(
        "demo scene, {}x{}, {} samples, {} threads; median ms of {FRAMES}:",
        scene.image.width,
        scene.image.height,
        scene.image.samples,
        r.threads()
    );
    println!("  {:<36} {:>8} {:>8}", "change", "change", "+ frame");
    for (what, (total, change)) in rows {
        println!("  {what:<36} {change:8.1} {total:8.1}");
    }
}
