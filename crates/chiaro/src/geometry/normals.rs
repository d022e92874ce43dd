//! Vertex normals and position welding.
//!
//! Consumes a `TriMesh` (positions, CCW triangles, optional normals and UVs)
//! and a `NormalMode` (+ an optional crease angle); produces a `TriMesh` with
//! one unit normal per vertex. Triangle order, UVs and materials are kept.
//!
//! Adjacency is by *position*: vertices whose positions are bitwise equal
//! (−0 counts as +0) are welded for averaging, so UV seams and STL's unshared
//! vertices still average across; each vertex keeps its own UV. Vertices are
//! only ever split (by `Flat` and by a crease angle), never merged.
//!
//! Patch surfaces can also weld by *sheet* (`compute_normals_by_sheet`), so
//! surfaces that only touch at a point are not averaged together.
//!
//! Cost: one hash-partitioned parallel sort of the positions, then linear
//! passes (the crease test is quadratic in the faces around one position
//! only). 1 M triangles take about 0.1–0.5 s in a release build.

use crate::geometry::mesh::TriMesh;
use crate::geometry::partition::partition;
use crate::scene::NormalMode;
use glam::Vec3;
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::atomic::{AtomicU32, Ordering};

/// The normal given where none is defined: an isolated zero-area triangle,
/// a vertex no triangle uses. Unit length, so shading never sees NaN.
pub const FALLBACK_NORMAL: Vec3 = Vec3::Y;

/// Marks "no vertex yet" in index chains.
const NO_VERTEX: u32 = u32::MAX;

/// Welding sorts buckets of about this many vertices (they stay in cache).
const WELD_BUCKET_SIZE: usize = 256;

/// At most 2^16 weld buckets (a 0.5 MB offset table).
const MAX_WELD_BUCKET_BITS: u32 = 16;

/// How the faces around a vertex are weighted in the mean.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Weighting {
    /// Eq. 8: every face counts once.
    Unit,
    /// Weighted by the face's area.
    Area,
    /// Weighted by the face's corner angle at the vertex.
    Angle,
}

/// Vertex normals for `mesh` by `mode`.
///
/// - `Flat`: every triangle gets its own 3 vertices with its face normal.
/// - `Average`, `Area`, `Angle`: the (weighted) mean of the unit face normals
///   around each welded position, normalised. With `crease_angle_deg`, a
///   corner only averages the faces whose normal is within that angle of its
///   own face's normal, and vertices split where corners disagree.
/// - `File`, `Exact`: the mesh's own normals, re-normalised; zero or
///   non-finite ones are replaced by `Average` normals. Without normals the
///   mesh falls back to `Average` (with the crease angle).
///
/// Zero-area faces weigh nothing; a vertex with no usable face gets
/// `FALLBACK_NORMAL`. Precondition: triangle indices are in range
/// (`shapes::check_mesh` checks meshes read from files).
pub fn compute_normals(mesh: &TriMesh, mode: NormalMode, crease_angle_deg: Option<f32>) -> TriMesh {
    compute_normals_by_sheet(mesh, mode, crease_angle_deg, None)
}

/// `compute_normals`, but vertices weld only where they share a position
/// *and* a sheet id (`sheets[v]`, see `normal_sheets`): surfaces that merely
/// touch at a point, like the teapot's handle ending on its body, do not
/// average across. `None` (or a list of the wrong length) welds by position.
pub fn compute_normals_by_sheet(mesh: &TriMesh, mode: NormalMode, crease_angle_deg: Option<f32>, sheets: Option<&[u32]>) -> TriMesh {
    let crease_cos = crease_angle_deg.filter(|deg| deg.is_finite()).map(|deg| deg.clamp(0.0, 180.0).to_radians().cos());
    let sheets = sheets.filter(|s| s.len() == mesh.positions.len());
    let weighting = match mode {
        NormalMode::Flat => return flat_normals(mesh),
        NormalMode::File | NormalMode::Exact => return keep_normals(mesh, crease_cos, sheets),
        NormalMode::Average => Weighting::Unit,
        NormalMode::Area => Weighting::Area,
        NormalMode::Angle => Weighting::Angle,
    };
    smooth_normals(mesh, weighting, crease_cos, sheets)
}

