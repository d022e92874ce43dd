//! Mesh import and model statistics: the real models in tests/data/models must
//! load with the counts and topology their SOURCES.md records; small files
//! written here cover each format feature and each kind of bad input.

mod common;

use chiaro::geometry::{AlphaMode, FileMaterial, TextureSource, TriMesh};
use chiaro::import::{load_mesh, load_mesh_with_warnings, mesh_info, Defects, MAX_FILE_BYTES};
use chiaro::scene::TextureWrap;
use common::mesh::{corners, load_err, load_model};
use common::{assert_mentions, model, Lcg, Scratch};
use glam::{Vec2, Vec3};
use std::path::Path;

// ---------------------------------------------------------------- helpers

fn material<'a>(mesh: &'a TriMesh, name: &str) -> &'a FileMaterial {
    mesh.materials.iter().find(|m| m.name == name).unwrap_or_else(|| panic!("no material {name}"))
}

/// The file of a texture that must be a file.
fn texture_file(texture: &Option<TextureSource>) -> &Path {
    match texture {
        Some(TextureSource::File(path)) => path,
        other => panic!("expected a texture file, found {other:?}"),
    }
}

// ---------------------------------------------------------- real models

/// What SOURCES.md says about a model: file, triangles, welded vertices,
/// materials, normals, uvs, components, boundary edges, Euler characteristic,
/// watertight (None: not stated there, not checked).
type Expected = (&'static str, usize, usize, usize, bool, bool, Option<usize>, Option<usize>, Option<i64>, bool);

#[rustfmt::skip]
const MODELS: [Expected; 8] = [
    ("teapot/mcguire/teapot.obj",                  15_704, 7_850, 1, false, true,  Some(2),  Some(0),  Some(-2),  true),
    ("spot/spot_triangulated.obj",                  5_856, 2_930, 0, false, true,  Some(1),  Some(0),  Some(2),   true),
    ("scenes/cornell_box/CornellBox-Original.obj",     36,    28, 8, false, false, None,     None,     None,      false),
    ("textured/mcguire_cube/cube.obj",                 12,     8, 1, true,  true,  Some(1),  Some(0),  Some(2),   true),
    ("classic/mori_knob/testObj.obj",              11_970, 6_091, 5, true,  true,  Some(45), Some(44), None,      false),
    ("cad/trimesh_parts/featuretype.STL",           3_476, 1_722, 0, false, false, Some(1),  Some(0),  Some(-16), true),
    ("cad/trimesh_parts/angle_block.STL",             704,   352, 0, false, false, Some(1),  Some(0),  Some(0),   true),
    ("cad/trimesh_parts/1002_tray_bottom.STL",      4_520, 2_216, 0, false, false, Some(1),  Some(0),  Some(-44), true),
];

#[test]
fn every_model_loads_with_its_true_counts_and_topology() {
    for &(file, triangles, welded, materials, normals, uvs, components, boundary, euler, closed) in &MODELS {
        let start = std::time::Instant::now();
        let (mesh, warnings) = load_mesh_with_warnings(&model(file)).unwrap();
        println!("{file}: loaded in {:?}", start.elapsed());
        let info = mesh_info(&mesh);
        let what = |field: &str| format!("{file}: {field}\n{info}");
        assert_eq!(info.triangles, triangles, "{}", what("triangles"));
        assert_eq!(info.welded_vertices, welded, "{}", what("welded vertices"));
        assert_eq!(info.materials.len(), materials, "{}", what("materials"));
        assert_eq!((info.has_normals, info.has_uvs), (normals, uvs), "{}", what("normals, uvs"));
        assert_eq!(info.is_watertight(), closed, "{}", what("watertight"));
        assert_eq!(info.defects.degenerate_triangles, 0, "{}", what("degenerate"));
        let stated = [(components, info.components, "components"), (boundary, info.defects.boundary_edges, "boundary edges")];
        for (expected, got, field) in stated {
            if let Some(expected) = expected {
                assert_eq!(got, expected, "{}", what(field));
            }
        }
        if let Some(x) = euler {
            assert_eq!(info.euler_characteristic, x, "{}", what("Euler characteristic"));
        }
        // Only the Cornell box has something to warn about: 8 unused vertices.
        assert_eq!(!warnings.is_empty(), file.contains("Cornell"), "{file}: {warnings:?}");
    }
}

#[test]
fn cornell_box_negative_indices_materials_and_duplicate_faces() {
    let (mesh, warnings) = load_mesh_with_warnings(&model("scenes/cornell_box/CornellBox-Original.obj")).unwrap();
    // `f -4 -3 -2 -1` after the floor's 4 vertices: the floor's first triangle.
    let floor = [Vec3::new(-1.01, 0.0, 0.99), Vec3::new(1.0, 0.0, 0.99), Vec3::new(1.0, 0.0, -1.04)];
    assert_eq!(corners(&mesh, 0), floor);
    let names: Vec<&str> = mesh.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["leftWall", "rightWall", "floor", "ceiling", "backWall", "shortBox", "tallBox", "light"]);
    assert_eq!(mesh.materials[mesh.triangle_materials[0] as usize].name, "floor");
    assert_eq!(mesh.materials[mesh.triangle_materials[35] as usize].name, "light");
    assert_eq!(material(&mesh, "leftWall").diffuse, Vec3::new(0.63, 0.065, 0.05));
    assert_eq!(material(&mesh, "leftWall").shininess, 10.0);
    // 72 `v` lines; each box's repeated side quad leaves its own 4 unused.
    assert_eq!(mesh.positions.len(), 64);
    assert_mentions(&warnings.join("\n"), &["8 of 72 vertices"]);
    let info = mesh_info(&mesh);
    // Each box repeats one side quad: 2 duplicate triangles per box.
    assert_eq!(info.defects.duplicate_triangles, 4, "{info}");
    assert!(info.defects.boundary_edges > 0 && info.defects.non_manifold_edges > 0, "{info}");
}

