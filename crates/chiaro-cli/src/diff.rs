//! `chiaro diff A.png B.png`: consumes two images of one size (read as 8-bit
//! RGB; alpha is ignored); produces their statistics (mean and largest
//! absolute difference per channel in 8-bit levels, PSNR, differing pixels)
//! and, with `-o`, a difference image in which every difference shows:
//!
//! - a pixel that is the same in both: A's brightness at a quarter, in grey;
//! - a pixel whose largest channel difference is d ≥ 1: a false colour,
//!   interpolated in log2(d) through blue (d = 1), cyan (4), yellow (16),
//!   red (64) and white (255).

use crate::output::{finish_png, pending_png};
use crate::stop::{self, Stop};
use chiaro::Error;
use chiaro::RgbImage;
use std::path::Path;

/// What `compare` finds.
#[derive(Debug, PartialEq)]
pub struct Stats {
    pub pixels: u64,
    /// Mean |A − B| per channel, in levels.
    pub mean_rgb: [f64; 3],
    /// Largest |A − B| per channel, in levels.
    pub max_rgb: [u8; 3],
    /// Mean squared difference over all channels.
    pub mse: f64,
    /// Pixels where any channel differs.
    pub differing: u64,
}

impl Stats {
    /// Mean |A − B| over all channels.
    pub fn mean(&self) -> f64 {
        self.mean_rgb.iter().sum::<f64>() / 3.0
    }

    pub fn max(&self) -> u8 {
        self.max_rgb.into_iter().max().unwrap_or(0)
    }

    /// 10·log10(255² / MSE) in dB; None for identical images (infinite).
    pub fn psnr_db(&self) -> Option<f64> {
        (self.mse > 0.0).then(|| 10.0 * (255.0f64 * 255.0 / self.mse).log10())
    }
}

/// The statistics of two images of one size.
pub fn compare(a: &RgbImage, b: &RgbImage) -> Stats {
    let (mut sum, mut max, mut squares, mut differing) = ([0u64; 3], [0u8; 3], 0u64, 0u64);
    for (p, q) in a.pixels.chunks_exact(3).zip(b.pixels.chunks_exact(3)) {
        let mut differs = false;
        for c in 0..3 {
            let d = p[c].abs_diff(q[c]);
            sum[c] += d as u64;
            max[c] = max[c].max(d);
            squares += d as u64 * d as u64;
            differs |= d > 0;
        }
        differing += differs as u64;
    }
    let pixels = a.width as u64 * a.height as u64;
    let n = pixels.max(1) as f64;
    Stats { pixels, mean_rgb: sum.map(|s| s as f64 / n), max_rgb: max, mse: squares as f64 / (3.0 * n), differing }
}

/// The difference image described at the top of this file.
pub fn difference_image(a: &RgbImage, b: &RgbImage) -> RgbImage {
    let pixels = a
        .pixels
        .chunks_exact(3)
        .zip(b.pixels.chunks_exact(3))
        .flat_map(|(p, q)| {
            let d = (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0);
            if d == 0 {
                ghost(p)
            } else {
                false_colour(d)
            }
        })
        .collect();
    RgbImage { width: a.width, height: a.height, pixels }
}

/// A pixel that does not differ: its brightness (Rec. 601 luma) at a quarter.
fn ghost(p: &[u8]) -> [u8; 3] {
    let luma = (299 * p[0] as u32 + 587 * p[1] as u32 + 114 * p[2] as u32) / 1000;
    [(luma / 4) as u8; 3]
}

/// An error when `output` is one of the `inputs` (the same file, by any
/// name): an input is never written over.
fn refuse_overwriting(output: &Path, inputs: &[&Path]) -> Result<(), Error> {
    let Ok(out) = output.canonicalize() else {
        return Ok(()); // It does not exist yet, so it is no input.
    };
    match inputs.iter().find(|i| i.canonicalize().is_ok_and(|i| i == out)) {
        Some(input) => Err(Error::file(
            output,
            format!("is the input {}: the difference image would write over it; choose another -o", input.display()),
        )),
        None => Ok(()),
    }
}

