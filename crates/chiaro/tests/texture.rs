//! Textures: decoding (real PNG and JPEG files in tests/data/textures, small
//! images of every PNG kind made here, and bad inputs), storage in linear
//! light, mip chains, filtering and wrap modes, baked patterns, UV
//! projections, tangent frames and bump / normal-map normals.

mod common;

use chiaro::geometry::mesh::TextureSource;
use chiaro::geometry::primitives::{cuboid, cylinder, sphere, torus};
use chiaro::geometry::TriMesh;
use chiaro::scene::{Pattern, PatternKind, TextureFilter, TextureWrap, UvProjection};
use chiaro::texture::{bump_normal, normal_map_normal, project_uvs, tangent_frames, ColorSpace, Sampler, Texture, UvTransform};
use common::Lcg;
use glam::{Vec2, Vec3, Vec4};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

// ---------------------------------------------------------------- helpers

/// A file under `tests/data/textures`.
fn data(name: &str) -> PathBuf {
    common::data().join("textures").join(name)
}

/// A texture of RGBA8 texels given row by row from the top row.
fn texture(width: u32, height: u32, texels: &[[u8; 4]], space: ColorSpace) -> Texture {
    Texture::from_rgba8(width, height, texels.concat().as_slice(), space).expect("valid texels")
}

/// A linear gray texture with alpha 1, one byte per texel, top row first.
fn gray(width: u32, height: u32, values: &[u8]) -> Texture {
    let texels: Vec<[u8; 4]> = values.iter().map(|&v| [v, v, v, 255]).collect();
    texture(width, height, &texels, ColorSpace::Linear)
}

fn sampler(filter: TextureFilter, wrap: TextureWrap) -> Sampler {
    Sampler { wrap: [wrap; 2], filter, anisotropy: 1 }
}

/// A sample with zero derivatives: level 0.
fn at(t: &Texture, s: &Sampler, uv: Vec2) -> Vec4 {
    t.sample(s, uv, Vec2::ZERO, Vec2::ZERO)
}

fn assert_close(a: Vec4, b: Vec4, tol: f32, what: &str) {
    assert!((a - b).abs().max_element() <= tol, "{what}: {a} vs {b} (tolerance {tol})");
}

fn assert_close3(a: Vec3, b: Vec3, tol: f32, what: &str) {
    assert!((a - b).abs().max_element() <= tol, "{what}: {a} vs {b} (tolerance {tol})");
}

/// Mean of the texels of one level: straight RGBA, or premultiplied.
fn level_mean(t: &Texture, level: usize, premultiplied: bool) -> Vec4 {
    let (w, h) = t.level_size(level);
    let mut sum = Vec4::ZERO;
    for j in 0..h {
        for i in 0..w {
            let v = t.texel(level, i, j);
            sum += if premultiplied { (v.truncate() * v.w).extend(v.w) } else { v };
        }
    }
    sum / (w * h) as f32
}

/// The exact sRGB decoding curve.
fn srgb(byte: u8) -> f32 {
    let c = byte as f64 / 255.0;
    (if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }) as f32
}

/// PNG bytes made with the png crate; `data` as the PNG stores it.
fn png(width: u32, height: u32, color: png::ColorType, depth: png::BitDepth, data: &[u8]) -> Vec<u8> {
    png_with(width, height, color, depth, data, |_| {})
}

fn png_with(
    width: u32,
    height: u32,
    color: png::ColorType,
    depth: png::BitDepth,
    data: &[u8],
    extra: impl FnOnce(&mut png::Encoder<&mut Vec<u8>>),
) -> Vec<u8> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(color);
    encoder.set_depth(depth);
    extra(&mut encoder);
    let mut writer = encoder.write_header().expect("png header");
    writer.write_image_data(data).expect("png data");
    writer.finish().expect("png end");
    bytes
}

fn embedded(name: &str, bytes: Vec<u8>) -> TextureSource {
    TextureSource::Embedded { name: name.to_string(), bytes: Arc::from(bytes) }
}

fn load(source: &TextureSource, space: ColorSpace) -> Texture {
    Texture::load(source, space).unwrap_or_else(|e| panic!("{source:?} should load: {e}"))
}

