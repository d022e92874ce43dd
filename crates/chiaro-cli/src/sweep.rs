//! `chiaro sweep`: consumes a scene, its `--set` overrides and one or two
//! `--vary PATH=V1,V2,...`; renders every combination and lays the images
//! out as a labelled sheet (`sheet`): one --vary gives one row with a column
//! per value, two give a row per value of the first and a column per value
//! of the second. Every combination is parsed before anything is rendered,
//! so a bad value fails at once.

use crate::label::Font;
use crate::output::{finish_png, pending_png};
use crate::progress::Progress;
use crate::sheet::{compose, Layout, LABEL_PX};
use crate::stop::{self, check, Stop};
use crate::SceneArgs;
use chiaro::scene::{RenderSettings, Scene};
use chiaro::Error;
use chiaro::Renderer;
use std::path::Path;

/// One `--vary`: a scene path and the values it takes, as typed.
#[derive(Debug, PartialEq)]
pub struct Vary {
    pub path: String,
    pub values: Vec<String>,
}

impl Vary {
    /// `PATH=V1,V2,...`, values split at commas outside brackets and quotes.
    pub fn parse(text: &str) -> chiaro::Result<Vary> {
        let bad = |why: String| Error::invalid(format!("--vary {text}: {why}"));
        let (path, values) =
            text.split_once('=').ok_or_else(|| bad("expected PATH=V1,V2,..., e.g. materials.m.shininess=5,20,100".into()))?;
        let path = path.trim();
        if path.is_empty() || path.split('.').any(|k| k.trim().is_empty()) {
            return Err(bad(format!("`{path}` is not a dotted path like camera.fov")));
        }
        let values = split_values(values).map_err(bad)?;
        Ok(Vary { path: path.to_string(), values })
    }

    fn set(&self, value: usize) -> String {
        format!("{}={}", self.path, self.values[value])
    }
}

/// Splits at the commas that are outside [], {} and quotes; every piece must
/// be non-empty.
fn split_values(text: &str) -> Result<Vec<String>, String> {
    let (mut pieces, mut current) = (Vec::new(), String::new());
    let (mut depth, mut quote) = (0i32, None);
    for c in text.chars() {
        match (quote, c) {
            (Some(q), _) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '[' | '{') => depth += 1,
            (None, ']' | '}') => depth -= 1,
            (None, ',') if depth == 0 => {
                pieces.push(std::mem::take(&mut current));
                continue;
            }
            _ => {}
        }
        if depth < 0 {
            return Err("a closing bracket without its opening one".into());
        }
        current.push(c);
    }
    if depth != 0 || quote.is_some() {
        return Err("an unclosed bracket or quote".into());
    }
    pieces.push(current);
    let pieces: Vec<String> = pieces.iter().map(|p| p.trim().to_string()).collect();
    if pieces.iter().any(String::is_empty) {
        return Err("every value must be non-empty, e.g. 5,20,100".into());
    }
    Ok(pieces)
}

/// The name a label shows for each path: its last key, or the whole path when
/// the last key is a list index or another path ends in the same key.
fn label_names(varies: &[Vary]) -> Vec<String> {
    let last = |p: &str| p.rsplit('.').next().unwrap_or(p).to_string();
    varies
        .iter()
        .map(|v| {
            let name = last(&v.path);
            let shared = varies.iter().filter(|o| last(&o.path) == name).count() > 1;
            if shared || name.parse::<usize>().is_ok() {
                v.path.clone()
            } else {
                name
            }
        })
        .collect()
}

