//! glTF accessors: typed, strided and optionally sparse views of buffer
//! bytes, decoded with every offset and length checked. Any component type
//! is read (as KHR_mesh_quantization allows); bytes are little-endian.

use super::buffers::view_bytes;
use super::Doc;
use crate::import::MAX_VERTICES;
use ::gltf::json::accessor::{sparse::Sparse, Accessor, ComponentType, Type};
use ::gltf::json::validation::Checked;
use ::gltf::json::{self, Index};

/// How one element of an accessor is stored.
#[derive(Clone, Copy)]
struct Layout {
    component: ComponentType,
    components: usize,
    normalized: bool,
}

impl Layout {
    fn size(self) -> usize {
        self.component.size() * self.components
    }
}

/// Accessor `index` as vectors of `N` floats.
pub(super) fn read_vectors<const N: usize>(doc: &Doc, index: Index<Accessor>) -> Result<Vec<[f32; N]>, String> {
    read(doc, index, to_float)
}

/// Accessor `index` as vertex indices: unsigned integer scalars.
pub(super) fn read_indices(doc: &Doc, index: Index<Accessor>) -> Result<Vec<u32>, String> {
    let layout = layout(get(doc, index)?).map_err(|why| format!("accessor {}: {why}", index.value()))?;
    if !matches!(layout.component, ComponentType::U8 | ComponentType::U16 | ComponentType::U32) {
        return Err(format!("accessor {}: indices must be unsigned integers", index.value()));
    }
    let indices: Vec<[u32; 1]> = read(doc, index, |_, x| x as u32)?;
    Ok(indices.into_iter().map(|[i]| i).collect())
}

fn get<'d>(doc: &'d Doc, index: Index<Accessor>) -> Result<&'d Accessor, String> {
    doc.root.get(index).ok_or_else(|| format!("accessor {} does not exist", index.value()))
}

fn checked_count(count: u64) -> Result<usize, String> {
    usize::try_from(count)
        .ok()
        .filter(|&n| n <= MAX_VERTICES)
        .ok_or_else(|| format!("count {count} is over the limit of {MAX_VERTICES} (MAX_VERTICES)"))
}

fn layout(accessor: &Accessor) -> Result<Layout, String> {
    let Checked::Valid(component) = accessor.component_type else {
        return Err("unknown componentType".into());
    };
    let components = match accessor.type_ {
        Checked::Valid(Type::Scalar) => 1,
        Checked::Valid(Type::Vec2) => 2,
        Checked::Valid(Type::Vec3) => 3,
        Checked::Valid(Type::Vec4) => 4,
        Checked::Valid(_) => return Err("a matrix type where a vector is expected".into()),
        Checked::Invalid => return Err("unknown type".into()),
    };
    Ok(Layout { component: component.0, components, normalized: accessor.normalized })
}

/// Decodes accessor `index` as elements of `N` components, each made a `T`
/// by `convert`; elements without a buffer view are zero, then sparse
/// values replace the elements they name.
fn read<const N: usize, T: Copy + Default>(
    doc: &Doc,
    index: Index<Accessor>,
    convert: fn(Layout, f64) -> T,
) -> Result<Vec<[T; N]>, String> {
    let accessor = get(doc, index)?;
    let at = |why: String| format!("accessor {}: {why}", index.value());
    let layout = layout(accessor).map_err(at)?;
    if layout.components != N {
        return Err(at(format!("{} components per element, {N} expected", layout.components)));
    }
    let count = checked_count(accessor.count.0).map_err(at)?;
    let offset = accessor.byte_offset.map_or(0, |o| o.0);
    // The stored elements are checked before `count` of them are allocated.
    let stored = match accessor.buffer_view {
        Some(view) => Some(elements(doc, view, offset, count, layout.size(), true).map_err(at)?),
        None => None,
    };
    let mut out = vec![[T::default(); N]; count];
    for (slot, bytes) in out.iter_mut().zip(stored.into_iter().flatten()) {
        *slot = decode(layout, bytes, convert);
    }
    if let Some(sparse) = &accessor.sparse {
        apply_sparse(doc, sparse, layout, &mut out, convert).map_err(at)?;
    }
    Ok(out)
}

