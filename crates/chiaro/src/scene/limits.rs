//! The limits a scene must respect, named once: the parser checks them and
//! docs/scene-format.md lists them. They keep a typo from asking for a
//! terapixel image or a billion-triangle sphere.

/// Arrays and tables inside one another in a JSON scene (TOML's parser
/// stops at a limit of its own, below this).
pub const MAX_NESTING: usize = 128;

/// The most triangles one scene may hold.
pub const MAX_SCENE_TRIANGLES: usize = 100_000_000;

/// Largest image width or height, in pixels.
pub const MAX_IMAGE_SIDE_PX: u32 = 16_384;

/// Largest image area, width × height, in pixels (64 Mpx, e.g. 8192 × 8192).
pub const MAX_IMAGE_PIXELS: u64 = 64 * 1024 * 1024;

/// The anti-aliasing sample counts per pixel that `image.samples` accepts.
pub const SAMPLE_COUNTS: [u32; 4] = [1, 4, 8, 16];

/// Tessellation of curved primitives (sphere, cylinder, cone, torus,
/// revolution): segments around the axis.
pub const MIN_SEGMENTS: u32 = 3;
pub const MAX_SEGMENTS: u32 = 4096;

/// Tessellation of Bézier patches (teapot, bezier): segments per patch side.
pub const MIN_PATCH_SEGMENTS: u32 = 1;
pub const MAX_PATCH_SEGMENTS: u32 = 256;

/// A perspective field of view must lie strictly between 0 and this, in degrees.
pub const MAX_FOV_Y_DEG: f32 = 180.0;

/// `crease_angle` lies in 0..=this, in degrees.
pub const MAX_CREASE_ANGLE_DEG: f32 = 180.0;
/// Edge widths in pixels.
pub const MIN_EDGE_WIDTH_PX: f32 = 0.25;
pub const MAX_EDGE_WIDTH_PX: f32 = 32.0;

/// A revolution profile needs at least this many points [r, y].
pub const MIN_PROFILE_POINTS: usize = 2;

/// Shadow map texels per edge.
pub const MIN_SHADOW_MAP_PX: u32 = 16;
pub const MAX_SHADOW_MAP_PX: u32 = 8192;
/// Percentage-closer filter radius, texels.
pub const MAX_SHADOW_SOFTNESS: f32 = 16.0;
/// Shadow rays per light and sample point.
pub const MAX_SHADOW_SAMPLES: u32 = 256;
/// Angular radius of a directional light, degrees.
pub const MAX_LIGHT_ANGLE_DEG: f32 = 45.0;
/// Section planes per scene: each one clips every triangle it applies to.
pub const MAX_SECTIONS: usize = 64;
/// The most probes one anisotropic texture sample takes.
pub const MAX_ANISOTROPY: u32 = 16;

/// The largest scene file read, in bytes (16 MiB): far more than a written
/// scene needs, and loading one takes a bounded amount of memory.
pub const MAX_SCENE_FILE_BYTES: u64 = 16 << 20;
