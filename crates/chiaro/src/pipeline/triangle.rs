//! What shading needs of one visible triangle, gathered once per run of
//! samples on it (`TriangleCache`), and the Phong samples waiting to be lit
//! eight at a time (`PhongBatch`). Consumes the set-up triangles, the
//! vertex stage's output, the frame's lights and materials and the shadow
//! lookups (`ShadeInputs`); produces intensities. One formula per step, for
//! one sample or eight: barycentrics, interpolation, eq. 7 (`lighting`).

use super::assemble::SetupChunk;
use super::samples::SUBPIXEL;
use super::setup::{TriSetup, NOT_CLIPPED};
use super::tile::{SamplePos, NO_TRIANGLE};
use super::vertex::DrawVertices;
use crate::frame::surface::SurfaceMaps;
use crate::frame::{groups_of, Draw, Frame};
use crate::lanes::{F32x8, Lane, Vec3x8, LANES, V3};
use crate::lighting::{combine_groups, illuminate, Terms};
use crate::ray::terminator_point;
use crate::scene::Shading;
use crate::shadow::{ShadowPoint, Shadows};
use glam::{Vec2, Vec3, Vec4};

/// Everything shading reads, bundled.
pub struct ShadeInputs<'a> {
    pub frame: &'a Frame,
    pub shadows: &'a Shadows,
    pub chunks: &'a [SetupChunk],
    pub verts: &'a [DrawVertices],
}

impl ShadeInputs<'_> {
    #[inline]
    pub fn setup(&self, id: u32) -> &TriSetup {
        &self.chunks[(id >> 16) as usize].tris[(id & 0xffff) as usize]
    }
}

/// Up to eight Phong samples of one draw and material, waiting to be lit.
pub struct PhongBatch {
    key: (u32, u32),
    len: usize,
    slots: [usize; LANES],
    p: Vec3x8,
    n: Vec3x8,
    ng: Vec3x8,
    albedo: Vec3x8,
    /// Where shadow rays start (`ShadowPoint::origin`).
    origin: Vec3x8,
    /// Eq. 7's groups, per lane (reused).
    terms: Vec<Terms<F32x8>>,
    /// The visibility of each shadow-casting light, per lane (reused).
    vis: Vec<F32x8>,
}

impl Default for PhongBatch {
    fn default() -> PhongBatch {
        PhongBatch::new()
    }
}

impl PhongBatch {
    pub fn new() -> PhongBatch {
        PhongBatch {
            key: (u32::MAX, 0),
            len: 0,
            slots: [0; LANES],
            p: Vec3x8::default(),
            n: Vec3x8::default(),
            ng: Vec3x8::default(),
            albedo: Vec3x8::default(),
            origin: Vec3x8::default(),
            terms: Vec::new(),
            vis: Vec::new(),
        }
    }

    #[inline(always)]
    fn push(&mut self, slot: usize, p: Vec3, n: Vec3, ng: Vec3, albedo: Vec3, origin: Vec3) {
        self.p.set_lane(self.len, p);
        self.origin.set_lane(self.len, origin);
        self.n.set_lane(self.len, n);
        self.ng.set_lane(self.len, ng);
        self.albedo.set_lane(self.len, albedo);
        self.slots[self.len] = slot;
        self.len += 1;
    }

    /// Lights the waiting samples and stores their intensities in `out`.
    #[inline(always)]
    pub fn flush(&mut self, inputs: &ShadeInputs, out: &mut [Vec3]) {
        if self.len == 0 {
            return;
        }
        for i in self.len..LANES {
            self.p.set_lane(i, self.p.lane(0));
            self.n.set_lane(i, self.n.lane(0));
            self.ng.set_lane(i, self.ng.lane(0));
            self.albedo.set_lane(i, self.albedo.lane(0));
            self.origin.set_lane(i, self.origin.lane(0));
        }
        let key = self.key;
        let lit = light_lanes(inputs, key, [self.p, self.n, self.ng, self.origin], self.albedo, self);
        for i in 0..self.len {
            out[self.slots[i]] = lit.lane(i);
        }
        self.len = 0;
    }
}

