//! Ray casting for shadows (`chiaro::ray`): the BVH against brute force,
//! watertightness on a closed mesh, segment end points, transparency,
//! self-intersection at large coordinates, the terminator fix, light
//! samples, and build determinism. Inputs are seeded, so runs repeat.

mod common;

use chiaro::geometry::primitives::sphere;
use chiaro::geometry::TriMesh;
use chiaro::ray::{light_cone_samples, light_disk_samples, offset_origin, terminator_point, Occluders};
use common::mesh::corners;
use common::pool;
use glam::{Affine3A, Quat, Vec3};

/// SplitMix64: a seeded stream of uniform numbers.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }

    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }

    fn vec(&mut self, lo: f32, hi: f32) -> Vec3 {
        Vec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }

    /// A uniform unit vector.
    fn direction(&mut self) -> Vec3 {
        loop {
            let v = self.vec(-1.0, 1.0);
            if v.length_squared() > 1e-4 && v.length_squared() <= 1.0 {
                return v.normalize();
            }
        }
    }

    /// Barycentrics (b0, b1, b2), uniform over the triangle.
    fn barycentric(&mut self) -> Vec3 {
        let (mut u, mut v) = (self.unit(), self.unit());
        if u + v > 1.0 {
            (u, v) = (1.0 - u, 1.0 - v);
        }
        Vec3::new(1.0 - u - v, u, v)
    }
}

/// A quad of two triangles in the plane `axis` = `at`, spanning [−s, s] on
/// the other two axes.
fn quad(axis: usize, at: f32, s: f32) -> Vec<[Vec3; 3]> {
    let point = |u: f32, v: f32| {
        let mut p = [0.0; 3];
        p[axis] = at;
        p[(axis + 1) % 3] = u;
        p[(axis + 2) % 3] = v;
        Vec3::from(p)
    };
    let [a, b, c, d] = [point(-s, -s), point(s, -s), point(s, s), point(-s, s)];
    vec![[a, b, c], [a, c, d]]
}

fn opaque(tris: Vec<[Vec3; 3]>) -> Occluders {
    let n = tris.len();
    Occluders::build(tris, vec![0.0; n])
}

#[test]
fn bvh_agrees_exactly_with_brute_force_on_random_segments() {
    let mut rng = Rng(1);
    let mut tris = Vec::new();
    let mut transmittance = Vec::new();
    for _ in 0..3000 {
        let c = rng.vec(0.0, 10.0);
        let size = if rng.unit() < 0.1 { 4.0 } else { 0.7 };
        tris.push([c, c + rng.vec(-size, size), c + rng.vec(-size, size)]);
        // Powers of two: every product is exact, whatever the order.
        transmittance.push([0.0, 0.5, 0.25][(rng.next() % 3) as usize]);
    }
    let bvh = Occluders::build(tris.clone(), transmittance.clone());
    // Brute force: one single-triangle set per triangle, through the same test.
    let singles: Vec<Occluders> = tris.iter().zip(&transmittance).map(|(&t, &k)| Occluders::build(vec![t], vec![k])).collect();
    let (mut blocked, mut partial) = (0, 0);
    for i in 0..10_000 {
        let (from, to) = (rng.vec(-1.0, 11.0), rng.vec(-1.0, 11.0));
        let expected: f32 = singles.iter().map(|o| o.transmittance(from, to)).product();
        assert_eq!(bvh.transmittance(from, to), expected, "segment {i}: {from} → {to}");
        blocked += (expected == 0.0) as u32;
        partial += (expected > 0.0 && expected < 1.0) as u32;
        if i % 5 == 0 {
            let dir = to - from;
            let expected: f32 = singles.iter().map(|o| o.transmittance_dir(from, dir)).product();
            assert_eq!(bvh.transmittance_dir(from, dir), expected, "ray {i}: {from} toward {dir}");
        }
    }
    assert!(blocked > 1000 && partial > 1000, "the segments test both cases: {blocked} blocked, {partial} partial");
}

