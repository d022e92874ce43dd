//! The pictures that compare, run as a user runs them: `chiaro sweep` lays
//! out a labelled sheet whose cells are exactly the separate renders,
//! `chiaro turntable` writes GIFs, APNGs and PNG sequences with the right
//! frames, loop and delay (and shows Gouraud's highlight misbehave where
//! Phong's does not), `chiaro diff` gives the statistics computed by hand,
//! and Ctrl-C leaves nothing behind.

mod common;

use common::Scratch;
use std::path::{Path, PathBuf};
use std::process::Command;

// ---------------------------------------------------------------- helpers

/// The sheet layout, as docs/cli.md documents it.
const PAD: u32 = 8;
const HEADER: u32 = 28;
const WHITE: [u8; 3] = [255, 255, 255];

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn succeed(dir: &Scratch, args: &[&str]) -> String {
    let out = dir.run(args);
    assert!(out.status.success(), "chiaro {} failed ({}):\n{}", args.join(" "), out.status, text(&out.stderr));
    text(&out.stdout)
}

/// Must fail with status 1, one `chiaro: error:` line naming every part of
/// `mentions`, nothing on stdout, and the folder left as it was.
fn fail(dir: &Scratch, args: &[&str], mentions: &[&str]) -> String {
    let before = dir.listing();
    let out = dir.run(args);
    let what = format!("chiaro {}", args.join(" "));
    let stderr = text(&out.stderr);
    assert!(!out.status.success(), "{what} should fail; stdout: {}", text(&out.stdout));
    assert!(out.status.code().is_some(), "{what} was killed: {}", out.status);
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{what}: stderr should be one line, got:\n{stderr}");
    assert!(lines[0].starts_with("chiaro: error: ") && !stderr.contains("panicked"), "{what}: {stderr}");
    for part in mentions {
        assert!(lines[0].contains(part), "{what}: {:?} should mention {part:?}", lines[0]);
    }
    assert!(out.stdout.is_empty(), "{what}: stdout {:?}", text(&out.stdout));
    assert_eq!(dir.listing(), before, "{what}: the folder changed");
    lines[0].to_string()
}

fn decode(path: &Path) -> image::RgbImage {
    image::open(path).unwrap_or_else(|e| panic!("{} is not readable: {e}", path.display())).to_rgb8()
}

fn crop(image: &image::RgbImage, x: u32, y: u32, w: u32, h: u32) -> image::RgbImage {
    image::imageops::crop_imm(image, x, y, w, h).to_image()
}

/// The largest channel difference between two images of one size.
fn max_difference(a: &image::RgbImage, b: &image::RgbImage) -> u8 {
    assert_eq!(a.dimensions(), b.dimensions());
    a.as_raw().iter().zip(b.as_raw()).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0)
}

/// A small scene, not symmetric about any axis: a sphere and a box off the
/// centre, one material `m`, an ambient, a point and a directional light.
const SCENE: &str = r#"
[image]
width = 64
height = 48
background = [0.1, 0.1, 0.12]
[camera]
eye = [3, 2.5, 4]
target = [0, 0.3, 0]
fov = 40
[[lights]]
type = "ambient"
intensity = [0.2, 0.2, 0.2]
[[lights]]
type = "point"
position = [3, 5, 2]
[[lights]]
type = "directional"
direction = [1, -1, -1]
intensity = [0.3, 0.3, 0.35]
[materials.m]
color = [0.8, 0.3, 0.1]
ks = 0.5
shininess = 20
[materials.grey]
color = [0.5, 0.55, 0.6]
ks = 0.1
[[objects]]
shape = "sphere"
radius = 0.6
segments = 12
position = [0.4, 0.6, 0]
material = "m"
[[objects]]
shape = "box"
size = [0.5, 1.2, 0.3]
position = [-0.8, 0.6, -0.4]
rotation = [0, 20, 0]
material = "grey"
"#;

// ------------------------------------------------------------------- sweep

