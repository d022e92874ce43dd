//! Caps: consumes an object's original mesh and one of its section planes;
//! produces the cap, the plane's cut through the solid filled with
//! triangles, or why it cannot be made (the cut does not close into loops).
//!
//! Each triangle that the plane cuts gives one segment, from where its kept
//! part enters the cut to where it leaves it, at the very points (bits and
//! all) that `clip` makes. Welded by position, the segments of a closed,
//! oriented mesh chain into loops that run opposite to the clipped surface's
//! edges; loops are nested by the even–odd rule into outer boundaries and
//! holes, triangulated with earcut in the plane, turned to face along the
//! normal (out of the solid), and the vertices earcut drops where a loop runs
//! straight are put back, so that every cap edge meets a surface edge.

use super::clip::{crossing, kept};
use super::Plane;
use crate::geometry::normals::position_key;
use crate::geometry::polygon::plane_axes;
use crate::geometry::TriMesh;
use glam::{DVec2, DVec3, Vec3};
use rustc_hash::{FxHashMap, FxHashSet};

/// Why a cut cannot be capped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CapError {
    /// A chain of segments ends: the mesh is open where the plane crosses it.
    Open,
    /// Two chains meet at one point: the cut crosses a non-manifold part.
    NonManifold,
}

impl std::fmt::Display for CapError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(match self {
            CapError::Open => "the cut does not close into loops (the mesh is open where the plane crosses it)",
            CapError::NonManifold => "the cut crosses a non-manifold part of the mesh (loops meet at a point)",
        })
    }
}

/// The closed loops where `plane` cuts `mesh`, each in the direction its
/// cap's boundary runs (counter-clockwise about the normal for an outer
/// boundary of an outward-facing mesh).
pub fn cut_loops(mesh: &TriMesh, plane: &Plane) -> Result<Vec<Vec<Vec3>>, CapError> {
    let mut points: Vec<Vec3> = Vec::new();
    let mut point_ids: FxHashMap<[u32; 3], u32> = FxHashMap::default();
    let mut id = |p: Vec3| {
        *point_ids.entry(position_key(p)).or_insert_with(|| {
            points.push(p);
            points.len() as u32 - 1
        })
    };
    let mut segments: Vec<Option<(u32, u32)>> = Vec::new();
    let mut index: FxHashMap<(u32, u32), usize> = FxHashMap::default();
    for tri in &mesh.triangles {
        let Some((a, b)) = segment(plane, tri.map(|i| mesh.positions[i as usize])) else { continue };
        let (a, b) = (id(a), id(b));
        // A segment and its reverse (both faces of an in-plane edge cut away) cancel.
        match index.remove(&(b, a)) {
            Some(i) => segments[i] = None,
            None => {
                index.insert((a, b), segments.len());
                segments.push(Some((a, b)));
            }
        }
    }
    chain(&points, &segments)
}

/// Triangle `p`'s segment of the cut: (entry, exit) of its kept part.
fn segment(plane: &Plane, p: [Vec3; 3]) -> Option<(Vec3, Vec3)> {
    let d = p.map(|q| plane.distance(q));
    let (mut entry, mut exit) = (None, None);
    for i in 0..3 {
        let j = (i + 1) % 3;
        match (kept(d[i]), kept(d[j])) {
            (true, false) => exit = Some(if d[i] == 0.0 { p[i] } else { crossing(plane, p[i], p[j]).0 }),
            (false, true) => entry = Some(if d[j] == 0.0 { p[j] } else { crossing(plane, p[i], p[j]).0 }),
            _ => {}
        }
    }
    entry.zip(exit).filter(|(a, b)| a != b)
}

/// The segments chained end to start into loops of points.
fn chain(points: &[Vec3], segments: &[Option<(u32, u32)>]) -> Result<Vec<Vec<Vec3>>, CapError> {
    let mut next = vec![u32::MAX; points.len()];
    for (i, &(a, _)) in segments.iter().enumerate().filter_map(|(i, s)| s.as_ref().map(|s| (i, s))) {
        if next[a as usize] != u32::MAX {
            return Err(CapError::NonManifold);
        }
        next[a as usize] = i as u32;
    }
    let mut used = vec![false; segments.len()];
    let mut loops = Vec::new();
    for start in 0..segments.len() {
        if used[start] || segments[start].is_none() {
            continue;
        }
        let (mut s, mut points_of_loop) = (start, Vec::new());
        loop {
            used[s] = true;
            let (a, b) = segments[s].expect("chained segments exist");
            points_of_loop.push(points[a as usize]);
            s = match next[b as usize] {
                u32::MAX => return Err(CapError::Open),
                n if n as usize == start => break,
                n if used[n as usize] => return Err(CapError::NonManifold),
                n => n as usize,
            };
        }
        loops.push(points_of_loop);
    }
    Ok(loops)
}

