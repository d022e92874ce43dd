//! Section planes: consumes one object's mesh (object space, UVs made), its
//! placement and materials, and the scene's `[[sections]]`; produces the mesh
//! cut by the planes that apply to it (`clip`), with each plane's cap over
//! the cut through the solid (`cap`) appended as triangles of a material of
//! its own (`material`), and a warning for each cut that cannot be capped.
//!
//! Sections are fixed in the world and cut once, at load: planes are carried
//! into object space, so the draw keeps its transform and the pipeline sees
//! ordinary triangles (lit, shadowed and casting shadows like any other).
//! Cap vertices sit at the very positions of the surface's cut vertices, so
//! a capped closed solid is still a closed solid, and the cut outline is a
//! welded crease.

mod cap;
mod clip;
mod material;

use crate::geometry::{FileMaterial, TriMesh};
use crate::materials::{Prepared, TextureCache};
use crate::scene::{Scene, SectionPlane};
use crate::Result;
use glam::{Affine3A, DVec3, Vec2, Vec3};

/// A plane in an object's coordinates: d(p) = n·p − c, n a unit vector; the
/// points with d > 0 are cut away.
#[derive(Clone, Copy, Debug)]
pub struct Plane {
    normal: DVec3,
    offset: f64,
}

impl Plane {
    /// The world plane of `section` seen from an object placed by `world_from_object`.
    // n·(L p + t) = n·q  ⇔  (Lᵀ n)·p = n·(q − t), L the linear part, t the
    // translation of the placement, q the plane's point; then scaled to |Lᵀ n| = 1.
    fn in_object(section: &SectionPlane, world_from_object: &Affine3A) -> Plane {
        let n = section.normal.as_dvec3();
        let linear = world_from_object.matrix3.as_dmat3();
        let translation = world_from_object.translation.as_dvec3();
        let normal = linear.transpose() * n;
        let length = normal.length();
        Plane { normal: normal / length, offset: n.dot(section.point.as_dvec3() - translation) / length }
    }

    #[inline]
    pub fn distance(&self, p: Vec3) -> f64 {
        self.normal.dot(p.as_dvec3()) - self.offset
    }
}

/// Object `index`'s `mesh` cut by the sections that apply to it, with their
/// caps appended, and the sections that were capped, in order; each cap's
/// material is added to `prepared` (its id is its place there), and each
/// cut that cannot be capped adds a line to `warnings`.
pub fn cut_object(
    scene: &Scene,
    index: usize,
    mesh: TriMesh,
    world_from_object: &Affine3A,
    prepared: &mut Vec<Prepared>,
    warnings: &mut Vec<String>,
    textures: &TextureCache,
) -> Result<(TriMesh, Vec<usize>)> {
    let sections: Vec<(usize, &SectionPlane)> = scene.sections.iter().enumerate().filter(|(_, s)| s.cuts(index)).collect();
    if sections.is_empty() {
        return Ok((mesh, Vec::new()));
    }
    let planes: Vec<Plane> = sections.iter().map(|(_, s)| Plane::in_object(s, world_from_object)).collect();
    let mut cut = clip::clip_mesh(&mesh, &planes);
    let mut capped = Vec::new();
    for (k, &(s, section)) in sections.iter().enumerate().filter(|(_, (_, s))| s.cap) {
        match cap_of(&mesh, &planes, k, section, world_from_object) {
            Ok(cap) if cap.triangles.is_empty() => {}
            Ok(cap) => {
                prepared.push(cap_material(scene, index, &mesh.materials, s, textures)?);
                append_cap(&mut cut, &cap, prepared.len() as u32 - 1);
                capped.push(s);
            }
            Err(why) => {
                let at = format!("{} sections.{s}", scene.origin);
                warnings.push(format!("{at}: objects.{index} is not capped: {why}; its cut is drawn open"));
            }
        }
    }
    Ok((cut, capped))
}

/// The material of object `index`'s cap by section `s` (the object's model
/// file brought `file_materials`).
pub fn cap_material(scene: &Scene, index: usize, file_materials: &[FileMaterial], s: usize, textures: &TextureCache) -> Result<Prepared> {
    let at = format!("{} sections.{s}", scene.origin);
    material::cap_material(scene, &scene.objects[index], file_materials, &scene.sections[s], &at, textures)
}

/// The cap of plane `k` over `mesh`, clipped by the other planes: vertices
/// with the plane's normal and hatch coordinates (`material::hatch_uv`).
fn cap_of(
    mesh: &TriMesh,
    planes: &[Plane],
    k: usize,
    section: &SectionPlane,
    world_from_object: &Affine3A,
) -> Result<TriMesh, cap::CapError> {
    let loops = cap::cut_loops(mesh, &planes[k])?;
    let triangles = cap::triangulate(&loops, planes[k].normal);
    let positions: Vec<Vec3> = loops.into_iter().flatten().collect();
    let hatch_uv = material::hatch_uv(section);
    let uvs = positions.iter().map(|&p| hatch_uv(world_from_object.transform_point3(p))).collect();
    let normals = vec![planes[k].normal.as_vec3(); positions.len()];
    let cap = TriMesh { positions, normals, uvs, triangles, ..TriMesh::default() };
    let others: Vec<Plane> = planes.iter().enumerate().filter(|&(j, _)| j != k).map(|(_, p)| *p).collect();
    Ok(if others.is_empty() { cap } else { clip::clip_mesh(&cap, &others) })
}

/// Appends `cap`'s triangles to `mesh` with material id `material` (the
/// surface gets UVs of 0 and material ids of 0 where it had none); where the
/// mesh has face ids, the cap is a face of its own.
fn append_cap(mesh: &mut TriMesh, cap: &TriMesh, material: u32) {
    let base = mesh.positions.len() as u32;
    if let Some(&last) = mesh.face_ids.iter().max() {
        mesh.face_ids.resize(mesh.triangles.len() + cap.triangles.len(), last + 1);
    }
    mesh.uvs.resize(mesh.positions.len(), Vec2::ZERO);
    mesh.triangle_materials.resize(mesh.triangles.len(), 0);
    mesh.positions.extend_from_slice(&cap.positions);
    if !mesh.normals.is_empty() {
        mesh.normals.extend_from_slice(&cap.normals);
    }
    mesh.uvs.extend_from_slice(&cap.uvs);
    mesh.triangles.extend(cap.triangles.iter().map(|t| t.map(|i| i + base)));
    mesh.triangle_materials.resize(mesh.triangles.len(), material);
}
