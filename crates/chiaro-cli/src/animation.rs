//! Turntable files: consumes frames of one size; produces an animated GIF
//! (`.gif`: a palette of up to 256 colours per frame by Wu's quantiser,
//! looping forever, delays in whole hundredths of a second), an animated PNG (`.apng`:
//! lossless, looping forever, delay 1/fps s) or a PNG sequence (a name with
//! `%d` or `%0Nd`, e.g. `frames/spin_%03d.png`, numbered from 0). Every file
//! is written to a temporary file and renamed when the last frame is in; a
//! sequence is renamed into place only when all its frames are written.

use crate::output::{has_extension, pending_png, write_png_into};
use crate::quantise::quantise;
use chiaro::output::PendingFile;
use chiaro::RgbImage;
use chiaro::{Error, Result};
use std::borrow::Cow;
use std::collections::VecDeque;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// What the name of the output asks for.
#[derive(Debug, PartialEq)]
pub enum Kind {
    Gif,
    Apng,
    /// The name split around its `%0Nd`: before, digits N, after.
    Sequence {
        before: String,
        digits: usize,
        after: String,
    },
}

impl Kind {
    pub fn of(path: &Path) -> Result<Kind> {
        let name = path.to_string_lossy();
        if let Some(at) = name.find('%') {
            return sequence(path, &name, at);
        }
        if has_extension(path, "gif") {
            Ok(Kind::Gif)
        } else if has_extension(path, "apng") {
            Ok(Kind::Apng)
        } else {
            let why = "cannot write a turntable here: name a .gif, an .apng, or a PNG sequence \
                       such as frames/spin_%03d.png";
            Err(Error::file(path, why))
        }
    }
}

/// `…%0Nd….png` (or `%d`): one counter, in a name ending in .png.
fn sequence(path: &Path, name: &str, at: usize) -> Result<Kind> {
    let rest = &name[at + 1..];
    let digits_text: String = rest.chars().take_while(char::is_ascii_digit).collect();
    let after = rest[digits_text.len()..].strip_prefix('d');
    let bad = |why: &str| Error::file(path, format!("cannot write a PNG sequence: {why}"));
    let Some(after) = after else {
        return Err(bad("the frame number is written %d or %03d"));
    };
    if after.contains('%') {
        return Err(bad("the name holds more than one %"));
    }
    if !after.to_ascii_lowercase().ends_with(".png") {
        return Err(bad("the name must end in .png"));
    }
    let digits = digits_text.parse::<usize>().unwrap_or(0).min(9);
    Ok(Kind::Sequence { before: name[..at].to_string(), digits, after: after.to_string() })
}

/// Frames on their way into the output file(s).
pub enum Frames {
    Gif {
        file: PendingFile,
        encoder: gif::Encoder<BufWriter<File>>,
        delay_cs: u16,
    },
    Apng {
        file: PendingFile,
        writer: png::Writer<BufWriter<File>>,
    },
    /// Each frame's file, written (`written`) or still to come (`to_come`).
    Sequence {
        written: Vec<PendingFile>,
        to_come: VecDeque<PendingFile>,
    },
}

impl Frames {
    /// Starts `count` frames of `width` × `height` at `fps` into `path`.
    pub fn create(path: &Path, width: u32, height: u32, count: u32, fps: u32) -> Result<Frames> {
        match Kind::of(path)? {
            Kind::Gif => start_gif(path, width, height, fps),
            Kind::Apng => start_apng(path, width, height, count, fps),
            Kind::Sequence { before, digits, after } => {
                // Every frame's file is started now: a missing folder fails before any rendering.
                let to_come = (0..count).map(|k| pending_png(Path::new(&format!("{before}{k:0digits$}{after}")))).collect::<Result<_>>()?;
                Ok(Frames::Sequence { written: Vec::new(), to_come })
            }
        }
    }

    /// Appends the next frame.
    pub fn add(&mut self, frame: &RgbImage) -> Result<()> {
        match self {
            Frames::Gif { file, encoder, delay_cs } => {
                let (palette, indices) = quantise(&frame.pixels, 256);
                let f = gif::Frame {
                    // The size was checked to fit in u16 by `start_gif`.
                    width: frame.width as u16,
                    height: frame.height as u16,
                    buffer: Cow::Owned(indices),
                    palette: Some(palette),
                    delay: *delay_cs,
                    ..gif::Frame::default()
                };
                encoder.write_frame(&f).map_err(|e| Error::file(file.path(), format!("cannot encode GIF: {e}")))
            }
            Frames::Apng { file, writer } => {
                writer.write_image_data(&frame.pixels).map_err(|e| Error::file(file.path(), format!("cannot encode APNG: {e}")))
            }
            Frames::Sequence { written, to_come } => {
                let file = to_come.pop_front().ok_or_else(|| Error::invalid("more frames than the sequence was started with"))?;
                write_png_into(&file, frame)?;
                written.push(file);
                Ok(())
            }
        }
    }

    /// Finishes the file(s) and renames them into place.
    pub fn finish(self) -> Result<()> {
        match self {
            Frames::Gif { file, encoder, .. } => {
                let out = encoder.into_inner().map_err(|e| Error::file(file.path(), format!("cannot encode GIF: {e}")))?;
                flush(out, &file)?;
                file.commit()
            }
            Frames::Apng { file, writer } => {
                writer.finish().map_err(|e| Error::file(file.path(), format!("cannot encode APNG: {e}")))?;
                file.commit()
            }
            Frames::Sequence { written, to_come } => {
                if !to_come.is_empty() {
                    return Err(Error::invalid(format!("the sequence is missing {} frames", to_come.len())));
                }
                written.into_iter().try_for_each(PendingFile::commit)
            }
        }
    }
}

fn start_gif(path: &Path, width: u32, height: u32, fps: u32) -> Result<Frames> {
    let (Ok(w), Ok(h)) = (u16::try_from(width), u16::try_from(height)) else {
        return Err(Error::file(path, format!("a GIF is at most 65535 px a side, not {width}×{height}")));
    };
    let file = PendingFile::create(path)?;
    let gif_error = |e: gif::EncodingError| Error::file(path, format!("cannot encode GIF: {e}"));
    let mut encoder = gif::Encoder::new(file.writer()?, w, h, &[]).map_err(gif_error)?;
    encoder.set_repeat(gif::Repeat::Infinite).map_err(gif_error)?;
    Ok(Frames::Gif { file, encoder, delay_cs: gif_delay_cs(fps) })
}

/// A GIF's frame delay: 1/fps s in whole hundredths, at least one.
pub fn gif_delay_cs(fps: u32) -> u16 {
    (100.0 / fps.max(1) as f64).round().max(1.0) as u16
}

fn start_apng(path: &Path, width: u32, height: u32, count: u32, fps: u32) -> Result<Frames> {
    let file = PendingFile::create(path)?;
    let png_error = |e: png::EncodingError| Error::file(path, format!("cannot encode APNG: {e}"));
    let mut encoder = png::Encoder::new(file.writer()?, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Balanced);
    // 0 plays: loop forever.
    encoder.set_animated(count, 0).map_err(png_error)?;
    encoder.set_frame_delay(1, u16::try_from(fps).unwrap_or(u16::MAX)).map_err(png_error)?;
    let writer = encoder.write_header().map_err(png_error)?;
    Ok(Frames::Apng { file, writer })
}

fn flush(mut out: BufWriter<File>, file: &PendingFile) -> Result<()> {
    out.flush().map_err(|e| Error::file(file.path(), format!("cannot write: {e}")))
}
