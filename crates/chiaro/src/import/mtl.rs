//! Wavefront MTL material libraries, as an OBJ file names them.
//!
//! Consumes the `mtllib` statements of an OBJ file; produces `FileMaterial`s
//! (Ka, Kd, Ks, Ns, opacity from `d`, or 1 − `Tr` when there is no `d`, and
//! the textures `map_Kd`, `map_d` and `bump`/`map_Bump` resolved against the
//! .mtl's folder, their options such as `-bm 0.5` skipped; `-clamp on` on
//! `map_Kd` makes the wrap Clamp, else it is Repeat). Texture alpha blends.
//!
//! An MTL problem never fails the import: a missing library, a malformed line
//! (such as `Tr 0  illum 2`) or a missing texture becomes a warning and the
//! value keeps its default (`FileMaterial::DEFAULT_GREY`'s). Statements this
//! renderer does not use (Ke, Ni, illum, Tf, norm, other maps ...) are skipped.

use super::Warning;
use crate::geometry::{FileMaterial, TextureSource};
use crate::scene::TextureWrap;
use glam::Vec3;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The largest .mtl file read, in bytes; a material library is small text.
const MAX_MTL_BYTES: u64 = 64 << 20;
/// At most this many problems of one library are listed, then a count.
const MAX_WARNINGS_PER_FILE: usize = 20;

/// The materials of all libraries of one OBJ file, in file order.
#[derive(Default)]
pub(super) struct MtlLib {
    pub(super) materials: Vec<FileMaterial>,
    /// The id of the first material of each name.
    ids: HashMap<String, usize>,
}

impl MtlLib {
    /// The id of the first material called `name`.
    pub(super) fn find(&self, name: &str) -> Option<usize> {
        self.ids.get(name).copied()
    }

    fn push(&mut self, material: FileMaterial) {
        self.ids.entry(material.name.clone()).or_insert(self.materials.len());
        self.materials.push(material);
    }
}

/// Loads every library named by `mtllib` (`(argument, line)` pairs), resolved
/// against the folder of `obj_path`. Failures become warnings.
pub(super) fn load_libraries(obj_path: &Path, mtllibs: &[(String, usize)], warnings: &mut Vec<Warning>) -> MtlLib {
    let folder = obj_path.parent().unwrap_or(Path::new(""));
    let mut lib = MtlLib::default();
    let mut loaded: Vec<PathBuf> = Vec::new();
    for (argument, line) in mtllibs {
        for file in library_files(folder, argument) {
            if loaded.contains(&file) {
                continue;
            }
            match read_text(&file) {
                Ok(text) => parse_mtl(&file, &text, &mut lib, warnings),
                Err(why) => warnings.push(format!(
                    "{}: line {line}: material library {}: {why}; using the default material",
                    obj_path.display(),
                    file.display()
                )),
            }
            loaded.push(file);
        }
    }
    lib
}

/// The files one `mtllib` argument names: the whole argument when such a file
/// exists (names may hold spaces), else each word (several libraries).
fn library_files(folder: &Path, argument: &str) -> Vec<PathBuf> {
    let whole = folder.join(portable(argument));
    if whole.is_file() || !argument.contains(char::is_whitespace) {
        return vec![whole];
    }
    argument.split_whitespace().map(|name| folder.join(portable(name))).collect()
}

/// A file name written on Windows (`textures\wood.png`) made portable.
fn portable(name: &str) -> String {
    name.replace('\\', "/")
}

