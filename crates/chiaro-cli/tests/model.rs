//! A model alone where a scene is expected: `chiaro render part.stl` renders
//! it in the studio (docs/cli.md), `--print-scene` prints the studio scene,
//! which renders bit for bit the same image, and the studio flags change
//! what they say, on a model and on a scene file. Run as a user runs it: the
//! built binary in a scratch folder holding small models.

mod common;

use chiaro::scene::{parse_scene, EdgeModes, Light, LineStyle, Scene, SceneFormat, Shading, Shape};
use common::{repo, Scratch};
use glam::Vec3;
use std::ffi::OsStr;
use std::path::Path;

// ---------------------------------------------------------------- helpers

/// A scratch folder holding the small models `cube.obj`, `red.obj` (+ `red.mtl`),
/// `wedge.stl` (z up: its long side is along z), `pyramid.ply` and `ball.obj`.
fn models() -> Scratch {
    let dir = Scratch::new();
    dir.write("cube.obj", CUBE_OBJ);
    dir.write("red.obj", format!("mtllib red.mtl\nusemtl red\n{CUBE_OBJ}"));
    dir.write("red.mtl", "newmtl red\nKa 0.8 0.05 0.05\nKd 0.8 0.05 0.05\nKs 0 0 0\n");
    dir.write("wedge.stl", WEDGE_STL);
    dir.write("pyramid.ply", PYRAMID_PLY);
    dir.write("ball.obj", ball_obj());
    dir
}

const CUBE_OBJ: &str = "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n\
f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";

/// A wedge 1 wide (x), 1 deep (y) and 3 tall (z), standing on z = 0.
const WEDGE_STL: &str = "solid wedge
facet normal 0 0 -1
outer loop
vertex 0 0 0
vertex 0 1 0
vertex 1 0 0
endloop
endfacet
facet normal 0 -1 0
outer loop
vertex 0 0 0
vertex 1 0 0
vertex 0 0 3
endloop
endfacet
facet normal -1 0 0
outer loop
vertex 0 0 0
vertex 0 0 3
vertex 0 1 0
endloop
endfacet
facet normal 1 1 0.3
outer loop
vertex 1 0 0
vertex 0 1 0
vertex 0 0 3
endloop
endfacet
endsolid wedge
";

const PYRAMID_PLY: &str = "ply
format ascii 1.0
element vertex 5
property float x
property float y
property float z
element face 6
property list uchar int vertex_indices
end_header
-1 0 -1
1 0 -1
1 0 1
-1 0 1
0 1.5 0
3 0 1 2
3 0 2 3
3 0 4 1
3 1 4 2
3 2 4 3
3 3 4 0
";

/// A unit sphere of 16 × 8 quads without normals: smooth under a 30° crease angle.
fn ball_obj() -> String {
    let (around, rings) = (16, 8);
    let mut obj = String::new();
    for ring in 0..=rings {
        let polar = std::f32::consts::PI * ring as f32 / rings as f32;
        for step in 0..around {
            let azimuth = std::f32::consts::TAU * step as f32 / around as f32;
            let (x, y, z) = (polar.sin() * azimuth.cos(), polar.cos(), polar.sin() * azimuth.sin());
            obj += &format!("v {x} {y} {z}\n");
        }
    }
    for ring in 0..rings {
        for step in 0..around {
            let at = |r: usize, s: usize| r * around + s % around + 1;
            let (a, b, c, d) = (at(ring, step), at(ring, step + 1), at(ring + 1, step + 1), at(ring + 1, step));
            obj += &format!("f {a} {b} {c} {d}\n");
        }
    }
    obj
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Runs a command that must succeed; returns its stdout.
fn succeed<S: AsRef<OsStr>>(dir: &Scratch, args: &[S]) -> String {
    let out = dir.run(args);
    let shown: Vec<_> = args.iter().map(|a| a.as_ref().to_string_lossy().into_owned()).collect();
    assert!(out.status.success(), "chiaro {} failed ({}):\n{}", shown.join(" "), out.status, text(&out.stderr));
    text(&out.stdout)
}

/// Runs a command that must fail with exactly one error line mentioning each of `mentions`.
fn fail(dir: &Scratch, args: &[&str], mentions: &[&str]) -> String {
    let out = dir.run(args);
    let what = format!("chiaro {}", args.join(" "));
    let stderr = text(&out.stderr);
    assert!(!out.status.success(), "{what} should fail, but succeeded");
    assert!(!stderr.contains("panicked"), "{what}: panic on stderr:\n{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{what}: stderr should be exactly one line, got:\n{stderr}");
    assert!(lines[0].starts_with("chiaro: error: "), "{what}: {:?}", lines[0]);
    for part in mentions {
        assert!(lines[0].contains(part), "{what}: {:?} should mention {part:?}", lines[0]);
    }
    assert!(out.stdout.is_empty(), "{what}: stdout should be empty");
    lines[0].to_string()
}

fn decode(path: &Path) -> image::RgbImage {
    image::open(path).unwrap_or_else(|e| panic!("{} is not a readable PNG: {e}", path.display())).to_rgb8()
}

/// A small image size for every render here.
const SIZE: [&str; 4] = ["--width", "64", "--height", "48"];

/// The image of `render ARGS... --width 64 --height 48 -o NAME`.
fn render(dir: &Scratch, args: &[&str], name: &str) -> image::RgbImage {
    let mut all = vec!["render"];
    all.extend_from_slice(args);
    all.extend_from_slice(&SIZE);
    all.extend_from_slice(&["-o", name]);
    succeed(dir, &all);
    decode(&dir.path(name))
}

/// The studio scene `render MODEL FLAGS... --print-scene` prints, and that text parsed.
fn printed(dir: &Scratch, model: &str, flags: &[&str]) -> (String, Scene) {
    let mut all = vec!["render", model];
    all.extend_from_slice(flags);
    all.push("--print-scene");
    let toml = succeed(dir, &all);
    let scene = parse_scene(&toml, SceneFormat::Toml, dir.0.path(), "printed", &[])
        .unwrap_or_else(|e| panic!("the printed scene does not parse: {e}\n{toml}"));
    (toml, scene)
}

/// Pixels not of the background colour (the top-left pixel's).
fn covered(image: &image::RgbImage) -> usize {
    let background = *image.get_pixel(0, 0);
    image.pixels().filter(|p| **p != background).count()
}

fn differing(a: &image::RgbImage, b: &image::RgbImage) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count()
}

