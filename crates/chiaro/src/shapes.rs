//! Shape → mesh: the dispatch from a scene `Shape` to its tessellation (or,
//! for a mesh file, its importer) and vertex normals.
//!
//! Consumes a `Shape` (parameters with defaults applied), a `NormalMode` and
//! an optional crease angle; produces a `TriMesh` in the object's own
//! coordinates with one unit normal per vertex. Parameters are checked here
//! and every bad one is an `Error` of one line, never a panic.

use crate::geometry::bezier::{patch_sheets, read_patches, tessellate};
use crate::geometry::mesh::TriMesh;
use crate::geometry::normals::{compute_normals, compute_normals_by_sheet};
use crate::geometry::primitives;
use crate::geometry::teapot::teapot;
use crate::scene::{NormalMode, Shape};
use crate::{Error, Result};
use std::path::Path;

use crate::scene::limits::{MAX_PATCH_SEGMENTS, MAX_SEGMENTS, MIN_SEGMENTS};
/// The most triangles a revolution may produce.
pub const MAX_REVOLUTION_TRIANGLES: u64 = 1 << 23;
/// The most triangles a patch file may produce (patches × segments² × 2).
pub const MAX_PATCH_TRIANGLES: u64 = 1 << 24;

/// A tessellated shape before normals: smooth parts of a primitive (normals
/// are made per part, so the edges between parts stay sharp), patches with
/// exact normals (welded by sheet, see `bezier::patch_sheets`), or a mesh.
enum Surface {
    Parts(Vec<TriMesh>),
    Patches(TriMesh),
    Whole(TriMesh),
}

/// Tessellates `shape` and gives it vertex normals by `normals` (see
/// `compute_normals`). `Exact` keeps the analytic normals of primitives and
/// patches (for meshes it means the file's, like `File`); `File` on a
/// primitive means the same as `Exact`.
pub fn build_shape(shape: &Shape, normals: NormalMode, crease_angle_deg: Option<f32>) -> Result<TriMesh> {
    build_shape_reporting(shape, normals, crease_angle_deg, &mut Vec::new())
}

/// `build_shape`, adding to `warnings` what a mesh file's importer
/// tolerated (a missing material library or texture, a bad colour ...).
pub fn build_shape_reporting(
    shape: &Shape,
    normals: NormalMode,
    crease_angle_deg: Option<f32>,
    warnings: &mut Vec<String>,
) -> Result<TriMesh> {
    if let Some(deg) = crease_angle_deg {
        if !(0.0..=180.0).contains(&deg) {
            return Err(Error::invalid(format!("crease_angle = {deg}: must be a number of degrees in 0..=180")));
        }
    }
    let surface = tessellate_shape(shape, warnings)?;
    let finish = |mesh: &TriMesh| compute_normals(mesh, normals, crease_angle_deg);
    Ok(match surface {
        Surface::Whole(mesh) => finish(&mesh),
        Surface::Patches(mesh) => {
            let sheets = patch_sheets(&mesh);
            compute_normals_by_sheet(&mesh, normals, crease_angle_deg, Some(&sheets))
        }
        Surface::Parts(parts) => {
            let mut whole = TriMesh::default();
            for part in &parts {
                whole.append(&finish(part));
            }
            whole
        }
    })
}

/// The tessellation of each shape, after checking its parameters.
fn tessellate_shape(shape: &Shape, warnings: &mut Vec<String>) -> Result<Surface> {
    use primitives as p;
    check_shape(shape)?;
    Ok(match shape {
        Shape::Sphere { radius, segments } => Surface::Parts(p::sphere(*radius, *segments)),
        Shape::Cylinder { radius, height, segments, caps } => Surface::Parts(p::cylinder(*radius, *height, *segments, *caps)),
        Shape::Cone { radius, height, segments, cap } => Surface::Parts(p::cone(*radius, *height, *segments, *cap)),
        Shape::Torus { radius, tube, segments } => Surface::Parts(p::torus(*radius, *tube, *segments)),
        Shape::Box { size } => Surface::Parts(p::cuboid(*size)),
        Shape::Plane { size } => Surface::Parts(p::plane(*size)),
        Shape::Revolution { profile, segments } => Surface::Parts(p::revolution(profile, *segments)?),
        Shape::Teapot { segments } => Surface::Patches(teapot(*segments)?),
        Shape::Bezier { file, segments } => read_patch_surface(file, *segments)?,
        Shape::Mesh { file } => {
            let (mesh, tolerated) = crate::import::load_mesh_with_warnings(file)?;
            warnings.extend(tolerated);
            check_mesh(file, &mesh)?;
            Surface::Whole(mesh)
        }
        Shape::Arrays(arrays) => Surface::Whole(TriMesh::from_arrays(arrays)),
    })
}

