//! One object made ready to draw, in steps that a change can redo one at a
//! time: its mesh built from its shape (the only step that reads files,
//! done once), its materials resolved, its mesh given UVs and cut by the
//! sections, and its draw (placement, Gouraud's split, tangents, edges).

use crate::camera::Bounds;
use crate::error::show_number;
use crate::frame::Draw;
use crate::geometry::edges::EdgeGraph;
use crate::geometry::solid::is_closed_solid;
use crate::geometry::topology::Topology;
use crate::geometry::{object_transform, TriMesh};
use crate::materials::{prepare_file_material, prepare_scene_material, Prepared, TextureCache};
use crate::scene::{EdgeModes, Material, Object, Scene, Shape, UvProjection};
use crate::section;
use crate::shapes::build_shape_reporting;
use crate::texture::{project_uvs, tangent_frames};
use crate::{Error, Result};
use glam::{Affine3A, Vec3};
use rayon::prelude::*;
use rustc_hash::FxHashMap;
use std::sync::{Arc, Mutex};

/// What the renderer keeps of one copy of an object besides its draw.
pub(super) struct Placed {
    /// The mesh built from the object's shape, before materials and sections change it.
    pub built: Arc<TriMesh>,
    /// What the importer of its file tolerated.
    pub loaded: Arc<[String]>,
    /// `built` with its UVs projected and cut by the sections (before Gouraud splits it).
    pub cut: Arc<TriMesh>,
    /// The projection `cut`'s UVs were made with (`Mesh`: its own).
    pub projection: UvProjection,
    /// The sections whose caps `cut` carries, in order (their materials follow the object's).
    pub capped: Vec<usize>,
    /// The edges of the draw's mesh, built the first time some are drawn.
    pub edges: Option<Arc<EdgeGraph>>,
    /// What was tolerated while placing it (one line each).
    pub warnings: Vec<String>,
}

/// The meshes of objects `list` (indices into `scene.objects`), in order:
/// objects of the same shape with the same normal settings (the same file
/// with the same import options, say) share one mesh, built (and the file
/// read) once.
pub(super) fn build_objects(scene: &Scene, list: &[usize]) -> Result<Vec<Built>> {
    let mut first_of: FxHashMap<String, usize> = FxHashMap::default();
    let sources: Vec<usize> = list.iter().map(|&i| *first_of.entry(shape_key(&scene.objects[i])).or_insert(i)).collect();
    let distinct: Vec<usize> = list.iter().zip(&sources).filter(|(i, s)| i == s).map(|(&i, _)| i).collect();
    let built: FxHashMap<usize, Built> = distinct.par_iter().map(|&i| build_object(scene, i).map(|b| (i, b))).collect::<Result<_>>()?;
    Ok(sources.iter().map(|s| built[s].clone()).collect())
}

/// What an object's built mesh depends on: its shape and normal settings
/// (inline arrays by identity, not by value, so large ones are not compared).
fn shape_key(o: &Object) -> String {
    match &o.shape {
        Shape::Arrays(arrays) => format!("arrays {:p} {:?} {:?}", Arc::as_ptr(arrays), o.normals, o.crease_angle_deg.map(f32::to_bits)),
        shape => format!("{shape:?} {:?} {:?}", o.normals, o.crease_angle_deg.map(f32::to_bits)),
    }
}

/// Builds object `index`'s mesh from its shape (reading its file, if any).
fn build_object(scene: &Scene, index: usize) -> Result<Built> {
    let object = &scene.objects[index];
    let mut warnings = Vec::new();
    let mesh = build_shape_reporting(&object.shape, object.normals, object.crease_angle_deg, &mut warnings)
        .map_err(|e| Error::scene(format!("{} objects.{index}", scene.origin), e.to_string()))?;
    Ok((Arc::new(mesh), warnings.into()))
}

/// One copy of an object as the renderer draws it: (object index, placement index).
pub(super) type Unit = (usize, usize);

/// An object's mesh as built from its shape, and what its file's importer
/// tolerated (kept with it: the file is read once).
pub(super) type Built = (Arc<TriMesh>, Arc<[String]>);

/// The object's placement in the world.
pub(super) fn transform_of(object: &Object) -> Affine3A {
    object_transform(object.position, object.rotation_deg, object.scale)
}