#[test]
fn mcguire_cube_relative_v_vt_vn_indices_and_malformed_tr_line() {
    let mesh = load_model(&model("textured/mcguire_cube/cube.obj"));
    assert_eq!(mesh.positions.len(), 24);
    // f -8/-4/-6 -7/-3/-6 -6/-2/-6: v1 v2 v3, vt1 vt2 vt3, vn1.
    let t = mesh.triangles[0].map(|i| i as usize);
    assert_eq!(t.map(|i| mesh.positions[i]), [Vec3::new(-0.5, 0.5, -0.5), Vec3::new(-0.5, 0.5, 0.5), Vec3::new(0.5, 0.5, 0.5)]);
    assert_eq!(t.map(|i| mesh.uvs[i]), [Vec2::new(0.0, 1.0), Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)]);
    // Every file normal is its face's normal: the vn indices resolved right.
    for (k, tri) in mesh.triangles.iter().enumerate() {
        let face = mesh.face_normal_area2(k).normalize();
        for &i in tri {
            assert!(mesh.normals[i as usize].dot(face) > 0.999, "triangle {k}");
        }
    }
    let m = &mesh.materials[0];
    assert_eq!((m.name.as_str(), m.opacity, m.shininess), ("default", 1.0, 10.0));
    assert_eq!((m.diffuse, m.specular), (Vec3::ONE, Vec3::splat(0.2)));
    let texture = texture_file(&m.diffuse_texture);
    assert!(texture.ends_with("textured/mcguire_cube/default.png") && texture.is_file());
}

#[test]
fn mori_knob_faces_without_uvs_load_with_zero_uvs() {
    let mesh = load_model(&model("classic/mori_knob/testObj.obj"));
    assert_eq!((mesh.uvs.len(), mesh.normals.len()), (mesh.positions.len(), mesh.positions.len()));
    let names: Vec<&str> = mesh.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["BackGroundMat", "InnerMat", "LTELogo", "Material", "OuterMat"]);
    // The two `v//vn` faces are the whole group "Material": UVs (0, 0).
    let material_id = 3;
    let tris: Vec<usize> = (0..mesh.triangles.len()).filter(|&t| mesh.triangle_materials[t] == material_id).collect();
    assert_eq!(tris.len(), 2);
    assert!(tris.iter().all(|&t| mesh.triangles[t].iter().all(|&i| mesh.uvs[i as usize] == Vec2::ZERO)));
    assert_eq!(material(&mesh, "LTELogo").shininess, 200.0);
}

#[test]
fn teapot_material_texture_is_resolved_next_to_the_mtl() {
    let mesh = load_model(&model("teapot/mcguire/teapot.obj"));
    let m = &mesh.materials[0];
    assert_eq!(m.opacity, 1.0);
    assert!(texture_file(&m.diffuse_texture).ends_with("teapot/mcguire/default.png"));
    assert!(mesh.triangle_materials.iter().all(|&id| id == 0));
}

// ------------------------------------------------------------------ STL

fn binary_stl(header: &[u8], mesh: &TriMesh) -> Vec<u8> {
    let mut out = header.to_vec();
    out.resize(80, b' ');
    out.extend((mesh.triangles.len() as u32).to_le_bytes());
    for t in 0..mesh.triangles.len() {
        out.extend([0u8; 12]);
        for p in corners(mesh, t) {
            out.extend(p.to_array().iter().flat_map(|c| c.to_le_bytes()));
        }
        out.extend([0u8; 2]);
    }
    out
}

fn ascii_stl(mesh: &TriMesh) -> String {
    let mut out = String::from("solid test\r\n");
    for t in 0..mesh.triangles.len() {
        out += "  facet normal 0.000000e+000 0.000000e+000 1.000000e+000\r\n    outer loop\r\n";
        for p in corners(mesh, t) {
            out += &format!("      vertex {} {} {}\r\n", p.x, p.y, p.z);
        }
        out += "    endloop\r\n  endfacet\r\n";
    }
    out + "endsolid test\r\n"
}

#[test]
fn stl_ascii_and_binary_of_the_same_geometry_give_equal_meshes() {
    let dir = Scratch::new();
    // ASCII (CRLF, 3-digit exponents) → binary whose header starts with "solid".
    let tray = load_model(&model("cad/trimesh_parts/1002_tray_bottom.STL"));
    let binary = dir.write("tray_binary.stl", binary_stl(b"solid tray, but binary", &tray));
    assert_eq!(load_model(&binary), tray);
    assert_eq!(tray.bounds(), Some((Vec3::new(0.0, 0.0, -355.6), Vec3::new(355.6, 3.175, 0.0))));
    // Binary → ASCII.
    let part = load_model(&model("cad/trimesh_parts/featuretype.STL"));
    let ascii = dir.write("featuretype_ascii.stl", ascii_stl(&part));
    assert_eq!(load_model(&ascii), part);
    assert!(part.normals.is_empty() && part.uvs.is_empty());
}

