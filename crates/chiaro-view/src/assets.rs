//! The page, embedded in the binary: the only files the server serves.

/// Name (after `/TOKEN/`), content and content type of each asset.
const ASSETS: [(&str, &[u8], &str); 6] = [
    ("", include_bytes!("../page/index.html"), "text/html; charset=utf-8"),
    ("style.css", include_bytes!("../page/style.css"), "text/css; charset=utf-8"),
    ("app.js", include_bytes!("../page/app.js"), "text/javascript; charset=utf-8"),
    ("protocol.js", include_bytes!("../page/protocol.js"), "text/javascript; charset=utf-8"),
    ("input.js", include_bytes!("../page/input.js"), "text/javascript; charset=utf-8"),
    ("panels.js", include_bytes!("../page/panels.js"), "text/javascript; charset=utf-8"),
];

/// The asset called `name` and its content type.
pub fn find(name: &str) -> Option<(&'static [u8], &'static str)> {
    let name = if name == "index.html" { "" } else { name };
    ASSETS.iter().find(|(n, _, _)| *n == name).map(|(_, body, kind)| (*body, *kind))
}