/// Every triangle gets its own three vertices carrying its unit face normal.
fn flat_normals(mesh: &TriMesh) -> TriMesh {
    let has_uvs = mesh.uvs.len() == mesh.positions.len() && !mesh.uvs.is_empty();
    let has_colors = mesh.colors.len() == mesh.positions.len() && !mesh.colors.is_empty();
    let mut out = TriMesh::with_tags_of(mesh);
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let n = mesh.face_normal_area2(t).normalize_or(FALLBACK_NORMAL);
        let base = out.positions.len() as u32;
        for &v in tri {
            out.positions.push(mesh.positions[v as usize]);
            out.normals.push(n);
            if has_uvs {
                out.uvs.push(mesh.uvs[v as usize]);
            }
            if has_colors {
                out.colors.push(mesh.colors[v as usize]);
            }
        }
        out.triangles.push([base, base + 1, base + 2]);
    }
    out
}

/// `File` / `Exact`: keep the mesh's normals, repairing the unusable ones.
fn keep_normals(mesh: &TriMesh, crease_cos: Option<f32>, sheets: Option<&[u32]>) -> TriMesh {
    if mesh.normals.len() != mesh.positions.len() || mesh.normals.is_empty() {
        return smooth_normals(mesh, Weighting::Unit, crease_cos, sheets);
    }
    let mut out = mesh.clone();
    let mut any_bad = false;
    for n in &mut out.normals {
        let unit = n.normalize_or_zero();
        any_bad |= unit == Vec3::ZERO;
        *n = unit;
    }
    if any_bad {
        let (welded, groups) = weld_vertices(&mesh.positions, sheets);
        let faces = face_data(mesh, Weighting::Unit);
        let by_position = position_normals(mesh, &faces, &welded, groups);
        for (v, n) in out.normals.iter_mut().enumerate() {
            if *n == Vec3::ZERO {
                *n = by_position[welded[v] as usize];
            }
        }
    }
    out
}

/// `Average` / `Area` / `Angle`, with or without a crease angle.
fn smooth_normals(mesh: &TriMesh, weighting: Weighting, crease_cos: Option<f32>, sheets: Option<&[u32]>) -> TriMesh {
    let (welded, groups) = weld_vertices(&mesh.positions, sheets);
    let faces = face_data(mesh, weighting);
    match crease_cos {
        None => {
            let by_position = position_normals(mesh, &faces, &welded, groups);
            let mut out = mesh.clone();
            out.normals = welded.iter().map(|&g| by_position[g as usize]).collect();
            out
        }
        Some(cos_max) => {
            let adjacency = CornerAdjacency::new(mesh, &faces, &welded, groups);
            let corner_normals: Vec<Vec3> =
                (0..mesh.triangles.len() * 3).into_par_iter().map(|c| crease_corner_normal(c, &faces, &adjacency, cos_max)).collect();
            split_vertices(mesh, &corner_normals)
        }
    }
}

/// Per triangle: its unit normal (zero when degenerate) and its 3 corner weights.
struct FaceData {
    unit_normals: Vec<Vec3>,
    corner_weights: Vec<[f32; 3]>,
}

fn face_data(mesh: &TriMesh, weighting: Weighting) -> FaceData {
    let (unit_normals, corner_weights) = mesh.triangles.par_iter().map(|tri| face_and_weights(mesh, tri, weighting)).unzip();
    FaceData { unit_normals, corner_weights }
}

/// n = (b − a) × (c − a); area = |n| / 2; the corner angle at a is
/// atan2(|e1 × e2|, e1 · e2) with e1, e2 the edges leaving a.
fn face_and_weights(mesh: &TriMesh, tri: &[u32; 3], weighting: Weighting) -> (Vec3, [f32; 3]) {
    let [a, b, c] = tri.map(|i| mesh.positions[i as usize]);
    let cross = (b - a).cross(c - a);
    let unit = cross.normalize_or_zero();
    if unit == Vec3::ZERO {
        return (Vec3::ZERO, [0.0; 3]);
    }
    let weights = match weighting {
        Weighting::Unit => [1.0; 3],
        Weighting::Area => [0.5 * cross.length(); 3],
        Weighting::Angle => {
            let angle = |p: Vec3, q: Vec3, r: Vec3| {
                let (e1, e2) = (q - p, r - p);
                e1.cross(e2).length().atan2(e1.dot(e2))
            };
            [angle(a, b, c), angle(b, c, a), angle(c, a, b)]
        }
    };
    (unit, weights)
}

