//! Model statistics: what `chiaro info MODEL` prints.
//!
//! Consumes a `TriMesh`; produces a `MeshInfo`: counts, bounds, attributes,
//! materials, and the topology of the surface with its defects. Topology is
//! computed on *welded* vertices: positions equal up to a tiny tolerance
//! (`WELD_TOLERANCE` of the model's size) are one vertex, so a mesh split at
//! UV or normal seams, or an STL triangle soup, is seen as one connected
//! surface. The tolerance is needed: CAD exporters write the same corner as
//! 0.0 in one facet and −2.7e-16 in the next, and bit-exact welding would
//! report hundreds of false boundary edges (as on featuretype.STL).
//!
//! Nothing is O(n²): welding partitions packed grid cells by their hash,
//! edges are bucketed by their lower vertex (a counting sort), duplicates sort
//! the triangles' vertex sets, components use a union-find. A million
//! triangles take a few hundred milliseconds.

use crate::geometry::normals::hash_key;
use crate::geometry::partition::partition;
use crate::geometry::TriMesh;
use glam::{DVec3, Vec3};
use rayon::prelude::*;
use rustc_hash::FxHashMap;
use std::fmt;
use std::sync::atomic::{AtomicU32, Ordering};

/// Counts, bounds and topology of one mesh; `Display` prints the report.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshInfo {
    /// Vertex records (positions) in the mesh.
    pub vertices: usize,
    pub triangles: usize,
    /// Axis-aligned (min, max) of the positions; None for an empty mesh.
    pub bounds: Option<(Vec3, Vec3)>,
    pub has_normals: bool,
    pub has_uvs: bool,
    /// The names of the materials the file brings, in order (may be empty).
    pub materials: Vec<String>,
    /// Distinct positions (vertices after welding, see `weld_positions`).
    pub welded_vertices: usize,
    /// Distinct undirected edges between welded vertices.
    pub edges: usize,
    /// Connected pieces: triangles that share a welded vertex are connected.
    pub components: usize,
    /// V − E + F over the welded vertices that triangles use (2 for a sphere,
    /// 2 − 2g for one closed surface of genus g).
    pub euler_characteristic: i64,
    pub defects: Defects,
}

/// What is wrong with a surface, counted on welded vertices.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Defects {
    /// Triangles with a repeated (welded) vertex or exactly zero area.
    pub degenerate_triangles: usize,
    /// Triangles with the same 3 welded vertices as an earlier one, in any
    /// order or orientation.
    pub duplicate_triangles: usize,
    /// Edges used by exactly one triangle (holes, open borders).
    pub boundary_edges: usize,
    /// Edges used by more than two triangles.
    pub non_manifold_edges: usize,
    /// Edges shared by two triangles that traverse it in the same direction
    /// (inconsistent winding: one of the two faces is flipped).
    pub misoriented_edges: usize,
    /// Vertex records that no triangle uses.
    pub unused_vertices: usize,
}

impl MeshInfo {
    /// Closed and manifold: some triangle has an area, and every edge is
    /// shared by exactly two triangles.
    pub fn is_watertight(&self) -> bool {
        self.triangles > self.defects.degenerate_triangles && self.defects.boundary_edges == 0 && self.defects.non_manifold_edges == 0
    }
}

impl Defects {
    /// True when no defect of any kind was found.
    pub fn is_clean(&self) -> bool {
        *self == Defects::default()
    }
}

/// Computes the statistics of `mesh`. Indices must be in range (as every
/// importer guarantees).
pub fn mesh_info(mesh: &TriMesh) -> MeshInfo {
    let (welded, remap) = weld_positions(&mesh.positions);
    let tris: Vec<[u32; 3]> = mesh.triangles.iter().map(|t| t.map(|i| remap[i as usize])).collect();
    let edges = count_edges(welded.len(), &tris);
    let used_welded = count_used(welded.len(), &tris);
    let defects = Defects {
        degenerate_triangles: tris.iter().filter(|t| is_degenerate(&welded, t)).count(),
        duplicate_triangles: count_duplicates(&tris),
        boundary_edges: edges.boundary,
        non_manifold_edges: edges.non_manifold,
        misoriented_edges: edges.misoriented,
        unused_vertices: mesh.positions.len() - count_used(mesh.positions.len(), &mesh.triangles),
    };
    MeshInfo {
        vertices: mesh.positions.len(),
        triangles: mesh.triangles.len(),
        bounds: mesh.bounds(),
        has_normals: !mesh.normals.is_empty(),
        has_uvs: !mesh.uvs.is_empty(),
        materials: mesh.materials.iter().map(|m| m.name.clone()).collect(),
        welded_vertices: welded.len(),
        edges: edges.distinct,
        components: count_components(welded.len(), &tris),
        euler_characteristic: used_welded as i64 - edges.distinct as i64 + tris.len() as i64,
        defects,
    }
}

