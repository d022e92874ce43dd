//! Changes between two frames of one renderer, each redoing only what it
//! invalidates:
//!
//! | change | redone |
//! |---|---|
//! | camera | view, back-face culling (shadow maps kept) |
//! | lights | the light set; maps of lights that did not move are kept |
//! | material | its users' coefficients, layers and textures (textures kept where their file is) |
//! | shading of an object | its draw from its cut mesh (Gouraud's split) |
//! | visibility, transform | the draw's placement and bounds; the camera's clip distances; shadows |
//! | edges, line style | edge choice; an edge graph is built the first time it is needed |
//! | section planes | the cut of the objects they touch, from their built meshes |
//! | render and shadow settings | what depends on them |
//!
//! Geometry is built from its shape (files read) only by `Renderer::new`
//! and by `update` for objects whose shape or normals changed. Shadow maps
//! and the rays' BVH are remade only after a change to a caster (its mesh,
//! placement, visibility, opacity), or to the light or settings they came from.

use super::place::{
    build_object, check_precision, draw_bounds, object_materials, place, set_edges, set_materials, transform_of, world_bounds, Placed,
};
use super::{check_triangles, target_of, union_of_bounds, Renderer};
use crate::camera::Camera;
use crate::frame::Draw;
use crate::geometry::{flips_winding, normal_matrix};
use crate::materials::Prepared;
use crate::scene::{
    EdgeModes, ImageSettings, LineSettings, Material, Object, RenderSettings, Scene, SectionPlane, Shading, ShadowSettings,
};
use crate::section;
use crate::texture::tangent_frames;
use crate::{Error, Result};
use glam::Vec3;
use rayon::prelude::*;
use std::sync::Arc;

/// What a material change makes of one object.
enum Refresh {
    /// The same mesh with these materials.
    Materials(Vec<Prepared>),
    /// Placed again (its textures need other UVs).
    Placed(Box<(Placed, Draw)>),
}

impl Renderer {
    /// Sets the material called `name` (adding it if new) and redraws its
    /// users with it: their geometry is kept, and so are the textures whose
    /// files did not change.
    pub fn set_material(&mut self, name: &str, material: &Material) -> Result<()> {
        let previous = self.scene.materials.insert(name.to_string(), material.clone());
        let users: Vec<usize> = (0..self.objects.len()).filter(|&i| self.scene.objects[i].material.as_deref() == Some(name)).collect();
        let result = self.scene.validate().and_then(|()| self.refresh_materials(&users));
        if result.is_err() {
            match previous {
                Some(m) => self.scene.materials.insert(name.to_string(), m),
                None => self.scene.materials.remove(name),
            };
        }
        result
    }

    /// Draws object `i` with `shading`.
    pub fn set_object_shading(&mut self, i: usize, shading: Shading) -> Result<()> {
        self.check_object(i)?;
        self.scene.objects[i].shading = Some(shading);
        self.reshade(i);
        Ok(())
    }

    /// Shows or hides object `i`: a hidden object is not drawn, casts no
    /// shadow and is left out of the bounds (camera fit, clip distances).
    pub fn set_object_visible(&mut self, i: usize, visible: bool) -> Result<()> {
        self.check_object(i)?;
        if self.is_visible(i) == visible {
            return Ok(());
        }
        let slot = self.slot(i);
        if visible {
            let draw = self.hidden[i].take().expect("a hidden object keeps its draw");
            self.frame.draws.insert(slot, draw);
        } else {
            self.hidden[i] = Some(self.frame.draws.remove(slot));
        }
        self.casters_changed();
        self.refresh_bounds()
    }

    /// True when object `i` is drawn.
    pub fn is_visible(&self, i: usize) -> bool {
        self.hidden.get(i).is_some_and(Option::is_none)
    }