#[test]
fn binary_stl_whose_header_starts_with_solid_is_read_as_binary() {
    let path = model("cad/trimesh_parts/angle_block.STL");
    assert!(std::fs::read(&path).unwrap().starts_with(b"solid angle_block"));
    assert_eq!(load_model(&path).triangles.len(), 704);
}

// ------------------------------------------------------------------ PLY

/// How a test PLY file is written.
#[derive(Clone, Copy)]
struct PlyStyle {
    format: &'static str,
    double: bool,
    normals: bool,
    uvs: Option<(&'static str, &'static str)>,
    /// Count and index types of the face list, and its name.
    list: (&'static str, &'static str, &'static str),
    extras: bool,
}

const PLY_BASE: PlyStyle = PlyStyle {
    format: "ascii",
    double: false,
    normals: true,
    uvs: Some(("u", "v")),
    list: ("uchar", "int", "vertex_indices"),
    extras: false,
};

/// A unit cube: 8 vertices, 6 quads and one pentagon (15 triangles).
fn ply_fixture() -> (Vec<[f32; 8]>, Vec<Vec<u32>>) {
    let vertices = (0..8)
        .map(|i| {
            let p = [(i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32];
            [p[0], p[1], p[2], p[0] - 0.5, p[1] - 0.5, p[2] - 0.5, p[0] * 0.25, p[1] * 0.75]
        })
        .collect();
    let faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let mut faces: Vec<Vec<u32>> = faces.iter().map(|f| f.to_vec()).collect();
    faces.push(vec![0, 1, 3, 7, 6]);
    (vertices, faces)
}

fn ply_header(style: PlyStyle, faces: usize) -> String {
    let scalar = if style.double { "double" } else { "float" };
    let mut h = format!("ply\nformat {} 1.0\ncomment written by a test\nelement vertex 8\n", style.format);
    let names = if style.normals { &["x", "y", "z", "nx", "ny", "nz"][..] } else { &["x", "y", "z"][..] };
    for name in names {
        h += &format!("property {scalar} {name}\n");
    }
    if let Some((u, v)) = style.uvs {
        h += &format!("property float {u}\nproperty float {v}\n");
    }
    if style.extras {
        h += "property uchar red\n";
    }
    let (count_type, index_type, list_name) = style.list;
    h += &format!("element face {faces}\nproperty list {count_type} {index_type} {list_name}\n");
    if style.extras {
        h += "property int flags\nelement edge 1\nproperty int vertex1\nproperty int vertex2\n";
    }
    h + "end_header\n"
}

/// Appends one value of PLY type `ty` in the style's encoding.
fn put(out: &mut Vec<u8>, format: &str, ty: &str, value: f64) {
    if format == "ascii" {
        return out.extend(format!("{value} ").bytes());
    }
    macro_rules! bytes {
        ($v:expr) => {
            if format == "binary_big_endian" {
                $v.to_be_bytes().to_vec()
            } else {
                $v.to_le_bytes().to_vec()
            }
        };
    }
    out.extend(match ty {
        "float" => bytes!(value as f32),
        "double" => bytes!(value),
        "uchar" => vec![value as u8],
        "ushort" => bytes!(value as u16),
        "int" => bytes!(value as i32),
        "uint" => bytes!(value as u32),
        _ => panic!("type {ty}"),
    });
}

fn write_ply(style: PlyStyle) -> Vec<u8> {
    let (vertices, faces) = ply_fixture();
    let mut out = ply_header(style, faces.len()).into_bytes();
    let f = style.format;
    let scalar = if style.double { "double" } else { "float" };
    let end_line = |out: &mut Vec<u8>| {
        if f == "ascii" {
            out.push(b'\n')
        }
    };
    for v in &vertices {
        let coordinates = if style.normals { 6 } else { 3 };
        v[..coordinates].iter().for_each(|&c| put(&mut out, f, scalar, c as f64));
        if style.uvs.is_some() {
            v[6..].iter().for_each(|&c| put(&mut out, f, "float", c as f64));
        }
        if style.extras {
            put(&mut out, f, "uchar", 200.0);
        }
        end_line(&mut out);
    }
    let (count_type, index_type, _) = style.list;
    for face in &faces {
        put(&mut out, f, count_type, face.len() as f64);
        face.iter().for_each(|&i| put(&mut out, f, index_type, i as f64));
        if style.extras {
            put(&mut out, f, "int", -1.0);
        }
        end_line(&mut out);
    }
    if style.extras {
        put(&mut out, f, "int", 0.0);
        put(&mut out, f, "int", 1.0);
        end_line(&mut out);
    }
    out
}

#[test]
fn ply_ascii_binary_little_and_big_endian_give_equal_meshes() {
    let dir = Scratch::new();
    let styles = [
        PLY_BASE,
        PlyStyle { double: true, uvs: Some(("s", "t")), list: ("uchar", "uint", "vertex_indices"), ..PLY_BASE },
        PlyStyle { normals: false, uvs: None, list: ("ushort", "int", "vertex_index"), extras: true, ..PLY_BASE },
        PlyStyle { uvs: Some(("texture_u", "texture_v")), list: ("int", "ushort", "vertex_indices"), ..PLY_BASE },
    ];
    for (k, style) in styles.into_iter().enumerate() {
        let ascii = load_model(&dir.write(&format!("{k}_ascii.ply"), write_ply(style)));
        for format in ["binary_little_endian", "binary_big_endian"] {
            let binary = load_model(&dir.write(&format!("{k}_{format}.PLY"), write_ply(PlyStyle { format, ..style })));
            assert_eq!(binary, ascii, "style {k}, {format}");
        }
        assert_eq!((ascii.positions.len(), ascii.triangles.len()), (8, 15), "style {k}");
        assert_eq!(ascii.normals.is_empty(), !style.normals, "style {k}");
        assert_eq!(ascii.uvs.is_empty(), style.uvs.is_none(), "style {k}");
        if style.uvs.is_some() {
            assert_eq!(ascii.uvs[3], Vec2::new(0.25, 0.75), "style {k}");
        }
        if style.normals {
            assert!((ascii.normals[0] - Vec3::splat(-0.5).normalize()).length() < 1e-6);
        }
        // The pentagon [0, 1, 3, 7, 6] is fanned from its first vertex.
        assert_eq!(ascii.triangles[12..], [[0, 1, 3], [0, 3, 7], [0, 7, 6]], "style {k}");
        assert!(mesh_info(&ascii).triangles == 15);
    }
}

// ------------------------------------------------------------------ OBJ

#[test]
fn obj_negative_indices_quads_and_pentagons() {
    let dir = Scratch::new();
    let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\n\
               f 1 2 3 4 5\n\
               v 2 0 0\nv 2 1 0\n\
               f -2 -1 3 -6\n\
               f -2 2 -6\n";
    let mesh = load_model(&dir.write("polygons.obj", obj));
    let p = |x: f32, y: f32| Vec3::new(x, y, 0.0);
    let expected = [
        [p(0., 0.), p(1., 0.), p(1., 1.)],
        [p(0., 0.), p(1., 1.), p(0., 1.)],
        [p(0., 0.), p(0., 1.), p(0.5, 1.5)],
        [p(2., 0.), p(2., 1.), p(1., 1.)],
        [p(2., 0.), p(1., 1.), p(1., 0.)],
        [p(2., 0.), p(1., 0.), p(1., 0.)],
    ];
    let got: Vec<[Vec3; 3]> = (0..mesh.triangles.len()).map(|t| corners(&mesh, t)).collect();
    assert_eq!(got, expected);
    assert!(mesh.materials.is_empty() && mesh.triangle_materials.is_empty());
}

#[test]
fn obj_faces_with_and_without_uvs_mix() {
    let dir = Scratch::new();
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0.25 0.75\nvn 0 0 2\n\
               f 1/1/1 2/1/1 3/1/1\nf 2//1 4//1 3//1\n";
    let mesh = load_model(&dir.write("mixed.obj", obj));
    assert_eq!(mesh.positions.len(), 6); // v2 and v3 appear with and without vt
    assert_eq!(mesh.uvs.iter().filter(|&&uv| uv == Vec2::new(0.25, 0.75)).count(), 3);
    assert_eq!(mesh.uvs.iter().filter(|&&uv| uv == Vec2::ZERO).count(), 3);
    assert!(mesh.normals.iter().all(|&n| n == Vec3::Z), "normalised file normals");
    // One corner without vn: no file normals at all.
    let partial = load_model(&dir.write("partial.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3\n"));
    assert!(partial.normals.is_empty() && partial.uvs.is_empty());
}

#[test]
fn mtl_values_are_parsed_and_bad_lines_only_warn() {
    let dir = Scratch::new();
    dir.write("mats/textures/checker.png", b"not really a png");
    let mtl = "# library\nnewmtl a\nKa 0.1 0.2 0.3\nKd 0.4 0.5 0.6 # comment\nKs 0.7 0.8 0.9\nNs 42\nd 0.25\nTr 0.9\n\
               map_Kd -s 1 1 1 -o 0 0 0 -clamp on textures/checker.png\n\
               newmtl b\nKd 0.5\nTr 0.3\n\
               newmtl c\nTr 0  illum 2\nKd 1 x 1\nmap_Kd missing.png\nKe 1 1 1\nillum 2\n";
    dir.write("mats/lib.mtl", mtl);
    let obj = "mtllib mats/lib.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n\
               f 1 2 3\nusemtl a\nf 1 2 3\nusemtl b\nf 1 2 3\nusemtl c\nf 1 2 3\nusemtl zz\nf 1 2 3\n";
    let (mesh, warnings) = load_mesh_with_warnings(&dir.write("scene.obj", obj)).unwrap();
    let names: Vec<&str> = mesh.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["a", "b", "c", "zz", ""]);
    assert_eq!(mesh.triangle_materials, [4, 0, 1, 2, 3]);
    let a = material(&mesh, "a");
    assert_eq!((a.ambient, a.diffuse, a.specular), (Vec3::new(0.1, 0.2, 0.3), Vec3::new(0.4, 0.5, 0.6), Vec3::new(0.7, 0.8, 0.9)));
    assert_eq!((a.shininess, a.opacity), (42.0, 0.25), "d wins over Tr");
    assert_eq!(texture_file(&a.diffuse_texture), dir.path("mats/textures/checker.png"));
    assert_eq!(a.wrap, [TextureWrap::Clamp; 2], "-clamp on");
    let b = material(&mesh, "b");
    assert_eq!(b.diffuse, Vec3::splat(0.5));
    assert!((b.opacity - 0.7).abs() < 1e-6, "opacity = 1 - Tr without d: {}", b.opacity);
    let c = material(&mesh, "c");
    assert_eq!((c.opacity, c.diffuse, c.diffuse_texture.as_ref()), (1.0, FileMaterial::DEFAULT_GREY.diffuse, None));
    let all = warnings.join("\n");
    assert_mentions(
        &all,
        &["lib.mtl: line 15: Kd: bad colour", "missing.png", "1 material(s) not defined by any material library", "\"zz\""],
    );
    assert_eq!(warnings.len(), 3, "{all}");
}

#[test]
fn mtl_opacity_and_bump_maps_resolve_next_to_the_mtl_and_clamp_sets_the_wrap() {
    let dir = Scratch::new();
    for name in ["diffuse.png", "alpha.png", "height.png", "bumpy.png"] {
        dir.write(&format!("mats/tex/{name}"), b"not really a png");
    }
    let mtl = "newmtl leaf\nmap_Kd -clamp on tex/diffuse.png\nmap_d -imfchan m tex/alpha.png\n\
               map_Bump -bm 0.5 tex/height.png\n\
               newmtl rock\nmap_Kd -clamp off tex\\diffuse.png\nbump -bm 2 -clamp on tex/bumpy.png\n\
               norm tex/bumpy.png\nmap_d gone.png\n";
    dir.write("mats/lib.mtl", mtl);
    let obj = "mtllib mats/lib.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n\
               usemtl leaf\nf 1 2 3\nusemtl rock\nf 1 2 3\n";
    let (mesh, warnings) = load_mesh_with_warnings(&dir.write("plant.obj", obj)).unwrap();
    let tex = |name: &str| dir.path("mats/tex").join(name);
    let leaf = material(&mesh, "leaf");
    assert_eq!(texture_file(&leaf.diffuse_texture), tex("diffuse.png"));
    assert_eq!(texture_file(&leaf.opacity_texture), tex("alpha.png"));
    assert_eq!(texture_file(&leaf.bump_texture), tex("height.png"));
    assert_eq!((leaf.wrap, leaf.alpha), ([TextureWrap::Clamp; 2], AlphaMode::Blend));
    let rock = material(&mesh, "rock");
    assert_eq!(texture_file(&rock.diffuse_texture), tex("diffuse.png"));
    assert_eq!(texture_file(&rock.bump_texture), tex("bumpy.png"));
    assert_eq!(rock.wrap, [TextureWrap::Repeat; 2], "only map_Kd's -clamp sets the wrap");
    assert_eq!((&rock.normal_texture, &rock.opacity_texture), (&None, &None), "norm is no normal map");
    assert_mentions(&warnings.join("\n"), &["lib.mtl: line 9", "map_d: texture", "gone.png"]);
    assert_eq!(warnings.len(), 1, "{warnings:?}");
}

#[test]
fn missing_mtl_warns_and_uses_the_default_material() {
    let dir = Scratch::new();
    let obj = "mtllib nothere.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let (mesh, warnings) = load_mesh_with_warnings(&dir.write("lonely.obj", obj)).unwrap();
    assert_mentions(&warnings.join("\n"), &["lonely.obj: line 1", "nothere.mtl", "file not found"]);
    assert_eq!(mesh.materials, [FileMaterial { name: "red".into(), ..FileMaterial::DEFAULT_GREY }]);
    assert_eq!(mesh.triangle_materials, [0]);
}

// ------------------------------------------------------------ bad input

#[test]
fn missing_directory_empty_and_unknown_files_are_refused() {
    let dir = Scratch::new();
    assert_mentions(&load_err(&dir.path("no_such_model.obj")), &["file not found"]);
    std::fs::create_dir(dir.path("folder.stl")).unwrap();
    assert_mentions(&load_err(&dir.path("folder.stl")), &["is a directory"]);
    for name in ["empty.obj", "empty.stl", "empty.ply"] {
        assert_mentions(&load_err(&dir.write(name, b"")), &["file is empty"]);
    }
    for name in ["model.3ds", "model"] {
        assert_mentions(&load_err(&dir.write(name, b"solid x\nendsolid x\n")), &["unknown model format", ".obj, .stl, .ply, .gltf, .glb"]);
    }
    let big = dir.write("huge.stl", b"");
    std::fs::File::options().write(true).open(&big).unwrap().set_len(MAX_FILE_BYTES + 1).unwrap();
    assert_mentions(&load_err(&big), &["over the limit", "MAX_FILE_BYTES"]);
}

#[test]
fn truncated_binary_stl_says_expected_and_actual_size() {
    let dir = Scratch::new();
    let bytes = std::fs::read(model("cad/trimesh_parts/featuretype.STL")).unwrap();
    let cut = dir.write("cut.stl", &bytes[..bytes.len() - 100]);
    assert_mentions(&load_err(&cut), &["3476 facets", "173884 bytes are expected", "173784 bytes"]);
    let bytes = std::fs::read(model("cad/trimesh_parts/angle_block.STL")).unwrap();
    let cut = dir.write("cut_solid.stl", &bytes[..1000]);
    assert_mentions(&load_err(&cut), &["truncated", "35284 bytes are expected", "1000 bytes"]);
}

#[test]
fn garbage_and_renamed_png_are_refused_in_every_format() {
    let dir = Scratch::new();
    let png = std::fs::read(model("textured/mcguire_cube/default.png")).unwrap();
    let mut seed = 12345u32;
    let garbage: Vec<u8> = (0..5000)
        .map(|_| {
            seed = seed.wrapping_mul(1664525).wrapping_add(1013904223);
            (seed >> 24) as u8
        })
        .collect();
    for (ext, png_says) in [("stl", "not an STL file"), ("obj", "binary data"), ("ply", "not a PLY file")] {
        assert_mentions(&load_err(&dir.write(&format!("image.{ext}"), &png)), &[png_says]);
        load_err(&dir.write(&format!("garbage.{ext}"), &garbage));
        load_err(&dir.write(&format!("text.{ext}"), "hello, world\nthis is not a model\n"));
    }
    assert_mentions(&load_err(&dir.write("tiny.stl", b"xyz")), &["too short"]);
    assert_mentions(&load_err(&dir.write("words.stl", "solid x\nhello world\n")), &["line 2", "not ASCII STL"]);
    assert_mentions(&load_err(&dir.write("open.stl", "solid x\nfacet normal 0 0 1\nouter loop\n")), &["ends inside a facet"]);
    assert_mentions(&load_err(&dir.write("points.obj", "v 0 0 0\nv 1 0 0\n")), &["no faces"]);
}

#[test]
fn non_finite_coordinates_are_refused_with_their_place() {
    let dir = Scratch::new();
    let obj = "v 0 0 0\nv 1 0 0\nv 0 NaN 0\nf 1 2 3\n";
    assert_mentions(&load_err(&dir.write("nan.obj", obj)), &["line 3", "vertex 3", "non-finite"]);
    assert_mentions(&load_err(&dir.write("inf.obj", "v 0 0 inf\n")), &["line 1", "non-finite"]);
    let stl = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 nan\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n";
    assert_mentions(&load_err(&dir.write("nan_ascii.stl", stl)), &["line 5", "non-finite"]);
    let tri =
        TriMesh { positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(0.0, f32::NAN, 0.0)], triangles: vec![[0, 1, 2]], ..TriMesh::default() };
    assert_mentions(&load_err(&dir.write("nan_binary.stl", binary_stl(b"x", &tri))), &["facet 1", "non-finite"]);
    let mut ply = write_ply(PlyStyle { format: "binary_little_endian", normals: false, uvs: None, ..PLY_BASE });
    let data = ply.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    ply[data + 12..data + 16].copy_from_slice(&f32::INFINITY.to_le_bytes()); // vertex 1, x
    assert_mentions(&load_err(&dir.write("inf.ply", ply)), &["vertex 1 (counting from 0)", "non-finite"]);
}