/// The one-line error of a load that must fail, naming `name`.
fn load_err(source: &TextureSource, name: &str) -> String {
    match Texture::load(source, ColorSpace::Srgb) {
        Ok(t) => panic!("{name} loaded ({}x{}) but should fail", t.width(), t.height()),
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.contains(name), "{msg:?} should name {name:?}");
            assert!(!msg.contains('\n'), "{msg:?} should be one line");
            msg
        }
    }
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 == 1 { (crc >> 1) ^ 0xedb8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

/// A PNG chunk: length, type, data, CRC of type and data.
fn chunk(kind: &[u8; 4], data: &[u8]) -> Vec<u8> {
    let body = [kind.as_slice(), data].concat();
    [&(data.len() as u32).to_be_bytes()[..], &body, &crc32(&body).to_be_bytes()].concat()
}

fn triangle_area(m: &TriMesh, t: usize) -> f32 {
    0.5 * m.face_normal_area2(t).length()
}

fn total_area(m: &TriMesh) -> f32 {
    (0..m.triangles.len()).map(|t| triangle_area(m, t)).sum()
}

fn merged(parts: Vec<TriMesh>) -> TriMesh {
    let mut mesh = TriMesh::default();
    for part in &parts {
        mesh.append(part);
    }
    mesh
}

/// A unit-radius cylinder along y (height 2) whose rings share their seam
/// vertices, with capped ends whose centre vertex is on the axis; one ring
/// vertex lies exactly on the seam (angle π, at −z) when `on_seam`.
fn welded_cylinder(segments: u32, on_seam: bool) -> TriMesh {
    let phase = if on_seam { 0.0 } else { 0.37 };
    let mut m = TriMesh::default();
    for y in [-1.0f32, 1.0] {
        for k in 0..segments {
            let a = std::f32::consts::TAU * (k as f32 + phase) / segments as f32;
            // Angle measured from −z, so k = 0 with phase 0 is on the seam.
            m.positions.push(Vec3::new(-a.sin(), y, -a.cos()));
        }
    }
    m.positions.push(Vec3::new(0.0, -1.0, 0.0));
    m.positions.push(Vec3::new(0.0, 1.0, 0.0));
    let (bottom, top) = (2 * segments, 2 * segments + 1);
    for k in 0..segments {
        let (a, b) = (k, (k + 1) % segments);
        m.triangles.push([a, b, b + segments]);
        m.triangles.push([a, b + segments, a + segments]);
        m.triangles.push([bottom, b, a]);
        m.triangles.push([top, a + segments, b + segments]);
    }
    m
}

/// A unit UV sphere with single pole vertices and shared seam vertices.
fn welded_sphere(rings: u32, segments: u32) -> TriMesh {
    let mut m = TriMesh::default();
    m.positions.push(Vec3::NEG_Y);
    for r in 1..rings {
        let lat = std::f32::consts::PI * (r as f32 / rings as f32 - 0.5);
        for k in 0..segments {
            let lon = std::f32::consts::TAU * (k as f32 + 0.25) / segments as f32;
            m.positions.push(Vec3::new(lat.cos() * lon.sin(), lat.sin(), lat.cos() * lon.cos()));
        }
    }
    m.positions.push(Vec3::Y);
    let ring = |r: u32, k: u32| 1 + (r - 1) * segments + k % segments;
    let north = 1 + (rings - 1) * segments;
    for k in 0..segments {
        m.triangles.push([0, ring(1, k + 1), ring(1, k)]);
        m.triangles.push([north, ring(rings - 1, k), ring(rings - 1, k + 1)]);
        for r in 1..rings - 1 {
            m.triangles.push([ring(r, k), ring(r, k + 1), ring(r + 1, k + 1)]);
            m.triangles.push([ring(r, k), ring(r + 1, k + 1), ring(r + 1, k)]);
        }
    }
    m.normals = m.positions.clone();
    m
}

fn u_span(m: &TriMesh, t: usize) -> f32 {
    let us = m.triangles[t].map(|i| m.uvs[i as usize].x);
    us.iter().cloned().fold(f32::MIN, f32::max) - us.iter().cloned().fold(f32::MAX, f32::min)
}

fn assert_uvs_in_unit_square(m: &TriMesh, what: &str) {
    assert_eq!(m.uvs.len(), m.positions.len(), "{what}: one uv per vertex");
    for uv in &m.uvs {
        assert!(uv.cmpge(Vec2::ZERO).all() && uv.cmple(Vec2::ONE).all(), "{what}: uv {uv} outside [0, 1]²");
    }
}

// ---------------------------------------------------------------- storage and decoding

#[test]
fn srgb_128_decodes_to_0_2158605_and_linear_data_is_kept() {
    let t = texture(1, 1, &[[128, 0, 255, 128]], ColorSpace::Srgb);
    let v = t.texel(0, 0, 0);
    assert!((v.x - 0.215_860_5).abs() < 1e-4, "sRGB 128 → {}", v.x);
    assert_eq!((v.y, v.z), (0.0, 1.0));
    assert!((v.w - 128.0 / 255.0).abs() < 1e-6, "alpha is linear: {}", v.w);
    let t = texture(1, 1, &[[128, 0, 255, 255]], ColorSpace::Linear);
    assert!((t.texel(0, 0, 0).x - 128.0 / 255.0).abs() < 1e-6);
    for byte in [1u8, 10, 50, 200, 254] {
        let t = texture(1, 1, &[[byte, byte, byte, 255]], ColorSpace::Srgb);
        assert!((t.texel(0, 0, 0).x - srgb(byte)).abs() < 1e-5, "sRGB {byte}");
    }
}

#[test]
fn has_alpha_means_some_texel_is_not_opaque() {
    assert!(!texture(2, 1, &[[9, 9, 9, 255], [1, 2, 3, 255]], ColorSpace::Srgb).has_alpha());
    assert!(texture(2, 1, &[[9, 9, 9, 255], [1, 2, 3, 254]], ColorSpace::Srgb).has_alpha());
    let checker = Pattern { kind: PatternKind::Checker, scale: 1.0, colors: [Vec3::ZERO, Vec3::ONE], line_width: 0.1 };
    assert!(!Texture::from_pattern(&checker).has_alpha());
}

#[test]
fn from_rgba8_refuses_wrong_lengths_and_sizes() {
    for (w, h, len) in [(2, 2, 15), (0, 0, 0), (0, 4, 0), (20_000, 1, 80_000)] {
        let bytes = vec![0u8; len];
        let err = Texture::from_rgba8(w, h, &bytes, ColorSpace::Srgb).expect_err("bad size");
        let msg = err.to_string();
        assert!(msg.contains(&format!("{w}x{h}")), "{msg:?} should give the size");
    }
}

#[test]
fn loads_the_spot_png_with_rows_flipped_and_srgb_decoded() {
    let path = data("spot_texture.png");
    let t = load(&TextureSource::File(path.clone()), ColorSpace::Srgb);
    assert_eq!((t.width(), t.height(), t.levels()), (1024, 1024, 11));
    assert!(!t.has_alpha());
    let reference = image::open(&path).expect("reference decode").to_rgb8();
    for (x, y) in [(0, 0), (1023, 0), (0, 1023), (517, 200), (300, 811)] {
        let p = reference.get_pixel(x, y).0;
        let expected = Vec4::new(srgb(p[0]), srgb(p[1]), srgb(p[2]), 1.0);
        // Image row y (from the top) is texel row 1023 − y (from the bottom).
        assert_close(t.texel(0, x, 1023 - y), expected, 1e-4, &format!("pixel ({x}, {y})"));
    }
}

#[test]
fn loads_a_jpeg_of_odd_size() {
    let path = data("Piney.jpg");
    let t = load(&TextureSource::File(path.clone()), ColorSpace::Srgb);
    assert_eq!((t.width(), t.height(), t.levels()), (383, 400, 9));
    assert_eq!(t.level_size(1), (191, 200));
    let reference = image::open(&path).expect("reference decode").to_rgb8();
    for (x, y) in [(0, 0), (382, 399), (191, 57)] {
        let p = reference.get_pixel(x, y).0;
        let expected = Vec4::new(srgb(p[0]), srgb(p[1]), srgb(p[2]), 1.0);
        assert_close(t.texel(0, x, 399 - y), expected, 1e-4, &format!("pixel ({x}, {y})"));
    }
    let mean = level_mean(&t, t.levels() - 1, false);
    assert!(mean.x > mean.z, "bark is brown, not blue: {mean}");
}

#[test]
fn loads_every_kind_of_png() {
    use png::{BitDepth, ColorType};
    // 8-bit gray, 3 × 1.
    let t = load(&embedded("gray.png", png(3, 1, ColorType::Grayscale, BitDepth::Eight, &[0, 128, 255])), ColorSpace::Srgb);
    assert_close(t.texel(0, 1, 0), Vec4::new(srgb(128), srgb(128), srgb(128), 1.0), 1e-5, "gray");
    assert!(!t.has_alpha());
    // 1-bit gray, 8 × 1.
    let t = load(&embedded("bits.png", png(8, 1, ColorType::Grayscale, BitDepth::One, &[0b1010_0000])), ColorSpace::Linear);
    assert_eq!((t.texel(0, 0, 0).x, t.texel(0, 1, 0).x, t.texel(0, 2, 0).x), (1.0, 0.0, 1.0));
    // 8-bit gray + alpha, 1 × 2: top row first in the file.
    let bytes = png(1, 2, ColorType::GrayscaleAlpha, BitDepth::Eight, &[255, 255, 64, 0]);
    let t = load(&embedded("ga.png", bytes), ColorSpace::Linear);
    assert!(t.has_alpha());
    assert_close(t.texel(0, 0, 1), Vec4::ONE, 0.0, "top row");
    assert_close(t.texel(0, 0, 0), Vec4::new(64.0 / 255.0, 64.0 / 255.0, 64.0 / 255.0, 0.0), 1e-6, "bottom row");
    // 16-bit gray: 32768 is kept to 16 bits.
    let t = load(&embedded("g16.png", png(1, 1, ColorType::Grayscale, BitDepth::Sixteen, &[0x80, 0x00])), ColorSpace::Linear);
    assert!((t.texel(0, 0, 0).x - 32768.0 / 65535.0).abs() < 1e-7);
    // 16-bit RGBA.
    let rgba16 = [0xff, 0xff, 0x00, 0x00, 0x40, 0x00, 0x80, 0x00];
    let t = load(&embedded("rgba16.png", png(1, 1, ColorType::Rgba, BitDepth::Sixteen, &rgba16)), ColorSpace::Linear);
    assert_close(t.texel(0, 0, 0), Vec4::new(1.0, 0.0, 16384.0 / 65535.0, 32768.0 / 65535.0), 1e-7, "rgba16");
    // 8-bit RGB, 1 × 1.
    let t = load(&embedded("rgb.png", png(1, 1, ColorType::Rgb, BitDepth::Eight, &[255, 0, 128])), ColorSpace::Srgb);
    assert_eq!((t.levels(), t.has_alpha()), (1, false));
    // Palette with transparency, 2 × 2, 4-bit indices.
    let palette = [255, 0, 0, 0, 255, 0, 0, 0, 255];
    let bytes = png_with(2, 2, ColorType::Indexed, BitDepth::Four, &[0x01, 0x20], |e| {
        e.set_palette(palette.to_vec());
        e.set_trns(vec![255, 128]);
    });
    let t = load(&embedded("palette.png", bytes), ColorSpace::Srgb);
    assert!(t.has_alpha());
    assert_close(t.texel(0, 0, 1), Vec4::new(1.0, 0.0, 0.0, 1.0), 0.0, "index 0, top left");
    assert_close(t.texel(0, 1, 1), Vec4::new(0.0, 1.0, 0.0, 128.0 / 255.0), 1e-6, "index 1, top right");
    assert_close(t.texel(0, 0, 0), Vec4::new(0.0, 0.0, 1.0, 1.0), 0.0, "index 2, bottom left");
}

#[test]
fn bad_files_fail_with_one_line_naming_the_file() {
    let dir = tempfile::tempdir().expect("temp dir");
    let start = Instant::now();
    let missing = dir.path().join("missing.png");
    load_err(&TextureSource::File(missing), "missing.png");

    let empty = dir.path().join("empty.png");
    std::fs::write(&empty, b"").unwrap();
    load_err(&TextureSource::File(empty), "empty.png");

    let spot = std::fs::read(data("spot_texture.png")).unwrap();
    let truncated = dir.path().join("truncated.png");
    std::fs::write(&truncated, &spot[..spot.len() / 2]).unwrap();
    load_err(&TextureSource::File(truncated), "truncated.png");

    let jpeg = std::fs::read(data("Piney.jpg")).unwrap();
    assert!(Texture::load(&TextureSource::File(data("Piney.jpg")), ColorSpace::Srgb).is_ok(), "the whole JPEG loads");
    let cut_jpeg = dir.path().join("cut.jpg");
    std::fs::write(&cut_jpeg, &jpeg[..jpeg.len() / 3]).unwrap();
    let why = load_err(&TextureSource::File(cut_jpeg), "cut.jpg");
    assert!(why.contains("truncated JPEG"), "{why}");

    let header_only = dir.path().join("header_only.png");
    std::fs::write(&header_only, &spot[..40]).unwrap();
    load_err(&TextureSource::File(header_only), "header_only.png");

    let text = dir.path().join("notes.png");
    std::fs::write(&text, b"this is not an image\n").unwrap();
    load_err(&TextureSource::File(text), "notes.png");

    let jpeg = std::fs::read(data("Piney.jpg")).unwrap();
    let cut_jpeg = dir.path().join("cut.jpg");
    std::fs::write(&cut_jpeg, &jpeg[..300]).unwrap();
    load_err(&TextureSource::File(cut_jpeg), "cut.jpg");

    load_err(&embedded("model.glb#image0", b"\x89PNG\r\n\x1a\ngarbage".to_vec()), "model.glb#image0");
    assert!(start.elapsed() < Duration::from_secs(5), "bad inputs fail fast: {:?}", start.elapsed());
}

#[test]
fn a_huge_png_header_is_refused_before_decoding() {
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&100_000u32.to_be_bytes());
    ihdr.extend_from_slice(&100_000u32.to_be_bytes());
    ihdr.extend_from_slice(&[8, 6, 0, 0, 0]); // 8-bit RGBA: 40 GB decoded
    let idat = [0x78, 0x01, 0x01, 0x00, 0x00, 0xff, 0xff, 0x00, 0x00, 0x00, 0x01];
    let bytes = [&b"\x89PNG\r\n\x1a\n"[..], &chunk(b"IHDR", &ihdr), &chunk(b"IDAT", &idat), &chunk(b"IEND", &[])].concat();
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("huge.png");
    std::fs::write(&path, &bytes).unwrap();
    let start = Instant::now();
    let msg = load_err(&TextureSource::File(path), "huge.png");
    assert!(msg.contains("100000x100000") && msg.contains("larger than"), "{msg}");
    let msg = load_err(&embedded("huge-embedded.png", bytes), "huge-embedded.png");
    assert!(msg.contains("100000x100000"), "{msg}");
    assert!(start.elapsed() < Duration::from_secs(1), "refused from the header: {:?}", start.elapsed());
}