/// Triangles over `loops` (indices into the loops' points laid end to end),
/// facing along `normal` (a unit vector).
pub fn triangulate(loops: &[Vec<Vec3>], normal: DVec3) -> Vec<[u32; 3]> {
    let (u, v) = plane_axes(normal);
    let flat: Vec<Vec<DVec2>> =
        loops.iter().map(|l| l.iter().map(|p| DVec2::new(p.as_dvec3().dot(u), p.as_dvec3().dot(v))).collect()).collect();
    let starts: Vec<u32> = loops.iter().scan(0, |n, l| Some((*n, *n += l.len() as u32).0)).collect();
    let mut earcut = earcut::Earcut::new();
    let (mut data, mut ends, mut global, mut out) = (Vec::new(), Vec::new(), Vec::new(), Vec::<u32>::new());
    let mut triangles = Vec::new();
    for group in nest(&flat) {
        data.clear();
        ends.clear();
        global.clear();
        for &l in &group {
            data.extend(flat[l].iter().map(|p| [p.x, p.y]));
            global.extend((0..loops[l].len() as u32).map(|i| starts[l] + i));
            ends.push(data.len() as u32);
        }
        earcut.earcut(data.iter().copied(), &ends[..ends.len() - 1], &mut out);
        let flip = signed_area(&out, &data) < 0.0;
        let first = triangles.len();
        triangles.extend(out.chunks_exact(3).map(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| global[i as usize]);
            if flip {
                [a, c, b]
            } else {
                [a, b, c]
            }
        }));
        let group_loops = ends.iter().scan(0, |start, &end| Some(&global[std::mem::replace(start, end as usize)..end as usize]));
        restore_dropped(&mut triangles, first, group_loops);
    }
    triangles
}

// A = ½ Σ (b − a) × (c − a) over the triangles (2A returned): A < 0 means
// clockwise in (u, v), facing against the normal.
fn signed_area(triangles: &[u32], points: &[[f64; 2]]) -> f64 {
    triangles
        .chunks_exact(3)
        .map(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| DVec2::from(points[i as usize]));
            (b - a).perp_dot(c - a)
        })
        .sum()
}

/// Loops grouped as [outer, its holes...]: a loop inside an even number of
/// others is an outer boundary, one inside an odd number is a hole of the
/// innermost loop around it (the even–odd rule).
fn nest(loops: &[Vec<DVec2>]) -> Vec<Vec<usize>> {
    let boxes: Vec<(DVec2, DVec2)> = loops.iter().map(|l| l.iter().fold((l[0], l[0]), |(lo, hi), &p| (lo.min(p), hi.max(p)))).collect();
    let inside = |i: usize, j: usize| {
        let p = loops[i][0];
        let (lo, hi) = boxes[j];
        i != j && p.cmpge(lo).all() && p.cmple(hi).all() && contains(&loops[j], p)
    };
    let depth: Vec<usize> = (0..loops.len()).map(|i| (0..loops.len()).filter(|&j| inside(i, j)).count()).collect();
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut group_of = vec![usize::MAX; loops.len()];
    for i in (0..loops.len()).filter(|&i| depth[i].is_multiple_of(2)) {
        group_of[i] = groups.len();
        groups.push(vec![i]);
    }
    for i in (0..loops.len()).filter(|&i| !depth[i].is_multiple_of(2)) {
        if let Some(j) = (0..loops.len()).find(|&j| depth[j] + 1 == depth[i] && inside(i, j)) {
            groups[group_of[j]].push(i);
        }
    }
    groups
}

// Even–odd point in polygon: p is inside when a ray from it along +x crosses
// the polygon's edges an odd number of times.
fn contains(polygon: &[DVec2], p: DVec2) -> bool {
    let mut inside = false;
    for (i, &a) in polygon.iter().enumerate() {
        let b = polygon[(i + 1) % polygon.len()];
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            inside = !inside;
        }
    }
    inside
}

/// Earcut drops loop points where a loop runs straight on, leaving one cap
/// boundary edge A → C where the surface has A → B₁ → … → C. Each such run
/// gets the zero-area fan (A, B₁, B₂), …, (A, Bₖ, C), so every loop edge is
/// a cap edge. `loops` hold ids in loop order; the group's triangles start at `first`.
fn restore_dropped<'a>(triangles: &mut Vec<[u32; 3]>, first: usize, loops: impl Iterator<Item = &'a [u32]>) {
    let edges: FxHashSet<(u32, u32)> = triangles[first..].iter().flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])]).collect();
    // A boundary edge of the triangulation: used one way only.
    let boundary = |a: u32, b: u32| edges.contains(&(a, b)) && !edges.contains(&(b, a));
    for ids in loops {
        let n = ids.len();
        let backward = (0..n).filter(|&i| boundary(ids[(i + 1) % n], ids[i])).count();
        let forward = (0..n).filter(|&i| boundary(ids[i], ids[(i + 1) % n])).count();
        let at = |i: usize| if forward >= backward { ids[i % n] } else { ids[(n - i % n) % n] };
        for i in 0..n {
            let a = at(i);
            if boundary(a, at(i + 1)) {
                continue;
            }
            let Some(end) = (2..n).find(|&k| boundary(a, at(i + k))) else { continue };
            triangles.extend((1..end).map(|k| [a, at(i + k), at(i + k + 1)]));
        }
    }
}
