//! The triangle mesh every shape and every importer produces, and the
//! renderer consumes: indexed triangles with optional per-vertex normals and
//! UVs, and optional per-triangle material ids into the file's own materials.

use crate::scene::{MeshArrays, TextureWrap};
use glam::{Vec2, Vec3};
use std::path::PathBuf;
use std::sync::Arc;

/// Where the pixels of a texture come from.
#[derive(Clone, Debug, PartialEq)]
pub enum TextureSource {
    /// An image file (PNG, JPEG), resolved against the model file's folder.
    File(PathBuf),
    /// Encoded image bytes held by the model file itself (a glTF data URI or
    /// GLB buffer view); `name` says which, in messages.
    Embedded { name: String, bytes: Arc<[u8]> },
}

/// A material as a model file (MTL, glTF) describes it: colours per channel.
#[derive(Clone, Debug, PartialEq)]
pub struct FileMaterial {
    pub name: String,
    /// Ka: ambient reflectance per channel.
    pub ambient: Vec3,
    /// Kd: diffuse reflectance per channel.
    pub diffuse: Vec3,
    /// Ks: specular reflectance per channel.
    pub specular: Vec3,
    /// Ns: the shininess exponent n.
    pub shininess: f32,
    /// d (or 1 − Tr) / glTF base colour alpha: opacity K.
    pub opacity: f32,
    /// map_Kd / glTF baseColorTexture: replaces C (multiplies ambient and diffuse); its alpha per `alpha`.
    pub diffuse_texture: Option<TextureSource>,
    /// map_d: a scalar opacity texture (its first channel, or luminance) multiplying opacity.
    pub opacity_texture: Option<TextureSource>,
    /// glTF normalTexture (tangent-space normal map); MTL `norm` / `map_Bump`-as-bump is NOT this.
    pub normal_texture: Option<TextureSource>,
    /// MTL `bump` / `map_Bump`: a height map.
    pub bump_texture: Option<TextureSource>,
    /// Texture wrap in u and v (glTF sampler wrapS/wrapT; MTL: Repeat, or Clamp with `-clamp on`).
    pub wrap: [TextureWrap; 2],
    pub alpha: AlphaMode,
}

/// What the alpha of a diffuse texture (and base-colour alpha) means.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AlphaMode {
    /// Alpha is ignored: fully opaque.
    Opaque,
    /// Opaque where alpha ≥ `cutoff`, else not drawn.
    Mask { cutoff: f32 },
    /// Alpha multiplies opacity.
    Blend,
}

impl FileMaterial {
    /// The documented default for files without materials: a mid grey plastic.
    pub const DEFAULT_GREY: FileMaterial = FileMaterial {
        name: String::new(),
        ambient: Vec3::splat(0.6),
        diffuse: Vec3::splat(0.6),
        specular: Vec3::splat(0.3),
        shininess: 32.0,
        opacity: 1.0,
        diffuse_texture: None,
        opacity_texture: None,
        normal_texture: None,
        bump_texture: None,
        wrap: [TextureWrap::Repeat; 2],
        alpha: AlphaMode::Blend,
    };
}

/// Indexed triangles in an object's own coordinates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    pub positions: Vec<Vec3>,
    /// Per-vertex unit normals: empty, or one per position.
    pub normals: Vec<Vec3>,
    /// Per-vertex texture coordinates: empty, or one per position.
    pub uvs: Vec<Vec2>,
    /// Per-vertex linear RGB colours (empty: none); they replace the material colour C.
    pub colors: Vec<Vec3>,
    /// Counter-clockwise (seen from outside) vertex indices.
    pub triangles: Vec<[u32; 3]>,
    /// Per-triangle index into `materials`: empty (all 0), or one per triangle.
    pub triangle_materials: Vec<u32>,
    /// Per-triangle id of the model face it tessellates (a CAD part's B-rep
    /// face): empty, or one per triangle. Given, the feature edges are exactly
    /// the edges between two faces, not judged by the crease angle.
    pub face_ids: Vec<u32>,
    /// The materials the file brings; empty when it brings none.
    pub materials: Vec<FileMaterial>,
}

