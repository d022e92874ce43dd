//! The contact sheet of a sweep: consumes the rendered cells (all of one
//! size, row by row) with their column and row labels; produces one image.
//!
//! Layout, in pixels, for `cols` × `rows` cells of W × H:
//!
//! ```text
//! width  = L + PAD + cols·(W + PAD)      L = 0 without row labels, else the
//! height = HEADER + rows·(H + PAD)           widest row label + PAD
//! cell (r, c) at x = L + PAD + c·(W + PAD), y = HEADER + r·(H + PAD)
//! ```
//!
//! Column labels are centred in the header strip above their cells, row
//! labels start PAD from the left edge, centred on their row; a column label
//! wider than its cell, or a row label wider than ROW_LABEL_MAX, is
//! shortened with "…". Background white, text near-black.

use crate::label::Font;
use chiaro::RgbImage;

/// Space between cells and around them.
pub const PAD: u32 = 8;
/// Height of the strip of column labels above the first row.
pub const HEADER: u32 = 28;
/// The widest a row label is drawn.
pub const ROW_LABEL_MAX: f32 = 320.0;
/// Label size, pixels per em.
pub const LABEL_PX: f32 = 15.0;
pub const BACKGROUND: [u8; 3] = [255, 255, 255];
pub const INK: [u8; 3] = [24, 24, 24];

/// Where everything of a sheet goes.
pub struct Layout {
    pub cols: u32,
    pub rows: u32,
    pub cell_width: u32,
    pub cell_height: u32,
    /// Width of the row-label column, L above.
    pub label_width: u32,
    /// The labels as drawn (shortened to fit).
    pub col_labels: Vec<String>,
    pub row_labels: Vec<String>,
}

impl Layout {
    /// The layout of cells of `cell_width` × `cell_height` under `col_labels`,
    /// beside `row_labels` (empty for a single row without a label).
    pub fn new(font: &Font, cell_width: u32, cell_height: u32, col_labels: &[String], row_labels: &[String]) -> Layout {
        let fit = |l: &String| font.fit(l, cell_width as f32);
        let row_labels: Vec<String> = row_labels.iter().map(|l| font.fit(l, ROW_LABEL_MAX)).collect();
        let widest = row_labels.iter().map(|l| font.width(l).ceil() as u32).max();
        Layout {
            cols: col_labels.len() as u32,
            rows: row_labels.len().max(1) as u32,
            cell_width,
            cell_height,
            label_width: widest.map_or(0, |w| w + PAD),
            col_labels: col_labels.iter().map(fit).collect(),
            row_labels,
        }
    }

    pub fn width(&self) -> u64 {
        (self.label_width + PAD) as u64 + self.cols as u64 * (self.cell_width + PAD) as u64
    }

    pub fn height(&self) -> u64 {
        HEADER as u64 + self.rows as u64 * (self.cell_height + PAD) as u64
    }

    /// The top-left corner of cell (`row`, `col`).
    pub fn cell_origin(&self, row: u32, col: u32) -> (u32, u32) {
        (self.label_width + PAD + col * (self.cell_width + PAD), HEADER + row * (self.cell_height + PAD))
    }
}

/// Lays `cells` (row by row) out as `layout` says, with their labels.
pub fn compose(layout: &Layout, font: &Font, cells: &[RgbImage]) -> RgbImage {
    let (width, height) = (layout.width() as u32, layout.height() as u32);
    let pixels = BACKGROUND.repeat(width as usize * height as usize);
    let mut sheet = RgbImage { width, height, pixels };
    for (i, cell) in cells.iter().enumerate() {
        let (row, col) = (i as u32 / layout.cols, i as u32 % layout.cols);
        let (x, y) = layout.cell_origin(row, col);
        paste(&mut sheet, cell, x, y);
    }
    // Text is centred on the middle of its capitals and ascenders.
    let text_middle = (font.ascent() - font.descent()) / 2.0;
    for (col, label) in layout.col_labels.iter().enumerate() {
        let (x, _) = layout.cell_origin(0, col as u32);
        let left = x as f32 + (layout.cell_width as f32 - font.width(label)) / 2.0;
        font.draw(&mut sheet, label, left.round(), (HEADER as f32 / 2.0 + text_middle).round(), INK);
    }
    for (row, label) in layout.row_labels.iter().enumerate() {
        let (_, y) = layout.cell_origin(row as u32, 0);
        let baseline = y as f32 + layout.cell_height as f32 / 2.0 + text_middle;
        font.draw(&mut sheet, label, PAD as f32, baseline.round(), INK);
    }
    sheet
}

/// Copies `cell` into `sheet` with its top-left corner at (x, y).
fn paste(sheet: &mut RgbImage, cell: &RgbImage, x: u32, y: u32) {
    let row_bytes = cell.width as usize * 3;
    for r in 0..cell.height as usize {
        let from = r * row_bytes;
        let to = ((y as usize + r) * sheet.width as usize + x as usize) * 3;
        sheet.pixels[to..to + row_bytes].copy_from_slice(&cell.pixels[from..from + row_bytes]);
    }
}