/// Eq. 7 for eight samples of draw and material `key` at positions `p`
/// with normals `n`, geometric normals `ng` and shadow-ray origins `origin`
/// (`terms`: room for its groups), with the visibility of every
/// shadow-casting light found per lane when the draw receives shadows.
#[inline(always)]
fn light_lanes(inputs: &ShadeInputs, key: (u32, u32), [p, n, ng, origin]: [Vec3x8; 4], albedo: Vec3x8, batch: &mut PhongBatch) -> Vec3x8 {
    let frame = inputs.frame;
    let draw = &frame.draws[key.0 as usize];
    let groups = groups_of(frame, draw);
    batch.terms.resize(groups, Terms::default());
    illuminate(p, n, frame.camera.to_viewer(p), &draw.materials[key.1 as usize], &frame.lights, &mut batch.terms);
    batch.vis.clear();
    for j in 0..groups - 1 {
        let source = frame.lights.shadow_source(j);
        let mut v = F32x8::ONE;
        for k in 0..LANES {
            // Where n·l ≤ 0 the light adds nothing: its visibility does not matter.
            let at = ShadowPoint { p: p.lane(k), ng: ng.lane(k), origin: origin.lane(k) };
            if n.lane(k).dot(source.to_light(at.p)) > 0.0 {
                v.0[k] = inputs.shadows.visibility(j, source, &at);
            }
        }
        batch.vis.push(v);
    }
    let (terms, vis) = (&batch.terms, &batch.vis);
    combine_groups(groups, |g| terms[g], albedo, |j, _| vis[j])
}

/// What shading needs of the triangle it is on, gathered once per run of
/// samples: the vertex attributes in setup order (clipping and reordering
/// folded in) and q_i = E_i / w_i as planes over the tile's sample positions.
/// Reused from triangle to triangle, so its lists are allocated once.
pub struct TriangleCache {
    pub id: u32,
    shading: Shading,
    /// (draw, material): Phong samples batch by it.
    key: (u32, u32),
    /// q_i(x, y) = q[i][0]·x + q[i][1]·y + q[i][2], x and y in 1/SUBPIXEL
    /// pixel from the tile origin.
    q: [[f32; 3]; 3],
    p: [Vec3; 3],
    /// Vertex normals turned to the seen side.
    n: [Vec3; 3],
    /// Unit geometric normal of the seen side.
    ng: Vec3,
    /// Eq. 7 in groups (`illuminate`): 1, or 1 + the shadow-casting lights.
    groups: usize,
    /// Flat: the triangle's groups.
    flat: Vec<Terms>,
    /// Gouraud: the groups at each setup vertex, vertex-major.
    gouraud: Vec<Terms>,
    textured: bool,
    /// The mesh has vertex colours: they multiply C like a texel.
    coloured: bool,
    /// Phong: the vertex colours in setup order; flat: their mean in [0].
    color: [Vec3; 3],
    /// Texture coordinates (transformed by the material's UV transform).
    uv: [Vec2; 3],
    /// World tangent frames, where the material perturbs the normal.
    tangent: [Vec4; 3],
    /// 1 when the front is seen, −1 for the back.
    side: f32,
    /// K the triangle is drawn with.
    pub opacity: f32,
}

impl Default for TriangleCache {
    fn default() -> TriangleCache {
        TriangleCache::new()
    }
}

impl TriangleCache {
    pub fn new() -> TriangleCache {
        TriangleCache {
            id: NO_TRIANGLE,
            shading: Shading::Flat,
            key: (u32::MAX, 0),
            q: [[0.0; 3]; 3],
            p: [Vec3::ZERO; 3],
            n: [Vec3::ZERO; 3],
            ng: Vec3::ZERO,
            groups: 1,
            flat: Vec::new(),
            gouraud: Vec::new(),
            textured: false,
            coloured: false,
            color: [Vec3::ONE; 3],
            uv: [Vec2::ZERO; 3],
            tangent: [Vec4::ZERO; 3],
            side: 1.0,
            opacity: 1.0,
        }
    }

    /// Phong without textures or vertex colours: its pixels can be lit as spans.
    #[inline(always)]
    pub fn spans(&self) -> bool {
        self.shading == Shading::Phong && !self.textured && !self.coloured
    }