#[test]
fn indices_out_of_range_are_refused() {
    let dir = Scratch::new();
    let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n";
    assert_mentions(&load_err(&dir.write("far.obj", format!("{tri}f 1 2 9\n"))), &["line 5", "vertex index 9 is out of range"]);
    assert_mentions(&load_err(&dir.write("before.obj", format!("{tri}f 1/-9 2/1 3/1\n"))), &["line 5", "points before the first"]);
    assert_mentions(&load_err(&dir.write("zero.obj", format!("{tri}f 0 1 2\n"))), &["line 5", "index 0"]);
    assert_mentions(&load_err(&dir.write("line.obj", format!("{tri}f 1 2\n"))), &["line 5", "at least 3"]);
    assert_mentions(&load_err(&dir.write("text.obj", format!("{tri}f 1 2 x\n"))), &["line 5", "bad vertex index"]);
    let ply = String::from_utf8(write_ply(PLY_BASE)).unwrap();
    assert!(ply.contains("\n4 1 3 7 5 \n"));
    let ply = ply.replace("\n4 1 3 7 5 \n", "\n4 1 3 8 5 \n");
    assert_mentions(&load_err(&dir.write("far.ply", ply)), &["face 5 (counting from 0)", "vertex index 8 is out of range"]);
}

#[test]
fn a_face_scalar_named_like_the_index_list_is_skipped_in_every_encoding() {
    let dir = Scratch::new();
    let header = |format: &str| {
        format!(
            "ply\nformat {format} 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
             element face 1\nproperty uchar vertex_index\nproperty list uchar int vertex_indices\nend_header\n"
        )
    };
    let mut binary = header("binary_little_endian").into_bytes();
    for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        binary.extend(v.to_le_bytes());
    }
    binary.extend([7, 3]);
    for i in [0i32, 1, 2] {
        binary.extend(i.to_le_bytes());
    }
    let ascii = header("ascii") + "0 0 0\n1 0 0\n0 1 0\n7 3 0 1 2\n";
    let from_binary = load_model(&dir.write("scalar.ply", binary));
    assert_eq!(from_binary.triangles, vec![[0, 1, 2]]);
    assert_eq!(from_binary, load_model(&dir.write("scalar_ascii.ply", ascii)));
}

