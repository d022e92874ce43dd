//! The `chiaro` command, run as a user runs it: the built binary in a scratch
//! folder. Success: `render` writes a PNG of the requested size and prints one
//! stats line, `info` prints a model's true counts, `bench --json` prints one
//! JSON object. Bad input (DESIGN.md §3): a non-zero exit, exactly one line on
//! stderr naming the problem and the file or key, never a panic message, and
//! no output file written or clobbered.

mod common;

use common::{repo, Scratch};
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

// ---------------------------------------------------------------- helpers

fn model(relative: &str) -> PathBuf {
    repo("tests/data/models").join(relative)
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

fn decode(path: &Path) -> image::RgbImage {
    image::open(path).unwrap_or_else(|e| panic!("{} is not a readable PNG: {e}", path.display())).to_rgb8()
}

/// The built-in demo's image size, as the library defines it.
fn demo_size() -> (u32, u32) {
    let demo = chiaro::scene::demo_scene(&[]).expect("the demo scene parses");
    (demo.image.width, demo.image.height)
}

/// Pixels of two same-sized images whose largest channel difference exceeds 8/255.
fn differing_pixels(a: &image::RgbImage, b: &image::RgbImage) -> usize {
    assert_eq!(a.dimensions(), b.dimensions());
    a.pixels().zip(b.pixels()).filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > 8)).count()
}

/// Runs a command that must fail cleanly: non-zero exit, exactly one line on
/// stderr that mentions each of `mentions`, no panic text, nothing on stdout,
/// and the folder unchanged (no output file, no temporary file left behind).
fn fail<S: AsRef<OsStr>>(dir: &Scratch, args: &[S], mentions: &[&str]) -> String {
    let before = dir.listing();
    let out = dir.run(args);
    let shown: Vec<_> = args.iter().map(|a| a.as_ref().to_string_lossy().into_owned()).collect();
    let what = format!("chiaro {}", shown.join(" "));
    let stderr = text(&out.stderr);
    assert!(!out.status.success(), "{what} should fail, but succeeded; stdout: {}", text(&out.stdout));
    assert!(out.status.code().is_some(), "{what} was killed by a signal: {}", out.status);
    for bad in ["panicked", "RUST_BACKTRACE", "thread '", "stack backtrace"] {
        assert!(!stderr.contains(bad), "{what}: panic text {bad:?} on stderr:\n{stderr}");
    }
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{what}: stderr should be exactly one line, got:\n{stderr}");
    let line = lines[0];
    assert!(line.starts_with("chiaro: error: "), "{what}: {line:?} should start with `chiaro: error: `");
    for part in mentions {
        assert!(line.contains(part), "{what}: {line:?} should mention {part:?}");
    }
    assert!(out.stdout.is_empty(), "{what}: stdout should be empty, got {:?}", text(&out.stdout));
    assert_eq!(dir.listing(), before, "{what}: the folder changed (output or temporary file left behind)");
    line.to_string()
}

/// `render SCENE -o out.png` on a scene written into `dir` as `name`; the
/// folder stays as it was (see `fail`): no out.png appears or changes name.
fn render_fails(dir: &Scratch, name: &str, scene: &str, mentions: &[&str]) -> String {
    dir.write(name, scene);
    fail(dir, &["render", name, "-o", "out.png"], mentions)
}

/// A scene whose only object is the mesh `file`.
fn mesh_scene(file: &str) -> String {
    format!("[image]\nwidth = 32\nheight = 24\n\n[[objects]]\nshape = \"mesh\"\nfile = \"{file}\"\n")
}

/// The folder's PNG `out.png` after `render ARGS... -o out.png`.
fn render_png(dir: &Scratch, args: &[&str]) -> image::RgbImage {
    let mut all = vec!["render"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["-o", "out.png"]);
    succeed(dir, &all);
    decode(&dir.path("out.png"))
}

// ------------------------------------------------------------------ render