// ---------------------------------------------------------------- filtering and wrap

#[test]
fn nearest_at_texel_centres_returns_the_texels() {
    // 3 × 2, top row first; texel (i, j) counts j up from the bottom.
    let rows = [[10u8, 20, 30], [40, 50, 60]];
    let t = gray(3, 2, &rows.concat());
    for filter in [TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear] {
        let s = sampler(filter, TextureWrap::Repeat);
        for j in 0..2u32 {
            for i in 0..3u32 {
                let uv = Vec2::new((i as f32 + 0.5) / 3.0, (j as f32 + 0.5) / 2.0);
                let v = at(&t, &s, uv);
                assert_close(v, t.texel(0, i, j), 1e-6, &format!("{filter:?} at texel ({i}, {j})"));
                let byte = rows[1 - j as usize][i as usize];
                assert!((v.x - byte as f32 / 255.0).abs() < 1e-6, "{filter:?} ({i}, {j}) is byte {byte}");
            }
        }
    }
    // Nearest anywhere inside a texel's square returns that texel exactly.
    let s = sampler(TextureFilter::Nearest, TextureWrap::Clamp);
    assert_eq!(at(&t, &s, Vec2::new(0.01, 0.99)), t.texel(0, 0, 1));
    assert_eq!(at(&t, &s, Vec2::new(0.66, 0.49)), t.texel(0, 1, 0));
}

