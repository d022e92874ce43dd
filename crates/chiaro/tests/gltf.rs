//! glTF 2.0 import: the Khronos samples in tests/data/models/gltf load with
//! their node transforms, attributes and textures; small files written here
//! cover instancing, mirroring, strips and fans, accessor encodings and each
//! kind of broken file, which must fail with one line naming it, never panic.

mod common;

use base64::Engine;
use chiaro::geometry::{AlphaMode, TextureSource, TriMesh};
use chiaro::import::{load_mesh, load_mesh_with_warnings, mesh_info};
use chiaro::scene::TextureWrap;
use common::mesh::{load_err, load_model};
use common::{assert_mentions, Lcg, Scratch};
use glam::{Mat4, Vec2, Vec3};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

// ---------------------------------------------------------------- helpers

/// A file under `tests/data/models/gltf`.
fn model(relative: &str) -> PathBuf {
    common::model("gltf").join(relative)
}

fn assert_near(a: Vec3, b: Vec3, tolerance: f32, what: &str) {
    assert!((a - b).abs().max_element() <= tolerance, "{what}: {a} vs {b}");
}

fn read_json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// The JSON chunk of a GLB file, read here independently of the importer.
fn glb_json(bytes: &[u8]) -> Value {
    let length = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    assert_eq!(&bytes[16..20], b"JSON");
    serde_json::from_slice(&bytes[20..20 + length]).unwrap()
}

fn vec3(value: &Value) -> Vec3 {
    let v: Vec<f32> = serde_json::from_value(value.clone()).unwrap();
    Vec3::new(v[0], v[1], v[2])
}

fn matrix(value: &Value) -> Mat4 {
    let m: Vec<f32> = serde_json::from_value(value.clone()).unwrap();
    Mat4::from_cols_slice(&m)
}

/// The bounds of the box `lo..hi` moved by `m`: the bounds of its 8 corners.
fn moved_bounds(m: Mat4, lo: Vec3, hi: Vec3) -> (Vec3, Vec3) {
    let corners = (0..8).map(|k| {
        let pick = |bit: usize, a: f32, b: f32| if k >> bit & 1 == 0 { a } else { b };
        m.transform_point3(Vec3::new(pick(0, lo.x, hi.x), pick(1, lo.y, hi.y), pick(2, lo.z, hi.z)))
    });
    corners.fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(a, b), p| (a.min(p), b.max(p)))
}

fn uv_bounds(mesh: &TriMesh) -> (Vec2, Vec2) {
    mesh.uvs.iter().fold((Vec2::INFINITY, Vec2::NEG_INFINITY), |(a, b), &p| (a.min(p), b.max(p)))
}

/// Every vertex normal of every triangle agrees with the triangle's winding.
fn assert_winding_agrees_with_normals(mesh: &TriMesh) {
    assert_eq!(mesh.normals.len(), mesh.positions.len());
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let face = mesh.face_normal_area2(t).normalize();
        for &i in tri {
            let n = mesh.normals[i as usize];
            assert!(n.dot(face) > 0.99, "triangle {t}: face normal {face}, vertex normal {n}");
        }
    }
}

/// A glTF buffer being written: each part starts on a multiple of 4 and
/// becomes one buffer view.
#[derive(Default)]
struct Bin {
    bytes: Vec<u8>,
    views: Vec<Value>,
}

impl Bin {
    /// Adds `bytes` as a new buffer view (with `stride`, if any); its index.
    fn view(&mut self, bytes: &[u8], stride: Option<usize>) -> usize {
        self.bytes.resize(self.bytes.len().next_multiple_of(4), 0);
        let mut view = json!({ "buffer": 0, "byteOffset": self.bytes.len(), "byteLength": bytes.len() });
        if let Some(stride) = stride {
            view["byteStride"] = json!(stride);
        }
        self.bytes.extend_from_slice(bytes);
        self.views.push(view);
        self.views.len() - 1
    }

    /// The buffer as a base64 data URI.
    fn buffer(&self) -> Value {
        let data = base64::engine::general_purpose::STANDARD.encode(&self.bytes);
        let uri = format!("data:application/octet-stream;base64,{data}");
        json!({ "byteLength": self.bytes.len(), "uri": uri })
    }
}