#[test]
fn render_without_a_scene_writes_the_demo_as_a_png_and_one_stats_line() {
    let dir = Scratch::new();
    let stdout = succeed(&dir, &["render", "-o", "out.png"]);
    let (width, height) = demo_size();
    let img = decode(&dir.path("out.png"));
    assert_eq!(img.dimensions(), (width, height), "the demo's size");
    assert_eq!(dir.listing(), ["out.png"], "only the image is written");
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 1, "one stats line, got {stdout:?}");
    for part in ["out.png", &format!("{width}x{height}"), "triangles", "ms"] {
        assert!(lines[0].contains(part), "stats line {:?} should mention {part:?}", lines[0]);
    }
    // Not one flat colour: the demo's objects and floor are there.
    let first = img.get_pixel(0, 0);
    let other = img.pixels().filter(|p| *p != first).count();
    assert!(other > img.len() / 3 / 4, "only {other} pixels differ from the corner");
}

#[test]
fn the_golden_demo_scene_is_the_built_in_demo() {
    // tests/scenes/demo.toml is DEMO_SCENE_TOML at 320 × 180: it must stay so.
    let dir = Scratch::new();
    let built_in = render_png(&dir, &["--width", "320", "--height", "180"]);
    let golden_scene = repo("tests/scenes/demo.toml");
    let copy = render_png(&dir, &[golden_scene.to_str().unwrap()]);
    assert!(built_in == copy, "tests/scenes/demo.toml no longer renders the built-in demo");
}

#[test]
fn width_height_and_set_change_the_image_size() {
    let dir = Scratch::new();
    assert_eq!(render_png(&dir, &["--width", "96", "--height", "64"]).dimensions(), (96, 64));
    let img = render_png(&dir, &["--set", "image.width=80", "--set", "image.height=40"]);
    assert_eq!(img.dimensions(), (80, 40));
    // A scene file takes the same options.
    let sphere = repo("tests/scenes/sphere.toml");
    let sphere = sphere.to_str().unwrap();
    assert_eq!(render_png(&dir, &[sphere, "--width", "50", "--height", "30"]).dimensions(), (50, 30));
}

#[test]
fn set_render_shading_flat_changes_the_pixels() {
    let dir = Scratch::new();
    // The sphere scene's objects take the scene's default shading.
    let sphere = repo("tests/scenes/sphere.toml");
    let args = [sphere.to_str().unwrap(), "--width", "120", "--height", "90", "--set", "objects.1.segments=16"];
    let phong = render_png(&dir, &args);
    let flat = render_png(&dir, &[&args[..], &["--set", "render.shading=flat"]].concat());
    let again = render_png(&dir, &[&args[..], &["--set", "render.shading=phong"]].concat());
    assert_eq!(phong, again, "render.shading=phong is the default: the same pixels");
    let differing = differing_pixels(&phong, &flat);
    assert!(differing > 500, "flat shading changed only {differing} pixels of {}", 120 * 90);
}

#[test]
fn one_thread_and_two_threads_write_the_same_image() {
    let dir = Scratch::new();
    let one = render_png(&dir, &["--width", "200", "--height", "120", "--threads", "1"]);
    let two = render_png(&dir, &["--width", "200", "--height", "120", "--threads", "2"]);
    assert!(one == two, "the image depends on the thread count");
}

#[test]
fn an_existing_output_file_is_replaced_by_a_complete_png() {
    let dir = Scratch::new();
    dir.write("out.png", b"an older file");
    let img = render_png(&dir, &["--width", "40", "--height", "30"]);
    assert_eq!(img.dimensions(), (40, 30));
    assert_eq!(dir.listing(), ["out.png"]);
}

// -------------------------------------------------------------------- info

/// `chiaro info MODEL` with every run of spaces made one space, line by line.
fn info(path: &Path) -> Vec<String> {
    let out = succeed(&Scratch::new(), &[OsStr::new("info"), path.as_os_str()]);
    out.lines().map(|l| l.split_whitespace().collect::<Vec<_>>().join(" ")).collect()
}

fn assert_info(path: &Path, expected: &[&str]) {
    let lines = info(path);
    for want in expected {
        assert!(lines.iter().any(|l| l == want), "{}: no line {want:?} in\n{}", path.display(), lines.join("\n"));
    }
}

