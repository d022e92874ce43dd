//! The one error type of the library: every failure is one line that says what
//! went wrong, where (file, key, line) and why; and the one way a message
//! shows what it echoes of the input (`echo`, `one_line`, `show_number`).
//! Every error is made through the constructors below, which escape control
//! characters and shorten what is too long (`printable`), so no message can
//! break the line, print terminal codes or run to kilobytes, whatever path
//! a piece of the input took into it.

use std::path::Path;

/// A failure the user can act on, printed as one line. More kinds may come:
/// match the ones you handle and keep a `_` arm.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A scene file or override that does not describe a valid scene.
    #[error("scene {where_}: {why}")]
    Scene { where_: String, why: String },
    /// A file that cannot be read or written (a scene, model, patch file,
    /// texture or output); `source` is the operating system's error, where
    /// one caused it.
    #[error("{path}: {why}")]
    File {
        path: String,
        why: String,
        #[source]
        source: Option<std::io::Error>,
    },
    /// A request that breaks a resource limit or a precondition.
    #[error("{0}")]
    Invalid(String),
    /// The frame was stopped early through its `CancelToken`.
    #[error("rendering was cancelled")]
    Cancelled,
}

impl Error {
    /// A problem with a scene, at `where_` (a file, a key, a line).
    pub fn scene(where_: impl Into<String>, why: impl Into<String>) -> Self {
        Error::Scene { where_: printable(&where_.into()), why: printable(&why.into()) }
    }

    /// A problem with the file at `path`.
    pub fn file(path: &Path, why: impl std::fmt::Display) -> Self {
        Error::File { path: printable(&path.display().to_string()), why: printable(&why.to_string()), source: None }
    }

    /// The operating system's error `source` with the file at `path`, while
    /// doing `what` ("cannot read file", "cannot write").
    pub fn io(path: &Path, what: &str, source: std::io::Error) -> Self {
        Error::File { path: printable(&path.display().to_string()), why: printable(&format!("{what}: {source}")), source: Some(source) }
    }

    /// A precondition or resource limit that the request breaks.
    pub fn invalid(why: impl Into<String>) -> Self {
        Error::Invalid(printable(&why.into()))
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

/// The most characters of an input's text that a message echoes.
const MAX_ECHO_CHARS: usize = 120;
/// The most characters of another library's message that an error carries.
const MAX_MESSAGE_CHARS: usize = 300;

/// The longest run of characters without a space a message keeps whole
/// (a long path still fits); longer ones keep their two ends.
const MAX_WORD_CHARS: usize = 240;
/// The most characters of a whole message part (a `where`, a `why`).
const MAX_PART_CHARS: usize = 1000;

/// `text` with every control character escaped (`\n`, `\u{1b}`), so a
/// message stays one line and prints no terminal codes; each word longer
/// than `MAX_WORD_CHARS` cut to its start, `…` and its end (a key path
/// keeps its last key), and the whole to `MAX_PART_CHARS`.
fn printable(text: &str) -> String {
    let escaped: String = text.chars().map(|c| if c.is_control() { c.escape_default().to_string() } else { c.to_string() }).collect();
    let words: Vec<String> = escaped.split(' ').map(|w| middle_cut(w, MAX_WORD_CHARS)).collect();
    shortened(words.join(" "), MAX_PART_CHARS)
}

/// `word` when it has at most `max` characters, else its first two thirds
/// of `max`, `…` and its last third.
fn middle_cut(word: &str, max: usize) -> String {
    let n = word.chars().count();
    if n <= max {
        return word.to_string();
    }
    let head: String = word.chars().take(max * 2 / 3).collect();
    let tail: String = word.chars().skip(n - max / 3).collect();
    format!("{head}…{tail}")
}

/// At most `max` characters of `text`, marked `…` where cut.
fn shortened(text: String, max: usize) -> String {
    match text.char_indices().nth(max) {
        Some((cut, _)) => format!("{}…", &text[..cut]),
        None => text,
    }
}

/// The one way a piece of the input (a key, a value, an override, a file
/// name inside a model) is shown in a message: control characters escaped,
/// at most `MAX_ECHO_CHARS` characters.
pub(crate) fn echo(text: &str) -> String {
    shortened(printable(text), MAX_ECHO_CHARS)
}

/// A message of another library (a parser's, a decoder's) as one line: its
/// lines joined by "; ", control characters escaped, shortened.
pub(crate) fn one_line(message: &str) -> String {
    let lines: Vec<&str> = message.lines().map(str::trim).filter(|l| !l.is_empty()).collect();
    shortened(printable(&lines.join("; ")), MAX_MESSAGE_CHARS)
}

/// A number from the input as a message shows it: as written when it is of
/// ordinary size, else in exponent form (`1e-300`, not 300 digits).
pub(crate) fn show_number<T: Copy + Into<f64> + std::fmt::Display + std::fmt::LowerExp>(x: T) -> String {
    let magnitude = x.into().abs();
    if magnitude == 0.0 || (1e-4..1e15).contains(&magnitude) || !magnitude.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn echoes_are_one_short_line_without_terminal_codes() {
        assert_eq!(echo("fov=1\n2\t\u{1b}[31m"), "fov=1\\n2\\t\\u{1b}[31m");
        let long = echo(&"é".repeat(5000));
        assert_eq!(long.chars().count(), MAX_ECHO_CHARS + 1);
        assert!(long.ends_with('…'));
        assert_eq!(one_line("a\n  b\n\nc\u{7}"), "a; b; c\\u{7}");
        assert_eq!(show_number(1e-300), "1e-300");
        assert_eq!(show_number(-2.5e300), "-2.5e300");
        assert_eq!(show_number(1e-38f32), "1e-38");
        assert_eq!(show_number(0.25), "0.25");
        assert_eq!(show_number(180.0f32), "180");
        assert_eq!(show_number(f64::NAN), "NaN");
    }

    #[test]
    fn every_error_is_one_printable_line() {
        let errors = [
            Error::scene("a\nb", "c\u{1b}d"),
            Error::file(Path::new("x\ny.obj"), "bad\rline"),
            Error::invalid("one\ntwo"),
            Error::io(Path::new("p\n"), "cannot read", std::io::Error::other("os\nerror")),
        ];
        for e in errors {
            let text = e.to_string();
            assert!(!text.chars().any(char::is_control), "{text:?}");
        }
    }

    #[test]
    fn long_words_keep_their_ends_and_long_messages_are_cut() {
        let key = format!("materials.{}.ks", "m".repeat(5000));
        let text = Error::scene(format!("`{key}`"), "unknown material").to_string();
        assert!(text.chars().count() < 300 && text.contains("mmm…mmm") && text.contains(".ks`"), "{text}");
        let many = "word ".repeat(1000);
        let text = Error::invalid(many).to_string();
        assert_eq!(text.chars().count(), MAX_PART_CHARS + 1);
        let path = format!("/{}/part.stl", "folder/".repeat(30));
        assert!(Error::file(Path::new(&path), "missing").to_string().contains(&path), "a 220-character path is kept whole");
    }
}