/// A closed sphere moved off the origin, so its coordinates are not round.
fn closed_sphere() -> TriMesh {
    let mut mesh = sphere(1.3, 48).remove(0);
    let place = Affine3A::from_scale_rotation_translation(
        Vec3::splat(1.7),
        Quat::from_euler(glam::EulerRot::XYZ, 0.3, 1.1, -0.4),
        Vec3::new(3.7, -1.2, 5.1),
    );
    for p in &mut mesh.positions {
        *p = place.transform_point3(*p);
    }
    mesh
}

#[test]
fn no_ray_escapes_a_closed_sphere_through_its_vertices_or_edges() {
    let mesh = closed_sphere();
    let centre = Vec3::new(3.7, -1.2, 5.1);
    let occluders = opaque((0..mesh.triangles.len()).map(|t| corners(&mesh, t)).collect());
    let mut rng = Rng(2);
    let mut rays = 0;
    for t in 0..mesh.triangles.len() {
        let v = corners(&mesh, t);
        let s = rng.unit();
        let targets = [v[0], v[1], v[2], v[0].lerp(v[1], 0.5), v[1].lerp(v[2], s), v[2].lerp(v[0], 1.0 - s)];
        for target in targets {
            let from = if rng.unit() < 0.25 { centre } else { centre + rng.direction() * rng.range(0.0, 2.0) };
            let to = from + (target - from) * 100.0;
            assert_eq!(occluders.transmittance(from, to), 0.0, "segment {from} → {to} through {target}");
            assert_eq!(occluders.transmittance_dir(from, target - from), 0.0, "ray {from} through {target}");
            rays += 2;
        }
    }
    assert!(rays >= 10_000, "{rays} rays");
}

#[test]
fn a_segment_ending_on_a_plane_is_not_blocked_by_it() {
    let mut rng = Rng(3);
    for (axis, at) in [(0, 1.37f32), (1, -0.61), (2, 0.0), (2, 12.9)] {
        let plane = opaque(quad(axis, at, 100.0));
        for _ in 0..1000 {
            let mut to = rng.vec(-50.0, 50.0);
            to[axis] = at;
            let mut from = to + rng.direction() * rng.range(0.1, 20.0);
            if (from[axis] - at).abs() < 1e-3 {
                from[axis] += 1.0;
            }
            assert_eq!(plane.transmittance(from, to), 1.0, "ends on plane {axis} = {at}: {from} → {to}");
            assert_eq!(plane.transmittance(to, from), 1.0, "starts on plane {axis} = {at}: {to} → {from}");
            let past = to + (to - from) * 0.01;
            assert_eq!(plane.transmittance(from, past), 0.0, "crosses plane {axis} = {at}: {from} → {past}");
        }
    }
}

#[test]
fn a_plane_beyond_the_light_does_not_block() {
    let light = Vec3::new(0.3, 0.2, 3.0);
    let beyond = opaque(quad(2, 4.0, 10.0));
    let between = opaque(quad(2, 2.0, 10.0));
    assert_eq!(beyond.transmittance(Vec3::ZERO, light), 1.0);
    assert_eq!(between.transmittance(Vec3::ZERO, light), 0.0);
    assert_eq!(beyond.transmittance_dir(Vec3::ZERO, light), 0.0, "a direction goes on past the light");
}

#[test]
fn transparent_planes_multiply_and_opaque_ones_stop_the_light() {
    let mut tris = quad(2, 1.0, 10.0);
    tris.extend(quad(2, 2.0, 10.0));
    let k = vec![0.5, 0.5, 0.25, 0.25];
    let two = Occluders::build(tris.clone(), k.clone());
    let (low, high) = (Vec3::new(0.3, 0.2, 0.0), Vec3::new(-0.1, 0.6, 3.0));
    assert_eq!(two.transmittance(low, high), 0.125);
    assert_eq!(two.transmittance(high, low), 0.125);
    assert_eq!(two.transmittance_dir(low, Vec3::Z), 0.125);
    assert_eq!(two.transmittance(low, Vec3::new(0.3, 0.2, 1.5)), 0.5);

    tris.extend(quad(2, 2.5, 10.0));
    let three = Occluders::build(tris, [k, vec![0.0, 0.0]].concat());
    assert_eq!(three.transmittance(low, high), 0.0);
    assert_eq!(three.transmittance(low, Vec3::new(0.3, 0.2, 2.4)), 0.125);
}