#[test]
fn info_prints_the_true_counts_of_the_mcguire_teapot() {
    // 7,850 `v` and 8,334 `vt` lines: vertices split at UV seams.
    assert_info(
        &model("teapot/mcguire/teapot.obj"),
        &[
            "triangles 15,704",
            "vertices 8,334 (7,850 distinct positions)",
            "bounds min (-71.8925, 0, -47.9284) max (82.294, 79.0066, 47.9284)",
            "normals no",
            "uvs yes",
            "materials 1: default",
            "components 2",
            "edges 23,556 (Euler characteristic -2)",
            "watertight yes",
            "defects none",
        ],
    );
}

#[test]
fn info_reports_the_cornell_box_defects() {
    // 18 quads, 8 of the 72 `v` lines unused; every box repeats one side quad.
    // The counts were checked with an independent script on the welded faces.
    assert_info(
        &model("scenes/cornell_box/CornellBox-Original.obj"),
        &[
            "triangles 36",
            "vertices 64 (28 distinct positions)",
            "bounds min (-1.02, 0, -1.04) max (1, 1.99, 0.99)",
            "normals no",
            "uvs no",
            "materials 8: leftWall, rightWall, floor, ceiling, backWall, shortBox, tallBox, light",
            "components 4",
            "edges 56 (Euler characteristic 8)",
            "watertight no",
            "defects",
            "degenerate triangles 0",
            "duplicate triangles 4",
            "boundary edges 14",
            "non-manifold edges 8",
            "misoriented edges 2",
        ],
    );
}

#[test]
fn info_prints_the_true_counts_of_stl_and_ply_parts() {
    assert_info(
        &model("cad/trimesh_parts/featuretype.STL"),
        &[
            "triangles 3,476",
            "vertices 1,722 (1,722 distinct positions)",
            "bounds min (-2.5, -1.25, 0) max (2.5, 1.25, 1.375)",
            "size (5, 2.5, 1.375)",
            "normals no",
            "uvs no",
            "components 1",
            "edges 5,214 (Euler characteristic -16)",
            "watertight yes",
            "defects none",
        ],
    );
    assert_info(
        &model("cad/trimesh_parts/1002_tray_bottom.STL"),
        &["triangles 4,520", "vertices 2,216 (2,216 distinct positions)", "size (355.6, 3.175, 355.6)", "watertight yes"],
    );
    for ply in ["tests/data/ply/angle_block_ascii.ply", "tests/data/ply/angle_block_binary.ply"] {
        assert_info(
            &repo(ply),
            &[
                "triangles 704",
                "vertices 352 (352 distinct positions)",
                "bounds min (-0.6693, 0, -1.352) max (0.6693, 1, 0)",
                "edges 1,056 (Euler characteristic 0)",
                "watertight yes",
                "defects none",
            ],
        );
    }
}

#[test]
fn info_shows_file_normals_and_uvs() {
    // 8 positions, 4 uvs, 6 normals: 24 distinct v/vt/vn corners.
    assert_info(
        &model("textured/mcguire_cube/cube.obj"),
        &["triangles 12", "vertices 24 (8 distinct positions)", "normals yes", "uvs yes", "defects none"],
    );
}

// ------------------------------------------------------------------- bench

#[test]
fn bench_json_prints_one_object_with_timings_and_stages() {
    let dir = Scratch::new();
    let scene = repo("tests/scenes/sphere.toml");
    let args = ["bench", scene.to_str().unwrap(), "--frames", "3", "--json", "--width", "64", "--height", "48"];
    let stdout = succeed(&dir, &args);
    assert_eq!(stdout.lines().count(), 1, "one line of JSON, got {stdout:?}");
    let report: serde_json::Value = serde_json::from_str(&stdout).expect("valid JSON");
    let number = |key: &str| report[key].as_f64().unwrap_or_else(|| panic!("`{key}` is not a number in {report}"));
    let (median, min, max) = (number("median_ms"), number("min_ms"), number("max_ms"));
    assert!(min > 0.0 && min <= median && median <= max && max.is_finite(), "{report}");
    assert_eq!(report["frames"], 3);
    assert_eq!((report["width"].as_u64(), report["height"].as_u64()), (Some(64), Some(48)));
    let loaded = chiaro::scene::load_scene(&scene, &[]).unwrap();
    let triangles = chiaro::Renderer::new(&loaded).unwrap().triangle_count();
    assert_eq!(report["triangles"].as_u64(), Some(triangles as u64), "{report}");
    let stages = report["stages_median_ms"].as_object().expect("a per-stage object");
    assert!(!stages.is_empty());
    for (stage, ms) in stages {
        let ms = ms.as_f64().unwrap_or_else(|| panic!("stage {stage}: {ms} is not a number"));
        assert!(ms >= 0.0 && ms.is_finite(), "stage {stage}: {ms} ms");
    }
    for stage in ["vertex", "setup", "tiles"] {
        assert!(stages.contains_key(stage), "no stage {stage:?} in {report}");
    }
    assert_eq!(dir.listing(), Vec::<String>::new(), "bench writes no file");
}