/// How close two positions must be to weld, relative to the diagonal of the
/// bounds: coordinates are rounded to a grid of this step times the diagonal.
pub const WELD_TOLERANCE: f64 = 1e-6;

/// Welds positions that round to the same point of a grid whose step is
/// `WELD_TOLERANCE` × the diagonal of the bounds (like trimesh's merge), so
/// exporter noise such as −2.7e-16 against 0 does not split a vertex. Returns
/// the distinct positions, in order of first appearance (each keeps the exact
/// value it first had), and for every input position its distinct index.
///
/// The positions are partitioned by a hash of their cell into buckets of
/// about `WELD_BUCKET_SIZE` (in input order), each bucket (small,
/// cache-resident, in parallel) finds the first position of each cell with
/// a hash map, and a prefix count numbers the first appearances.
pub fn weld_positions(positions: &[Vec3]) -> (Vec<Vec3>, Vec<u32>) {
    let n = positions.len();
    let key = grid_key(positions);
    let hash = |&k: &u64| hash_key([k as u32, (k >> 32) as u32, 0, 0]);
    let cells = partition(n, WELD_BUCKET_SIZE, MAX_WELD_BUCKET_BITS, |i| key(positions[i]), hash);
    // first[i]: the first position of i's cell (i itself when i is the first).
    let first: Vec<AtomicU32> = (0..n).into_par_iter().map(|_| AtomicU32::new(0)).collect();
    (0..cells.buckets()).into_par_iter().for_each(|b| {
        let mut firsts: FxHashMap<u64, u32> = FxHashMap::with_capacity_and_hasher(cells.bucket_len(b) / 4, Default::default());
        for &(k, i) in cells.bucket(b) {
            first[i as usize].store(*firsts.entry(k).or_insert(i), Ordering::Relaxed);
        }
    });
    let first: Vec<u32> = first.into_iter().map(AtomicU32::into_inner).collect();
    let is_first = |i: usize| first[i] as usize == i;
    // The welded index of a first appearance i: the first appearances before i.
    let chunks: Vec<usize> = (0..n).step_by(RANK_CHUNK).collect();
    let counts: Vec<u32> = chunks.par_iter().map(|&c| (c..(c + RANK_CHUNK).min(n)).filter(|&i| is_first(i)).count() as u32).collect();
    let bases = counts.iter().scan(0u32, |sum, &c| Some(std::mem::replace(sum, *sum + c)));
    let index: Vec<u32> = chunks
        .par_iter()
        .zip(bases.collect::<Vec<_>>())
        .flat_map_iter(|(&c, mut next)| {
            (c..(c + RANK_CHUNK).min(n)).map(move |i| {
                next += u32::from(is_first(i));
                next.wrapping_sub(1)
            })
        })
        .collect();
    let remap = first.par_iter().map(|&f| index[f as usize]).collect();
    let welded = (0..n).into_par_iter().filter(|&i| is_first(i)).map(|i| positions[i]).collect();
    (welded, remap)
}

/// Positions per chunk of the prefix count that numbers the welded positions.
const RANK_CHUNK: usize = 1 << 16;

/// Positions per weld bucket, and at most 2^10 buckets (so the partition
/// writes to few enough places at once to stay in cache).
const WELD_BUCKET_SIZE: usize = 4096;
const MAX_WELD_BUCKET_BITS: u32 = 10;

/// Bits per axis of a grid cell number: the grid has 1 / `WELD_TOLERANCE`
/// (< 2^21) cells along the diagonal, so a cell packs into one u64.
const CELL_BITS: u32 = 21;
const _: () = assert!(1.0 / WELD_TOLERANCE < (1u64 << CELL_BITS) as f64);

