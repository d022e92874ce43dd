//! The library's front door: consumes a `Scene`; builds every object's
//! geometry once (in parallel), places it in the world with its materials,
//! sets up camera and lights, and renders frames of it.

use crate::camera::{fitted, Bounds, Camera};
use crate::geometry::edges::EdgeGraph;
use crate::geometry::solid::is_closed_solid;
use crate::geometry::{build_shape, object_transform, TriMesh};
use crate::lighting::LightSet;
use crate::materials::{prepare_file_material, prepare_scene_material};
use crate::texture::{project_uvs, tangent_frames};
use crate::pipeline::frame::{Draw, Frame, Layer, Target};
use crate::pipeline::samples::SUPPORTED_SAMPLES;
use crate::output::LineDrawing;
use crate::pipeline::overlay::{dash_lengths, hidden_line_color};
use crate::pipeline::resolve::{clamp_sample, encode};
use crate::pipeline::passes::{PassSet, Passes};
use crate::pipeline::{render_frame, render_frame_with_lines, render_frame_with_passes, FrameStats, RgbImage};
use crate::scene::limits::{MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE_PX as MAX_IMAGE_EDGE};
use crate::scene::{CameraSettings, HiddenEdges, Light, LineStyle, Material, Object, Scene, UvProjection};
use crate::section;
use glam::Vec3;
use crate::{Error, Result};
use rayon::prelude::*;
use std::sync::Arc;

/// The most triangles one scene may hold.
pub const MAX_SCENE_TRIANGLES: usize = 100_000_000;

/// A scene loaded and ready to render, any number of times.
pub struct Renderer {
    frame: Frame,
    bounds: Option<Bounds>,
    /// The scene's `render.cull_backfaces`.
    cull_backfaces: bool,
    warnings: Vec<String>,
}

impl Renderer {
    /// Builds the geometry of every object and prepares the frame.
    pub fn new(scene: &Scene) -> Result<Renderer> {
        let target = target_of(scene)?;
        let mut warnings = Vec::new();
        let draws: Vec<Draw> = scene
            .objects
            .par_iter()
            .enumerate()
            .map(|(i, object)| {
                let mut warnings = Vec::new();
                prepare_draw(scene, i, object, &mut warnings).map(|d| (d, warnings))
            })
            .collect::<Result<Vec<_>>>()?
            .into_iter()
            .map(|(d, w)| {
                warnings.extend(w);
                d
            })
            .collect();
        let triangles: usize = draws.iter().map(|d| d.mesh.triangles.len()).sum();
        if triangles > MAX_SCENE_TRIANGLES {
            return Err(Error::invalid(format!(
                "scene has {triangles} triangles, more than the limit of {MAX_SCENE_TRIANGLES}"
            )));
        }
        let each: Vec<Option<Bounds>> = draws.par_iter().map(draw_bounds).collect();
        let bounds = each.iter().flatten().copied().reduce(Bounds::union);
        let camera = Camera::new(&scene.camera, target.width as f32 / target.height as f32, bounds)?;
        let mut draws = draws;
        for (draw, b) in draws.iter_mut().zip(&each) {
            draw.bounds = *b;
        }
        let lights = LightSet::new(&scene.lights);
        let frame = Frame { target, camera, lights, draws, shadow_settings: scene.shadows, lines: scene.render.lines, bounds };
        let mut renderer = Renderer { frame, bounds, cull_backfaces: scene.render.cull_backfaces, warnings };
        renderer.cull_hidden_back_faces();
        Ok(renderer)
    }

    /// Moves the camera: the geometry stays as it was built.
    pub fn set_camera(&mut self, settings: &CameraSettings) -> Result<()> {
        let t = &self.frame.target;
        self.frame.camera = Camera::new(settings, t.width as f32 / t.height as f32, self.bounds)?;
        self.cull_hidden_back_faces();
        Ok(())
    }

    /// Replaces the lights (ambient, point, directional) of the scene.
    pub fn set_lights(&mut self, lights: &[Light]) {
        self.frame.lights = LightSet::new(lights);
    }

