//! Light sampling for soft shadows: a fixed, well-spread point set on the
//! unit disk, turned about the light's axis by an angle hashed from a seed
//! (the pixel), so images are the same for any thread count and the noise of
//! neighbouring pixels is decorrelated.

use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_PI_2, FRAC_PI_4, TAU};

/// Sample points on a spherical light of `radius` at `center` seen from `p`:
/// `count` stratified points on the disk through `center` facing `p`, turned
/// by an angle hashed from `seed`. Writes min(count, out.len()) points and
/// returns that number; 0 when `p` is `center`.
pub fn light_disk_samples(p: Vec3, center: Vec3, radius: f32, count: u32, seed: u32, out: &mut [Vec3]) -> usize {
    let Some(axis) = (p - center).try_normalize() else { return 0 };
    let (t, b) = axis.any_orthonormal_pair();
    let n = out.len().min(count as usize);
    let turn = Vec2::from_angle(rotation(seed));
    for (i, point) in out[..n].iter_mut().enumerate() {
        let d = turn.rotate(disk_point(i as u32, n as u32));
        *point = center + radius * (d.x * t + d.y * b);
    }
    n
}

/// Unit directions toward a directional light of angular radius
/// `angle_rad` around `dir` (toward the light, any length): `count` points
/// of the stratified disk, turned by an angle hashed from `seed`, carried to
/// the spherical cap by the area-preserving map cos θ = 1 − r²·(1 − cos α).
/// Writes min(count, out.len()) directions and returns that number; 0 when
/// `dir` is zero.
pub fn light_cone_samples(dir: Vec3, angle_rad: f32, count: u32, seed: u32, out: &mut [Vec3]) -> usize {
    let Some(axis) = dir.try_normalize() else { return 0 };
    let (t, b) = axis.any_orthonormal_pair();
    // 1 − cos α = 2 sin²(α/2), exact for small angles.
    let cap = 2.0 * (0.5 * angle_rad.clamp(0.0, std::f32::consts::PI)).sin().powi(2);
    let n = out.len().min(count as usize);
    let turn = Vec2::from_angle(rotation(seed));
    for (i, direction) in out[..n].iter_mut().enumerate() {
        let d = turn.rotate(disk_point(i as u32, n as u32));
        // 1 − cos θ = r²·(1 − cos α); sin θ = √((1 − cos θ)(1 + cos θ)), and d/r is the unit azimuth.
        let one_minus_cos = d.length_squared() * cap;
        let sin_over_r = ((one_minus_cos * (2.0 - one_minus_cos)).max(0.0) / d.length_squared()).sqrt();
        let side = if d == Vec2::ZERO { Vec3::ZERO } else { sin_over_r * (d.x * t + d.y * b) };
        *direction = (side + (1.0 - one_minus_cos) * axis).normalize();
    }
    n
}

/// Point `i` of `n` on the unit disk: the Fibonacci lattice
/// ((i + ½)/n, frac(½ + i/φ)) (one point in each of n equal strips of the
/// square, well spread in 2D) through the concentric square-to-disk map.
fn disk_point(i: u32, n: u32) -> Vec2 {
    const INV_GOLDEN: f64 = 0.618_033_988_749_894_8;
    let u = (i as f32 + 0.5) / n as f32;
    let v = (0.5 + i as f64 * INV_GOLDEN).fract() as f32;
    concentric(Vec2::new(u, v))
}

/// Shirley & Chiu's concentric map of [0, 1]² to the unit disk: with
/// (a, b) = 2s − 1, r = a, φ = π/4 · b/a where |a| > |b|, else r = b,
/// φ = π/2 − π/4 · a/b; the point is r (cos φ, sin φ).
fn concentric(s: Vec2) -> Vec2 {
    let q = 2.0 * s - Vec2::ONE;
    if q == Vec2::ZERO {
        return Vec2::ZERO;
    }
    let (r, phi) = if q.x.abs() > q.y.abs() { (q.x, FRAC_PI_4 * (q.y / q.x)) } else { (q.y, FRAC_PI_2 - FRAC_PI_4 * (q.x / q.y)) };
    r * Vec2::from_angle(phi)
}

/// The turn of the point set for `seed`: 2π · hash(seed) / 2³², with the
/// lowbias32 integer hash (C. Wellons): x ^= x≫16, x ·= 0x7feb352d,
/// x ^= x≫15, x ·= 0x846ca68b, x ^= x≫16.
fn rotation(seed: u32) -> f32 {
    let mut x = seed;
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^= x >> 16;
    TAU * (x as f32 * (1.0 / 4_294_967_296.0))
}