/// One normal per welded position: normalize(Σ w_f · n_f) over its corners.
fn position_normals(mesh: &TriMesh, faces: &FaceData, welded: &[u32], groups: usize) -> Vec<Vec3> {
    let mut sums = vec![Vec3::ZERO; groups];
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let n = faces.unit_normals[t];
        for (k, &v) in tri.iter().enumerate() {
            sums[welded[v as usize] as usize] += faces.corner_weights[t][k] * n;
        }
    }
    sums.into_par_iter().map(|s| s.normalize_or(FALLBACK_NORMAL)).collect()
}

/// The welded group of every corner (3·t + k), and the corners around
/// each group in CSR form.
struct CornerAdjacency {
    group: Vec<u32>,
    offsets: Vec<u32>,
    corners: Vec<u32>,
}

impl CornerAdjacency {
    /// Corners of zero-area faces weigh nothing, so they are left out of
    /// the lists (in an extra group no one asks for): a point where many
    /// degenerate faces meet costs nothing, instead of its degree squared.
    fn new(mesh: &TriMesh, faces: &FaceData, welded: &[u32], groups: usize) -> Self {
        let group: Vec<u32> = mesh.triangles.iter().flat_map(|t| t.map(|v| welded[v as usize])).collect();
        let listed: Vec<u32> =
            group.iter().enumerate().map(|(c, &g)| if faces.unit_normals[c / 3] == Vec3::ZERO { groups as u32 } else { g }).collect();
        let (offsets, corners) = group_members(&listed, groups + 1);
        CornerAdjacency { group, offsets, corners }
    }

    fn around(&self, group: usize) -> &[u32] {
        &self.corners[self.offsets[group] as usize..self.offsets[group + 1] as usize]
    }
}

/// n_c = normalize(Σ w_f · n_f) over the faces f around c's position with
/// n_f · n_own ≥ cos(crease). A corner of a zero-area face takes all faces.
fn crease_corner_normal(c: usize, faces: &FaceData, adjacency: &CornerAdjacency, cos_max: f32) -> Vec3 {
    let own = faces.unit_normals[c / 3];
    let group = adjacency.group[c] as usize;
    let (mut within, mut all) = (Vec3::ZERO, Vec3::ZERO);
    for &other in adjacency.around(group) {
        let (t, k) = (other as usize / 3, other as usize % 3);
        let n = faces.unit_normals[t];
        let weighted = faces.corner_weights[t][k] * n;
        all += weighted;
        if n.dot(own) >= cos_max {
            within += weighted;
        }
    }
    let sum = if own == Vec3::ZERO { all } else { within };
    sum.normalize_or(FALLBACK_NORMAL)
}

/// Rebuilds the vertices so that every corner carries its own normal: one
/// output vertex per distinct (input vertex, normal) pair, in corner order.
fn split_vertices(mesh: &TriMesh, corner_normals: &[Vec3]) -> TriMesh {
    let has_uvs = mesh.uvs.len() == mesh.positions.len() && !mesh.uvs.is_empty();
    let has_colors = mesh.colors.len() == mesh.positions.len() && !mesh.colors.is_empty();
    let mut out = TriMesh::with_tags_of(mesh);
    // first_copy[v]: the first output vertex made from v; next_copy chains the others.
    let mut first_copy = vec![NO_VERTEX; mesh.positions.len()];
    let mut next_copy: Vec<u32> = Vec::with_capacity(mesh.positions.len());
    out.triangles.reserve(mesh.triangles.len());
    out.positions.reserve(mesh.positions.len());
    out.normals.reserve(mesh.positions.len());
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let mut new_tri = [0u32; 3];
        for (k, &v) in tri.iter().enumerate() {
            let n = corner_normals[3 * t + k];
            let mut copy = first_copy[v as usize];
            let mut last = NO_VERTEX;
            while copy != NO_VERTEX && out.normals[copy as usize].to_array() != n.to_array() {
                last = copy;
                copy = next_copy[copy as usize];
            }
            if copy == NO_VERTEX {
                copy = out.positions.len() as u32;
                out.positions.push(mesh.positions[v as usize]);
                out.normals.push(n);
                if has_uvs {
                    out.uvs.push(mesh.uvs[v as usize]);
                }
                if has_colors {
                    out.colors.push(mesh.colors[v as usize]);
                }
                next_copy.push(NO_VERTEX);
                match last {
                    NO_VERTEX => first_copy[v as usize] = copy,
                    prev => next_copy[prev as usize] = copy,
                }
            }
            new_tri[k] = copy;
        }
        out.triangles.push(new_tri);
    }
    out
}

