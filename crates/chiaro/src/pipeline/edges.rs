//! Edges stage: consumes the draws' edge graphs and the vertex stage's clip
//! positions; produces the frame's screen segments — the chosen edges
//! (all, feature, silhouette, boundary), clipped to the view, projected to
//! pixels, linked into chains (dash phase, SVG paths), cut into steps of at
//! most a pixel whose visibility the tiles decide (`overlay`), and binned.

use super::bin::{bin_boxes, TileBins, TileGrid};
use super::vertex::DrawVertices;
use crate::frame::{Draw, Frame};
use crate::geometry::edges::{EdgeKind, MeshEdge};
use crate::scene::{EdgeModes, HiddenEdges, LineSettings, LineStyle};
use glam::{Vec3, Vec4};
use rayon::prelude::*;
use rustc_hash::FxHashMap;
use std::sync::atomic::AtomicU8;

/// A step's visibility, as the tile that holds it decided.
pub const HIDDEN: u8 = 0;
pub const VISIBLE: u8 = 1;
/// Outside the image: no tile holds it.
pub const OUTSIDE: u8 = 2;

/// No chain joint at this end (the segment was clipped there).
const NO_JOINT: u64 = u64::MAX;

/// One edge on the screen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Ends in pixels (x right, y down) with their depth z/w.
    pub a: Vec3,
    pub b: Vec3,
    pub draw: u32,
    /// The mesh triangles on either side (`NO_FACE` on a boundary).
    pub faces: [u32; 2],
    /// Its steps are `first_step .. first_step + steps` of `ScreenEdges::visibility`.
    pub first_step: u32,
    pub steps: u32,
    /// Arc length along its chain at `a`, in pixels.
    pub dash_start: f32,
    /// Does not continue the segment before it.
    pub chain_start: bool,
}

impl Segment {
    #[inline]
    pub fn length(&self) -> f32 {
        (self.b - self.a).truncate().length()
    }

    /// The point at parameter t (pixels and depth).
    #[inline]
    pub fn at(&self, t: f32) -> Vec3 {
        self.a + (self.b - self.a) * t
    }
}

/// The frame's edges on the screen.
pub struct ScreenEdges {
    pub segments: Vec<Segment>,
    pub bins: TileBins<u32>,
    /// Per step: `HIDDEN`, `VISIBLE` or `OUTSIDE`.
    pub visibility: Vec<AtomicU8>,
    pub settings: LineSettings,
    /// Line views without surfaces (wireframe) show every edge.
    pub test_visibility: bool,
}

/// Margin kept around the image when clipping, in pixels beyond the line's half width.
const CLIP_MARGIN_PX: f32 = 2.0;

/// Chooses, clips, bins and (with `chains`, or for dashes) links the
/// frame's edges; None when no draw has any.
pub fn prepare_edges(frame: &Frame, verts: &[DrawVertices], grid: &TileGrid, chains: bool) -> Option<ScreenEdges> {
    let settings = frame.lines;
    let (w, h) = (frame.target.width as f32, frame.target.height as f32);
    let margin = settings.width * 0.5 + CLIP_MARGIN_PX;
    let band = (1.0 + 2.0 * margin / w, 1.0 + 2.0 * margin / h);
    let cos_limit = settings.angle_deg.to_radians().cos();
    let mut pieces: Vec<(Segment, [u64; 2])> = Vec::new();
    for (d, (draw, v)) in frame.draws.iter().zip(verts).enumerate() {
        let Some(graph) = &draw.edges else { continue };
        let facing = if draw.edge_modes.contains(EdgeModes::SILHOUETTE) { front_faces(draw, v) } else { Vec::new() };
        let chosen: Vec<(Segment, [u64; 2])> = graph
            .edges
            .par_iter()
            .filter(|e| chosen(e, draw.edge_modes, cos_limit, &facing))
            .filter_map(|e| screen_segment(e, d as u32, v, band, (w, h)))
            .collect();
        pieces.extend(chosen);
    }
    if pieces.is_empty() {
        return None;
    }
    // Chains give dashes their phase and drawings their paths; else order is free.
    let mut segments =
        if chains || settings.hidden == HiddenEdges::Dashed { link_chains(pieces) } else { pieces.into_iter().map(|(s, _)| s).collect() };
    let mut steps = 0u32;
    let mut counted = segments.len();
    for (i, s) in segments.iter_mut().enumerate() {
        s.first_step = steps;
        s.steps = (s.length().ceil() as u32).max(1);
        match steps.checked_add(s.steps) {
            Some(next) => steps = next,
            None => {
                // More steps than a u32 counts: the rest are not drawn.
                counted = i;
                break;
            }
        }
    }
    segments.truncate(counted);
    let reach = settings.width * 0.5 + 1.0;
    let bins = bin_boxes(segments.len(), |i| pixel_box(&segments[i], reach, grid), |i| i as u32, grid);
    let test_visibility = settings.style != LineStyle::Wireframe;
    let initial = if test_visibility { OUTSIDE } else { VISIBLE };
    let visibility = (0..steps).map(|_| AtomicU8::new(initial)).collect();
    Some(ScreenEdges { segments, bins, visibility, settings, test_visibility })
}

