//! Shadow maps: the depth of the casters as one light sees them, rendered by
//! the depth pass it is given (chiaro's own rasteriser, `pipeline::depth`), then looked up with
//! percentage-closer filtering. A directional light gets one orthographic
//! map fitted to the casters (not to the view, so camera moves keep it); a point light gets a cube map whose
//! six faces are each cropped to where casters appear in them. Depth is kept
//! as distance along the face's axis, so biases are lengths in the world.

use crate::camera::{orthographic_reversed, perspective_reversed, Bounds};
use crate::frame::Draw;
use crate::memory::bytes_of;
use crate::Result;
use glam::{Mat4, Vec2, Vec3, Vec4};
use rayon::prelude::*;

/// Renders the casters' nearest depth (reversed: 1 near, 0 far or empty)
/// through `clip_from_world` onto a `width` × `height` map, rows top to
/// bottom; fails when the map would not fit the frame's memory budget.
pub type DepthPass<'a> = &'a mut dyn FnMut(Mat4, u32, u32) -> Result<Vec<f32>>;

/// One face of a map: a light view, its cropped projection and the depth.
struct Face {
    view_from_world: Mat4,
    /// Crop ∘ projection ∘ view: world → clip of the cropped window.
    clip_from_world: Mat4,
    width: u32,
    height: u32,
    /// Distance from the light per texel (perspective: from its position,
    /// so that depth changes across a surface as its slope to the light;
    /// orthographic: along the light's direction); +∞ where no caster is.
    depth: Vec<f32>,
    /// The least and greatest depth of each BLOCK × BLOCK block of texels
    /// (row-major, `blocks_x` a row): a filter box whose blocks are all
    /// beyond (or all nearer than) the reference needs no texel.
    block_min: Vec<f32>,
    block_max: Vec<f32>,
    blocks_x: usize,
    /// Perspective: the light's position.
    origin: Vec3,
    /// World size of a texel: `texel_at_1 · d` (perspective) or `texel_at_1` (orthographic).
    texel_at_1: f32,
    perspective: bool,
}

/// The map of one light: one face (directional) or up to six (point).
pub struct LightMap {
    /// Point lights: the light's position, and faces +x, −x, +y, −y, +z, −z (None: nothing there).
    position: Option<Vec3>,
    faces: Vec<Option<Face>>,
    /// PCF radius in texels.
    softness: f32,
}

/// Cube faces reach this many texels past 90° on every side, so a filter
/// near a face's edge still reads that face.
const FACE_MARGIN_TEXELS: f32 = 4.0;

impl LightMap {
    /// A directional light's map over `window` (`directional_window`);
    /// None: no caster is seen, nothing is in shadow.
    pub fn directional(window: Option<&DirectionalWindow>, softness: f32, depth: DepthPass) -> Result<LightMap> {
        let faces = vec![window.map(|w| directional_face(w, depth)).transpose()?];
        Ok(LightMap { position: None, faces, softness })
    }

    /// A point light's cube map over `windows` (`cube_windows`).
    pub fn point(windows: &CubeWindows, softness: f32, depth: DepthPass) -> Result<LightMap> {
        let faces = windows.faces.iter().map(|w| w.as_ref().map(|w| point_face(w, &mut *depth)).transpose()).collect::<Result<_>>()?;
        Ok(LightMap { position: Some(windows.light), faces, softness })
    }

    /// About the bytes faces of `texels` texels in all hold: the depth and
    /// the min/max of blocks of BLOCK × BLOCK texels (rounded up).
    pub fn bytes_for(texels: u64) -> u64 {
        (texels + 2 * texels.div_ceil((BLOCK * BLOCK) as u64) + 2 * 6 * BLOCK as u64) * 4
    }

    /// The bytes its faces hold.
    pub fn bytes(&self) -> u64 {
        self.faces.iter().flatten().map(Face::bytes).sum()
    }

    /// Fraction of the light reaching `p` (unit geometric normal `n` turned
    /// towards the light, `l` the unit vector to it): 1 lit, 0 in shadow.
    #[inline(always)]
    pub fn visibility(&self, p: Vec3, n: Vec3, l: Vec3) -> f32 {
        let face = match self.position {
            None => self.faces.first(),
            Some(light) => self.faces.get(cube_face(p - light)),
        };
        match face {
            Some(Some(face)) => face.lookup(p, n, l, self.softness),
            _ => 1.0,
        }
    }
}

