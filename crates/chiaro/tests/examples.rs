//! The example scenes keep working: every `examples/*.toml` loads, renders
//! (small and with one sample, so the test is quick) and shows something —
//! a good part of the image differs from the same scene with no objects, and
//! it is shaded, not one flat colour.

mod common;

use chiaro::scene::load_scene;
use chiaro::Renderer;
use chiaro::RgbImage;
use common::image::{colours, differing_pixels};
use common::{repo, toml_files};
use std::path::{Path, PathBuf};

/// Small and fast: what CI can afford for every example.
const QUICK: [&str; 3] = ["image.width=160", "image.height=120", "image.samples=1"];
/// At least this fraction of the pixels must show an object.
const MIN_COVERED_FRACTION: f64 = 0.05;
/// And the image must hold at least this many distinct colours (shading).
const MIN_DISTINCT_COLOURS: usize = 32;

fn examples_dir() -> PathBuf {
    repo().join("examples")
}

fn render(path: &Path, extra: &[&str]) -> Result<RgbImage, String> {
    let overrides: Vec<String> = QUICK.iter().chain(extra).map(|s| s.to_string()).collect();
    let scene = load_scene(path, &overrides).map_err(|e| e.to_string())?;
    Ok(Renderer::new(&scene).map_err(|e| e.to_string())?.render().map_err(|e| e.to_string())?.0)
}

/// What is wrong with the example at `path`, if anything.
fn check(path: &Path) -> Result<(), String> {
    let image = render(path, &[])?;
    // Without objects, section planes would name objects that do not exist.
    let empty = render(path, &["objects=[]", "sections=[]"])?;
    let covered = differing_pixels(&image, &empty, 0);
    let fraction = covered as f64 / (image.width * image.height) as f64;
    if fraction < MIN_COVERED_FRACTION {
        return Err(format!("only {:.1}% of the pixels show an object (want >= {:.0}%)", fraction * 100.0, MIN_COVERED_FRACTION * 100.0));
    }
    let colours = colours(&image, |_| true);
    if colours.len() < MIN_DISTINCT_COLOURS {
        return Err(format!("only {} distinct colours (want >= {MIN_DISTINCT_COLOURS})", colours.len()));
    }
    Ok(())
}

#[test]
fn every_example_renders_something() {
    let scenes = toml_files(&examples_dir());
    assert!(!scenes.is_empty(), "no scenes in {}", examples_dir().display());
    let failures: Vec<String> =
        scenes.iter().filter_map(|p| check(p).err().map(|e| format!("{}: {e}", p.file_name().unwrap().to_string_lossy()))).collect();
    assert!(failures.is_empty(), "{} of {} examples fail:\n{}", failures.len(), scenes.len(), failures.join("\n"));
}

// ------------------------------------------------------------ the course

fn course_dir() -> PathBuf {
    examples_dir().join("course")
}

#[test]
fn every_course_scene_renders_something() {
    let scenes = toml_files(&course_dir());
    assert!(scenes.len() >= 6, "examples/course holds {} scenes", scenes.len());
    let failures: Vec<String> =
        scenes.iter().filter_map(|p| check(p).err().map(|e| format!("{}: {e}", p.file_name().unwrap().to_string_lossy()))).collect();
    assert!(failures.is_empty(), "{} of {} course scenes fail:\n{}", failures.len(), scenes.len(), failures.join("\n"));
}

/// One command of docs/course/render.sh, its words as the shell splits them
/// (single quotes only, which is all the script uses), the script's
/// variables put in: `["chiaro", "sweep", "examples/course/02-lights.toml", ...]`.
fn course_commands() -> Vec<Vec<String>> {
    let script = std::fs::read_to_string(repo().join("docs/course/render.sh")).expect("docs/course/render.sh");
    let words = |line: &str| -> Vec<String> {
        let (mut all, mut word, mut quoted) = (Vec::new(), String::new(), false);
        for c in line.chars() {
            match c {
                '\'' => quoted = !quoted,
                ' ' if !quoted => all.extend((!word.is_empty()).then(|| std::mem::take(&mut word))),
                _ => word.push(c),
            }
        }
        all.extend((!word.is_empty()).then_some(word));
        all.iter()
            .map(|w| {
                w.replace("\"$chiaro\"", "chiaro")
                    .replace("\"$python\"", "python")
                    .replace("$ex", "examples/course")
                    .replace("$out", "docs/course/images")
            })
            .collect()
    };
    script.lines().filter(|l| l.starts_with("\"$chiaro\"") || l.starts_with("\"$python\"")).map(words).collect()
}