#[test]
fn bench_of_a_bad_scene_fails_with_one_line() {
    let dir = Scratch::new();
    dir.write("scene.toml", "[camera]\nfovv = 30\n");
    fail(&dir, &["bench", "scene.toml", "--frames", "1", "--json"], &["scene.toml", "fovv"]);
}

// ------------------------------------------------------ bad scene files

#[test]
fn invalid_toml_names_the_file_and_line() {
    let dir = Scratch::new();
    render_fails(&dir, "scene.toml", "[image\nwidth = 3\n", &["scene.toml", "line 1", "TOML"]);
    render_fails(&dir, "scene.toml", "[image]\nwidth = = 3\n", &["scene.toml", "line 2"]);
    render_fails(&dir, "scene.json", "{\"image\": {\"width\": 3", &["scene.json", "JSON"]);
}

#[test]
fn unknown_key_shape_and_material_are_named() {
    let dir = Scratch::new();
    render_fails(&dir, "scene.toml", "[camera]\nfov = 30\nfovv = 30\n", &["scene.toml", "line 3", "fovv"]);
    render_fails(&dir, "scene.toml", "[[objects]]\nshape = \"blob\"\n", &["scene.toml", "objects.0.shape", "blob"]);
    render_fails(&dir, "scene.toml", "[[objects]]\nshape = \"sphere\"\nmaterial = \"chrome\"\n", &["scene.toml", "line 3", "chrome"]);
    render_fails(&dir, "scene.toml", "[[objects]]\nshape = \"sphere\"\ntube = 0.2\n", &["scene.toml", "tube"]);
    render_fails(&dir, "scene.toml", "[shadows]\non = true\n", &["scene.toml", "shadows"]);
}

#[test]
fn nan_and_infinite_numbers_are_rejected() {
    let dir = Scratch::new();
    render_fails(&dir, "scene.toml", "[camera]\nfov = nan\n", &["scene.toml", "line 2", "camera.fov", "NaN"]);
    render_fails(&dir, "scene.toml", "[camera]\nfov = inf\n", &["scene.toml", "camera.fov", "inf"]);
    render_fails(&dir, "scene.toml", "[camera]\neye = [1.0, -inf, 2.0]\n", &["scene.toml", "camera.eye"]);
    render_fails(&dir, "scene.toml", "[[lights]]\ntype = \"point\"\nposition = [0, nan, 0]\n", &["scene.toml", "lights.0.position"]);
}

#[test]
fn zero_negative_and_absurd_image_sizes_are_rejected() {
    let dir = Scratch::new();
    for (key, value) in [("width", "0"), ("width", "-5"), ("height", "100000"), ("width", "100000"), ("height", "0")] {
        let scene = format!("[image]\n{key} = {value}\n");
        render_fails(&dir, "scene.toml", &scene, &["scene.toml", &format!("image.{key}")]);
    }
    // Each side within limits, but too many pixels together.
    render_fails(&dir, "scene.toml", "[image]\nwidth = 9000\nheight = 9000\n", &["scene.toml", "pixels"]);
    fail(&dir, &["render", "-o", "out.png", "--width", "0"], &["image.width"]);
    fail(&dir, &["render", "-o", "out.png", "--height", "100000"], &["image.height"]);
    fail(&dir, &["render", "-o", "out.png", "--set", "image.width=-5"], &["image.width"]);
}