/// The grid cell of a position, (p − min) / step rounded per axis, packed.
/// Non-finite coordinates (never in an imported mesh) land on the border.
fn grid_key(positions: &[Vec3]) -> impl Fn(Vec3) -> u64 {
    let finite = positions.par_iter().filter(|p| p.is_finite()).map(|p| (p.as_dvec3(), p.as_dvec3()));
    let (lo, hi) = finite.reduce(|| (DVec3::INFINITY, DVec3::NEG_INFINITY), |a, b| (a.0.min(b.0), a.1.max(b.1)));
    let step = (hi - lo).length() * WELD_TOLERANCE;
    // One distinct point (or none): every position is in cell 0.
    let scale = if step.is_finite() && step > 0.0 { 1.0 / step } else { 0.0 };
    let max_cell = (1u64 << CELL_BITS) - 1;
    move |p: Vec3| {
        let q = (p.as_dvec3() - lo) * scale;
        // Rounds q ≥ 0 to nearest by truncating q + ½; `as` saturates and
        // maps NaN to 0: no panic on any input.
        let cell = |c: f64| ((c + 0.5) as u64).min(max_cell);
        cell(q.x) << (2 * CELL_BITS) | cell(q.y) << CELL_BITS | cell(q.z)
    }
}

/// Edge counts of a triangle list (self-edges of degenerate triangles skipped).
#[derive(Default)]
struct EdgeCounts {
    distinct: usize,
    boundary: usize,
    non_manifold: usize,
    misoriented: usize,
}

fn count_edges(n: usize, tris: &[[u32; 3]]) -> EdgeCounts {
    // Each directed triangle edge a → b is filed under its lower vertex as
    // (higher vertex << 1 | runs low → high): a counting sort by the lower
    // vertex, then a tiny sort per vertex, instead of one big sort.
    let edges = || tris.iter().flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])]).filter(|(a, b)| a != b);
    let mut start = vec![0usize; n + 1];
    for (a, b) in edges() {
        start[a.min(b) as usize + 1] += 1;
    }
    for v in 0..n {
        start[v + 1] += start[v];
    }
    let mut cursor = start.clone();
    let mut slots = vec![0u64; start[n]];
    for (a, b) in edges() {
        let lo = a.min(b) as usize;
        slots[cursor[lo]] = (a.max(b) as u64) << 1 | (a < b) as u64;
        cursor[lo] += 1;
    }
    let mut counts = EdgeCounts::default();
    for v in 0..n {
        let bucket = &mut slots[start[v]..start[v + 1]];
        bucket.sort_unstable();
        for run in bucket.chunk_by(|x, y| x >> 1 == y >> 1) {
            counts.distinct += 1;
            match run.len() {
                1 => counts.boundary += 1,
                2 if run[0] == run[1] => counts.misoriented += 1,
                2 => {}
                _ => counts.non_manifold += 1,
            }
        }
    }
    counts
}

/// Which of the `n` vertices some triangle uses.
fn used_flags(n: usize, tris: &[[u32; 3]]) -> Vec<bool> {
    let mut used = vec![false; n];
    for &i in tris.iter().flatten() {
        used[i as usize] = true;
    }
    used
}

/// How many of the `n` vertices some triangle uses.
fn count_used(n: usize, tris: &[[u32; 3]]) -> usize {
    used_flags(n, tris).into_iter().filter(|&u| u).count()
}

/// A repeated vertex, or exactly zero area (computed in f64).
fn is_degenerate(positions: &[Vec3], t: &[u32; 3]) -> bool {
    if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
        return true;
    }
    let [a, b, c] = t.map(|i| positions[i as usize].as_dvec3());
    (b - a).cross(c - a) == DVec3::ZERO
}

/// Triangles whose vertex set already occurred.
fn count_duplicates(tris: &[[u32; 3]]) -> usize {
    let mut keys: Vec<[u32; 3]> = tris
        .iter()
        .map(|t| {
            let mut k = *t;
            k.sort_unstable();
            k
        })
        .collect();
    keys.par_sort_unstable();
    keys.chunk_by(|a, b| a == b).map(|run| run.len() - 1).sum()
}

/// Connected components of the used vertices (union-find with path halving).
fn count_components(n: usize, tris: &[[u32; 3]]) -> usize {
    let mut parent: Vec<u32> = (0..n as u32).collect();
    fn root(parent: &mut [u32], mut i: u32) -> u32 {
        while parent[i as usize] != i {
            let grand = parent[parent[i as usize] as usize];
            parent[i as usize] = grand;
            i = grand;
        }
        i
    }
    for t in tris {
        for (a, b) in [(t[0], t[1]), (t[0], t[2])] {
            let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
            // Attach the larger root to the smaller, so a root is its set's minimum.
            parent[ra.max(rb) as usize] = ra.min(rb);
        }
    }
    let used = used_flags(n, tris);
    (0..n as u32).filter(|&i| used[i as usize] && root(&mut parent, i) == i).count()
}

