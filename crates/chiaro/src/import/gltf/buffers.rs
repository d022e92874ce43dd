//! Where glTF bytes come from: the GLB container's chunks, `data:` URIs and
//! files named by relative (percent-encoded) URIs next to the .gltf file.

use super::Doc;
use crate::files::{inside_folder, open_regular, Limit};
use crate::geometry::TextureSource;
use crate::import::MAX_FILE_BYTES;
use ::gltf::json;
use base64::engine::{general_purpose::GeneralPurposeConfig, DecodePaddingMode, GeneralPurpose};
use base64::Engine;
use std::borrow::Cow;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The GLB chunk types (little-endian "JSON" and "BIN\0").
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

/// Base64 as files write it: padding optional, stray trailing bits allowed.
const BASE64: GeneralPurpose = GeneralPurpose::new(
    &base64::alphabet::STANDARD,
    GeneralPurposeConfig::new().with_decode_padding_mode(DecodePaddingMode::Indifferent).with_decode_allow_trailing_bits(true),
);

/// The JSON and BIN chunks of a GLB file: a 12-byte header ("glTF", version
/// 2, total length), then chunks of (length, type, data); unknown chunk
/// types are skipped, as the specification asks.
pub(super) fn split_glb(bytes: &[u8]) -> Result<(&[u8], Option<&[u8]>), String> {
    let word = |at: usize| bytes.get(at..at + 4).and_then(|b| b.try_into().ok()).map(u32::from_le_bytes);
    let (Some(version), Some(length)) = (word(4), word(8)) else {
        return Err("truncated GLB header".into());
    };
    if version != 2 {
        return Err(format!("GLB version {version} is not supported (only 2)"));
    }
    let length = length as usize;
    if length > bytes.len() {
        return Err(format!("truncated: the GLB header says {length} bytes, the file has {}", bytes.len()));
    }
    let (mut json, mut bin, mut at) = (None, None, 12);
    while at + 8 <= length {
        let (Some(chunk_length), Some(kind)) = (word(at), word(at + 4)) else { break };
        let start = at + 8;
        let data = start
            .checked_add(chunk_length as usize)
            .filter(|&end| end <= length)
            .and_then(|end| bytes.get(start..end))
            .ok_or_else(|| format!("truncated: the GLB chunk at byte {at} runs past the end"))?;
        match kind {
            CHUNK_JSON if json.is_none() => json = Some(data),
            CHUNK_BIN if bin.is_none() && json.is_some() => bin = Some(data),
            _ => {}
        }
        at = start + data.len();
    }
    Ok((json.ok_or("the GLB file has no JSON chunk")?, bin))
}

/// The bytes of every buffer, each at least its `byteLength`: the GLB BIN
/// chunk for a buffer without uri, else its data URI or the first
/// `byteLength` bytes of its file. All buffers together are at most
/// `MAX_FILE_BYTES`.
pub(super) fn load_buffers<'a>(path: &Path, root: &json::Root, bin: Option<&'a [u8]>) -> Result<Vec<Cow<'a, [u8]>>, String> {
    let mut total: u64 = 0;
    let mut out = Vec::with_capacity(root.buffers.len());
    for (i, buffer) in root.buffers.iter().enumerate() {
        let wanted = buffer.byte_length.0;
        if wanted > MAX_FILE_BYTES.saturating_sub(total) {
            return Err(format!("buffer {i}'s byteLength {wanted} takes the buffers over {MAX_FILE_BYTES} bytes (MAX_FILE_BYTES)"));
        }
        let bytes: Cow<[u8]> = match (&buffer.uri, bin) {
            (Some(uri), _) => Cow::Owned(uri_bytes(path, uri, wanted)?),
            (None, Some(bin)) => Cow::Borrowed(bin),
            (None, None) => return Err(format!("buffer {i} has no uri and there is no GLB BIN chunk")),
        };
        if (bytes.len() as u64) < wanted {
            return Err(format!("buffer {i} has {} bytes, fewer than its byteLength {wanted}", bytes.len()));
        }
        total += bytes.len() as u64;
        out.push(bytes);
    }
    Ok(out)
}