fn f32s(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

fn accessor(view: usize, component: u32, count: usize, ty: &str) -> Value {
    json!({ "bufferView": view, "componentType": component, "count": count, "type": ty })
}

const U8: u32 = 5121;
const U16: u32 = 5123;
const U32: u32 = 5125;
const F32: u32 = 5126;

/// A glTF document around `bin`: `meshes`, `nodes` and `accessors` as given.
fn document(bin: &Bin, accessors: Value, meshes: Value, nodes: Value) -> Value {
    let roots: Vec<usize> = (0..nodes.as_array().unwrap().len()).collect();
    json!({
        "asset": { "version": "2.0" },
        "scene": 0,
        "scenes": [{ "nodes": roots }],
        "nodes": nodes,
        "meshes": meshes,
        "accessors": accessors,
        "bufferViews": bin.views,
        "buffers": [bin.buffer()],
    })
}

/// A tetrahedron with one flat normal per face: 12 vertices, u32 indices.
fn tetrahedron() -> (Bin, Value) {
    let p = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
    let faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    let (mut positions, mut normals) = (Vec::new(), Vec::new());
    for f in faces {
        let n = (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]).normalize();
        for k in f {
            positions.extend(p[k].to_array());
            normals.extend(n.to_array());
        }
    }
    let indices: Vec<u8> = (0..12u32).flat_map(|i| i.to_le_bytes()).collect();
    let mut bin = Bin::default();
    let views = [bin.view(&f32s(&positions), None), bin.view(&f32s(&normals), None), bin.view(&indices, None)];
    let mut position = accessor(views[0], F32, 12, "VEC3");
    position["min"] = json!([0.0, 0.0, 0.0]);
    position["max"] = json!([1.0, 1.0, 1.0]);
    let accessors = json!([position, accessor(views[1], F32, 12, "VEC3"), accessor(views[2], U32, 12, "SCALAR")]);
    (bin, accessors)
}

fn tetrahedron_mesh() -> Value {
    json!([{ "primitives": [{ "attributes": { "POSITION": 0, "NORMAL": 1 }, "indices": 2 }] }])
}

// ---------------------------------------------------------- real models

