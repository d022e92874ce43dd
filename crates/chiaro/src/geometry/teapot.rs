//! The Utah teapot: Martin Newell's 32 bicubic Bézier patches (University of
//! Utah, 1975), embedded from `teapot.bpt` (see TEAPOT-SOURCE.md).
//!
//! Consumes nothing; produces the patches turned y-up with the base at
//! y = 0 in the original units (about 6 wide, 3.15 tall), and their
//! tessellation.

use crate::geometry::bezier::{parse_patches, tessellate, BezierPatch};
use crate::geometry::mesh::TriMesh;
use crate::Result;
use glam::Vec3;
use std::path::Path;

/// Newell's data in Ryan Holmes's `.bpt` layout: 32 patches, z up.
const TEAPOT_BPT: &str = include_str!("teapot.bpt");

/// How many patches the teapot has: rim, body, lid, handle, spout, bottom.
pub const TEAPOT_PATCH_COUNT: usize = 32;

/// The Newell data is z-up; chiaro is y-up. A −90° turn about x:
/// (x, y, z) ↦ (x, z, −y). Its determinant is +1, so winding is kept.
pub fn z_up_to_y_up(p: Vec3) -> Vec3 {
    Vec3::new(p.x, p.z, -p.y)
}

/// The 32 teapot patches, y-up, base at y = 0.
pub fn teapot_patches() -> Result<Vec<BezierPatch>> {
    let mut patches = parse_patches(TEAPOT_BPT, Path::new("<built-in teapot.bpt>"))?;
    for patch in &mut patches {
        patch.points = patch.points.map(z_up_to_y_up);
    }
    Ok(patches)
}

/// The teapot tessellated with `segments` × `segments` quads per patch,
/// exact normals, CCW from outside.
pub fn teapot(segments: u32) -> Result<TriMesh> {
    Ok(tessellate(&teapot_patches()?, segments))
}