/// The weld key of a position: its bits, with −0 read as +0.
pub(crate) fn position_key(p: Vec3) -> [u32; 3] {
    p.to_array().map(|x| if x == 0.0 { 0 } else { x.to_bits() })
}

/// Welds bitwise-equal positions: returns the welded id of every vertex
/// (dense, 0..count) and the count. A parallel sort: O(n log n).
pub fn weld_positions(positions: &[Vec3]) -> (Vec<u32>, usize) {
    weld_vertices(positions, None)
}

/// Welds vertices whose positions are bitwise equal and, with `sheets`,
/// whose sheet ids are equal too. Returns (welded id per vertex, count).
///
/// A parallel partition by a hash of the key into buckets of about
/// `WELD_BUCKET_SIZE` vertices, then a sort of each bucket (small,
/// cache-resident, in parallel): O(n log b), cheaper than one big sort.
/// Ids follow the buckets, and the keys' order within each.
pub fn weld_vertices(positions: &[Vec3], sheets: Option<&[u32]>) -> (Vec<u32>, usize) {
    let n = positions.len();
    let key = |i: usize| {
        let [x, y, z] = position_key(positions[i]);
        [x, y, z, sheets.map_or(0, |s| s[i])]
    };
    let keys = partition(n, WELD_BUCKET_SIZE, MAX_WELD_BUCKET_BITS, key, |k| hash_key(*k));
    // Per bucket: its (key, vertex) sorted, and its count of distinct keys.
    let sorted: Vec<(Vec<(WeldKey, u32)>, u32)> = (0..keys.buckets())
        .into_par_iter()
        .map(|b| {
            let mut bucket: Vec<_> = keys.bucket(b).copied().collect();
            bucket.sort_unstable();
            let runs = bucket.chunk_by(|a, b| a.0 == b.0).count() as u32;
            (bucket, runs)
        })
        .collect();
    let bases: Vec<u32> = sorted.iter().scan(0u32, |sum, (_, runs)| Some(std::mem::replace(sum, *sum + runs))).collect();
    let ids: Vec<AtomicU32> = (0..n).into_par_iter().map(|_| AtomicU32::new(0)).collect();
    sorted.par_iter().zip(&bases).for_each(|((bucket, _), &base)| {
        for (id, run) in (base..).zip(bucket.chunk_by(|a, b| a.0 == b.0)) {
            run.iter().for_each(|&(_, i)| ids[i as usize].store(id, Ordering::Relaxed));
        }
    });
    let count = sorted.iter().map(|(_, runs)| *runs as usize).sum();
    (ids.into_iter().map(AtomicU32::into_inner).collect(), count)
}

/// A weld key: a position's bits and a sheet id.
type WeldKey = [u32; 4];

