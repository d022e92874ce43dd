//! The `chiaro` command (the command line is the library's, `chiaro_cli::run_command_line`).

#![forbid(unsafe_code)]

use std::process::ExitCode;

fn main() -> ExitCode {
    ExitCode::from(chiaro_cli::run_command_line(std::env::args_os()))
}