#[test]
fn unsupported_sample_counts_are_rejected() {
    let dir = Scratch::new();
    render_fails(&dir, "scene.toml", "[image]\nsamples = 3\n", &["scene.toml", "image.samples", "3"]);
    render_fails(&dir, "scene.toml", "[image]\nsamples = 0\n", &["scene.toml", "image.samples"]);
    fail(&dir, &["render", "-o", "out.png", "--set", "image.samples=32"], &["image.samples"]);
}

#[test]
fn a_camera_without_a_view_direction_is_rejected() {
    let dir = Scratch::new();
    let scene = "[camera]\neye = [1, 2, 3]\ntarget = [1, 2, 3]\n";
    render_fails(&dir, "scene.toml", scene, &["scene.toml", "camera.eye", "camera.target"]);
    let scene = "[camera]\neye = [0, 5, 0]\ntarget = [0, 0, 0]\n";
    render_fails(&dir, "scene.toml", scene, &["scene.toml", "camera.up"]);
}

#[test]
fn a_missing_scene_file_or_unknown_scene_format_is_named() {
    let dir = Scratch::new();
    fail(&dir, &["render", "nothere.toml", "-o", "out.png"], &["nothere.toml"]);
    dir.write("scene.yaml", "image: {}\n");
    fail(&dir, &["render", "scene.yaml", "-o", "out.png"], &["scene.yaml"]);
}

// ---------------------------------------------------------- bad meshes

#[test]
fn missing_empty_and_directory_mesh_files_are_named() {
    let dir = Scratch::new();
    render_fails(&dir, "scene.toml", &mesh_scene("missing.obj"), &["missing.obj", "not found"]);
    dir.write("empty.stl", b"");
    render_fails(&dir, "scene.toml", &mesh_scene("empty.stl"), &["empty.stl", "empty"]);
    std::fs::create_dir(dir.path("folder.obj")).unwrap();
    render_fails(&dir, "scene.toml", &mesh_scene("folder.obj"), &["folder.obj", "directory"]);
    render_fails(&dir, "scene.toml", &mesh_scene("model.gltf"), &["model.gltf"]);
}

#[test]
fn a_truncated_binary_stl_is_named() {
    let dir = Scratch::new();
    let whole = std::fs::read(model("cad/trimesh_parts/featuretype.STL")).unwrap();
    // The header says 3,476 facets; keep 20 of them.
    dir.write("part.stl", &whole[..84 + 20 * 50]);
    render_fails(&dir, "scene.toml", &mesh_scene("part.stl"), &["part.stl", "3476"]);
    // Cut inside the 80-byte header.
    dir.write("part.stl", &whole[..40]);
    render_fails(&dir, "scene.toml", &mesh_scene("part.stl"), &["part.stl"]);
}

/// Bytes that are no model format: a fixed pseudo-random sequence.
fn garbage(len: usize) -> Vec<u8> {
    let mut state: u32 = 0x9e37_79b9;
    (0..len)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            (state >> 24) as u8
        })
        .collect()
}

#[test]
fn garbage_bytes_as_obj_stl_and_ply_are_named() {
    let dir = Scratch::new();
    for name in ["junk.obj", "junk.stl", "junk.ply"] {
        dir.write(name, garbage(4096));
        render_fails(&dir, "scene.toml", &mesh_scene(name), &[name]);
        std::fs::remove_file(dir.path(name)).unwrap();
    }
}

#[test]
fn a_png_renamed_to_stl_is_named() {
    let dir = Scratch::new();
    let png = std::fs::read(repo("tests/data/models/textured/mcguire_cube/default.png")).unwrap();
    dir.write("picture.stl", png);
    render_fails(&dir, "scene.toml", &mesh_scene("picture.stl"), &["picture.stl", "STL"]);
}

