//! Typed reading of the document tree: a `Section` is one table of the scene
//! (`[camera]`, `lights.1`, `objects.0` ...) from which the section readers
//! take numbers, vectors, words and flags with their defaults; the checks of
//! `validate` then run on what was read (`Section::check`). Every failure
//! becomes one `Error::scene` line: the file and line (or the override), the
//! dotted key, and why.

use super::checks::{not_finite, Checked, Whole};
use super::model::EdgeModes;
use super::names::EDGE_MODES;
use super::tree::{At, Node, SyntaxError, Value};
use crate::error::{echo, show_number};
use crate::{Error, Result};
use glam::{Vec2, Vec3};

/// What errors need to say where: the source's name and the overrides.
pub(crate) struct Ctx<'a> {
    /// A file name, "demo scene" ...
    pub origin: &'a str,
    pub overrides: &'a [String],
}

impl Ctx<'_> {
    /// An error at `at`: "scene FILE line N: why" or "scene FILE, --set P=V: why".
    pub fn error(&self, at: At, why: impl Into<String>) -> Error {
        let where_ = match at {
            At::Line(line) => format!("{} line {line}", self.origin),
            At::Override(i) => match self.overrides.get(i) {
                Some(text) => format!("{}, --set {}", self.origin, echo(text)),
                None => self.origin.to_string(),
            },
            At::Unknown => self.origin.to_string(),
        };
        Error::scene(where_, why)
    }

    pub fn syntax_error(&self, e: SyntaxError) -> Error {
        self.error(e.line.map_or(At::Unknown, At::Line), e.message)
    }
}

/// One table of the document, read key by key.
pub(crate) struct Section<'a> {
    pub ctx: &'a Ctx<'a>,
    /// Dotted path of the table: "camera", "objects.2", "materials.gold".
    pub path: String,
    /// Where the table starts (or was created).
    pub at: At,
    entries: &'a [(String, Node)],
}

impl<'a> Section<'a> {
    /// `node` as a table, or an error saying what it is instead.
    pub fn of(ctx: &'a Ctx<'a>, node: &'a Node, path: String) -> Result<Section<'a>> {
        match &node.value {
            Value::Table(entries) => Ok(Section { ctx, path, at: node.at, entries }),
            other => Err(ctx.error(node.at, format!("`{path}` must be a table, found {}", other.describe()))),
        }
    }

    /// A table that is absent: every key takes its default.
    pub fn empty(ctx: &'a Ctx<'a>, path: String) -> Section<'a> {
        Section { ctx, path, at: At::Unknown, entries: &[] }
    }