impl TriMesh {
    /// The mesh of `arrays` (checked when they were made, `MeshArrays::new`),
    /// its normals taken as a file's.
    pub fn from_arrays(arrays: &MeshArrays) -> TriMesh {
        TriMesh {
            positions: arrays.positions().to_vec(),
            normals: arrays.normals().to_vec(),
            uvs: arrays.uvs().to_vec(),
            colors: arrays.colors().to_vec(),
            triangles: arrays.triangles().to_vec(),
            face_ids: arrays.face_ids().to_vec(),
            ..TriMesh::default()
        }
    }

    /// The bytes its arrays hold.
    pub fn bytes(&self) -> u64 {
        use crate::memory::bytes_of;
        bytes_of::<Vec3>(self.positions.capacity() + self.normals.capacity() + self.colors.capacity())
            + bytes_of::<Vec2>(self.uvs.capacity())
            + bytes_of::<[u32; 3]>(self.triangles.capacity())
            + bytes_of::<u32>(self.triangle_materials.capacity() + self.face_ids.capacity())
    }

    /// The geometric (unnormalised, area-weighted ×2) normal of triangle `t`.
    pub fn face_normal_area2(&self, t: usize) -> Vec3 {
        let [a, b, c] = self.triangles[t].map(|i| self.positions[i as usize]);
        (b - a).cross(c - a)
    }

    /// Axis-aligned bounds (min, max) of the positions; None when empty.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let first = *self.positions.first()?;
        Some(self.positions.iter().fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p))))
    }

    /// Appends `other`, offsetting its indices, material ids and face ids
    /// (face ids are kept only when both meshes have them).
    pub fn append(&mut self, other: &TriMesh) {
        let base = self.positions.len() as u32;
        let mat_base = self.materials.len() as u32;
        let had_normals = !self.normals.is_empty() || self.positions.is_empty();
        let had_uvs = !self.uvs.is_empty() || self.positions.is_empty();
        let had_faces = !self.face_ids.is_empty() || self.triangles.is_empty();
        if had_faces && !other.face_ids.is_empty() {
            let face_base = self.face_ids.iter().max().map_or(0, |&f| f + 1);
            self.face_ids.extend(other.face_ids.iter().map(|&f| face_base + f));
        } else {
            self.face_ids.clear();
        }
        self.positions.extend_from_slice(&other.positions);
        if had_normals && !other.normals.is_empty() {
            self.normals.extend_from_slice(&other.normals);
        } else {
            self.normals.clear();
        }
        if had_uvs && !other.uvs.is_empty() {
            self.uvs.extend_from_slice(&other.uvs);
        } else {
            self.uvs.clear();
        }
        if !self.triangle_materials.is_empty() || !other.triangle_materials.is_empty() {
            self.triangle_materials.resize(self.triangles.len(), 0);
            let ids = (0..other.triangles.len()).map(|t| mat_base + other.triangle_materials.get(t).copied().unwrap_or(0));
            self.triangle_materials.extend(ids);
        }
        self.triangles.extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
        self.materials.extend_from_slice(&other.materials);
    }

    /// Pushes `triangle`, made from triangle `t` of `src`, with `t`'s material
    /// id and face id (where `src` has them).
    pub fn push_triangle_of(&mut self, triangle: [u32; 3], src: &TriMesh, t: usize) {
        self.triangles.push(triangle);
        if let Some(&m) = src.triangle_materials.get(t) {
            self.triangle_materials.push(m);
        }
        if let Some(&f) = src.face_ids.get(t) {
            self.face_ids.push(f);
        }
    }

    /// An empty mesh with the per-triangle tags of `src` (material and face
    /// ids, for a copy that keeps its triangles in order) and its materials.
    pub fn with_tags_of(src: &TriMesh) -> TriMesh {
        TriMesh {
            triangle_materials: src.triangle_materials.clone(),
            face_ids: src.face_ids.clone(),
            materials: src.materials.clone(),
            ..TriMesh::default()
        }
    }
}
