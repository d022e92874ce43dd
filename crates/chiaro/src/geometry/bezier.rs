//! Bicubic Bézier patches: evaluation, exact normals, tessellation, and the
//! readers of the two classic patch formats.
//!
//! Consumes a patch file (the Newell teaset format or the `.bpt` format, told
//! apart by content) or a list of `BezierPatch`es; produces a `TriMesh` with
//! exact unit normals, per-patch (u, v) texture coordinates and CCW winding.
//!
//! A file is taken as written: no axis is turned (the Newell teaset and the
//! Holmes `.bpt` teapot are z-up; `rotation = [-90, 0, 0]` stands them up,
//! and `shape = "teapot"` does it for the built-in teapot).

use crate::geometry::mesh::TriMesh;
use crate::geometry::normals::{normal_sheets, snap_positions, unify_coincident_normals, FALLBACK_NORMAL};
use crate::{Error, Result};
use glam::{Vec2, Vec3};
use std::path::Path;

/// Coincident patch-boundary vertices closer than this fraction of the
/// bounds' diagonal are snapped together (float evaluation differs by ~1e-7).
pub const WELD_TOLERANCE_REL: f32 = 1e-6;

/// Exact normals of coincident vertices on two patches are averaged when
/// they agree within this angle; a sharper seam keeps both.
pub const SEAM_AGREE_DEG: f32 = 30.0;

/// ∂u × ∂v shorter than this fraction of |∂u| |∂v| (or of the patch size²)
/// counts as degenerate: the sine of the angle between the tangents.
const DEGENERATE_REL: f32 = 1e-6;

/// Parameter steps tried, in turn, to find a normal near a degenerate point.
const NUDGE_STEPS: [f32; 3] = [1e-4, 1e-3, 1e-2];

/// The most patches a file may declare (the teapot has 32).
pub const MAX_PATCHES: usize = 1 << 20;

/// A bicubic Bézier patch: `points[4 * i + j]` is P_ij; u runs along i, v along j.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BezierPatch {
    pub points: [Vec3; 16],
}

/// Cubic Bernstein polynomials: B₀ = (1−t)³, B₁ = 3t(1−t)², B₂ = 3t²(1−t), B₃ = t³.
fn bernstein(t: f32) -> [f32; 4] {
    let s = 1.0 - t;
    [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t]
}

/// Quadratic Bernstein polynomials: (1−t)², 2t(1−t), t².
fn bernstein2(t: f32) -> [f32; 3] {
    let s = 1.0 - t;
    [s * s, 2.0 * t * s, t * t]
}

impl BezierPatch {
    /// Σᵢ Σⱼ wᵤ[i] wᵥ[j] P_ij for the given basis weights.
    fn combine(&self, wu: [f32; 4], wv: [f32; 4]) -> Vec3 {
        let mut sum = Vec3::ZERO;
        for (i, &a) in wu.iter().enumerate() {
            let row: Vec3 = (0..4).map(|j| wv[j] * self.points[4 * i + j]).sum();
            sum += a * row;
        }
        sum
    }

    /// P(u, v) = Σᵢ Σⱼ Bᵢ(u) Bⱼ(v) P_ij.
    pub fn evaluate(&self, u: f32, v: f32) -> Vec3 {
        self.combine(bernstein(u), bernstein(v))
    }

    /// The derivatives as hodographs, from differences of control points:
    /// ∂P/∂u = 3 Σᵢ₌₀..₂ Σⱼ Bᵢ²(u) Bⱼ(v) (P_i+1,j − P_ij), and alike for v.
    /// A collapsed row has exactly zero differences, so ∂u × ∂v is exactly
    /// zero there (summing Bⱼ'(v) P would leave rounding noise instead).
    pub fn derivatives(&self, u: f32, v: f32) -> (Vec3, Vec3) {
        let (bu, bv, bu2, bv2) = (bernstein(u), bernstein(v), bernstein2(u), bernstein2(v));
        let p = |i: usize, j: usize| self.points[4 * i + j];
        let (mut du, mut dv) = (Vec3::ZERO, Vec3::ZERO);
        for i in 0..4 {
            for j in 0..4 {
                if i < 3 {
                    du += (bu2[i] * bv[j]) * (p(i + 1, j) - p(i, j));
                }
                if j < 3 {
                    dv += (bu[i] * bv2[j]) * (p(i, j + 1) - p(i, j));
                }
            }
        }
        (3.0 * du, 3.0 * dv)
    }