/// Renders the sweep and writes the sheet to `output` (a .png).
pub fn sweep(args: &SceneArgs, varies: &[String], output: &Path) -> Result<(), Stop> {
    let varies: Vec<Vary> = varies.iter().map(|v| Vary::parse(v)).collect::<chiaro::Result<_>>()?;
    if varies.len() > 2 {
        let why = format!("sweep takes one --vary (a row) or two (rows × columns), got {}", varies.len());
        return Err(Error::invalid(why).into());
    }
    let file = pending_png(output)?;
    let (rows, cols) = match varies.as_slice() {
        [only] => (None, only),
        [rows, cols] => (Some(rows), cols),
        _ => return Err(Error::invalid("sweep needs a --vary PATH=V1,V2,...").into()),
    };
    let row_count = rows.map_or(1, |r| r.values.len());
    let mut scenes = Vec::with_capacity(row_count * cols.values.len());
    for r in 0..row_count {
        for c in 0..cols.values.len() {
            let sets: Vec<String> = rows.iter().map(|v| v.set(r)).chain([cols.set(c)]).collect();
            scenes.push(args.load_with(&sets).map_err(|e| named_as_vary(e, &sets))?);
        }
    }
    check_varies_change_something(&varies, &scenes, cols.values.len())?;
    let (width, height) = one_cell_size(&scenes)?;
    let names = label_names(&varies);
    // Labels leave out quotes: `terms = [ambient]`, not `terms = ["ambient"]`.
    let label = |vary: &Vary, name: &str, i: usize| format!("{name} = {}", vary.values[i].replace('"', ""));
    let col_labels: Vec<String> = (0..cols.values.len()).map(|c| label(cols, names.last().unwrap_or(&cols.path), c)).collect();
    let row_labels: Vec<String> = rows.map_or(Vec::new(), |v| (0..v.values.len()).map(|r| label(v, &names[0], r)).collect());
    let font = Font::dejavu_sans(LABEL_PX)?;
    let layout = Layout::new(&font, width, height, &col_labels, &row_labels);
    check_sheet_size(&layout)?;
    let cells = render_cells(&scenes)?;
    let sheet = compose(&layout, &font, &cells);
    finish_png(file, &sheet)?;
    stop::say(format_args!(
        "{}: {} × {} cells of {width}×{height} px, {}×{} px\n",
        output.display(),
        layout.rows,
        layout.cols,
        sheet.width,
        sheet.height
    ))
}

/// The scene parser names an override as `--set PATH=VALUE`; those that
/// came from a --vary are named `--vary PATH=VALUE` instead.
fn named_as_vary(e: Error, sets: &[String]) -> Error {
    let message = e.to_string();
    match sets.iter().find(|set| message.contains(&format!("--set {set}:"))) {
        Some(set) => Error::invalid(message.replacen(&format!("--set {set}:"), &format!("--vary {set}:"), 1)),
        None => e,
    }
}

/// Renders every scene, in order, with a progress bar; stops between cells on Ctrl-C.
fn render_cells(scenes: &[Scene]) -> Result<Vec<chiaro::RgbImage>, Stop> {
    let progress = Progress::new(scenes.len() as u64, "cells");
    let mut warned: Vec<String> = Vec::new();
    let mut cells = Vec::with_capacity(scenes.len());
    for scene in scenes {
        check()?;
        let mut renderer = Renderer::new(scene)?;
        renderer.set_cancel_token(stop::token().clone());
        for w in renderer.warnings() {
            if !warned.contains(w) {
                progress.println(&format!("chiaro: warning: {w}"));
                warned.push(w.clone());
            }
        }
        cells.push(renderer.render()?.0);
        progress.advance();
    }
    check()?;
    Ok(cells)
}

/// A --vary whose values all give the same drawn scene (a misspelt material
/// name makes a new, unused material) is an error: it would sweep nothing.
fn check_varies_change_something(varies: &[Vary], scenes: &[Scene], cols: usize) -> chiaro::Result<()> {
    for (k, vary) in varies.iter().enumerate() {
        let along: Vec<&Scene> =
            if k + 1 == varies.len() { scenes[..cols].iter().collect() } else { scenes.iter().step_by(cols).collect() };
        let first = drawn(along[0]);
        if along.len() > 1 && along[1..].iter().all(|s| drawn(s) == first) {
            let why = format!(
                "--vary {}: its values change nothing that is drawn (is the path spelt as in the scene? \
                 does each object choose its own value?)",
                vary.path
            );
            return Err(Error::invalid(why));
        }
    }
    Ok(())
}

