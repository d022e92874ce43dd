//! Benchmarks of the pipeline, per stage and end to end (criterion).
//!
//! - `load/*`: scene parse + geometry build (`Renderer::new`): the built-in
//!   teapot, the Newell patch file, an STL part, a sphere of 100k triangles.
//! - `frame/*`: whole frames: the demo scene; the 100k sphere on a floor at
//!   1024 × 1024 with 1 and 4 samples, for flat, Gouraud and Phong; the
//!   same with a 1M-triangle sphere at 1 sample (10 criterion samples).
//!
//! Before each frame benchmark, one line gives the median time of each stage
//! over a few frames, from the pipeline's own `FrameStats`, so a change can
//! be traced to a stage (the raster and shade times are CPU time summed over
//! threads; the others are wall time).
//!
//!   cargo bench -p chiaro --bench pipeline
//!   cargo bench -p chiaro --bench pipeline -- --quick          (a fast look)
//!   cargo bench -p chiaro --bench pipeline -- frame/sphere-100k  (one group)

use chiaro::scene::{demo_scene, parse_scene, Scene, SceneFormat};
use chiaro::{FrameStats, Renderer};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::path::{Path, PathBuf};

/// A sphere of s segments has s² − 2s triangles: 100,488 for s = 318,
/// 1,002,000 for s = 1002.
const SEGMENTS_100K: u32 = 318;
const SEGMENTS_1M: u32 = 1002;
/// The frame size of the sphere benchmarks.
const FRAME_PX: u32 = 1024;
const SHADINGS: [&str; 3] = ["flat", "gouraud", "phong"];
/// Frames whose stage times are reported before the criterion groups.
const REPORT_FRAMES: usize = 7;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn parse(toml: &str, base_dir: &Path, overrides: &[String]) -> Scene {
    parse_scene(toml, SceneFormat::Toml, base_dir, "bench scene", overrides).expect("bench scene parses")
}

/// A sphere of `segments` on a floor, filling most of a square image, lit
/// by an ambient and two point lights.
fn sphere_scene_toml(segments: u32, shading: &str, samples: u32) -> String {
    format!(
        r#"
[image]
width = {FRAME_PX}
height = {FRAME_PX}
samples = {samples}
[camera]
eye = [0.0, 2.2, 4.2]
target = [0.0, 0.9, 0.0]
fov = 40.0
[render]
shading = "{shading}"
[[lights]]
type = "ambient"
intensity = [0.15, 0.15, 0.15]
[[lights]]
type = "point"
position = [-4.0, 6.0, 5.0]
intensity = [0.85, 0.85, 0.85]
[[lights]]
type = "point"
position = [5.0, 3.0, 2.0]
intensity = [0.3, 0.3, 0.35]
[materials.red]
color = [0.75, 0.1, 0.08]
ks = 0.6
shininess = 50.0
[[objects]]
shape = "plane"
size = [8.0, 8.0]
[[objects]]
shape = "sphere"
radius = 1.0
segments = {segments}
material = "red"
position = [0.0, 1.0, 0.0]
"#
    )
}

const TEAPOT_BUILTIN: &str = r#"
[[lights]]
type = "point"
position = [5.0, 8.0, 5.0]
[[objects]]
shape = "teapot"
segments = 12
"#;

const TEAPOT_NEWELL_FILE: &str = r#"
[[lights]]
type = "point"
position = [5.0, 8.0, 5.0]
[[objects]]
shape = "bezier"
file = "tests/data/teapot/teapot"
segments = 12
rotation = [-90.0, 0.0, 0.0]
"#;

const CAD_PART: &str = r#"
[[lights]]
type = "point"
position = [5.0, 8.0, 5.0]
[[objects]]
shape = "mesh"
file = "tests/data/models/cad/trimesh_parts/featuretype.STL"
crease_angle = 40.0
"#;

fn bench_load(c: &mut Criterion) {
    let root = repo_root();
    let sphere = sphere_scene_toml(SEGMENTS_100K, "phong", 1);
    let cases: [(&str, &str); 4] = [
        ("teapot-builtin", TEAPOT_BUILTIN),
        ("teapot-newell-file", TEAPOT_NEWELL_FILE),
        ("cad-part-stl", CAD_PART),
        ("sphere-100k", &sphere),
    ];
    let mut group = c.benchmark_group("load");
    for (name, toml) in cases {
        group.bench_function(name, |b| {
            b.iter(|| {
                let scene = parse(black_box(toml), &root, &[]);
                Renderer::new(&scene).expect("scene loads")
            })
        });
    }
    group.finish();
}

/// The median of each stage over `REPORT_FRAMES` frames, on one line.
fn report_stages(name: &str, renderer: &Renderer) {
    let stats: Vec<FrameStats> = (0..REPORT_FRAMES).map(|_| renderer.render().expect("renders").1).collect();
    let median = |f: fn(&FrameStats) -> f64| {
        let mut v: Vec<f64> = stats.iter().map(f).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    println!(
        "stages {name}: total {:.2} ms = vertex {:.2} + setup/bin {:.2} + tiles {:.2} (CPU: raster {:.2}, shade {:.2}); {} triangles, {} set up",
        median(|s| s.total_ms),
        median(|s| s.vertex_ms),
        median(|s| s.setup_ms),
        median(|s| s.tiles_ms),
        median(|s| s.raster_cpu_ms),
        median(|s| s.shade_cpu_ms),
        stats[0].triangles,
        stats[0].triangles_setup,
    );
}

fn bench_frame_demo(c: &mut Criterion) {
    let renderer = Renderer::new(&demo_scene(&[]).expect("demo parses")).expect("demo loads");
    report_stages("frame/demo", &renderer);
    c.bench_function("frame/demo", |b| b.iter(|| renderer.render().expect("renders")));
}

fn bench_frame_sphere_100k(c: &mut Criterion) {
    let mut group = c.benchmark_group("frame/sphere-100k");
    for shading in SHADINGS {
        for samples in [1, 4] {
            let scene = parse(&sphere_scene_toml(SEGMENTS_100K, shading, samples), Path::new("."), &[]);
            let renderer = Renderer::new(&scene).expect("scene loads");
            let id = format!("{shading}/{samples}spp");
            report_stages(&format!("frame/sphere-100k/{id}"), &renderer);
            group.bench_function(id, |b| b.iter(|| renderer.render().expect("renders")));
        }
    }
    group.finish();
}

fn bench_frame_sphere_1m(c: &mut Criterion) {
    let mut group = c.benchmark_group("frame/sphere-1m");
    group.sample_size(10);
    for shading in SHADINGS {
        let scene = parse(&sphere_scene_toml(SEGMENTS_1M, shading, 1), Path::new("."), &[]);
        let renderer = Renderer::new(&scene).expect("scene loads");
        let id = format!("{shading}/1spp");
        report_stages(&format!("frame/sphere-1m/{id}"), &renderer);
        group.bench_function(id, |b| b.iter(|| renderer.render().expect("renders")));
    }
    group.finish();
}

criterion_group!(load, bench_load);
criterion_group!(frames, bench_frame_demo, bench_frame_sphere_100k, bench_frame_sphere_1m);
criterion_main!(load, frames);
