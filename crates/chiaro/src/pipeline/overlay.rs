//! Edge overlay, in two passes over the tiles. Visibility consumes a tile's
//! visibility buffer (triangle ids per sample) and decides each edge step
//! that falls in the tile: visible where every sample of its pixel shows
//! one of the edge's own triangles, nothing, or a surface whose depth plane
//! does not lie in front of the edge. Drawing then consumes the resolved linear pixels of a tile and
//! blends in the anti-aliased lines, visible ones solid and hidden ones
//! dashed or faint as asked.

use super::buffers::TileBuffers;
use super::edges::{ScreenEdges, Segment, HIDDEN, OUTSIDE, VISIBLE};
use super::tile::{TileRect, NO_TRIANGLE};
use super::triangle::ShadeInputs;
use crate::scene::{HiddenEdges, LineSettings};
use glam::{Vec2, Vec3};
use rayon::prelude::*;
use std::sync::atomic::Ordering;

/// A surface hides an edge point only when it is nearer than the point by
/// more than its own depth change over this many pixels (its depth plane is
/// extrapolated at most about a pixel to reach the point).
const DEPTH_SLOPE_PX: f32 = 1.5;
/// …and by more than this fraction of its depth (the rounding of z/w).
const DEPTH_RELATIVE: f32 = 1e-5;

/// Decides the visibility of every step of the tile's segments that lies
/// in the tile: step k of n is the point at t = (k + ½)/n.
pub fn decide_visibility<const N: usize>(inputs: &ShadeInputs, edges: &ScreenEdges, t: usize, rect: &TileRect, buf: &TileBuffers) {
    for &i in edges.bins.tile(t) {
        let s = &edges.segments[i as usize];
        let Some((t0, t1)) = param_range_in(s, rect) else { continue };
        let n = s.steps as f32;
        let k0 = (t0 * n - 0.5).floor().max(0.0) as u32;
        let k1 = ((t1 * n - 0.5).ceil() as u32).min(s.steps - 1);
        for k in k0..=k1 {
            let p = s.at((k as f32 + 0.5) / n);
            let (x, y) = (p.x.floor(), p.y.floor());
            if x < rect.x0 as f32 || y < rect.y0 as f32 || x >= rect.x1 as f32 || y >= rect.y1 as f32 {
                continue;
            }
            let slot = (((y as u32 - rect.y0) * rect.pitch + (x as u32 - rect.x0)) as usize) * N;
            let seen = (0..N).all(|q| shows_point(inputs, s, p, buf.ids[slot + q]));
            let state = if seen { VISIBLE } else { HIDDEN };
            edges.visibility[(s.first_step + k) as usize].store(state, Ordering::Relaxed);
        }
    }
}

/// Runs of at most this many steps are below what the test can tell apart.
const NOISE_STEPS: u32 = 2;

/// Settles runs of up to `NOISE_STEPS` steps — a hidden edge that reaches the
/// silhouette at a vertex seems to surface within the depth tolerance of it —
/// to the state of their neighbours: at a segment's ends that of the longer
/// run next to them, inside when the runs on both sides agree.
pub fn settle_short_runs(edges: &ScreenEdges) {
    edges.segments.par_iter().for_each_init(Vec::new, |runs: &mut Vec<(u8, u32, u32)>, s| {
        let cell = |k: u32| &edges.visibility[(s.first_step + k) as usize];
        runs.clear();
        for k in 0..s.steps {
            let state = cell(k).load(Ordering::Relaxed);
            match runs.last_mut() {
                Some(run) if run.0 == state => run.2 += 1,
                _ => runs.push((state, k, 1)),
            }
        }
        for i in 0..runs.len() {
            let (state, start, len) = runs[i];
            let before = i.checked_sub(1).map(|j| runs[j]);
            let after = runs.get(i + 1).copied();
            let settled = match (before, after) {
                (Some(b), Some(a)) if b.0 == a.0 => Some(b.0),
                (None, Some(a)) if a.2 > len => Some(a.0),
                (Some(b), None) if b.2 > len => Some(b.0),
                _ => None,
            };
            if let Some(to) = settled.filter(|&to| len <= NOISE_STEPS && state != OUTSIDE && to != OUTSIDE) {
                (start..start + len).for_each(|k| cell(k).store(to, Ordering::Relaxed));
                runs[i].0 = to;
            }
        }
    });
}

