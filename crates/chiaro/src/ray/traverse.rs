//! Queries: any-hit traversal of the BVH, near child first, with a fixed
//! stack on the call's own stack frame (no allocation). Every triangle the
//! ray crosses multiplies the light by its transmittance, each once (a
//! triangle lives in one leaf); an opaque one ends the walk.

use super::bvh::{Aabb, Node, Occluders, Tri, MAX_DEPTH};
use glam::{DVec3, Vec2, Vec3, Vec3A};

/// 1 + 2γ₃: the slab exit distance grown by the rounding of (b − o)·(1/d),
/// so a box is never missed where a triangle on its boundary would be hit
/// (Ize 2013, "Robust BVH Ray Traversal").
const EXIT_SCALE: f32 = 1.0 + 2.0 * gamma(3);

/// γₙ = nε/(1 − nε) with ε = 2⁻²⁴: the relative error bound of n roundings.
const fn gamma(n: u32) -> f32 {
    let e = n as f32 * 0.5 * f32::EPSILON;
    e / (1.0 - e)
}

impl Occluders {
    /// Fraction of light that reaches `to` from `from` along the segment:
    /// 1 = unblocked, 0 = blocked by an opaque triangle; transparent
    /// triangles crossed multiply it by their transmittance. The end points
    /// are excluded (t in (0, 1) open): a surface through `from` or `to`
    /// does not block.
    pub fn transmittance(&self, from: Vec3, to: Vec3) -> f32 {
        Ray::segment(from, to).map_or(1.0, |ray| self.trace(&ray))
    }

    /// The same from `from` toward direction `dir` (any length), to infinity.
    pub fn transmittance_dir(&self, from: Vec3, dir: Vec3) -> f32 {
        Ray::toward(from, dir).map_or(1.0, |ray| self.trace(&ray))
    }

    fn trace(&self, ray: &Ray) -> f32 {
        match self.nodes.first() {
            Some(root) if ray.enter(&root.bounds).is_some() => {}
            _ => return 1.0,
        }
        let mut stack = [0u32; MAX_DEPTH];
        let mut top = 0;
        let mut at = 0;
        let mut light = 1.0;
        loop {
            let node = &self.nodes[at];
            let next = if node.count > 0 {
                light *= self.leaf(ray, node);
                if light == 0.0 {
                    return 0.0;
                }
                None
            } else {
                self.near_child(ray, at, node, &mut stack, &mut top)
            };
            at = match next {
                Some(child) => child,
                None if top > 0 => {
                    top -= 1;
                    stack[top] as usize
                }
                None => return light,
            };
        }
    }

    /// The product of the transmittances of the leaf's crossed triangles
    /// (0 at the first opaque one).
    fn leaf(&self, ray: &Ray, node: &Node) -> f32 {
        let first = node.index as usize;
        let mut light = 1.0;
        for tri in &self.tris[first..first + node.count as usize] {
            if ray.crosses(tri) {
                light *= tri.transmittance;
                if light == 0.0 {
                    return 0.0;
                }
            }
        }
        light
    }

    /// Of an inner node's children that the ray enters, the nearer one to
    /// visit now; the farther is pushed.
    fn near_child(&self, ray: &Ray, at: usize, node: &Node, stack: &mut [u32], top: &mut usize) -> Option<usize> {
        let (a, b) = (at + 1, node.index as usize);
        match (ray.enter(&self.nodes[a].bounds), ray.enter(&self.nodes[b].bounds)) {
            (Some(ta), Some(tb)) => {
                let (near, far) = if ta <= tb { (a, b) } else { (b, a) };
                stack[*top] = far as u32;
                *top += 1;
                Some(near)
            }
            (Some(_), None) => Some(a),
            (None, Some(_)) => Some(b),
            (None, None) => None,
        }
    }
}

/// Where a ray ends.
#[derive(Clone, Copy)]
enum End {
    /// A segment's end point, t = 1.
    Point(DVec3),
    /// No end (t = ∞); the direction.
    Infinity(DVec3),
}