#[test]
fn bad_bezier_files_are_named() {
    let dir = Scratch::new();
    let scene = |file: &str| format!("[[objects]]\nshape = \"bezier\"\nfile = \"{file}\"\n");
    render_fails(&dir, "scene.toml", &scene("missing.bpt"), &["missing.bpt"]);
    dir.write("junk.bpt", garbage(2000));
    render_fails(&dir, "scene.toml", &scene("junk.bpt"), &["junk.bpt"]);
    dir.write("short.bpt", "2\n3 3\n0 0 0\n");
    render_fails(&dir, "scene.toml", &scene("short.bpt"), &["short.bpt"]);
}

#[test]
fn info_of_bad_model_files_fails_with_one_line() {
    let dir = Scratch::new();
    fail(&dir, &["info", "missing.stl"], &["missing.stl", "not found"]);
    dir.write("junk.ply", garbage(1000));
    fail(&dir, &["info", "junk.ply"], &["junk.ply"]);
    dir.write("model.txt", "v 0 0 0\n");
    fail(&dir, &["info", "model.txt"], &["model.txt"]);
}

// ------------------------------------------------ bad output and overrides

#[test]
fn an_output_path_in_a_missing_folder_is_named() {
    let dir = Scratch::new();
    fail(&dir, &["render", "-o", "nodir/sub/out.png", "--width", "16", "--height", "16"], &["nodir/sub/out.png"]);
    std::fs::create_dir(dir.path("folder.png")).unwrap();
    fail(&dir, &["render", "-o", "folder.png", "--width", "16", "--height", "16"], &["folder.png"]);
}

#[test]
fn bad_overrides_are_named_with_the_set_text() {
    let dir = Scratch::new();
    fail(&dir, &["render", "-o", "out.png", "--set", "camera.fovv=30"], &["--set camera.fovv=30", "fovv"]);
    fail(&dir, &["render", "-o", "out.png", "--set", "camera.fov=wide"], &["--set camera.fov=wide", "camera.fov"]);
    fail(&dir, &["render", "-o", "out.png", "--set", "lights.9.intensity=[1,1,1]"], &["lights", "9"]);
    fail(&dir, &["render", "-o", "out.png", "--set", "nonsense"], &["--set nonsense"]);
    fail(&dir, &["render", "-o", "out.png", "--set", "camera..fov=3"], &["camera..fov"]);
    fail(&dir, &["render", "-o", "out.png", "--set", "objects.1.shape=blob"], &["objects.1.shape", "blob"]);
    dir.write("scene.toml", "[camera]\nfov = 30\n");
    fail(&dir, &["render", "scene.toml", "-o", "out.png", "--set", "camera.fov=nan"], &["scene.toml", "camera.fov"]);
}

#[test]
fn a_failed_render_leaves_an_existing_output_file_untouched() {
    let dir = Scratch::new();
    let sentinel = b"sentinel: an image from an earlier run".to_vec();
    dir.write("out.png", &sentinel);
    // The scene parses; the render fails when it reads the mesh.
    render_fails(&dir, "scene.toml", &mesh_scene("missing.stl"), &["missing.stl"]);
    assert_eq!(std::fs::read(dir.path("out.png")).unwrap(), sentinel, "out.png was clobbered");
    // Likewise when the failure is found while parsing, or in an override.
    render_fails(&dir, "scene.toml", "[camera]\nfov = nan\n", &["camera.fov"]);
    fail(&dir, &["render", "-o", "out.png", "--set", "image.samples=3"], &["image.samples"]);
    assert_eq!(std::fs::read(dir.path("out.png")).unwrap(), sentinel, "out.png was clobbered");
}

// ------------------------------------------------------- known problems

/// DESIGN.md §3: bad input gives one clear line on stderr. Arguments that
/// clap rejects (a negative --width, a word for --height, an unknown flag)
/// print clap's several-line usage message instead.
#[test]
fn bad_command_line_arguments_fail_with_one_line() {
    let dir = Scratch::new();
    fail(&dir, &["render", "-o", "out.png", "--width=-5"], &["--width"]);
    fail(&dir, &["render", "-o", "out.png", "--height", "abc"], &["--height"]);
    fail(&dir, &["render", "-o", "out.png", "--frobnicate"], &["--frobnicate"]);
}