#[test]
fn an_empty_or_degenerate_scene_lets_all_light_through() {
    let empty = Occluders::build(Vec::new(), Vec::new());
    assert!(empty.is_empty());
    assert_eq!(empty.len(), 0);
    assert_eq!(empty.transmittance(Vec3::ZERO, Vec3::ONE), 1.0);
    assert_eq!(empty.transmittance_dir(Vec3::ZERO, Vec3::ONE), 1.0);
    let collinear = [Vec3::ZERO, Vec3::new(1.0, 1.0, 0.0), Vec3::new(2.0, 2.0, 0.0)];
    let clear = [Vec3::new(-5.0, -5.0, 1.0), Vec3::new(5.0, -5.0, 1.0), Vec3::new(0.0, 5.0, 1.0)];
    let degenerate = Occluders::build(vec![collinear, [Vec3::ONE; 3], clear], vec![0.0, 0.0, 1.0]);
    assert!(degenerate.is_empty());
    assert_eq!(degenerate.transmittance(Vec3::new(1.0, 1.0, -1.0), Vec3::new(1.0, 1.0, 2.0)), 1.0);
    let plane = opaque(quad(2, 0.0, 1.0));
    assert_eq!(plane.transmittance(Vec3::ONE, Vec3::ONE), 1.0, "a zero-length segment");
    assert_eq!(plane.transmittance_dir(Vec3::Z, Vec3::ZERO), 1.0, "a zero direction");
}

#[test]
fn offset_origins_never_hit_their_own_triangle_at_large_coordinates() {
    let mut rng = Rng(4);
    let (mut below_without_offset, mut hits_without_offset, mut rays) = (0, 0, 0);
    for _ in 0..1000 {
        let signs = Vec3::from([(); 3].map(|_| if rng.next() & 1 == 0 { -1.0 } else { 1.0 }));
        let c = signs * rng.vec(5e3, 2e4);
        let size = rng.range(0.5, 50.0);
        let v = [c + rng.vec(-size, size), c + rng.vec(-size, size), c + rng.vec(-size, size)];
        let own = opaque(vec![v]);
        let side = if rng.unit() < 0.5 { -1.0 } else { 1.0 };
        let ng = side * (v[1] - v[0]).cross(v[2] - v[0]);
        // Which side of the triangle's plane a point is on, in f64.
        let [a, b, c] = v.map(|p| p.as_dvec3());
        let ng64 = side as f64 * (b - a).cross(c - a);
        let above = |q: Vec3| (q.as_dvec3() - a).dot(ng64) > 0.0;
        for _ in 0..100 {
            let b = rng.barycentric();
            let p = v[0] + b.y * (v[1] - v[0]) + b.z * (v[2] - v[0]);
            let d = rng.direction();
            let d = if d.dot(ng) < 0.0 { -d } else { d };
            let o = offset_origin(p, ng);
            assert!(above(o), "the offset origin {o} is on the normal's side");
            assert_eq!(own.transmittance_dir(o, d), 1.0, "self-hit from {o} toward {d}");
            below_without_offset += !above(p) as u32;
            hits_without_offset += (own.transmittance_dir(p, d) == 0.0) as u32;
            rays += 1;
        }
    }
    assert_eq!(rays, 100_000);
    assert!(below_without_offset > 10_000, "points computed on the triangle are often behind it ({below_without_offset})");
    assert!(hits_without_offset > 10_000, "and rays from there hit it ({hits_without_offset})");
}