#[test]
fn bilinear_halfway_between_two_texels_is_their_mean() {
    let s = sampler(TextureFilter::Bilinear, TextureWrap::Clamp);
    let t = gray(2, 1, &[0, 200]);
    let mean = 0.5 * (t.texel(0, 0, 0) + t.texel(0, 1, 0));
    assert_close(at(&t, &s, Vec2::new(0.5, 0.5)), mean, 1e-6, "across u");
    let quarter = 0.75 * t.texel(0, 0, 0) + 0.25 * t.texel(0, 1, 0);
    assert_close(at(&t, &s, Vec2::new(0.375, 0.5)), quarter, 1e-6, "a quarter of the way");
    let t = gray(1, 2, &[200, 0]);
    let mean = 0.5 * (t.texel(0, 0, 0) + t.texel(0, 0, 1));
    assert_close(at(&t, &s, Vec2::new(0.5, 0.5)), mean, 1e-6, "across v");
    assert!(at(&t, &s, Vec2::new(0.5, 0.75)).x > 0.7, "v = 0.75 is the top texel, 200");
}

#[test]
fn wrap_modes_fold_uvs_to_the_hand_computed_texels() {
    // Texel i of 4 along u has value 10·(i + 1); the same along v (bottom up).
    let t_u = gray(4, 1, &[10, 20, 30, 40]);
    let t_v = gray(1, 4, &[40, 30, 20, 10]);
    let value = |i: usize| (10 * (i + 1)) as f32 / 255.0;
    // (uv, repeat, clamp, mirror) texel indices.
    let cases = [
        (-0.25, 3, 0, 0),
        (1.25, 1, 3, 2),
        (-1.1, 3, 0, 3),
        (2.6, 2, 3, 2),
        (0.1, 0, 0, 0),
        (-0.6, 1, 0, 2),
        (1.9, 3, 3, 0),
        (-3.0, 0, 0, 3),
    ];
    for (uv, repeat, clamp, mirror) in cases {
        for (wrap, index) in [(TextureWrap::Repeat, repeat), (TextureWrap::Clamp, clamp), (TextureWrap::Mirror, mirror)] {
            let s = sampler(TextureFilter::Nearest, wrap);
            let along_u = at(&t_u, &s, Vec2::new(uv, 0.5)).x;
            let along_v = at(&t_v, &s, Vec2::new(0.5, uv)).x;
            assert!((along_u - value(index)).abs() < 1e-6, "u = {uv}, {wrap:?}: {along_u} vs texel {index}");
            assert!((along_v - value(index)).abs() < 1e-6, "v = {uv}, {wrap:?}: {along_v} vs texel {index}");
        }
    }
    // Bilinear footprints across the edge u = 0 (texel −1 | 0) and u = 1 (3 | 4).
    let mean = |a: usize, b: usize| 0.5 * (value(a) + value(b));
    for (u, repeat, clamp, mirror) in
        [(0.0, mean(3, 0), value(0), value(0)), (1.0, mean(3, 0), value(3), value(3)), (-1.0, mean(3, 0), value(0), value(3))]
    {
        for (wrap, expected) in [(TextureWrap::Repeat, repeat), (TextureWrap::Clamp, clamp), (TextureWrap::Mirror, mirror)] {
            let got = at(&t_u, &sampler(TextureFilter::Bilinear, wrap), Vec2::new(u, 0.5)).x;
            assert!((got - expected).abs() < 1e-6, "bilinear u = {u}, {wrap:?}: {got} vs {expected}");
        }
    }
    // Wrap applies per axis.
    let s = Sampler { wrap: [TextureWrap::Clamp, TextureWrap::Repeat], filter: TextureFilter::Nearest, anisotropy: 1 };
    assert!((at(&t_u, &s, Vec2::new(1.25, 7.3)).x - value(3)).abs() < 1e-6);
}

