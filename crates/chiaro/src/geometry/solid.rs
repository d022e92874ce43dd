//! Closed solids: consumes a mesh; tells whether it bounds a volume with its
//! faces turned outwards — every edge (after welding coincident positions)
//! shared by exactly two triangles that run it in opposite directions, and a
//! positive signed volume. Seen from outside, such a mesh shows only its
//! front faces, so the renderer may skip its back faces.

use super::mesh::TriMesh;
use super::normals::weld_positions;
use rayon::prelude::*;

/// True when `mesh` is a closed, consistently oriented, outward-facing surface.
pub fn is_closed_solid(mesh: &TriMesh) -> bool {
    if mesh.triangles.is_empty() {
        return false;
    }
    let (welded, _) = weld_positions(&mesh.positions);
    // Each directed edge a → b as (min, max, a < b); a closed, oriented
    // surface has every undirected edge exactly twice, once each way.
    let mut edges: Vec<(u32, u32, bool)> = mesh
        .triangles
        .iter()
        .flat_map(|t| {
            let w = t.map(|i| welded[i as usize]);
            [(w[0], w[1]), (w[1], w[2]), (w[2], w[0])]
        })
        .map(|(a, b)| (a.min(b), a.max(b), a < b))
        .collect();
    edges.par_sort_unstable();
    let paired = edges.chunks(2).all(|pair| {
        pair.len() == 2 && pair[0].0 != pair[0].1 && (pair[0].0, pair[0].1) == (pair[1].0, pair[1].1) && pair[0].2 != pair[1].2
    });
    // The chunks must also not split a run of three or more equal edges.
    let no_triples = edges.windows(3).all(|w| (w[0].0, w[0].1) != (w[2].0, w[2].1));
    paired && no_triples && signed_volume(mesh) > 0.0
}

/// V = Σ p0 · (p1 × p2) / 6 over the triangles (divergence theorem).
fn signed_volume(mesh: &TriMesh) -> f64 {
    mesh.triangles
        .par_iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| mesh.positions[i as usize].as_dvec3());
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}