/// A patch file, tessellated, within `MAX_PATCH_TRIANGLES`.
fn read_patch_surface(file: &Path, segments: u32) -> Result<Surface> {
    let patches = read_patches(file)?;
    let triangles = 2 * patches.len() as u64 * u64::from(segments).pow(2);
    if triangles > MAX_PATCH_TRIANGLES {
        let count = patches.len();
        let why = format!("{count} patches × {segments}² segments make {triangles} triangles (at most {MAX_PATCH_TRIANGLES})");
        return Err(Error::file(file, why));
    }
    Ok(Surface::Patches(tessellate(&patches, segments)))
}

/// Checks a shape's parameters: finite sizes > 0, segments within limits.
fn check_shape(shape: &Shape) -> Result<()> {
    match shape {
        Shape::Sphere { radius, segments } => {
            check_positive("sphere", "radius", *radius)?;
            check_segments("sphere", *segments)
        }
        Shape::Cylinder { radius, height, segments, .. } => check_round("cylinder", *radius, *height, *segments),
        Shape::Cone { radius, height, segments, .. } => check_round("cone", *radius, *height, *segments),
        Shape::Torus { radius, tube, segments } => {
            check_positive("torus", "radius", *radius)?;
            check_positive("torus", "tube", *tube)?;
            if tube >= radius {
                let why = format!("torus: tube = {tube} must be smaller than radius = {radius}");
                return Err(Error::invalid(why));
            }
            check_segments("torus", *segments)
        }
        Shape::Box { size } => {
            let mut axes = ["x", "y", "z"].iter().zip(size.to_array());
            axes.try_for_each(|(axis, value)| check_positive("box", &format!("size.{axis}"), value))
        }
        Shape::Plane { size } => {
            check_positive("plane", "size.x", size.x)?;
            check_positive("plane", "size.z", size.y)
        }
        Shape::Revolution { profile, segments } => check_revolution(profile.len(), *segments),
        Shape::Teapot { segments } => check_patch_segments("teapot", *segments),
        Shape::Bezier { segments, .. } => check_patch_segments("bezier", *segments),
        Shape::Mesh { .. } | Shape::Arrays(_) => Ok(()),
    }
}

/// A cylinder's or cone's radius, height and segments.
fn check_round(shape: &str, radius: f32, height: f32, segments: u32) -> Result<()> {
    check_positive(shape, "radius", radius)?;
    check_positive(shape, "height", height)?;
    check_segments(shape, segments)
}

/// Segment limits, and at most `MAX_REVOLUTION_TRIANGLES` triangles.
fn check_revolution(points: usize, segments: u32) -> Result<()> {
    check_segments("revolution", segments)?;
    let triangles = 2 * u64::from(segments) * points.saturating_sub(1) as u64;
    if triangles > MAX_REVOLUTION_TRIANGLES {
        return Err(Error::invalid(format!(
            "revolution: {points} profile points × {segments} segments make {triangles} triangles \
             (at most {MAX_REVOLUTION_TRIANGLES})"
        )));
    }
    Ok(())
}

fn check_positive(shape: &str, key: &str, value: f32) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(format!("{shape}: {key} = {value} must be a finite number > 0")))
    }
}

fn check_segments(shape: &str, segments: u32) -> Result<()> {
    if (MIN_SEGMENTS..=MAX_SEGMENTS).contains(&segments) {
        Ok(())
    } else {
        Err(Error::invalid(format!("{shape}: segments = {segments} must be in {MIN_SEGMENTS}..={MAX_SEGMENTS}")))
    }
}

fn check_patch_segments(shape: &str, segments: u32) -> Result<()> {
    if (1..=MAX_PATCH_SEGMENTS).contains(&segments) {
        Ok(())
    } else {
        Err(Error::invalid(format!("{shape}: segments = {segments} must be in 1..={MAX_PATCH_SEGMENTS}")))
    }
}

/// Checks what the normal code relies on in a mesh read from `path`:
/// indices in range, finite positions, normals, UVs and colours absent or one per vertex.
pub fn check_mesh(path: &Path, mesh: &TriMesh) -> Result<()> {
    let n = mesh.positions.len();
    if let Some(v) = mesh.positions.iter().position(|p| !p.is_finite()) {
        return Err(Error::file(path, format!("vertex {v} has a non-finite coordinate")));
    }
    if let Some((t, tri)) = mesh.triangles.iter().enumerate().find(|(_, tri)| tri.iter().any(|&i| i as usize >= n)) {
        return Err(Error::file(path, format!("triangle {t} refers to vertex {tri:?}, but there are {n} vertices")));
    }
    let lens = [("normals", mesh.normals.len()), ("uvs", mesh.uvs.len()), ("colors", mesh.colors.len())];
    for (what, len) in lens {
        if len != 0 && len != n {
            return Err(Error::file(path, format!("{len} {what} for {n} vertices")));
        }
    }
    Ok(())
}
