//! Colour quantisation for GIF frames: Wu's variance-minimising quantiser
//! (X. Wu, "Efficient statistical computations for optimal color
//! quantization", Graphics Gems II, 1991). Consumes an RGB8 image; produces a
//! palette of at most 256 colours and one palette index per pixel.
//!
//! Colours are binned 32 levels per channel; the colour cube is cut, box by
//! box, where the cut lowers the summed squared error most, and each box
//! becomes the mean of its pixels. Unlike sampling quantisers (NeuQuant), a
//! small group of very different pixels, such as a specular highlight, keeps
//! a colour of its own, so highlights survive.

/// Bins per channel, plus one for the zero row of the cumulative sums.
const SIDE: usize = 33;
const CELLS: usize = SIDE * SIDE * SIDE;

/// Cumulative moments of the colour histogram: count, Σr, Σg, Σb, Σ|c|².
struct Moments {
    w: Vec<f64>,
    r: Vec<f64>,
    g: Vec<f64>,
    b: Vec<f64>,
    m2: Vec<f64>,
}

/// A box of bins: lower bounds exclusive, upper bounds inclusive.
#[derive(Clone, Copy)]
struct Cube {
    lo: [usize; 3],
    hi: [usize; 3],
}

fn index(r: usize, g: usize, b: usize) -> usize {
    (r * SIDE + g) * SIDE + b
}

fn bin(c: u8) -> usize {
    (c >> 3) as usize + 1
}

impl Moments {
    fn of(pixels: &[u8]) -> Moments {
        let mut m = Moments { w: vec![0.0; CELLS], r: vec![0.0; CELLS], g: vec![0.0; CELLS], b: vec![0.0; CELLS], m2: vec![0.0; CELLS] };
        for p in pixels.chunks_exact(3) {
            let i = index(bin(p[0]), bin(p[1]), bin(p[2]));
            let (r, g, b) = (p[0] as f64, p[1] as f64, p[2] as f64);
            m.w[i] += 1.0;
            m.r[i] += r;
            m.g[i] += g;
            m.b[i] += b;
            m.m2[i] += r * r + g * g + b * b;
        }
        for table in [&mut m.w, &mut m.r, &mut m.g, &mut m.b, &mut m.m2] {
            accumulate(table);
        }
        m
    }

    /// The sum of `table` over `c`, by inclusion–exclusion of its corners.
    fn sum(table: &[f64], c: &Cube) -> f64 {
        let mut total = 0.0;
        for corner in 0..8 {
            let pick = |axis: usize| if corner & (1 << axis) == 0 { c.hi[axis] } else { c.lo[axis] };
            let sign = if (corner as u32).count_ones().is_multiple_of(2) { 1.0 } else { -1.0 };
            total += sign * table[index(pick(0), pick(1), pick(2))];
        }
        total
    }

    /// (count, Σr, Σg, Σb) over `c`.
    fn totals(&self, c: &Cube) -> [f64; 4] {
        [Self::sum(&self.w, c), Self::sum(&self.r, c), Self::sum(&self.g, c), Self::sum(&self.b, c)]
    }

    /// Summed squared distance of the box's pixels to their mean.
    fn error(&self, c: &Cube) -> f64 {
        let [w, r, g, b] = self.totals(c);
        if w == 0.0 {
            0.0
        } else {
            Self::sum(&self.m2, c) - (r * r + g * g + b * b) / w
        }
    }

    /// Σ|c|²/w of a part: what a cut maximises, summed over both halves.
    fn score([w, r, g, b]: [f64; 4]) -> f64 {
        if w == 0.0 {
            0.0
        } else {
            (r * r + g * g + b * b) / w
        }
    }

    /// The best cut of `c`: the two halves, or None when it cannot be cut.
    fn split(&self, c: &Cube) -> Option<(Cube, Cube)> {
        let whole = self.totals(c);
        let mut best: Option<(f64, Cube, Cube)> = None;
        for axis in 0..3 {
            for at in c.lo[axis] + 1..c.hi[axis] {
                let (mut low, mut high) = (*c, *c);
                low.hi[axis] = at;
                high.lo[axis] = at;
                let part = self.totals(&low);
                if part[0] == 0.0 || part[0] == whole[0] {
                    continue;
                }
                let rest = [0, 1, 2, 3].map(|k| whole[k] - part[k]);
                let score = Self::score(part) + Self::score(rest);
                if best.as_ref().is_none_or(|(s, _, _)| score > *s) {
                    best = Some((score, low, high));
                }
            }
        }
        best.map(|(_, low, high)| (low, high))
    }
}