/// The text of a library, or why it cannot be read.
fn read_text(path: &Path) -> Result<String, String> {
    let limit = crate::files::Limit { bytes: MAX_MTL_BYTES, name: "MAX_MTL_BYTES" };
    let bytes = crate::files::read_limited(path, limit).map_err(|r| r.to_string())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// A material being read, with what decides its opacity.
struct Pending {
    material: FileMaterial,
    dissolve: Option<f32>,
    transparency: Option<f32>,
}

impl Pending {
    fn finish(self) -> FileMaterial {
        let opacity = match (self.dissolve, self.transparency) {
            (Some(d), _) => d,
            (None, Some(tr)) => 1.0 - tr,
            (None, None) => self.material.opacity,
        };
        FileMaterial { opacity: opacity.clamp(0.0, 1.0), ..self.material }
    }
}

/// Adds the materials of the library text at `path` to `lib`.
fn parse_mtl(path: &Path, text: &str, lib: &mut MtlLib, warnings: &mut Vec<Warning>) {
    let folder = path.parent().unwrap_or(Path::new(""));
    let mut current: Option<Pending> = None;
    let mut problems: Vec<(usize, String)> = Vec::new();
    let mut problem_count = 0;
    for (index, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        let Some(keyword) = line.split_whitespace().next() else { continue };
        let rest = line[keyword.len()..].trim();
        let problem = if keyword == "newmtl" {
            if let Some(done) = current.take() {
                lib.push(done.finish());
            }
            let material = FileMaterial { name: rest.to_string(), ..FileMaterial::DEFAULT_GREY };
            current = Some(Pending { material, dissolve: None, transparency: None });
            let twice = lib.find(rest).is_some();
            twice.then(|| format!("material {rest:?} is defined twice; the first is used"))
        } else if let Some(pending) = current.as_mut() {
            apply_statement(pending, keyword, rest, folder).err()
        } else {
            Some(format!("{keyword:?} before any \"newmtl\", ignored"))
        };
        if let Some(why) = problem {
            problem_count += 1;
            if problems.len() < MAX_WARNINGS_PER_FILE {
                problems.push((index + 1, why));
            }
        }
    }
    if let Some(done) = current.take() {
        lib.push(done.finish());
    }
    for (line, why) in &problems {
        warnings.push(format!("{}: line {line}: {why}", path.display()));
    }
    if problem_count > problems.len() {
        let more = problem_count - problems.len();
        warnings.push(format!("{}: {more} more problems not listed", path.display()));
    }
}

/// Applies one MTL statement to the material being read.
fn apply_statement(p: &mut Pending, keyword: &str, rest: &str, folder: &Path) -> Result<(), String> {
    let m = &mut p.material;
    match keyword {
        "Ka" => m.ambient = parse_color(keyword, rest)?,
        "Kd" => m.diffuse = parse_color(keyword, rest)?,
        "Ks" => m.specular = parse_color(keyword, rest)?,
        "Ns" => m.shininess = parse_number(keyword, rest)?,
        // `d -halo 0.5`: the factor is the last word.
        "d" => p.dissolve = Some(parse_number(keyword, rest.split_whitespace().last().unwrap_or(""))?),
        "Tr" => p.transparency = Some(parse_number(keyword, rest)?),
        "map_Kd" => {
            let (texture, clamp) = resolve_texture(folder, keyword, rest)?;
            m.diffuse_texture = Some(texture);
            m.wrap = [if clamp { TextureWrap::Clamp } else { TextureWrap::Repeat }; 2];
        }
        "map_d" => m.opacity_texture = Some(resolve_texture(folder, keyword, rest)?.0),
        "bump" | "map_Bump" | "map_bump" => m.bump_texture = Some(resolve_texture(folder, keyword, rest)?.0),
        _ => {}
    }
    Ok(())
}

/// The first number after a keyword; later words are ignored, so the
/// malformed `Tr 0  illum 2` reads as Tr 0.
fn parse_number(keyword: &str, rest: &str) -> Result<f32, String> {
    let word = rest.split_whitespace().next().unwrap_or("");
    match word.parse::<f32>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(format!("{keyword}: bad number {:?}, ignored", crate::error::one_line(word))),
    }
}

/// `r g b`, or one value for all three; `xyz` values are read as r g b.
fn parse_color(keyword: &str, rest: &str) -> Result<Vec3, String> {
    let mut words = rest.split_whitespace().peekable();
    match words.peek() {
        Some(&"spectral") => return Err(format!("{keyword}: spectral colours are not supported, ignored")),
        Some(&"xyz") => {
            words.next();
        }
        _ => {}
    }
    let values: Option<Vec<f32>> = words.take(3).map(|w| w.parse().ok()).collect();
    match *values.as_deref().unwrap_or_default() {
        [r, g, b] if [r, g, b].iter().all(|c| c.is_finite()) => Ok(Vec3::new(r, g, b)),
        [v] if v.is_finite() => Ok(Vec3::splat(v)),
        _ => Err(format!("{keyword}: bad colour {:?}, ignored", crate::error::one_line(rest))),
    }
}

/// The texture file of a `map_Kd`-like statement (options such as `-s 1 1 1`
/// skipped), resolved against the .mtl's folder (it must exist), and whether
/// the statement says `-clamp on`.
fn resolve_texture(folder: &Path, keyword: &str, rest: &str) -> Result<(TextureSource, bool), String> {
    let (name, clamp) = strip_map_options(rest);
    if name.is_empty() {
        return Err(format!("{keyword}: no file name, ignored"));
    }
    let file = folder.join(portable(name));
    if file.is_file() {
        Ok((TextureSource::File(file), clamp))
    } else {
        Err(format!("{keyword}: texture {} not found, ignored", file.display()))
    }
}

/// What is left of a texture statement after its `-option value...` words,
/// and whether one of them is `-clamp on`.
fn strip_map_options(mut rest: &str) -> (&str, bool) {
    // Options and how many values they take at most (numbers for -o -s -t).
    const OPTIONS: [(&str, usize); 13] = [
        ("-blendu", 1),
        ("-blendv", 1),
        ("-bm", 1),
        ("-boost", 1),
        ("-cc", 1),
        ("-clamp", 1),
        ("-imfchan", 1),
        ("-mm", 2),
        ("-o", 3),
        ("-s", 3),
        ("-t", 3),
        ("-texres", 1),
        ("-type", 1),
    ];
    let mut clamp = false;
    loop {
        rest = rest.trim_start();
        let word = rest.split_whitespace().next().unwrap_or("");
        let Some(&(option, max_values)) = OPTIONS.iter().find(|(o, _)| *o == word) else {
            return (rest.trim(), clamp);
        };
        rest = &rest[word.len()..];
        for taken in 0..max_values {
            let trimmed = rest.trim_start();
            let value = trimmed.split_whitespace().next().unwrap_or("");
            let numeric = value.parse::<f32>().is_ok();
            // The first value is always taken (it may be "on"); the rest only if numeric.
            if value.is_empty() || (taken > 0 && !numeric) {
                break;
            }
            if option == "-clamp" {
                clamp = value.eq_ignore_ascii_case("on");
            }
            rest = &trimmed[value.len()..];
        }
    }
}
