//! The scene as the renderer sees it: every key of DESIGN.md §2 resolved to a
//! typed value, defaults applied, paths made absolute. The parser
//! (`scene::parse`) produces it; geometry and the pipeline consume it.

use glam::{Vec2, Vec3};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

pub use super::arrays::MeshArrays;

/// A whole scene: image, camera, render settings, lights, materials, objects,
/// and the section planes that cut them.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Where the scene came from (its file name, or "demo scene"), for messages.
    pub origin: String,
    pub image: ImageSettings,
    pub camera: CameraSettings,
    pub render: RenderSettings,
    pub shadows: ShadowSettings,
    pub lights: Vec<Light>,
    pub materials: BTreeMap<String, Material>,
    pub objects: Vec<Object>,
    pub sections: Vec<SectionPlane>,
}

impl Scene {
    /// A scene with every documented default and nothing in it: no lights,
    /// materials, objects or sections; `origin` is empty ("built in code").
    pub fn new() -> Scene {
        Scene {
            origin: String::new(),
            image: ImageSettings::DEFAULT,
            camera: CameraSettings::DEFAULT,
            render: RenderSettings::DEFAULT,
            shadows: ShadowSettings::DEFAULT,
            lights: Vec::new(),
            materials: BTreeMap::new(),
            objects: Vec::new(),
            sections: Vec::new(),
        }
    }

    /// Makes the scene cheap to render, for previews and tests of everything
    /// but the picture: the image at most `side` pixels a side and 4 samples,
    /// shadow maps at most 32 texels and 2 soft samples, curved shapes at
    /// most 8 segments and patches 2. Every value stays within the limits,
    /// so a valid scene stays valid.
    pub fn make_draft(&mut self, side: u32) {
        self.image.width = self.image.width.min(side);
        self.image.height = self.image.height.min(side);
        self.image.samples = self.image.samples.min(4);
        self.shadows.resolution = self.shadows.resolution.min(32);
        self.shadows.samples = self.shadows.samples.min(2);
        for object in &mut self.objects {
            match &mut object.shape {
                Shape::Sphere { segments, .. }
                | Shape::Cylinder { segments, .. }
                | Shape::Cone { segments, .. }
                | Shape::Torus { segments, .. }
                | Shape::Revolution { segments, .. } => *segments = (*segments).min(8),
                Shape::Teapot { segments } | Shape::Bezier { segments, .. } => *segments = (*segments).min(2),
                _ => {}
            }
        }
    }
}

impl Default for Scene {
    fn default() -> Scene {
        Scene::new()
    }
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
    pub const DEFAULT: ImageSettings =
        ImageSettings { width: 800, height: 600, background: Vec3::new(0.08, 0.09, 0.11), samples: 1, output: OutputEncoding::Linear };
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
    pub transparency: Transparency,
    /// Show every object translucent, with opacity `xray_opacity`.
    pub xray: bool,
    pub xray_opacity: f32,
    /// Edges over the image, and the line views.
    pub lines: LineSettings,
    /// Which terms of eq. 7 are drawn.
    pub terms: TermSet,
}

impl RenderSettings {
    /// The documented defaults of `[render]` (DESIGN.md §2).
    pub const DEFAULT: RenderSettings = RenderSettings {
        shading: Shading::Phong,
        cull_backfaces: false,
        transparency: Transparency::Sorted,
        xray: false,
        xray_opacity: 0.3,
        lines: LineSettings::DEFAULT,
        terms: TermSet::ALL,
    };
}

/// A set of the kinds of edges to draw (`render.edges` may name several).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EdgeModes(pub u8);

impl EdgeModes {
    pub const NONE: EdgeModes = EdgeModes(0);
    /// Every edge of the triangulation.
    pub const ALL: EdgeModes = EdgeModes(1);
    /// Edges whose faces meet at more than `edge_angle`, and boundaries.
    pub const FEATURE: EdgeModes = EdgeModes(2);
    /// Where a front face meets a back face, seen from the camera.
    pub const SILHOUETTE: EdgeModes = EdgeModes(4);
    /// Edges with a face on one side only.
    pub const BOUNDARY: EdgeModes = EdgeModes(8);

    pub fn contains(self, m: EdgeModes) -> bool {
        self.0 & m.0 != 0
    }

    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    pub fn union(self, m: EdgeModes) -> EdgeModes {
        EdgeModes(self.0 | m.0)
    }
}

/// What the picture shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineStyle {
    /// Shaded surfaces, with the chosen edges over them.
    Shaded,
    /// The chosen edges only, all of them, hidden or not.
    Wireframe,
    /// The chosen edges where visible, over the background, as a drawing.
    HiddenLine,
}

