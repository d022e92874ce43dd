//! Placement transforms: an object's position, rotation and scale as one
//! affine map, the matrix that carries its normals, and whether it mirrors.

use crate::{Error, Result};
use glam::{Affine3A, Mat3, Quat, Vec3};

/// world_from_object = T · Rz · Ry · Rx · S (column vectors): scale, then
/// rotate about x, then y, then z (degrees), then translate.
pub fn object_transform(position: Vec3, rotation_deg: Vec3, scale: Vec3) -> Affine3A {
    let r = rotation_deg.to_array().map(f32::to_radians);
    let rotation = Quat::from_rotation_z(r[2]) * Quat::from_rotation_y(r[1]) * Quat::from_rotation_x(r[0]);
    Affine3A::from_scale_rotation_translation(scale, rotation, position)
}

/// Checks that a placement makes an invertible, finite transform.
pub fn check_placement(position: Vec3, rotation_deg: Vec3, scale: Vec3) -> Result<()> {
    if !(position.is_finite() && rotation_deg.is_finite() && scale.is_finite()) {
        return Err(Error::invalid("object placement: position, rotation and scale must be finite"));
    }
    if scale.to_array().contains(&0.0) {
        return Err(Error::invalid(format!("object placement: scale = {scale} has a zero component")));
    }
    Ok(())
}

/// The matrix that carries normals: N = (M⁻¹)ᵀ of the linear part M, so
/// n' = N n stays perpendicular to the surface under non-uniform scale
/// (renormalise after use). M must be invertible (see `check_placement`).
pub fn normal_matrix(m: &Affine3A) -> Mat3 {
    Mat3::from(m.matrix3).inverse().transpose()
}

/// det M < 0 (a mirror, e.g. one negative scale): CCW triangles become CW on
/// screen, so the renderer must swap the winding of such objects.
pub fn flips_winding(m: &Affine3A) -> bool {
    m.matrix3.determinant() < 0.0
}