/// A 64-bit hash of a weld key: two multiply-xorshift rounds (splitmix64's finaliser).
pub(crate) fn hash_key(key: [u32; 4]) -> u64 {
    let mix = |mut h: u64| {
        h = (h ^ (h >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        h = (h ^ (h >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        h ^ (h >> 31)
    };
    let low = u64::from(key[0]) | (u64::from(key[1]) << 32);
    let high = u64::from(key[2]) | (u64::from(key[3]) << 32);
    mix(mix(low) ^ high)
}

/// The vertices of each welded group, in CSR form (offsets, members), each
/// group's members in index order.
fn group_members(welded: &[u32], groups: usize) -> (Vec<u32>, Vec<u32>) {
    let mut offsets = vec![0u32; groups + 1];
    for &g in welded {
        offsets[g as usize + 1] += 1;
    }
    for g in 0..groups {
        offsets[g + 1] += offsets[g];
    }
    let mut cursor = offsets.clone();
    let mut members = vec![0u32; welded.len()];
    for (v, &g) in welded.iter().enumerate() {
        members[cursor[g as usize] as usize] = v as u32;
        cursor[g as usize] += 1;
    }
    (offsets, members)
}

/// Sorts coincident vertices into *sheets* by their normals: at each
/// position, a vertex joins the first sheet whose first normal is within
/// `max_angle_deg` of its own, or starts a new sheet. Returns every vertex's
/// sheet index (0 wherever all twins agree). Normals are expected unit.
pub fn normal_sheets(positions: &[Vec3], normals: &[Vec3], max_angle_deg: f32) -> Vec<u32> {
    let cos_max = max_angle_deg.clamp(0.0, 180.0).to_radians().cos();
    let (welded, groups) = weld_positions(positions);
    let (offsets, members) = group_members(&welded, groups);
    let mut sheets = vec![0u32; positions.len()];
    let mut firsts: Vec<Vec3> = Vec::new();
    for g in 0..groups {
        firsts.clear();
        for &v in &members[offsets[g] as usize..offsets[g + 1] as usize] {
            let n = normals[v as usize];
            let sheet = firsts.iter().position(|first| first.dot(n) >= cos_max).unwrap_or_else(|| {
                firsts.push(n);
                firsts.len() - 1
            });
            sheets[v as usize] = sheet as u32;
        }
    }
    sheets
}

/// Averages the normals of coincident twins that lie on one sheet (agree
/// within `max_angle_deg`, see `normal_sheets`): every twin of a sheet gets
/// normalize(Σ its normals); twins on another sheet (a sharp seam) keep theirs.
pub fn unify_coincident_normals(mesh: &mut TriMesh, max_angle_deg: f32) {
    if mesh.normals.len() != mesh.positions.len() {
        return;
    }
    let sheets = normal_sheets(&mesh.positions, &mesh.normals, max_angle_deg);
    let (ids, count) = weld_vertices(&mesh.positions, Some(&sheets));
    let mut sums = vec![Vec3::ZERO; count];
    for (v, &id) in ids.iter().enumerate() {
        sums[id as usize] += mesh.normals[v];
    }
    for (v, n) in mesh.normals.iter_mut().enumerate() {
        *n = sums[ids[v] as usize].normalize_or(n.normalize_or(FALLBACK_NORMAL));
    }
}

/// Moves each position listed in `candidates` onto the first earlier
/// candidate within `tolerance` of it, so that nearly coincident vertices
/// become bitwise equal (and weld). A hash grid of cell size `tolerance`:
/// a neighbour within the tolerance lies in one of the 27 cells around.
pub fn snap_positions(positions: &mut [Vec3], candidates: &[u32], tolerance: f32) {
    if !(tolerance > 0.0 && tolerance.is_finite()) {
        return;
    }
    let cell_of = |p: Vec3| (p / tolerance).floor().to_array().map(|x| x as i64);
    let mut heads: HashMap<[i64; 3], u32> = HashMap::with_capacity(candidates.len());
    let mut next = vec![NO_VERTEX; positions.len()];
    for &i in candidates {
        let p = positions[i as usize];
        if !p.is_finite() {
            continue;
        }
        let cell = cell_of(p);
        match find_within(positions, &heads, &next, cell, p, tolerance) {
            Some(rep) => positions[i as usize] = positions[rep as usize],
            None => {
                next[i as usize] = heads.insert(cell, i).unwrap_or(NO_VERTEX);
            }
        }
    }
}

/// The first representative within `tolerance` of `p` in the 27 cells around `cell`.
fn find_within(positions: &[Vec3], heads: &HashMap<[i64; 3], u32>, next: &[u32], cell: [i64; 3], p: Vec3, tolerance: f32) -> Option<u32> {
    for dx in -1..=1 {
        for dy in -1..=1 {
            for dz in -1..=1 {
                let key = [cell[0].wrapping_add(dx), cell[1].wrapping_add(dy), cell[2].wrapping_add(dz)];
                let mut rep = heads.get(&key).copied().unwrap_or(NO_VERTEX);
                while rep != NO_VERTEX {
                    if positions[rep as usize].distance(p) <= tolerance {
                        return Some(rep);
                    }
                    rep = next[rep as usize];
                }
            }
        }
    }
    None
}