/// The colour ramp for a difference of `d` ≥ 1 levels, in log2(d).
fn false_colour(d: u8) -> [u8; 3] {
    const STOPS: [(f32, [f32; 3]); 5] = [
        (0.0, [0.0, 64.0, 255.0]),      // d = 1: blue
        (2.0, [0.0, 224.0, 255.0]),     // d = 4: cyan
        (4.0, [255.0, 224.0, 0.0]),     // d = 16: yellow
        (6.0, [255.0, 32.0, 0.0]),      // d = 64: red
        (7.994, [255.0, 255.0, 255.0]), // d = 255: white
    ];
    let t = (d.max(1) as f32).log2();
    let i = STOPS.iter().rposition(|(at, _)| *at <= t).unwrap_or(0).min(STOPS.len() - 2);
    let ((t0, c0), (t1, c1)) = (STOPS[i], STOPS[i + 1]);
    let f = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
    [0, 1, 2].map(|c| (c0[c] + (c1[c] - c0[c]) * f).round() as u8)
}

fn read(path: &Path) -> chiaro::Result<RgbImage> {
    let image = image::open(path).map_err(|e| Error::file(path, format!("cannot read the image: {e}")))?.to_rgb8();
    Ok(RgbImage { width: image.width(), height: image.height(), pixels: image.into_raw() })
}

/// How `diff` reports and when it fails.
pub struct DiffOptions<'a> {
    pub output: Option<&'a Path>,
    /// Fail (exit status 1) when the largest difference exceeds this many levels.
    pub fail_above: Option<u8>,
    pub json: bool,
}

/// Compares the images at `a` and `b`, prints the statistics, writes the
/// difference image if asked.
pub fn diff(a_path: &Path, b_path: &Path, options: &DiffOptions) -> Result<(), Stop> {
    if let Some(out) = options.output {
        refuse_overwriting(out, &[a_path, b_path])?;
    }
    let file = options.output.map(pending_png).transpose()?;
    let (a, b) = (read(a_path)?, read(b_path)?);
    if (a.width, a.height) != (b.width, b.height) {
        let why = format!(
            "{} is {}×{} px but {} is {}×{} px: only images of one size can be compared",
            a_path.display(),
            a.width,
            a.height,
            b_path.display(),
            b.width,
            b.height
        );
        return Err(Error::invalid(why).into());
    }
    let stats = compare(&a, &b);
    if let Some(file) = file {
        finish_png(file, &difference_image(&a, &b))?;
    }
    if options.json {
        stop::say(format_args!("{}\n", json_report(&stats)))?;
    } else {
        stop::say(format_args!("{}", text_report(&stats, a_path, b_path, a.width, a.height)))?;
    }
    match options.fail_above {
        Some(limit) if stats.max() > limit => Err(Error::invalid(format!(
            "{} and {} differ by up to {} levels, more than --fail-above {limit}",
            a_path.display(),
            b_path.display(),
            stats.max()
        ))
        .into()),
        _ => Ok(()),
    }
}

fn text_report(s: &Stats, a: &Path, b: &Path, width: u32, height: u32) -> String {
    let [mr, mg, mb] = s.mean_rgb;
    let [xr, xg, xb] = s.max_rgb;
    let psnr = s.psnr_db().map_or("∞ (identical)".to_string(), |p| format!("{p:.2} dB"));
    let share = 100.0 * s.differing as f64 / s.pixels.max(1) as f64;
    format!(
        "{} vs {}: {width}×{height} px\n\
         mean difference: {:.4} levels (R {mr:.4}, G {mg:.4}, B {mb:.4})\n\
         max difference: {} levels (R {xr}, G {xg}, B {xb})\n\
         PSNR: {psnr}\n\
         differing pixels: {} of {} ({share:.2}%)\n",
        a.display(),
        b.display(),
        s.mean(),
        s.max(),
        s.differing,
        s.pixels
    )
}

fn json_report(s: &Stats) -> serde_json::Value {
    serde_json::json!({
        "pixels": s.pixels,
        "mean": s.mean(),
        "mean_rgb": s.mean_rgb,
        "max": s.max(),
        "max_rgb": s.max_rgb,
        "psnr_db": s.psnr_db(),
        "identical": s.mse == 0.0,
        "differing_pixels": s.differing,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ramp_passes_through_its_stops() {
        assert_eq!(false_colour(1), [0, 64, 255]);
        assert_eq!(false_colour(4), [0, 224, 255]);
        assert_eq!(false_colour(16), [255, 224, 0]);
        assert_eq!(false_colour(64), [255, 32, 0]);
        assert_eq!(false_colour(255), [255, 255, 255]);
        assert_eq!(ghost(&[200, 200, 200]), [50, 50, 50]);
    }
}