    /// Phong for LANES pixels side by side on one triangle, starting at sample
    /// position `start`: barycentrics, interpolation and eq. 7 all eight lanes
    /// at once, by the same formulas as one sample (`TriangleCache::shade`), so
    /// a pixel's bits do not depend on whether it fell in such a span.
    #[inline(always)]
    pub fn shade_span(&self, inputs: &ShadeInputs, start: SamplePos, batch: &mut PhongBatch) -> Vec3x8 {
        let mut x = F32x8::splat(start.0);
        for k in 0..LANES {
            x.0[k] += (k as i64 * SUBPIXEL) as f32;
        }
        let b = self.barycentrics(x, F32x8::splat(start.1));
        let (p, n) = (self.position(b), self.normal(b));
        let mut origin = p;
        if inputs.shadows.casts_rays() {
            for k in 0..LANES {
                origin.set_lane(k, terminator_point(p.lane(k), Vec3::new(b[0].0[k], b[1].0[k], b[2].0[k]), self.p, self.n));
            }
        }
        light_lanes(inputs, self.key, [p, n, Vec3x8::splat(self.ng), origin], Vec3x8::splat(Vec3::ONE), batch)
    }

    /// Gathers triangle `id`.
    pub fn load(&mut self, inputs: &ShadeInputs, id: u32, origin: (i64, i64)) {
        let chunk = &inputs.chunks[(id >> 16) as usize];
        let tri = &chunk.tris[(id & 0xffff) as usize];
        let frame = inputs.frame;
        let draw = &frame.draws[tri.draw as usize];
        let verts = &inputs.verts[tri.draw as usize];
        let corners = draw.mesh.triangles[tri.tri as usize].map(|i| i as usize);
        let material = draw.material_of_triangle(tri.tri as usize);
        self.id = id;
        self.shading = draw.shading;
        self.key = (tri.draw, material as u32);
        self.opacity = draw.view_opacity.get(material).copied().unwrap_or(1.0);
        self.textured = false;
        self.groups = groups_of(frame, draw);
        for i in 0..3 {
            let (e, w) = (&tri.edges[i], tri.inv_w[i] as f64);
            self.q[i] = [(e.a as f64 * w) as f32, (e.b as f64 * w) as f32, (e.at(origin.0, origin.1) as f64 * w) as f32];
        }
        // Each setup vertex: an original vertex, or (clipped) a blend of the three.
        let clipped = (tri.clipped != NOT_CLIPPED).then(|| chunk.clipped[tri.clipped as usize]);
        let gather = |a: &[Vec3]| match clipped {
            None => tri.corner.map(|c| a[corners[c as usize]]),
            Some(rows) => rows.map(|r| r.x * a[corners[0]] + r.y * a[corners[1]] + r.z * a[corners[2]]),
        };
        self.p = gather(&verts.p_world);
        self.ng = seen_face_normal(draw, verts, tri, corners);
        let side = if tri.back_facing { -1.0 } else { 1.0 };
        self.side = side;
        self.n = gather(&verts.n_world).map(|n| side * n);
        let colors = &draw.mesh.colors;
        let coloured = !colors.is_empty() && colors.len() == draw.mesh.positions.len();
        self.coloured = coloured;
        // Gouraud: each vertex's colour scales its own terms (below).
        let color_of = |c: usize| if coloured { colors[corners[c]] } else { Vec3::ONE };
        if coloured && draw.shading == Shading::Phong {
            self.color = gather(colors);
        }
        if let Some(maps) = draw.maps_of(material) {
            self.textured = true;
            let uvs = &draw.mesh.uvs;
            let uv = |c: usize| uvs.get(corners[c]).copied().unwrap_or(Vec2::ZERO);
            self.uv = match clipped {
                None => tri.corner.map(|c| uv(c as usize)),
                Some(rows) => rows.map(|r| r.x * uv(0) + r.y * uv(1) + r.z * uv(2)),
            }
            .map(|t| maps.transform(t));
            if maps.perturbs_normal() {
                let flip = if draw.flips_winding { -1.0 } else { 1.0 };
                let t = |c: usize| {
                    let t = draw.tangents.get(corners[c]).copied().unwrap_or(Vec4::X);
                    (draw.world_from_object.matrix3 * t.truncate()).normalize_or_zero().extend(t.w * flip)
                };
                self.tangent = match clipped {
                    None => tri.corner.map(|c| t(c as usize)),
                    Some(rows) => rows.map(|r| {
                        let blend = r.x * t(0) + r.y * t(1) + r.z * t(2);
                        blend.truncate().normalize_or_zero().extend(t(0).w)
                    }),
                };
            }
        }
        match draw.shading {
            Shading::Flat => {
                // The centroid of the whole triangle, not of a clipped piece.
                let centroid = corners.iter().map(|&c| verts.p_world[c]).sum::<Vec3>() / 3.0;
                self.color[0] = (0..3).map(color_of).sum::<Vec3>() / 3.0;
                let (at, m) = (V3::from(centroid), &draw.materials[material]);
                self.flat.resize(self.groups, Terms::default());
                illuminate(at, self.ng.into(), frame.camera.to_viewer(at), m, &frame.lights, &mut self.flat);
            }
            Shading::Gouraud => {
                let terms = if tri.back_facing { &verts.terms_back } else { &verts.terms_front };
                let g = verts.groups;
                self.gouraud.clear();
                for k in 0..3 {
                    for j in 0..g {
                        let at = |c: usize| {
                            let t = terms[corners[c] * g + j];
                            Terms { diffuse: t.diffuse * V3::from(color_of(c)), specular: t.specular }
                        };
                        let t = match clipped {
                            None => at(tri.corner[k] as usize),
                            Some(rows) => blend_terms([at(0), at(1), at(2)], rows[k]),
                        };
                        self.gouraud.push(t);
                    }
                }
                self.groups = g;
            }
            Shading::Phong => {}
        }
    }