#[test]
fn box_has_12_triangles_placed_by_its_node_matrix() {
    let path = model("Box/Box.gltf");
    let (mesh, warnings) = load_mesh_with_warnings(&path).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!((mesh.triangles.len(), mesh.positions.len(), mesh.uvs.len()), (12, 24, 0));
    assert_eq!(mesh.bounds(), Some((Vec3::splat(-0.5), Vec3::splat(0.5))));
    assert_winding_agrees_with_normals(&mesh);
    let m = &mesh.materials[0];
    assert_eq!((mesh.materials.len(), m.diffuse, m.opacity), (1, Vec3::new(0.8, 0.0, 0.0), 1.0));
    // metallicFactor is 1 by default: the specular colour is the base colour.
    assert_eq!((m.specular, m.shininess, m.alpha), (m.diffuse, 1.0, AlphaMode::Opaque));
    assert_eq!(mesh.triangle_materials, [0; 12]);

    // The root matrix turns z up into y up: (x, y, z) → (x, z, −y).
    let dir = Scratch::new();
    let mut doc = read_json(&path);
    doc["nodes"][0]["matrix"] = json!([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
    let raw = load_model(&dir.json("identity.gltf", &doc));
    for (i, (&p, &q)) in raw.positions.iter().zip(&mesh.positions).enumerate() {
        assert_eq!(q, Vec3::new(p.x, p.z, -p.y), "vertex {i}");
        let (n, m) = (raw.normals[i], mesh.normals[i]);
        assert_near(m, Vec3::new(n.x, n.z, -n.y), 1e-6, "normal");
    }
    // Scaled by (2, 3, 2) after the turn and moved by (10, 20, 30).
    doc["nodes"][0]["matrix"] = json!([2, 0, 0, 0, 0, 0, -2, 0, 0, 3, 0, 0, 10, 20, 30, 1]);
    let (lo, hi) = load_model(&dir.json("moved.gltf", &doc)).bounds().unwrap();
    assert_near(lo, Vec3::new(9.0, 18.5, 29.0), 1e-5, "min");
    assert_near(hi, Vec3::new(11.0, 21.5, 31.0), 1e-5, "max");
}

#[test]
fn box_textured_glb_and_gltf_give_the_same_mesh_with_embedded_and_file_textures() {
    let glb = load_model(&model("BoxTextured/BoxTextured.glb"));
    let gltf_path = model("BoxTextured/glTF/BoxTextured.gltf");
    let gltf = load_model(&gltf_path);
    assert_eq!(glb.triangles.len(), 12);
    assert_eq!((&glb.positions, &glb.normals, &glb.uvs), (&gltf.positions, &gltf.normals, &gltf.uvs));
    assert_eq!((&glb.triangles, &glb.triangle_materials), (&gltf.triangles, &gltf.triangle_materials));
    assert_winding_agrees_with_normals(&glb);
    let png_path = model("BoxTextured/glTF/CesiumLogoFlat.png");
    let png = std::fs::read(&png_path).unwrap();
    match &glb.materials[0].diffuse_texture {
        Some(TextureSource::Embedded { name, bytes }) => {
            assert_eq!(&bytes[..], &png[..], "the GLB holds the same PNG");
            assert!(name.contains("BoxTextured.glb") && name.contains("image 0"), "{name}");
        }
        other => panic!("expected an embedded texture, found {other:?}"),
    }
    assert_eq!(gltf.materials[0].diffuse_texture, Some(TextureSource::File(png_path)));
    // The files' materials differ: only the GLB's has a name and metallicFactor 0.
    let (m, n) = (&glb.materials[0], &gltf.materials[0]);
    assert_eq!((m.name.as_str(), m.specular), ("Texture", Vec3::splat(0.04)));
    assert_eq!((n.name.as_str(), n.specular), ("material 0", Vec3::ONE), "metallic by default");
    assert_eq!((m.wrap, m.diffuse, m.alpha), (n.wrap, n.diffuse, n.alpha));
    assert_eq!((m.wrap, m.diffuse, m.alpha), ([TextureWrap::Repeat; 2], Vec3::ONE, AlphaMode::Opaque));
    // The UVs run to u = 6 (hence REPEAT); v is flipped: v' = 1 − v.
    assert_eq!(uv_bounds(&glb), (Vec2::ZERO, Vec2::new(6.0, 1.0)));
    let doc = read_json(&gltf_path);
    let bin = std::fs::read(model("BoxTextured/glTF/BoxTextured0.bin")).unwrap();
    let offset = doc["accessors"][3]["byteOffset"].as_u64().unwrap() as usize;
    for (i, uv) in glb.uvs.iter().enumerate() {
        let float = |k: usize| f32::from_le_bytes(bin[offset + 4 * k..][..4].try_into().unwrap());
        assert_eq!(*uv, Vec2::new(float(2 * i), 1.0 - float(2 * i + 1)), "uv {i}");
    }
}

#[test]
fn sampler_wrap_modes_and_a_missing_image() {
    let dir = Scratch::new();
    let folder = model("BoxTextured/glTF");
    for name in ["BoxTextured0.bin", "CesiumLogoFlat.png"] {
        std::fs::copy(folder.join(name), dir.path(name)).unwrap();
    }
    let mut doc = read_json(&folder.join("BoxTextured.gltf"));
    doc["samplers"][0]["wrapS"] = json!(33071);
    doc["samplers"][0]["wrapT"] = json!(33648);
    let path = dir.json("wrap.gltf", &doc);
    let m = &load_model(&path).materials[0];
    assert_eq!(m.wrap, [TextureWrap::Clamp, TextureWrap::Mirror]);
    let png = dir.path("CesiumLogoFlat.png");
    assert_eq!(m.diffuse_texture, Some(TextureSource::File(png.clone())));
    std::fs::remove_file(&png).unwrap();
    let (mesh, warnings) = load_mesh_with_warnings(&path).unwrap();
    let all = warnings.join("\n");
    assert_mentions(&all, &["wrap.gltf: material 0 baseColorTexture: image 0: file", "not found"]);
    assert_eq!((warnings.len(), &mesh.materials[0].diffuse_texture), (1, &None), "{all}");
}

#[test]
fn duck_is_placed_by_its_node_transform_with_normals_uvs_and_a_texture() {
    let path = model("Duck/Duck.glb");
    let bytes = std::fs::read(&path).unwrap();
    let (mesh, warnings) = load_mesh_with_warnings(&path).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    // From the JSON: node 0 (a scale) holds node 2 (the mesh, no transform).
    let doc = glb_json(&bytes);
    assert_eq!((doc["nodes"][0]["children"][0].as_u64(), doc["nodes"][2]["mesh"].as_u64()), (Some(2), Some(0)));
    assert!(doc["nodes"][2].get("matrix").is_none());
    let position = &doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"].as_u64().unwrap() as usize];
    let (lo, hi) = moved_bounds(matrix(&doc["nodes"][0]["matrix"]), vec3(&position["min"]), vec3(&position["max"]));
    let (mesh_lo, mesh_hi) = mesh.bounds().unwrap();
    assert_near(mesh_lo, lo, 1e-6, "min");
    assert_near(mesh_hi, hi, 1e-6, "max");
    assert!((hi.y - 1.6397).abs() < 1e-4, "raw height 163.97 scaled by 0.01: {hi}");
    assert_eq!((mesh.triangles.len(), mesh.positions.len()), (4_212, 2_399));
    assert_eq!((mesh.normals.len(), mesh.uvs.len()), (2_399, 2_399));
    let (uv_lo, uv_hi) = uv_bounds(&mesh);
    assert!(uv_lo.min_element() >= 0.0 && uv_hi.max_element() <= 1.0, "{uv_lo} {uv_hi}");
    let m = &mesh.materials[0];
    assert_eq!((mesh.materials.len(), m.name.as_str()), (1, "blinn3-fx"));
    match &m.diffuse_texture {
        Some(TextureSource::Embedded { bytes, .. }) => assert!(bytes.starts_with(b"\x89PNG")),
        other => panic!("expected an embedded PNG, found {other:?}"),
    }
    let info = mesh_info(&mesh);
    assert_eq!((info.triangles, info.has_normals, info.has_uvs, info.materials.len()), (4_212, true, true, 1));
    assert!(info.is_watertight(), "{info}");
    assert_eq!(info.defects.degenerate_triangles, 0, "{info}");
}

// ------------------------------------------------------- written here

#[test]
fn a_mesh_instanced_by_two_nodes_one_mirrored_keeps_its_winding() {
    let dir = Scratch::new();
    let (bin, accessors) = tetrahedron();
    let nodes = json!([
        { "mesh": 0, "translation": [-3.0, 0.0, 0.0] },
        { "children": [2] },
        { "mesh": 0, "scale": [-1.0, 1.0, 1.0], "translation": [3.0, 0.0, 0.0] },
    ]);
    let mut doc = document(&bin, accessors, tetrahedron_mesh(), nodes);
    doc["scenes"][0]["nodes"] = json!([0, 1]);
    let mesh = load_model(&dir.json("twins.gltf", &doc));
    assert_eq!((mesh.triangles.len(), mesh.positions.len()), (8, 24));
    assert_winding_agrees_with_normals(&mesh);
    for i in 0..12 {
        let (p, q) = (mesh.positions[i], mesh.positions[12 + i]);
        assert_eq!(q, Vec3::new(-(p.x + 3.0) + 3.0, p.y, p.z), "vertex {i} mirrored");
    }
    // One material (the default) for both instances.
    assert_eq!((mesh.materials.len(), mesh.materials[0].alpha), (1, AlphaMode::Opaque));
}

#[test]
fn strips_fans_small_indices_normalized_uvs_and_sparse_positions() {
    let dir = Scratch::new();
    let mut bin = Bin::default();
    // A unit quad as u8 positions with byteStride 4 (KHR_mesh_quantization).
    let quad_u8 = [0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 1, 1, 0, 0];
    let quad = bin.view(&quad_u8, Some(4));
    let strip = bin.view(&[0, 1, 2, 3], None);
    let uv16: Vec<u8> = [0u16, 0, 65535, 0, 0, 65535, 65535, 65535].iter().flat_map(|v| v.to_le_bytes()).collect();
    let uv16 = bin.view(&uv16, None);
    let fan = bin.view(&f32s(&[0., 0., 0., 1., 0., 0., 1., 1., 0., 0., 1., 0.]), None);
    let uv8 = bin.view(&[0, 255, 255, 255, 255, 0, 0, 0], None);
    let (sparse_index, sparse_value) = (bin.view(&[2], None), bin.view(&f32s(&[3., 3., 0.]), None));
    let mut fan_positions = accessor(fan, F32, 4, "VEC3");
    fan_positions["sparse"] = json!({
        "count": 1,
        "indices": { "bufferView": sparse_index, "componentType": U8 },
        "values": { "bufferView": sparse_value },
    });
    let mut uv16 = accessor(uv16, U16, 4, "VEC2");
    uv16["normalized"] = json!(true);
    let mut uv8 = accessor(uv8, U8, 4, "VEC2");
    uv8["normalized"] = json!(true);
    let accessors = json!([accessor(quad, U8, 4, "VEC3"), accessor(strip, U8, 4, "SCALAR"), uv16, fan_positions, uv8]);
    let meshes = json!([{ "primitives": [
        { "attributes": { "POSITION": 0, "TEXCOORD_0": 2 }, "indices": 1, "mode": 5 },
        { "attributes": { "POSITION": 3, "TEXCOORD_0": 4 }, "mode": 6 },
        { "attributes": { "POSITION": 3 }, "mode": 0 },
    ] }]);
    let mut doc = document(&bin, accessors, meshes, json!([{ "mesh": 0 }]));
    doc["extensionsRequired"] = json!(["KHR_mesh_quantization"]);
    let (mesh, warnings) = load_mesh_with_warnings(&dir.json("shapes.gltf", &doc)).unwrap();
    assert_mentions(&warnings.join("\n"), &["shapes.gltf: mesh 0 primitive 2: mode Points skipped"]);
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    // Strip (v0 v1 v2), (v1 v3 v2); fan (v1 v2 v0), (v2 v3 v0), offset by 4.
    assert_eq!(mesh.triangles, [[0, 1, 2], [1, 3, 2], [5, 6, 4], [6, 7, 4]]);
    for t in 0..4 {
        assert!(mesh.face_normal_area2(t).z > 0.0, "triangle {t} faces +z");
    }
    assert_eq!(mesh.positions[3], Vec3::new(1.0, 1.0, 0.0));
    assert_eq!(mesh.positions[6], Vec3::new(3.0, 3.0, 0.0), "sparse value");
    let uv = |u: f32, v: f32| Vec2::new(u, 1.0 - v);
    assert_eq!(mesh.uvs[..4], [uv(0., 0.), uv(1., 0.), uv(0., 1.), uv(1., 1.)]);
    assert_eq!(mesh.uvs[4..], [uv(0., 1.), uv(1., 1.), uv(1., 0.), uv(0., 0.)]);
    assert!(mesh.normals.is_empty(), "no NORMAL: the renderer computes them");
    // A primitive without TEXCOORD_0 drops the UVs of all.
    doc["meshes"][0]["primitives"][2]["mode"] = json!(4);
    doc["meshes"][0]["primitives"][2]["indices"] = json!(1);
    let mesh = load_model(&dir.json("some_uvs.gltf", &doc));
    assert_eq!((mesh.triangles.len(), mesh.uvs.len()), (5, 0));
}

#[test]
fn metallic_roughness_and_alpha_modes_become_phong_and_alpha() {
    let dir = Scratch::new();
    let (bin, accessors) = tetrahedron();
    let mut doc = document(&bin, accessors, tetrahedron_mesh(), json!([{ "mesh": 0 }]));
    let primitive = doc["meshes"][0]["primitives"][0].clone();
    let materials = [
        json!({ "name": "gold", "alphaMode": "BLEND", "pbrMetallicRoughness": {
            "baseColorFactor": [1.0, 0.8, 0.2, 0.5], "metallicFactor": 1.0, "roughnessFactor": 0.5,
        } }),
        json!({ "alphaMode": "MASK", "pbrMetallicRoughness": {
            "baseColorFactor": [0.2, 0.4, 0.6, 0.3],
        } }),
        json!({ "alphaMode": "MASK", "alphaCutoff": 0.25, "pbrMetallicRoughness": {
            "baseColorFactor": [0.2, 0.4, 0.6, 0.3], "roughnessFactor": 0.0,
            "baseColorTexture": { "index": 5, "texCoord": 1 } } }),
    ];
    doc["materials"] = json!(materials);
    let primitives: Vec<Value> = (0..4)
        .map(|k| {
            let mut p = primitive.clone();
            if k < 3 {
                p["material"] = json!(k);
            }
            p
        })
        .collect();
    doc["meshes"][0]["primitives"] = json!(primitives);
    let (mesh, warnings) = load_mesh_with_warnings(&dir.json("materials.gltf", &doc)).unwrap();
    let [gold, masked, cut, default] = &mesh.materials[..] else { panic!("{:?}", mesh.materials) };
    // n = 2/α² − 2 with α = 0.5² = 0.25: 30; specular = the base colour for a metal.
    assert_eq!((gold.name.as_str(), gold.shininess), ("gold", 30.0));
    assert_near(gold.specular, Vec3::new(1.0, 0.8, 0.2), 1e-6, "metal specular");
    assert_eq!((gold.opacity, gold.alpha, gold.diffuse), (0.5, AlphaMode::Blend, Vec3::new(1.0, 0.8, 0.2)));
    assert_eq!((masked.alpha, masked.opacity, masked.shininess), (AlphaMode::Mask { cutoff: 0.5 }, 0.3, 1.0));
    assert_eq!((masked.name.as_str(), masked.ambient), ("material 1", Vec3::new(0.2, 0.4, 0.6)));
    assert_eq!((cut.alpha, cut.shininess, &cut.diffuse_texture), (AlphaMode::Mask { cutoff: 0.25 }, 1000.0, &None));
    assert_eq!((default.alpha, default.diffuse), (AlphaMode::Opaque, Vec3::splat(0.6)));
    assert_eq!(mesh.triangle_materials, [[0; 4], [1; 4], [2; 4], [3; 4]].concat());
    let all = warnings.join("\n");
    assert_mentions(&all, &["material 2 baseColorTexture: uses TEXCOORD_1", "texture 5 does not exist"]);
    assert_eq!(warnings.len(), 2, "{all}");
}

#[test]
fn nodes_reached_twice_scenes_and_root_nodes() {
    let dir = Scratch::new();
    let (bin, accessors) = tetrahedron();
    // A cycle: node 1 is node 0's child and its parent.
    let nodes = json!([{ "children": [1] }, { "mesh": 0, "children": [0] }]);
    let mut doc = document(&bin, accessors, tetrahedron_mesh(), nodes);
    doc["scenes"][0]["nodes"] = json!([0]);
    let (mesh, warnings) = load_mesh_with_warnings(&dir.json("cycle.gltf", &doc)).unwrap();
    assert_eq!(mesh.triangles.len(), 4);
    assert_mentions(&warnings.join("\n"), &["node 0 is reached twice"]);
    // Without a default scene every root node (no node's child) is drawn.
    let moved = json!({ "mesh": 0, "translation": [5, 0, 0] });
    let nodes = json!([{ "mesh": 0 }, { "mesh": 0, "children": [2] }, moved]);
    doc["nodes"] = nodes;
    doc.as_object_mut().unwrap().remove("scene");
    let (mesh, warnings) = load_mesh_with_warnings(&dir.json("roots.gltf", &doc)).unwrap();
    assert_eq!((mesh.triangles.len(), warnings.len()), (12, 0));
    assert_eq!(mesh.bounds().unwrap().1.x, 6.0, "the child is placed by its own transform");
}

// ------------------------------------------------------------ bad input

#[test]
fn broken_files_fail_with_one_line_naming_the_file() {
    let dir = Scratch::new();
    let glb = std::fs::read(model("BoxTextured/BoxTextured.glb")).unwrap();
    assert_mentions(&load_err(&dir.write("cut.glb", &glb[..2000])), &["truncated", "4696 bytes"]);
    assert_mentions(&load_err(&dir.write("head.glb", &glb[..10])), &["truncated GLB header"]);
    let mut v1 = glb.clone();
    v1[4] = 1;
    assert_mentions(&load_err(&dir.write("v1.glb", &v1)), &["GLB version 1"]);
    let mut chunk = glb.clone();
    chunk[12..16].copy_from_slice(&100_000u32.to_le_bytes());
    assert_mentions(&load_err(&dir.write("chunk.glb", &chunk)), &["chunk at byte 12 runs past the end"]);
    assert_mentions(&load_err(&dir.write("bad.gltf", "{ \"asset\": ")), &["invalid glTF JSON"]);
    assert_mentions(&load_err(&dir.write("text.glb", "hello")), &["invalid glTF JSON"]);

    let boxed = read_json(&model("Box/Box.gltf"));
    let with = |name: &str, edit: &dyn Fn(&mut Value)| {
        let mut doc = boxed.clone();
        edit(&mut doc);
        load_err(&dir.json(name, &doc))
    };
    let long = with("long.gltf", &|d| d["buffers"][0]["byteLength"] = json!(10_000));
    assert_mentions(&long, &["buffer 0 has 648 bytes, fewer than its byteLength 10000"]);
    let b64 = with("b64.gltf", &|d| d["buffers"][0]["uri"] = json!("data:application/octet-stream;base64,AAA*AAA"));
    assert_mentions(&b64, &["bad base64"]);
    let view = with("view.gltf", &|d| d["accessors"][2]["count"] = json!(25));
    assert_mentions(&view, &["mesh 0 primitive 0: accessor 2: 25 elements of 12 bytes at 288 overrun buffer view 1"]);
    let far = with("far.gltf", &|d| d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(99));
    assert_mentions(&far, &["accessor 99 does not exist"]);
    let v1 = with("old.gltf", &|d| d["asset"]["version"] = json!("1.0"));
    assert_mentions(&v1, &["glTF version \"1.0\" is not supported"]);
    let draco = with("draco.gltf", &|d| d["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]));
    assert_mentions(&draco, &["requires the extension KHR_draco_mesh_compression"]);
    let empty = with("empty.gltf", &|d| d["scenes"][0]["nodes"] = json!([]));
    assert_mentions(&empty, &["no triangles"]);
    let float = with("float.gltf", &|d| d["meshes"][0]["primitives"][0]["indices"] = json!(1));
    assert_mentions(&float, &["accessor 1: indices must be unsigned integers"]);

    let (mut bin, accessors) = tetrahedron();
    bin.bytes[288..292].copy_from_slice(&99u32.to_le_bytes());
    let doc = document(&bin, accessors, tetrahedron_mesh(), json!([{ "mesh": 0 }]));
    assert_mentions(&load_err(&dir.json("index.gltf", &doc)), &["vertex index 99 is out of range (12 vertices)"]);

    let lonely = dir.write("BoxTextured.gltf", std::fs::read(model("BoxTextured/glTF/BoxTextured.gltf")).unwrap());
    assert_mentions(&load_err(&lonely), &["BoxTextured0.bin: file not found"]);
}

/// Every number in `value` (a pointer to each), for mutation.
fn number_paths(value: &Value, path: String, out: &mut Vec<String>) {
    match value {
        Value::Number(_) => out.push(path),
        Value::Array(items) => items.iter().enumerate().for_each(|(i, v)| number_paths(v, format!("{path}/{i}"), out)),
        Value::Object(map) => map.iter().for_each(|(k, v)| number_paths(v, format!("{path}/{k}"), out)),
        _ => {}
    }
}

/// Numbers set to edge values in the JSON, and bytes flipped, cut or
/// spliced in GLB files: every result is a clean `Ok` or `Err`.
#[test]
fn mutated_gltf_files_never_panic() {
    let dir = Scratch::new();
    let mut rng = Lcg(11);
    let (bin, accessors) = tetrahedron();
    let tetra = document(&bin, accessors, tetrahedron_mesh(), json!([{ "mesh": 0, "rotation": [0, 0, 0, 1] }]));
    let edges = [json!(0), json!(1), json!(-1), json!(3), json!(99), json!(4294967295u64), json!(1e30), json!(0.5)];
    for (k, original) in [read_json(&model("Box/Box.gltf")), tetra].iter().enumerate() {
        let mut paths = Vec::new();
        number_paths(original, String::new(), &mut paths);
        for round in 0..150 {
            let mut doc = original.clone();
            for _ in 0..1 + rng.below(3) {
                *doc.pointer_mut(&paths[rng.below(paths.len())]).unwrap() = edges[rng.below(edges.len())].clone();
            }
            if let Ok(mesh) = load_mesh(&dir.json(&format!("mutant_{k}_{round}.gltf"), &doc)) {
                mesh_info(&mesh);
            }
        }
    }
    for (k, name) in ["BoxTextured/BoxTextured.glb", "Duck/Duck.glb"].iter().enumerate() {
        let original = std::fs::read(model(name)).unwrap();
        for round in 0..40 {
            let mut bytes = original.clone();
            let at = rng.below(bytes.len());
            match rng.below(3) {
                0 => (0..1 + rng.below(8)).for_each(|_| {
                    let i = rng.below(bytes.len());
                    bytes[i] ^= 1 << rng.below(8);
                }),
                1 => bytes.truncate(at),
                _ => {
                    let chunk = bytes[at..(at + rng.below(64)).min(bytes.len())].to_vec();
                    let to = rng.below(bytes.len());
                    bytes.splice(to..to, chunk);
                }
            }
            if let Ok(mesh) = load_mesh(&dir.write(&format!("mutant_{k}_{round}.glb"), &bytes)) {
                mesh_info(&mesh);
            }
        }
    }
}