/// The scene as it is drawn: less the materials that no object uses, and
/// with each object's shading resolved (so `render.shading` counts only
/// where an object takes it).
fn drawn(scene: &Scene) -> Scene {
    let mut s = scene.clone();
    s.materials.retain(|name, _| scene.objects.iter().any(|o| o.material.as_deref() == Some(name)));
    for object in &mut s.objects {
        object.shading = Some(object.shading.unwrap_or(scene.render.shading));
    }
    s.render.shading = RenderSettings::DEFAULT.shading;
    s
}

/// The image size every cell shares.
fn one_cell_size(scenes: &[Scene]) -> chiaro::Result<(u32, u32)> {
    let size = |s: &Scene| (s.image.width, s.image.height);
    let first = size(&scenes[0]);
    match scenes.iter().map(size).find(|&s| s != first) {
        None => Ok(first),
        Some(other) => Err(Error::invalid(format!(
            "sweep cells must share one image size, but the values give {}×{} and {}×{}",
            first.0, first.1, other.0, other.1
        ))),
    }
}

fn check_sheet_size(layout: &Layout) -> chiaro::Result<()> {
    use chiaro::scene::limits::{MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE_PX};
    let (w, h) = (layout.width(), layout.height());
    if w > MAX_IMAGE_SIDE_PX as u64 || h > MAX_IMAGE_SIDE_PX as u64 || w * h > MAX_IMAGE_PIXELS {
        let why = format!(
            "the sheet would be {w}×{h} px, beyond the image limits ({MAX_IMAGE_SIDE_PX} px a side, \
             {MAX_IMAGE_PIXELS} px); use fewer values or a smaller --width/--height"
        );
        return Err(Error::invalid(why));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_split_at_commas_outside_brackets_and_quotes() {
        let v = Vary::parse(r#"render.terms=["ambient"],["diffuse", "specular"]"#).unwrap();
        assert_eq!(v.path, "render.terms");
        assert_eq!(v.values, [r#"["ambient"]"#, r#"["diffuse", "specular"]"#]);
        let v = Vary::parse("lights.0.intensity=[1,0,0], [0,1,0]").unwrap();
        assert_eq!(v.values, ["[1,0,0]", "[0,1,0]"]);
        assert_eq!(Vary::parse(r#"objects.0.file="a,b.stl",c.stl"#).unwrap().values, [r#""a,b.stl""#, "c.stl"]);
    }

    #[test]
    fn bad_varies_say_why() {
        for (text, says) in [
            ("render.shading", "expected PATH=V1,V2"),
            ("=1,2", "not a dotted path"),
            ("a..b=1", "not a dotted path"),
            ("camera.fov=", "non-empty"),
            ("camera.fov=30,,40", "non-empty"),
            ("camera.eye=[1,2,3", "unclosed"),
            ("camera.eye=1,2]", "closing bracket"),
        ] {
            let e = Vary::parse(text).unwrap_err().to_string();
            assert!(e.contains(says) && e.contains(text), "{text}: {e}");
        }
    }

    #[test]
    fn labels_use_the_last_key_unless_it_is_ambiguous() {
        let v = |p: &str| Vary { path: p.into(), values: vec!["1".into()] };
        assert_eq!(label_names(&[v("materials.m.shininess"), v("render.shading")]), ["shininess", "shading"]);
        assert_eq!(label_names(&[v("materials.a.ks"), v("materials.b.ks")]), ["materials.a.ks", "materials.b.ks"]);
        assert_eq!(label_names(&[v("camera.eye.0")]), ["camera.eye.0"]);
    }
}
