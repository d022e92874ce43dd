//! Why a command stops before it is done: an error (one line, exit status 1)
//! or Ctrl-C (exit status 130). Ctrl-C is noticed between frames: the frame
//! being rendered is finished, nothing more is written, and every temporary
//! file is removed as its owner is dropped.

use std::sync::atomic::{AtomicBool, Ordering};

/// How a command ended early.
#[derive(Debug)]
pub enum Stop {
    Failed(chiaro::Error),
    Interrupted,
}

impl From<chiaro::Error> for Stop {
    fn from(e: chiaro::Error) -> Stop {
        Stop::Failed(e)
    }
}

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// From now on Ctrl-C (SIGINT) sets a flag that `check` reads,
/// instead of killing the process mid-write.
pub fn catch_ctrl_c() {
    // Fails only when a handler is already set, which is then the same one.
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst));
}

/// `Err(Stop::Interrupted)` once Ctrl-C has been pressed.
pub fn check() -> Result<(), Stop> {
    if INTERRUPTED.load(Ordering::SeqCst) {
        Err(Stop::Interrupted)
    } else {
        Ok(())
    }
}
