//! The one error type of the library: every failure is one line that says what
//! went wrong, where (file, key, line) and why.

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
        Error::Scene { where_: where_.into(), why: why.into() }
    }

    /// A problem with the file at `path`.
    pub fn file(path: &Path, why: impl std::fmt::Display) -> Self {
        Error::File { path: path.display().to_string(), why: why.to_string(), source: None }
    }

    /// The operating system's error `source` with the file at `path`, while
    /// doing `what` ("cannot read file", "cannot write").
    pub fn io(path: &Path, what: &str, source: std::io::Error) -> Self {
        Error::File { path: path.display().to_string(), why: format!("{what}: {source}"), source: Some(source) }
    }

    /// A precondition or resource limit that the request breaks.
    pub fn invalid(why: impl Into<String>) -> Self {
        Error::Invalid(why.into())
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Makes a message from a parser one line: newlines and tabs become spaces and
/// very long text (such as quoted binary data) is shortened.
pub(crate) fn one_line(text: &str) -> String {
    const MAX_CHARS: usize = 200;
    let flat: String = text.split_whitespace().collect::<Vec<_>>().join(" ");
    let printable: String = flat.chars().map(|c| if c.is_control() { '?' } else { c }).collect();
    if printable.chars().count() > MAX_CHARS {
        let cut: String = printable.chars().take(MAX_CHARS).collect();
        format!("{cut}…")
    } else {
        printable
    }
}
