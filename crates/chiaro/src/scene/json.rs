//! JSON scene text becomes the same `tree::Node` document as TOML, with the
//! line of every value, so that errors point into JSON files as precisely as
//! into TOML ones. serde_json checks the syntax and decodes strings and
//! numbers; this file only walks the (then known to be valid) text to record
//! where each value starts.
//!
//! `null` means "not given": an object member whose value is null is left
//! out, so generated files may write `"near": null` for the default.

use super::limits::MAX_NESTING;
use super::tree::{At, Node, SyntaxError, Value};

/// Parses a JSON document; its top level must be an object.
pub(crate) fn parse_json(text: &str) -> Result<Node, SyntaxError> {
    if let Err(e) = serde_json::from_str::<serde::de::IgnoredAny>(text) {
        let line = u32::try_from(e.line()).ok().filter(|&l| l > 0);
        let message = format!("invalid JSON: {} at column {}", without_position(&e), e.column());
        return Err(SyntaxError { line, message });
    }
    let mut scanner = Scanner { text, pos: 0, line: 1, depth: 0 };
    match scanner.value()? {
        Some(root @ Node { value: Value::Table(_), .. }) => Ok(Node { at: At::Unknown, ..root }),
        _ => Err(SyntaxError { line: Some(1), message: "a JSON scene must be an object { ... }".into() }),
    }
}

/// serde_json's message without its " at line L column C" tail.
fn without_position(e: &serde_json::Error) -> String {
    let text = e.to_string();
    match text.rfind(" at line ") {
        Some(cut) => text[..cut].to_string(),
        None => text,
    }
}

/// A cursor over valid JSON text.
struct Scanner<'a> {
    text: &'a str,
    pos: usize,
    line: u32,
    /// Arrays and objects open around the cursor.
    depth: usize,
}

impl Scanner<'_> {
    fn peek(&self) -> u8 {
        self.text.as_bytes().get(self.pos).copied().unwrap_or(0)
    }

    fn skip_space(&mut self) {
        while let b' ' | b'\t' | b'\r' | b'\n' = self.peek() {
            if self.peek() == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
    }

    fn error(&self, message: String) -> SyntaxError {
        SyntaxError { line: Some(self.line), message }
    }

    /// The next value; None for `null`.
    fn value(&mut self) -> Result<Option<Node>, SyntaxError> {
        self.skip_space();
        let at = At::Line(self.line);
        if matches!(self.peek(), b'{' | b'[') && self.depth >= MAX_NESTING {
            return Err(self.error(format!("arrays and objects are nested deeper than {MAX_NESTING} levels")));
        }
        self.depth += 1;
        let value = match self.peek() {
            b'{' => self.object(),
            b'[' => self.array(),
            b'"' => self.string().map(Value::Str),
            b't' => Ok(self.word("true", Value::Bool(true))),
            b'f' => Ok(self.word("false", Value::Bool(false))),
            b'n' => {
                self.pos += "null".len();
                self.depth -= 1;
                return Ok(None);
            }
            _ => self.number(),
        };
        self.depth -= 1;
        Ok(Some(Node::new(value?, at)))
    }

    fn word(&mut self, word: &str, value: Value) -> Value {
        self.pos += word.len();
        value
    }

    fn object(&mut self) -> Result<Value, SyntaxError> {
        let mut entries: Vec<(String, Node)> = Vec::new();
        self.pos += 1; // {
        loop {
            self.skip_space();
            match self.peek() {
                b'}' => break,
                b',' => self.pos += 1,
                _ => {
                    let key = self.string()?;
                    if entries.iter().any(|(k, _)| *k == key) {
                        return Err(self.error(format!("duplicate key `{key}`")));
                    }
                    self.skip_space();
                    self.pos += 1; // :
                    if let Some(node) = self.value()? {
                        entries.push((key, node));
                    }
                }
            }
        }
        self.pos += 1; // }
        Ok(Value::Table(entries))
    }

    fn array(&mut self) -> Result<Value, SyntaxError> {
        let mut items = Vec::new();
        self.pos += 1; // [
        loop {
            self.skip_space();
            match self.peek() {
                b']' => break,
                b',' => self.pos += 1,
                _ => match self.value()? {
                    Some(node) => items.push(node),
                    None => return Err(self.error("null is not allowed inside an array".into())),
                },
            }
        }
        self.pos += 1; // ]
        Ok(Value::Array(items))
    }

    /// A string literal starting at the cursor, decoded by serde_json.
    fn string(&mut self) -> Result<String, SyntaxError> {
        let start = self.pos;
        let bytes = self.text.as_bytes();
        let mut i = start + 1;
        while i < bytes.len() && bytes[i] != b'"' {
            i += if bytes[i] == b'\\' { 2 } else { 1 };
        }
        self.pos = i + 1;
        let literal = self.text.get(start..self.pos).unwrap_or_default();
        serde_json::from_str(literal).map_err(|e| self.error(format!("invalid JSON string: {e}")))
    }

    fn number(&mut self) -> Result<Value, SyntaxError> {
        let start = self.pos;
        while let b'0'..=b'9' | b'-' | b'+' | b'.' | b'e' | b'E' = self.peek() {
            self.pos += 1;
        }
        let literal = &self.text[start..self.pos];
        if let Ok(i) = literal.parse::<i64>() {
            return Ok(Value::Int(i));
        }
        literal.parse::<f64>().map(Value::Float).map_err(|_| self.error(format!("invalid JSON number `{literal}`")))
    }
}
