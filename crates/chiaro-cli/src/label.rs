//! Text labels drawn into an RGB image with real glyph outlines, anti-aliased
//! by coverage: DejaVu Sans (assets/DejaVuSans.ttf, licence beside it),
//! embedded in the binary, so sheets look the same on every machine.

use ab_glyph::{point, Font as _, FontRef, PxScale, ScaleFont};
use chiaro::RgbImage;

static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The label font at one size.
pub struct Font {
    font: FontRef<'static>,
    scale: PxScale,
}

impl Font {
    /// DejaVu Sans at `px` pixels per em.
    pub fn dejavu_sans(px: f32) -> chiaro::Result<Font> {
        let font = FontRef::try_from_slice(DEJAVU_SANS)
            .map_err(|e| chiaro::Error::invalid(format!("the built-in label font cannot be read: {e}")))?;
        Ok(Font { font, scale: PxScale::from(px) })
    }

    /// Height from the baseline up to the top of capitals and ascenders.
    pub fn ascent(&self) -> f32 {
        self.font.as_scaled(self.scale).ascent()
    }

    /// Depth below the baseline (positive).
    pub fn descent(&self) -> f32 {
        -self.font.as_scaled(self.scale).descent()
    }

    /// The advance width of `text`, kerning included, in pixels.
    pub fn width(&self, text: &str) -> f32 {
        let scaled = self.font.as_scaled(self.scale);
        let mut width = 0.0;
        let mut previous = None;
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = previous {
                width += scaled.kern(p, id);
            }
            width += scaled.h_advance(id);
            previous = Some(id);
        }
        width
    }

    /// `text`, or as much of it as fits in `max_width` followed by "…".
    pub fn fit(&self, text: &str, max_width: f32) -> String {
        if self.width(text) <= max_width {
            return text.to_string();
        }
        let mut chars: Vec<char> = text.chars().collect();
        while !chars.is_empty() {
            chars.pop();
            let shorter: String = chars.iter().chain(['…'].iter()).collect();
            if self.width(&shorter) <= max_width {
                return shorter;
            }
        }
        String::new()
    }

    /// Draws `text` with its baseline starting at (`x`, `baseline`), blending
    /// `ink` over the image by each pixel's coverage; what falls outside the
    /// image is clipped.
    pub fn draw(&self, image: &mut RgbImage, text: &str, x: f32, baseline: f32, ink: [u8; 3]) {
        let scaled = self.font.as_scaled(self.scale);
        let mut pen = x;
        let mut previous = None;
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = previous {
                pen += scaled.kern(p, id);
            }
            let glyph = id.with_scale_and_position(self.scale, point(pen, baseline));
            if let Some(outline) = self.font.outline_glyph(glyph) {
                let bounds = outline.px_bounds();
                outline.draw(|gx, gy, coverage| {
                    let px = bounds.min.x as i64 + gx as i64;
                    let py = bounds.min.y as i64 + gy as i64;
                    blend(image, px, py, ink, coverage);
                });
            }
            pen += scaled.h_advance(id);
            previous = Some(id);
        }
    }
}

/// Lays `ink` over pixel (x, y) with weight `coverage` in 0..=1.
fn blend(image: &mut RgbImage, x: i64, y: i64, ink: [u8; 3], coverage: f32) {
    if x < 0 || y < 0 || x >= image.width as i64 || y >= image.height as i64 {
        return;
    }
    let i = (y as usize * image.width as usize + x as usize) * 3;
    let a = coverage.clamp(0.0, 1.0);
    for (channel, ink) in image.pixels[i..i + 3].iter_mut().zip(ink) {
        *channel = (*channel as f32 * (1.0 - a) + ink as f32 * a).round() as u8;
    }
}