#[test]
fn sweep_cells_are_the_separate_renders_in_the_documented_layout() {
    let dir = Scratch::new();
    dir.write("s.toml", SCENE);
    let (shininess, shading) = (["5", "60"], ["flat", "gouraud", "phong"]);
    succeed(
        &dir,
        &["sweep", "s.toml", "--vary", "materials.m.shininess=5,60", "--vary", "render.shading=flat,gouraud,phong", "-o", "sheet.png"],
    );
    let sheet = decode(&dir.path("sheet.png"));
    let (w, h, cols, rows) = (64, 48, 3, 2);
    assert_eq!(sheet.height(), HEADER + rows * (h + PAD), "sheet height");
    // The row-label column is as wide as the widest label ("shininess = 60",
    // 14 characters of 15 px type) plus PAD.
    let labels = sheet.width() - PAD - cols * (w + PAD);
    assert!((80 + PAD..=150 + PAD).contains(&labels), "row-label column of {labels} px");
    for (r, s) in shininess.iter().enumerate() {
        for (c, shade) in shading.iter().enumerate() {
            let set_s = format!("materials.m.shininess={s}");
            let set_c = format!("render.shading={shade}");
            succeed(&dir, &["render", "s.toml", "--set", &set_s, "--set", &set_c, "-o", "cell.png"]);
            let (x, y) = (labels + PAD + c as u32 * (w + PAD), HEADER + r as u32 * (h + PAD));
            let cell = crop(&sheet, x, y, w, h);
            assert!(cell == decode(&dir.path("cell.png")), "cell ({r}, {c}) is not the render of {set_s} {set_c}");
            // The padding right of each cell is background.
            assert!((y..y + h).all(|py| sheet.get_pixel(x + w, py).0 == WHITE), "gap after cell ({r}, {c})");
        }
    }
}

/// Pixels of `region` that are not background, and those strictly between
/// the background and the darkest ink (anti-aliased edges).
fn ink(region: &image::RgbImage) -> (usize, usize) {
    let inked = region.pixels().filter(|p| p.0 != WHITE).count();
    let partial = region.pixels().filter(|p| p.0[0] > 60 && p.0[0] < 230).count();
    (inked, partial)
}

#[test]
fn sweep_labels_are_anti_aliased_text_that_names_each_value() {
    let dir = Scratch::new();
    dir.write("s.toml", SCENE);
    succeed(&dir, &["sweep", "s.toml", "--vary", "lights.1.intensity=[1,0,0],[0,1,0]", "--vary", "camera.fov=30,50", "-o", "sheet.png"]);
    let sheet = decode(&dir.path("sheet.png"));
    let (w, h) = (64, 48);
    let labels = sheet.width() - PAD - 2 * (w + PAD);
    let header = |c: u32| crop(&sheet, labels + PAD + c * (w + PAD), 0, w, HEADER);
    let row_label = |r: u32| crop(&sheet, 0, HEADER + r * (h + PAD), labels, h);
    for (name, region) in [("column 0", header(0)), ("column 1", header(1)), ("row 0", row_label(0)), ("row 1", row_label(1))] {
        let (inked, partial) = ink(&region);
        assert!(inked > 40, "{name} label: only {inked} inked pixels");
        assert!(partial > 10, "{name} label: only {partial} anti-aliased pixels");
    }
    assert!(header(0) != header(1), "the column labels fov = 30 and fov = 50 look the same");
    assert!(row_label(0) != row_label(1), "the row labels look the same");
    // Labels stay in their strips: the corner above the row labels is blank.
    assert_eq!(ink(&crop(&sheet, 0, 0, labels, HEADER)).0, 0);
}

#[test]
fn one_vary_gives_one_row_with_a_column_per_value() {
    let dir = Scratch::new();
    dir.write("s.toml", SCENE);
    let out =
        succeed(&dir, &["sweep", "s.toml", "--vary", "materials.m.ks=0,0.3,0.6,0.9", "--width", "40", "--height", "30", "-o", "row.png"]);
    assert!(out.contains("1 × 4 cells of 40×30 px"), "stdout: {out}");
    let sheet = decode(&dir.path("row.png"));
    assert_eq!(sheet.dimensions(), (PAD + 4 * (40 + PAD), HEADER + 30 + PAD));
    succeed(&dir, &["render", "s.toml", "--set", "materials.m.ks=0.9", "--width", "40", "--height", "30", "-o", "last.png"]);
    assert!(crop(&sheet, PAD + 3 * 48, HEADER, 40, 30) == decode(&dir.path("last.png")), "last cell");
}

