//! Binning: consumes the set-up triangles of one chunk; produces, for every
//! screen tile, the list of those triangles whose pixel box touches it, in
//! submission order (a counting sort: one pass to count, one to fill).

use super::setup::TriSetup;

/// Tile edge in pixels.
pub const TILE: u32 = 64;

/// The image cut into TILE × TILE tiles, row by row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TileGrid {
    pub width: u32,
    pub height: u32,
    pub cols: u32,
    pub rows: u32,
}

impl TileGrid {
    pub fn new(width: u32, height: u32) -> TileGrid {
        TileGrid { width, height, cols: width.div_ceil(TILE), rows: height.div_ceil(TILE) }
    }

    pub fn count(&self) -> usize {
        (self.cols * self.rows) as usize
    }

    /// The whole image from its tiles (in tile order, each rect-sized rows
    /// of `per_pixel` values), every row copied into place.
    pub fn place<'a, T: Copy + Default + 'a>(&self, tiles: impl Iterator<Item = &'a [T]>, per_pixel: usize) -> Vec<T> {
        let w = self.width as usize;
        let mut out = vec![T::default(); w * self.height as usize * per_pixel];
        for (t, tile) in tiles.enumerate() {
            let [x0, y0, x1, y1] = self.rect(t);
            let row = (x1 - x0) as usize * per_pixel;
            for (k, y) in (y0..y1).enumerate() {
                let dst = (y as usize * w + x0 as usize) * per_pixel;
                out[dst..dst + row].copy_from_slice(&tile[k * row..(k + 1) * row]);
            }
        }
        out
    }

    /// Pixel rectangle of tile `t`: x0, y0, x1, y1 (exclusive ends).
    pub fn rect(&self, t: usize) -> [u32; 4] {
        let (tx, ty) = (t as u32 % self.cols, t as u32 / self.cols);
        let (x0, y0) = (tx * TILE, ty * TILE);
        [x0, y0, (x0 + TILE).min(self.width), (y0 + TILE).min(self.height)]
    }

    /// Inclusive range of tiles a pixel box touches: tx0, ty0, tx1, ty1.
    #[inline]
    fn tiles_of(&self, bbox: [u32; 4]) -> [u32; 4] {
        [bbox[0] / TILE, bbox[1] / TILE, bbox[2] / TILE, bbox[3] / TILE]
    }
}

/// Per tile, the indices (within the chunk) of the triangles touching it:
/// tile t's list is `items[offsets[t]..offsets[t + 1]]`.
#[derive(Clone, Debug, Default)]
pub struct TileBins {
    pub offsets: Vec<u32>,
    pub items: Vec<u16>,
}

impl TileBins {
    #[inline]
    pub fn tile(&self, t: usize) -> &[u16] {
        &self.items[self.offsets[t] as usize..self.offsets[t + 1] as usize]
    }
}

/// Bins `tris` into the tiles of `grid`.
pub fn bin_triangles(tris: &[TriSetup], grid: &TileGrid) -> TileBins {
    let mut offsets = vec![0u32; grid.count() + 1];
    for tri in tris {
        let [tx0, ty0, tx1, ty1] = grid.tiles_of(tri.pixel_box());
        for ty in ty0..=ty1 {
            for tx in tx0..=tx1 {
                offsets[(ty * grid.cols + tx) as usize + 1] += 1;
            }
        }
    }
    for t in 1..offsets.len() {
        offsets[t] += offsets[t - 1];
    }
    let mut cursor = offsets.clone();
    let mut items = vec![0u16; offsets[grid.count()] as usize];
    for (i, tri) in tris.iter().enumerate() {
        let [tx0, ty0, tx1, ty1] = grid.tiles_of(tri.pixel_box());
        for ty in ty0..=ty1 {
            for tx in tx0..=tx1 {
                let slot = &mut cursor[(ty * grid.cols + tx) as usize];
                items[*slot as usize] = i as u16;
                *slot += 1;
            }
        }
    }
    TileBins { offsets, items }
}