#[test]
fn extreme_uvs_and_derivatives_never_panic() {
    let t = gray(3, 5, &[7; 15]);
    let odd = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 1e30, -1e30, 0.0, -0.0, 1e-30];
    for filter in [TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear] {
        for wrap in [TextureWrap::Repeat, TextureWrap::Clamp, TextureWrap::Mirror] {
            for anisotropy in [0, 1, 4, 1000] {
                let s = Sampler { wrap: [wrap; 2], filter, anisotropy };
                for &a in &odd {
                    for &b in &odd {
                        let _ = t.sample(&s, Vec2::new(a, b), Vec2::new(b, 0.1), Vec2::new(0.0, a));
                    }
                }
            }
        }
    }
}

#[test]
fn a_one_texel_texture_is_that_texel_everywhere() {
    let t = texture(1, 1, &[[50, 100, 150, 255]], ColorSpace::Srgb);
    let expected = t.texel(0, 0, 0);
    for filter in [TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear] {
        for wrap in [TextureWrap::Repeat, TextureWrap::Clamp, TextureWrap::Mirror] {
            let s = Sampler { wrap: [wrap; 2], filter, anisotropy: 8 };
            for uv in [Vec2::new(0.3, 0.9), Vec2::new(-4.2, 17.0)] {
                let v = t.sample(&s, uv, Vec2::new(0.3, 0.0), Vec2::new(0.0, 0.01));
                assert_close(v, expected, 1e-6, &format!("{filter:?} {wrap:?} {uv}"));
            }
        }
    }
}

// ---------------------------------------------------------------- mipmaps

#[test]
fn mip_chain_of_5x3_is_2x1_then_1x1() {
    let t = gray(5, 3, &[0; 15]);
    let sizes: Vec<_> = (0..t.levels()).map(|l| t.level_size(l)).collect();
    assert_eq!(sizes, [(5, 3), (2, 1), (1, 1)]);
    let t = gray(1, 7, &[0; 7]);
    assert_eq!((0..t.levels()).map(|l| t.level_size(l)).collect::<Vec<_>>(), [(1, 7), (1, 3), (1, 1)]);
    let t = gray(16, 4, &[0; 64]);
    let sizes: Vec<_> = (0..t.levels()).map(|l| t.level_size(l)).collect();
    assert_eq!(sizes, [(16, 4), (8, 2), (4, 1), (2, 1), (1, 1)]);
    assert_eq!(gray(1, 1, &[0]).levels(), 1);
}

#[test]
fn a_constant_texture_stays_constant_at_every_level() {
    let texels = vec![[200u8, 31, 77, 255]; 7 * 5];
    let t = texture(7, 5, &texels, ColorSpace::Srgb);
    let value = t.texel(0, 0, 0);
    for level in 0..t.levels() {
        let (w, h) = t.level_size(level);
        for j in 0..h {
            for i in 0..w {
                assert_close(t.texel(level, i, j), value, 1.0 / 65535.0, &format!("level {level} ({i}, {j})"));
            }
        }
    }
}

#[test]
fn mips_preserve_the_mean_colour() {
    let mut rng = Lcg(7);
    let opaque: Vec<[u8; 4]> = (0..37 * 23).map(|_| [rng.byte(), rng.byte(), rng.byte(), 255]).collect();
    let t = texture(37, 23, &opaque, ColorSpace::Srgb);
    let mean = level_mean(&t, 0, false);
    for level in 1..t.levels() {
        assert_close(level_mean(&t, level, false), mean, 1.0 / 255.0, &format!("level {level}"));
    }
    // With alpha it is the premultiplied mean (colour weighted by alpha) that is kept.
    let alpha: Vec<[u8; 4]> = (0..37 * 23).map(|_| [rng.byte(), rng.byte(), rng.byte(), rng.byte()]).collect();
    let t = texture(37, 23, &alpha, ColorSpace::Linear);
    let mean = level_mean(&t, 0, true);
    for level in 1..t.levels() {
        assert_close(level_mean(&t, level, true), mean, 1.0 / 255.0, &format!("premultiplied, level {level}"));
    }
}

#[test]
fn transparent_texels_lend_no_colour_to_mips_or_filtering() {
    // Top row: opaque red, transparent black; bottom row: transparent black twice.
    let t = texture(2, 2, &[[255, 0, 0, 255], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]], ColorSpace::Srgb);
    assert_close(t.texel(1, 0, 0), Vec4::new(1.0, 0.0, 0.0, 0.25), 1.0 / 65535.0, "level 1 stays red");
    let s = sampler(TextureFilter::Bilinear, TextureWrap::Clamp);
    let halfway = at(&t, &s, Vec2::new(0.5, 0.75));
    assert_close(halfway, Vec4::new(1.0, 0.0, 0.0, 0.5), 1e-5, "bilinear red to transparent");
    // Fully transparent texels keep their own colour in the mips.
    let t = texture(2, 1, &[[0, 255, 0, 0], [0, 255, 0, 0]], ColorSpace::Linear);
    assert_close(t.texel(1, 0, 0), Vec4::new(0.0, 1.0, 0.0, 0.0), 1e-6, "transparent green");
}

#[test]
fn trilinear_on_a_far_checker_tends_to_the_mean() {
    let (black, white) = ([0u8, 0, 0, 255], [255u8, 255, 255, 255]);
    let texels: Vec<[u8; 4]> = (0..64).map(|k| if (k % 8 + k / 8) % 2 == 0 { black } else { white }).collect();
    let t = texture(8, 8, &texels, ColorSpace::Linear);
    let s = sampler(TextureFilter::Trilinear, TextureWrap::Repeat);
    let mut rng = Lcg(3);
    for _ in 0..20 {
        let uv = Vec2::new(rng.byte() as f32 / 97.0, rng.byte() as f32 / 89.0);
        let far = t.sample(&s, uv, Vec2::new(4.0, 0.0), Vec2::new(0.0, 4.0));
        assert_close(far, Vec4::new(0.5, 0.5, 0.5, 1.0), 1e-4, &format!("far at {uv}"));
    }
    // Between the finest levels it blends: at λ = 0.5, midway between level 0 and level 1.
    let centre = Vec2::splat(0.5 / 8.0);
    let blend = t.sample(&s, centre, Vec2::new(std::f32::consts::SQRT_2 / 8.0, 0.0), Vec2::ZERO).x;
    // Level 0 there is the texel itself; level 1 averages 2 × 2 checker texels to ½.
    let level0 = t.texel(0, 0, 0).x;
    assert!((blend - 0.5 * (level0 + 0.5)).abs() < 1e-3, "λ = ½ blends levels 0 and 1: {blend}");
    // A checker pattern far away is its mean too.
    let p = Pattern { kind: PatternKind::Checker, scale: 4.0, colors: [Vec3::ZERO, Vec3::ONE], line_width: 0.0 };
    let far = Texture::from_pattern(&p).sample(&s, Vec2::new(0.3, 0.7), Vec2::new(2.0, 0.0), Vec2::new(0.0, 2.0));
    assert_close(far, Vec4::new(0.5, 0.5, 0.5, 1.0), 1e-4, "far pattern");
}