/// How many times the object is drawn: once per placement, or once.
pub(super) fn instance_count(object: &Object) -> usize {
    object.placements.len().max(1)
}

/// The placement in the world of the object's copy `instance`: its own
/// transform after that of the placement (`Object::placements`).
pub(super) fn instance_transform(object: &Object, instance: usize) -> Affine3A {
    match object.placements.get(instance) {
        Some(p) => transform_of(object) * object_transform(p.position, p.rotation_deg, p.scale),
        None => transform_of(object),
    }
}

/// Object `index`'s materials ready to draw (its scene material, its file's
/// own, or the default), and the UV projection its textures need (`Mesh`
/// when untextured); a model's texture that cannot be read adds a warning.
pub(super) fn object_materials(
    scene: &Scene,
    index: usize,
    built: &TriMesh,
    textures: &TextureCache,
    warnings: &mut Vec<String>,
) -> Result<(Vec<Prepared>, UvProjection)> {
    let at = |key: &str| format!("{} objects.{index}{key}", scene.origin);
    let r = &scene.render;
    // Vertex colours replace C, as a texture does: under them C counts as white.
    let coloured = |m: &Material| if built.colors.is_empty() { m.clone() } else { Material { color: Vec3::ONE, ..m.clone() } };
    let (prepared, projection) = match &scene.objects[index].material {
        Some(name) => {
            let m = scene.materials.get(name).ok_or_else(|| Error::scene(at(".material"), format!("no material named `{name}`")))?;
            (vec![prepare_scene_material(&coloured(m), r, &at(".material"), textures)?], m.mapping.projection)
        }
        None if !built.materials.is_empty() => {
            let mut file_warnings = Vec::new();
            let p = built.materials.iter().map(|m| prepare_file_material(m, r, &mut file_warnings, textures)).collect();
            warnings.extend(file_warnings.into_iter().map(|w| format!("{}: {w}", at(""))));
            (p, UvProjection::Mesh)
        }
        None => (vec![prepare_scene_material(&coloured(&Material::DEFAULT), r, &at(""), textures)?], UvProjection::Mesh),
    };
    let textured = prepared.iter().any(|p| p.maps.is_some());
    // Meshes without UVs (STL, PLY) get a box projection unless one is chosen.
    let projection = match projection {
        _ if !textured => UvProjection::Mesh,
        UvProjection::Mesh if built.uvs.is_empty() => UvProjection::Box,
        p => p,
    };
    Ok((prepared, projection))
}

/// Copy `instance` of object `index`, whose mesh is `built`, placed with its
/// materials and cut by the sections; what was tolerated goes to
/// `Placed::warnings`. Uncut copies share `built`.
pub(super) fn place(
    scene: &Scene,
    (index, instance): Unit,
    (built, loaded): Built,
    textures: &TextureCache,
    solids: &Solids,
) -> Result<(Placed, Draw)> {
    let object = &scene.objects[index];
    let mut warnings = Vec::new();
    let (mut prepared, projection) = object_materials(scene, index, &built, textures, &mut warnings)?;
    let world_from_object = instance_transform(object, instance);
    let recolours = object.material.is_some() && !built.triangle_materials.is_empty();
    let cuts = scene.sections.iter().any(|s| s.cuts(index));
    let (cut, capped) = if recolours || cuts || projection != UvProjection::Mesh {
        let mut mesh = (*built).clone();
        if object.material.is_some() {
            mesh.triangle_materials.clear();
        }
        if projection != UvProjection::Mesh {
            mesh = project_uvs(&mesh, projection);
        }
        let (mesh, capped) = section::cut_object(scene, index, mesh, &world_from_object, &mut prepared, &mut warnings, textures)?;
        (Arc::new(mesh), capped)
    } else {
        (built.clone(), Vec::new())
    };
    let mut placed = Placed { built, loaded, cut, projection, capped, edges: None, warnings };
    let shading = object.shading.unwrap_or(scene.render.shading);
    let mut draw = Draw::new(placed.cut.clone(), world_from_object, shading, Vec::new());
    draw.closed = solids.closed(&draw.mesh);
    set_materials(&mut draw, prepared);
    draw.casts_shadows = object.casts_shadows;
    draw.receives_shadows = object.receives_shadows;
    draw.bounds = draw_bounds(&draw);
    check_precision(index, draw.bounds.as_ref())?;
    set_edges(&mut placed, &mut draw, object.edges.unwrap_or(scene.render.lines.edges), None);
    Ok((placed, draw))
}