#[test]
fn bad_varies_fail_with_one_line_and_write_nothing() {
    let dir = Scratch::new();
    dir.write("s.toml", SCENE);
    fn sweep<'a>(vary: &[&'a str]) -> Vec<&'a str> {
        let mut args = vec!["sweep", "s.toml", "-o", "sheet.png"];
        vary.iter().for_each(|v| args.extend(["--vary", v]));
        args
    }
    fail(&dir, &sweep(&["camera.fov"]), &["--vary camera.fov", "PATH=V1,V2"]);
    fail(&dir, &sweep(&["camera.fov="]), &["--vary camera.fov=", "non-empty"]);
    fail(&dir, &sweep(&["camera.fov=30,,40"]), &["non-empty"]);
    fail(&dir, &sweep(&["camera.eye=[1,2,3"]), &["unclosed"]);
    fail(&dir, &sweep(&["camera.fovv=30,40"]), &["--vary camera.fovv=30", "unknown key `fovv`"]);
    fail(&dir, &sweep(&["camera.fov=wide,40"]), &["--vary camera.fov=wide", "camera.fov"]);
    fail(&dir, &sweep(&["materials.mm.ks=0.1,0.9"]), &["--vary materials.mm.ks", "change nothing"]);
    fail(&dir, &sweep(&["a.b=1,2", "c.d=1,2", "e.f=1,2"]), &["one --vary", "got 3"]);
    fail(&dir, &sweep(&["image.width=32,64"]), &["one image size", "32×48", "64×48"]);
    fail(&dir, &["sweep", "s.toml", "-o", "sheet.png"], &["--vary"]);
    fail(&dir, &["sweep", "s.toml", "--vary", "camera.fov=30,40", "-o", "sheet.gif"], &["sheet.gif", ".png"]);
    fail(&dir, &["sweep", "s.toml", "--vary", "camera.fov=30,40", "-o", "no/sheet.png"], &["folder does not exist"]);
}

// ------------------------------------------------------------------- terms

/// Linear output, black background, nothing near 1: the terms add up.
const TERMS_SCENE: &str = r#"
[image]
width = 48
height = 40
background = [0, 0, 0]
[camera]
eye = [0, 0.5, 4]
target = [0, 0, 0]
[[lights]]
type = "ambient"
intensity = [0.3, 0.3, 0.3]
[[lights]]
type = "point"
position = [2, 3, 3]
intensity = [0.6, 0.6, 0.6]
[materials.m]
color = [0.7, 0.5, 0.3]
ka = 0.3
kd = 0.5
ks = 0.4
shininess = 15
[[objects]]
shape = "sphere"
segments = 16
material = "m"
"#;

#[test]
fn a_sweep_of_the_terms_adds_up_to_the_full_render() {
    let dir = Scratch::new();
    dir.write("t.toml", TERMS_SCENE);
    let vary = r#"render.terms=["ambient"],["diffuse"],["specular"],["ambient","diffuse","specular"]"#;
    succeed(&dir, &["sweep", "t.toml", "--vary", vary, "-o", "terms.png"]);
    let sheet = decode(&dir.path("terms.png"));
    let cell = |c: u32| crop(&sheet, PAD + c * (48 + PAD), HEADER, 48, 40);
    let (full, parts) = (cell(3), [cell(0), cell(1), cell(2)]);
    for (k, value) in full.as_raw().iter().enumerate() {
        let sum: i32 = parts.iter().map(|p| p.as_raw()[k] as i32).sum();
        assert!((sum - *value as i32).abs() <= 2, "channel {k}: terms add up to {sum}, the full render has {value}");
    }
    for (c, part) in parts.iter().enumerate() {
        assert!(max_difference(part, &full) > 20, "term {c} alone looks like the full render");
    }
}

// --------------------------------------------------------------- turntable

/// The frames of a GIF as RGB images, with its size, loop and delays.
struct Gif {
    size: (u16, u16),
    repeat: gif::Repeat,
    delays: Vec<u16>,
    frames: Vec<image::RgbImage>,
}

