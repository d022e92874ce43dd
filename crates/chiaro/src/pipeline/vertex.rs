//! Vertex stage: consumes a draw's object-space mesh and the frame's camera
//! and lights; produces world-space positions and normals, clip-space
//! positions and, for Gouraud draws, the eq. 7 intensity at every vertex for
//! both sides of the surface. Runs in parallel over fixed chunks of vertices.

use super::clip::ClipPlanes;
use super::setup::{project, ScreenVertex};
use crate::frame::{groups_of, Draw, Frame};
use crate::lanes::{F32x8, Vec3x8, LANES};
use crate::lighting::{illuminate, Terms};
use crate::scene::Shading;
use glam::{Mat4, Vec3, Vec4};
use rayon::prelude::*;
use std::sync::Mutex;

/// Outcode bits: outside the view volume beyond one plane…
pub const OUT_LEFT: u8 = 1;
pub const OUT_RIGHT: u8 = 2;
pub const OUT_BOTTOM: u8 = 4;
pub const OUT_TOP: u8 = 8;
pub const OUT_FAR: u8 = 16;
pub const OUT_NEAR: u8 = 32;
/// …or in front of the near plane or beyond the guard band: must be clipped.
pub const NEEDS_CLIP: u8 = 64;

/// Which planes `c` is outside of.
#[inline]
pub fn outcode(c: Vec4, planes: &ClipPlanes) -> u8 {
    let mut code = 0;
    code |= if c.x < -c.w { OUT_LEFT } else { 0 };
    code |= if c.x > c.w { OUT_RIGHT } else { 0 };
    code |= if c.y < -c.w { OUT_BOTTOM } else { 0 };
    code |= if c.y > c.w { OUT_TOP } else { 0 };
    code |= if c.z < 0.0 { OUT_FAR } else { 0 };
    code |= if c.z > c.w { OUT_NEAR | NEEDS_CLIP } else { 0 };
    code |= if planes.contains_point(c) { 0 } else { NEEDS_CLIP };
    code
}

/// Vertices per parallel work item (fixed, so results never depend on threads).
const VERTEX_CHUNK: usize = 4096;

/// The vertex stage's output for one draw, indexed like the mesh's vertices.
#[derive(Default)]
pub struct DrawVertices {
    pub p_world: Vec<Vec3>,
    pub n_world: Vec<Vec3>,
    pub clip: Vec<Vec4>,
    /// Screen position, valid where `outcode` has no `NEEDS_CLIP` bit.
    pub screen: Vec<ScreenVertex>,
    /// Which view planes the vertex is outside of (`OUT_*`, `NEEDS_CLIP`).
    pub outcode: Vec<u8>,
    /// Gouraud: eq. 7 in `groups` groups per vertex (`illuminate`),
    /// with the normal as given, and with it flipped; vertex-major.
    pub terms_front: Vec<Terms>,
    pub terms_back: Vec<Terms>,
    pub groups: usize,
}

/// The vertex stage's buffers, kept from frame to frame: a frame takes them
/// and gives them back, so a large mesh does not get fresh memory (and its
/// page faults) every frame. Contents never carry over: every value is written again.
#[derive(Default)]
pub struct VertexBuffers(Mutex<Vec<DrawVertices>>);

impl VertexBuffers {
    /// The buffers kept (none at first, or while another frame holds them).
    pub fn take(&self) -> Vec<DrawVertices> {
        std::mem::take(&mut *self.0.lock().unwrap_or_else(|e| e.into_inner()))
    }

    /// Keeps `buffers` for the next frame.
    pub fn give(&self, buffers: Vec<DrawVertices>) {
        *self.0.lock().unwrap_or_else(|e| e.into_inner()) = buffers;
    }
}

/// Transforms (and for Gouraud, lights) every vertex of `draw`, into `reuse`'s buffers.
pub fn run_vertex_stage(frame: &Frame, draw: &Draw, reuse: DrawVertices) -> DrawVertices {
    let mut out = transform_vertices(draw, frame.camera.clip_from_world, frame.target.width, frame.target.height, true, reuse);
    if draw.shading == Shading::Gouraud {
        light_vertices(frame, draw, &mut out);
    }
    out
}