/// Whether edge `e` is one of the kinds `modes` asks for (`facing`: each
/// face's side, for silhouettes). A feature edge is a boundary, a
/// non-manifold edge, or one between two model faces where the mesh names
/// them, else one whose faces meet at more than the crease angle.
fn chosen(e: &MeshEdge, modes: EdgeModes, cos_limit: f32, facing: &[bool]) -> bool {
    (modes.contains(EdgeModes::ALL))
        || (modes.contains(EdgeModes::BOUNDARY) && e.kind == EdgeKind::Boundary)
        || (modes.contains(EdgeModes::FEATURE) && (e.kind != EdgeKind::Interior || e.between_faces.unwrap_or(e.cos_angle < cos_limit)))
        || (modes.contains(EdgeModes::SILHOUETTE)
            && e.kind == EdgeKind::Interior
            && facing[e.faces[0] as usize] != facing[e.faces[1] as usize])
}

/// Per triangle, det[c0.xyw; c1.xyw; c2.xyw] > 0: it winds counter-clockwise
/// on the screen (y up), in front of or behind the eye alike; a mirroring
/// transform turns the sense.
fn front_faces(draw: &Draw, v: &DrawVertices) -> Vec<bool> {
    draw.mesh
        .triangles
        .par_iter()
        .map(|t| {
            let [c0, c1, c2] = t.map(|i| {
                let c = v.clip[i as usize];
                Vec3::new(c.x, c.y, c.w)
            });
            (c0.dot(c1.cross(c2)) > 0.0) != draw.flips_winding
        })
        .collect()
}

/// Edge `e` clipped to the view (near and far planes, the image widened by
/// `band`) and projected: x = (x/w + 1)·W/2, y = (1 − y/w)·H/2, z = z/w; with
/// its chain joints (draw and welded vertex) where it was not clipped.
fn screen_segment(e: &MeshEdge, draw: u32, v: &DrawVertices, band: (f32, f32), size: (f32, f32)) -> Option<(Segment, [u64; 2])> {
    let (c0, c1) = (v.clip[e.ends[0] as usize], v.clip[e.ends[1] as usize]);
    let (t0, t1) = clip_range(c0, c1, band)?;
    let project = |c: Vec4| {
        let inv_w = 1.0 / c.w;
        Vec3::new((c.x * inv_w + 1.0) * 0.5 * size.0, (1.0 - c.y * inv_w) * 0.5 * size.1, c.z * inv_w)
    };
    let joint = |t: f32, end: usize| if t == end as f32 { (draw as u64) << 32 | e.welded[end] as u64 } else { NO_JOINT };
    let (a, b) = (project(if t0 == 0.0 { c0 } else { c0.lerp(c1, t0) }), project(if t1 == 1.0 { c1 } else { c0.lerp(c1, t1) }));
    // Rounding at huge coordinates can leave an end off the band, or not finite: dropped.
    let inside = |p: Vec3| p.is_finite() && p.x.abs() <= 2.0 * (size.0 + size.1) && p.y.abs() <= 2.0 * (size.0 + size.1);
    if !(inside(a) && inside(b)) {
        return None;
    }
    let segment = Segment { a, b, draw, faces: e.faces, first_step: 0, steps: 0, dash_start: 0.0, chain_start: true };
    Some((segment, [joint(t0, 0), joint(t1, 1)]))
}