/// How a hidden-line view draws the edges that surfaces hide.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HiddenEdges {
    None,
    Dashed,
    /// In a colour between the edge colour and the background.
    Faint,
}

/// `[render]` keys of the edges and line views.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineSettings {
    pub style: LineStyle,
    pub edges: EdgeModes,
    /// Linear RGB.
    pub color: Vec3,
    /// Width in pixels.
    pub width: f32,
    /// Degrees: faces meeting at a larger angle make a feature edge.
    pub angle_deg: f32,
    pub hidden: HiddenEdges,
}

impl LineSettings {
    pub const DEFAULT: LineSettings = LineSettings {
        style: LineStyle::Shaded,
        edges: EdgeModes::NONE,
        color: Vec3::ZERO,
        width: 1.0,
        angle_deg: 30.0,
        hidden: HiddenEdges::None,
    };
}

/// The terms of eq. 7 an image shows: Ia·Ka·C (ambient), Σ IL·Kd·C·max(0, n·l)
/// (diffuse), Σ IL·W·S·max(0, r·v)^n (specular).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TermSet {
    pub ambient: bool,
    pub diffuse: bool,
    pub specular: bool,
}

impl TermSet {
    pub const ALL: TermSet = TermSet { ambient: true, diffuse: true, specular: true };
}

/// How transparent surfaces are composited.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transparency {
    /// Every sample's transparent fragments sorted by depth (an A-buffer), eq. 12.
    Sorted,
    /// A stipple mask whose density is the opacity K.
    ScreenDoor,
}

/// `[shadows]`: how the lights with `shadows = true` find what they see.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowSettings {
    pub method: ShadowMethod,
    /// Map: texels per edge (directional map, or each cube face of a point light).
    pub resolution: u32,
    /// Map: percentage-closer filter radius in texels (0 = one bilinear tap).
    pub softness: f32,
    /// Ray: shadow rays per light for lights with a `radius` (soft shadows).
    pub samples: u32,
}

impl ShadowSettings {
    pub const DEFAULT: ShadowSettings = ShadowSettings { method: ShadowMethod::Map, resolution: 2048, softness: 1.0, samples: 16 };
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShadowMethod {
    /// Depth maps rendered from each light, percentage-closer filtered.
    Map,
    /// A ray to each light through a BVH of the scene's triangles.
    Ray,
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
    /// IL at a position; `radius` > 0 makes ray-traced shadows soft;
    /// `diffuse` and `specular`, when given, replace IL in those terms of eq. 7.
    Point { position: Vec3, intensity: Vec3, diffuse: Option<Vec3>, specular: Option<Vec3>, shadows: bool, radius: f32 },
    /// IL from infinitely far: `direction` is the way the light travels;
    /// `angle` (degrees, the light's angular radius) > 0 makes ray-traced shadows soft;
    /// `diffuse` and `specular` as for a point light.
    Directional { direction: Vec3, intensity: Vec3, diffuse: Option<Vec3>, specular: Option<Vec3>, shadows: bool, angle_deg: f32 },
}

/// Ia when an ambient light gives no intensity.
pub const DEFAULT_AMBIENT_INTENSITY: Vec3 = Vec3::splat(0.2);
/// IL when a point or directional light gives no intensity.
pub const DEFAULT_LIGHT_INTENSITY: Vec3 = Vec3::ONE;

impl Light {
    /// An ambient light Ia.
    pub fn ambient(intensity: Vec3) -> Light {
        Light::Ambient { intensity }
    }

    /// A point light IL at `position`, casting no shadows, of radius 0.
    pub fn point(position: Vec3, intensity: Vec3) -> Light {
        Light::Point { position, intensity, diffuse: None, specular: None, shadows: false, radius: 0.0 }
    }

    /// A directional light IL travelling along `direction`, casting no shadows.
    pub fn directional(direction: Vec3, intensity: Vec3) -> Light {
        Light::Directional { direction, intensity, diffuse: None, specular: None, shadows: false, angle_deg: 0.0 }
    }

    /// The same light with its own intensities for the diffuse and the
    /// specular term of eq. 7 (in place of IL); an ambient light is unchanged.
    pub fn with_split(mut self, diffuse_il: Vec3, specular_il: Vec3) -> Light {
        if let Light::Point { diffuse, specular, .. } | Light::Directional { diffuse, specular, .. } = &mut self {
            (*diffuse, *specular) = (Some(diffuse_il), Some(specular_il));
        }
        self
    }

    /// The intensities of its diffuse and specular terms: `diffuse` and
    /// `specular` where given, else IL; None for an ambient light.
    pub fn source_intensities(&self) -> Option<(Vec3, Vec3)> {
        match *self {
            Light::Ambient { .. } => None,
            Light::Point { intensity, diffuse, specular, .. } | Light::Directional { intensity, diffuse, specular, .. } => {
                Some((diffuse.unwrap_or(intensity), specular.unwrap_or(intensity)))
            }
        }
    }