/// The values of `--vary PATH=V1,V2,...`: split at commas outside brackets, braces and quotes.
fn vary_values(spec: &str) -> Vec<String> {
    let (path, values) = spec.split_once('=').expect("--vary PATH=VALUES");
    let (mut out, mut value, mut depth, mut quoted) = (Vec::new(), String::new(), 0, false);
    for c in values.chars() {
        match c {
            '"' => quoted = !quoted,
            '[' | '{' if !quoted => depth += 1,
            ']' | '}' if !quoted => depth -= 1,
            ',' if depth == 0 && !quoted => {
                out.push(format!("{path}={}", std::mem::take(&mut value)));
                continue;
            }
            _ => {}
        }
        value.push(c);
    }
    out.push(format!("{path}={value}"));
    out
}

/// Every `chiaro` command of docs/course/render.sh names a course scene, and
/// its overrides (each value of each `--vary`) still apply to it and name
/// its materials: a renamed key or material breaks this test, not the next
/// run of the script.
#[test]
fn the_course_commands_still_apply_to_their_scenes() {
    let commands: Vec<_> = course_commands().into_iter().filter(|c| c[0] == "chiaro").collect();
    assert!(commands.len() >= 30, "render.sh has {} chiaro commands", commands.len());
    for command in &commands {
        let scene = repo().join(&command[2]);
        assert!(command[2].starts_with("examples/course/") && scene.is_file(), "{command:?}: not a course scene");
        let (mut sets, mut varied) = (Vec::new(), Vec::new());
        for pair in command.windows(2) {
            match pair[0].as_str() {
                "--set" => sets.push(pair[1].clone()),
                "--width" => sets.push(format!("image.width={}", pair[1])),
                "--height" => sets.push(format!("image.height={}", pair[1])),
                "--vary" => varied.push(vary_values(&pair[1])),
                _ => {}
            }
        }
        let first = |v: &Vec<String>| v[0].clone();
        let mut all = vec![sets.clone()];
        for values in &varied {
            for value in values {
                let mut overrides = sets.clone();
                overrides.extend(varied.iter().map(first));
                overrides.retain(|o| o.split_once('=').map(|p| p.0) != value.split_once('=').map(|p| p.0));
                overrides.push(value.clone());
                all.push(overrides);
            }
        }
        let defined = load_scene(&scene, &[]).unwrap().materials;
        for overrides in all {
            load_scene(&scene, &overrides).unwrap_or_else(|e| panic!("{}: {e}", command.join(" ")));
            // A misspelt material name would make a new, unused material.
            for name in overrides.iter().filter_map(|o| o.strip_prefix("materials.")?.split('.').next()) {
                assert!(defined.contains_key(name), "{}: the scene has no material `{name}`", command.join(" "));
            }
        }
    }
}

/// docs/course/images/README.md lists every picture in docs/course/images
/// with the very command of render.sh that makes it, and render.sh makes
/// nothing the list or the folder lacks.
#[test]
fn course_pictures_are_listed_with_their_commands() {
    let images = repo().join("docs/course/images");
    let readme = std::fs::read_to_string(images.join("README.md")).expect("docs/course/images/README.md");
    let listed: Vec<(String, String)> = readme
        .lines()
        .filter_map(|l| {
            let cells: Vec<&str> = l.split(" | ").collect();
            let name = cells.first()?.strip_prefix("| `")?.strip_suffix('`')?;
            Some((name.to_string(), cells.get(1)?.trim_matches('`').to_string()))
        })
        .collect();
    let mut files: Vec<String> = std::fs::read_dir(&images)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
        .filter(|n| n != "README.md")
        .collect();
    files.sort();
    let script: Vec<String> = course_commands().iter().map(|c| c.join(" ")).collect();
    let mut names: Vec<String> = listed.iter().map(|(n, _)| n.clone()).collect();
    names.sort();
    assert_eq!(names, files, "the pictures README.md lists and those in docs/course/images");
    assert_eq!(listed.len(), script.len(), "README.md lists {} pictures, render.sh has {} commands", listed.len(), script.len());
    for ((name, command), line) in listed.iter().zip(&script) {
        let unquoted = command.replace('\'', "");
        assert_eq!(&unquoted, line, "the command README.md gives for {name} is not render.sh's");
        assert!(line.contains(&format!("docs/course/images/{name}")), "{line} does not make {name}");
    }
}
