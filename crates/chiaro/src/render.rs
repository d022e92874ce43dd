//! The library's front door: consumes a `Scene`; builds every object's
//! geometry once (in parallel), places it in the world with its materials,
//! sets up camera and lights, and renders frames of it, on rayon's threads
//! or its own, until cancelled. Between frames any part of the scene may
//! change (`live`); each change redoes only what it invalidates.

mod live;
mod place;

use crate::camera::{fitted, Bounds, Camera};
use crate::cancel::CancelToken;
use crate::frame::{Draw, Frame, Layer, Target};
use crate::geometry::edges::EdgeGraph;
use crate::geometry::TriMesh;
use crate::lighting::LightSet;
use crate::materials::TextureCache;
use crate::memory::{self, Budget, Use};
use crate::output::LineDrawing;
use crate::pipeline::overlay::{dash_lengths, hidden_line_color};
use crate::pipeline::passes::{PassSet, Passes};
use crate::pipeline::resolve::{clamp_sample, encode};
use crate::pipeline::samples::SUPPORTED_SAMPLES;
use crate::pipeline::shadows::{build_shadows, ShadowCache, ShadowWork};
use crate::pipeline::{
    render_frame, render_frame_with_lines, render_frame_with_passes, take_frame_memory, FrameStats, RgbImage, VertexBuffers,
};
use crate::scene::limits::{MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE_PX as MAX_IMAGE_EDGE};
use crate::scene::{CameraSettings, HiddenEdges, Light, LineStyle, Scene};
use crate::shadow::Shadows;
use crate::{Error, Result};
use glam::{Vec2, Vec3};
use place::{build_objects, instance_count, place, Built, Placed, Solids, Unit};
use rayon::prelude::*;
use std::sync::{Arc, Mutex};
use std::time::Instant;

pub use crate::scene::limits::MAX_SCENE_TRIANGLES;

/// The most threads a renderer may be given.
pub const MAX_THREADS: usize = 1024;

/// One object as the renderer draws it (`Renderer::drawn`): its mesh after
/// section cuts (and Gouraud's split of vertices between materials), in its
/// own coordinates.
#[derive(Clone, Copy, Debug)]
pub struct DrawnObject<'a> {
    pub mesh: &'a TriMesh,
    /// A closed solid seen from outside: its back faces are skipped.
    pub closed: bool,
    /// Materials it is drawn with: its own, and the caps' of each section that closes it.
    pub materials: usize,
    /// Its edges, where some are drawn.
    pub edges: Option<&'a EdgeGraph>,
    draw: &'a Draw,
}

impl<'a> DrawnObject<'a> {
    /// The colour texture of its material `m`, if that has one.
    pub fn texture(&self, m: usize) -> Option<&'a Arc<crate::texture::Texture>> {
        self.draw.maps_of(m).and_then(|maps| maps.albedo.as_ref())
    }
}

/// A scene loaded and ready to render, any number of times, and changed
/// between frames (`set_*`, `update`) at the cost of what each change
/// invalidates. `render` takes `&self`: one renderer may be shared by threads.
pub struct Renderer {
    /// The scene as the renderer shows it, every change applied.
    scene: Scene,
    /// By unit (one copy of an object: each of its placements, or the object
    /// itself; in object order): what is kept of it besides its draw.
    objects: Vec<Placed>,
    /// By object: its first unit; then the number of units.
    first_unit: Vec<usize>,
    /// By unit: the draw of a hidden object's copy (visible ones are in `frame.draws`).
    hidden: Vec<Option<Draw>>,
    /// The visible units' draws, in unit order, with camera and lights.
    frame: Frame,
    bounds: Option<Bounds>,
    warnings: Vec<String>,
    textures: TextureCache,
    /// Changes whenever a shadow caster's geometry, placement, visibility or opacity does.
    casters_version: u64,
    shadow_cache: Mutex<ShadowCache>,
    /// The vertex stage's buffers, kept between frames.
    vertex_buffers: VertexBuffers,
    /// The renderer's own threads (None: rayon's global pool).
    pool: Option<rayon::ThreadPool>,
    cancel: CancelToken,
    /// The most bytes a frame may hold (`memory`).
    memory_limit: u64,
}