    /// Places object `i` at `position`, turned by `rotation_deg` (about x,
    /// then y, then z) and scaled by `scale`: only its matrices and bounds
    /// change, unless section planes cut it (then it is cut again).
    pub fn set_object_transform(&mut self, i: usize, position: Vec3, rotation_deg: Vec3, scale: Vec3) -> Result<()> {
        self.check_object(i)?;
        self.check_change(|s| (s.objects[i].position, s.objects[i].rotation_deg, s.objects[i].scale) = (position, rotation_deg, scale))?;
        let object = &mut self.scene.objects[i];
        let previous = (object.position, object.rotation_deg, object.scale);
        (object.position, object.rotation_deg, object.scale) = (position, rotation_deg, scale);
        if self.scene.sections.iter().any(|s| s.cuts(i)) {
            let result = self.place_again(&[i]);
            if result.is_err() {
                let object = &mut self.scene.objects[i];
                (object.position, object.rotation_deg, object.scale) = previous;
            }
            return result;
        }
        let (placed, draw, scene) = self.object_mut(i);
        let world_from_object = transform_of(&scene.objects[i]);
        if let Err(e) = check_precision(i, world_bounds(&draw.mesh, &world_from_object).as_ref()) {
            let object = &mut self.scene.objects[i];
            (object.position, object.rotation_deg, object.scale) = previous;
            return Err(e);
        }
        draw.world_from_object = world_from_object;
        draw.normal_from_object = normal_matrix(&world_from_object);
        draw.flips_winding = flips_winding(&world_from_object);
        draw.bounds = draw_bounds(draw);
        if placed.edges.is_some() {
            placed.edges = None;
            let modes = draw.edge_modes;
            set_edges(placed, draw, modes, None);
        }
        self.casters_changed();
        self.refresh_bounds()
    }

    /// Whether object `i` casts shadows and is darkened by them.
    pub fn set_object_shadows(&mut self, i: usize, casts: bool, receives: bool) -> Result<()> {
        self.check_object(i)?;
        let object = &mut self.scene.objects[i];
        (object.casts_shadows, object.receives_shadows) = (casts, receives);
        let (_, draw, _) = self.object_mut(i);
        let changed = draw.casts_shadows != casts;
        (draw.casts_shadows, draw.receives_shadows) = (casts, receives);
        if changed {
            self.casters_changed();
        }
        Ok(())
    }

    /// The edges drawn on object `i` (None: those of `render.edges`).
    pub fn set_object_edges(&mut self, i: usize, edges: Option<EdgeModes>) -> Result<()> {
        self.check_object(i)?;
        self.scene.objects[i].edges = edges;
        let (placed, draw, scene) = self.object_mut(i);
        set_edges(placed, draw, edges.unwrap_or(scene.render.lines.edges), None);
        Ok(())
    }

    /// Edges and line views: style, kinds of edges, colour, width, angle.
    pub fn set_lines(&mut self, lines: LineSettings) -> Result<()> {
        self.check_change(|s| s.render.lines = lines)?;
        self.scene.render.lines = lines;
        self.frame.lines = lines;
        for i in 0..self.objects.len() {
            let (placed, draw, scene) = self.object_mut(i);
            set_edges(placed, draw, scene.objects[i].edges.unwrap_or(lines.edges), None);
        }
        Ok(())
    }

    /// Replaces the section planes: the objects whose cuts change are cut
    /// again from the meshes they were built with.
    pub fn set_sections(&mut self, sections: &[SectionPlane]) -> Result<()> {
        self.check_change(|s| s.sections = sections.to_vec())?;
        let cutting = |list: &[SectionPlane], i: usize| -> Vec<SectionPlane> { list.iter().filter(|s| s.cuts(i)).cloned().collect() };
        let changed: Vec<usize> = (0..self.objects.len()).filter(|&i| cutting(&self.scene.sections, i) != cutting(sections, i)).collect();
        let previous = std::mem::replace(&mut self.scene.sections, sections.to_vec());
        let result = self.place_again(&changed);
        if result.is_err() {
            self.scene.sections = previous;
        }
        result
    }

