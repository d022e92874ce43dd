//! Mesh topology: consumes a mesh; produces, once, its welded connectivity —
//! the welded id of every vertex (bitwise-equal positions, −0 as +0) and
//! every triangle side sorted by the welded edge it runs along. The
//! closed-solid test (`solid`) and the edge graph (`edges`) both read it, so
//! a mesh is welded and its sides sorted once.

use super::mesh::TriMesh;
use super::normals::weld_positions;
use rayon::prelude::*;

/// One side a → b of a triangle, on the welded edge (lo, hi).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Side {
    /// The smaller and larger welded id of the ends.
    pub lo: u32,
    pub hi: u32,
    /// The triangle, and its two mesh vertices in winding order.
    pub face: u32,
    pub a: u32,
    pub b: u32,
}

/// The welded connectivity of one mesh.
#[derive(Clone, Debug, Default)]
pub struct Topology {
    /// The welded id of every mesh vertex.
    pub welded: Vec<u32>,
    /// Every side whose ends weld apart, sorted by (lo, hi, face, a, b):
    /// the sides along one edge form a run.
    pub sides: Vec<Side>,
    /// Some side has both ends welded together (a degenerate triangle).
    pub has_degenerate_side: bool,
}

impl Topology {
    /// Welds `mesh` and sorts its triangle sides.
    pub fn new(mesh: &TriMesh) -> Topology {
        let (welded, _) = weld_positions(&mesh.positions);
        let mut has_degenerate_side = false;
        let mut sides = Vec::with_capacity(mesh.triangles.len() * 3);
        for (f, t) in mesh.triangles.iter().enumerate() {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                let (wa, wb) = (welded[a as usize], welded[b as usize]);
                if wa == wb {
                    has_degenerate_side = true;
                } else {
                    sides.push(Side { lo: wa.min(wb), hi: wa.max(wb), face: f as u32, a, b });
                }
            }
        }
        sides.par_sort_unstable();
        Topology { welded, sides, has_degenerate_side }
    }

    /// The runs of sides that share one welded edge, in edge order.
    pub fn edges(&self) -> impl Iterator<Item = &[Side]> {
        self.sides.chunk_by(|x, y| (x.lo, x.hi) == (y.lo, y.hi))
    }

    /// True when side `s` runs from the lower welded id to the higher.
    pub fn runs_up(&self, s: &Side) -> bool {
        self.welded[s.a as usize] == s.lo
    }
}