/// A ray o + t·d, 0 < t < t_max, prepared for the slab and triangle tests.
struct Ray {
    origin: Vec3,
    /// The origin in SIMD lanes, for the slab test.
    origin_a: Vec3A,
    /// The origin in f64, for the plane side test.
    origin64: DVec3,
    end: End,
    /// 1/d per axis; 0 where d is 0 (such an axis is tested apart).
    inv_dir: Vec3A,
    /// The axes where d is 0: bit k for axis k.
    parallel: u32,
    /// Boxes are entered before this t (then grown like slab exits, as the
    /// end point test is exact): 1 or ∞.
    t_max: f32,
    /// Axes (k_x, k_y, k_z): k_z where |d| is largest; k_x, k_y swapped when
    /// d_kz < 0 to keep the winding.
    axes: [usize; 3],
    /// Shear (S_x, S_y, S_z) = (d_kx / d_kz, d_ky / d_kz, 1 / d_kz).
    shear: Vec3,
}

impl Ray {
    /// From `from` to `to`; None when they are equal or not finite.
    fn segment(from: Vec3, to: Vec3) -> Option<Ray> {
        Ray::new(from, to - from, End::Point(to.as_dvec3()))
    }

    /// From `from` along `dir` to infinity; None for a zero or non-finite
    /// direction or origin.
    fn toward(from: Vec3, dir: Vec3) -> Option<Ray> {
        Ray::new(from, dir, End::Infinity(dir.as_dvec3()))
    }

