//! Binning: consumes the set-up triangles of one chunk (or the frame's edge
//! segments); produces, for every screen tile, the list of those whose pixel
//! box touches it, in submission order (a counting sort: one pass to count,
//! one to fill).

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

/// Per tile, the indices of the items touching it: tile t's list is
/// `items[offsets[t]..offsets[t + 1]]`.
#[derive(Clone, Debug, Default)]
pub struct TileBins<T = u16> {
    pub offsets: Vec<u32>,
    pub items: Vec<T>,
}

impl<T> TileBins<T> {
    #[inline]
    pub fn tile(&self, t: usize) -> &[T] {
        &self.items[self.offsets[t] as usize..self.offsets[t + 1] as usize]
    }
}

/// Bins `tris` (of one chunk) into the tiles of `grid`.
pub fn bin_triangles(tris: &[TriSetup], grid: &TileGrid) -> TileBins {
    bin_boxes(tris.len(), |i| Some(tris[i].pixel_box()), |i| i as u16, grid)
}

/// Bins `count` items, item i covering the inclusive pixel box `box_of(i)`
/// (None: no pixel), as `index(i)`, in order (a counting sort).
pub fn bin_boxes<T: Copy + Default>(
    count: usize,
    box_of: impl Fn(usize) -> Option<[u32; 4]>,
    index: impl Fn(usize) -> T,
    grid: &TileGrid,
) -> TileBins<T> {
    let mut offsets = vec![0u32; grid.count() + 1];
    for i in 0..count {
        for_each_tile(grid, box_of(i), |t| offsets[t + 1] += 1);
    }
    for t in 1..offsets.len() {
        offsets[t] += offsets[t - 1];
    }
    let mut cursor = offsets.clone();
    let mut items = vec![T::default(); offsets[grid.count()] as usize];
    for i in 0..count {
        for_each_tile(grid, box_of(i), |t| {
            items[cursor[t] as usize] = index(i);
            cursor[t] += 1;
        });
    }
    TileBins { offsets, items }
}

/// Calls `f` with every tile the pixel box touches.
#[inline]
fn for_each_tile(grid: &TileGrid, pixel_box: Option<[u32; 4]>, mut f: impl FnMut(usize)) {
    let Some(b) = pixel_box else { return };
    let [tx0, ty0, tx1, ty1] = grid.tiles_of(b);
    for ty in ty0..=ty1 {
        for tx in tx0..=tx1 {
            f((ty * grid.cols + tx) as usize);
        }
    }
}
