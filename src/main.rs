//! The `trackcheck` command line; everything happens in [`trackcheck::cli`].

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    trackcheck::cli::run(trackcheck::cli::Cli::parse())
}