/// Whether a sample showing triangle `id` lets the edge point `p` be seen:
/// z_plane(p) = z0 + ∂z/∂x·(x − x0) + ∂z/∂y·(y − y0) (reversed depth: nearer
/// is greater) must not exceed z_p by more than the tolerance.
#[inline]
fn shows_point(inputs: &ShadeInputs, s: &Segment, p: Vec3, id: u32) -> bool {
    if id == NO_TRIANGLE {
        return true;
    }
    let tri = inputs.setup(id);
    if tri.draw == s.draw && (tri.tri == s.faces[0] || tri.tri == s.faces[1]) {
        return true;
    }
    let [x0, y0, ..] = tri.pixel_box();
    let z = tri.z_origin + tri.dz_dx * (p.x - x0 as f32) + tri.dz_dy * (p.y - y0 as f32);
    let tolerance = DEPTH_SLOPE_PX * (tri.dz_dx.abs() + tri.dz_dy.abs()) + DEPTH_RELATIVE * z.abs();
    p.z >= z - tolerance
}

/// The parameters t0..t1 of the segment's part inside the rectangle.
fn param_range_in(s: &Segment, rect: &TileRect) -> Option<(f32, f32)> {
    let (a, d) = (s.a.truncate(), (s.b - s.a).truncate());
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    let lo = Vec2::new(rect.x0 as f32, rect.y0 as f32);
    let hi = Vec2::new(rect.x1 as f32, rect.y1 as f32);
    for axis in 0..2 {
        if d[axis] == 0.0 {
            if a[axis] < lo[axis] || a[axis] > hi[axis] {
                return None;
            }
            continue;
        }
        let (u, v) = ((lo[axis] - a[axis]) / d[axis], (hi[axis] - a[axis]) / d[axis]);
        t0 = t0.max(u.min(v));
        t1 = t1.min(u.max(v));
    }
    (t0 <= t1).then_some((t0, t1))
}

/// Per pixel of a tile, how much the visible and the hidden lines cover it.
pub struct LineCoverage {
    visible: Vec<f32>,
    hidden: Vec<f32>,
}

impl LineCoverage {
    pub fn new(tile_px: u32) -> LineCoverage {
        let n = (tile_px * tile_px) as usize;
        LineCoverage { visible: vec![0.0; n], hidden: vec![0.0; n] }
    }
}

/// Dashes are this many line widths long, with gaps of `DASH_GAP`.
const DASH_ON: f32 = 6.0;
const DASH_GAP: f32 = 4.0;
/// A faint line's colour: this far from the edge colour towards the background.
const FAINT_MIX: f32 = 0.75;

/// A dash and the gap after it along a hidden line, in pixels (lines under
/// a pixel wide dash as if a pixel wide).
pub fn dash_lengths(settings: &LineSettings) -> (f32, f32) {
    let unit = settings.width.max(1.0);
    (DASH_ON * unit, DASH_GAP * unit)
}

/// The colour of hidden lines: the edge colour when dashed, part of the way
/// to `background` when faint.
pub fn hidden_line_color(settings: &LineSettings, background: Vec3) -> Vec3 {
    match settings.hidden {
        HiddenEdges::Faint => settings.color.lerp(background, FAINT_MIX),
        _ => settings.color,
    }
}