impl Renderer {
    /// Builds the geometry of every object and prepares the frame.
    pub fn new(scene: &Scene) -> Result<Renderer> {
        scene.validate()?;
        target_of(scene)?;
        let built = build_objects(scene, &(0..scene.objects.len()).collect::<Vec<_>>())?;
        Renderer::with_meshes(scene, built, TextureCache::default())
    }

    /// A renderer of `scene` whose objects' meshes are already `built`.
    fn with_meshes(scene: &Scene, built: Vec<Built>, textures: TextureCache) -> Result<Renderer> {
        let target = target_of(scene)?;
        let first_unit = first_units(scene);
        let units: Vec<Unit> = (0..scene.objects.len()).flat_map(|i| (0..instance_count(&scene.objects[i])).map(move |k| (i, k))).collect();
        let solids = Solids::default();
        let (objects, draws): (Vec<Placed>, Vec<Draw>) = units
            .into_par_iter()
            .map(|(i, k)| place(scene, (i, k), built[i].clone(), &textures, &solids))
            .collect::<Result<Vec<_>>>()?
            .into_iter()
            .unzip();
        check_triangles(&draws)?;
        let bounds = union_of_bounds(&draws);
        let camera = Camera::new(&scene.camera, target.width as f32 / target.height as f32, bounds)?;
        let lights = LightSet::new(&scene.lights);
        let frame = Frame { target, camera, lights, draws, shadow_settings: scene.shadows, lines: scene.render.lines, bounds };
        let mut renderer = Renderer {
            scene: scene.clone(),
            hidden: objects.iter().map(|_| None).collect(),
            objects,
            first_unit,
            frame,
            bounds,
            warnings: Vec::new(),
            textures,
            casters_version: 0,
            shadow_cache: Mutex::default(),
            vertex_buffers: VertexBuffers::default(),
            pool: None,
            cancel: CancelToken::new(),
            memory_limit: memory::default_limit(),
        };
        renderer.collect_warnings();
        renderer.cull_hidden_back_faces();
        Ok(renderer)
    }

    /// `new`, with the objects built on `threads` threads of the renderer's
    /// own, which then render its frames and carry out its changes too
    /// (`set_threads`).
    pub fn with_threads(scene: &Scene, threads: usize) -> Result<Renderer> {
        let pool = thread_pool(threads)?;
        let mut renderer = pool.install(|| Renderer::new(scene))?;
        renderer.pool = Some(pool);
        Ok(renderer)
    }

    /// Renders frames, and rebuilds what later changes invalidate, on
    /// `threads` threads of the renderer's own (instead of rayon's global
    /// pool), so renderers in one process do not compete.
    pub fn set_threads(&mut self, threads: usize) -> Result<()> {
        self.pool = Some(thread_pool(threads)?);
        Ok(())
    }

    /// The threads a frame is rendered on.
    pub fn threads(&self) -> usize {
        self.pool.as_ref().map_or_else(rayon::current_num_threads, rayon::ThreadPool::current_num_threads)
    }

    /// A handle whose `cancel()`, from any thread, stops the frame being
    /// rendered (and later ones, until `reset()`) with `Error::Cancelled`.
    pub fn cancel_handle(&self) -> CancelToken {
        self.cancel.clone()
    }

    /// Reads `token` (for instance made from the caller's own flag) instead.
    pub fn set_cancel_token(&mut self, token: CancelToken) {
        self.cancel = token;
    }