impl fmt::Display for MeshInfo {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let yes_no = |b: bool| if b { "yes" } else { "no" };
        writeln!(f, "triangles       {}", group(self.triangles))?;
        writeln!(f, "vertices        {} ({} distinct positions)", group(self.vertices), group(self.welded_vertices))?;
        match self.bounds {
            Some((lo, hi)) => {
                writeln!(f, "bounds          min {} max {}", vec3(lo), vec3(hi))?;
                writeln!(f, "size            {}", vec3(hi - lo))?;
            }
            None => writeln!(f, "bounds          (empty)")?,
        }
        writeln!(f, "normals         {}", yes_no(self.has_normals))?;
        writeln!(f, "uvs             {}", yes_no(self.has_uvs))?;
        let names: Vec<&str> = self.materials.iter().map(|n| if n.is_empty() { "(unnamed)" } else { n }).collect();
        match names.len() {
            0 => writeln!(f, "materials       0")?,
            n => writeln!(f, "materials       {}: {}", n, names.join(", "))?,
        }
        writeln!(f, "components      {}", group(self.components))?;
        writeln!(f, "edges           {} (Euler characteristic {})", group(self.edges), self.euler_characteristic)?;
        writeln!(f, "watertight      {}", yes_no(self.is_watertight()))?;
        self.defects.fmt(f)
    }
}

impl fmt::Display for Defects {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_clean() {
            return writeln!(f, "defects         none");
        }
        writeln!(f, "defects")?;
        let rows = [
            ("degenerate triangles", self.degenerate_triangles),
            ("duplicate triangles", self.duplicate_triangles),
            ("boundary edges", self.boundary_edges),
            ("non-manifold edges", self.non_manifold_edges),
            ("misoriented edges", self.misoriented_edges),
            ("unused vertices", self.unused_vertices),
        ];
        for (name, count) in rows {
            writeln!(f, "  {name:<22}{}", group(count))?;
        }
        Ok(())
    }
}

/// 1234567 → "1,234,567".
fn group(n: usize) -> String {
    let digits: Vec<char> = n.to_string().chars().collect();
    let groups: Vec<String> = digits.rchunks(3).rev().map(|g| g.iter().collect::<String>()).collect();
    groups.join(",")
}

/// A point or size with at most 4 decimals, e.g. "(-72.1709, 0, 48.02)".
fn vec3(v: Vec3) -> String {
    let c = |x: f32| {
        let s = format!("{:.4}", x);
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" {
            "0".to_string()
        } else {
            s.to_string()
        }
    };
    format!("({}, {}, {})", c(v.x), c(v.y), c(v.z))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Welding by one pass over the positions with one hash map: the meaning
    /// `weld_positions` must keep.
    fn weld_serially(positions: &[Vec3]) -> (Vec<Vec3>, Vec<u32>) {
        let key = grid_key(positions);
        let (mut welded, mut index) = (Vec::new(), std::collections::HashMap::new());
        let remap = positions
            .iter()
            .map(|&p| {
                *index.entry(key(p)).or_insert_with(|| {
                    welded.push(p);
                    welded.len() as u32 - 1
                })
            })
            .collect();
        (welded, remap)
    }

    #[test]
    fn welding_in_parallel_gives_the_positions_and_indices_of_one_serial_pass() {
        // A soup of several parts' worth of corners: each of 40k points
        // appears about 6 times, in scattered order, some copies off by
        // noise far below the tolerance, a few by far more.
        let n = 250_000;
        let mut state = 12345u64;
        let mut next = || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 33) as u32
        };
        let points: Vec<Vec3> = (0..40_000).map(|_| Vec3::new(next() as f32, next() as f32, next() as f32) / 2e6).collect();
        let positions: Vec<Vec3> = (0..n)
            .map(|_| {
                let p = points[next() as usize % points.len()];
                match next() % 10 {
                    0 => p + Vec3::splat(1e-4),
                    1 => p + Vec3::new(0.0, 0.01, 0.0),
                    _ => p,
                }
            })
            .collect();
        let (welded, remap) = weld_positions(&positions);
        assert_eq!((welded, remap), weld_serially(&positions));
    }
}