    /// The edge length of the control points' bounding box (≥ tiny).
    fn size(&self) -> f32 {
        let (lo, hi) = self.points.iter().fold((self.points[0], self.points[0]), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        (hi - lo).max_element().max(f32::MIN_POSITIVE)
    }

    /// The unit normal n = normalize(∂u × ∂v). Where the patch is degenerate
    /// (a whole row of control points at one point: a pole), ∂u × ∂v vanishes;
    /// the normal is then taken at a parameter nudged towards the patch centre.
    /// Zero only for a patch that is degenerate everywhere.
    pub fn normal(&self, u: f32, v: f32) -> Vec3 {
        let size2 = self.size() * self.size();
        let normal_at = |u: f32, v: f32| {
            let (du, dv) = self.derivatives(u, v);
            let n = du.cross(dv);
            let min_length = DEGENERATE_REL * (du.length() * dv.length()).max(1e-6 * size2);
            (n.length() > min_length).then(|| n.normalize_or_zero())
        };
        let toward_centre = |t: f32, step: f32| if t < 0.5 { t + step } else { t - step };
        normal_at(u, v)
            .or_else(|| NUDGE_STEPS.iter().find_map(|&h| normal_at(toward_centre(u, h), toward_centre(v, h))))
            .unwrap_or(Vec3::ZERO)
    }
}

/// Tessellates every patch into `segments` × `segments` quads, 2 triangles
/// each, leaving out the zero-area ones at degenerate rows. Boundary vertices
/// that coincide across patches are snapped to one position (see
/// `WELD_TOLERANCE_REL`), and their exact normals averaged where they agree
/// within `SEAM_AGREE_DEG`. Winding: (a, b, c) follows ∂u × ∂v; when the
/// signed volume of the whole set is negative (as for the Newell data, whose
/// ∂u × ∂v points inwards) every triangle and normal is flipped, so closed
/// sets come out CCW seen from outside.
pub fn tessellate(patches: &[BezierPatch], segments: u32) -> TriMesh {
    let segments = segments.max(1);
    let mut mesh = TriMesh::default();
    let mut boundary = Vec::new();
    for patch in patches {
        push_patch_vertices(&mut mesh, &mut boundary, patch, segments);
    }
    if let Some((lo, hi)) = mesh.bounds() {
        snap_positions(&mut mesh.positions, &boundary, WELD_TOLERANCE_REL * lo.distance(hi));
    }
    for k in 0..patches.len() {
        push_patch_triangles(&mut mesh, k, segments);
    }
    orient_outward(&mut mesh);
    unify_coincident_normals(&mut mesh, SEAM_AGREE_DEG);
    without_unused_vertices(&mesh)
}

/// The sheets of a tessellation (see `normals::normal_sheets`): coincident
/// vertices whose exact normals agree within `SEAM_AGREE_DEG` share one.
/// Smooth normals weld by sheet, so a surface that only touches another
/// (the handle's and spout's ends on the teapot body) is not averaged with it.
pub fn patch_sheets(mesh: &TriMesh) -> Vec<u32> {
    normal_sheets(&mesh.positions, &mesh.normals, SEAM_AGREE_DEG)
}

/// The (segments + 1)² grid of one patch; notes which vertices lie on its border.
fn push_patch_vertices(mesh: &mut TriMesh, boundary: &mut Vec<u32>, patch: &BezierPatch, segments: u32) {
    for i in 0..=segments {
        for j in 0..=segments {
            let (u, v) = (i as f32 / segments as f32, j as f32 / segments as f32);
            if i == 0 || j == 0 || i == segments || j == segments {
                boundary.push(mesh.positions.len() as u32);
            }
            mesh.positions.push(patch.evaluate(u, v));
            mesh.normals.push(patch.normal(u, v));
            mesh.uvs.push(Vec2::new(u, v));
        }
    }
}

/// Two triangles per grid quad (a, b, c) + (a, c, d) with a = (i, j),
/// b = (i+1, j), c = (i+1, j+1), d = (i, j+1), skipping zero-area ones.
fn push_patch_triangles(mesh: &mut TriMesh, patch: usize, segments: u32) {
    let row = segments + 1;
    let base = patch as u32 * row * row;
    for i in 0..segments {
        for j in 0..segments {
            let a = base + i * row + j;
            let (b, c, d) = (a + row, a + row + 1, a + 1);
            for tri in [[a, b, c], [a, c, d]] {
                let [p, q, r] = tri.map(|k| mesh.positions[k as usize]);
                let area2 = (q - p).cross(r - p);
                if p != q && q != r && r != p && area2 != Vec3::ZERO {
                    mesh.triangles.push(tri);
                }
            }
        }
    }
}

/// V = Σ (a − o) · ((b − o) × (c − o)) / 6 about the bounds' centre o; when
/// negative, flips every triangle and normal.
fn orient_outward(mesh: &mut TriMesh) {
    let Some((lo, hi)) = mesh.bounds() else {
        return;
    };
    let o = 0.5 * (lo + hi);
    let volume: f32 = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| mesh.positions[i as usize] - o);
            a.dot(b.cross(c)) / 6.0
        })
        .sum();
    if volume < 0.0 {
        for t in &mut mesh.triangles {
            t.swap(1, 2);
        }
        for n in &mut mesh.normals {
            *n = -*n;
        }
    }
}