/// The cube face whose axis is nearest to `d`: 0 +x, 1 −x, 2 +y, 3 −y, 4 +z, 5 −z.
fn cube_face(d: Vec3) -> usize {
    let a = d.abs();
    if a.x >= a.y && a.x >= a.z {
        if d.x >= 0.0 {
            0
        } else {
            1
        }
    } else if a.y >= a.z {
        if d.y >= 0.0 {
            2
        } else {
            3
        }
    } else if d.z >= 0.0 {
        4
    } else {
        5
    }
}

/// The box around every caster's bounds.
fn casters_box(casters: &[&Draw]) -> Option<Bounds> {
    casters.iter().filter_map(|d| d.bounds).reduce(Bounds::union)
}

/// Where a directional light's orthographic map lies: everything its depth
/// pass depends on besides the casters, so two equal windows over the same
/// casters give the same map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionalWindow {
    view: Mat4,
    clip_from_world: Mat4,
    width: u32,
    height: u32,
    near: f32,
    far: f32,
    texel: f32,
}

/// The window of a light travelling along `direction`: the light-space box
/// of the casters, `resolution` texels along its longer side. It does not
/// depend on the camera, so the map outlives camera moves (and does not
/// shimmer as the view turns); a close-up of a large scene may want a
/// higher resolution.
pub fn directional_window(casters: &[&Draw], direction: Vec3, resolution: u32) -> Option<DirectionalWindow> {
    let casters_box = casters_box(casters)?;
    let dir = direction.normalize_or_zero();
    let center = casters_box.center();
    let radius = (casters_box.max - casters_box.min).length() * 0.5 + 1e-3;
    let up = if dir.y.abs() < 0.99 { Vec3::Y } else { Vec3::X };
    let view = Mat4::look_at_rh(center - dir * 2.0 * radius, center, up);
    let to_view = |c: Vec3| view.transform_point3(c);
    let (lo, hi) = extent(casters_box.corners().map(to_view).iter().copied())?;
    let (x0, x1, y0, y1) = (lo.x, hi.x, lo.y, hi.y);
    if x0 >= x1 || y0 >= y1 {
        return None;
    }
    let texel = (x1 - x0).max(y1 - y0) / resolution as f32;
    let (width, height) = (((x1 - x0) / texel).ceil() as u32 + 4, ((y1 - y0) / texel).ceil() as u32 + 4);
    let (near, far) = ((-hi.z - 1e-3 * radius).max(1e-4), -lo.z + 1e-3 * radius);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let (w, h) = (width as f32 * texel, height as f32 * texel);
    let clip_from_view = orthographic_reversed(h, w / h, near, far);
    let shift = Mat4::from_translation(Vec3::new(-cx, -cy, 0.0));
    let clip_from_world = clip_from_view * shift * view;
    Some(DirectionalWindow { view, clip_from_world, width, height, near, far, texel })
}

impl DirectionalWindow {
    /// Texels of its map.
    pub fn texels(&self) -> u64 {
        self.width as u64 * self.height as u64
    }
}

fn directional_face(w: &DirectionalWindow, depth: DepthPass) -> Result<Face> {
    let (near, far) = (w.near, w.far);
    let depth = depth(w.clip_from_world, w.width, w.height)?
        .into_iter()
        .map(|z| if z > 0.0 { far - z * (far - near) } else { f32::INFINITY })
        .collect();
    Ok(Face::new(w.view, w.clip_from_world, (w.width, w.height), depth, Vec3::ZERO, w.texel, false))
}

fn extent(points: impl Iterator<Item = Vec3>) -> Option<(Vec3, Vec3)> {
    points.filter(|p| p.is_finite()).fold(None, |acc, p| match acc {
        None => Some((p, p)),
        Some((lo, hi)) => Some((lo.min(p), hi.max(p))),
    })
}

/// Axis and up vector of cube face `f`.
fn face_axes(f: usize) -> (Vec3, Vec3) {
    match f {
        0 => (Vec3::X, Vec3::NEG_Y),
        1 => (Vec3::NEG_X, Vec3::NEG_Y),
        2 => (Vec3::Y, Vec3::Z),
        3 => (Vec3::NEG_Y, Vec3::NEG_Z),
        4 => (Vec3::Z, Vec3::NEG_Y),
        _ => (Vec3::NEG_Z, Vec3::NEG_Y),
    }
}

