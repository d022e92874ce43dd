//! Frame setup for the eye: consumes the scene's camera settings, the image
//! aspect and the world bounds of everything drawn; produces the matrices
//! `view_from_world`, `clip_from_world` and the eye data shading needs.
//!
//! Depth is reversed (near → 1, far → 0) so f32 depth keeps its precision far
//! from the eye; the depth test keeps the greater value.

use crate::lanes::{Lane, V3};
use crate::scene::{CameraSettings, Projection};
use crate::{Error, Result};
use glam::{Mat4, Vec3, Vec4};

/// The world-space box of everything that is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: Vec3,
    pub max: Vec3,
}

impl Bounds {
    /// The box around both.
    pub fn union(self, o: Bounds) -> Bounds {
        Bounds { min: self.min.min(o.min), max: self.max.max(o.max) }
    }

    pub fn center(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }

    pub fn corners(&self) -> [Vec3; 8] {
        let (a, b) = (self.min, self.max);
        [0, 1, 2, 3, 4, 5, 6, 7]
            .map(|i| Vec3::new(if i & 1 == 0 { a.x } else { b.x }, if i & 2 == 0 { a.y } else { b.y }, if i & 4 == 0 { a.z } else { b.z }))
    }
}

/// A camera ready for the pipeline.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    pub eye: Vec3,
    /// Unit vector from the eye towards the target.
    pub forward: Vec3,
    pub projection: Projection,
    pub near: f32,
    pub far: f32,
    pub view_from_world: Mat4,
    pub clip_from_world: Mat4,
}

/// Smallest near distance as a fraction of the far distance.
const MIN_NEAR_FRACTION: f32 = 1e-5;
/// Slack added around the scene bounds when near/far are chosen automatically.
const DEPTH_MARGIN: f32 = 0.01;

impl Camera {
    /// Builds the camera for an image of `aspect` = width / height.
    pub fn new(settings: &CameraSettings, aspect: f32, bounds: Option<Bounds>) -> Result<Camera> {
        let mut s = settings.clone();
        if s.fit {
            if let Some(b) = bounds {
                fit_to_bounds(&mut s, aspect, b);
            }
        }
        let forward = (s.target - s.eye).normalize_or_zero();
        if s.fit && bounds.is_some() && (!s.eye.is_finite() || forward == Vec3::ZERO) {
            let b = bounds.unwrap_or(Bounds { min: Vec3::ZERO, max: Vec3::ZERO });
            return Err(Error::invalid(format!(
                "camera.fit: the objects' bounds {:?} .. {:?} are too large or too small to frame",
                b.min.to_array(),
                b.max.to_array()
            )));
        }
        if forward == Vec3::ZERO || forward.cross(s.up).length_squared() < 1e-12 {
            return Err(Error::invalid("camera: eye and target coincide or up is parallel to the view"));
        }
        let view_from_world = Mat4::look_at_rh(s.eye, s.target, s.up);
        let (near, far) = clip_distances(&s, view_from_world, bounds);
        let clip_from_view = match s.projection {
            Projection::Perspective => perspective_reversed(s.fov_y_deg.to_radians(), aspect, near, far),
            Projection::Orthographic => orthographic_reversed(s.view_height, aspect, near, far),
        };
        Ok(Camera {
            eye: s.eye,
            forward,
            projection: s.projection,
            near,
            far,
            view_from_world,
            clip_from_world: clip_from_view * view_from_world,
        })
    }

    /// Unit vector from `p_world` towards the viewer (constant for
    /// orthographic), at one point or eight.
    #[inline(always)]
    pub fn to_viewer<L: Lane>(&self, p_world: V3<L>) -> V3<L> {
        match self.projection {
            Projection::Perspective => (V3::splat(self.eye) - p_world).normalize_or_zero(),
            Projection::Orthographic => V3::splat(-self.forward),
        }
    }
}

