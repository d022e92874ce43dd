//! Frames as the page receives them: one binary WebSocket message, a
//! little-endian u32 length, that many bytes of JSON header, then the image
//! (JPEG while moving, lossless PNG for the still).

use chiaro::RgbImage;
use image::codecs::jpeg::JpegEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};
use serde_json::Value;

/// JPEG quality of the moving frames (1–100).
pub const JPEG_QUALITY: u8 = 80;

/// `image` as JPEG (`lossy`) or PNG bytes.
pub fn encode(image: &RgbImage, lossy: bool) -> Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    let (w, h) = (image.width, image.height);
    let result = if lossy {
        JpegEncoder::new_with_quality(&mut bytes, JPEG_QUALITY).write_image(&image.pixels, w, h, ExtendedColorType::Rgb8)
    } else {
        PngEncoder::new_with_quality(&mut bytes, CompressionType::Fast, FilterType::Sub).write_image(
            &image.pixels,
            w,
            h,
            ExtendedColorType::Rgb8,
        )
    };
    result.map_err(|e| format!("cannot encode the frame: {e}"))?;
    Ok(bytes)
}

/// The binary message of a frame: header length, JSON `header`, image bytes.
pub fn frame_message(header: &Value, image: &[u8]) -> Vec<u8> {
    let head = header.to_string();
    let mut out = Vec::with_capacity(4 + head.len() + image.len());
    out.extend_from_slice(&(head.len() as u32).to_le_bytes());
    out.extend_from_slice(head.as_bytes());
    out.extend_from_slice(image);
    out
}

/// The header and image of a frame `message` (for clients in Rust: tests, benchmarks).
pub fn split_frame(message: &[u8]) -> Option<(Value, &[u8])> {
    let len = u32::from_le_bytes(message.get(..4)?.try_into().ok()?) as usize;
    let head = message.get(4..4 + len)?;
    Some((serde_json::from_slice(head).ok()?, &message[4 + len..]))
}

/// `left`'s left half beside `right`'s right half (same size), a one-pixel
/// white line between them: the compare view.
pub fn split_view(left: &RgbImage, right: &RgbImage) -> RgbImage {
    let (w, h) = (left.width as usize, left.height as usize);
    let mut pixels = left.pixels.clone();
    for y in 0..h {
        let row = y * w * 3;
        let middle = w / 2;
        pixels[row + middle * 3..row + w * 3].copy_from_slice(&right.pixels[row + middle * 3..row + w * 3]);
        pixels[row + middle * 3..row + middle * 3 + 3].fill(255);
    }
    RgbImage { width: left.width, height: left.height, pixels }
}