/// Where the faces of a point light's cube map lie: `resolution` texels
/// per 90°, each face cropped to the casters' boxes seen from the light
/// (None: no caster in it). Everything the depth passes need, so their
/// size is known before any is rendered.
#[derive(Clone, Debug)]
pub struct CubeWindows {
    light: Vec3,
    faces: Vec<Option<CubeWindow>>,
}

#[derive(Clone, Copy, Debug)]
struct CubeWindow {
    light: Vec3,
    view: Mat4,
    clip_from_world: Mat4,
    width: u32,
    height: u32,
    near: f32,
    far: f32,
    /// tan of the face's half angle.
    half: f32,
    /// Texels across the whole (uncropped) face, and the crop's first column and last row end.
    full: f32,
    tx0: f32,
    ty1: f32,
}

impl CubeWindows {
    /// Texels of all faces.
    pub fn texels(&self) -> u64 {
        self.faces.iter().flatten().map(|w| w.width as u64 * w.height as u64).sum()
    }
}

/// The cube map windows of a point light at `light` over `casters`.
pub fn cube_windows(casters: &[&Draw], light: Vec3, resolution: u32, softness: f32) -> CubeWindows {
    let faces = match casters_box(casters) {
        Some(all) => (0..6).map(|f| cube_window(casters, all, (light, f), (resolution, softness))).collect(),
        None => Vec::new(),
    };
    CubeWindows { light, faces }
}

/// Window of face `f` of the cube map of a point light at `light`.
fn cube_window(casters: &[&Draw], all: Bounds, (light, f): (Vec3, usize), (resolution, softness): (u32, f32)) -> Option<CubeWindow> {
    let (axis, up) = face_axes(f);
    let view = Mat4::look_at_rh(light, light + axis, up);
    let far = all.corners().iter().map(|c| c.distance(light)).fold(0.0f32, f32::max) * 1.01 + 1e-3;
    let near = (far * 1e-4).max(1e-5);
    // tan of the half angle: 1 (90°) plus the margin, in texels of the 90° face.
    let margin = (FACE_MARGIN_TEXELS + softness) * 2.0 / resolution as f32;
    let half = 1.0 + margin;
    let full = (resolution as f32 * half).ceil();
    let proj = perspective_reversed(2.0 * half.atan(), 1.0, near, far);
    let clip_from_face = proj * view;
    // The window: where any caster box (cut at the near plane) lands, in NDC.
    let mut window: Option<(Vec2, Vec2)> = None;
    for b in casters.iter().filter_map(|d| d.bounds.as_ref()) {
        if let Some((lo, hi)) = projected_box(b, &view, clip_from_face, near) {
            window = Some(window.map_or((lo, hi), |(a, c)| (a.min(lo), c.max(hi))));
        }
    }
    let (lo, hi) = window?;
    let (lo, hi) = (lo.max(Vec2::splat(-1.0)), hi.min(Vec2::splat(1.0)));
    // Snap to the texel grid of the whole face (texel = 2 / full in NDC).
    let to_texel = |v: f32| (v + 1.0) * 0.5 * full;
    let (tx0, tx1) = (to_texel(lo.x).floor() - 1.0, to_texel(hi.x).ceil() + 1.0);
    let (ty0, ty1) = (to_texel(lo.y).floor() - 1.0, to_texel(hi.y).ceil() + 1.0);
    let (tx0, ty0, tx1, ty1) = (tx0.max(0.0), ty0.max(0.0), tx1.min(full), ty1.min(full));
    if tx0 >= tx1 || ty0 >= ty1 {
        return None;
    }
    let from_texel = |t: f32| t / full * 2.0 - 1.0;
    let (x0, x1, y0, y1) = (from_texel(tx0), from_texel(tx1), from_texel(ty0), from_texel(ty1));
    // Crop: NDC window → [−1, 1]², applied to clip coordinates (x' = sx·x + tx·w).
    let (sx, sy) = (2.0 / (x1 - x0), 2.0 / (y1 - y0));
    let crop = Mat4::from_cols(
        Vec4::new(sx, 0.0, 0.0, 0.0),
        Vec4::new(0.0, sy, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 1.0, 0.0),
        Vec4::new(-(x1 + x0) / (x1 - x0), -(y1 + y0) / (y1 - y0), 0.0, 1.0),
    );
    let clip_from_world = crop * clip_from_face;
    let (width, height) = ((tx1 - tx0) as u32, (ty1 - ty0) as u32);
    Some(CubeWindow { light, view, clip_from_world, width, height, near, far, half, full, tx0, ty1 })
}

