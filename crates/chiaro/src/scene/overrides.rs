//! Overrides: `PATH=VALUE` strings (the CLI's `--set`, sweeps) edit the
//! document tree before it is read, exactly as if the file had said so.
//!
//! PATH is a dotted path into the document; a number selects a list item,
//! counting from 0 (`lights.1.intensity`). VALUE is a TOML value (number,
//! bool, string, array, inline table); a bare word that is not TOML, such as
//! `flat` or `models/part.stl`, is taken as a string. Missing tables on the way
//! are created; a list index past the end is an error. Every node an override
//! writes is marked `At::Override`, so later errors name the override.

use super::tree::{self, At, Node, Value};
use crate::error::echo;

/// Applies override number `index`, `text` = `PATH=VALUE`, to `root`.
/// The error is the reason only; the caller adds which override it was.
pub(crate) fn apply_override(root: &mut Node, text: &str, index: usize) -> Result<(), String> {
    let (path, value) = text.split_once('=').ok_or_else(|| "expected PATH=VALUE, e.g. camera.fov=30".to_string())?;
    let keys: Vec<&str> = path.trim().split('.').map(str::trim).collect();
    if keys.iter().any(|k| k.is_empty()) {
        return Err(format!("`{}` is not a dotted path like camera.fov", echo(path.trim())));
    }
    let mut value = parse_value(value.trim())?;
    value.set_origin(At::Override(index));
    let (last, parents) = keys.split_last().expect("split yields at least one key");
    let mut node = root;
    for (depth, key) in parents.iter().enumerate() {
        let next_is_index = keys[depth + 1].parse::<usize>().is_ok();
        node = child_mut(node, &keys[..=depth], key, next_is_index, index)?;
    }
    set_child(node, &keys, last, value)
}

/// VALUE as TOML, or as a string when it is a bare word.
fn parse_value(text: &str) -> Result<Node, String> {
    if text.is_empty() {
        return Err("missing value after `=`".to_string());
    }
    match tree::parse_toml_value(text) {
        Ok(node) => Ok(node),
        Err(_) if is_bare_word(text) => Ok(Node::new(Value::Str(text.to_string()), At::Unknown)),
        Err(why) => Err(format!("`{}` is not a valid value ({why}); write strings in quotes", echo(text))),
    }
}

/// A word the user clearly meant as a string: no TOML punctuation or spaces.
fn is_bare_word(text: &str) -> bool {
    text.chars().all(|c| c.is_alphanumeric() || "_-./+".contains(c))
}

/// The child `key` of `node`, created as an empty table when missing.
fn child_mut<'a>(node: &'a mut Node, path: &[&str], key: &str, next_is_index: bool, index: usize) -> Result<&'a mut Node, String> {
    let shown = path.join(".");
    match &mut node.value {
        Value::Table(entries) => {
            let position = match entries.iter().position(|(k, _)| k == key) {
                Some(position) => position,
                None if next_is_index => {
                    return Err(format!("there is no list `{shown}` to take an item from"));
                }
                None => {
                    let table = Node::new(Value::Table(Vec::new()), At::Override(index));
                    entries.push((key.to_string(), table));
                    entries.len() - 1
                }
            };
            Ok(&mut entries[position].1)
        }
        Value::Array(items) => {
            let i = list_index(key, items.len(), &shown)?;
            Ok(&mut items[i])
        }
        other => Err(format!("cannot go into `{}`: it is {}", parent_of(&shown), other.describe())),
    }
}

/// Sets `key` of `node` to `value` (replacing what was there).
fn set_child(node: &mut Node, keys: &[&str], key: &str, value: Node) -> Result<(), String> {
    let shown = keys.join(".");
    match &mut node.value {
        Value::Table(entries) => {
            match entries.iter_mut().find(|(k, _)| k == key) {
                Some((_, old)) => *old = value,
                None => entries.push((key.to_string(), value)),
            }
            Ok(())
        }
        Value::Array(items) => {
            let i = list_index(key, items.len(), &shown)?;
            items[i] = value;
            Ok(())
        }
        other => Err(format!("cannot go into `{}`: it is {}", parent_of(&shown), other.describe())),
    }
}

fn list_index(key: &str, len: usize, shown: &str) -> Result<usize, String> {
    let list = parent_of(shown);
    let i: usize = key.parse().map_err(|_| format!("`{list}` is a list: `{key}` must be an item number from 0"))?;
    if i >= len {
        let items = if len == 1 { "item" } else { "items" };
        return Err(format!("`{list}` has {len} {items}, so there is no item {i}"));
    }
    Ok(i)
}

/// `a.b.c` → `a.b`.
fn parent_of(path: &str) -> &str {
    path.rsplit_once('.').map_or(path, |(parent, _)| parent)
}
