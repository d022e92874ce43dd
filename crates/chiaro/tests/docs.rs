//! The documentation says what the code does:
//! - every TOML and JSON scene snippet in the README and docs/ loads and renders;
//! - every key in the tables of docs/scene-format.md is a key the parser
//!   accepts, and every key it accepts is in the tables (the parser lists the
//!   keys it takes when it meets an unknown one, so this asks it);
//! - the example messages under "Errors" are the messages the parser gives.

mod common;

use chiaro::scene::{parse_scene, SceneFormat};
use common::{repo, strings};
use std::collections::BTreeSet;

fn read(relative: &str) -> String {
    let path = repo().join(relative);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// The fenced blocks of `text` in `language`, each with its first line number.
fn fenced(text: &str, language: &str) -> Vec<(usize, String)> {
    let mut blocks = Vec::new();
    let mut open: Option<(usize, String)> = None;
    for (n, line) in text.lines().enumerate() {
        match &mut open {
            None if line.trim() == format!("```{language}") => open = Some((n + 2, String::new())),
            Some(_) if line.trim() == "```" => blocks.extend(open.take()),
            Some((_, body)) => {
                body.push_str(line);
                body.push('\n');
            }
            None => {}
        }
    }
    blocks
}

/// The documents whose scene snippets must work.
const DOCUMENTS: [&str; 3] = ["README.md", "docs/scene-format.md", "docs/cli.md"];
/// What a snippet's `file = "..."` model is replaced with: a real CAD part.
const STAND_IN_MODEL: &str = "tests/data/models/cad/trimesh_parts/featuretype.STL";

/// Loads and renders one snippet, small, from a folder holding a stand-in
/// for every model file it names.
fn render_snippet(text: &str, format: SceneFormat) -> Result<(), String> {
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    for line in text.lines() {
        let Some(rest) = line.trim().strip_prefix("file = \"") else { continue };
        let name = rest.split('"').next().unwrap_or_default();
        let target = dir.path().join(name);
        std::fs::create_dir_all(target.parent().unwrap()).map_err(|e| e.to_string())?;
        std::fs::copy(repo().join(STAND_IN_MODEL), &target).map_err(|e| e.to_string())?;
    }
    let quick = ["image.width=96", "image.height=64", "image.samples=1"].map(String::from);
    let scene = parse_scene(text, format, dir.path(), "snippet", &quick).map_err(|e| e.to_string())?;
    chiaro::Renderer::new(&scene).map_err(|e| e.to_string())?.render().map_err(|e| e.to_string())?;
    Ok(())
}

#[test]
fn every_scene_snippet_in_the_docs_renders() {
    let mut failures = Vec::new();
    let mut count = 0;
    for doc in DOCUMENTS {
        let text = read(doc);
        for (language, format) in [("toml", SceneFormat::Toml), ("json", SceneFormat::Json)] {
            for (line, snippet) in fenced(&text, language) {
                count += 1;
                if let Err(e) = render_snippet(&snippet, format) {
                    failures.push(format!("{doc} line {line}: {e}"));
                }
            }
        }
    }
    assert!(count >= 3, "found only {count} snippets: the fence syntax changed?");
    assert!(failures.is_empty(), "snippets that do not work:\n{}", failures.join("\n"));
}

/// The backticked key names in the first column of the tables of the
/// section of scene-format.md whose heading starts with `heading`.
fn table_keys(heading: &str) -> BTreeSet<String> {
    let text = read("docs/scene-format.md");
    let section = text
        .split("\n#")
        .find(|s| s.trim_start_matches('#').trim_start().starts_with(heading))
        .unwrap_or_else(|| panic!("no section `{heading}` in docs/scene-format.md"));
    section.lines().filter_map(|l| l.strip_prefix("| `")).filter_map(|l| l.split('`').next()).map(String::from).collect()
}

/// The keys the parser takes where `toml` puts an unknown key `zzz`, read
/// from the list its error gives after `marker`.
fn accepted_keys(toml: &str, marker: &str) -> BTreeSet<String> {
    let err = common::parse(toml, &[]).expect_err("zzz is refused").to_string();
    let list = err.split(marker).nth(1).unwrap_or_else(|| panic!("no `{marker}` in: {err}"));
    list.split(',').map(|k| k.trim().trim_end_matches('.').to_string()).filter(|k| !k.is_empty()).collect()
}

#[test]
fn the_key_tables_list_exactly_the_keys_the_parser_accepts() {
    let expected = "expected one of:";
    let cases: [(&str, &str, &str); 7] = [
        ("`[image]`", "[image]\nzzz = 1\n", expected),
        ("`[camera]`", "[camera]\nzzz = 1\n", expected),
        ("`[render]`", "[render]\nzzz = 1\n", expected),
        ("`[shadows]`", "[shadows]\nzzz = 1\n", expected),
        ("`[materials.NAME]`", "[materials.m]\nzzz = 1\n", expected),
        ("`[[sections]]`", "[[sections]]\nnormal = [0, 0, 1]\nzzz = 1\n", expected),
        ("`[[lights]]`", "[[lights]]\ntype = \"point\"\nposition = [0, 1, 0]\nzzz = 1\n", expected),
    ];
    for (heading, toml, marker) in cases {
        let mut documented = table_keys(heading);
        let mut accepted = accepted_keys(toml, marker);
        if heading == "`[[lights]]`" {
            // A light's keys depend on its type; the table lists every type's.
            accepted.extend(accepted_keys("[[lights]]\ntype = \"directional\"\ndirection = [0, -1, 0]\nzzz = 1\n", marker));
        }
        if heading == "`[materials.NAME]`" {
            documented.retain(|k| !k.starts_with('['));
        }
        assert_eq!(documented, accepted, "the table under {heading} and the parser disagree");
    }
}

#[test]
fn the_object_tables_list_exactly_the_keys_each_shape_takes() {
    let common = table_keys("Keys of every object");
    let text = read("docs/scene-format.md");
    let shapes = text.split("\n#").find(|s| s.trim_start_matches('#').trim_start().starts_with("Shapes")).expect("a Shapes section");
    // The table of the keys of a mesh given inline follows the Shapes table.
    let (shapes, inline) = shapes.split_once("A mesh given inline").expect("the inline mesh table");
    let inline: Vec<&str> = inline.lines().filter_map(|l| l.strip_prefix("| `")?.split('`').next()).collect();
    let rows: Vec<(&str, &str)> = shapes.lines().filter_map(|l| l.strip_prefix("| `")).filter_map(|l| l.split_once("` | ")).collect();
    assert!(rows.len() >= 10, "the Shapes table has {} rows", rows.len());
    for (shape, rest) in rows {
        // The shape's own keys: the backticked names in its row.
        let own = rest.split('`').skip(1).step_by(2).filter(|w| !w.is_empty() && w.chars().all(|c| c.is_ascii_lowercase() || c == '_'));
        let own = own.chain(inline.iter().copied().filter(|_| shape == "mesh"));
        let listed: BTreeSet<String> = common.iter().cloned().chain(own.map(String::from)).collect();
        let accepted = accepted_keys(&format!("[[objects]]\nshape = \"{shape}\"\nzzz = 1\n"), "expected one of:");
        assert_eq!(listed, accepted, "the docs and the parser disagree on the keys of shape `{shape}`");
    }
}

/// The scene the "Errors" examples of scene-format.md are made from.
const PART_TOML: &str = r#"[image]
width = 64
height = 48

[camera]
eye = [4.0, 3.0, 5.0]
fovv = 30.0

[materials.gold]
color = [0.8, 0.6, 0.2]

[materials.red_plastic]
color = [0.8, 0.1, 0.1]

[[lights]]
type = "ambient"

[[lights]]
type = "point"
position = [5.0, 8.0, 5.0]

[[objects]]
shape = "plane"

[[objects]]
shape = "box"

[[objects]]
shape = "sphere"
tube = 0.2

[[objects]]
shape = "torus"
material = "chrome"

[[sections]]
normal = [0.0, 0.0, 1.0]
objects = [0, 5]
"#;

/// Each example: the edits to PART_TOML (a line replaced) and the overrides.
fn error_of(replace: Option<(&str, &str)>, overrides: &[&str]) -> String {
    let mut text = PART_TOML.to_string();
    let fixes = [("fovv = 30.0", "fov = 30.0"), ("tube = 0.2", ""), ("material = \"chrome\"", ""), ("objects = [0, 5]", "")];
    for (from, to) in fixes {
        if replace.is_none_or(|(r, _)| r != from) {
            text = text.replace(from, to);
        }
    }
    if let Some((from, to)) = replace {
        text = text.replace(from, to);
    }
    match parse_scene(&text, SceneFormat::Toml, &common::data(), "part.toml", &strings(overrides)) {
        Ok(_) => "no error".into(),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_error_examples_are_the_parsers_messages() {
    let made = [
        error_of(Some(("fovv = 30.0", "fovv = 30.0")), &[]),
        error_of(Some(("tube = 0.2", "tube = 0.2")), &[]),
        error_of(Some(("material = \"chrome\"", "material = \"chrome\"")), &[]),
        error_of(Some(("fovv = 30.0", "fov = nan")), &[]),
        error_of(Some(("objects = [0, 5]", "objects = [0, 5]")), &[]),
        error_of(None, &["camera.fovv=30"]),
        error_of(None, &["lights.5.intensity=[1,1,1]"]),
    ];
    let text = read("docs/scene-format.md");
    let errors = text.split("## Errors").nth(1).expect("an Errors section");
    let (_, block) = fenced(errors, "text").into_iter().next().expect("a text block of examples");
    let documented: Vec<&str> = block.lines().collect();
    let made: Vec<&str> = made.iter().map(String::as_str).collect();
    assert_eq!(documented, made, "docs/scene-format.md's error examples are not what the parser says; it says:\n{}", made.join("\n"));
}