#[test]
fn ply_headers_that_lie_fail_fast() {
    let dir = Scratch::new();
    let header = |counts: &str| format!("ply\nformat binary_little_endian 1.0\n{counts}end_header\n");
    let faces = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 60000000\nproperty list uchar int vertex_indices\n";
    assert_mentions(&load_err(&dir.write("many.ply", header(faces))), &["MAX_TRIANGLES"]);
    let faces = "element vertex 4000000\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n";
    assert_mentions(&load_err(&dir.write("short.ply", header(faces))), &["truncated"]);
    let huge = "element vertex 99999999999999999999999\nproperty float x\n";
    assert_mentions(&load_err(&dir.write("overflow.ply", header(huge))), &["invalid PLY"]);
    let cloud = "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
    assert_mentions(&load_err(&dir.write("cloud.ply", header(cloud))), &["no \"face\" element"]);
    let mut cut = write_ply(PlyStyle { format: "binary_big_endian", ..PLY_BASE });
    cut.truncate(cut.len() - 10);
    assert_mentions(&load_err(&dir.write("cut.ply", cut)), &["invalid PLY"]);
}

#[test]
fn loading_never_modifies_the_input() {
    let path = model("classic/mori_knob/testObj.obj");
    let mtl = model("classic/mori_knob/testObj.mtl");
    let before = (std::fs::read(&path).unwrap(), std::fs::read(&mtl).unwrap(), std::fs::metadata(&path).unwrap().modified().unwrap());
    load_model(&path);
    let after = (std::fs::read(&path).unwrap(), std::fs::read(&mtl).unwrap(), std::fs::metadata(&path).unwrap().modified().unwrap());
    assert!(before == after);
}