    /// `[render]`: default shading, culling, transparency, x-ray, terms, lines.
    pub fn set_render_settings(&mut self, settings: &RenderSettings) -> Result<()> {
        self.check_change(|s| s.render = settings.clone())?;
        let previous = std::mem::replace(&mut self.scene.render, settings.clone());
        let p = &previous;
        let materials = (p.terms, p.xray, p.xray_opacity, p.transparency)
            != (settings.terms, settings.xray, settings.xray_opacity, settings.transparency);
        if materials {
            let all: Vec<usize> = (0..self.objects.len()).collect();
            if let Err(e) = self.refresh_materials(&all) {
                self.scene.render = previous;
                return Err(e);
            }
        }
        self.frame.target.transparency = settings.transparency;
        if previous.shading != settings.shading {
            (0..self.objects.len()).for_each(|i| self.reshade(i));
        }
        if previous.lines != settings.lines {
            self.set_lines(settings.lines)?;
        }
        self.cull_hidden_back_faces();
        Ok(())
    }

    /// `[shadows]`: method, map resolution and softness, ray samples.
    pub fn set_shadow_settings(&mut self, settings: ShadowSettings) -> Result<()> {
        self.check_change(|s| s.shadows = settings)?;
        self.scene.shadows = settings;
        self.frame.shadow_settings = settings;
        Ok(())
    }

    /// `[image]`: size, samples, background, encoding.
    pub fn set_image(&mut self, image: &ImageSettings) -> Result<()> {
        self.check_change(|s| s.image = image.clone())?;
        let previous = std::mem::replace(&mut self.scene.image, image.clone());
        match target_of(&self.scene) {
            Ok(target) => {
                self.frame.target = target;
                self.refresh_camera()
            }
            Err(e) => {
                self.scene.image = previous;
                Err(e)
            }
        }
    }

    /// Shows `scene` instead, redoing only what differs from the scene shown
    /// now: meshes are built again only for objects whose shape or normals
    /// changed (and all objects are placed again when some were added or
    /// removed, which also shows every object again). On an error the
    /// renderer may hold part of the change.
    pub fn update(&mut self, scene: &Scene) -> Result<()> {
        scene.validate()?;
        if scene.objects.len() != self.scene.objects.len() {
            return self.rebuild(scene);
        }
        self.scene.origin.clone_from(&scene.origin);
        if scene.image != self.scene.image {
            self.set_image(&scene.image)?;
        }
        if scene.shadows != self.scene.shadows {
            self.set_shadow_settings(scene.shadows)?;
        }
        if scene.lights != self.scene.lights {
            self.set_lights(&scene.lights)?;
        }
        if scene.render != self.scene.render {
            self.set_render_settings(&scene.render)?;
        }
        for (name, m) in &scene.materials {
            if self.scene.materials.get(name) != Some(m) {
                self.set_material(name, m)?;
            }
        }
        self.scene.materials.retain(|name, _| scene.materials.contains_key(name));
        if scene.sections != self.scene.sections {
            self.set_sections(&scene.sections)?;
        }
        self.update_objects(&scene.objects)?;
        if scene.camera != self.scene.camera {
            self.set_camera(&scene.camera)?;
        }
        Ok(())
    }