    fn new(origin: Vec3, dir: Vec3, end: End) -> Option<Ray> {
        if !origin.is_finite() || !dir.is_finite() || dir == Vec3::ZERO {
            return None;
        }
        let m = dir.abs();
        let kz = if m.x >= m.y && m.x >= m.z {
            0
        } else if m.y >= m.z {
            1
        } else {
            2
        };
        let (mut kx, mut ky) = ((kz + 1) % 3, (kz + 2) % 3);
        if dir[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let shear = Vec3::new(dir[kx] / dir[kz], dir[ky] / dir[kz], 1.0 / dir[kz]);
        let inv_dir = Vec3A::from(dir.map(|d| if d == 0.0 { 0.0 } else { 1.0 / d }));
        let parallel = (0..3).filter(|&k| dir[k] == 0.0).fold(0, |bits, k| bits | 1 << k);
        let t_max = match end {
            End::Point(_) => 1.0,
            End::Infinity(_) => f32::INFINITY,
        };
        let (origin_a, origin64) = (Vec3A::from(origin), origin.as_dvec3());
        Some(Ray { origin, origin_a, origin64, end, inv_dir, parallel, t_max, axes: [kx, ky, kz], shear })
    }

    /// Where the ray enters `b` within (0, t_max), if it does: the slab test
    /// t = (b − o)·(1/d) per axis; entry = max over axes of the smaller t
    /// and 0, exit = min over axes of the larger t and t_max, grown by
    /// EXIT_SCALE. An axis where d = 0 (no 0·∞ = NaN) only asks lo ≤ o ≤ hi
    /// there, so rays in the plane of a box face enter the box.
    #[inline(always)]
    fn enter(&self, b: &Aabb) -> Option<f32> {
        let t0 = (b.lo - self.origin_a) * self.inv_dir;
        let t1 = (b.hi - self.origin_a) * self.inv_dir;
        let (mut near, mut far) = (t0.min(t1), t0.max(t1));
        if self.parallel != 0 {
            for k in (0..3).filter(|k| self.parallel & 1 << k != 0) {
                if self.origin[k] < b.lo[k] || self.origin[k] > b.hi[k] {
                    return None;
                }
                (near[k], far[k]) = (f32::NEG_INFINITY, f32::INFINITY);
            }
        }
        let entry = near.max(Vec3A::ZERO).max_element();
        let exit = far.min(Vec3A::splat(self.t_max)).min_element() * EXIT_SCALE;
        (entry <= exit).then_some(entry)
    }

    /// Whether the ray crosses the triangle, either face. The line: Woop,
    /// Benthin & Wald 2013, "Watertight Ray/Triangle Intersection": with
    /// corners relative to o sheared so d becomes the k_z axis,
    /// A' = (A_kx − S_x·A_kz, A_ky − S_y·A_kz), the edge functions
    /// U = C'_x·B'_y − C'_y·B'_x, V = A'_x·C'_y − A'_y·C'_x,
    /// W = B'_x·A'_y − B'_y·A'_x must share a sign, U + V + W ≠ 0. Then
    /// 0 < t < t_max: n·(o − a) and n·(e − a) for the segment's end e (or n·d
    /// toward infinity) are non-zero of opposite signs, n = (b − a) × (c − a),
    /// all in f64 from the exact corners and end points.
    #[inline]
    fn crosses(&self, tri: &Tri) -> bool {
        let [kx, ky, kz] = self.axes;
        let s = self.shear;
        let sheared = |v: Vec3| {
            let p = v - self.origin;
            Vec2::new(p[kx] - s.x * p[kz], p[ky] - s.y * p[kz])
        };
        let [a, b, c] = tri.v.map(sheared);
        let (u, v, w) = edge_functions(a, b, c);
        let mixed = (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0);
        if mixed || u + v + w == 0.0 {
            return false;
        }
        let [a, b, c] = tri.v.map(|v| v.as_dvec3());
        let n = (b - a).cross(c - a);
        let start = n.dot(self.origin64 - a);
        let end = match self.end {
            End::Point(p) => n.dot(p - a),
            End::Infinity(d) => n.dot(d),
        };
        (start < 0.0 && end > 0.0) || (start > 0.0 && end < 0.0)
    }
}

/// U, V, W in f32, each redone in f64 from the same sheared corners when
/// one is exactly 0, so that the sign on an edge is the exact one.
#[inline]
fn edge_functions(a: Vec2, b: Vec2, c: Vec2) -> (f32, f32, f32) {
    let (u, v, w) = (c.perp_dot(b), a.perp_dot(c), b.perp_dot(a));
    if u != 0.0 && v != 0.0 && w != 0.0 {
        return (u, v, w);
    }
    let f64_cross = |p: Vec2, q: Vec2| p.as_dvec2().perp_dot(q.as_dvec2()) as f32;
    (f64_cross(c, b), f64_cross(a, c), f64_cross(b, a))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(v: [Vec3; 3]) -> Tri {
        Tri { v, transmittance: 0.0 }
    }

    fn segment(from: Vec3, to: Vec3) -> Ray {
        Ray::segment(from, to).unwrap()
    }

    #[test]
    fn both_faces_block() {
        let t = tri([Vec3::ZERO, Vec3::X, Vec3::Y]);
        let up = Vec3::new(0.2, 0.2, 1.0);
        let down = Vec3::new(0.2, 0.2, -1.0);
        assert!(segment(up, down).crosses(&t));
        assert!(segment(down, up).crosses(&t));
        assert!(!segment(up, up + Vec3::Z).crosses(&t));
    }

    #[test]
    fn rays_through_a_shared_edge_or_vertex_hit_a_neighbour() {
        // A fan of four triangles around the origin in the plane z = 0.
        let ring = [Vec3::X, Vec3::Y, Vec3::NEG_X, Vec3::NEG_Y];
        let fan: Vec<Tri> = (0..4).map(|i| tri([Vec3::ZERO, ring[i], ring[(i + 1) % 4]])).collect();
        let through = |p: Vec3| {
            let ray = segment(p + Vec3::new(0.0, 0.0, 1.0), p - Vec3::new(0.0, 0.0, 1.0));
            fan.iter().any(|t| ray.crosses(t))
        };
        assert!(through(Vec3::ZERO), "the shared vertex (edge functions redone in f64)");
        for k in 1..100 {
            let s = k as f32 / 100.0;
            assert!(through(Vec3::X * s) && through(Vec3::NEG_Y * s), "shared edge at {s}");
        }
    }

    #[test]
    fn slab_test_enters_boxes_the_ray_grazes_with_a_zero_direction_component() {
        let b = Aabb { lo: Vec3A::ZERO, hi: Vec3A::ONE };
        // Along x in the planes y = 0 and z = 1 of the box faces.
        let ray = Ray::toward(Vec3::new(-1.0, 0.0, 1.0), Vec3::X).unwrap();
        assert_eq!(ray.enter(&b), Some(1.0));
        let outside = Ray::toward(Vec3::new(-1.0, -1e-3, 0.5), Vec3::X).unwrap();
        assert_eq!(outside.enter(&b), None);
        let short = Ray::segment(Vec3::new(-1.0, 0.5, 0.5), Vec3::new(-0.5, 0.5, 0.5)).unwrap();
        assert_eq!(short.enter(&b), None, "the box starts past the end");
    }

    #[test]
    fn zero_or_non_finite_rays_are_rejected() {
        assert!(Ray::segment(Vec3::ONE, Vec3::ONE).is_none());
        assert!(Ray::toward(Vec3::ZERO, Vec3::ZERO).is_none());
        assert!(Ray::toward(Vec3::NAN, Vec3::X).is_none());
        assert!(Ray::segment(Vec3::ZERO, Vec3::new(f32::INFINITY, 0.0, 0.0)).is_none());
    }
}