/// `settings` with `fit` carried out: eye and target moved so every object is
/// in view (and `fit` off); as given without `fit` or without bounds.
pub fn fitted(settings: &CameraSettings, aspect: f32, bounds: Option<Bounds>) -> CameraSettings {
    let mut s = settings.clone();
    if let (true, Some(b)) = (s.fit, bounds) {
        fit_to_bounds(&mut s, aspect, b);
        s.fit = false;
    }
    s
}

/// near/far as given, or the depth range of the bounds seen from the eye.
fn clip_distances(s: &CameraSettings, view_from_world: Mat4, bounds: Option<Bounds>) -> (f32, f32) {
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for b in bounds.iter() {
        for c in b.corners() {
            let d = -view_from_world.transform_point3(c).z;
            lo = lo.min(d);
            hi = hi.max(d);
        }
    }
    if !hi.is_finite() {
        (lo, hi) = (0.1, 100.0);
    }
    let span = (hi - lo).max(1e-6);
    let far = s.far.unwrap_or(hi + DEPTH_MARGIN * span).max(1e-6);
    let auto_near = match s.projection {
        Projection::Perspective => (lo - DEPTH_MARGIN * span).max(far * MIN_NEAR_FRACTION),
        Projection::Orthographic => lo - DEPTH_MARGIN * span,
    };
    let near = s.near.unwrap_or(auto_near);
    (near, far.max(near + 1e-6))
}

/// Moves eye and target so every corner of `b` is in view, keeping the view
/// direction: the distance is the largest that any corner needs.
fn fit_to_bounds(s: &mut CameraSettings, aspect: f32, b: Bounds) {
    let back = (s.eye - s.target).normalize_or_zero();
    if back == Vec3::ZERO {
        return;
    }
    let right = s.up.cross(back).normalize_or_zero();
    let up = back.cross(right);
    let center = b.center();
    let mut distance: f32 = 0.0;
    let mut half = glam::Vec2::ZERO;
    let tan_y = (0.5 * s.fov_y_deg.to_radians()).tan();
    let tan_x = tan_y * aspect;
    for c in b.corners() {
        let d = c - center;
        let (x, y, z) = (d.dot(right).abs(), d.dot(up).abs(), d.dot(back));
        // A corner at height y and depth z is inside when y ≤ tan(fov/2)·(D − z).
        distance = distance.max(x / tan_x + z).max(y / tan_y + z);
        half = half.max(glam::Vec2::new(x, y));
    }
    const FRAME_MARGIN: f32 = 1.05;
    s.target = center;
    match s.projection {
        Projection::Perspective => s.eye = center + back * distance * FRAME_MARGIN,
        Projection::Orthographic => {
            let radius = (b.max - b.min).length() * 0.5;
            s.eye = center + back * (radius * 2.0 + 1.0);
            s.view_height = (2.0 * half.y).max(2.0 * half.x / aspect) * FRAME_MARGIN;
        }
    }
}

/// Reversed-depth perspective: d = −z_view; z_ndc = n(f − d) / (d(f − n)),
/// so z_ndc(n) = 1 and z_ndc(f) = 0; w = d.
pub fn perspective_reversed(fov_y: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    let fy = 1.0 / (0.5 * fov_y).tan();
    let fx = fy / aspect;
    let a = near / (far - near);
    let b = near * far / (far - near);
    Mat4::from_cols(Vec4::new(fx, 0.0, 0.0, 0.0), Vec4::new(0.0, fy, 0.0, 0.0), Vec4::new(0.0, 0.0, a, -1.0), Vec4::new(0.0, 0.0, b, 0.0))
}

/// Reversed-depth orthographic: z_ndc = (f − d) / (f − n), w = 1.
pub fn orthographic_reversed(view_height: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    let sy = 2.0 / view_height;
    let sx = sy / aspect;
    let a = 1.0 / (far - near);
    Mat4::from_cols(
        Vec4::new(sx, 0.0, 0.0, 0.0),
        Vec4::new(0.0, sy, 0.0, 0.0),
        Vec4::new(0.0, 0.0, a, 0.0),
        Vec4::new(0.0, 0.0, far * a, 1.0),
    )
}
