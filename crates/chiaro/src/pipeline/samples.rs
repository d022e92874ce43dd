//! Sample positions inside a pixel, in fixed point (`SUBPIXEL` units per
//! pixel, from the pixel's top-left corner): the centre for 1 sample, the
//! standard rotated patterns of Direct3D for 4, 8 and 16.

/// Sub-pixel precision: 8 bits, as Direct3D and llvmpipe.
pub const SUBPIXEL_BITS: u32 = 8;
pub const SUBPIXEL: i64 = 1 << SUBPIXEL_BITS;
const HALF: i32 = 1 << (SUBPIXEL_BITS - 1);
/// The standard patterns are given in 1/16 pixel from the pixel centre.
const SIXTEENTH: i32 = (1 << SUBPIXEL_BITS) / 16;

const PATTERN_1: [(i32, i32); 1] = [(0, 0)];
const PATTERN_4: [(i32, i32); 4] = [(-2, -6), (6, -2), (-6, 2), (2, 6)];
const PATTERN_8: [(i32, i32); 8] = [(1, -3), (-1, 3), (5, 1), (-3, -5), (-5, 5), (-7, -1), (3, 7), (7, -7)];
const PATTERN_16: [(i32, i32); 16] = [
    (1, 1),
    (-1, -3),
    (-3, 2),
    (4, -1),
    (-5, -2),
    (2, 5),
    (5, 3),
    (3, -5),
    (-2, 6),
    (0, -7),
    (-4, -6),
    (-6, 4),
    (-8, 0),
    (7, -4),
    (6, 7),
    (-7, -8),
];

/// The sample counts chiaro supports.
pub const SUPPORTED_SAMPLES: [u32; 4] = [1, 4, 8, 16];

/// The positions of `count` samples (one of `SUPPORTED_SAMPLES`).
#[derive(Clone, Debug, PartialEq)]
pub struct SamplePattern {
    /// (x, y) offsets from the pixel's top-left corner, in 1/SUBPIXEL pixel.
    pub offsets: Vec<(i32, i32)>,
}

impl SamplePattern {
    pub fn new(count: u32) -> SamplePattern {
        let base: &[(i32, i32)] = match count {
            4 => &PATTERN_4,
            8 => &PATTERN_8,
            16 => &PATTERN_16,
            _ => &PATTERN_1,
        };
        let offsets = base.iter().map(|&(x, y)| (HALF + x * SIXTEENTH, HALF + y * SIXTEENTH)).collect();
        SamplePattern { offsets }
    }

    pub fn len(&self) -> usize {
        self.offsets.len()
    }

    /// Smallest and largest offset along x and y: ((min_x, max_x), (min_y, max_y)).
    pub fn extent(&self) -> ((i32, i32), (i32, i32)) {
        let xs = self.offsets.iter().map(|o| o.0);
        let ys = self.offsets.iter().map(|o| o.1);
        ((xs.clone().min().unwrap_or(HALF), xs.max().unwrap_or(HALF)), (ys.clone().min().unwrap_or(HALF), ys.max().unwrap_or(HALF)))
    }
}

/// Bayer's 8 × 8 ordered-dither matrix: every value 0..64 once.
const BAYER_8: [[u8; 8]; 8] = [
    [0, 32, 8, 40, 2, 34, 10, 42],
    [48, 16, 56, 24, 50, 18, 58, 26],
    [12, 44, 4, 36, 14, 46, 6, 38],
    [60, 28, 52, 20, 62, 30, 54, 22],
    [3, 35, 11, 43, 1, 33, 9, 41],
    [51, 19, 59, 27, 49, 17, 57, 25],
    [15, 47, 7, 39, 13, 45, 5, 37],
    [63, 31, 55, 23, 61, 29, 53, 21],
];

/// The screen-door threshold of sample `s` of pixel (x, y) for draw `d`,
/// in (0, 1): (B[(y + b) mod 8][(x + a) mod 8] + ½) / 64, with the shift
/// (a, b) chosen per sample and draw, so that every 8 × 8 block holds each
/// threshold once per sample, and two surfaces' masks do not coincide.
#[inline(always)]
pub fn screen_door(x: u32, y: u32, s: usize, d: u32) -> f32 {
    let shift = (s as u32).wrapping_mul(0x9e37_79b9) ^ d.wrapping_mul(0x85eb_ca6b);
    let (a, b) = (shift >> 24, shift >> 16);
    (BAYER_8[((y + b) & 7) as usize][((x + a) & 7) as usize] as f32 + 0.5) / 64.0
}
