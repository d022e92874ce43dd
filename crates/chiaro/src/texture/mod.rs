//! Textures: texels from images and patterns, filtered for shading, and the
//! texture coordinates and tangent frames that meshes need to use them.
//!
//! Consumes a [`TextureSource`](crate::geometry::mesh::TextureSource) (a PNG
//! or JPEG file, or embedded bytes), raw RGBA8 texels, or a scene
//! [`Pattern`](crate::scene::Pattern). Produces a [`Texture`]: a mip chain of
//! linear-light RGBA texels, which [`Texture::sample`] filters (nearest,
//! bilinear, trilinear, anisotropic) at a uv and its screen derivatives. For
//! meshes it produces texture coordinates ([`project_uvs`], [`UvTransform`])
//! and tangent frames ([`tangent_frames`]), and from those the perturbed
//! normals of bump and normal maps ([`bump_normal`], [`normal_map_normal`]).
//!
//! Conventions:
//! * uv (0, 0) is the bottom-left corner of the image and v points up (OBJ,
//!   OpenGL). Image files store the top row first, so rows are flipped once at
//!   load: storage row 0 is the image's bottom row. Texel (i, j) of a w × h
//!   level, j counted up from the bottom, has its centre at uv
//!   ((i + ½)/w, (j + ½)/h). (glTF's v points down: its importer gives 1 − v.)
//! * Texels hold linear light: sRGB-encoded colour images are decoded once at
//!   load with the exact sRGB curve, linear data (normal, height, opacity
//!   maps) is kept as it is, and all filtering happens in linear light.
//! * Alpha is straight (not premultiplied) in storage and in what `sample`
//!   returns, but every average (mip levels, bilinear weights, trilinear and
//!   anisotropic blends) weighs colour by alpha, so transparent texels lend
//!   no colour to their neighbours: no dark fringes around cut-outs. Where
//!   the filtered alpha is 0 the colour is 0.
//! * Patterns are baked into one period of an image texture that repeats
//!   `Pattern::scale` times per unit of uv, whatever the sampler's wrap.

mod decode;
mod mip;
mod pattern;
mod sample;
mod tangent;
mod uv;

pub use sample::{Sampler, MAX_ANISOTROPY};
pub use tangent::{bump_normal, normal_map_normal, tangent_frames};
pub use uv::{project_uvs, UvTransform};

use glam::Vec4;
use mip::Level;

/// Largest texture width or height, in texels.
pub const MAX_TEXTURE_SIDE: u32 = 16_384;

/// Largest texture area, width × height, in texels (64 Mi, e.g. 8192 × 8192):
/// 512 MiB of level-0 texels. Both limits are checked from the image header
/// before anything is decoded.
pub const MAX_TEXTURE_TEXELS: u64 = 64 * 1024 * 1024;

/// How the colour channels of 8- and 16-bit texels are encoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColorSpace {
    /// sRGB-encoded colour (the usual colour image): decoded to linear light.
    Srgb,
    /// Linear data (normal, height, opacity maps): kept as it is.
    Linear,
}

/// An image in linear light with its mip chain, ready to sample.
///
/// A texel is `[u16; 4]`, linear RGBA as 0..=65535: 8 bytes. Sixteen linear
/// bits give the darkest 8-bit sRGB step (1/255 → 0.0003) 20 codes, keep
/// 16-bit files exact, and turn into f32 with one conversion and one
/// multiply; f16 would cost a software conversion per channel and f32 twice
/// the memory.
#[derive(Clone)]
pub struct Texture {
    /// Level 0 is the full image; each next level halves the one before, down
    /// to 1 × 1.
    levels: Vec<Level>,
    /// Some texel of level 0 has alpha < 1.
    has_alpha: bool,
    /// uv and its derivatives are multiplied by this before lookup: a
    /// pattern's repeats per unit of uv, 1 for images.
    uv_scale: f32,
    /// Patterns repeat whatever the sampler's wrap says.
    always_repeat: bool,
}

impl Texture {
    /// A texture of `base` and the mip levels below it.
    fn new(base: Level, uv_scale: f32, always_repeat: bool) -> Texture {
        let has_alpha = base.texels.iter().any(|t| t[3] < u16::MAX);
        Texture { levels: mip::mip_chain(base), has_alpha, uv_scale, always_repeat }
    }

    /// Width of level 0, in texels.
    pub fn width(&self) -> u32 {
        self.levels[0].width
    }

    /// Height of level 0, in texels.
    pub fn height(&self) -> u32 {
        self.levels[0].height
    }

    /// The number of mip levels, level 0 included.
    pub fn levels(&self) -> usize {
        self.levels.len()
    }

    /// Width and height of mip level `level`.
    pub fn level_size(&self, level: usize) -> (u32, u32) {
        (self.levels[level].width, self.levels[level].height)
    }

    /// Whether any texel's alpha is below 1.
    pub fn has_alpha(&self) -> bool {
        self.has_alpha
    }

    /// Texel (i, j) of mip level `level` as stored: linear RGBA, straight
    /// alpha, j counted up from the bottom row.
    pub fn texel(&self, level: usize, i: u32, j: u32) -> Vec4 {
        let t = self.levels[level].texel(i as usize, j as usize);
        Vec4::from_array(t.map(f32::from)) * mip::UNIT
    }
}

impl std::fmt::Debug for Texture {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Texture")
            .field("width", &self.width())
            .field("height", &self.height())
            .field("levels", &self.levels())
            .field("has_alpha", &self.has_alpha)
            .field("uv_scale", &self.uv_scale)
            .finish()
    }
}
