//! Why a command stops before it is done: an error (one line, exit status 1),
//! Ctrl-C or a termination signal (exit status 130), or standard output
//! closed by its reader (quietly, exit status 0). A first Ctrl-C (SIGINT,
//! or SIGTERM, SIGHUP) cancels the renderers: the frame being rendered stops
//! at its next tile, nothing more is written, and every temporary file is
//! removed as its owner is dropped. A second one ends the process at once.

use chiaro::CancelToken;
use std::sync::OnceLock;

/// How a command ended early.
#[derive(Debug)]
pub enum Stop {
    Failed(chiaro::Error),
    Interrupted,
    /// Standard output was closed (`chiaro info model.stl | head -1`).
    OutputClosed,
}

impl From<chiaro::Error> for Stop {
    fn from(e: chiaro::Error) -> Stop {
        match e {
            chiaro::Error::Cancelled => Stop::Interrupted,
            e => Stop::Failed(e),
        }
    }
}

/// The flag every renderer of this process reads (`Renderer::set_cancel_token`).
pub fn token() -> &'static CancelToken {
    static TOKEN: OnceLock<CancelToken> = OnceLock::new();
    TOKEN.get_or_init(CancelToken::new)
}

/// From now on the first Ctrl-C or termination signal cancels `token()`,
/// instead of killing the process mid-write; a second one exits (130).
pub fn catch_ctrl_c() {
    // Fails only when a handler is already set, which is then the same one.
    let _ = ctrlc::set_handler(|| {
        if token().is_cancelled() {
            std::process::exit(130);
        }
        token().cancel();
    });
}

/// `Err(Stop::Interrupted)` once Ctrl-C has been pressed.
pub fn check() -> Result<(), Stop> {
    if token().is_cancelled() {
        Err(Stop::Interrupted)
    } else {
        Ok(())
    }
}

/// Writes `text` to standard output; a reader that closed it ends the
/// command quietly instead of failing (`Stop::OutputClosed`).
pub fn say(text: std::fmt::Arguments) -> Result<(), Stop> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_fmt(text).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(Stop::OutputClosed),
        Err(e) => Err(Stop::Failed(chiaro::Error::invalid(format!("cannot write to standard output: {e}")))),
        Ok(()) => Ok(()),
    }
}