/// The PNG is written to a temporary file (created with mode 0600) and
/// renamed into place, so it keeps 0600: other users cannot read the image,
/// unlike any other file the user creates in that folder.
#[cfg(unix)]
#[test]
fn the_output_png_gets_the_permissions_of_a_new_file() {
    use std::os::unix::fs::PermissionsExt;
    let dir = Scratch::new();
    render_png(&dir, &["--width", "16", "--height", "16"]);
    let plain = dir.write("plain.txt", b"x");
    let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode(&dir.path("out.png")), mode(&plain), "out.png vs a file created in the same folder");
}

/// docs/scene-format.md and `chiaro::scene::limits::MAX_SEGMENTS` allow
/// `segments` up to 4096 on sphere, cylinder, cone, torus and revolution, and
/// the scene parser accepts them; shapes.rs stops at 2048, so a valid
/// scene fails at render time with "cylinder: segments = 2049 must be in 3..=2048".
#[test]
fn segments_up_to_the_documented_limit_render() {
    let dir = Scratch::new();
    let scene = "[image]\nwidth = 32\nheight = 24\n\n[[objects]]\nshape = \"cylinder\"\nsegments = 2049\n";
    dir.write("scene.toml", scene);
    succeed(&dir, &["render", "scene.toml", "-o", "out.png"]);
}

/// Problems found when an object is built (not when the file is parsed) name
/// neither the scene file nor the object: "torus: tube = 1.5 must be smaller
/// than radius = 1", "revolution: the profile needs two distinct points off
/// the axis". docs/scene-format.md § Errors: where is the file and its line.
#[test]
fn shape_errors_found_while_building_name_the_file_and_object() {
    let dir = Scratch::new();
    let torus = "[[objects]]\nshape = \"sphere\"\n\n[[objects]]\nshape = \"torus\"\nradius = 1.0\ntube = 1.5\n";
    render_fails(&dir, "scene.toml", torus, &["scene.toml", "objects.1", "tube"]);
    let profile = "[[objects]]\nshape = \"revolution\"\nprofile = [[0, 0], [0, 1]]\n";
    render_fails(&dir, "scene.toml", profile, &["scene.toml", "objects.0", "profile"]);
}

/// `fit` on a scene too large or too small for f32 framing says so, instead
/// of a misleading camera error.
#[test]
fn fit_on_absurd_scales_is_a_clear_error() {
    let dir = Scratch::new();
    for scale in ["1e30", "1e-30"] {
        let scene = format!("[camera]\nfit = true\n\n[[objects]]\nshape = \"sphere\"\nscale = {scale}\n");
        render_fails(&dir, "scene.toml", &scene, &["camera.fit", "bounds"]);
    }
}

// ---------------------------------------------------------------- drawings

#[test]
fn render_writes_a_hidden_line_view_as_svg_and_refuses_a_shaded_one() {
    let dir = Scratch::new();
    let scene = "[image]\nwidth = 120\nheight = 90\n\n[camera]\neye = [3.0, 3.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\n\n\
                 [render]\nstyle = \"hidden-line\"\nhidden_edges = \"dashed\"\n\n[[objects]]\nshape = \"box\"\n";
    dir.write("cube.toml", scene);
    succeed(&dir, &["render", "cube.toml", "-o", "cube.svg"]);
    let svg = std::fs::read_to_string(dir.path("cube.svg")).expect("the drawing is written");
    assert!(svg.contains("viewBox=\"0 0 120 90\""), "{svg}");
    assert!(svg.contains("fill=\"#ffffff\""), "a line view is drawn on white: {svg}");
    let group = |id: &str| {
        let start = svg.find(&format!("<g id=\"{id}\"")).expect("the group");
        svg[start..].split("</g>").next().unwrap().matches("<path").count()
    };
    assert_eq!((group("visible"), group("hidden")), (9, 3));
    assert_eq!(dir.listing(), ["cube.svg", "cube.toml"], "no temporary file left");
    // The same scene shaded has no drawing.
    fail(&dir, &["render", "cube.toml", "-o", "shaded.svg", "--set", "render.style=\"shaded\""], &["render.style"]);
}