    /// Moves the camera: the geometry stays as it was built, and so do the
    /// shadow maps and the rays' BVH.
    pub fn set_camera(&mut self, settings: &CameraSettings) -> Result<()> {
        self.check_change(|s| s.camera = settings.clone())?;
        let t = &self.frame.target;
        self.frame.camera = Camera::new(settings, t.width as f32 / t.height as f32, self.bounds)?;
        self.scene.camera = settings.clone();
        self.cull_hidden_back_faces();
        Ok(())
    }

    /// Replaces the lights (ambient, point, directional) of the scene; the
    /// shadow maps of lights that did not move are kept.
    pub fn set_lights(&mut self, lights: &[Light]) -> Result<()> {
        self.check_change(|s| s.lights = lights.to_vec())?;
        self.frame.lights = LightSet::new(lights);
        self.scene.lights = lights.to_vec();
        Ok(())
    }

    /// Fails, with the parser's own one-line reason, unless the scene with
    /// `change` made to it passes `Scene::validate`; the renderer is untouched.
    fn check_change(&self, change: impl FnOnce(&mut Scene)) -> Result<()> {
        let mut scene = self.scene.clone();
        change(&mut scene);
        scene.validate()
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
        let all = self.scene.render.cull_backfaces;
        for draw in self.frame.draws.iter_mut().chain(self.hidden.iter_mut().flatten()) {
            let opaque = draw.layers.iter().all(|&l| l == Layer::Opaque);
            let hidden = opaque && draw.closed && draw.bounds.is_some_and(|b| seen_from_outside(&b, camera));
            draw.cull_backfaces = all || hidden;
        }
    }

    /// The most bytes one of its frames may hold, meshes included: a frame
    /// that would need more fails before allocating (`memory`).
    pub fn memory_limit(&self) -> u64 {
        self.memory_limit
    }

    /// Sets `memory_limit` (`None`: the process's default, `memory::default_limit`).
    pub fn set_memory_limit(&mut self, bytes: Option<u64>) {
        self.memory_limit = bytes.unwrap_or_else(memory::default_limit);
    }

    /// The memory count of a frame with passes `set`: the meshes it draws
    /// (a mesh that several draws share, once) and its own buffers, before
    /// the shadows are counted.
    fn budget(&self, set: PassSet) -> Result<Budget> {
        let mut budget = Budget::new(self.memory_limit);
        let (bytes, triangles) = self.meshes();
        budget.take(Use::Geometry, bytes, || format!("the meshes of {triangles} triangles"))?;
        take_frame_memory(&self.frame, set, &mut budget)?;
        Ok(budget)
    }

    /// The bytes of the meshes its objects are drawn with, hidden ones
    /// included; a mesh that several draws share (the placements of an
    /// object, objects of one file) counts once.
    pub fn mesh_bytes(&self) -> u64 {
        self.meshes().0
    }

    fn meshes(&self) -> (u64, usize) {
        let draws = self.frame.draws.iter().chain(self.hidden.iter().flatten());
        let mut seen = rustc_hash::FxHashSet::default();
        let meshes = draws.map(|d| &d.mesh).filter(|m| seen.insert(Arc::as_ptr(m)));
        meshes.fold((0, 0), |(b, t), m| (b + m.bytes(), t + m.triangles.len()))
    }

    /// Renders one frame; fails with `Error::Cancelled` when cancelled.
    pub fn render(&self) -> Result<(RgbImage, FrameStats)> {
        self.in_pool(|| {
            let start = Instant::now();
            let mut budget = self.budget(PassSet::NONE)?;
            let (shadows, work) = self.shadows(&mut budget)?;
            let shadow_ms = start.elapsed().as_secs_f64() * 1e3;
            let (image, stats) = render_frame(&self.frame, &self.vertex_buffers, &shadows, &self.cancel)?;
            Ok((image, with_shadow_stats(stats, shadow_ms, work, &budget)))
        })
    }

