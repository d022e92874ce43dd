//! `chiaro render --pass`: the pass files appear beside the PNG with the
//! right sizes and types and read back to the library's values; a bad pass
//! name is a one-line error and writes no file.

use chiaro::PassSet;
use chiaro::Renderer;
use std::path::Path;
use std::process::{Command, Output};

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_chiaro"))
        .args(args)
        .current_dir(dir)
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("the chiaro binary runs")
}

fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

/// Every value of a one-channel TIFF (f32 or u32), with its size.
fn read_tiff(path: &Path) -> (u32, u32, tiff::decoder::DecodingResult) {
    let mut d = tiff::decoder::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).expect("tiff exists"))).expect("a TIFF");
    let (w, h) = d.dimensions().expect("size");
    (w, h, d.read_image().expect("pixels"))
}

#[test]
fn every_pass_is_written_beside_the_image_and_reads_back_to_the_librarys_values() {
    let dir = tempfile::tempdir().expect("scratch");
    let args = ["render", "--width", "96", "--height", "64", "--pass", "depth,id,normal,rgba", "-o", "out.png"];
    let out = run(dir.path(), &args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(listing(dir.path()), ["out.depth.tiff", "out.id.png", "out.normal.exr", "out.png", "out.rgba.exr", "out.triangle.tiff"]);

    let scene = chiaro::scene::demo_scene(&["image.width=96".into(), "image.height=64".into()]).expect("demo");
    let (image, p, _) = Renderer::new(&scene).expect("loads").render_with_passes(PassSet::ALL).expect("renders");
    let png = image::open(dir.path().join("out.png")).expect("png").to_rgb8();
    assert_eq!(png.as_raw(), &image.pixels);

    let rgba = image::open(dir.path().join("out.rgba.exr")).expect("rgba exr");
    assert_eq!((rgba.width(), rgba.height()), (96, 64));
    let rgba = rgba.into_rgba32f();
    assert_eq!(rgba.as_raw().as_slice(), p.rgba.expect("rgba").as_flattened());

    let normal = image::open(dir.path().join("out.normal.exr")).expect("normal exr").into_rgb32f();
    assert_eq!(normal.dimensions(), (96, 64));
    assert_eq!(normal.as_raw().as_slice(), p.normal.expect("normal").as_flattened());

    let (w, h, depth) = read_tiff(&dir.path().join("out.depth.tiff"));
    assert_eq!((w, h), (96, 64));
    let tiff::decoder::DecodingResult::F32(depth) = depth else { panic!("depth is not 32-bit float") };
    assert_eq!(depth, p.depth.expect("depth"));

    let ids = p.ids.expect("ids");
    let objects = image::open(dir.path().join("out.id.png")).expect("id png");
    let objects = match objects {
        image::DynamicImage::ImageLuma16(g) => g,
        other => panic!("the id image is {:?}, not 16-bit grey", other.color()),
    };
    assert_eq!(objects.dimensions(), (96, 64));
    let expected: Vec<u16> = ids.iter().map(|id| if id.object == u32::MAX { u16::MAX } else { id.object as u16 }).collect();
    assert_eq!(objects.as_raw(), &expected);
    assert!(expected.contains(&u16::MAX) && expected.contains(&0));

    let (w, h, triangles) = read_tiff(&dir.path().join("out.triangle.tiff"));
    assert_eq!((w, h), (96, 64));
    let tiff::decoder::DecodingResult::U32(triangles) = triangles else { panic!("triangle ids are not 32-bit integers") };
    assert_eq!(triangles, ids.iter().map(|id| id.triangle).collect::<Vec<_>>());
}

#[test]
fn one_pass_writes_only_its_files() {
    let dir = tempfile::tempdir().expect("scratch");
    let out = run(dir.path(), &["render", "--width", "40", "--height", "30", "--pass", "depth", "-o", "a.b.png"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(listing(dir.path()), ["a.b.depth.tiff", "a.b.png"]);
}

#[test]
fn a_bad_pass_name_is_one_line_listing_the_passes_and_writes_nothing() {
    let dir = tempfile::tempdir().expect("scratch");
    for list in ["depth,albedo", ""] {
        let out = run(dir.path(), &["render", "--width", "40", "--height", "30", "--pass", list, "-o", "out.png"]);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains("rgba, depth, id, normal") && !err.contains("panicked"), "{err}");
        assert!(listing(dir.path()).is_empty(), "files written: {:?}", listing(dir.path()));
    }
    let out = run(dir.path(), &["render", "--pass", "depth", "-o", "out.svg"]);
    assert!(!out.status.success());
    assert!(listing(dir.path()).is_empty());
}