// ----------------------------------------------------- a model alone renders

#[test]
fn an_obj_an_stl_a_ply_and_a_gltf_render_alone_filling_the_frame() {
    let dir = models();
    let gltf = repo("tests/data/models/gltf/Box/Box.gltf");
    for model in ["cube.obj", "wedge.stl", "pyramid.ply", gltf.to_str().unwrap()] {
        let image = render(&dir, &[model], "out.png");
        assert_eq!(image.dimensions(), (64, 48), "{model}");
        let share = covered(&image) as f64 / (64.0 * 48.0);
        assert!(share > 0.15, "{model}: the model covers only {:.0}% of the image", share * 100.0);
        // Fitted: nothing of the model touches the image border.
        let border = (0..64).flat_map(|x| [(x, 0), (x, 47)]).chain((0..48).flat_map(|y| [(0, y), (63, y)]));
        let background = *image.get_pixel(0, 0);
        assert!(border.into_iter().all(|(x, y)| *image.get_pixel(x, y) == background), "{model}: cut by the frame");
    }
}

#[test]
fn the_extension_is_case_insensitive_and_an_unknown_one_is_named() {
    let dir = models();
    std::fs::copy(dir.path("cube.obj"), dir.path("CUBE.OBJ")).unwrap();
    assert_eq!(differing(&render(&dir, &["CUBE.OBJ"], "a.png"), &render(&dir, &["cube.obj"], "b.png")), 0);
    dir.write("part.step", "ISO-10303-21;");
    fail(&dir, &["render", "part.step"], &["part.step", "unknown file type", ".toml", ".stl", ".glb"]);
}

#[test]
fn the_printed_scene_renders_bit_for_bit_the_image_of_the_model() {
    let dir = models();
    for flags in [&[][..], &["--ground", "--view", "front", "--shading", "gouraud"], &["--up", "z", "--style", "hidden-line"]] {
        let mut args = vec!["wedge.stl"];
        args.extend_from_slice(flags);
        let (toml, _) = printed(&dir, "wedge.stl", &[flags, &SIZE[..]].concat());
        assert!(toml.contains("file = \"wedge.stl\""), "the model path as given:\n{toml}");
        dir.write("studio.toml", &toml);
        let direct = render(&dir, &args, "direct.png");
        let from_scene = render(&dir, &["studio.toml"], "scene.png");
        assert_eq!(differing(&direct, &from_scene), 0, "{flags:?}: the printed scene renders another image");
    }
}

#[test]
fn the_studio_is_a_camera_fitted_from_iso_a_key_a_fill_an_ambient_and_a_neutral_material() {
    let dir = models();
    let (_, scene) = printed(&dir, "cube.obj", &[]);
    assert!(scene.camera.fit);
    let along = (scene.camera.eye - scene.camera.target).normalize();
    assert!(along.distance(Vec3::ONE.normalize()) < 1e-4, "iso: {along}");
    assert!(matches!(
        scene.lights[..],
        [Light::Ambient { .. }, Light::Directional { shadows: false, .. }, Light::Directional { shadows: false, .. }]
    ));
    assert_eq!(scene.objects.len(), 1);
    let cube = &scene.objects[0];
    assert_eq!(cube.material.as_deref(), Some("studio"));
    assert_eq!(cube.crease_angle_deg, Some(30.0));
    assert!(matches!(cube.shape, Shape::Mesh { .. }));
}