    /// Renders one frame and the extra outputs `passes` asks for (linear
    /// RGBA, depth, object and triangle ids, normals); the image is the one
    /// `render` gives. Object ids index `Scene::objects`.
    pub fn render_with_passes(&self, passes: PassSet) -> Result<(RgbImage, Passes, FrameStats)> {
        self.in_pool(|| {
            let start = Instant::now();
            let mut budget = self.budget(passes)?;
            let (shadows, work) = self.shadows(&mut budget)?;
            let shadow_ms = start.elapsed().as_secs_f64() * 1e3;
            let (image, mut extra, stats) = render_frame_with_passes(&self.frame, &self.vertex_buffers, &shadows, &self.cancel, passes)?;
            self.draw_ids_to_object_ids(&mut extra);
            Ok((image, extra, with_shadow_stats(stats, shadow_ms, work, &budget)))
        })
    }

    /// The id pass names draws (the visible units in order); users know
    /// objects and their placements.
    fn draw_ids_to_object_ids(&self, passes: &mut Passes) {
        let units: Vec<(u32, u32)> =
            (0..self.hidden.len()).filter(|&u| self.hidden[u].is_none()).map(|u| self.unit(u)).map(|(i, k)| (i as u32, k as u32)).collect();
        for id in passes.ids.iter_mut().flatten().filter(|id| id.object != u32::MAX) {
            (id.object, id.instance) = units[id.object as usize];
        }
    }

    /// The units (copies) of object `i`.
    fn units_of(&self, i: usize) -> std::ops::Range<usize> {
        self.first_unit[i]..self.first_unit[i + 1]
    }

    /// The object and placement of unit `u`.
    fn unit(&self, u: usize) -> Unit {
        let i = self.first_unit.partition_point(|&first| first <= u) - 1;
        (i, u - self.first_unit[i])
    }

    /// Renders a line view (wireframe or hidden-line) as vector polylines.
    pub fn render_drawing(&self) -> Result<(LineDrawing, FrameStats)> {
        let lines = &self.frame.lines;
        if lines.style == LineStyle::Shaded {
            return Err(Error::invalid("a vector drawing needs a line view: set render.style to \"wireframe\" or \"hidden-line\""));
        }
        let budget = self.budget(PassSet::NONE)?;
        let (_, paths, stats) =
            self.in_pool(|| render_frame_with_lines(&self.frame, &self.vertex_buffers, &Shadows::default(), &self.cancel))?;
        let stats = FrameStats { memory_bytes: budget.used(), ..stats };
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

    /// Runs `f` on the renderer's own threads, if it has them.
    pub(crate) fn in_pool<T: Send>(&self, f: impl FnOnce() -> T + Send) -> T {
        match &self.pool {
            Some(pool) => pool.install(f),
            None => f(),
        }
    }

    /// The shadows of this frame: kept maps and BVH, the others built.
    fn shadows(&self, budget: &mut Budget) -> Result<(Shadows, ShadowWork)> {
        if self.frame.lines.style != LineStyle::Shaded {
            return Ok((Shadows::default(), ShadowWork::default()));
        }
        let mut cache = self.shadow_cache.lock().unwrap_or_else(|e| e.into_inner());
        build_shadows(&self.frame, self.casters_version, &mut cache, budget, &self.cancel)
    }

    /// Where world point `p` lands in the image, in pixels (pixel centres at
    /// +½, y down); None when it is not in front of the eye.
    pub fn to_pixel(&self, p: Vec3) -> Option<Vec2> {
        let c = self.frame.camera.clip_from_world * p.extend(1.0);
        let t = &self.frame.target;
        (c.w > 0.0).then(|| Vec2::new((c.x / c.w + 1.0) * 0.5 * t.width as f32, (1.0 - c.y / c.w) * 0.5 * t.height as f32))
    }

    /// Object `i` as it is drawn now (its first placement); None when it is
    /// hidden or there is no such object.
    pub fn drawn(&self, i: usize) -> Option<DrawnObject<'_>> {
        let slot = self.draw_slot(*self.first_unit.get(i).filter(|_| i < self.scene.objects.len())?)?;
        let draw = &self.frame.draws[slot];
        Some(DrawnObject { mesh: &draw.mesh, closed: draw.closed, materials: draw.materials.len(), edges: draw.edges.as_deref(), draw })
    }