    /// q_i = λ_i / w_i at sample positions (x, y), one or eight.
    #[inline(always)]
    fn q_at<L: Lane>(&self, x: L, y: L) -> [L; 3] {
        let plane = |q: [f32; 3]| L::splat(q[0]) * x + L::splat(q[1]) * y + L::splat(q[2]);
        [plane(self.q[0]), plane(self.q[1]), plane(self.q[2])]
    }

    /// Perspective-correct barycentrics b_i = q_i / Σ_j q_j.
    #[inline(always)]
    fn barycentrics<L: Lane>(&self, x: L, y: L) -> [L; 3] {
        let q = self.q_at(x, y);
        let inv = L::splat(1.0) / (q[0] + q[1] + q[2]);
        [q[0] * inv, q[1] * inv, q[2] * inv]
    }

    /// The position at barycentrics `b`.
    #[inline(always)]
    fn position<L: Lane>(&self, b: [L; 3]) -> V3<L> {
        V3::blend(&self.p, b)
    }

    /// Phong's unit normal at barycentrics `b`: interpolated, renormalised.
    #[inline(always)]
    fn normal<L: Lane>(&self, b: [L; 3]) -> V3<L> {
        V3::blend(&self.n, b).normalize_or_zero()
    }

    /// uv at `sample` and its derivatives per pixel along x and y:
    /// uv = Σ q_i·uv_i / S and ∂uv/∂x = (Σ ∂q_i/∂x·uv_i − ∂S/∂x·uv) / S, S = Σ q_i.
    #[inline(always)]
    fn uv_at(&self, (x, y): SamplePos) -> (Vec2, Vec2, Vec2) {
        let q = self.q_at(x, y);
        let inv = 1.0 / (q[0] + q[1] + q[2]);
        let uv = (q[0] * self.uv[0] + q[1] * self.uv[1] + q[2] * self.uv[2]) * inv;
        let d = |k: usize| {
            let weighted = self.q[0][k] * self.uv[0] + self.q[1][k] * self.uv[1] + self.q[2][k] * self.uv[2];
            let total = self.q[0][k] + self.q[1][k] + self.q[2][k];
            (weighted - total * uv) * (inv * SUBPIXEL as f32)
        };
        (uv, d(0), d(1))
    }

    /// The texel colour T and the textures' alpha at `sample` (1, 1 without textures).
    #[inline(always)]
    pub fn albedo_alpha(&self, inputs: &ShadeInputs, sample: SamplePos) -> (Vec3, f32) {
        match self.maps(inputs) {
            Some(maps) => {
                let (uv, dx, dy) = self.uv_at(sample);
                maps.albedo_alpha(uv, dx, dy)
            }
            None => (Vec3::ONE, 1.0),
        }
    }