#[test]
fn anisotropic_is_sharper_across_a_stretched_footprint_than_isotropic() {
    // Vertical bands 8 texels wide across u; constant along v.
    let texels: Vec<[u8; 4]> = (0..64 * 64).map(|k| if (k % 64 / 8) % 2 == 0 { [0, 0, 0, 255] } else { [255, 255, 255, 255] }).collect();
    let t = texture(64, 64, &texels, ColorSpace::Linear);
    // Half a texel across the bands, 16 texels along them.
    let (dx, dy) = (Vec2::new(0.5 / 64.0, 0.0), Vec2::new(0.0, 16.0 / 64.0));
    let contrast = |anisotropy: u32| {
        let s = Sampler { wrap: [TextureWrap::Repeat; 2], filter: TextureFilter::Trilinear, anisotropy };
        let values: Vec<f32> = (0..8).map(|k| t.sample(&s, Vec2::new((4.0 + 8.0 * k as f32) / 64.0, 0.3), dx, dy).x).collect();
        values.iter().cloned().fold(f32::MIN, f32::max) - values.iter().cloned().fold(f32::MAX, f32::min)
    };
    let (iso, aniso4, aniso16) = (contrast(1), contrast(4), contrast(16));
    assert!(iso < 0.1, "isotropic blurs the bands away: contrast {iso}");
    assert!(aniso4 > 0.9 && aniso16 > 0.99, "anisotropic keeps them: contrast {aniso4}, {aniso16}");
    // Along the major axis it still averages: a footprint 16 texels across the bands (2 periods).
    let s = Sampler { wrap: [TextureWrap::Repeat; 2], filter: TextureFilter::Trilinear, anisotropy: 16 };
    let across = t.sample(&s, Vec2::new(0.3, 0.3), Vec2::new(16.0 / 64.0, 0.0), Vec2::new(0.0, 0.5 / 64.0));
    assert!((across.x - 0.5).abs() < 0.05, "major axis across the bands averages them: {}", across.x);
}

// ---------------------------------------------------------------- patterns

fn pattern(kind: PatternKind, scale: f32, line_width: f32) -> Pattern {
    Pattern { kind, scale, colors: [Vec3::new(0.8, 0.1, 0.1), Vec3::new(0.1, 0.2, 0.9)], line_width }
}

#[test]
fn patterns_match_their_analytic_definitions() {
    let frac = |x: f32| x - x.floor();
    let parity = |x: f32| (2.0 * x).floor().rem_euclid(2.0) as usize;
    let line_distance = |x: f32| frac(x).min(1.0 - frac(x));
    let mut rng = Lcg(11);
    for kind in [PatternKind::Checker, PatternKind::Stripes, PatternKind::Grid] {
        let p = pattern(kind, 3.0, 0.1);
        let t = Texture::from_pattern(&p);
        for filter in [TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear] {
            let s = sampler(filter, TextureWrap::Clamp);
            let mut checked = 0;
            while checked < 200 {
                let uv = Vec2::new(rng.byte() as f32 / 64.0 - 1.5, rng.byte() as f32 / 80.0 - 1.0);
                let (u, v) = (uv.x * p.scale, uv.y * p.scale);
                // Stay 2 texels of the 128-texel period away from colour edges.
                let margin = 2.0 / 128.0;
                let edge = |x: f32| (2.0 * x - (2.0 * x).round()).abs() < 2.0 * margin;
                let line_edge = |x: f32| (line_distance(x) - 0.05).abs() < margin;
                let expected = match kind {
                    PatternKind::Checker if edge(u) || edge(v) => continue,
                    PatternKind::Checker => p.colors[(parity(u) + parity(v)) % 2],
                    PatternKind::Stripes if edge(u) => continue,
                    PatternKind::Stripes => p.colors[parity(u)],
                    PatternKind::Grid if line_edge(u) || line_edge(v) => continue,
                    PatternKind::Grid => p.colors[(line_distance(u) < 0.05 || line_distance(v) < 0.05) as usize],
                };
                let got = at(&t, &s, uv).truncate();
                assert_close3(got, expected, 1e-4, &format!("{kind:?} {filter:?} at {uv}"));
                checked += 1;
            }
        }
    }
}

#[test]
fn the_checker_square_at_the_origin_has_the_first_colour() {
    let p = pattern(PatternKind::Checker, 5.0, 0.0);
    let t = Texture::from_pattern(&p);
    let s = Sampler::default();
    let side = 1.0 / (2.0 * p.scale);
    let centre = |i: f32, j: f32| Vec2::new((i + 0.5) * side, (j + 0.5) * side);
    assert_close3(at(&t, &s, centre(0.0, 0.0)).truncate(), p.colors[0], 1e-4, "[0, 1/(2s))²");
    assert_close3(at(&t, &s, centre(1.0, 0.0)).truncate(), p.colors[1], 1e-4, "next along u");
    assert_close3(at(&t, &s, centre(0.0, 1.0)).truncate(), p.colors[1], 1e-4, "next along v");
    assert_close3(at(&t, &s, centre(1.0, 1.0)).truncate(), p.colors[0], 1e-4, "diagonal");
    assert_close3(at(&t, &s, centre(-1.0, 0.0)).truncate(), p.colors[1], 1e-4, "left of the origin");
}