#[test]
fn a_model_with_its_own_materials_keeps_them() {
    let dir = models();
    let (toml, scene) = printed(&dir, "red.obj", &[]);
    assert!(!toml.contains("[materials.studio]") && scene.objects[0].material.is_none(), "{toml}");
    let image = render(&dir, &["red.obj"], "red.png");
    let middle = image.get_pixel(32, 24).0;
    assert!(middle[0] > 2 * middle[1] && middle[0] > 2 * middle[2], "the MTL's red is drawn: {middle:?}");
}

// -------------------------------------------------------------- the flags

#[test]
fn shading_style_edges_and_samples_go_into_the_printed_scene_and_change_the_image() {
    let dir = models();
    let (_, scene) = printed(&dir, "pyramid.ply", &["--shading", "flat", "--samples", "16"]);
    assert_eq!((scene.render.shading, scene.image.samples), (Shading::Flat, 16));
    let (_, scene) = printed(&dir, "pyramid.ply", &["--style", "wireframe", "--edges", "feature,boundary"]);
    assert_eq!(scene.render.lines.style, LineStyle::Wireframe);
    assert_eq!(scene.render.lines.edges, EdgeModes::FEATURE.union(EdgeModes::BOUNDARY));
    let base = render(&dir, &["ball.obj"], "base.png");
    for flags in [&["--shading", "flat"][..], &["--style", "hidden-line"], &["--edges", "all"], &["--samples", "1"]] {
        let mut args = vec!["ball.obj"];
        args.extend_from_slice(flags);
        assert!(differing(&base, &render(&dir, &args, "flag.png")) > 0, "{flags:?} changes nothing");
    }
}

#[test]
fn view_top_looks_down_minus_y_with_the_front_at_the_bottom_and_each_view_is_its_direction() {
    let dir = models();
    let views = [
        ("top", Vec3::Y, Vec3::NEG_Z),
        ("bottom", Vec3::NEG_Y, Vec3::Z),
        ("front", Vec3::Z, Vec3::Y),
        ("back", Vec3::NEG_Z, Vec3::Y),
        ("left", Vec3::NEG_X, Vec3::Y),
        ("right", Vec3::X, Vec3::Y),
    ];
    for (view, to_eye, up) in views {
        let (_, scene) = printed(&dir, "cube.obj", &["--view", view]);
        let along = (scene.camera.eye - scene.camera.target).normalize();
        assert!(along.distance(to_eye) < 1e-5 && scene.camera.up == up, "{view}: eye along {along}, up {}", scene.camera.up);
    }
    let iso = render(&dir, &["pyramid.ply"], "iso.png");
    assert!(differing(&iso, &render(&dir, &["pyramid.ply", "--view", "top"], "top.png")) > 0);
}

#[test]
fn ground_adds_a_floor_just_below_the_model_and_shadows_from_the_key_light() {
    let dir = models();
    let (_, scene) = printed(&dir, "cube.obj", &["--ground"]);
    let Light::Directional { shadows, .. } = scene.lights[1] else { panic!("the key light is directional") };
    assert!(shadows);
    let floor = &scene.objects[1];
    let Shape::Plane { size } = floor.shape else { panic!("the floor is a plane") };
    assert!(floor.position.y < -1.0 && floor.position.y > -1.01, "just below the cube's bottom y = -1: {}", floor.position);
    assert!(size.x >= 10.0 && size.y >= 10.0, "wider than the cube: {size}");
    // The camera frames the cube, not the floor.
    assert!(!scene.camera.fit && scene.camera.target.length() < 1e-5, "{:?}", scene.camera);
    let plain = render(&dir, &["cube.obj"], "plain.png");
    let ground = render(&dir, &["cube.obj", "--ground"], "ground.png");
    let background = *plain.get_pixel(0, 0);
    let of_background = |image: &image::RgbImage| image.pixels().filter(|p| **p == background).count();
    assert!(of_background(&ground) * 4 < of_background(&plain), "the floor covers the background");
    // Without the key light's shadows, pixels of the floor get lighter.
    let unshadowed = render(&dir, &["cube.obj", "--ground", "--set", "lights.1.shadows=false"], "unshadowed.png");
    let lighter = unshadowed.pixels().zip(ground.pixels()).filter(|(u, g)| u.0[1] > g.0[1] + 30).count();
    assert!(lighter > 50, "a shadow on the floor: {lighter} pixels");
}