/// World-space positions (and, `with_normals`, normals), clip and screen
/// positions and outcodes of every vertex of `draw`, seen through
/// `clip_from_world` on a `width` × `height` target, in `reuse`'s buffers.
pub fn transform_vertices(
    draw: &Draw,
    clip_from_world: Mat4,
    width: u32,
    height: u32,
    with_normals: bool,
    reuse: DrawVertices,
) -> DrawVertices {
    let mesh = &draw.mesh;
    let n = mesh.positions.len();
    let mut out = reuse;
    out.p_world.resize(n, Vec3::ZERO);
    out.n_world.resize(n, Vec3::ZERO);
    out.clip.resize(n, Vec4::ZERO);
    out.screen.resize(n, ScreenVertex::default());
    out.outcode.resize(n, 0);
    out.terms_front.clear();
    out.terms_back.clear();
    out.groups = 0;
    let planes = ClipPlanes::for_viewport(width, height);
    out.p_world
        .par_chunks_mut(VERTEX_CHUNK)
        .zip(out.n_world.par_chunks_mut(VERTEX_CHUNK))
        .zip(out.clip.par_chunks_mut(VERTEX_CHUNK))
        .zip(out.screen.par_chunks_mut(VERTEX_CHUNK).zip(out.outcode.par_chunks_mut(VERTEX_CHUNK)))
        .enumerate()
        .for_each(|(c, (((p_out, n_out), clip_out), (screen_out, code_out)))| {
            let base = c * VERTEX_CHUNK;
            for i in 0..p_out.len() {
                let p = draw.world_from_object.transform_point3(mesh.positions[base + i]);
                p_out[i] = p;
                if with_normals {
                    n_out[i] = (draw.normal_from_object * mesh.normals[base + i]).normalize_or_zero();
                }
                let clip = clip_from_world * p.extend(1.0);
                clip_out[i] = clip;
                code_out[i] = outcode(clip, &planes);
                screen_out[i] = if code_out[i] & NEEDS_CLIP == 0 { project(clip, width, height) } else { ScreenVertex::default() };
            }
        });
    out
}

/// Eq. 7 at each vertex, in groups, with its own normal and with the
/// flipped one (the side a back-facing triangle shows). Vertices of one
/// material are lit eight at a time; lanes do not mix, so a vertex's terms
/// do not depend on which vertices share its run.
fn light_vertices(frame: &Frame, draw: &Draw, out: &mut DrawVertices) {
    let n = out.p_world.len();
    let g = groups_of(frame, draw);
    out.groups = g;
    out.terms_front.resize(n * g, Terms::default());
    out.terms_back.resize(n * g, Terms::default());
    let (p_world, n_world) = (&out.p_world, &out.n_world);
    out.terms_front.par_chunks_mut(VERTEX_CHUNK * g).zip(out.terms_back.par_chunks_mut(VERTEX_CHUNK * g)).enumerate().for_each(
        |(c, (front, back))| {
            let base = c * VERTEX_CHUNK;
            let count = front.len() / g;
            let mut lit = vec![Terms::<F32x8>::default(); g];
            let mut i = 0;
            while i < count {
                let material = draw.material_of_vertex(base + i);
                let run = 1 + (1..LANES.min(count - i)).take_while(|&k| draw.material_of_vertex(base + i + k) == material).count();
                // Lanes past the run repeat its last vertex.
                let (mut p, mut nrm) = (Vec3x8::default(), Vec3x8::default());
                for k in 0..LANES {
                    p.set_lane(k, p_world[base + i + k.min(run - 1)]);
                    nrm.set_lane(k, n_world[base + i + k.min(run - 1)]);
                }
                let (m, v) = (&draw.materials[material], frame.camera.to_viewer(p));
                for (normal, side) in [(nrm, &mut *front), (-nrm, &mut *back)] {
                    illuminate(p, normal, v, m, &frame.lights, &mut lit);
                    for k in 0..run {
                        for j in 0..g {
                            side[(i + k) * g + j] = lit[j].lane(k);
                        }
                    }
                }
                i += run;
            }
        },
    );
}