/// The part t0..t1 of c0 → c1 inside every plane d(c) ≥ 0 (Liang–Barsky:
/// d is linear along the segment, so it crosses 0 at t = d0 / (d0 − d1)).
fn clip_range(c0: Vec4, c1: Vec4, band: (f32, f32)) -> Option<(f32, f32)> {
    let planes = |c: Vec4| [c.w - c.z, c.z, band.0 * c.w - c.x, band.0 * c.w + c.x, band.1 * c.w - c.y, band.1 * c.w + c.y];
    let (d0, d1) = (planes(c0), planes(c1));
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for (a, b) in d0.into_iter().zip(d1) {
        if a < 0.0 && b < 0.0 {
            return None;
        }
        if a < 0.0 {
            t0 = t0.max(a / (a - b));
        } else if b < 0.0 {
            t1 = t1.min(a / (a - b));
        }
    }
    (t0 < t1).then_some((t0, t1))
}

/// Orders segments along chains — runs through joints shared by exactly two
/// segments — turning each to run on from the one before, and sets each
/// one's arc length from its chain's start. Chains start at open ends
/// first, then closed loops; otherwise the order of `pieces` is kept.
fn link_chains(mut pieces: Vec<(Segment, [u64; 2])>) -> Vec<Segment> {
    let links = joint_links(&pieces);
    let mut done = vec![false; pieces.len()];
    let mut out = Vec::with_capacity(pieces.len());
    for open_ends_first in [true, false] {
        for i in 0..pieces.len() {
            let [ja, jb] = pieces[i].1;
            let (la, lb) = (links.get(&ja), links.get(&jb));
            if done[i] || (open_ends_first && la.is_some() && lb.is_some()) {
                continue;
            }
            if open_ends_first && la.is_some() {
                flip(&mut pieces[i]);
            }
            let (mut cur, mut length) = (i, 0.0f32);
            loop {
                done[cur] = true;
                let (mut s, [_, end]) = pieces[cur];
                (s.dash_start, s.chain_start) = (length, cur == i);
                length += s.length();
                out.push(s);
                let Some(&[p, q]) = links.get(&end) else { break };
                let next = if p as usize == cur { q } else { p } as usize;
                if done[next] {
                    break;
                }
                if pieces[next].1[0] != end {
                    flip(&mut pieces[next]);
                }
                cur = next;
            }
        }
    }
    out
}

/// The joints shared by exactly two segments, each with those two.
fn joint_links(pieces: &[(Segment, [u64; 2])]) -> FxHashMap<u64, [u32; 2]> {
    let mut ends: Vec<(u64, u32)> =
        pieces.iter().enumerate().flat_map(|(i, (_, j))| [(j[0], i as u32), (j[1], i as u32)]).filter(|&(j, _)| j != NO_JOINT).collect();
    ends.par_sort_unstable();
    ends.chunk_by(|a, b| a.0 == b.0)
        .filter(|run| run.len() == 2 && run[0].1 != run[1].1)
        .map(|run| (run[0].0, [run[0].1, run[1].1]))
        .collect()
}

fn flip(piece: &mut (Segment, [u64; 2])) {
    let (s, j) = piece;
    std::mem::swap(&mut s.a, &mut s.b);
    j.swap(0, 1);
}

/// The pixels within `reach` of the segment, clamped to the image (inclusive box).
fn pixel_box(s: &Segment, reach: f32, grid: &TileGrid) -> Option<[u32; 4]> {
    let lo = s.a.truncate().min(s.b.truncate()) - reach;
    let hi = s.a.truncate().max(s.b.truncate()) + reach;
    let (w, h) = (grid.width as f32, grid.height as f32);
    if hi.x < 0.0 || hi.y < 0.0 || lo.x >= w || lo.y >= h {
        return None;
    }
    let clamp = |v: f32, max: f32| v.floor().clamp(0.0, max - 1.0) as u32;
    Some([clamp(lo.x, w), clamp(lo.y, h), clamp(hi.x, w), clamp(hi.y, h)])
}