#[test]
fn patterns_repeat_whatever_the_wrap_and_fold_their_scale_into_derivatives() {
    let p1 = pattern(PatternKind::Checker, 1.0, 0.0);
    let p8 = pattern(PatternKind::Checker, 8.0, 0.0);
    let (t1, t8) = (Texture::from_pattern(&p1), Texture::from_pattern(&p8));
    let clamp = sampler(TextureFilter::Trilinear, TextureWrap::Clamp);
    assert_close(at(&t1, &clamp, Vec2::new(1.1, 2.3)), at(&t1, &clamp, Vec2::new(0.1, 0.3)), 1e-6, "clamp is ignored");
    let (d1, d2) = (Vec2::new(0.003, 0.001), Vec2::new(-0.0007, 0.002));
    for uv in [Vec2::new(0.13, 0.41), Vec2::new(0.77, 0.05)] {
        let scaled = t8.sample(&clamp, uv, d1, d2);
        let by_hand = t1.sample(&clamp, 8.0 * uv, 8.0 * d1, 8.0 * d2);
        assert_close(scaled, by_hand, 1e-5, &format!("scale 8 at {uv}"));
    }
}

// ---------------------------------------------------------------- uv transform and projections

#[test]
fn uv_transform_scales_then_rotates_then_offsets() {
    let t = UvTransform { scale: Vec2::new(2.0, 1.0), offset: Vec2::new(0.5, 0.0), rotation_deg: 90.0 };
    // (1, 0) → scaled (2, 0) → rotated counter-clockwise (0, 2) → offset (0.5, 2).
    let uv = t.apply(Vec2::new(1.0, 0.0));
    assert!((uv - Vec2::new(0.5, 2.0)).length() < 1e-6, "{uv}");
    let d = t.apply_derivative(Vec2::new(1.0, 0.0));
    assert!((d - Vec2::new(0.0, 2.0)).length() < 1e-6, "the offset drops out of derivatives: {d}");
    assert_eq!(UvTransform::default().apply(Vec2::new(0.3, 0.7)), Vec2::new(0.3, 0.7));
}

#[test]
fn projections_give_uvs_in_the_unit_square() {
    let meshes = [
        ("sphere", merged(sphere(1.0, 24))),
        ("capped cylinder", merged(cylinder(0.5, 2.0, 17, true))),
        ("cube", merged(cuboid(Vec3::new(1.0, 2.0, 3.0)))),
        ("torus", merged(torus(1.0, 0.25, 24))),
        ("welded cylinder", welded_cylinder(9, true)),
        ("welded sphere", welded_sphere(8, 11)),
    ];
    for (name, mesh) in &meshes {
        for projection in [UvProjection::Planar, UvProjection::Box, UvProjection::Cylindrical, UvProjection::Spherical] {
            let out = project_uvs(mesh, projection);
            let what = format!("{name}, {projection:?}");
            assert_uvs_in_unit_square(&out, &what);
            let normals = if mesh.normals.is_empty() { 0 } else { out.positions.len() };
            assert_eq!(out.normals.len(), normals, "{what}: normals carried over");
            assert!((total_area(&out) - total_area(mesh)).abs() < 1e-4 * total_area(mesh), "{what}: same surface");
        }
    }
    let sphere = merged(sphere(1.0, 16));
    assert_eq!(project_uvs(&sphere, UvProjection::Mesh), sphere);
    let planar = project_uvs(&sphere, UvProjection::Planar);
    assert_eq!((planar.positions.len(), planar.triangles.len()), (sphere.positions.len(), sphere.triangles.len()));
}

#[test]
fn the_cylindrical_and_spherical_seams_are_cut_not_smeared() {
    let cases = [
        ("cylinder", welded_cylinder(7, false), UvProjection::Cylindrical),
        ("cylinder with a vertex on the seam", welded_cylinder(8, true), UvProjection::Cylindrical),
        ("sphere", welded_sphere(6, 9), UvProjection::Spherical),
    ];
    for (name, mesh, projection) in cases {
        let out = project_uvs(&mesh, projection);
        for t in 0..out.triangles.len() {
            assert!(u_span(&out, t) <= 0.5, "{name}: triangle {t} spans u {}", u_span(&out, t));
        }
        // Triangles across the seam are cut in two, unless the seam runs
        // along their edges (through a vertex on it, which is then split).
        let on_seam = name.contains("on the seam");
        assert_eq!(out.triangles.len() > mesh.triangles.len(), !on_seam, "{name}: cuts");
        assert!(out.positions.len() > mesh.positions.len(), "{name}: seam vertices split");
        assert!((total_area(&out) - total_area(&mesh)).abs() < 1e-5 * total_area(&mesh), "{name}: same surface");
        // A vertex of the mesh off the axis has its longitude as u (0 or 1 on
        // the seam); a vertex made by the cut lies on the seam, u = 0 or 1.
        let (lo, hi) = mesh.bounds().unwrap();
        let centre = 0.5 * (lo + hi);
        for (&p, uv) in out.positions.iter().zip(&out.uvs) {
            let seam_u = uv.x == 0.0 || uv.x == 1.0;
            let d = p - centre;
            if !mesh.positions.contains(&p) {
                assert!(seam_u, "{name}: the cut vertex {p} has u {}", uv.x);
            } else if d.x.hypot(d.z) > 1e-4 {
                let u = 0.5 + d.x.atan2(d.z) / std::f32::consts::TAU;
                let on_seam = d.x == 0.0 && d.z < 0.0;
                assert!((uv.x - u).abs() < 1e-5 || (on_seam && seam_u), "{name}: {p} has u {}, not {u}", uv.x);
            }
        }
    }
}

#[test]
fn box_projection_maps_each_cube_face_to_the_unit_square_unmirrored() {
    let cube = merged(cuboid(Vec3::splat(2.0)));
    let out = project_uvs(&cube, UvProjection::Box);
    let uv_of = |p: Vec3, face: Vec3| {
        let t = (0..out.triangles.len())
            .find(|&t| {
                out.face_normal_area2(t).normalize().dot(face) > 0.99 && out.triangles[t].iter().any(|&i| out.positions[i as usize] == p)
            })
            .expect("a triangle of the face at the corner");
        let i = out.triangles[t].iter().find(|&&i| out.positions[i as usize] == p).unwrap();
        out.uvs[*i as usize]
    };
    // Each face's top-right corner, seen from outside, is uv (1, 1).
    assert_eq!(uv_of(Vec3::new(1.0, 1.0, 1.0), Vec3::Z), Vec2::ONE);
    assert_eq!(uv_of(Vec3::new(1.0, 1.0, -1.0), Vec3::X), Vec2::ONE);
    assert_eq!(uv_of(Vec3::new(-1.0, 1.0, -1.0), Vec3::NEG_Z), Vec2::ONE);
    assert_eq!(uv_of(Vec3::new(-1.0, 1.0, 1.0), Vec3::NEG_X), Vec2::ONE);
    assert_eq!(uv_of(Vec3::new(1.0, 1.0, -1.0), Vec3::Y), Vec2::ONE);
    assert_eq!(uv_of(Vec3::new(1.0, -1.0, 1.0), Vec3::NEG_Y), Vec2::ONE);
    assert_eq!(uv_of(Vec3::new(-1.0, -1.0, 1.0), Vec3::Z), Vec2::ZERO);
}