/// The face of a point light at `light` over window `w`.
fn point_face(w: &CubeWindow, depth_pass: DepthPass) -> Result<Face> {
    let CubeWindow { light, view, clip_from_world, width, height, near, far, half, full, tx0, ty1 } = *w;
    let from_texel = |t: f32| t / full * 2.0 - 1.0;
    let mut depth = depth_pass(clip_from_world, width, height)?;
    // Reversed perspective depth z = n(f − d) / (d(f − n)) ⇒ d = n·f / (z(f − n) + n);
    // the distance along the texel's ray is d·√(1 + tx² + ty²), t the tangents of its centre.
    depth.par_chunks_mut(width as usize).enumerate().for_each(|(j, row)| {
        let ty = from_texel(ty1 - j as f32 - 0.5) * half;
        for (i, z) in row.iter_mut().enumerate() {
            let tx = from_texel(tx0 + i as f32 + 0.5) * half;
            let d = near * far / (*z * (far - near) + near);
            *z = if *z > 0.0 { d * (1.0 + tx * tx + ty * ty).sqrt() } else { f32::INFINITY };
        }
    });
    Ok(Face::new(view, clip_from_world, (width, height), depth, light, 2.0 * half / full, true))
}

/// NDC box of `b` ∩ {d ≥ near} seen through `clip_from_world`: the box's
/// corners in front of the near plane and its edges' crossings of it.
fn projected_box(b: &Bounds, view: &Mat4, clip_from_world: Mat4, near: f32) -> Option<(Vec2, Vec2)> {
    let corners = b.corners();
    let depth = corners.map(|c| -view.transform_point3(c).z);
    let mut points: Vec<Vec3> = (0..8).filter(|&i| depth[i] >= near).map(|i| corners[i]).collect();
    for i in 0..8usize {
        for bit in [1usize, 2, 4] {
            let j = i | bit;
            if j != i && (depth[i] < near) != (depth[j] < near) {
                let t = (near - depth[i]) / (depth[j] - depth[i]);
                points.push(corners[i].lerp(corners[j], t));
            }
        }
    }
    let ndc = points.iter().map(|&p| {
        let c = clip_from_world * p.extend(1.0);
        Vec2::new(c.x, c.y) / c.w.max(1e-20)
    });
    ndc.fold(None, |acc: Option<(Vec2, Vec2)>, p| Some(acc.map_or((p, p), |(lo, hi)| (lo.min(p), hi.max(p)))))
}

/// Receivers are moved this many texels along their normal (scaled by sin θ)…
const NORMAL_OFFSET_TEXELS: f32 = 1.0;
/// …and towards the light by this many texels per unit of tan θ, plus a constant.
const SLOPE_BIAS_TEXELS: f32 = 1.0;
const CONSTANT_BIAS_TEXELS: f32 = 0.5;
const MAX_SLOPE: f32 = 8.0;

/// Texels per side of a min/max block.
const BLOCK: usize = 8;