/// The mesh with the vertices no triangle uses removed (a degenerate row
/// leaves one unused vertex per patch), and any zero normal replaced.
fn without_unused_vertices(mesh: &TriMesh) -> TriMesh {
    let mut new_index = vec![u32::MAX; mesh.positions.len()];
    let mut out = TriMesh::default();
    for t in &mesh.triangles {
        let tri = t.map(|v| {
            if new_index[v as usize] == u32::MAX {
                new_index[v as usize] = out.positions.len() as u32;
                out.positions.push(mesh.positions[v as usize]);
                out.normals.push(mesh.normals[v as usize].normalize_or(FALLBACK_NORMAL));
                out.uvs.push(mesh.uvs[v as usize]);
            }
            new_index[v as usize]
        });
        out.triangles.push(tri);
    }
    out
}

/// The largest patch file read, in bytes.
pub const MAX_PATCH_FILE_BYTES: u64 = 64 << 20;

/// Reads a patch file (Newell or `.bpt`, see `parse_patches`).
pub fn read_patches(path: &Path) -> Result<Vec<BezierPatch>> {
    let limit = crate::files::Limit { bytes: MAX_PATCH_FILE_BYTES, name: "MAX_PATCH_FILE_BYTES" };
    let bytes = crate::files::read_limited(path, limit).map_err(|r| r.at(path))?;
    let text = String::from_utf8(bytes).map_err(|_| Error::file(path, "not a text patch file (invalid UTF-8)"))?;
    parse_patches(&text, path)
}

/// Parses patch text; `path` only names the file in errors.
///
/// - Newell format: the patch count; one line per patch with 16
///   comma-separated 1-based point indices; the point count; one `x,y,z`
///   line per point.
/// - `.bpt` format: the patch count; per patch a degree line `3 3` (only
///   bicubic patches are supported) and 16 lines `x y z`.
///
/// The format is told by the line after the count (commas: Newell). Blank
/// lines and lines starting with `#` are skipped. Errors name the line.
pub fn parse_patches(text: &str, path: &Path) -> Result<Vec<BezierPatch>> {
    let mut lines = Lines::new(text, path);
    let (line, count_text) = lines.next("the patch count")?;
    let count: usize = count_text.parse().map_err(|_| lines.error(line, format!("expected the patch count, found '{count_text}'")))?;
    if count == 0 || count > MAX_PATCHES {
        return Err(lines.error(line, format!("patch count {count} is not in 1..={MAX_PATCHES}")));
    }
    let patches = match lines.peek() {
        Some(next) if next.contains(',') => parse_newell(&mut lines, count)?,
        _ => parse_bpt(&mut lines, count)?,
    };
    lines.expect_end()?;
    Ok(patches)
}