fn read_gif(path: &Path) -> Gif {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(std::fs::File::open(path).unwrap()).expect("a GIF");
    let size = (decoder.width(), decoder.height());
    let (mut delays, mut frames) = (Vec::new(), Vec::new());
    while let Some(frame) = decoder.read_next_frame().expect("a GIF frame") {
        assert_eq!((frame.left, frame.top, frame.width, frame.height), (0, 0, size.0, size.1), "every frame is whole");
        delays.push(frame.delay);
        let rgb = frame.buffer.chunks(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
        frames.push(image::RgbImage::from_raw(size.0 as u32, size.1 as u32, rgb).unwrap());
    }
    Gif { size, repeat: decoder.repeat(), delays, frames }
}

#[test]
fn a_turntable_gif_has_its_frames_size_loop_and_delay() {
    let dir = Scratch::new();
    dir.write("s.toml", SCENE);
    let out = succeed(&dir, &["turntable", "s.toml", "--frames", "6", "--fps", "10", "--width", "40", "--height", "30", "-o", "spin.gif"]);
    assert!(out.contains("6 frames of 40×30 px at 10 fps"), "stdout: {out}");
    let gif = read_gif(&dir.path("spin.gif"));
    assert_eq!((gif.size, gif.frames.len(), gif.repeat), ((40, 30), 6, gif::Repeat::Infinite));
    assert_eq!(gif.delays, [10; 6], "10 fps is 10 hundredths a frame");
    succeed(&dir, &["turntable", "s.toml", "--frames", "2", "--width", "40", "--height", "30", "-o", "spin.gif"]);
    assert_eq!(read_gif(&dir.path("spin.gif")).delays, [4; 2], "the default 25 fps is 4 hundredths");
}

#[test]
fn the_camera_turns_and_a_full_turn_comes_back_to_the_first_frame() {
    let dir = Scratch::new();
    dir.write("s.toml", SCENE);
    // 8 frames make a full turn; a ninth, at 360°, must be the first again.
    succeed(&dir, &["turntable", "s.toml", "--frames", "9", "--degrees", "405", "-o", "spin.gif"]);
    let frames = read_gif(&dir.path("spin.gif")).frames;
    assert_eq!(frames.len(), 9);
    assert!(max_difference(&frames[0], &frames[1]) > 40, "the camera did not move between frames 0 and 1");
    assert!(max_difference(&frames[0], &frames[8]) <= 2, "frame 8 (360°) differs from frame 0 (0°)");
    // The camera moves, the scene does not: frame 0 is the scene's own view.
    succeed(&dir, &["render", "s.toml", "-o", "still.png"]);
    assert!(max_difference(&frames[0], &decode(&dir.path("still.png"))) <= 24, "frame 0 is not the scene's view");
}

#[test]
fn a_png_sequence_writes_one_file_per_frame_and_an_apng_holds_every_frame() {
    let dir = Scratch::new();
    dir.write("s.toml", SCENE);
    std::fs::create_dir(dir.path("frames")).unwrap();
    succeed(&dir, &["turntable", "s.toml", "--frames", "5", "--move", "light", "-o", "frames/spin_%03d.png"]);
    let names: Vec<String> = (0..5).map(|k| format!("frames/spin_{k:03}.png")).collect();
    let mut expected = names.clone();
    expected.extend(["frames".to_string(), "s.toml".to_string()]);
    expected.sort();
    assert_eq!(dir.listing(), expected);
    let first = decode(&dir.path(&names[0]));
    assert!(max_difference(&first, &decode(&dir.path(&names[2]))) > 20, "the lights did not move");
    succeed(&dir, &["turntable", "s.toml", "--frames", "5", "--move", "light", "--fps", "20", "-o", "spin.apng"]);
    let bytes = std::fs::read(dir.path("spin.apng")).unwrap();
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().expect("a PNG");
    let control = reader.info().animation_control.expect("an animated PNG");
    assert_eq!((control.num_frames, control.num_plays), (5, 0), "5 frames, looping forever");
    let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
    for (k, name) in names.iter().enumerate() {
        let info = reader.next_frame(&mut buffer).unwrap_or_else(|e| panic!("frame {k}: {e}"));
        let fctl = reader.info().frame_control.expect("a frame control");
        assert_eq!((info.width, info.height, fctl.delay_num, fctl.delay_den), (64, 48, 1, 20));
        let frame = image::RgbImage::from_raw(64, 48, buffer[..info.buffer_size()].to_vec()).unwrap();
        assert!(frame == decode(&dir.path(name)), "APNG frame {k} is not PNG frame {k}");
    }
}

#[test]
fn bad_turntables_fail_with_one_line_and_write_nothing() {
    let dir = Scratch::new();
    dir.write("s.toml", SCENE);
    dir.write("dark.toml", "[[lights]]\ntype = \"ambient\"\n[[objects]]\nshape = \"sphere\"\n");
    fail(&dir, &["turntable", "s.toml", "-o", "spin.png"], &["spin.png", ".gif", ".apng", "%03d"]);
    fail(&dir, &["turntable", "s.toml", "-o", "spin_%03d_%d.png"], &["more than one %"]);
    fail(&dir, &["turntable", "s.toml", "-o", "nowhere/spin_%03d.png"], &["folder does not exist"]);
    fail(&dir, &["turntable", "s.toml", "--axis", "0,0,0", "-o", "spin.gif"], &["--axis", "non-zero"]);
    fail(&dir, &["turntable", "s.toml", "--axis", "sideways", "-o", "spin.gif"], &["--axis"]);
    fail(&dir, &["turntable", "s.toml", "--frames", "0", "-o", "spin.gif"], &["--frames"]);
    fail(&dir, &["turntable", "s.toml", "--degrees", "nan", "-o", "spin.gif"], &["--degrees"]);
    fail(&dir, &["turntable", "dark.toml", "--move", "light", "-o", "spin.gif"], &["no point or directional light"]);
    fail(&dir, &["turntable", "s.toml", "--set", "camera.fov=0", "-o", "spin.gif"], &["camera.fov"]);
}

/// Two 10-segment spheres side by side, Gouraud on the left and Phong on the
/// right, an orthographic camera and a directional light circling the view
/// axis, so both spheres always see the same light and view directions.
const HIGHLIGHTS: &str = r#"
[image]
width = 160
height = 80
background = [0, 0, 0]
[camera]
eye = [0, 0, 10]
target = [0, 0, 0]
projection = "orthographic"
view_height = 2.4
[[lights]]
type = "ambient"
intensity = [0.1, 0.1, 0.1]
[[lights]]
type = "directional"
direction = [-0.5, -0.3, -1]
[materials.m]
color = [0.1, 0.2, 0.6]
kd = 0.6
ks = 0.6
shininess = 30
[[objects]]
shape = "sphere"
segments = 10
position = [-1.2, 0, 0]
material = "m"
shading = "gouraud"
[[objects]]
shape = "sphere"
segments = 10
position = [1.2, 0, 0]
material = "m"
shading = "phong"
"#;

/// The brightest channel sum in the left and the right half of a frame.
fn peaks(frame: &image::RgbImage) -> (u32, u32) {
    let half = frame.width() / 2;
    let peak = |x0: u32| {
        let pixels = crop(frame, x0, 0, half, frame.height());
        pixels.pixels().map(|p| p.0.iter().map(|&c| c as u32).sum::<u32>()).max().unwrap_or(0)
    };
    (peak(0), peak(half))
}

#[test]
fn the_gouraud_highlight_flickers_as_the_light_circles_while_phong_holds_steady() {
    let dir = Scratch::new();
    dir.write("h.toml", HIGHLIGHTS);
    succeed(&dir, &["turntable", "h.toml", "--move", "light", "--axis", "z", "--frames", "24", "-o", "spin.gif"]);
    let frames = read_gif(&dir.path("spin.gif")).frames;
    let (gouraud, phong): (Vec<u32>, Vec<u32>) = frames.iter().map(peaks).unzip();
    let spread = |v: &[u32]| v.iter().max().unwrap() - v.iter().min().unwrap();
    eprintln!("peak R+G+B over 24 frames: Gouraud {gouraud:?} (spread {}), Phong {phong:?} (spread {})", spread(&gouraud), spread(&phong));
    assert!(spread(&phong) <= 20, "the Phong highlight's peak varies by {} levels", spread(&phong));
    assert!(spread(&gouraud) >= 3 * spread(&phong).max(20), "the Gouraud peak varies by only {}", spread(&gouraud));
}

// -------------------------------------------------------------------- diff

fn png(dir: &Scratch, name: &str, w: u32, h: u32, changes: &[(u32, u32, [u8; 3])]) -> PathBuf {
    let mut image = image::RgbImage::from_pixel(w, h, image::Rgb([40, 80, 120]));
    for &(x, y, rgb) in changes {
        image.put_pixel(x, y, image::Rgb(rgb));
    }
    let path = dir.path(name);
    image.save(&path).unwrap();
    path
}

fn json(out: &str) -> serde_json::Value {
    serde_json::from_str(out.trim()).unwrap_or_else(|e| panic!("not one JSON object ({e}): {out}"))
}

#[test]
fn identical_images_differ_by_nothing() {
    let dir = Scratch::new();
    png(&dir, "a.png", 10, 10, &[]);
    png(&dir, "b.png", 10, 10, &[]);
    let out = succeed(&dir, &["diff", "a.png", "b.png"]);
    assert!(out.contains("PSNR: ∞ (identical)") && out.contains("differing pixels: 0 of 100"), "{out}");
    let report = json(&succeed(&dir, &["diff", "a.png", "b.png", "--json", "--fail-above", "0"]));
    assert_eq!((report["mean"].as_f64(), report["max"].as_u64()), (Some(0.0), Some(0)));
    assert!(report["psnr_db"].is_null() && report["identical"] == true);
}

#[test]
fn a_known_change_gives_the_statistics_computed_by_hand() {
    let dir = Scratch::new();
    png(&dir, "a.png", 10, 10, &[]);
    // One pixel 10 levels redder, one 135 levels bluer: 300 channels in all.
    png(&dir, "b.png", 10, 10, &[(2, 3, [50, 80, 120]), (7, 7, [40, 80, 255])]);
    let report = json(&succeed(&dir, &["diff", "a.png", "b.png", "--json", "-o", "d.png"]));
    let mse = (10.0f64 * 10.0 + 135.0 * 135.0) / 300.0;
    let close = |key: &str, want: f64| {
        let got = report[key].as_f64().unwrap();
        assert!((got - want).abs() < 1e-9, "{key}: {got}, by hand {want}");
    };
    close("mean", 145.0 / 300.0);
    close("psnr_db", 10.0 * (255.0f64 * 255.0 / mse).log10());
    assert_eq!(report["mean_rgb"], serde_json::json!([0.1, 0.0, 1.35]));
    assert_eq!(report["max_rgb"], serde_json::json!([10, 0, 135]));
    assert_eq!(report["differing_pixels"], 2);
    let text = succeed(&dir, &["diff", "a.png", "b.png"]);
    assert!(text.contains("PSNR: 30.27 dB") && text.contains("max difference: 135 levels (R 10, G 0, B 135)"), "{text}");
    // The difference image: unchanged pixels a dim grey, the changes in false colour.
    let d = decode(&dir.path("d.png"));
    let luma = (299 * 40 + 587 * 80 + 114 * 120) / 1000 / 4;
    assert_eq!(d.get_pixel(0, 0).0, [luma as u8; 3]);
    let (small, large) = (d.get_pixel(2, 3).0, d.get_pixel(7, 7).0);
    assert!(small[1] > 200 && small[0] > 100 && small[2] < 150, "10 levels: between cyan and yellow, got {small:?}");
    assert!(large[0] == 255 && large[1] > 32 && large[2] > 32, "135 levels: between red and white, got {large:?}");
}

#[test]
fn fail_above_sets_the_exit_status_after_the_report() {
    let dir = Scratch::new();
    png(&dir, "a.png", 4, 4, &[]);
    png(&dir, "b.png", 4, 4, &[(0, 0, [43, 80, 120])]);
    succeed(&dir, &["diff", "a.png", "b.png", "--fail-above", "3"]);
    let out = dir.run(&["diff", "a.png", "b.png", "--fail-above", "2"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stdout).contains("max difference: 3 levels"), "the report is printed first");
    assert_eq!(text(&out.stderr).trim(), "chiaro: error: a.png and b.png differ by up to 3 levels, more than --fail-above 2");
}

#[test]
fn images_of_different_sizes_or_unreadable_files_are_errors() {
    let dir = Scratch::new();
    png(&dir, "a.png", 10, 10, &[]);
    png(&dir, "b.png", 10, 12, &[]);
    dir.write("bad.png", b"not a png");
    fail(&dir, &["diff", "a.png", "b.png", "-o", "d.png"], &["a.png is 10×10 px but b.png is 10×12 px"]);
    fail(&dir, &["diff", "a.png", "bad.png"], &["bad.png", "cannot read"]);
    fail(&dir, &["diff", "a.png", "missing.png"], &["missing.png"]);
    fail(&dir, &["diff", "a.png", "a.png", "-o", "d.jpg"], &["d.jpg", ".png"]);
}

#[test]
fn diff_never_writes_over_an_input() {
    let dir = Scratch::new();
    png(&dir, "a.png", 4, 4, &[]);
    png(&dir, "b.png", 4, 4, &[(0, 0, [43, 80, 120])]);
    std::fs::create_dir(dir.path("sub")).unwrap();
    let before = std::fs::read(dir.path("a.png")).unwrap();
    fail(&dir, &["diff", "a.png", "b.png", "-o", "a.png"], &["a.png", "is the input a.png"]);
    fail(&dir, &["diff", "a.png", "b.png", "-o", "./sub/../b.png"], &["is the input b.png"]);
    assert_eq!(std::fs::read(dir.path("a.png")).unwrap(), before, "a.png is untouched");
}

// --------------------------------------------------------------- Ctrl-C

/// SIGINT during a long turntable: it stops after the frame in progress,
/// says "interrupted", exits with 130 and leaves no file behind.
#[cfg(unix)]
#[test]
fn ctrl_c_stops_a_turntable_cleanly() {
    let dir = Scratch::new();
    dir.write("s.toml", SCENE);
    let before = dir.listing();
    let args = ["turntable", "s.toml", "--frames", "3600", "--width", "320", "--height", "240", "-o", "spin.gif"];
    let child = dir.command(&args).stdout(std::process::Stdio::piped()).stderr(std::process::Stdio::piped()).spawn().unwrap();
    // Wait until the temporary GIF exists: frames are being rendered.
    let started = std::time::Instant::now();
    while dir.listing() == before && started.elapsed().as_secs() < 20 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert_ne!(dir.listing(), before, "the turntable never started writing");
    let pid = child.id().to_string();
    assert!(Command::new("kill").args(["-INT", &pid]).status().unwrap().success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "stderr: {}", text(&out.stderr));
    assert_eq!(text(&out.stderr), "chiaro: interrupted\n");
    assert_eq!(dir.listing(), before, "a file was left behind");
}

/// SIGTERM and a second Ctrl-C: the first signal of either kind cancels the
/// frame in progress at its next tile (exit 130, no file left); a second
/// Ctrl-C ends the process at once.
#[cfg(unix)]
#[test]
fn sigterm_cancels_a_long_render_mid_frame_and_leaves_no_file() {
    let dir = Scratch::new();
    dir.write("s.toml", SCENE);
    let before = dir.listing();
    // One frame of this size takes many seconds: the signal must stop it between tiles.
    let args = ["render", "s.toml", "--width", "8000", "--height", "8000", "--set", "image.samples=16", "-o", "big.png"];
    let child = dir.command(&args).stdout(std::process::Stdio::piped()).stderr(std::process::Stdio::piped()).spawn().unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let pid = child.id().to_string();
    let sent = std::time::Instant::now();
    assert!(Command::new("kill").args(["-TERM", &pid]).status().unwrap().success());
    let out = child.wait_with_output().unwrap();
    assert!(sent.elapsed().as_secs() < 10, "the frame was not cancelled: it took {:?}", sent.elapsed());
    assert_eq!(out.status.code(), Some(130), "stderr: {}", text(&out.stderr));
    assert_eq!(text(&out.stderr), "chiaro: interrupted\n");
    assert_eq!(dir.listing(), before, "a file was left behind");
}

#[cfg(unix)]
#[test]
fn a_closed_standard_output_ends_the_command_quietly() {
    let dir = Scratch::new();
    dir.write("s.toml", SCENE);
    for args in [
        &["render", "s.toml", "--width", "32", "--height", "32", "-o", "x.png"][..],
        &["bench", "s.toml", "--width", "32", "--height", "32", "--frames", "1"],
    ] {
        let mut child = dir.command(args).stdout(std::process::Stdio::piped()).stderr(std::process::Stdio::piped()).spawn().unwrap();
        drop(child.stdout.take()); // the reader goes away before anything is printed
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.code(), Some(0), "{args:?}: stderr {}", text(&out.stderr));
        assert_eq!(text(&out.stderr), "", "{args:?}: no panic, no message");
    }
}

#[test]
fn thread_counts_beyond_the_limit_are_refused() {
    let dir = Scratch::new();
    dir.write("s.toml", SCENE);
    for n in ["0", "1025", "20000"] {
        let out = dir.run(&["render", "s.toml", "--threads", n, "-o", "x.png"]);
        assert_eq!(out.status.code(), Some(2), "--threads {n}");
        let err = text(&out.stderr);
        assert!(err.contains("--threads") && err.contains("1..=1024") && err.lines().count() == 1, "--threads {n}: {err}");
    }
}
