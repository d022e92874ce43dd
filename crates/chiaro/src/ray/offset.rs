//! Where a shadow ray starts on a surface: off the triangle it leaves, so
//! that rounding never makes it hit that triangle, and on the smooth surface
//! the shading normals describe rather than on the flat facet.

use glam::Vec3;

/// Coordinates nearer 0 than this are offset by a fixed distance, as an
/// offset in ulps is too small there.
const ORIGIN: f32 = 1.0 / 32.0;
/// The fixed offset (times the normal) near 0.
const FLOAT_SCALE: f32 = 1.0 / 65536.0;
/// The offset elsewhere, in ulps (times the normal).
const INT_SCALE: f32 = 256.0;

/// Ray origin for a shadow ray leaving surface point `p`: Wächter & Binder's
/// offset along the geometric normal `ng` (any length, oriented toward the
/// side the ray leaves from) — "A Fast and Robust Method for Avoiding
/// Self-Intersection", Ray Tracing Gems ch. 6. Per axis, with n = ng/|ng|:
/// p + n·FLOAT_SCALE where |p| < ORIGIN, else p moved by INT_SCALE·n ulps
/// (truncated toward 0; away from 0 where n has the sign of p). A zero
/// `ng` returns `p`.
pub fn offset_origin(p: Vec3, ng: Vec3) -> Vec3 {
    let n = ng.normalize_or_zero();
    let axis = |p: f32, n: f32| {
        if p.abs() < ORIGIN {
            return p + FLOAT_SCALE * n;
        }
        let ulps = (INT_SCALE * n) as i32;
        let ulps = if p < 0.0 { -ulps } else { ulps };
        f32::from_bits((p.to_bits() as i32).wrapping_add(ulps) as u32)
    };
    Vec3::new(axis(p.x, n.x), axis(p.y, n.y), axis(p.z, n.z))
}

/// Hanika's shadow-terminator fix ("Hacking the shadow terminator", Ray
/// Tracing Gems II ch. 4): the point of the smooth surface over `p`, with
/// barycentrics `b`, corner positions `v` and unit corner shading normals
/// `n`: p' = p − Σ b_i·min(0, (p − v_i)·n_i)·n_i (each corner's tangent
/// plane lifts p when p is below it, and never lowers it).
pub fn terminator_point(p: Vec3, b: Vec3, v: [Vec3; 3], n: [Vec3; 3]) -> Vec3 {
    let lift = |i: usize| b[i] * (p - v[i]).dot(n[i]).min(0.0) * n[i];
    p - (lift(0) + lift(1) + lift(2))
}