    #[inline(always)]
    fn maps<'a>(&self, inputs: &ShadeInputs<'a>) -> Option<&'a SurfaceMaps> {
        if !self.textured {
            return None;
        }
        inputs.frame.draws[self.key.0 as usize].maps_of(self.key.1 as usize)
    }

    /// The intensity at `sample` and the opacity factor of its textures; for
    /// Phong the intensity is None and the sample queued in `batch`, to be
    /// written to `out[slot]` when the batch is lit.
    #[inline(always)]
    pub fn shade(
        &self,
        inputs: &ShadeInputs,
        sample: SamplePos,
        slot: usize,
        batch: &mut PhongBatch,
        out: &mut [Vec3],
    ) -> (Option<Vec3>, f32) {
        let [b0, b1, b2] = self.barycentrics(sample.0, sample.1);
        let b = Vec3::new(b0, b1, b2);
        let p = Vec3::from(self.position([b0, b1, b2]));
        let maps = self.maps(inputs);
        let (uv, dx, dy) = if maps.is_some() { self.uv_at(sample) } else { (Vec2::ZERO, Vec2::ZERO, Vec2::ZERO) };
        let (albedo, alpha) = maps.map_or((Vec3::ONE, 1.0), |m| {
            let (t, a) = m.albedo_alpha(uv, dx, dy);
            (t, m.blend(a))
        });
        let albedo = albedo * self.vertex_color(b);
        // Shadow rays leave smooth surfaces from the surface the vertex normals describe.
        let origin = if inputs.shadows.casts_rays() && self.shading != Shading::Flat { terminator_point(p, b, self.p, self.n) } else { p };
        let lit = match self.shading {
            Shading::Phong => {
                if batch.key != self.key || batch.len == LANES {
                    batch.flush(inputs, out);
                    batch.key = self.key;
                }
                let mut n = Vec3::from(self.normal([b0, b1, b2]));
                if let Some(m) = maps.filter(|m| m.perturbs_normal()) {
                    // Perturb the front side's normal, then turn it to the seen side.
                    let t = b.x * self.tangent[0] + b.y * self.tangent[1] + b.z * self.tangent[2];
                    let t = t.truncate().normalize_or_zero().extend(self.tangent[0].w);
                    n = self.side * m.perturb(self.side * n, t, uv, dx, dy);
                }
                batch.push(slot, p, n, self.ng, albedo, origin);
                None
            }
            Shading::Flat => Some(self.with_shadows(inputs, (p, origin), albedo, |j| self.flat[j])),
            Shading::Gouraud => {
                let g = self.groups;
                let at = |j: usize| blend_terms([self.gouraud[j], self.gouraud[g + j], self.gouraud[2 * g + j]], b);
                Some(self.with_shadows(inputs, (p, origin), albedo, at))
            }
        };
        (lit, alpha)
    }

    /// The vertex colours' factor of C at barycentrics `b`: interpolated
    /// (Phong), their mean (flat), or 1 (none, or Gouraud, whose vertex
    /// terms carry them).
    #[inline(always)]
    fn vertex_color(&self, b: Vec3) -> Vec3 {
        match self.shading {
            _ if !self.coloured => Vec3::ONE,
            Shading::Phong => b.x * self.color[0] + b.y * self.color[1] + b.z * self.color[2],
            Shading::Flat => self.color[0],
            Shading::Gouraud => Vec3::ONE,
        }
    }

    /// Eq. 7's groups (`group`) combined with the texel colour and each
    /// shadow-casting light's visibility at `p` (`combine_groups`).
    #[inline(always)]
    fn with_shadows(&self, inputs: &ShadeInputs, (p, origin): (Vec3, Vec3), albedo: Vec3, group: impl Fn(usize) -> Terms) -> Vec3 {
        let lights = &inputs.frame.lights;
        let at = ShadowPoint { p, ng: self.ng, origin };
        let visibility = |j: usize, light: V3<f32>| {
            // A light that adds nothing here needs no lookup.
            if light == V3::default() {
                1.0
            } else {
                inputs.shadows.visibility(j, lights.shadow_source(j), &at)
            }
        };
        combine_groups(self.groups, group, albedo.into(), visibility).into()
    }
}

/// b0·t0 + b1·t1 + b2·t2: Gouraud's terms at barycentrics `b`.
#[inline(always)]
fn blend_terms([t0, t1, t2]: [Terms; 3], b: Vec3) -> Terms {
    t0.scale(b.x) + t1.scale(b.y) + t2.scale(b.z)
}

/// The unit face normal of the side of the triangle that is seen.
fn seen_face_normal(draw: &Draw, verts: &DrawVertices, tri: &TriSetup, corners: [usize; 3]) -> Vec3 {
    let [p0, p1, p2] = corners.map(|i| verts.p_world[i]);
    let outward = if draw.flips_winding { -1.0 } else { 1.0 };
    let side = if tri.back_facing { -outward } else { outward };
    side * (p1 - p0).cross(p2 - p0).normalize_or_zero()
}