    /// The same light casting shadows (`shadows = true`); an ambient light is unchanged.
    pub fn with_shadows(mut self) -> Light {
        if let Light::Point { shadows, .. } | Light::Directional { shadows, .. } = &mut self {
            *shadows = true;
        }
        self
    }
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
    /// K of eq. 12: 1 opaque, 0 invisible.
    pub opacity: f32,
    /// Replaces C in the ambient and diffuse terms.
    pub texture: Option<TextureSpec>,
    pub mapping: TextureMapping,
    /// Texels with alpha below this are cut out; None blends with alpha.
    pub alpha_cutoff: Option<f32>,
    /// A height map perturbing the shading normal.
    pub bump: Option<PathBuf>,
    pub bump_strength: f32,
    /// A tangent-space normal map.
    pub normal_map: Option<PathBuf>,
}

/// An image file, or a generated pattern.
#[derive(Clone, Debug, PartialEq)]
pub enum TextureSpec {
    File(PathBuf),
    Pattern(Pattern),
}

/// How a material's textures are laid on a surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureMapping {
    pub projection: UvProjection,
    /// uv' = R(rotation)·(uv ⊙ scale) + offset.
    pub scale: Vec2,
    pub offset: Vec2,
    pub rotation_deg: f32,
    pub wrap: TextureWrap,
    pub filter: TextureFilter,
    /// Probes along the footprint's long axis: 1 (off) to 16.
    pub anisotropy: u32,
}

impl TextureMapping {
    pub const DEFAULT: TextureMapping = TextureMapping {
        projection: UvProjection::Mesh,
        scale: Vec2::ONE,
        offset: Vec2::ZERO,
        rotation_deg: 0.0,
        wrap: TextureWrap::Repeat,
        filter: TextureFilter::Trilinear,
        anisotropy: 8,
    };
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
        opacity: 1.0,
        texture: None,
        mapping: TextureMapping::DEFAULT,
        alpha_cutoff: None,
        bump: None,
        bump_strength: 1.0,
        normal_map: None,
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
    /// Blocks the light of shadow-casting lights.
    pub casts_shadows: bool,
    /// Darkened where a shadow-casting light is blocked.
    pub receives_shadows: bool,
    /// None uses `RenderSettings::lines.edges`.
    pub edges: Option<EdgeModes>,
    /// Where the object is drawn, each a copy of it placed by
    /// `position`, `rotation_deg`, `scale` after the placement's own
    /// transform; empty: once. The mesh is built and stored once for all.
    pub placements: Vec<Placement>,
}

/// One place of an object drawn several times (`Object::placements`): its
/// transform within the object, before the object's own.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    pub position: Vec3,
    /// Degrees about x, then y, then z.
    pub rotation_deg: Vec3,
    pub scale: Vec3,
}

impl Placement {
    /// At the object's origin, unrotated, scale 1.
    pub const IDENTITY: Placement = Placement { position: Vec3::ZERO, rotation_deg: Vec3::ZERO, scale: Vec3::ONE };
}

impl Object {
    /// `shape` with the documented defaults: at the origin, unrotated, scale
    /// 1, no material (the default or the file's), the scene's shading and
    /// edges, `average` normals without a crease angle, casting and receiving shadows.
    pub fn new(shape: Shape) -> Object {
        Object {
            shape,
            material: None,
            shading: None,
            position: Vec3::ZERO,
            rotation_deg: Vec3::ZERO,
            scale: Vec3::ONE,
            normals: NormalMode::Average,
            crease_angle_deg: None,
            casts_shadows: true,
            receives_shadows: true,
            edges: None,
            placements: Vec::new(),
        }
    }
}

/// A shape and its parameters, with every default applied.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Sphere {
        radius: f32,
        segments: u32,
    },
    Cylinder {
        radius: f32,
        height: f32,
        segments: u32,
        caps: bool,
    },
    Cone {
        radius: f32,
        height: f32,
        segments: u32,
        cap: bool,
    },
    Torus {
        radius: f32,
        tube: f32,
        segments: u32,
    },
    Box {
        size: Vec3,
    },
    Plane {
        size: Vec2,
    },
    Teapot {
        segments: u32,
    },
    Bezier {
        file: PathBuf,
        segments: u32,
    },
    Revolution {
        profile: Vec<Vec2>,
        segments: u32,
    },
    Mesh {
        file: PathBuf,
    },
    /// A mesh given as arrays (built in code, or inline in the scene file).
    Arrays(Arc<MeshArrays>),
}