    /// Applies the changes of each object (same count as now).
    fn update_objects(&mut self, objects: &[Object]) -> Result<()> {
        let shaped = |a: &Object, b: &Object| (&a.shape, a.normals, a.crease_angle_deg) == (&b.shape, b.normals, b.crease_angle_deg);
        let reshaped: Vec<usize> = (0..objects.len()).filter(|&i| !shaped(&self.scene.objects[i], &objects[i])).collect();
        let rematerialed: Vec<usize> = (0..objects.len())
            .filter(|&i| shaped(&self.scene.objects[i], &objects[i]) && self.scene.objects[i].material != objects[i].material)
            .collect();
        for (i, new) in objects.iter().enumerate() {
            let old = self.scene.objects[i].clone();
            if reshaped.contains(&i) || rematerialed.contains(&i) {
                continue;
            }
            if new.shading != old.shading {
                self.scene.objects[i].shading = new.shading;
                self.reshade(i);
            }
            if (new.position, new.rotation_deg, new.scale) != (old.position, old.rotation_deg, old.scale) {
                self.set_object_transform(i, new.position, new.rotation_deg, new.scale)?;
            }
            if (new.casts_shadows, new.receives_shadows) != (old.casts_shadows, old.receives_shadows) {
                self.set_object_shadows(i, new.casts_shadows, new.receives_shadows)?;
            }
            if new.edges != old.edges {
                self.set_object_edges(i, new.edges)?;
            }
        }
        for &i in reshaped.iter().chain(&rematerialed) {
            self.scene.objects[i] = objects[i].clone();
        }
        let built = self.in_pool(|| reshaped.par_iter().map(|&i| build_object(&self.scene, i)).collect::<Result<Vec<_>>>())?;
        for (&i, (mesh, loaded)) in reshaped.iter().zip(built) {
            (self.objects[i].built, self.objects[i].loaded) = (mesh, loaded);
        }
        let again: Vec<usize> = reshaped.into_iter().chain(rematerialed).collect();
        self.place_again(&again)
    }

    /// A new renderer of `scene` that keeps the meshes of the objects whose
    /// shape did not change (by index), the textures, threads and cancel flag.
    fn rebuild(&mut self, scene: &Scene) -> Result<()> {
        let shaped = |a: &Object, b: &Object| (&a.shape, a.normals, a.crease_angle_deg) == (&b.shape, b.normals, b.crease_angle_deg);
        let textures = std::mem::take(&mut self.textures);
        let mut fresh = self.in_pool(|| {
            let built = (0..scene.objects.len())
                .into_par_iter()
                .map(|i| match self.scene.objects.get(i) {
                    Some(old) if shaped(old, &scene.objects[i]) => Ok((self.objects[i].built.clone(), self.objects[i].loaded.clone())),
                    _ => build_object(scene, i),
                })
                .collect::<Result<Vec<_>>>()?;
            Renderer::with_meshes(scene, built, textures)
        })?;
        fresh.pool = self.pool.take();
        fresh.cancel = self.cancel.clone();
        *self = fresh;
        self.textures.prune();
        Ok(())
    }

    /// Materials made again for `list`'s objects (all or none of them).
    fn refresh_materials(&mut self, list: &[usize]) -> Result<()> {
        let refreshed = self.in_pool(|| list.par_iter().map(|&i| self.materials_of(i).map(|r| (i, r))).collect::<Result<Vec<_>>>())?;
        for (i, refresh) in refreshed {
            match refresh {
                Refresh::Materials(prepared) => {
                    let visible = self.is_visible(i);
                    let (_, draw, _) = self.object_mut(i);
                    let opacity = |d: &Draw| d.materials.iter().map(|m| m.opacity).collect::<Vec<_>>();
                    let before = opacity(draw);
                    set_materials(draw, prepared);
                    if visible && draw.casts_shadows && before != opacity(draw) {
                        self.casters_changed();
                    }
                }
                Refresh::Placed(placed) => self.put(i, *placed),
            }
        }
        self.textures.prune();
        self.after_placing()
    }

    /// Object `i`'s materials as the scene now gives them, caps included.
    fn materials_of(&self, i: usize) -> Result<Refresh> {
        let placed = &self.objects[i];
        let (mut prepared, projection) = object_materials(&self.scene, i, &placed.built, &self.textures, &mut Vec::new())?;
        if projection != placed.projection {
            return place(&self.scene, i, (placed.built.clone(), placed.loaded.clone()), &self.textures)
                .map(|p| Refresh::Placed(Box::new(p)));
        }
        for &s in &placed.capped {
            prepared.push(section::cap_material(&self.scene, i, &placed.built.materials, s, &self.textures)?);
        }
        Ok(Refresh::Materials(prepared))
    }