impl Face {
    fn new(
        view_from_world: Mat4,
        clip_from_world: Mat4,
        (width, height): (u32, u32),
        depth: Vec<f32>,
        origin: Vec3,
        texel_at_1: f32,
        perspective: bool,
    ) -> Face {
        let w = width as usize;
        let blocks_x = w.div_ceil(BLOCK);
        let (block_min, block_max): (Vec<f32>, Vec<f32>) = depth
            .par_chunks(w * BLOCK)
            .flat_map_iter(|rows| {
                (0..blocks_x).map(move |bx| {
                    let columns = bx * BLOCK..((bx + 1) * BLOCK).min(w);
                    rows.chunks(w)
                        .flat_map(|row| &row[columns.clone()])
                        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &d| (lo.min(d), hi.max(d)))
                })
            })
            .unzip();
        Face { view_from_world, clip_from_world, width, height, depth, block_min, block_max, blocks_x, origin, texel_at_1, perspective }
    }

    /// The bytes its depth and blocks hold.
    fn bytes(&self) -> u64 {
        bytes_of::<f32>(self.depth.len() + self.block_min.len() + self.block_max.len())
    }

    /// Percentage-closer filtered visibility at `p`: the fraction of a box of
    /// 2r + 1 texels around its projection whose depth is not nearer than p.
    #[inline(always)]
    fn lookup(&self, p: Vec3, n: Vec3, l: Vec3, r: f32) -> f32 {
        // A texel's world size at p (perspective: at p's distance, an upper bound).
        let texel = if self.perspective { self.texel_at_1 * p.distance(self.origin) } else { self.texel_at_1 };
        let cos = n.dot(l).clamp(0.0, 1.0);
        let sin = (1.0 - cos * cos).sqrt();
        let tan = (sin / cos.max(1e-6)).min(MAX_SLOPE);
        // Normal offset: q = p + k·texel·sin θ·n.
        let q = p + n * (NORMAL_OFFSET_TEXELS * (1.0 + r) * texel * sin);
        let c = self.clip_from_world * q.extend(1.0);
        if c.w <= 0.0 {
            return 1.0;
        }
        let d = if self.perspective { q.distance(self.origin) } else { -self.view_from_world.transform_point3(q).z };
        let reference = d - texel * (CONSTANT_BIAS_TEXELS + SLOPE_BIAS_TEXELS * (0.5 + r) * tan);
        let u = (c.x / c.w + 1.0) * 0.5 * self.width as f32;
        let v = (1.0 - c.y / c.w) * 0.5 * self.height as f32;
        self.filter(u, v, r + 0.5, reference)
    }

    /// Σ overlap(texel, box) · [depth ≥ reference] / area of the box
    /// [u − h, u + h] × [v − h, v + h] (texel i spans [i, i + 1]); texels
    /// outside the map hold no caster.
    #[inline(always)]
    fn filter(&self, u: f32, v: f32, h: f32, reference: f32) -> f32 {
        let (fx, fy) = ((u - h).floor(), (v - h).floor());
        let count = (((u + h).ceil() - fx) as usize).max(((v + h).ceil() - fy) as usize).min(MAX_TAPS);
        let (x0, y0) = (fx as i64, fy as i64);
        let (w, ht) = (self.width as i64, self.height as i64);
        let inside = x0 >= 0 && y0 >= 0 && x0 + count as i64 <= w && y0 + count as i64 <= ht;
        if inside {
            let (bx0, by0) = (x0 as usize / BLOCK, y0 as usize / BLOCK);
            let (bx1, by1) = ((x0 as usize + count - 1) / BLOCK, (y0 as usize + count - 1) / BLOCK);
            let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
            for by in by0..=by1 {
                for b in by * self.blocks_x + bx0..=by * self.blocks_x + bx1 {
                    lo = lo.min(self.block_min[b]);
                    hi = hi.max(self.block_max[b]);
                }
            }
            if lo >= reference {
                return 1.0;
            }
            if hi < reference {
                return 0.0;
            }
        }
        let (mut wx, mut wy) = ([0.0f32; MAX_TAPS], [0.0f32; MAX_TAPS]);
        for i in 0..count {
            let (x, y) = (fx + i as f32, fy + i as f32);
            wx[i] = ((x + 1.0).min(u + h) - x.max(u - h)).max(0.0);
            wy[i] = ((y + 1.0).min(v + h) - y.max(v - h)).max(0.0);
        }
        let mut lit = 0.0;
        if inside {
            for (j, &weight_y) in wy[..count].iter().enumerate() {
                let start = (y0 as usize + j) * self.width as usize + x0 as usize;
                let row = &self.depth[start..start + count];
                let mut sum = 0.0;
                for (&d, &weight_x) in row.iter().zip(&wx[..count]) {
                    sum += if d >= reference { weight_x } else { 0.0 };
                }
                lit += weight_y * sum;
            }
        } else {
            for (j, &weight_y) in wy[..count].iter().enumerate() {
                for (i, &weight_x) in wx[..count].iter().enumerate() {
                    let (x, y) = (x0 + i as i64, y0 + j as i64);
                    let inside = x >= 0 && y >= 0 && x < w && y < ht;
                    if !inside || self.depth[(y * w + x) as usize] >= reference {
                        lit += weight_y * weight_x;
                    }
                }
            }
        }
        lit / (4.0 * h * h)
    }
}

/// Texels along one side of the largest filter box (softness up to 16).
const MAX_TAPS: usize = 2 * crate::scene::limits::MAX_SHADOW_SOFTNESS as usize + 2;