    /// Where unit `u`'s draw is in `frame.draws` (the visible units in order).
    fn draw_slot(&self, u: usize) -> Option<usize> {
        let visible = |j: usize| self.hidden[j].is_none();
        (u < self.hidden.len() && visible(u)).then(|| (0..u).filter(|&j| visible(j)).count())
    }

    /// The scene as the renderer shows it, with every change applied.
    pub fn scene(&self) -> &Scene {
        &self.scene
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

    /// The warnings of every unit, each line once (copies and objects
    /// sharing a file share its importer's lines).
    fn collect_warnings(&mut self) {
        let mut seen = std::collections::HashSet::new();
        let lines = self.objects.iter().flat_map(|p| p.loaded.iter().chain(&p.warnings));
        self.warnings = lines.filter(|w| seen.insert(w.as_str())).cloned().collect();
    }
}

/// `stats` of a frame whose shadows took `shadow_ms` and `work`.
fn with_shadow_stats(stats: FrameStats, shadow_ms: f64, work: ShadowWork, budget: &Budget) -> FrameStats {
    FrameStats {
        memory_bytes: budget.used(),
        shadow_ms,
        shadow_maps_rendered: work.maps_rendered,
        bvh_built: work.bvh_built,
        total_ms: stats.total_ms + shadow_ms,
        ..stats
    }
}

/// A pool of `threads` threads (1..=MAX_THREADS) for one renderer.
fn thread_pool(threads: usize) -> Result<rayon::ThreadPool> {
    if threads == 0 || threads > MAX_THREADS {
        return Err(Error::invalid(format!("threads = {threads} is outside 1..={MAX_THREADS}")));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("chiaro-render-{i}"))
        .build()
        .map_err(|e| Error::invalid(format!("cannot start {threads} render threads: {e}")))
}

/// By object: its first unit (one per placement, or one); then the number of units.
fn first_units(scene: &Scene) -> Vec<usize> {
    let mut first = vec![0];
    for o in &scene.objects {
        first.push(first[first.len() - 1] + instance_count(o));
    }
    first
}

/// Refuses scenes of more than `MAX_SCENE_TRIANGLES` triangles.
fn check_triangles(draws: &[Draw]) -> Result<()> {
    let triangles: usize = draws.iter().map(|d| d.mesh.triangles.len()).sum();
    if triangles > MAX_SCENE_TRIANGLES {
        return Err(Error::invalid(format!("scene has {triangles} triangles, more than the limit of {MAX_SCENE_TRIANGLES}")));
    }
    Ok(())
}

/// The box around the bounds of `draws`.
fn union_of_bounds(draws: &[Draw]) -> Option<Bounds> {
    draws.iter().filter_map(|d| d.bounds).reduce(Bounds::union)
}

/// Image settings, checked against the limits.
fn target_of(scene: &Scene) -> Result<Target> {
    let im = &scene.image;
    if im.width == 0 || im.height == 0 || im.width > MAX_IMAGE_EDGE || im.height > MAX_IMAGE_EDGE {
        return Err(Error::invalid(format!("image size {}x{} is outside 1..={MAX_IMAGE_EDGE} pixels per edge", im.width, im.height)));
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

/// True when the whole box `b` of a draw lies beyond the near plane, so the
/// eye is outside it and nothing of it is clipped open: a closed solid then
/// shows only its front faces, and its back faces can be skipped without
/// changing a pixel.
fn seen_from_outside(b: &Bounds, camera: &Camera) -> bool {
    b.corners().iter().all(|&c| -camera.view_from_world.transform_point3(c).z > camera.near)
}