/// Newell: `count` index lines, the point count, the points.
fn parse_newell(lines: &mut Lines, count: usize) -> Result<Vec<BezierPatch>> {
    let mut index_lines = Vec::with_capacity(count.min(1024));
    for k in 0..count {
        let (line, text) = lines.next(&format!("the 16 indices of patch {}", k + 1))?;
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        if fields.len() != 16 {
            return Err(lines.error(line, format!("patch {} has {} indices, expected 16", k + 1, fields.len())));
        }
        let mut indices = [0usize; 16];
        for (slot, field) in indices.iter_mut().zip(&fields) {
            *slot = field.parse().map_err(|_| lines.error(line, format!("'{field}' is not a point index")))?;
        }
        index_lines.push((line, indices));
    }
    let (line, text) = lines.next("the point count")?;
    let point_count: usize = text.parse().map_err(|_| lines.error(line, format!("expected the point count, found '{text}'")))?;
    let mut points = Vec::with_capacity(point_count.min(1 << 16));
    for _ in 0..point_count {
        let (line, text) = lines.next("a point x,y,z")?;
        points.push(lines.point(line, text.split(','))?);
    }
    let mut patches = Vec::with_capacity(index_lines.len());
    for (line, indices) in index_lines {
        let mut patch = BezierPatch { points: [Vec3::ZERO; 16] };
        for (slot, &index) in patch.points.iter_mut().zip(&indices) {
            if index == 0 || index > point_count {
                return Err(lines.error(line, format!("point index {index} is out of range 1..={point_count}")));
            }
            *slot = points[index - 1];
        }
        patches.push(patch);
    }
    Ok(patches)
}

/// `.bpt`: per patch a degree line and 16 points.
fn parse_bpt(lines: &mut Lines, count: usize) -> Result<Vec<BezierPatch>> {
    let mut patches = Vec::with_capacity(count.min(1024));
    for k in 1..=count {
        let (line, text) = lines.next(&format!("the degree line '3 3' of patch {k}"))?;
        let degrees: Vec<&str> = text.split_whitespace().collect();
        if degrees.len() != 2 || degrees.iter().any(|d| d.parse::<u32>().is_err()) {
            return Err(lines.error(line, format!("expected the degree line '3 3' of patch {k}, found '{text}'")));
        }
        if degrees != ["3", "3"] {
            return Err(lines.error(line, format!("patch {k} has degree {text}; only bicubic (3 3) patches are supported")));
        }
        let mut patch = BezierPatch { points: [Vec3::ZERO; 16] };
        for slot in &mut patch.points {
            let (line, text) = lines.next(&format!("a point 'x y z' of patch {k}"))?;
            *slot = lines.point(line, text.split_whitespace())?;
        }
        patches.push(patch);
    }
    Ok(patches)
}

/// The meaningful lines of a patch file, numbered from 1, with error helpers.
struct Lines<'a> {
    path: &'a Path,
    inner: std::iter::Peekable<Box<dyn Iterator<Item = (usize, &'a str)> + 'a>>,
    last_line: usize,
}

impl<'a> Lines<'a> {
    fn new(text: &'a str, path: &'a Path) -> Self {
        let meaningful = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim())).filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let inner: Box<dyn Iterator<Item = (usize, &'a str)> + 'a> = Box::new(meaningful);
        Lines { path, inner: inner.peekable(), last_line: text.lines().count() }
    }

    fn error(&self, line: usize, why: impl std::fmt::Display) -> Error {
        Error::file(self.path, format!("line {line}: {why}"))
    }

    fn peek(&mut self) -> Option<&'a str> {
        self.inner.peek().map(|&(_, l)| l)
    }

    /// The next line, or an "unexpected end" error saying what was expected.
    fn next(&mut self, expected: &str) -> Result<(usize, &'a str)> {
        let after = self.last_line + 1;
        self.inner.next().ok_or_else(|| self.error(after, format!("unexpected end of file, expected {expected}")))
    }

    fn expect_end(&mut self) -> Result<()> {
        match self.inner.next() {
            Some((line, text)) => Err(self.error(line, format!("unexpected content after the last patch: '{text}'"))),
            None => Ok(()),
        }
    }

    /// Three finite coordinates from `fields`.
    fn point<'f>(&self, line: usize, fields: impl Iterator<Item = &'f str>) -> Result<Vec3> {
        let fields: Vec<&str> = fields.map(str::trim).collect();
        if fields.len() != 3 {
            return Err(self.error(line, format!("expected 3 coordinates, found {}", fields.len())));
        }
        let mut xyz = [0.0f32; 3];
        for (slot, field) in xyz.iter_mut().zip(&fields) {
            *slot = field.parse().map_err(|_| self.error(line, format!("'{field}' is not a number")))?;
            if !slot.is_finite() {
                return Err(self.error(line, format!("coordinate '{field}' is not a finite number")));
            }
        }
        Ok(Vec3::from_array(xyz))
    }
}