/// Which meshes are closed solids (`geometry::solid`), found once per mesh
/// for the copies placed together that share it; keyed by the mesh's
/// address, so it lives no longer than one batch of placing.
#[derive(Default)]
pub(super) struct Solids(Mutex<FxHashMap<usize, bool>>);

impl Solids {
    fn closed(&self, mesh: &Arc<TriMesh>) -> bool {
        let key = Arc::as_ptr(mesh) as usize;
        if let Some(&closed) = self.0.lock().unwrap_or_else(|e| e.into_inner()).get(&key) {
            return closed;
        }
        let closed = is_closed_solid(mesh, &Topology::new(mesh));
        self.0.lock().unwrap_or_else(|e| e.into_inner()).insert(key, closed);
        closed
    }
}

/// Gives `draw` the materials `prepared` (by material id): coefficients,
/// opacity as drawn, layers, textures, and the tangent frames that normal
/// and bump maps need (kept when it has them already).
pub(super) fn set_materials(draw: &mut Draw, prepared: Vec<Prepared>) {
    draw.materials = prepared.iter().map(|p| p.shade).collect();
    draw.view_opacity = prepared.iter().map(|p| p.view_opacity).collect();
    draw.layers = prepared.iter().map(|p| p.layer).collect();
    if !prepared.iter().any(|p| p.maps.as_ref().is_some_and(|m| m.perturbs_normal())) {
        draw.tangents = Vec::new();
    } else if draw.tangents.is_empty() {
        draw.tangents = tangent_frames(&draw.mesh);
    }
    draw.maps = prepared.into_iter().map(|p| p.maps).collect();
}

/// Draws the edges of kinds `modes` of `draw`, building its edge graph the
/// first time any are asked for (from `topology`, the mesh's, where the
/// caller has it already).
pub(super) fn set_edges(placed: &mut Placed, draw: &mut Draw, modes: EdgeModes, topology: Option<&Topology>) {
    draw.edge_modes = modes;
    if !modes.is_empty() && placed.edges.is_none() {
        let built;
        let topology = match topology {
            Some(t) => t,
            None => {
                built = Topology::new(&draw.mesh);
                &built
            }
        };
        placed.edges = Some(Arc::new(EdgeGraph::build(&draw.mesh, topology, &draw.world_from_object)));
    }
    draw.edges = if modes.is_empty() { None } else { placed.edges.clone() };
}

/// An object must span this many steps of the f32 grid where it lies (fewer,
/// and its vertices fall on a handful of grid points: nothing recognisable).
const MIN_PRECISION_STEPS: f32 = 4.0;

/// Refuses object `index` when its world box `bounds` is so small for its
/// distance from the origin that 32-bit coordinates would collapse it: the
/// grid of f32 values near |x| is |x|·ε wide (ε = 2⁻²³), so an object of size
/// s at distance d keeps about s / (d·ε) distinct coordinates across.
pub(super) fn check_precision(index: usize, bounds: Option<&Bounds>) -> Result<()> {
    let Some(b) = bounds else { return Ok(()) };
    let distance = b.min.abs().max(b.max.abs()).max_element();
    let size = (b.max - b.min).max_element();
    let step = distance * f32::EPSILON;
    if size >= MIN_PRECISION_STEPS * step {
        return Ok(());
    }
    Err(Error::invalid(format!(
        "objects.{index} is {} across but {} from the origin, where 32-bit coordinates are {} apart: it would collapse; move the scene nearer the origin",
        show_number(size),
        show_number(distance),
        show_number(step)
    )))
}

/// The box around one draw's world-space vertices.
pub(super) fn draw_bounds(d: &Draw) -> Option<Bounds> {
    world_bounds(&d.mesh, &d.world_from_object)
}

/// The world box of `mesh` placed by `world_from_object`.
pub(super) fn world_bounds(mesh: &TriMesh, world_from_object: &Affine3A) -> Option<Bounds> {
    let first = world_from_object.transform_point3(*mesh.positions.first()?);
    Some(mesh.positions.iter().fold(Bounds { min: first, max: first }, |b, &p| {
        let q = world_from_object.transform_point3(p);
        Bounds { min: b.min.min(q), max: b.max.max(q) }
    }))
}
