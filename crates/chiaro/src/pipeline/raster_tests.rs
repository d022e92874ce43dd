//! Properties of the rasteriser: tiled coverage equals a brute-force
//! reference, the top-left rule, and meshes with shared edges cover every
//! sample exactly once (no cracks, no double hits), for every sample pattern.

use super::bin::{bin_triangles, TileGrid, TILE};
use super::raster::cover_samples;
use super::samples::{SamplePattern, SUBPIXEL};
use super::setup::{project, setup_triangle, TriSetup, Viewport, NOT_CLIPPED};
use super::tile::TileRect;
use glam::Vec4;

/// A power of two, so fixed-point positions survive the trip through clip space exactly.
const SIZE: u32 = 256;

/// A small deterministic generator (xorshift), so failures reproduce.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn range(&mut self, lo: i64, hi: i64) -> i64 {
        lo + (self.next() % (hi - lo) as u64) as i64
    }
}

/// Clip-space position (w = 1) of a fixed-point screen position.
fn clip_of(x: i64, y: i64, z: f32) -> Vec4 {
    let scale = (SIZE as i64 * SUBPIXEL) as f32;
    Vec4::new(2.0 * x as f32 / scale - 1.0, 1.0 - 2.0 * y as f32 / scale, z, 1.0)
}

/// Counts, per sample, how many of `tris` (fixed-point screen triangles) the
/// tiled rasteriser says cover it.
fn tiled_coverage(tris: &[[(i64, i64); 3]], samples: u32) -> Vec<u32> {
    let pattern = SamplePattern::new(samples);
    let vp = Viewport::new(SIZE, SIZE, &pattern);
    let setups: Vec<TriSetup> = tris
        .iter()
        .enumerate()
        .filter_map(|(i, t)| {
            let screen = t.map(|(x, y)| project(clip_of(x, y, 0.5), SIZE, SIZE));
            assert_eq!(screen[0].x as i64, t[0].0, "fixed-point positions survive projection");
            setup_triangle(&screen, &vp, 0, i as u32, NOT_CLIPPED)
        })
        .collect();
    let grid = TileGrid::new(SIZE, SIZE);
    let bins = bin_triangles(&setups, &grid);
    let n = pattern.len();
    let mut count = vec![0u32; (SIZE * SIZE) as usize * n];
    for t in 0..grid.count() {
        let [x0, y0, x1, y1] = grid.rect(t);
        let rect = TileRect { x0, y0, x1, y1, pitch: TILE };
        for &i in bins.tile(t) {
            let mut visit = |slot: usize, _z: f32| {
                let (local, s) = (slot / n, slot % n);
                let (lx, ly) = ((local as u32) % TILE, (local as u32) / TILE);
                count[(((y0 + ly) * SIZE + x0 + lx) as usize) * n + s] += 1;
            };
            match n {
                4 => cover_samples::<4>(&setups[i as usize], &rect, &pattern.offsets[..].try_into().unwrap(), &mut visit),
                16 => cover_samples::<16>(&setups[i as usize], &rect, &pattern.offsets[..].try_into().unwrap(), &mut visit),
                _ => cover_samples::<1>(&setups[i as usize], &rect, &pattern.offsets[..].try_into().unwrap(), &mut visit),
            }
        }
    }
    count
}

/// o(p, q, s) > 0 when s lies on the inner side of p → q for a triangle
/// that is clockwise on the y-down screen.
fn orient(p: (i64, i64), q: (i64, i64), s: (i64, i64)) -> i128 {
    (q.0 - p.0) as i128 * (s.1 - p.1) as i128 - (q.1 - p.1) as i128 * (s.0 - p.0) as i128
}

/// The reference: a sample is inside when it is strictly inside every edge,
/// or on an edge that is a top edge (horizontal, triangle below) or a left
/// edge (stepping +x from it enters the triangle).
fn reference_covers(t: [(i64, i64); 3], s: (i64, i64)) -> bool {
    let area = orient(t[0], t[1], t[2]);
    if area == 0 {
        return false;
    }
    let t = if area < 0 { [t[0], t[2], t[1]] } else { t };
    (0..3).all(|i| {
        let (p, q, r) = (t[i], t[(i + 1) % 3], t[(i + 2) % 3]);
        let o = orient(p, q, s);
        let top = p.1 == q.1 && r.1 > p.1;
        let left = orient(p, q, (p.0 + 1, p.1)) > 0;
        o > 0 || (o == 0 && (top || left))
    })
}

fn reference_coverage(tris: &[[(i64, i64); 3]], samples: u32) -> Vec<u32> {
    let pattern = SamplePattern::new(samples);
    let n = pattern.len();
    let mut count = vec![0u32; (SIZE * SIZE) as usize * n];
    for y in 0..SIZE as i64 {
        for x in 0..SIZE as i64 {
            for (s, &(ox, oy)) in pattern.offsets.iter().enumerate() {
                let p = (x * SUBPIXEL + ox as i64, y * SUBPIXEL + oy as i64);
                count[((y * SIZE as i64 + x) as usize) * n + s] = tris.iter().filter(|t| reference_covers(**t, p)).count() as u32;
            }
        }
    }
    count
}

