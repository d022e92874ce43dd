//! Polygon faces into triangles: consumes the corners of one planar (or
//! nearly planar) polygon, as a model file gives them; produces triangles
//! over its corners that cover exactly the polygon, wound as it is. Convex
//! polygons are fanned from the first corner; concave ones are cut into ears
//! (the `earcut` crate) in the polygon's plane, so no triangle covers area
//! outside it.

use glam::{DVec2, DVec3, Vec3};

/// Appends the triangles of the polygon `corners` (positions of its corner
/// ids `ids`, in order) to `out`, as triples of those ids.
pub fn triangulate_polygon(corners: &[Vec3], ids: &[u32], out: &mut Vec<[u32; 3]>) {
    let n = ids.len();
    if n < 3 {
        return;
    }
    let fan = |out: &mut Vec<[u32; 3]>| out.extend((1..n - 1).map(|i| [ids[0], ids[i], ids[i + 1]]));
    if n == 3 {
        return fan(out);
    }
    let normal = newell_normal(corners);
    if normal == DVec3::ZERO {
        return fan(out);
    }
    let (u, v) = plane_axes(normal);
    let flat: Vec<DVec2> = corners.iter().map(|p| DVec2::new(p.as_dvec3().dot(u), p.as_dvec3().dot(v))).collect();
    if is_convex(&flat) {
        return fan(out);
    }
    let mut ears: Vec<u32> = Vec::with_capacity(3 * (n - 2));
    earcut::Earcut::new().earcut(flat.iter().map(|p| [p.x, p.y]), &[], &mut ears);
    if ears.len() != 3 * (n - 2) {
        // Self-intersecting or degenerate: earcut gives up on part of it.
        return fan(out);
    }
    for t in ears.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| i as usize);
        // Counter-clockwise in (u, v), with u × v = normal: the polygon's own winding.
        let ccw = (flat[b] - flat[a]).perp_dot(flat[c] - flat[a]) >= 0.0;
        out.push(if ccw { [ids[a], ids[b], ids[c]] } else { [ids[a], ids[c], ids[b]] });
    }
}

/// Newell's method: n = Σ p_i × p_{i+1} points the way the polygon faces
/// (its length is twice the area); returned as a unit vector, or zero.
fn newell_normal(corners: &[Vec3]) -> DVec3 {
    let sum: DVec3 = (0..corners.len()).map(|i| corners[i].as_dvec3().cross(corners[(i + 1) % corners.len()].as_dvec3())).sum();
    sum.normalize_or_zero()
}

/// Every turn of the (counter-clockwise) outline `flat` is a left turn or straight.
fn is_convex(flat: &[DVec2]) -> bool {
    let n = flat.len();
    (0..n).all(|i| {
        let (a, b, c) = (flat[i], flat[(i + 1) % n], flat[(i + 2) % n]);
        (b - a).perp_dot(c - b) >= 0.0
    })
}

/// Unit axes u, v of the plane with u × v = normal: u is the axis (x, y, z,
/// the first on a tie) least aligned with the normal, projected into the plane.
pub fn plane_axes(normal: DVec3) -> (DVec3, DVec3) {
    let a = normal.abs();
    let axis = if a.x <= a.y && a.x <= a.z {
        DVec3::X
    } else if a.y <= a.z {
        DVec3::Y
    } else {
        DVec3::Z
    };
    let u = (axis - normal * axis.dot(normal)).normalize();
    (u, normal.cross(u))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(corners: &[Vec3], tris: &[[u32; 3]]) -> f64 {
        tris.iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| corners[i as usize].as_dvec3());
                (b - a).cross(c - a).z / 2.0
            })
            .sum()
    }

    #[test]
    fn a_concave_arrowhead_is_covered_exactly_and_keeps_its_winding() {
        // An arrowhead pointing up, counter-clockwise seen from +z, area 2,
        // starting at a tip: a fan from there would cover area 4.
        let corners = [Vec3::new(1.0, -1.0, 0.0), Vec3::new(0.0, 2.0, 0.0), Vec3::new(-1.0, -1.0, 0.0), Vec3::new(0.0, 0.0, 0.0)];
        let ids = [0, 1, 2, 3];
        let mut out = Vec::new();
        triangulate_polygon(&corners, &ids, &mut out);
        assert_eq!(out.len(), 2);
        assert!((area(&corners, &out) - 2.0).abs() < 1e-9, "area {}", area(&corners, &out));
        for t in &out {
            let [a, b, c] = t.map(|i| corners[i as usize].as_dvec3());
            assert!((b - a).cross(c - a).z > 0.0, "triangle {t:?} is turned over");
        }
    }

    #[test]
    fn convex_polygons_are_fanned_from_the_first_corner() {
        let corners = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let mut out = Vec::new();
        triangulate_polygon(&corners, &[10, 11, 12, 13], &mut out);
        assert_eq!(out, vec![[10, 11, 12], [10, 12, 13]]);
    }
}