/// Blends the lines into the tile's linear RGB (`rgb`, rect-sized rows):
/// c ← c·(1 − α) + line·α, hidden lines first, α the coverage.
pub fn draw_lines(edges: &ScreenEdges, t: usize, rect: &TileRect, background: Vec3, rgb: &mut [f32], cov: &mut LineCoverage) {
    let width = (rect.x1 - rect.x0) as usize;
    let pixels = width * (rect.y1 - rect.y0) as usize;
    cov.visible[..pixels].fill(0.0);
    cov.hidden[..pixels].fill(0.0);
    let settings = &edges.settings;
    let dashes = settings.hidden == HiddenEdges::Dashed;
    let draw_hidden = settings.hidden != HiddenEdges::None;
    let (dash, gap) = dash_lengths(settings);
    for &i in edges.bins.tile(t) {
        let s = &edges.segments[i as usize];
        cover_segment(s, settings.width, rect, |x, y, u, alpha| {
            let k = ((u * s.steps as f32) as u32).min(s.steps - 1);
            let p = (y as usize - rect.y0 as usize) * width + (x - rect.x0) as usize;
            match edges.visibility[(s.first_step + k) as usize].load(Ordering::Relaxed) {
                VISIBLE => cov.visible[p] = cov.visible[p].max(alpha),
                HIDDEN if draw_hidden => {
                    let along = s.dash_start + u * s.length();
                    if !dashes || along.rem_euclid(dash + gap) < dash {
                        cov.hidden[p] = cov.hidden[p].max(alpha);
                    }
                }
                _ => {}
            }
        });
    }
    let color = settings.color;
    let hidden_color = hidden_line_color(settings, background);
    for p in 0..pixels {
        let (h, v) = (cov.hidden[p], cov.visible[p]);
        if h == 0.0 && v == 0.0 {
            continue;
        }
        let c = Vec3::from_slice(&rgb[p * 3..p * 3 + 3]);
        let c = c.lerp(hidden_color, h).lerp(color, v);
        rgb[p * 3..p * 3 + 3].copy_from_slice(&c.to_array());
    }
}

/// Calls `f(x, y, t, α)` for every pixel of `rect` near the segment: t is
/// the parameter of the nearest point q on it, α = clamp(w/2 + ½ − |c − q|, 0, 1)
/// the coverage of a line of width w (round ends) at the pixel centre c.
fn cover_segment(s: &Segment, width: f32, rect: &TileRect, mut f: impl FnMut(u32, u32, f32, f32)) {
    let reach = width * 0.5 + 0.5;
    let (a, d) = (s.a.truncate(), (s.b - s.a).truncate());
    let len2 = d.length_squared();
    let (lo, hi) = (a.min(a + d) - reach, a.max(a + d) + reach);
    let y0 = (lo.y.floor().max(rect.y0 as f32)) as u32;
    let y1 = (hi.y.ceil().min(rect.y1 as f32)) as u32;
    for y in y0..y1 {
        let cy = y as f32 + 0.5;
        // Where the band |n·(c − a)| ≤ reach crosses this row, within the box.
        let (mut x_lo, mut x_hi) = (lo.x, hi.x);
        if d.y.abs() > 1e-6 {
            let x_mid = a.x + (cy - a.y) * d.x / d.y;
            let half = reach * len2.sqrt() / d.y.abs();
            (x_lo, x_hi) = (x_lo.max(x_mid - half), x_hi.min(x_mid + half));
        }
        let x0 = x_lo.floor().max(rect.x0 as f32) as u32;
        let x1 = (x_hi.ceil().min(rect.x1 as f32)).max(x0 as f32) as u32;
        for x in x0..x1 {
            let c = Vec2::new(x as f32 + 0.5, cy);
            let t = if len2 > 0.0 { ((c - a).dot(d) / len2).clamp(0.0, 1.0) } else { 0.0 };
            let alpha = (reach - (c - (a + d * t)).length()).clamp(0.0, 1.0);
            if alpha > 0.0 {
                f(x, y, t, alpha);
            }
        }
    }
}

/// One polyline of a line drawing, in pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct LinePath {
    pub visible: bool,
    pub points: Vec<Vec2>,
}

/// The runs of equal visibility along the segments, joined into polylines
/// along each chain.
pub fn line_paths(edges: &ScreenEdges) -> Vec<LinePath> {
    let mut paths: Vec<LinePath> = Vec::new();
    for s in &edges.segments {
        let mut joins = !s.chain_start;
        let state = |k: u32| edges.visibility[(s.first_step + k) as usize].load(Ordering::Relaxed);
        let mut k = 0;
        while k < s.steps {
            let (run_state, start) = (state(k), k);
            while k < s.steps && state(k) == run_state {
                k += 1;
            }
            if run_state == OUTSIDE {
                continue;
            }
            let visible = run_state == VISIBLE;
            let point = |k: u32| if k == s.steps { s.b } else { s.at(k as f32 / s.steps as f32) }.truncate();
            let (p, q) = (point(start), point(k));
            match paths.last_mut() {
                Some(last) if joins && last.visible == visible && last.points.last() == Some(&p) => last.points.push(q),
                _ => paths.push(LinePath { visible, points: vec![p, q] }),
            }
            joins = true;
        }
    }
    paths
}