/// Writes the values of a sparse accessor over the elements its indices name.
fn apply_sparse<const N: usize, T: Copy + Default>(
    doc: &Doc,
    sparse: &Sparse,
    layout: Layout,
    out: &mut [[T; N]],
    convert: fn(Layout, f64) -> T,
) -> Result<(), String> {
    let count = checked_count(sparse.count.0).map_err(|why| format!("sparse {why}"))?;
    let Checked::Valid(index_type) = sparse.indices.component_type else {
        return Err("unknown sparse index componentType".into());
    };
    let index_type = index_type.0;
    let (indices, values) = (&sparse.indices, &sparse.values);
    let indices = elements(doc, indices.buffer_view, indices.byte_offset.0, count, index_type.size(), false)?;
    let values = elements(doc, values.buffer_view, values.byte_offset.0, count, layout.size(), false)?;
    let len = out.len();
    for (index, value) in indices.zip(values) {
        let i = component(index_type, index) as usize;
        let slot = out.get_mut(i).ok_or_else(|| format!("sparse index {i} is out of range ({len} elements)"))?;
        *slot = decode(layout, value, convert);
    }
    Ok(())
}

/// The `count` elements of `size` bytes from `offset` in buffer view `view`,
/// each `byteStride` apart when `strided` and the view has one, else packed.
fn elements<'d>(
    doc: &'d Doc,
    view: Index<json::buffer::View>,
    offset: u64,
    count: usize,
    size: usize,
    strided: bool,
) -> Result<impl Iterator<Item = &'d [u8]>, String> {
    let bytes = view_bytes(doc, view)?;
    let view_stride = doc.root.get(view).and_then(|v| v.byte_stride).map(|s| s.0);
    let stride = view_stride.filter(|_| strided).unwrap_or(size);
    if stride < size {
        return Err(format!("buffer view {}: byteStride {stride} is less than the element size {size}", view.value()));
    }
    // The last element ends at offset + stride·(count − 1) + size.
    let end = match count {
        0 => Some(offset),
        n => (n as u64 - 1).checked_mul(stride as u64).and_then(|x| x.checked_add(offset)?.checked_add(size as u64)),
    };
    let range = end.and_then(|end| Some(usize::try_from(offset).ok()?..usize::try_from(end).ok()?));
    let data = range.and_then(|r| bytes.get(r)).ok_or_else(|| {
        let (v, len) = (view.value(), bytes.len());
        format!("{count} elements of {size} bytes at {offset} overrun buffer view {v} ({len} bytes)")
    })?;
    Ok(data.chunks(stride).map(move |chunk| chunk.get(..size).unwrap_or(chunk)))
}

/// One element: its components, each decoded and converted.
fn decode<const N: usize, T: Copy + Default>(layout: Layout, bytes: &[u8], convert: fn(Layout, f64) -> T) -> [T; N] {
    let mut out = [T::default(); N];
    for (slot, c) in out.iter_mut().zip(bytes.chunks_exact(layout.component.size())) {
        *slot = convert(layout, component(layout.component, c));
    }
    out
}

/// One little-endian component as a number (exact for every integer type).
fn component(ty: ComponentType, bytes: &[u8]) -> f64 {
    match (ty, bytes) {
        (ComponentType::I8, &[a]) => f64::from(a as i8),
        (ComponentType::U8, &[a]) => f64::from(a),
        (ComponentType::I16, &[a, b]) => f64::from(i16::from_le_bytes([a, b])),
        (ComponentType::U16, &[a, b]) => f64::from(u16::from_le_bytes([a, b])),
        (ComponentType::U32, &[a, b, c, d]) => f64::from(u32::from_le_bytes([a, b, c, d])),
        (ComponentType::F32, &[a, b, c, d]) => f64::from(f32::from_le_bytes([a, b, c, d])),
        _ => 0.0, // not reached: `decode` passes chunks of the component's size
    }
}

/// A float component; a normalized integer c becomes max(c / c_max, −1),
/// c_max the largest value of its type.
fn to_float(layout: Layout, x: f64) -> f32 {
    if !layout.normalized {
        return x as f32;
    }
    let max = match layout.component {
        ComponentType::I8 => 127.0,
        ComponentType::U8 => 255.0,
        ComponentType::I16 => 32767.0,
        ComponentType::U16 => 65535.0,
        ComponentType::U32 => 4294967295.0,
        ComponentType::F32 => 1.0,
    };
    (x / max).max(-1.0) as f32
}
