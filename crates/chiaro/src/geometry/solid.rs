//! Closed solids: consumes a mesh; tells whether it bounds a volume with its
//! faces turned outwards — every edge (after welding coincident positions)
//! shared by exactly two triangles that run it in opposite directions, and a
//! positive signed volume. Seen from outside, such a mesh shows only its
//! front faces, so the renderer may skip its back faces.

use super::mesh::TriMesh;
use super::topology::Topology;
use rayon::prelude::*;

/// True when `mesh`, whose topology is `topology`, is a closed, consistently
/// oriented, outward-facing surface: a closed, oriented surface has every
/// welded edge run exactly twice, once each way.
pub fn is_closed_solid(mesh: &TriMesh, topology: &Topology) -> bool {
    if mesh.triangles.is_empty() || topology.has_degenerate_side {
        return false;
    }
    let paired = topology.edges().all(|run| run.len() == 2 && topology.runs_up(&run[0]) != topology.runs_up(&run[1]));
    paired && signed_volume(mesh) > 0.0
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