// ----------------------------------------------------------- statistics

fn mesh(positions: &[[f32; 3]], triangles: &[[u32; 3]]) -> TriMesh {
    TriMesh { positions: positions.iter().map(|&p| Vec3::from(p)).collect(), triangles: triangles.to_vec(), ..TriMesh::default() }
}

const QUAD: [[f32; 3]; 5] = [[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [1., 1., 0.], [0., 0., 1.]];

#[test]
fn each_defect_is_counted() {
    // A tetrahedron on vertices 0, 1, 2, 4; vertex 3 is left unused.
    let tetra = mesh(&QUAD, &[[0, 2, 1], [0, 1, 4], [0, 4, 2], [1, 2, 4]]);
    let info = mesh_info(&tetra);
    assert!(info.is_watertight() && info.euler_characteristic == 2 && info.components == 1, "{info}");
    assert_eq!(info.defects, Defects { unused_vertices: 1, ..Defects::default() });
    let d = |positions: &[[f32; 3]], tris: &[[u32; 3]]| mesh_info(&mesh(positions, tris)).defects;
    assert_eq!(d(&QUAD, &[[0, 1, 1], [0, 1, 2]]).degenerate_triangles, 1);
    assert_eq!(d(&[[0., 0., 0.], [1., 0., 0.], [2., 0., 0.]], &[[0, 1, 2]]).degenerate_triangles, 1);
    assert_eq!(d(&QUAD, &[[0, 1, 2], [1, 2, 0], [2, 1, 0]]).duplicate_triangles, 2);
    assert_eq!(d(&QUAD, &[[0, 1, 2], [0, 1, 3]]).misoriented_edges, 1);
    assert_eq!(d(&QUAD, &[[0, 1, 2], [1, 0, 3], [0, 1, 4]]).non_manifold_edges, 1);
    assert_eq!(d(&QUAD, &[[0, 1, 2], [2, 1, 3]]).boundary_edges, 4);
    assert_eq!(d(&QUAD, &[[0, 1, 2]]).unused_vertices, 2);
}

#[test]
fn topology_welds_near_equal_positions_and_counts_components() {
    // Vertex 3 repeats vertex 0 with CAD exporter noise (−2.7e-16 for 0).
    let noisy = [[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [0., 0., -2.7e-16], [-1., 0., 0.], [0., -1., 0.]];
    let info = mesh_info(&mesh(&noisy, &[[0, 1, 2], [3, 4, 5]]));
    assert_eq!((info.welded_vertices, info.components), (5, 1), "{info}");
    let apart = [[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [5., 0., 0.], [6., 0., 0.], [5., 1., 0.]];
    assert_eq!(mesh_info(&mesh(&apart, &[[0, 1, 2], [3, 4, 5]])).components, 2);
}

#[test]
fn report_is_readable() {
    let text = mesh_info(&mesh(&QUAD, &[[0, 1, 2]])).to_string();
    assert_mentions(
        &text,
        &["triangles       1", "materials       0", "watertight      no", "boundary edges        3", "unused vertices       2"],
    );
    let part = load_model(&model("cad/trimesh_parts/featuretype.STL"));
    let text = mesh_info(&part).to_string();
    assert_mentions(
        &text,
        &[
            "triangles       3,476",
            "(1,722 distinct positions)",
            "size            (5, 2.5, 1.375)",
            "watertight      yes",
            "defects         none",
        ],
    );
}

#[test]
fn statistics_of_a_million_triangles() {
    let (nx, ny) = (1000usize, 500usize);
    let positions = (0..=ny).flat_map(|y| (0..=nx).map(move |x| Vec3::new(x as f32, y as f32, 0.0))).collect();
    let at = |x: usize, y: usize| (y * (nx + 1) + x) as u32;
    let triangles = (0..ny)
        .flat_map(|y| (0..nx).flat_map(move |x| [[at(x, y), at(x + 1, y), at(x + 1, y + 1)], [at(x, y), at(x + 1, y + 1), at(x, y + 1)]]))
        .collect();
    let grid = TriMesh { positions, triangles, ..TriMesh::default() };
    let start = std::time::Instant::now();
    let info = mesh_info(&grid);
    println!("mesh_info of {} triangles: {:?}", info.triangles, start.elapsed());
    assert_eq!(info.triangles, 1_000_000);
    assert_eq!((info.components, info.euler_characteristic), (1, 1));
    assert_eq!(info.defects.boundary_edges, 2 * (nx + ny));
    assert_eq!(info.defects.misoriented_edges + info.defects.non_manifold_edges, 0);
}

/// Flips, truncates, splices or retypes bytes of valid files: every result
/// must be a clean `Ok` or `Err`, never a panic, a hang or a huge allocation.
#[test]
fn mutated_files_never_panic() {
    let dir = Scratch::new();
    let cube = load_model(&model("textured/mcguire_cube/cube.obj"));
    let sources: Vec<(&str, Vec<u8>)> = vec![
        ("obj", std::fs::read(model("textured/mcguire_cube/cube.obj")).unwrap()),
        ("obj", std::fs::read(model("scenes/cornell_box/CornellBox-Original.obj")).unwrap()),
        ("stl", std::fs::read(model("cad/trimesh_parts/angle_block.STL")).unwrap()),
        ("stl", ascii_stl(&cube).into_bytes()),
        ("ply", write_ply(PLY_BASE)),
        ("ply", write_ply(PlyStyle { format: "binary_little_endian", extras: true, ..PLY_BASE })),
        ("ply", write_ply(PlyStyle { format: "binary_big_endian", double: true, ..PLY_BASE })),
    ];
    let mtl = std::fs::read(model("scenes/cornell_box/CornellBox-Original.mtl")).unwrap();
    let mut rng = Lcg(7);
    for (k, (ext, original)) in sources.iter().enumerate() {
        for round in 0..40 {
            let mut bytes = original.clone();
            rng.mutate(&mut bytes);
            dir.write("default.mtl", &mtl[..rng.below(mtl.len())]);
            dir.write("CornellBox-Original.mtl", &mtl);
            let path = dir.write(&format!("mutant_{k}_{round}.{ext}"), &bytes);
            if let Ok(mesh) = load_mesh(&path) {
                mesh_info(&mesh);
            }
        }
    }
}

#[test]
fn a_mesh_of_only_degenerate_triangles_is_not_watertight() {
    let collapsed = mesh(&QUAD, &[[0, 0, 0], [1, 1, 1]]);
    let flat = mesh(&[[0., 0., 0.], [1., 0., 0.], [2., 0., 0.]], &[[0, 1, 2], [0, 2, 1]]);
    for (what, m) in [("collapsed", collapsed), ("zero-area", flat)] {
        let info = mesh_info(&m);
        assert_eq!(info.defects.degenerate_triangles, 2, "{what}: {info}");
        assert!(!info.is_watertight(), "{what}: {info}");
    }
}

/// What an importer tolerates reaches the renderer's warnings, not only `info`.
#[test]
fn importer_warnings_reach_the_renderer() {
    let dir = Scratch::new();
    dir.write("part.obj", "mtllib missing.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl steel\nf 1 2 3\n");
    let toml =
        "[camera]\nfit = true\n[[lights]]\ntype = \"ambient\"\nintensity = [1, 1, 1]\n[[objects]]\nshape = \"mesh\"\nfile = \"part.obj\"\n";
    let scene = chiaro::parse_scene(toml, chiaro::SceneFormat::Toml, &dir.path(""), "warned", &[]).expect("parses");
    let mut renderer = chiaro::Renderer::new(&scene).expect("loads");
    let said = |r: &chiaro::Renderer| r.warnings().join("\n");
    assert!(said(&renderer).contains("missing.mtl") && said(&renderer).contains("\"steel\""), "{}", said(&renderer));
    // Kept when the object is placed again, and after a rebuild.
    renderer.set_object_transform(0, Vec3::X, Vec3::ZERO, Vec3::ONE).expect("moves");
    let mut changed = scene.clone();
    changed.objects[0].crease_angle_deg = Some(10.0);
    renderer.update(&changed).expect("rebuilds");
    assert!(said(&renderer).contains("missing.mtl"), "{}", said(&renderer));
}

/// A program embedding chiaro adds a format: its files load (validated like
/// any), count as model files, and are named in the unknown-format error.
#[test]
fn a_registered_reader_adds_a_model_format() {
    use chiaro::import::{model_extensions, register_reader};
    use std::sync::Arc;
    let reader = Arc::new(|path: &Path| -> chiaro::Result<TriMesh> {
        if path.to_string_lossy().contains("broken") {
            return Err(chiaro::Error::file(path, "not a part"));
        }
        Ok(TriMesh { positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y], triangles: vec![[0, 1, 2]], face_ids: vec![7], ..TriMesh::default() })
    });
    register_reader(&["Part"], reader.clone()).unwrap();
    let e = register_reader(&["stl"], reader).unwrap_err().to_string();
    assert!(e.contains(".stl is read by chiaro itself"), "{e}");
    assert!(model_extensions().contains(&"part".to_string()));
    assert!(chiaro::studio::is_model_file(Path::new("a/b.PART")));
    let mesh = load_mesh(Path::new("a.part")).unwrap();
    assert_eq!((mesh.triangles.len(), mesh.face_ids.clone()), (1, vec![7]));
    assert_mentions(&load_mesh(Path::new("broken.part")).unwrap_err().to_string(), &["broken.part", "not a part"]);
    assert_mentions(&load_mesh(Path::new("a.xyz")).unwrap_err().to_string(), &["unknown model format", ".glb, .part"]);
}
