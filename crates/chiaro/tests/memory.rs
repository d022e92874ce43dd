//! Bounded memory: a frame that would pass the memory limit is refused
//! before it allocates, saying what took the memory; the count a frame
//! reports (`FrameStats::memory_bytes`) bounds what the process really
//! took; and one renderer drawing 10,000 frames, with the camera, a
//! shadow-casting light and a material changing as it goes, keeps its
//! resident memory flat. The last two read the process's own counters
//! (Linux), so this file holds one test, which runs them in turn.

mod common;

use chiaro::scene::{Light, Scene};
use chiaro::Renderer;
use common::{one_line_error, scene};
use glam::Vec3;

const KIB: u64 = 1024;
const MIB: u64 = 1024 * KIB;
const GIB: u64 = 1024 * MIB;

/// A sphere of `segments` on a floor lit by `lights` (TOML tables) at
/// `image`, with shadow maps of `resolution` texels.
fn lit_scene(lights: &str, image: &str, resolution: u32, segments: u32) -> Scene {
    scene(
        &format!(
            "[image]\n{image}\n[shadows]\nresolution = {resolution}\n{lights}\n\
             [[objects]]\nshape = \"sphere\"\nradius = 1\nsegments = {segments}\n\
             [[objects]]\nshape = \"plane\"\nsize = [8, 8]\nposition = [0, -1, 0]\n"
        ),
        &[],
    )
}

/// `n` shadow-casting lights of `kind`, spread over the sky.
fn many_lights(n: usize, kind: &str) -> String {
    (0..n)
        .map(|i| {
            let (a, b, c) = ((i % 10) as f32 - 4.5, (i / 10 % 10) as f32 - 4.5, (i / 100) as f32 * 0.1);
            match kind {
                "point" => format!(
                    "[[lights]]\ntype = \"point\"\nposition = [{a}, {}, {b}]\nintensity = [0.01, 0.01, 0.01]\nshadows = true\n",
                    4.0 + c
                ),
                _ => format!(
                    "[[lights]]\ntype = \"directional\"\ndirection = [{}, -1, {}]\nintensity = [0.01, 0.01, 0.01]\nshadows = true\n",
                    a / 10.0 + c,
                    b / 10.0
                ),
            }
        })
        .collect()
}

/// The refusal of `scene` under `limit` bytes: the renderer's error text.
fn refusal(scene: &Scene, limit: u64) -> String {
    let mut r = Renderer::new(scene).expect("the scene builds");
    r.set_memory_limit(Some(limit));
    one_line_error(r.render(), &["the frame needs more memory than its limit"])
}

/// The process's resident memory now and at its peak (VmRSS, VmHWM), in bytes.
fn resident() -> (u64, u64) {
    let status = std::fs::read_to_string("/proc/self/status").expect("Linux /proc");
    let field = |name: &str| -> u64 {
        let line = status.lines().find(|l| l.starts_with(name)).expect("field present");
        line.split_whitespace().nth(1).and_then(|v| v.parse().ok()).map(|kib: u64| kib * KIB).expect("a number of kB")
    };
    (field("VmRSS:"), field("VmHWM:"))
}

fn refusals_say_what_took_the_memory() {
    // 100 directional maps of 8192² would take 25 GiB: refused at once, nothing rendered.
    let e = refusal(&lit_scene(&many_lights(100, "directional"), "width = 32\nheight = 24", 8192, 48), 4 * GIB);
    assert!(e.contains("limit of 4.0 GiB") && e.contains("shadow maps of 100 lights") && e.contains("shadows.resolution"), "{e}");
    // 1000 point lights' cube maps, counted face by face before any is rendered.
    let e = refusal(&lit_scene(&many_lights(1000, "point"), "width = 32\nheight = 24", 256, 48), 8 * MIB);
    assert!(e.contains("shadow maps of 1000 lights") && e.contains("(geometry "), "{e}");
    // A big image and its passes.
    let e = refusal(&lit_scene("", "width = 8192\nheight = 8192", 256, 48), 64 * MIB);
    assert!(e.contains("a 8192×8192 image") && e.contains("smaller image"), "{e}");
    // The meshes themselves.
    let e = refusal(&scene("[[objects]]\nshape = \"sphere\"\nsegments = 2048\n", &[]), MIB);
    assert!(e.contains("the meshes of") && e.contains("coarser meshes"), "{e}");
    // Under a limit that holds them all, the same 1000 lights render.
    let mut r = Renderer::new(&lit_scene(&many_lights(1000, "point"), "width = 32\nheight = 24", 64, 48)).unwrap();
    r.set_memory_limit(Some(GIB));
    let (_, stats) = r.render().unwrap();
    assert_eq!(stats.shadow_maps_rendered, 1000);
    assert!(stats.memory_bytes > MIB && stats.memory_bytes < GIB, "{}", stats.memory_bytes);
}