impl Shape {
    /// Shape defaults (DESIGN.md §2): sphere, cylinder, cone and torus radius.
    pub const DEFAULT_RADIUS: f32 = 1.0;
    /// Cylinder and cone height.
    pub const DEFAULT_HEIGHT: f32 = 2.0;
    pub const DEFAULT_TUBE: f32 = 0.25;
    /// Segments around the axis of the curved primitives and revolutions.
    pub const DEFAULT_SEGMENTS: u32 = 48;
    /// Segments per side of a Bézier patch (teapot, bezier).
    pub const DEFAULT_PATCH_SEGMENTS: u32 = 12;
    pub const DEFAULT_BOX_SIZE: Vec3 = Vec3::ONE;
    pub const DEFAULT_PLANE_SIZE: Vec2 = Vec2::ONE;

    /// A sphere of `radius` with the default segments.
    pub fn sphere(radius: f32) -> Shape {
        Shape::Sphere { radius, segments: Shape::DEFAULT_SEGMENTS }
    }

    /// A box of `size`, centred on the origin.
    pub fn cuboid(size: Vec3) -> Shape {
        Shape::Box { size }
    }

    /// A plane of `size` in the xz-plane, facing +y.
    pub fn plane(size: Vec2) -> Shape {
        Shape::Plane { size }
    }

    /// A mesh given as arrays (see `MeshArrays::new`).
    pub fn arrays(mesh: MeshArrays) -> Shape {
        Shape::Arrays(Arc::new(mesh))
    }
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

impl Pattern {
    /// Pattern defaults: one repeat per unit, light and dark grey, lines 5% of a cell.
    pub const DEFAULT_SCALE: f32 = 1.0;
    pub const DEFAULT_COLORS: [Vec3; 2] = [Vec3::splat(0.9), Vec3::splat(0.1)];
    pub const DEFAULT_LINE_WIDTH: f32 = 0.05;

    /// A pattern of `kind` with the defaults.
    pub fn new(kind: PatternKind) -> Pattern {
        Pattern { kind, scale: Pattern::DEFAULT_SCALE, colors: Pattern::DEFAULT_COLORS, line_width: Pattern::DEFAULT_LINE_WIDTH }
    }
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

/// `[[sections]]`: a world-fixed plane that cuts objects open, and how the
/// cut through a closed solid is capped.
#[derive(Clone, Debug, PartialEq)]
pub struct SectionPlane {
    /// A point of the plane.
    pub point: Vec3,
    /// Everything on the side it points to is cut away; any non-zero length
    /// (the parser makes it unit).
    pub normal: Vec3,
    /// Indices into `Scene::objects` of the objects it cuts; None: all.
    pub objects: Option<Vec<usize>>,
    /// Fill the cut through a closed solid.
    pub cap: bool,
    /// Replaces the colour of the object's material on the cap; None keeps it.
    pub cap_color: Option<Vec3>,
    /// Hatch lines on the cap.
    pub hatch: bool,
    /// Scene units between hatch lines.
    pub hatch_spacing: f32,
    /// Degrees, in the plane, from its u axis to the hatch lines.
    pub hatch_angle_deg: f32,
}

impl SectionPlane {
    /// Scene units between hatch lines when `hatch_spacing` is absent.
    pub const DEFAULT_HATCH_SPACING: f32 = 0.1;
    /// Degrees from the plane's u axis when `hatch_angle` is absent.
    pub const DEFAULT_HATCH_ANGLE_DEG: f32 = 45.0;

    /// A plane through `point` cutting away the side `normal` points to, for
    /// every object, capped in the object's colour, without hatching.
    pub fn new(point: Vec3, normal: Vec3) -> SectionPlane {
        SectionPlane {
            point,
            normal,
            objects: None,
            cap: true,
            cap_color: None,
            hatch: false,
            hatch_spacing: SectionPlane::DEFAULT_HATCH_SPACING,
            hatch_angle_deg: SectionPlane::DEFAULT_HATCH_ANGLE_DEG,
        }
    }

    /// True when this plane cuts object `index`.
    pub fn cuts(&self, index: usize) -> bool {
        self.objects.as_ref().is_none_or(|list| list.contains(&index))
    }
}

#[cfg(test)]
mod tests {
    use super::super::demo::demo_scene;

    #[test]
    fn a_draft_is_small_and_still_valid() {
        let mut scene = demo_scene(&["image.samples=16".into(), "shadows.samples=64".into()]).unwrap();
        scene.make_draft(24);
        scene.validate().unwrap();
        assert_eq!((scene.image.width, scene.image.height, scene.image.samples), (24, 24, 4));
        assert_eq!((scene.shadows.resolution, scene.shadows.samples), (32, 2));
    }
}