    /// The section `key` of this one, empty when absent.
    pub fn section(&self, key: &str) -> Result<Section<'a>> {
        match self.node(key) {
            Some(node) => Section::of(self.ctx, node, self.key_path(key)),
            None => Ok(Section::empty(self.ctx, self.key_path(key))),
        }
    }

    /// The items of the list `key` (`[[lights]]`), each a table; none when absent.
    pub fn list(&self, key: &str) -> Result<Vec<Section<'a>>> {
        let Some(node) = self.node(key) else {
            return Ok(Vec::new());
        };
        let path = self.key_path(key);
        let Value::Array(items) = &node.value else {
            return Err(type_error(self.ctx, node, &path, &format!("a list of tables [[{key}]]")));
        };
        let item_path = |i: usize| format!("{path}.{i}");
        items.iter().enumerate().map(|(i, item)| Section::of(self.ctx, item, item_path(i))).collect()
    }

    /// "[camera]" for a table, "objects.2" for a list item, "the scene (top level)".
    pub fn label(&self) -> String {
        if self.path.is_empty() {
            "the scene (top level)".to_string()
        } else if self.path.split('.').any(|k| k.parse::<usize>().is_ok()) {
            self.path.clone()
        } else {
            format!("[{}]", self.path)
        }
    }

    pub fn key_path(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    pub fn entries(&self) -> &'a [(String, Node)] {
        self.entries
    }

    pub fn node(&self, key: &str) -> Option<&'a Node> {
        self.entries.iter().find(|(k, _)| k == key).map(|(_, n)| n)
    }

    /// Where `key` is, or where the table is when the key is absent.
    pub fn at_of(&self, key: &str) -> At {
        self.node(key).map_or(self.first_line(), |n| n.at)
    }

    /// The table's own place, or that of its first key when it has none.
    pub fn first_line(&self) -> At {
        match self.at {
            At::Unknown => self.entries.first().map_or(At::Unknown, |(_, n)| n.at),
            at => at,
        }
    }

    pub fn error(&self, at: At, why: impl Into<String>) -> Error {
        self.ctx.error(at, why)
    }

    /// Every key must be one of `allowed`.
    pub fn check_keys(&self, allowed: &[&str]) -> Result<()> {
        self.check_keys_for(allowed, allowed, "")
    }

    /// Every key must be one of `allowed`; a key of `known` that is not allowed
    /// here "does not apply to `kind`" (e.g. `tube` on a sphere).
    pub fn check_keys_for(&self, allowed: &[&str], known: &[&str], kind: &str) -> Result<()> {
        for (key, node) in self.entries {
            if allowed.contains(&key.as_str()) {
                continue;
            }
            let why = if known.contains(&key.as_str()) {
                format!("key `{}` does not apply to {kind} in {}; it takes: {}", echo(key), self.label(), allowed.join(", "))
            } else {
                format!("unknown key `{}` in {}, expected one of: {}", echo(key), self.label(), allowed.join(", "))
            };
            return Err(self.error(node.at, why));
        }
        Ok(())
    }

    /// The node at `key`, which must be present.
    pub fn required(&self, key: &str, why: &str) -> Result<&'a Node> {
        self.node(key).ok_or_else(|| self.error(self.first_line(), format!("missing key `{key}` in {}: {why}", self.label())))
    }

    pub fn number(&self, key: &str, default: f32) -> Result<f32> {
        Ok(self.opt_number(key)?.unwrap_or(default))
    }

    pub fn opt_number(&self, key: &str) -> Result<Option<f32>> {
        let Some(node) = self.node(key) else {
            return Ok(None);
        };
        number_in(self.ctx, node, &self.key_path(key)).map(Some)
    }

    /// A whole number; `rule` (also checked by `validate`) reports one that
    /// does not fit a u32.
    pub fn integer(&self, key: &str, default: u32, rule: Whole) -> Result<u32> {
        let Some(node) = self.node(key) else {
            return Ok(default);
        };
        let key = self.key_path(key);
        let value = whole_number(self.ctx, node, &key)?;
        rule.check(&key, value).map_err(|p| self.error(node.at, p.why))?;
        Ok(u32::try_from(value).expect("the rule admits only u32 values"))
    }

    /// `key = [n, ...]`: an array of whole numbers, each with its key path
    /// (`key.i`) and where it stands; None when the key is absent. `array`
    /// and `item` name them in the type errors ("an array of object indices
    /// [0, 2, ...]", "an object index (a whole number)").
    pub fn whole_numbers(&self, key: &str, array: &str, item: &str) -> Result<Option<Vec<(i64, String, At)>>> {
        let Some(node) = self.node(key) else {
            return Ok(None);
        };
        let path = self.key_path(key);
        let Value::Array(items) = &node.value else {
            return Err(type_error(self.ctx, node, &path, array));
        };
        let number = |(i, n): (usize, &Node)| {
            let item_path = format!("{path}.{i}");
            match n.value {
                Value::Int(v) => Ok((v, item_path, if n.at == At::Unknown { node.at } else { n.at })),
                _ => Err(type_error(self.ctx, n, &item_path, item)),
            }
        };
        items.iter().enumerate().map(number).collect::<Result<_>>().map(Some)
    }

    /// The string at `key`, which must be present.
    pub fn required_string(&self, key: &str, why: &str) -> Result<&'a str> {
        match self.required(key, why)? {
            Node { value: Value::Str(s), .. } => Ok(s),
            node => Err(type_error(self.ctx, node, &self.key_path(key), "a string")),
        }
    }

    pub fn boolean(&self, key: &str, default: bool) -> Result<bool> {
        match self.node(key) {
            None => Ok(default),
            Some(Node { value: Value::Bool(b), .. }) => Ok(*b),
            Some(node) => Err(type_error(self.ctx, node, &self.key_path(key), "true or false")),
        }
    }

    pub fn opt_string(&self, key: &str) -> Result<Option<&'a str>> {
        match self.node(key) {
            None => Ok(None),
            Some(Node { value: Value::Str(s), .. }) => Ok(Some(s)),
            Some(node) => Err(type_error(self.ctx, node, &self.key_path(key), "a string")),
        }
    }

    pub fn vec3(&self, key: &str, default: Vec3) -> Result<Vec3> {
        match self.node(key) {
            None => Ok(default),
            Some(node) => vector::<3>(self.ctx, node, &self.key_path(key)).map(Vec3::from),
        }
    }

    pub fn vec2(&self, key: &str, default: Vec2) -> Result<Vec2> {
        match self.node(key) {
            None => Ok(default),
            Some(node) => vector::<2>(self.ctx, node, &self.key_path(key)).map(Vec2::from),
        }
    }

    /// A check of `validate` on what this section gave, its problem placed at
    /// the line of the key it names.
    pub fn check(&self, checked: Checked) -> Result<()> {
        checked.map_err(|p| self.error(self.at_key(&p.key), p.why))
    }

    /// Where the dotted `key_path` (`objects.2.size.1`) is, as far down as the
    /// document has it; the table's place when it has none of it.
    pub fn at_key(&self, key_path: &str) -> At {
        let rest = match self.path.as_str() {
            "" => Some(key_path),
            path => key_path.strip_prefix(path).and_then(|r| r.strip_prefix('.')),
        };
        let mut parts = rest.unwrap_or_default().split('.');
        let Some(mut node) = parts.next().and_then(|first| self.node(first)) else {
            return self.first_line();
        };
        let mut at = if node.at == At::Unknown { self.first_line() } else { node.at };
        for part in parts {
            let child = match &node.value {
                Value::Array(items) => part.parse::<usize>().ok().and_then(|i| items.get(i)),
                Value::Table(entries) => entries.iter().find(|(k, _)| k == part).map(|(_, n)| n),
                _ => None,
            };
            let Some(child) = child else { break };
            node = child;
            if node.at != At::Unknown {
                at = node.at;
            }
        }
        at
    }

    /// A word from `options`, or `default` when absent.
    pub fn choice<T: Copy>(&self, key: &str, options: &[(&str, T)], default: T) -> Result<T> {
        Ok(self.opt_choice(key, options)?.unwrap_or(default))
    }

    pub fn opt_choice<T: Copy>(&self, key: &str, options: &[(&str, T)]) -> Result<Option<T>> {
        let Some(node) = self.node(key) else {
            return Ok(None);
        };
        choice_of(self.ctx, node, &self.key_path(key), options).map(Some)
    }
}