#[test]
fn up_z_stands_a_cad_model_up() {
    let dir = models();
    let (_, scene) = printed(&dir, "wedge.stl", &["--up", "z", "--ground"]);
    assert_eq!(scene.objects[0].rotation_deg, Vec3::new(-90.0, 0.0, 0.0));
    // The wedge is 3 tall in z: upright its middle is at y = 1.5 and the floor at y = 0.
    assert!((scene.camera.target.y - 1.5).abs() < 1e-4, "{}", scene.camera.target);
    assert!(scene.objects[1].position.y < 0.0 && scene.objects[1].position.y > -0.01);
    let lying = render(&dir, &["wedge.stl", "--view", "front"], "lying.png");
    let standing = render(&dir, &["wedge.stl", "--view", "front", "--up", "z"], "standing.png");
    let tall = |image: &image::RgbImage| {
        let background = *image.get_pixel(0, 0);
        let rows = (0..48).filter(|&y| (0..64).any(|x| *image.get_pixel(x, y) != background)).count();
        let cols = (0..64).filter(|&x| (0..48).any(|y| *image.get_pixel(x, y) != background)).count();
        rows as f64 / cols as f64
    };
    assert!(tall(&standing) > 2.0 && tall(&lying) < 1.5, "standing {}, lying {}", tall(&standing), tall(&lying));
}

#[test]
fn bad_flag_values_are_one_line_naming_the_flag_and_its_values() {
    let dir = models();
    for (flag, value, values) in [
        ("--shading", "smooth", "flat, gouraud, phong"),
        ("--style", "sketch", "shaded, wireframe, hidden-line"),
        ("--edges", "feature,crease", "none, all, feature, silhouette, boundary"),
        ("--samples", "3", "1, 4, 8, 16"),
        ("--view", "side", "front, back, top, bottom, left, right, iso"),
        ("--up", "x", "y, z"),
    ] {
        fail(&dir, &["render", "cube.obj", flag, value], &[flag, values]);
    }
}

// ---------------------------------------- the flags on a scene file

#[test]
fn on_a_scene_file_the_knobs_are_set_overrides_and_the_view_turns_the_camera() {
    let dir = models();
    dir.write(
        "scene.toml",
        "[camera]\neye = [0.0, 0.0, 6.0]\ntarget = [0.0, 0.0, 0.0]\n\n[[lights]]\ntype = \"directional\"\ndirection = [-1.0, -2.0, -3.0]\n\n\
         [[objects]]\nshape = \"mesh\"\nfile = \"pyramid.ply\"\n",
    );
    let pairs: [(&[&str], &[&str]); 3] = [
        (&["--shading", "flat", "--samples", "4"], &["--set", "render.shading=flat", "--set", "image.samples=4"]),
        (&["--style", "wireframe", "--edges", "boundary"], &["--set", "render.style=wireframe", "--set", "render.edges=boundary"]),
        (&["--view", "top"], &["--set", "camera.eye=[0,6,0]", "--set", "camera.up=[0,0,-1]"]),
    ];
    let plain = render(&dir, &["scene.toml"], "plain.png");
    for (flags, sets) in pairs {
        let by_flag = render(&dir, &[&["scene.toml"][..], flags].concat(), "flag.png");
        let by_set = render(&dir, &[&["scene.toml"][..], sets].concat(), "set.png");
        assert_eq!(differing(&by_flag, &by_set), 0, "{flags:?} is not {sets:?}");
        assert!(differing(&by_flag, &plain) > 0, "{flags:?} changes nothing");
    }
    for flag in [&["--ground"][..], &["--up", "z"], &["--print-scene"]] {
        fail(&dir, &[&["render", "scene.toml"][..], flag].concat(), &[flag[0], "applies to a model file"]);
    }
}

// ------------------------------------- the other commands take a model

#[test]
fn info_bench_sweep_and_turntable_take_a_model() {
    let dir = models();
    assert!(succeed(&dir, &["info", "wedge.stl"]).contains("triangles       4"));
    let bench = succeed(&dir, &["bench", "pyramid.ply", "--frames", "1", "--json", "--width", "32", "--height", "24"]);
    let json: serde_json::Value = serde_json::from_str(&bench).expect("bench --json prints JSON");
    assert_eq!(json["triangles"], 6);
    let sweep = [&["sweep", "cube.obj", "--vary", "render.shading=flat,phong", "-o", "sheet.png"][..], &SIZE].concat();
    succeed(&dir, &sweep);
    assert_eq!(decode(&dir.path("sheet.png")).dimensions(), (8 + 2 * (64 + 8), 28 + 48 + 8));
    let turn = [&["turntable", "cube.obj", "--ground", "--frames", "2", "-o", "spin_%d.png"][..], &SIZE].concat();
    succeed(&dir, &turn);
    let (first, second) = (decode(&dir.path("spin_0.png")), decode(&dir.path("spin_1.png")));
    assert!(differing(&first, &second) > 0, "the turn moves the camera");
}