/// 10,000 frames: orbiting, the shadow-casting light moving every 10th
/// (its map rendered again), the material changing every 100th.
fn ten_thousand_frames_keep_memory_flat() {
    let mut sc = lit_scene(
        "[[lights]]\ntype = \"point\"\nposition = [2, 4, 3]\nshadows = true\n[[lights]]\ntype = \"ambient\"\n",
        "width = 32\nheight = 24\nsamples = 4",
        128,
        48,
    );
    sc.objects[0].material = Some("m".into());
    sc.materials
        .insert("m".into(), sc.materials.values().next().cloned().unwrap_or_else(|| scene("[materials.m]\n", &[]).materials["m"].clone()));
    let mut r = Renderer::new(&sc).unwrap();
    let mut camera = sc.camera.clone();
    let mut lights = sc.lights.clone();
    let mut material = sc.materials["m"].clone();
    let mut after_warm_up = 0;
    for frame in 0..10_000u32 {
        let a = frame as f32 * 0.01;
        camera.eye = Vec3::new(6.0 * a.cos(), 2.0, 6.0 * a.sin());
        r.set_camera(&camera).unwrap();
        if frame % 10 == 0 {
            if let Light::Point { position, .. } = &mut lights[0] {
                position.x = 2.0 + (frame as f32 * 0.1).sin();
            }
            r.set_lights(&lights).unwrap();
        }
        if frame % 100 == 0 {
            material.ks = (frame % 1000) as f32 / 1000.0;
            r.set_material("m", &material).unwrap();
        }
        r.render().unwrap();
        if frame == 999 {
            after_warm_up = resident().0;
        }
    }
    let growth = resident().0.saturating_sub(after_warm_up);
    eprintln!("resident memory after 1,000 frames {} KiB, growth over the next 9,000: {} KiB", after_warm_up / KIB, growth / KIB);
    assert!(growth < 2 * MIB, "resident memory grew by {} KiB over 9,000 frames", growth / KIB);
}

/// What a frame reports it holds bounds the process's peak while it
/// renders (less what the process held before the meshes were built).
fn the_count_bounds_the_peak() {
    let sc = lit_scene(
        "[[lights]]\ntype = \"point\"\nposition = [2, 4, 3]\nshadows = true\n[[lights]]\ntype = \"directional\"\ndirection = [-1, -2, -1]\nshadows = true\n",
        "width = 1920\nheight = 1080\nsamples = 4",
        2048,
        1024,
    );
    let before_build = resident().0;
    let r = Renderer::new(&sc).unwrap();
    // The peak from here on (Linux: "5" resets VmHWM to VmRSS).
    std::fs::write("/proc/self/clear_refs", "5").expect("peak reset");
    let (built, _) = resident();
    let (_, stats) = r.render().unwrap();
    let (_, peak) = resident();
    // The meshes are counted too: what the process held before they were built is not.
    let took = peak.saturating_sub(before_build);
    eprintln!("the meshes took {} MiB", built.saturating_sub(before_build) / MIB);
    eprintln!("counted {} MiB, the process took {} MiB more at its peak", stats.memory_bytes / MIB, took / MIB);
    assert!(took <= stats.memory_bytes + 16 * MIB, "took {} MiB, counted {} MiB", took / MIB, stats.memory_bytes / MIB);
    assert!(stats.memory_bytes <= 3 * took, "counted {} MiB, far above the {} MiB taken", stats.memory_bytes / MIB, took / MIB);
}

#[test]
fn memory_is_bounded_counted_and_flat() {
    refusals_say_what_took_the_memory();
    ten_thousand_frames_keep_memory_flat();
    the_count_bounds_the_peak();
}