    /// Places `list`'s objects again from their built meshes (all or none of them).
    fn place_again(&mut self, list: &[usize]) -> Result<()> {
        let placed = self.in_pool(|| {
            list.par_iter()
                .map(|&i| place(&self.scene, i, (self.objects[i].built.clone(), self.objects[i].loaded.clone()), &self.textures))
                .collect::<Result<Vec<_>>>()
        })?;
        for (&i, p) in list.iter().zip(placed) {
            self.put(i, p);
        }
        self.textures.prune();
        self.after_placing()
    }

    /// Object `i` as `placed` again, kept visible or hidden as it was.
    fn put(&mut self, i: usize, (placed, draw): (Placed, Draw)) {
        let (old, old_draw, _) = self.object_mut(i);
        *old = placed;
        *old_draw = draw;
        self.casters_changed();
    }

    /// After objects were placed again: limits, warnings, bounds, camera.
    fn after_placing(&mut self) -> Result<()> {
        check_triangles(&self.frame.draws)?;
        self.collect_warnings();
        self.refresh_bounds()
    }

    /// Object `i`'s draw made again for the shading its object now has,
    /// from its cut mesh (Gouraud splits vertices shared by materials).
    fn reshade(&mut self, i: usize) {
        let (placed, draw, scene) = self.object_mut(i);
        let shading = scene.objects[i].shading.unwrap_or(scene.render.shading);
        if draw.shading == shading {
            return;
        }
        let fresh = Draw::new(placed.cut.clone(), draw.world_from_object, shading, Vec::new());
        draw.shading = shading;
        if Arc::ptr_eq(&fresh.mesh, &draw.mesh) {
            return;
        }
        (draw.mesh, draw.vertex_materials) = (fresh.mesh, fresh.vertex_materials);
        if !draw.tangents.is_empty() {
            draw.tangents = tangent_frames(&draw.mesh);
        }
        placed.edges = None;
        let modes = draw.edge_modes;
        set_edges(placed, draw, modes, None);
    }

    /// Bounds of the visible objects, and the camera (fit, clip distances) from them.
    fn refresh_bounds(&mut self) -> Result<()> {
        self.bounds = union_of_bounds(&self.frame.draws);
        self.frame.bounds = self.bounds;
        self.refresh_camera()
    }

    fn refresh_camera(&mut self) -> Result<()> {
        let t = &self.frame.target;
        self.frame.camera = Camera::new(&self.scene.camera, t.width as f32 / t.height as f32, self.bounds)?;
        self.cull_hidden_back_faces();
        Ok(())
    }

    /// Shadow maps and the BVH of earlier frames no longer show the casters.
    fn casters_changed(&mut self) {
        self.casters_version += 1;
    }

    fn check_object(&self, i: usize) -> Result<()> {
        if i >= self.objects.len() {
            return Err(Error::invalid(format!("objects.{i} does not exist: the scene has {} objects", self.objects.len())));
        }
        Ok(())
    }

    /// Where object `i`'s draw is (or would be) in `frame.draws`.
    fn slot(&self, i: usize) -> usize {
        (0..i).filter(|&j| self.is_visible(j)).count()
    }

    /// Object `i`'s placement and draw (visible or hidden), and the scene.
    fn object_mut(&mut self, i: usize) -> (&mut Placed, &mut Draw, &Scene) {
        let slot = self.slot(i);
        let draw = match &mut self.hidden[i] {
            Some(draw) => draw,
            None => &mut self.frame.draws[slot],
        };
        (&mut self.objects[i], draw, &self.scene)
    }
}