#[test]
fn offset_origin_moves_by_a_fixed_distance_near_zero_and_by_ulps_elsewhere() {
    let n = Vec3::new(0.0, 0.6, 0.8);
    let q = offset_origin(Vec3::new(0.01, 0.0, -0.02), n * 5.0);
    assert_eq!(q, Vec3::new(0.01, 0.6 / 65536.0, -0.02 + 0.8 / 65536.0));
    let far = offset_origin(Vec3::new(1e4, -1e4, 1e4), n);
    assert_eq!(far.x, 1e4);
    assert_eq!(far.y.to_bits(), (-1e4f32).to_bits() - 153, "0.6 × 256 = 153 ulps toward +y");
    assert_eq!(far.z.to_bits(), 1e4f32.to_bits() + 204, "0.8 × 256 = 204 ulps toward +z");
    assert_eq!(offset_origin(Vec3::ONE, Vec3::ZERO), Vec3::ONE);
}

#[test]
fn terminator_point_lifts_points_of_a_coarse_sphere_and_never_lowers_them() {
    let mesh = sphere(1.0, 8).remove(0);
    let mut rng = Rng(5);
    for t in 0..mesh.triangles.len() {
        let v = corners(&mesh, t);
        let n = mesh.triangles[t].map(|i| mesh.normals[i as usize]);
        let ng = (v[1] - v[0]).cross(v[2] - v[0]).normalize();
        for _ in 0..100 {
            let b = rng.barycentric();
            let p = b.x * v[0] + b.y * v[1] + b.z * v[2];
            let lifted = terminator_point(p, b, v, n);
            let rise = (lifted - p).dot(ng);
            assert!(rise >= -1e-6, "triangle {t}: moved inward by {rise}");
            assert!(lifted.length() >= p.length() - 1e-6, "triangle {t}: nearer the centre");
            if b.min_element() > 0.1 {
                assert!(rise > 1e-3, "triangle {t}: an inner point is lifted ({rise})");
            }
        }
    }
}

#[test]
fn terminator_point_is_the_identity_on_a_flat_triangle() {
    let mut rng = Rng(6);
    let v = [Vec3::new(0.0, 0.0, 2.5), Vec3::new(3.0, 0.5, 2.5), Vec3::new(1.0, 4.0, 2.5)];
    for _ in 0..1000 {
        let b = rng.barycentric();
        // Exactly in the plane z = 2.5 (interpolation may round z).
        let p = (b.x * v[0] + b.y * v[1] + b.z * v[2]).with_z(2.5);
        assert_eq!(terminator_point(p, b, v, [Vec3::Z; 3]), p);
    }
    let tilt = Quat::from_axis_angle(Vec3::new(1.0, 2.0, 3.0).normalize(), 0.8);
    let v = v.map(|p| tilt * p);
    let ng = (v[1] - v[0]).cross(v[2] - v[0]).normalize();
    for _ in 0..1000 {
        let b = rng.barycentric();
        let p = b.x * v[0] + b.y * v[1] + b.z * v[2];
        assert!(terminator_point(p, b, v, [ng; 3]).distance(p) < 1e-5);
    }
}

#[test]
fn light_disk_samples_lie_on_the_disk_facing_the_point() {
    let mut rng = Rng(7);
    let mut out = [Vec3::ZERO; 32];
    for seed in 0..200 {
        let (p, center, radius) = (rng.vec(-10.0, 10.0), rng.vec(-10.0, 10.0), rng.range(0.05, 2.0));
        let count = 1 + (rng.next() % 32) as u32;
        assert_eq!(light_disk_samples(p, center, radius, count, seed, &mut out), count as usize);
        let axis = (p - center).normalize();
        let mut mean = Vec3::ZERO;
        for s in &out[..count as usize] {
            assert!(s.distance(center) <= radius * (1.0 + 1e-5), "off the disk");
            assert!((*s - center).dot(axis).abs() <= 1e-5 * (radius + center.length()), "off the plane");
            mean += *s / count as f32;
        }
        let spread = if count >= 16 { 0.1 } else { 0.5 };
        assert!(mean.distance(center) <= spread * radius, "{count} samples: mean {mean} far from {center}");
    }
}

