//! The per-tile buffers: depth, triangle id and intensity per sample, the
//! resolved pixels, the tile's later-drawn triangles and transparent
//! fragments, and shading's scratch. Kept from tile to tile, so they are
//! allocated once per thread.

use super::tile::NO_TRIANGLE;
use super::triangle::{PhongBatch, TriangleCache};

/// Depth and triangle id per sample of one tile, `samples` per pixel, and
/// the scratch lists of the tile's passes (kept from tile to tile, so they
/// are allocated once per thread).
pub struct TileBuffers {
    pub depth: Vec<f32>,
    pub ids: Vec<u32>,
    /// Shaded intensity per sample (written by shading, for the first
    /// sample of each triangle in a pixel).
    pub colors: Vec<glam::Vec3>,
    /// Resolved linear RGB per pixel, before encoding.
    pub resolved: Vec<f32>,
    /// Ids of the tile's triangles drawn after the opaque ones: tested, transparent.
    pub tested: Vec<u32>,
    pub transparent: Vec<u32>,
    pub frags: Vec<Fragment>,
    /// Intensity of each fragment as it is shaded.
    pub frag_colors: Vec<glam::Vec3>,
    pub batch: PhongBatch,
    pub cache: TriangleCache,
}

/// A transparent triangle's sample in front of the opaque surface there.
#[derive(Clone, Copy, Debug)]
pub struct Fragment {
    pub slot: u32,
    pub id: u32,
    pub z: f32,
    /// Its intensity and opacity, once shaded.
    pub color: glam::Vec3,
    pub k: f32,
}

/// The most transparent fragments one tile keeps (the rest are dropped).
pub const MAX_TILE_FRAGMENTS: usize = 1 << 22;

impl TileBuffers {
    pub fn new(tile_px: u32, samples: usize) -> TileBuffers {
        let n = (tile_px * tile_px) as usize * samples;
        TileBuffers {
            depth: vec![0.0; n],
            ids: vec![NO_TRIANGLE; n],
            colors: vec![glam::Vec3::ZERO; n],
            resolved: Vec::with_capacity((tile_px * tile_px * 3) as usize),
            tested: Vec::new(),
            transparent: Vec::new(),
            frags: Vec::new(),
            frag_colors: Vec::new(),
            batch: PhongBatch::new(),
            cache: TriangleCache::new(),
        }
    }

    /// The bytes `new(tile_px, samples)` allocates (and resolving fills).
    pub fn bytes(tile_px: u32, samples: usize) -> u64 {
        let n = (tile_px * tile_px) as usize;
        crate::memory::bytes_of::<(f32, u32, glam::Vec3)>(n * samples) + crate::memory::bytes_of::<f32>(3 * n)
    }

    /// Depth 0 is the far plane: everything nearer passes.
    pub fn clear(&mut self) {
        self.depth.fill(0.0);
        self.ids.fill(NO_TRIANGLE);
        self.tested.clear();
        self.transparent.clear();
        self.frags.clear();
    }
}
