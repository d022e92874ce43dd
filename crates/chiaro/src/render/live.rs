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
    build_objects, check_precision, draw_bounds, instance_transform, object_materials, place, set_edges, set_materials, world_bounds,
    Placed, Solids,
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
        let users: Vec<usize> =
            (0..self.scene.objects.len()).filter(|&i| self.scene.objects[i].material.as_deref() == Some(name)).collect();
        let units = self.units_of_objects(&users);
        let result = self.scene.validate().and_then(|()| self.refresh_materials(&units));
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
        self.units_of(i).for_each(|u| self.reshade(u));
        Ok(())
    }

    /// Shows or hides object `i`: a hidden object is not drawn, casts no
    /// shadow and is left out of the bounds (camera fit, clip distances).
    pub fn set_object_visible(&mut self, i: usize, visible: bool) -> Result<()> {
        self.check_object(i)?;
        if self.is_visible(i) == visible {
            return Ok(());
        }
        let units = self.units_of(i);
        let slot = self.slot(units.start);
        if visible {
            let draws = units.map(|u| self.hidden[u].take().expect("a hidden object keeps its draws"));
            self.frame.draws.splice(slot..slot, draws.collect::<Vec<_>>());
        } else {
            let draws = self.frame.draws.drain(slot..slot + units.len()).collect::<Vec<_>>();
            units.zip(draws).for_each(|(u, d)| self.hidden[u] = Some(d));
        }
        self.casters_changed();
        self.refresh_bounds()
    }

    /// True when object `i` is drawn.
    pub fn is_visible(&self, i: usize) -> bool {
        i < self.scene.objects.len() && self.unit_visible(self.first_unit[i])
    }

    /// True when unit `u` is drawn (all the units of an object are, or none).
    fn unit_visible(&self, u: usize) -> bool {
        self.hidden.get(u).is_some_and(Option::is_none)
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
            let result = self.place_again(&self.units_of(i).collect::<Vec<_>>());
            if result.is_err() {
                let object = &mut self.scene.objects[i];
                (object.position, object.rotation_deg, object.scale) = previous;
            }
            return result;
        }
        let units = self.units_of(i);
        for u in units.clone() {
            let (_, draw, scene) = self.object_mut(u);
            let world_from_object = instance_transform(&scene.objects[i], u - units.start);
            if let Err(e) = check_precision(i, world_bounds(&draw.mesh, &world_from_object).as_ref()) {
                let object = &mut self.scene.objects[i];
                (object.position, object.rotation_deg, object.scale) = previous;
                return Err(e);
            }
        }
        for u in units.clone() {
            let (placed, draw, scene) = self.object_mut(u);
            let world_from_object = instance_transform(&scene.objects[i], u - units.start);
            draw.world_from_object = world_from_object;
            draw.normal_from_object = normal_matrix(&world_from_object);
            draw.flips_winding = flips_winding(&world_from_object);
            draw.bounds = draw_bounds(draw);
            if placed.edges.is_some() {
                placed.edges = None;
                let modes = draw.edge_modes;
                set_edges(placed, draw, modes, None);
            }
        }
        self.casters_changed();
        self.refresh_bounds()
    }

    /// Whether object `i` casts shadows and is darkened by them.
    pub fn set_object_shadows(&mut self, i: usize, casts: bool, receives: bool) -> Result<()> {
        self.check_object(i)?;
        let object = &mut self.scene.objects[i];
        (object.casts_shadows, object.receives_shadows) = (casts, receives);
        let mut changed = false;
        for u in self.units_of(i) {
            let (_, draw, _) = self.object_mut(u);
            changed |= draw.casts_shadows != casts;
            (draw.casts_shadows, draw.receives_shadows) = (casts, receives);
        }
        if changed {
            self.casters_changed();
        }
        Ok(())
    }

    /// The edges drawn on object `i` (None: those of `render.edges`).
    pub fn set_object_edges(&mut self, i: usize, edges: Option<EdgeModes>) -> Result<()> {
        self.check_object(i)?;
        self.scene.objects[i].edges = edges;
        for u in self.units_of(i) {
            let (placed, draw, scene) = self.object_mut(u);
            set_edges(placed, draw, edges.unwrap_or(scene.render.lines.edges), None);
        }
        Ok(())
    }

    /// Edges and line views: style, kinds of edges, colour, width, angle.
    pub fn set_lines(&mut self, lines: LineSettings) -> Result<()> {
        self.check_change(|s| s.render.lines = lines)?;
        self.scene.render.lines = lines;
        self.frame.lines = lines;
        for u in 0..self.objects.len() {
            let i = self.unit(u).0;
            let (placed, draw, scene) = self.object_mut(u);
            set_edges(placed, draw, scene.objects[i].edges.unwrap_or(lines.edges), None);
        }
        Ok(())
    }

    /// Replaces the section planes: the objects whose cuts change are cut
    /// again from the meshes they were built with.
    pub fn set_sections(&mut self, sections: &[SectionPlane]) -> Result<()> {
        self.check_change(|s| s.sections = sections.to_vec())?;
        let cutting = |list: &[SectionPlane], i: usize| -> Vec<SectionPlane> { list.iter().filter(|s| s.cuts(i)).cloned().collect() };
        let changed: Vec<usize> =
            (0..self.scene.objects.len()).filter(|&i| cutting(&self.scene.sections, i) != cutting(sections, i)).collect();
        let changed = self.units_of_objects(&changed);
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
        let placed_alike = scene.objects.iter().zip(&self.scene.objects).all(|(a, b)| a.placements == b.placements);
        if scene.objects.len() != self.scene.objects.len() || !placed_alike {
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
                self.units_of(i).for_each(|u| self.reshade(u));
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
        let built = self.in_pool(|| build_objects(&self.scene, &reshaped))?;
        for (&i, (mesh, loaded)) in reshaped.iter().zip(built) {
            for u in self.units_of(i) {
                (self.objects[u].built, self.objects[u].loaded) = (mesh.clone(), loaded.clone());
            }
        }
        let again: Vec<usize> = reshaped.into_iter().chain(rematerialed).collect();
        self.place_again(&self.units_of_objects(&again))
    }

    /// A new renderer of `scene` that keeps the meshes of the objects whose
    /// shape did not change (by index), the textures, threads and cancel flag.
    fn rebuild(&mut self, scene: &Scene) -> Result<()> {
        let shaped = |a: &Object, b: &Object| (&a.shape, a.normals, a.crease_angle_deg) == (&b.shape, b.normals, b.crease_angle_deg);
        let textures = std::mem::take(&mut self.textures);
        let mut fresh = self.in_pool(|| {
            let kept = |i: usize| self.scene.objects.get(i).is_some_and(|old| shaped(old, &scene.objects[i]));
            let fresh: Vec<usize> = (0..scene.objects.len()).filter(|&i| !kept(i)).collect();
            let mut fresh_built = build_objects(scene, &fresh)?.into_iter();
            let built = (0..scene.objects.len())
                .map(|i| match kept(i) {
                    true => {
                        let placed = &self.objects[self.first_unit[i]];
                        (placed.built.clone(), placed.loaded.clone())
                    }
                    false => fresh_built.next().expect("one mesh built per fresh object"),
                })
                .collect();
            Renderer::with_meshes(scene, built, textures)
        })?;
        fresh.pool = self.pool.take();
        fresh.cancel = self.cancel.clone();
        *self = fresh;
        self.textures.prune();
        Ok(())
    }

    /// Materials made again for the units `list` (all or none of them).
    fn refresh_materials(&mut self, list: &[usize]) -> Result<()> {
        let refreshed = self.in_pool(|| list.par_iter().map(|&i| self.materials_of(i).map(|r| (i, r))).collect::<Result<Vec<_>>>())?;
        for (i, refresh) in refreshed {
            match refresh {
                Refresh::Materials(prepared) => {
                    let visible = self.unit_visible(i);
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

    /// Unit `u`'s materials as the scene now gives them, caps included.
    fn materials_of(&self, u: usize) -> Result<Refresh> {
        let placed = &self.objects[u];
        let i = self.unit(u).0;
        let (mut prepared, projection) = object_materials(&self.scene, i, &placed.built, &self.textures, &mut Vec::new())?;
        if projection != placed.projection {
            return place(&self.scene, self.unit(u), (placed.built.clone(), placed.loaded.clone()), &self.textures, &Solids::default())
                .map(|p| Refresh::Placed(Box::new(p)));
        }
        for &s in &placed.capped {
            prepared.push(section::cap_material(&self.scene, i, &placed.built.materials, s, &self.textures)?);
        }
        Ok(Refresh::Materials(prepared))
    }

    /// Places the units `list` again from their built meshes (all or none of them).
    fn place_again(&mut self, list: &[usize]) -> Result<()> {
        let solids = Solids::default();
        let placed = self.in_pool(|| {
            list.par_iter()
                .map(|&u| {
                    place(
                        &self.scene,
                        self.unit(u),
                        (self.objects[u].built.clone(), self.objects[u].loaded.clone()),
                        &self.textures,
                        &solids,
                    )
                })
                .collect::<Result<Vec<_>>>()
        })?;
        for (&i, p) in list.iter().zip(placed) {
            self.put(i, p);
        }
        self.textures.prune();
        self.after_placing()
    }

    /// Unit `u` as `placed` again, kept visible or hidden as it was.
    fn put(&mut self, u: usize, (placed, draw): (Placed, Draw)) {
        let (old, old_draw, _) = self.object_mut(u);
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

    /// Unit `u`'s draw made again for the shading its object now has,
    /// from its cut mesh (Gouraud splits vertices shared by materials).
    fn reshade(&mut self, u: usize) {
        let i = self.unit(u).0;
        let (placed, draw, scene) = self.object_mut(u);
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
        let count = self.scene.objects.len();
        if i >= count {
            return Err(Error::invalid(format!("objects.{i} does not exist: the scene has {count} objects")));
        }
        Ok(())
    }

    /// The units of objects `list`, in order.
    fn units_of_objects(&self, list: &[usize]) -> Vec<usize> {
        list.iter().flat_map(|&i| self.units_of(i)).collect()
    }

    /// Where unit `u`'s draw is (or would be) in `frame.draws`.
    fn slot(&self, u: usize) -> usize {
        (0..u).filter(|&j| self.unit_visible(j)).count()
    }

    /// Unit `u`'s placement and draw (visible or hidden), and the scene.
    fn object_mut(&mut self, u: usize) -> (&mut Placed, &mut Draw, &Scene) {
        let slot = self.slot(u);
        let draw = match &mut self.hidden[u] {
            Some(draw) => draw,
            None => &mut self.frame.draws[slot],
        };
        (&mut self.objects[u], draw, &self.scene)
    }
}