/// Turns a table of per-bin sums into cumulative sums over r, g and b.
fn accumulate(table: &mut [f64]) {
    for r in 1..SIDE {
        for g in 1..SIDE {
            for b in 1..SIDE {
                let i = index(r, g, b);
                table[i] += table[index(r, g, b - 1)];
            }
        }
    }
    for r in 1..SIDE {
        for b in 1..SIDE {
            for g in 1..SIDE {
                let i = index(r, g, b);
                table[i] += table[index(r, g - 1, b)];
            }
        }
    }
    for g in 1..SIDE {
        for b in 1..SIDE {
            for r in 1..SIDE {
                let i = index(r, g, b);
                table[i] += table[index(r - 1, g, b)];
            }
        }
    }
}

/// At most `colours` (≤ 256) palette entries for `pixels` (RGB8) as
/// `[r, g, b, ...]`, and each pixel's palette index.
pub fn quantise(pixels: &[u8], colours: usize) -> (Vec<u8>, Vec<u8>) {
    let moments = Moments::of(pixels);
    let mut cubes = vec![Cube { lo: [0; 3], hi: [SIDE - 1; 3] }];
    let mut errors = vec![moments.error(&cubes[0])];
    while cubes.len() < colours.clamp(1, 256) {
        // Cut the box with the largest error that can still be cut.
        let mut order: Vec<usize> = (0..cubes.len()).filter(|&i| errors[i] > 0.0).collect();
        order.sort_by(|&a, &b| errors[b].total_cmp(&errors[a]));
        let Some((i, (low, high))) = order.iter().find_map(|&i| moments.split(&cubes[i]).map(|s| (i, s))) else {
            break;
        };
        cubes[i] = low;
        errors[i] = moments.error(&low);
        cubes.push(high);
        errors.push(moments.error(&high));
    }
    let mut tag = vec![0u8; CELLS];
    let mut palette = Vec::with_capacity(cubes.len() * 3);
    for (k, c) in cubes.iter().enumerate() {
        for r in c.lo[0] + 1..=c.hi[0] {
            for g in c.lo[1] + 1..=c.hi[1] {
                for b in c.lo[2] + 1..=c.hi[2] {
                    tag[index(r, g, b)] = k as u8;
                }
            }
        }
        let [w, r, g, b] = moments.totals(c);
        let mean = |s: f64| if w > 0.0 { (s / w).round() as u8 } else { 0 };
        palette.extend([mean(r), mean(g), mean(b)]);
    }
    let indices = pixels.chunks_exact(3).map(|p| tag[index(bin(p[0]), bin(p[1]), bin(p[2]))]).collect();
    (palette, indices)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn few_colours_are_kept_exactly() {
        let pixels = [[10, 20, 30], [250, 250, 250], [10, 20, 30], [0, 0, 255]].concat();
        let (palette, indices) = quantise(&pixels, 256);
        let shown: Vec<&[u8]> = indices.iter().map(|&i| &palette[i as usize * 3..i as usize * 3 + 3]).collect();
        assert_eq!(shown, [&[10, 20, 30][..], &[250, 250, 250], &[10, 20, 30], &[0, 0, 255]]);
    }

    #[test]
    fn a_small_bright_spot_keeps_its_own_colour() {
        // A smooth ramp of 64k pixels and a highlight of 20 white ones.
        let mut pixels: Vec<u8> = (0..65536u32).flat_map(|i| [(i / 256) as u8, (i % 256) as u8 / 2, 60]).collect();
        pixels.extend([255u8; 60]);
        let (palette, indices) = quantise(&pixels, 256);
        let last = *indices.last().unwrap() as usize * 3;
        assert_eq!(&palette[last..last + 3], &[255, 255, 255]);
    }
}
