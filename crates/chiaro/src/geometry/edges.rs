//! Mesh edges: consumes a mesh placed in the world; produces its unique
//! edges after welding bitwise-equal positions, each with the triangles that
//! share it and the angle between their faces. Feature, boundary and
//! silhouette edges are chosen from these (`pipeline::edges`).

use super::mesh::TriMesh;
use super::topology::{Side, Topology};
use glam::{Affine3A, Vec3};
use rayon::prelude::*;

/// No second triangle: the edge lies on the mesh's boundary.
pub const NO_FACE: u32 = u32::MAX;

/// How many triangles share an edge.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeKind {
    /// Two: the edge lies inside the surface.
    Interior,
    /// One: the edge is on the boundary of an open surface.
    Boundary,
    /// Three or more (the first two are kept).
    NonManifold,
}

/// One edge of the welded mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshEdge {
    /// A mesh vertex at each end (positions and clip coordinates are read there).
    pub ends: [u32; 2],
    /// The welded vertex ids of its ends, which link edges into chains.
    pub welded: [u32; 2],
    /// The triangles on either side (`NO_FACE` on a boundary).
    pub faces: [u32; 2],
    pub kind: EdgeKind,
    /// cos θ of the angle θ between the two faces' world normals (1: coplanar).
    pub cos_angle: f32,
    /// Whether its two triangles tessellate different model faces, where the
    /// mesh says (`TriMesh::face_ids`); None: the crease angle decides.
    pub between_faces: Option<bool>,
}

/// The edges of one mesh.
#[derive(Clone, Debug, Default)]
pub struct EdgeGraph {
    pub edges: Vec<MeshEdge>,
}

impl EdgeGraph {
    /// The edges of `mesh` (whose topology is `topology`), its face angles
    /// measured once it is placed by `world_from_object`.
    pub fn build(mesh: &TriMesh, topology: &Topology, world_from_object: &Affine3A) -> EdgeGraph {
        let normals: Vec<Vec3> = mesh
            .triangles
            .par_iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| world_from_object.transform_point3(mesh.positions[i as usize]));
                (b - a).cross(c - a).normalize_or_zero()
            })
            .collect();
        let edges = topology.edges().map(|run| edge_of(run, topology, &normals, &mesh.face_ids)).collect();
        EdgeGraph { edges }
    }
}

/// The edge shared by the triangle sides of `run` (all on one welded edge);
/// `face_ids` as `TriMesh::face_ids` (empty or one per triangle).
fn edge_of(run: &[Side], topology: &Topology, normals: &[Vec3], face_ids: &[u32]) -> MeshEdge {
    let first = run[0];
    let kind = match run.len() {
        1 => EdgeKind::Boundary,
        2 => EdgeKind::Interior,
        _ => EdgeKind::NonManifold,
    };
    let f1 = run.get(1).map_or(NO_FACE, |s| s.face);
    let cos_angle = if f1 == NO_FACE {
        1.0
    } else {
        let (n0, mut n1) = (normals[first.face as usize], normals[f1 as usize]);
        // Sides running the same way belong to faces wound oppositely: one is turned over.
        if topology.runs_up(&run[1]) == topology.runs_up(&first) {
            n1 = -n1;
        }
        if n0 == Vec3::ZERO || n1 == Vec3::ZERO {
            1.0
        } else {
            n0.dot(n1)
        }
    };
    let between_faces = match (face_ids.get(first.face as usize), face_ids.get(f1 as usize)) {
        (Some(a), Some(b)) => Some(a != b),
        _ => None,
    };
    let welded = |v: u32| topology.welded[v as usize];
    MeshEdge {
        ends: [first.a, first.b],
        welded: [welded(first.a), welded(first.b)],
        faces: [first.face, f1],
        kind,
        cos_angle,
        between_faces,
    }
}
