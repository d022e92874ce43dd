//! Cap materials: consumes an object's material (the scene's, else the model
//! file's first, else the default) and a section's cap settings; produces the
//! cap's material ready to draw: the object's without its textures, with
//! `cap_color` as its colour where given, and hatch lines — a texture of
//! lines on white that multiplies the cap colour, so they are a darker shade
//! of it, filtered and mipmapped like any texture (so anti-aliased) — laid on
//! by UVs from the plane's coordinates (`hatch_uv`).

use crate::frame::surface::{AlphaUse, SurfaceMaps};
use crate::geometry::polygon::plane_axes;
use crate::geometry::FileMaterial;
use crate::materials::{prepare_file_material, prepare_scene_material, Prepared, TextureCache};
use crate::scene::{Material, Object, Scene, SectionPlane, TextureFilter, TextureMapping, TextureWrap};
use crate::texture::{Sampler, Texture};
use crate::Result;
use glam::{DVec3, Mat2, Vec2, Vec3};
use std::sync::Arc;

/// Width of a hatch line, as a fraction of `hatch_spacing`.
pub const HATCH_LINE_WIDTH: f32 = 0.15;
/// A hatch line's colour is the cap colour times this.
pub const HATCH_SHADE: f32 = 0.3;

/// The material of a cap of `object` (whose model file brought `file_materials`) by `section`.
pub fn cap_material(
    scene: &Scene,
    object: &Object,
    file_materials: &[FileMaterial],
    section: &SectionPlane,
    at: &str,
    textures: &TextureCache,
) -> Result<Prepared> {
    let r = &scene.render;
    let plain = |m: &Material| Material {
        color: section.cap_color.unwrap_or(m.color),
        texture: None,
        alpha_cutoff: None,
        bump: None,
        normal_map: None,
        ..m.clone()
    };
    let mut prepared = match (object.material.as_ref().and_then(|name| scene.materials.get(name)), file_materials.first()) {
        (Some(m), _) => prepare_scene_material(&plain(m), r, at, textures)?,
        (None, Some(m)) => prepare_file_material(&plain_file(m, section.cap_color), r, &mut Vec::new(), textures),
        (None, None) => prepare_scene_material(&plain(&Material::DEFAULT), r, at, textures)?,
    };
    if section.hatch {
        prepared.maps = Some(hatch_maps());
    }
    Ok(prepared)
}

/// A model file's material without textures; `color` replaces Kd, and Ka
/// keeps its ratio to Kd (of the channels' sums).
fn plain_file(m: &FileMaterial, color: Option<Vec3>) -> FileMaterial {
    let (ambient, diffuse) = match color {
        Some(c) => {
            let sum = m.diffuse.element_sum();
            let ratio = if sum > 0.0 { m.ambient.element_sum() / sum } else { 1.0 };
            (c * ratio, c)
        }
        None => (m.ambient, m.diffuse),
    };
    FileMaterial { ambient, diffuse, diffuse_texture: None, opacity_texture: None, normal_texture: None, bump_texture: None, ..m.clone() }
}

fn hatch_maps() -> SurfaceMaps {
    SurfaceMaps {
        albedo: Some(Arc::new(Texture::hatch(HATCH_LINE_WIDTH, Vec3::splat(HATCH_SHADE)))),
        opacity: None,
        bump: None,
        normal: None,
        sampler: Sampler {
            wrap: [TextureWrap::Repeat; 2],
            filter: TextureFilter::Trilinear,
            anisotropy: TextureMapping::DEFAULT.anisotropy,
        },
        uv_matrix: Mat2::IDENTITY,
        uv_offset: Vec2::ZERO,
        alpha: AlphaUse::Ignore,
    }
}

/// The hatch coordinates of world point `p` on the cap of `section`: u counts
/// hatch spacings across the lines from the section's point (a line at every
/// integer u), v is 0 (the lines do not vary along themselves, so filtering
/// follows u alone).
// u = (p − q)·h / spacing, h = −sin θ·a + cos θ·b, with a, b the plane's
// axes (`plane_axes` of the world normal) and θ = hatch_angle: the lines run along cos θ·a + sin θ·b.
pub fn hatch_uv(section: &SectionPlane) -> impl Fn(Vec3) -> Vec2 {
    let (a, b) = plane_axes(section.normal.as_dvec3());
    let (sin, cos) = f64::from(section.hatch_angle_deg).to_radians().sin_cos();
    let across: DVec3 = (-sin * a + cos * b) / f64::from(section.hatch_spacing);
    let q = section.point.as_dvec3();
    move |p| Vec2::new((p.as_dvec3() - q).dot(across) as f32, 0.0)
}
