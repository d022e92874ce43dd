//! Benchmarks of the shadow-ray module `chiaro::ray` (criterion).
//!
//! - `build/*`: `Occluders::build` for the 100k-triangle sphere on its
//!   floor, and for a million random triangles (10 criterion samples).
//! - `shadow/*`: shadow-ray throughput (elements = rays) on that sphere over
//!   the floor: segments from a grid of floor points and from the lit half
//!   of the sphere to a point light, rays toward a directional light; on one
//!   thread, and the floor rays on all threads (`-par`).
//!
//! Before the groups, one line per ray set gives its share of blocked rays.
//!
//!   cargo bench -p chiaro --bench ray
//!   cargo bench -p chiaro --bench ray -- shadow/   (one group)

use chiaro::geometry::primitives::sphere;
use chiaro::ray::{offset_origin, Occluders};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use glam::Vec3;
use rayon::prelude::*;
use std::hint::black_box;

/// A sphere of s segments has s² − 2s triangles: 100,488 for s = 318.
const SEGMENTS_100K: u32 = 318;
/// Floor points per side of the grid.
const GRID: usize = 512;
const LIGHT: Vec3 = Vec3::new(-4.0, 6.0, 5.0);
const SUN: Vec3 = Vec3::new(0.4, 1.0, -0.3);

/// The unit sphere resting on the floor y = 0 (an 8 × 8 square).
fn sphere_on_floor() -> Vec<[Vec3; 3]> {
    let mesh = sphere(1.0, SEGMENTS_100K).remove(0);
    let lift = Vec3::Y;
    let mut tris: Vec<[Vec3; 3]> = mesh.triangles.iter().map(|t| t.map(|i| mesh.positions[i as usize] + lift)).collect();
    let [a, b, c, d] = [(-4.0, -4.0), (4.0, -4.0), (4.0, 4.0), (-4.0, 4.0)].map(|(x, z)| Vec3::new(x, 0.0, z));
    tris.extend([[a, b, c], [a, c, d]]);
    tris
}

/// Shadow-ray origins: a grid over the floor, and the sphere's vertices
/// that face the light; each offset off its surface.
fn origins() -> (Vec<Vec3>, Vec<Vec3>) {
    let floor = (0..GRID * GRID)
        .map(|k| {
            let (i, j) = ((k % GRID) as f32, (k / GRID) as f32);
            let p = Vec3::new(-4.0 + 8.0 * (i + 0.5) / GRID as f32, 0.0, -4.0 + 8.0 * (j + 0.5) / GRID as f32);
            offset_origin(p, Vec3::Y)
        })
        .collect();
    let mesh = sphere(1.0, SEGMENTS_100K).remove(0);
    let lit = mesh.positions.iter().filter(|p| p.dot(LIGHT - Vec3::Y - **p) > 0.0).map(|&p| offset_origin(p + Vec3::Y, p)).collect();
    (floor, lit)
}

fn random_tris(n: usize) -> Vec<[Vec3; 3]> {
    let mut s = 0x2545_f491_4f6c_dd1du64;
    let mut r = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 40) as f32 / (1u64 << 24) as f32
    };
    let mut v = move |scale: f32| Vec3::new(r(), r(), r()) * scale;
    (0..n)
        .map(|_| {
            let c = v(100.0);
            [c, c + v(2.0) - Vec3::ONE, c + v(2.0) - Vec3::ONE]
        })
        .collect()
}

fn opaque(tris: Vec<[Vec3; 3]>) -> Occluders {
    let n = tris.len();
    Occluders::build(tris, vec![0.0; n])
}

fn bench_build(c: &mut Criterion) {
    let scene = sphere_on_floor();
    let random = random_tris(1_000_000);
    let mut group = c.benchmark_group("build");
    group.sample_size(10);
    group.bench_function("sphere-100k", |b| b.iter(|| opaque(black_box(scene.clone()))));
    group.bench_function("random-1m", |b| b.iter(|| opaque(black_box(random.clone()))));
    group.finish();
}

fn bench_shadow(c: &mut Criterion) {
    let occluders = opaque(sphere_on_floor());
    let (floor, lit) = origins();
    let blocked = |rays: &[Vec3], f: &dyn Fn(Vec3) -> f32| rays.iter().filter(|&&o| f(o) == 0.0).count();
    let to_light = |o: Vec3| occluders.transmittance(o, LIGHT);
    let to_sun = |o: Vec3| occluders.transmittance_dir(o, SUN);
    for (name, rays, f) in
        [("floor", &floor, &to_light as &dyn Fn(Vec3) -> f32), ("sphere", &lit, &to_light), ("floor-sun", &floor, &to_sun)]
    {
        println!("shadow/{name}: {} rays, {} blocked", rays.len(), blocked(rays, f));
    }
    let mut group = c.benchmark_group("shadow");
    let sum = |rays: &[Vec3], f: &dyn Fn(Vec3) -> f32| rays.iter().map(|&o| f(black_box(o))).sum::<f32>();
    group.throughput(Throughput::Elements(floor.len() as u64));
    group.bench_function("floor-point-light", |b| b.iter(|| sum(&floor, &to_light)));
    group.bench_function("floor-directional", |b| b.iter(|| sum(&floor, &to_sun)));
    group.bench_function("floor-point-light-par", |b| {
        b.iter(|| floor.par_iter().map(|&o| occluders.transmittance(black_box(o), LIGHT)).sum::<f32>())
    });
    group.throughput(Throughput::Elements(lit.len() as u64));
    group.bench_function("sphere-point-light", |b| b.iter(|| sum(&lit, &to_light)));
    group.finish();
}

criterion_group!(benches, bench_build, bench_shadow);
criterion_main!(benches);