fn random_triangles(rng: &mut Rng, count: usize, spread: i64) -> Vec<[(i64, i64); 3]> {
    let max = SIZE as i64 * SUBPIXEL;
    (0..count)
        .map(|_| {
            let (cx, cy) = (rng.range(-max / 8, max + max / 8), rng.range(-max / 8, max + max / 8));
            // Snap some coordinates to sample positions so ties are exercised.
            let mut v = || {
                let mut p = (cx + rng.range(-spread, spread), cy + rng.range(-spread, spread));
                if rng.next().is_multiple_of(3) {
                    p = (p.0 / SUBPIXEL * SUBPIXEL + SUBPIXEL / 2, p.1 / SUBPIXEL * SUBPIXEL + SUBPIXEL / 2);
                }
                p
            };
            [v(), v(), v()]
        })
        .collect()
}

#[test]
fn tiled_coverage_equals_brute_force_reference() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for &(samples, spread) in &[(1, 3000), (1, 40_000), (4, 2000), (16, 600)] {
        let tris = random_triangles(&mut rng, 60, spread);
        let tiled = tiled_coverage(&tris, samples);
        let reference = reference_coverage(&tris, samples);
        let differing = tiled.iter().zip(&reference).filter(|(a, b)| a != b).count();
        assert_eq!(differing, 0, "{samples} samples, spread {spread}: {differing} samples differ");
        assert!(reference.iter().any(|&c| c > 0), "the test triangles must cover something");
    }
}

/// A jittered grid of vertices over (and beyond) the whole screen,
/// triangulated with both diagonals and a many-triangle fan at one vertex.
fn shared_edge_mesh(rng: &mut Rng) -> Vec<[(i64, i64); 3]> {
    let cells = 9i64;
    let step = SIZE as i64 * SUBPIXEL / (cells - 2);
    let mut p = vec![vec![(0i64, 0i64); cells as usize + 1]; cells as usize + 1];
    for (j, row) in p.iter_mut().enumerate() {
        for (i, v) in row.iter_mut().enumerate() {
            let (x, y) = ((i as i64 - 1) * step, (j as i64 - 1) * step);
            let jitter = if i == 0 || j == 0 || i == cells as usize || j == cells as usize { 0 } else { step / 3 };
            *v = (x + rng.range(-jitter - 1, jitter + 1), y + rng.range(-jitter - 1, jitter + 1));
            if rng.next().is_multiple_of(4) {
                *v = (v.0 / SUBPIXEL * SUBPIXEL + SUBPIXEL / 2, v.1 / SUBPIXEL * SUBPIXEL + SUBPIXEL / 2);
            }
        }
    }
    let mut tris = Vec::new();
    for j in 0..cells as usize {
        for i in 0..cells as usize {
            let (a, b, c, d) = (p[j][i], p[j][i + 1], p[j + 1][i + 1], p[j + 1][i]);
            if (i + j) % 5 == 0 {
                // A fan of 4 triangles around a vertex placed exactly on a sample.
                let m = ((a.0 + c.0) / 2 / SUBPIXEL * SUBPIXEL + SUBPIXEL / 2, (a.1 + c.1) / 2 / SUBPIXEL * SUBPIXEL + SUBPIXEL / 2);
                let ring = [a, b, c, d];
                for k in 0..ring.len() {
                    tris.push([m, ring[k], ring[(k + 1) % ring.len()]]);
                }
            } else if (i + j) % 2 == 0 {
                tris.extend([[a, b, c], [a, c, d]]);
            } else {
                tris.extend([[a, b, d], [b, c, d]]);
            }
        }
    }
    tris
}

#[test]
fn shared_edges_cover_every_sample_exactly_once() {
    let mut rng = Rng(12345);
    for samples in [1, 4, 16] {
        for _ in 0..4 {
            let mesh = shared_edge_mesh(&mut rng);
            let coverage = tiled_coverage(&mesh, samples);
            let cracks = coverage.iter().filter(|&&c| c == 0).count();
            let doubles = coverage.iter().filter(|&&c| c > 1).count();
            assert_eq!((cracks, doubles), (0, 0), "{samples} samples: {cracks} uncovered, {doubles} covered twice");
        }
    }
}

/// Pixel centres on an edge: a top or left edge owns them, a bottom or
/// right edge does not.
#[test]
fn top_left_rule() {
    let s = SUBPIXEL;
    let c = |px: i64| px * s + s / 2;
    // A right triangle with a horizontal top edge through centres of row 10
    // and a vertical left edge through centres of column 10.
    let top_left = [(c(10), c(10)), (c(20), c(10)), (c(10), c(20))];
    let cov = tiled_coverage(&[top_left], 1);
    let at = |x: u32, y: u32| cov[(y * SIZE + x) as usize];
    assert_eq!(at(15, 10), 1, "top edge owns its centres");
    assert_eq!(at(10, 15), 1, "left edge owns its centres");
    // The mirrored triangle: its horizontal edge is a bottom edge, its vertical edge a right edge.
    let bottom_right = [(c(20), c(20)), (c(10), c(20)), (c(20), c(10))];
    let cov = tiled_coverage(&[bottom_right], 1);
    let at = |x: u32, y: u32| cov[(y * SIZE + x) as usize];
    assert_eq!(at(15, 20), 0, "bottom edge does not own its centres");
    assert_eq!(at(20, 15), 0, "right edge does not own its centres");
    assert_eq!(at(18, 18), 1, "the inside is covered");
}