    /// `settings` as the camera sees them: with `fit`, the eye and target
    /// moved to frame every object (and `fit` turned off); otherwise as given.
    pub fn fitted_camera(&self, settings: &CameraSettings) -> CameraSettings {
        let t = &self.frame.target;
        fitted(settings, t.width as f32 / t.height as f32, self.bounds)
    }

    /// Back faces are culled where the scene asks for it, and on opaque closed
    /// solids that the camera sees from outside (`seen_from_outside`).
    fn cull_hidden_back_faces(&mut self) {
        let camera = &self.frame.camera;
        for draw in &mut self.frame.draws {
            let opaque = draw.layers.iter().all(|&l| l == Layer::Opaque);
            let hidden = opaque && draw.closed && draw.bounds.is_some_and(|b| seen_from_outside(&b, camera));
            draw.cull_backfaces = self.cull_backfaces || hidden;
        }
    }

    /// Renders one frame.
    pub fn render(&self) -> (RgbImage, FrameStats) {
        render_frame(&self.frame)
    }

    /// Renders one frame and the extra outputs `passes` asks for (linear
    /// RGBA, depth, object and triangle ids, normals); the image is the one
    /// `render` gives. Object ids index `Scene::objects` (one draw per object).
    pub fn render_with_passes(&self, passes: PassSet) -> (RgbImage, Passes, FrameStats) {
        render_frame_with_passes(&self.frame, passes)
    }

    /// Renders a line view (wireframe or hidden-line) as vector polylines.
    pub fn render_drawing(&self) -> Result<(LineDrawing, FrameStats)> {
        let lines = &self.frame.lines;
        if lines.style == LineStyle::Shaded {
            return Err(Error::invalid("a vector drawing needs a line view: set render.style to \"wireframe\" or \"hidden-line\""));
        }
        let (_, paths, stats) = render_frame_with_lines(&self.frame);
        let target = &self.frame.target;
        let bytes = |c: Vec3| {
            let mut out = [0u8; 3];
            encode(&clamp_sample(c).to_array(), target.output, &mut out);
            out
        };
        let color = bytes(hidden_line_color(lines, target.background));
        let hidden = match lines.hidden {
            HiddenEdges::None => None,
            HiddenEdges::Dashed => Some((color, Some(dash_lengths(lines)))),
            HiddenEdges::Faint => Some((color, None)),
        };
        let drawing = LineDrawing {
            width: target.width,
            height: target.height,
            background: bytes(target.background),
            color: bytes(lines.color),
            line_width: lines.width,
            hidden,
            paths,
        };
        Ok((drawing, stats))
    }

    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    /// World-space bounds of everything drawn (None for an empty scene).
    pub fn bounds(&self) -> Option<Bounds> {
        self.bounds
    }

    /// What was tolerated while loading (one line each).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    pub fn triangle_count(&self) -> usize {
        self.frame.draws.iter().map(|d| d.mesh.triangles.len()).sum()
    }
}

/// Image settings, checked against the limits.
fn target_of(scene: &Scene) -> Result<Target> {
    let im = &scene.image;
    if im.width == 0 || im.height == 0 || im.width > MAX_IMAGE_EDGE || im.height > MAX_IMAGE_EDGE {
        return Err(Error::invalid(format!(
            "image size {}x{} is outside 1..={MAX_IMAGE_EDGE} pixels per edge",
            im.width, im.height
        )));
    }
    if im.width as u64 * im.height as u64 > MAX_IMAGE_PIXELS {
        return Err(Error::invalid(format!("image of {}x{} has more than {MAX_IMAGE_PIXELS} pixels", im.width, im.height)));
    }
    if !SUPPORTED_SAMPLES.contains(&im.samples) {
        return Err(Error::invalid(format!("samples = {} is not one of {SUPPORTED_SAMPLES:?}", im.samples)));
    }
    Ok(Target {
        width: im.width,
        height: im.height,
        samples: im.samples,
        background: im.background,
        output: im.output,
        transparency: scene.render.transparency,
    })
}