// ---------------------------------------------------------------- tangents, bump and normal maps

fn plane(uv: impl Fn(Vec3) -> Vec2) -> TriMesh {
    let positions = vec![Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
    TriMesh {
        uvs: positions.iter().map(|&p| uv(p)).collect(),
        normals: vec![Vec3::Z; 4],
        positions,
        triangles: vec![[0, 1, 2], [0, 2, 3]],
        ..TriMesh::default()
    }
}

#[test]
fn tangent_frames_on_a_plane_follow_the_uvs_with_their_handedness() {
    let cases = [
        ("uv = (x, y)", plane(|p| p.truncate()), Vec3::X, 1.0),
        ("u mirrored", plane(|p| Vec2::new(1.0 - p.x, p.y)), Vec3::NEG_X, -1.0),
        ("uv rotated", plane(|p| Vec2::new(p.y, -p.x)), Vec3::Y, 1.0),
    ];
    for (name, mesh, tangent, w) in cases {
        for (v, frame) in tangent_frames(&mesh).iter().enumerate() {
            assert_close3(frame.truncate(), tangent, 1e-6, &format!("{name}: vertex {v}"));
            assert_eq!(frame.w, w, "{name}: handedness at vertex {v}");
            let bitangent = frame.w * Vec3::Z.cross(frame.truncate());
            let dp_dv = if name == "uv rotated" { Vec3::NEG_X } else { Vec3::Y };
            assert_close3(bitangent, dp_dv, 1e-6, &format!("{name}: B = w·(n × T) is +v"));
        }
    }
}

#[test]
fn tangent_frames_are_orthonormal_to_the_normals() {
    let sphere = merged(sphere(1.0, 24));
    let frames = tangent_frames(&sphere);
    assert_eq!((frames.len(), sphere.normals.len()), (sphere.positions.len(), sphere.positions.len()));
    for (f, n) in frames.iter().zip(&sphere.normals) {
        assert!((f.truncate().length() - 1.0).abs() < 1e-5 && f.truncate().dot(*n).abs() < 1e-5, "{f} at {n}");
        assert!(f.w == 1.0 || f.w == -1.0);
    }
    // Degenerate uvs, and no uvs or normals at all: still a unit vector ⟂ n.
    let flat = plane(|_| Vec2::splat(0.5));
    let no_uvs = TriMesh { uvs: Vec::new(), normals: Vec::new(), ..plane(|p| p.truncate()) };
    for mesh in [flat, no_uvs] {
        for f in tangent_frames(&mesh) {
            assert!((f.truncate().length() - 1.0).abs() < 1e-6 && f.truncate().dot(Vec3::Z).abs() < 1e-6, "{f}");
        }
    }
}

#[test]
fn bump_normal_of_a_linear_ramp_tilts_by_its_slope() {
    // Texel i of 256 holds i/255: h(u) = (256·u − ½)/255, ∂h/∂u = 256/255.
    let ramp: Vec<u8> = (0..4).flat_map(|_| 0..=255u8).collect();
    let along_u = gray(256, 4, &ramp);
    let rows: Vec<u8> = (0..=255u8).rev().flat_map(|v| [v; 4]).collect();
    let along_v = gray(4, 256, &rows);
    let s = sampler(TextureFilter::Trilinear, TextureWrap::Clamp);
    let slope = 256.0 / 255.0;
    let (n, t) = (Vec3::Z, Vec4::new(1.0, 0.0, 0.0, 1.0));
    for strength in [0.5, 2.0] {
        let uv = Vec2::new(0.4, 0.6);
        let got = bump_normal(&along_u, &s, uv, Vec2::ZERO, Vec2::ZERO, n, t, strength);
        assert_close3(got, Vec3::new(-strength * slope, 0.0, 1.0).normalize(), 1e-4, "ramp along u");
        let got = bump_normal(&along_v, &s, uv, Vec2::ZERO, Vec2::ZERO, n, t, strength);
        assert_close3(got, Vec3::new(0.0, -strength * slope, 1.0).normalize(), 1e-4, "ramp along v");
        let mirrored = Vec4::new(1.0, 0.0, 0.0, -1.0);
        let got = bump_normal(&along_v, &s, uv, Vec2::ZERO, Vec2::ZERO, n, mirrored, strength);
        assert_close3(got, Vec3::new(0.0, strength * slope, 1.0).normalize(), 1e-4, "B = −(n × T)");
    }
    let flat = gray(4, 4, &[90; 16]);
    assert_close3(bump_normal(&flat, &s, Vec2::splat(0.5), Vec2::ZERO, Vec2::ZERO, n, t, 3.0), n, 1e-6, "flat");
}

#[test]
fn normal_map_normals_map_rgb_through_the_tangent_frame() {
    let s = Sampler::default();
    let n = Vec3::new(0.0, 0.0, 1.0);
    let t = Vec4::new(0.0, 1.0, 0.0, 1.0); // T = +y, so B = n × T = −x
    let map = |rgb: [u8; 3]| texture(1, 1, &[[rgb[0], rgb[1], rgb[2], 255]], ColorSpace::Linear);
    let cases = [([128, 128, 255], n), ([255, 128, 128], Vec3::Y), ([128, 255, 128], Vec3::NEG_X), ([128, 0, 128], Vec3::X)];
    for (rgb, expected) in cases {
        let got = normal_map_normal(&map(rgb), &s, Vec2::splat(0.5), Vec2::ZERO, Vec2::ZERO, n, t);
        assert_close3(got, expected, 0.01, &format!("{rgb:?}"));
        assert!((got.length() - 1.0).abs() < 1e-5);
    }
}
