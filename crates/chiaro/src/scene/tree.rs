//! The untyped scene document: TOML text (or JSON, see `json`) becomes a tree
//! of `Node`s, each remembering where it came from (a line of the file or an
//! override), so that every later error can say where. `overrides` edits this
//! tree; `read` and the section readers turn it into the typed `Scene`.

use crate::error::{echo, one_line, show_number};
use std::ops::Range;

/// Where a value came from, for error messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum At {
    /// A 1-based line of the scene text.
    Line(u32),
    /// The override with this index in the list given to the parser.
    Override(usize),
    /// Nowhere in particular (the document root, an implicit table).
    Unknown,
}

/// One value of the document and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Node {
    pub value: Value,
    pub at: At,
}

/// The values a scene document can hold (TOML's, which include JSON's).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Value {
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(String),
    /// A TOML date or time: never a valid scene value, kept to say so.
    Date,
    Array(Vec<Node>),
    /// Keys in document order.
    Table(Vec<(String, Node)>),
}

impl Value {
    /// "a string", "an array" ...: what a type error says was found.
    pub fn describe(&self) -> String {
        match self {
            Value::Bool(b) => format!("the boolean {b}"),
            Value::Int(i) => format!("the integer {i}"),
            Value::Float(f) => format!("the number {}", show_number(*f)),
            Value::Str(s) => format!("the string \"{}\"", echo(s)),
            Value::Date => "a date".to_string(),
            Value::Array(items) => format!("an array of {} items", items.len()),
            Value::Table(_) => "a table".to_string(),
        }
    }
}

impl Node {
    pub fn new(value: Value, at: At) -> Node {
        Node { value, at }
    }

    /// Marks this node and everything below it as coming from `at`.
    pub fn set_origin(&mut self, at: At) {
        self.at = at;
        match &mut self.value {
            Value::Array(items) => items.iter_mut().for_each(|n| n.set_origin(at)),
            Value::Table(entries) => entries.iter_mut().for_each(|(_, n)| n.set_origin(at)),
            _ => {}
        }
    }
}

/// A syntax error: its 1-based line when known, and a one-line message.
#[derive(Clone, Debug)]
pub(crate) struct SyntaxError {
    pub line: Option<u32>,
    pub message: String,
}

/// Parses a whole TOML document into a table node.
pub(crate) fn parse_toml(text: &str) -> Result<Node, SyntaxError> {
    let doc = toml_edit::ImDocument::parse(text).map_err(|e| toml_syntax_error(text, &e))?;
    let lines = LineIndex::new(text);
    Ok(Node::new(table_value(doc.as_table(), &lines), At::Unknown))
}

/// Parses one TOML value (the right-hand side of an override).
pub(crate) fn parse_toml_value(text: &str) -> Result<Node, String> {
    let value: toml_edit::Value = text.parse().map_err(|e: toml_edit::TomlError| one_line(e.message()))?;
    Ok(convert_value(&value, &LineIndex::new(""), At::Unknown))
}

fn toml_syntax_error(text: &str, error: &toml_edit::TomlError) -> SyntaxError {
    let line = error.span().map(|span| LineIndex::new(text).line_of(span.start));
    SyntaxError { line, message: format!("invalid TOML: {}", one_line(error.message())) }
}

fn table_value(table: &toml_edit::Table, lines: &LineIndex) -> Value {
    let mut entries = Vec::new();
    for (key, item) in table.iter() {
        let key_at = lines.at(table.key(key).and_then(|k| k.span()));
        if let Some(node) = convert_item(item, lines, key_at) {
            entries.push((key.to_string(), node));
        }
    }
    Value::Table(entries)
}

/// `key_at` is where the key naming this item stands (the best place to point at).
fn convert_item(item: &toml_edit::Item, lines: &LineIndex, key_at: At) -> Option<Node> {
    match item {
        toml_edit::Item::None => None,
        toml_edit::Item::Value(value) => Some(convert_value(value, lines, key_at)),
        toml_edit::Item::Table(table) => {
            let at = first_known(lines.at(table.span()), key_at);
            Some(Node::new(table_value(table, lines), at))
        }
        toml_edit::Item::ArrayOfTables(array) => {
            let items = array.iter().map(|table| Node::new(table_value(table, lines), lines.at(table.span()))).collect();
            Some(Node::new(Value::Array(items), key_at))
        }
    }
}

fn convert_value(value: &toml_edit::Value, lines: &LineIndex, key_at: At) -> Node {
    use toml_edit::Value as T;
    let at = first_known(key_at, lines.at(value.span()));
    let converted = match value {
        T::String(s) => Value::Str(s.value().clone()),
        T::Integer(i) => Value::Int(*i.value()),
        T::Float(f) => Value::Float(*f.value()),
        T::Boolean(b) => Value::Bool(*b.value()),
        T::Datetime(_) => Value::Date,
        T::Array(array) => Value::Array(array.iter().map(|v| convert_value(v, lines, At::Unknown)).collect()),
        T::InlineTable(table) => {
            let entries = table.iter().map(|(key, v)| {
                let key_at = lines.at(table.key(key).and_then(|k| k.span()));
                (key.to_string(), convert_value(v, lines, key_at))
            });
            Value::Table(entries.collect())
        }
    };
    Node::new(converted, at)
}

fn first_known(a: At, b: At) -> At {
    if a == At::Unknown {
        b
    } else {
        a
    }
}

/// Byte offsets → 1-based line numbers.
pub(crate) struct LineIndex {
    /// Byte offset of the first character of every line after the first.
    line_starts: Vec<usize>,
}

impl LineIndex {
    pub fn new(text: &str) -> LineIndex {
        let line_starts = text.match_indices('\n').map(|(i, _)| i + 1).collect();
        LineIndex { line_starts }
    }

    pub fn line_of(&self, offset: usize) -> u32 {
        let line = self.line_starts.partition_point(|&start| start <= offset) + 1;
        u32::try_from(line).unwrap_or(u32::MAX)
    }

    fn at(&self, span: Option<Range<usize>>) -> At {
        span.map_or(At::Unknown, |span| At::Line(self.line_of(span.start)))
    }
}