/// Builds object `index`'s mesh and places it with its materials; what was
/// tolerated on the way (a model's texture that cannot be read) is added to `warnings`.
fn prepare_draw(scene: &Scene, index: usize, object: &Object, warnings: &mut Vec<String>) -> Result<Draw> {
    let at = |key: &str| format!("{} objects.{index}{key}", scene.origin);
    let mesh: TriMesh = build_shape(&object.shape, object.normals, object.crease_angle_deg)
        .map_err(|e| Error::scene(at(""), e.to_string()))?;
    let r = &scene.render;
    let (mut prepared, projection) = match &object.material {
        Some(name) => {
            let m = scene.materials.get(name).ok_or_else(|| Error::scene(at(".material"), format!("no material named `{name}`")))?;
            (vec![prepare_scene_material(m, r, &at(".material"))?], m.mapping.projection)
        }
        None if !mesh.materials.is_empty() => {
            let mut file_warnings = Vec::new();
            let p = mesh.materials.iter().map(|m| prepare_file_material(m, r, &mut file_warnings)).collect();
            warnings.extend(file_warnings.into_iter().map(|w| format!("{}: {w}", at(""))));
            (p, UvProjection::Mesh)
        }
        None => (vec![prepare_scene_material(&Material::DEFAULT, r, &at(""))?], UvProjection::Mesh),
    };
    let mut mesh = mesh;
    if object.material.is_some() {
        mesh.triangle_materials.clear();
    }
    let textured = prepared.iter().any(|p| p.maps.is_some());
    // Meshes without UVs (STL, PLY) get a box projection unless one is chosen.
    let projection = match projection {
        UvProjection::Mesh if textured && mesh.uvs.is_empty() => UvProjection::Box,
        p => p,
    };
    if textured && projection != UvProjection::Mesh {
        mesh = project_uvs(&mesh, projection);
    }
    let world_from_object = object_transform(object.position, object.rotation_deg, object.scale);
    let mesh = section::cut_object(scene, index, mesh, &world_from_object, &mut prepared, warnings)?;
    let shading = object.shading.unwrap_or(r.shading);
    let closed = is_closed_solid(&mesh);
    let materials = prepared.iter().map(|p| p.shade).collect();
    let mut draw = Draw::new(Arc::new(mesh), world_from_object, shading, materials);
    draw.closed = closed;
    draw.view_opacity = prepared.iter().map(|p| p.view_opacity).collect();
    draw.layers = prepared.iter().map(|p| p.layer).collect();
    if prepared.iter().any(|p| p.maps.as_ref().is_some_and(|m| m.perturbs_normal())) {
        draw.tangents = tangent_frames(&draw.mesh);
    }
    draw.maps = prepared.into_iter().map(|p| p.maps).collect();
    draw.casts_shadows = object.casts_shadows;
    draw.receives_shadows = object.receives_shadows;
    draw.edge_modes = object.edges.unwrap_or(r.lines.edges);
    if !draw.edge_modes.is_empty() {
        draw.edges = Some(Arc::new(EdgeGraph::build(&draw.mesh, &draw.world_from_object)));
    }
    Ok(draw)
}

/// The box around one draw's world-space vertices.
fn draw_bounds(d: &Draw) -> Option<Bounds> {
    let first = d.world_from_object.transform_point3(*d.mesh.positions.first()?);
    Some(d.mesh.positions.iter().fold(Bounds { min: first, max: first }, |b, &p| {
        let q = d.world_from_object.transform_point3(p);
        Bounds { min: b.min.min(q), max: b.max.max(q) }
    }))
}

/// True when the whole box `b` of a draw lies beyond the near plane, so the
/// eye is outside it and nothing of it is clipped open: a closed solid then
/// shows only its front faces, and its back faces can be skipped without
/// changing a pixel.
fn seen_from_outside(b: &Bounds, camera: &Camera) -> bool {
    b.corners().iter().all(|&c| -camera.view_from_world.transform_point3(c).z > camera.near)
}
