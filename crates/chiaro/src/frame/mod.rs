//! The frame: everything one render reads, prepared once and shared by every
//! stage: image settings, camera, lights, and the draws (object meshes placed
//! in the world, with their materials and shading algorithm). The nouns
//! the pipeline, shadows, materials and sections share; it depends on none
//! of them.

pub mod surface;

use crate::camera::Bounds;
use crate::camera::Camera;
use crate::geometry::edges::EdgeGraph;
use crate::geometry::{flips_winding, normal_matrix, TriMesh};
use crate::lighting::{LightSet, ShadeMaterial};
use crate::scene::{EdgeModes, LineSettings, OutputEncoding, Shading, ShadowSettings, Transparency};
use glam::{Affine3A, Mat3, Vec3, Vec4};
use std::sync::Arc;
use surface::SurfaceMaps;

/// One object ready to draw.
#[derive(Clone, Debug)]
pub struct Draw {
    /// Object-space mesh with one unit normal per vertex.
    pub mesh: Arc<TriMesh>,
    pub world_from_object: Affine3A,
    /// Inverse transpose of the linear part: carries normals to world space.
    pub normal_from_object: Mat3,
    /// The transform mirrors (negative determinant): screen winding flips.
    pub flips_winding: bool,
    pub shading: Shading,
    /// Indexed by `mesh.triangle_materials` (or 0).
    pub materials: Vec<ShadeMaterial>,
    /// Gouraud: the material of each vertex (empty: material 0 for all).
    pub vertex_materials: Vec<u32>,
    pub cull_backfaces: bool,
    /// The mesh is a closed solid with outward faces (`geometry::solid`).
    pub closed: bool,
    /// How each material's triangles take part in visibility (by material id).
    pub layers: Vec<Layer>,
    /// The opacity K each material is drawn with (its own, or the x-ray one).
    pub view_opacity: Vec<f32>,
    pub casts_shadows: bool,
    pub receives_shadows: bool,
    /// World bounds of the placed mesh (None when it has no vertices).
    pub bounds: Option<Bounds>,
    /// Each material's textures (by material id; None or absent: plain colour).
    pub maps: Vec<Option<SurfaceMaps>>,
    /// Object-space tangent frames per vertex (xyz, handedness w), where a
    /// material perturbs the normal.
    pub tangents: Vec<Vec4>,
    /// The mesh's edges, where some are drawn, and which kinds are.
    pub edges: Option<Arc<EdgeGraph>>,
    pub edge_modes: EdgeModes,
}

/// How a triangle takes part in visibility.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Layer {
    /// Hides what is behind it.
    Opaque = 0,
    /// Opaque where a per-sample test passes (alpha cut-out, screen-door stipple).
    Tested = 1,
    /// Composited over what is behind it in depth order (eq. 12).
    Transparent = 2,
}

impl Draw {
    /// Places `mesh` (which must carry one normal per vertex) in the world.
    /// Gouraud lights vertices, so a vertex shared by triangles of different
    /// materials is split into one vertex per material.
    pub fn new(mesh: Arc<TriMesh>, world_from_object: Affine3A, shading: Shading, materials: Vec<ShadeMaterial>) -> Draw {
        let (mesh, vertex_materials) = if shading == Shading::Gouraud && !mesh.triangle_materials.is_empty() {
            let (split, ids) = split_vertices_by_material(&mesh);
            (Arc::new(split), ids)
        } else {
            (mesh, Vec::new())
        };
        Draw {
            mesh,
            world_from_object,
            normal_from_object: normal_matrix(&world_from_object),
            flips_winding: flips_winding(&world_from_object),
            shading,
            materials,
            vertex_materials,
            cull_backfaces: false,
            closed: false,
            layers: Vec::new(),
            view_opacity: Vec::new(),
            casts_shadows: true,
            receives_shadows: true,
            bounds: None,
            maps: Vec::new(),
            tangents: Vec::new(),
            edges: None,
            edge_modes: EdgeModes::NONE,
        }
    }

    /// The textures of material `m`, if it has any.
    #[inline]
    pub fn maps_of(&self, m: usize) -> Option<&SurfaceMaps> {
        self.maps.get(m).and_then(Option::as_ref)
    }

    /// The layer of triangle `t` (opaque when none is set).
    #[inline]
    pub fn layer_of_triangle(&self, t: usize) -> Layer {
        self.layers.get(self.material_of_triangle(t)).copied().unwrap_or(Layer::Opaque)
    }

    #[inline]
    pub fn material_of_triangle(&self, t: usize) -> usize {
        self.mesh.triangle_materials.get(t).copied().unwrap_or(0) as usize
    }

    #[inline]
    pub fn material_of_vertex(&self, v: usize) -> usize {
        self.vertex_materials.get(v).copied().unwrap_or(0) as usize
    }
}

/// Image size, sampling and output encoding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    pub width: u32,
    pub height: u32,
    pub samples: u32,
    pub background: Vec3,
    pub output: OutputEncoding,
    pub transparency: Transparency,
}

/// Everything one render reads.
pub struct Frame {
    pub target: Target,
    pub camera: Camera,
    pub lights: LightSet,
    pub draws: Vec<Draw>,
    pub shadow_settings: ShadowSettings,
    /// Edges and line views.
    pub lines: LineSettings,
    /// World bounds of everything drawn (None: nothing is).
    pub bounds: Option<Bounds>,
}

/// A copy of `mesh` in which every vertex belongs to triangles of one
/// material only, and the material id of each vertex.
fn split_vertices_by_material(mesh: &TriMesh) -> (TriMesh, Vec<u32>) {
    let mut out = TriMesh { triangles: Vec::with_capacity(mesh.triangles.len()), ..TriMesh::with_tags_of(mesh) };
    let mut remap: rustc_hash::FxHashMap<(u32, u32), u32> = rustc_hash::FxHashMap::default();
    let mut vertex_materials = Vec::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let m = mesh.triangle_materials.get(t).copied().unwrap_or(0);
        let new_tri = tri.map(|v| {
            *remap.entry((v, m)).or_insert_with(|| {
                out.positions.push(mesh.positions[v as usize]);
                if !mesh.normals.is_empty() {
                    out.normals.push(mesh.normals[v as usize]);
                }
                if !mesh.uvs.is_empty() {
                    out.uvs.push(mesh.uvs[v as usize]);
                }
                if !mesh.colors.is_empty() {
                    out.colors.push(mesh.colors[v as usize]);
                }
                vertex_materials.push(m);
                (out.positions.len() - 1) as u32
            })
        });
        out.triangles.push(new_tri);
    }
    (out, vertex_materials)
}

/// How many groups eq. 7 is split into for `draw`: one per shadow-casting
/// light besides the rest, when the draw receives shadows.
pub fn groups_of(frame: &Frame, draw: &Draw) -> usize {
    if draw.receives_shadows && frame.lights.shadowed > 0 {
        1 + frame.lights.shadowed
    } else {
        1
    }
}
