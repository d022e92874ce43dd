//! The scene as the renderer sees it: every key of DESIGN.md §2 resolved to a
//! typed value, defaults applied, paths made absolute. The parser
//! (`scene::parse`) produces it; geometry and the pipeline consume it.

use glam::{Vec2, Vec3};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// A whole scene: image, camera, render settings, lights, materials, objects.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Where the scene came from (its file name, or "demo scene"), for messages.
    pub origin: String,
    pub image: ImageSettings,
    pub camera: CameraSettings,
    pub render: RenderSettings,
    pub lights: Vec<Light>,
    pub materials: BTreeMap<String, Material>,
    pub objects: Vec<Object>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ImageSettings {
    pub width: u32,
    pub height: u32,
    /// Linear RGB.
    pub background: Vec3,
    /// Samples per pixel: 1, 4, 8 or 16.
    pub samples: u32,
    pub output: OutputEncoding,
}

impl ImageSettings {
    /// The documented defaults of `[image]` (DESIGN.md §2).
    pub const DEFAULT: ImageSettings = ImageSettings {
        width: 800,
        height: 600,
        background: Vec3::new(0.08, 0.09, 0.11),
        samples: 1,
        output: OutputEncoding::Linear,
    };
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputEncoding {
    /// min(I, 1) written as it is.
    Linear,
    /// min(I, 1) encoded with the sRGB transfer curve.
    Srgb,
}

#[derive(Clone, Debug, PartialEq)]
pub struct CameraSettings {
    pub eye: Vec3,
    pub target: Vec3,
    pub up: Vec3,
    pub projection: Projection,
    /// Perspective: vertical field of view in degrees.
    pub fov_y_deg: f32,
    /// Orthographic: world-space height of the image.
    pub view_height: f32,
    /// Clip distances; chosen from the scene bounds when None.
    pub near: Option<f32>,
    pub far: Option<f32>,
    /// Frame every object from the eye → target direction.
    pub fit: bool,
}

impl CameraSettings {
    /// The documented defaults of `[camera]` (DESIGN.md §2).
    pub const DEFAULT: CameraSettings = CameraSettings {
        eye: Vec3::new(4.0, 3.0, 5.0),
        target: Vec3::new(0.0, 0.5, 0.0),
        up: Vec3::Y,
        projection: Projection::Perspective,
        fov_y_deg: 40.0,
        view_height: 3.0,
        near: None,
        far: None,
        fit: false,
    };
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Projection {
    Perspective,
    Orthographic,
}

#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    /// Default shading algorithm for objects.
    pub shading: Shading,
    /// Skip triangles that face away from the camera.
    pub cull_backfaces: bool,
}

impl RenderSettings {
    /// The documented defaults of `[render]` (DESIGN.md §2).
    pub const DEFAULT: RenderSettings =
        RenderSettings { shading: Shading::Phong, cull_backfaces: false };
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Shading {
    Flat,
    Gouraud,
    Phong,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Light {
    /// Ia.
    Ambient { intensity: Vec3 },
    /// IL at a position.
    Point { position: Vec3, intensity: Vec3, shadows: bool },
    /// IL from infinitely far: `direction` is the way the light travels.
    Directional { direction: Vec3, intensity: Vec3, shadows: bool },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// C, linear RGB.
    pub color: Vec3,
    pub ka: f32,
    pub kd: f32,
    pub ks: f32,
    /// The exponent n.
    pub shininess: f32,
    /// S: colour of the highlights (white by default).
    pub specular_color: Vec3,
    pub specular: SpecularModel,
    pub specular_weight: SpecularWeight,
}

impl Material {
    /// The documented default material: a mid grey plastic.
    pub const DEFAULT: Material = Material {
        color: Vec3::splat(0.7),
        ka: 0.2,
        kd: 0.7,
        ks: 0.3,
        shininess: 32.0,
        specular_color: Vec3::ONE,
        specular: SpecularModel::Phong,
        specular_weight: SpecularWeight::Constant,
    };
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpecularModel {
    /// (r·v)^n.
    Phong,
    /// (n·h)^n.
    Blinn,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpecularWeight {
    /// W = Ks.
    Constant,
    /// W(θ) by Schlick with Ks at normal incidence.
    Fresnel,
}

/// One object: a shape placed in the world, with its material and shading.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    pub shape: Shape,
    /// A key of `Scene::materials`; None uses the file's own or the default.
    pub material: Option<String>,
    /// None uses `RenderSettings::shading`.
    pub shading: Option<Shading>,
    pub position: Vec3,
    /// Degrees about x, then y, then z.
    pub rotation_deg: Vec3,
    pub scale: Vec3,
    pub normals: NormalMode,
    /// Degrees; None keeps every smooth edge smooth.
    pub crease_angle_deg: Option<f32>,
}

/// A shape and its parameters, with every default applied.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Sphere { radius: f32, segments: u32 },
    Cylinder { radius: f32, height: f32, segments: u32, caps: bool },
    Cone { radius: f32, height: f32, segments: u32, cap: bool },
    Torus { radius: f32, tube: f32, segments: u32 },
    Box { size: Vec3 },
    Plane { size: Vec2 },
    Teapot { segments: u32 },
    Bezier { file: PathBuf, segments: u32 },
    Revolution { profile: Vec<Vec2>, segments: u32 },
    Mesh { file: PathBuf },
}

/// How vertex normals are made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalMode {
    /// Eq. 8: plain mean of the unit normals of the faces at the vertex.
    Average,
    /// Mean weighted by face area.
    Area,
    /// Mean weighted by the face's angle at the vertex.
    Angle,
    /// The normals the file brings (falls back to Average without them).
    File,
    /// The analytic surface normal of a primitive (falls back to Average).
    Exact,
    /// Face normals only: every triangle is its own smooth group.
    Flat,
}

/// How texture coordinates outside 0..1 are folded back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextureWrap {
    Repeat,
    Clamp,
    Mirror,
}

/// How a texture is filtered between and across texels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextureFilter {
    Nearest,
    Bilinear,
    /// Bilinear in the two nearest mipmap levels, blended.
    Trilinear,
}

/// Texture coordinates made from positions, for meshes without UVs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UvProjection {
    /// The mesh's own UVs (primitives' parametric coordinates, OBJ, glTF).
    Mesh,
    /// x and y of the object's bounding box, looking down z.
    Planar,
    /// Each face projected along the axis its normal is closest to.
    Box,
    /// Angle about the object's y axis and height along it.
    Cylindrical,
    /// Longitude and latitude about the object's centre.
    Spherical,
}

/// A pattern generated instead of read from an image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PatternKind {
    /// Squares of the two colours alternating in u and v.
    Checker,
    /// Lines of colour 1 on colour 0, along both u and v.
    Grid,
    /// Bands of the two colours alternating along u.
    Stripes,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pattern {
    pub kind: PatternKind,
    /// Repeats (pairs of squares, cells, pairs of bands) per unit of u and v.
    pub scale: f32,
    /// Linear RGB of the two colours.
    pub colors: [Vec3; 2],
    /// Grid: width of a line as a fraction of a cell.
    pub line_width: f32,
}