/// The bytes a buffer URI names: a data URI, or the first `wanted` bytes of
/// a regular file inside the model's folder (fewer if the file is shorter).
fn uri_bytes(path: &Path, uri: &str, wanted: u64) -> Result<Vec<u8>, String> {
    if let Some(data) = data_uri(uri) {
        return data;
    }
    let file = uri_path(path, uri)?;
    let limit = Limit { bytes: MAX_FILE_BYTES, name: "MAX_FILE_BYTES" };
    let (handle, len) = open_regular(&file, limit).map_err(|why| format!("buffer file {}: {why}", file.display()))?;
    let mut bytes = Vec::with_capacity(len.min(wanted) as usize);
    handle.take(wanted).read_to_end(&mut bytes).map_err(|e| format!("buffer file {}: {e}", file.display()))?;
    Ok(bytes)
}

/// The bytes of a `data:[<media type>][;base64],<data>` URI; None for other URIs.
fn data_uri(uri: &str) -> Option<Result<Vec<u8>, String>> {
    let rest = uri.strip_prefix("data:")?;
    let Some((header, data)) = rest.split_once(',') else {
        return Some(Err("a data URI without ','".into()));
    };
    Some(if header.ends_with(";base64") {
        BASE64.decode(data.trim()).map_err(|e| format!("bad base64 in a data URI: {e}"))
    } else {
        Ok(percent_encoding::percent_decode_str(data).collect())
    })
}

/// The file a relative URI names, percent-decoded, inside the folder of the
/// .gltf file (`files::inside_folder`: no absolute paths, no `..`).
fn uri_path(path: &Path, uri: &str) -> Result<PathBuf, String> {
    if uri.contains("://") {
        return Err(format!("URI {:?}: only relative files and data URIs are read", crate::error::one_line(uri)));
    }
    let name = percent_encoding::percent_decode_str(uri).decode_utf8_lossy();
    inside_folder(path.parent().unwrap_or(Path::new("")), &name).map_err(|why| format!("URI {why}"))
}

/// The bytes of buffer view `index`, checked against its buffer.
pub(super) fn view_bytes<'d>(doc: &'d Doc, index: json::Index<json::buffer::View>) -> Result<&'d [u8], String> {
    let i = index.value();
    let view = doc.root.get(index).ok_or_else(|| format!("buffer view {i} does not exist"))?;
    let buffer =
        doc.buffers.get(view.buffer.value()).ok_or_else(|| format!("buffer view {i}: buffer {} does not exist", view.buffer.value()))?;
    let start = view.byte_offset.map_or(0, |o| o.0);
    let length = view.byte_length.0;
    let range = start.checked_add(length).and_then(|end| Some((usize::try_from(start).ok()?, usize::try_from(end).ok()?)));
    range.and_then(|(s, e)| buffer.get(s..e)).ok_or_else(|| {
        let (b, len) = (view.buffer.value(), buffer.len());
        format!("buffer view {i} ({length} bytes at {start}) does not fit in buffer {b} ({len} bytes)")
    })
}

/// Where the encoded bytes of image `index` are: its data URI or buffer view
/// (embedded), or a file next to the .gltf, which must exist.
pub(super) fn image_source(doc: &Doc, index: json::Index<json::Image>) -> Result<TextureSource, String> {
    let i = index.value();
    let image = doc.root.get(index).ok_or_else(|| format!("image {i} does not exist"))?;
    let embedded = |bytes: &[u8]| TextureSource::Embedded { name: format!("{}: image {i}", doc.path.display()), bytes: Arc::from(bytes) };
    match (&image.uri, image.buffer_view) {
        (Some(uri), _) => match data_uri(uri) {
            Some(bytes) => Ok(embedded(&bytes.map_err(|why| format!("image {i}: {why}"))?)),
            None => {
                let file = uri_path(doc.path, uri).map_err(|why| format!("image {i}: {why}"))?;
                if file.is_file() {
                    Ok(TextureSource::File(file))
                } else {
                    Err(format!("image {i}: file {} not found", file.display()))
                }
            }
        },
        (None, Some(view)) => Ok(embedded(view_bytes(doc, view).map_err(|why| format!("image {i}: {why}"))?)),
        (None, None) => Err(format!("image {i} has neither a uri nor a bufferView")),
    }
}
