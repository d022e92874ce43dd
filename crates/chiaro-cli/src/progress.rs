//! A progress bar for work of many frames (sweep cells, turntable frames):
//! frames done, elapsed time and time left, drawn on stderr only when stderr
//! is a terminal, so scripts, pipes and tests see nothing.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;

pub struct Progress(ProgressBar);

impl Progress {
    /// A bar for `total` items, each called `unit` ("frames", "cells").
    pub fn new(total: u64, unit: &str) -> Progress {
        if !std::io::stderr().is_terminal() {
            return Progress(ProgressBar::hidden());
        }
        let template = format!("{{bar:32}} {{pos}}/{{len}} {unit}, {{elapsed}} elapsed, {{eta}} left");
        let style = ProgressStyle::with_template(&template).unwrap_or_else(|_| ProgressStyle::default_bar());
        Progress(ProgressBar::new(total).with_style(style.progress_chars("█▌ ")))
    }

    /// One more item done.
    pub fn advance(&self) {
        self.0.inc(1);
    }

    /// Prints a line on stderr without tearing the bar.
    pub fn println(&self, line: &str) {
        self.0.suspend(|| eprintln!("{line}"));
    }
}

/// The bar goes away when the work ends: done, failed or interrupted.
impl Drop for Progress {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}
