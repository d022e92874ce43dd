//! `chiaro view` in a real browser: runs the viewer's browser tests
//! (crates/chiaro-view/browser-tests/run.sh: headless Chromium through
//! playwright-core, installed when missing) against this build of `chiaro`.
//! CHIARO_SKIP_BROWSER_TESTS=1 leaves them out.

use std::path::Path;
use std::process::Command;

#[test]
fn the_viewer_passes_its_browser_tests() {
    if std::env::var_os("CHIARO_SKIP_BROWSER_TESTS").is_some() {
        eprintln!("browser tests skipped: CHIARO_SKIP_BROWSER_TESTS is set");
        return;
    }
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../chiaro-view/browser-tests/run.sh");
    let status =
        Command::new("bash").arg(&script).env("CHIARO", env!("CARGO_BIN_EXE_chiaro")).status().expect("bash runs the browser tests");
    assert!(status.success(), "the browser tests failed (screenshots in crates/chiaro-view/browser-tests/artefacts/)");
}