/// The word at `node`, which must be one of `options`.
pub(crate) fn choice_of<T: Copy>(ctx: &Ctx, node: &Node, key: &str, options: &[(&str, T)]) -> Result<T> {
    let names: Vec<&str> = options.iter().map(|(name, _)| *name).collect();
    let Value::Str(word) = &node.value else {
        return Err(type_error(ctx, node, key, &format!("one of {}", names.join(", "))));
    };
    match options.iter().find(|(name, _)| name == word) {
        Some((_, value)) => Ok(*value),
        None => Err(ctx.error(node.at, format!("`{key}`: unknown value `{word}`, expected one of: {}", names.join(", ")))),
    }
}

/// "`camera.fov`: expected a number, found the string "wide"".
pub(crate) fn type_error(ctx: &Ctx, node: &Node, key: &str, expected: &str) -> Error {
    ctx.error(node.at, format!("`{key}`: expected {expected}, found {}", node.value.describe()))
}

/// A finite number (integers accepted) that an f32 holds.
pub(crate) fn number_in(ctx: &Ctx, node: &Node, key: &str) -> Result<f32> {
    let x = match node.value {
        Value::Int(i) => i as f64,
        Value::Float(f) => f,
        _ => return Err(type_error(ctx, node, key, "a number")),
    };
    if !x.is_finite() {
        return Err(ctx.error(node.at, not_finite(key, x).why));
    }
    let x32 = x as f32;
    if !x32.is_finite() {
        return Err(ctx.error(node.at, format!("`{key}` = {} is too large for a 32-bit float", show_number(x))));
    }
    Ok(x32)
}

/// An integer, or a float with no fraction (JSON writers often emit `800.0`).
fn whole_number(ctx: &Ctx, node: &Node, key: &str) -> Result<i64> {
    match node.value {
        Value::Int(i) => Ok(i),
        Value::Float(f) if f.is_finite() && f.fract() == 0.0 && f.abs() < 9.0e15 => Ok(f as i64),
        _ => Err(type_error(ctx, node, key, "a whole number")),
    }
}

/// An array of exactly N numbers.
pub(crate) fn vector<const N: usize>(ctx: &Ctx, node: &Node, key: &str) -> Result<[f32; N]> {
    let shape = if N == 2 { "[x, y]" } else { "[x, y, z]" };
    let expected = format!("an array of {N} numbers {shape}");
    let Value::Array(items) = &node.value else {
        return Err(type_error(ctx, node, key, &expected));
    };
    if items.len() != N {
        return Err(type_error(ctx, node, key, &expected));
    }
    let mut out = [0.0; N];
    for (i, item) in items.iter().enumerate() {
        let key = format!("{key}.{i}");
        out[i] = match item.at {
            // An item with no place of its own is reported at the array's.
            At::Unknown => number_in(ctx, &Node::new(item.value.clone(), node.at), &key)?,
            _ => number_in(ctx, item, &key)?,
        };
    }
    Ok(out)
}

/// `key` as one edge kind ("feature") or a list of them (["feature", "silhouette"]).
pub(crate) fn read_edge_modes(s: &Section, key: &str) -> Result<Option<EdgeModes>> {
    let Some(node) = s.node(key) else {
        return Ok(None);
    };
    let path = s.key_path(key);
    match &node.value {
        Value::Array(items) => {
            items.iter().try_fold(EdgeModes::NONE, |all, item| Ok(all.union(choice_of(s.ctx, item, &path, &EDGE_MODES)?))).map(Some)
        }
        _ => choice_of(s.ctx, node, &path, &EDGE_MODES).map(Some),
    }
}