#[test]
fn light_disk_samples_are_the_same_for_a_seed_and_differ_between_seeds() {
    let (p, center) = (Vec3::new(0.0, 0.0, 5.0), Vec3::new(1.0, 1.0, 0.0));
    let draw = |seed: u32| {
        let mut out = [Vec3::ZERO; 8];
        light_disk_samples(p, center, 0.5, 8, seed, &mut out);
        out
    };
    assert_eq!(draw(42), draw(42));
    for seed in 0..100 {
        assert_ne!(draw(seed), draw(seed + 1));
    }
    let mut mean = Vec3::ZERO;
    for seed in 0..1000 {
        mean += draw(seed)[0] / 1000.0;
    }
    assert!(mean.distance(center) < 0.05, "the turns spread over all angles: {mean}");
    let mut short = [Vec3::ZERO; 3];
    assert_eq!(light_disk_samples(p, center, 0.5, 8, 0, &mut short), 3);
    assert_eq!(light_disk_samples(center, center, 0.5, 8, 0, &mut short), 0);
}

#[test]
fn light_cone_samples_lie_in_the_cone() {
    let mut rng = Rng(8);
    let mut out = [Vec3::ZERO; 16];
    for seed in 0..200 {
        let (dir, angle) = (rng.direction() * rng.range(0.5, 3.0), rng.range(0.0, 0.3));
        assert_eq!(light_cone_samples(dir, angle, 16, seed, &mut out), 16);
        let axis = dir.normalize();
        let mut mean = Vec3::ZERO;
        for d in out {
            assert!((d.length() - 1.0).abs() < 1e-5);
            assert!(d.dot(axis).min(1.0).acos() <= angle + 1e-3, "outside the cone");
            mean += d;
        }
        let off = mean.normalize().cross(axis).length();
        assert!(off <= 0.1 * angle + 1e-4, "the mean is {off} off the axis, angle {angle}");
        let mut again = [Vec3::ZERO; 16];
        light_cone_samples(dir, angle, 16, seed, &mut again);
        assert_eq!(out, again);
    }
    assert_eq!(light_cone_samples(Vec3::ZERO, 0.1, 4, 0, &mut out), 0);
    light_cone_samples(Vec3::Y, 0.0, 4, 0, &mut out);
    assert!(out[..4].iter().all(|d| *d == Vec3::Y));
}

fn random_tris(n: usize, seed: u64) -> Vec<[Vec3; 3]> {
    let mut rng = Rng(seed);
    (0..n)
        .map(|_| {
            let c = rng.vec(0.0, 100.0);
            [c, c + rng.vec(-1.0, 1.0), c + rng.vec(-1.0, 1.0)]
        })
        .collect()
}

#[test]
fn the_build_is_the_same_for_any_thread_count() {
    let tris = random_tris(200_000, 9);
    let transmittance: Vec<f32> = (0..tris.len()).map(|i| (i % 3) as f32 * 0.25).collect();
    let build = |threads: usize| pool(threads).install(|| Occluders::build(tris.clone(), transmittance.clone()));
    let one = build(1);
    assert_eq!(one.len(), tris.len());
    assert!(build(2) == one && build(3) == one);
}

#[test]
fn a_million_random_triangles_build() {
    let tris = random_tris(1_000_000, 10);
    let occluders = opaque(tris);
    assert_eq!(occluders.len(), 1_000_000);
    assert_eq!(occluders.transmittance(Vec3::splat(-1.0), Vec3::splat(-2.0)), 1.0);
    assert_eq!(occluders.transmittance(Vec3::splat(-1.0), Vec3::splat(101.0)), 0.0);
}
