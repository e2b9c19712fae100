//! The integration tests, one binary: each module is what used to be its own `tests/*.rs`
//! target. One binary links the library and the test dependencies once instead of once per
//! file, which is most of the test suite's build time in release mode. Add a test to the
//! module of its subject, or a new module here.
//!
//! Two targets stay apart, `tests/cost.rs` and `tests/robust.rs`: they measure the peak
//! memory of child processes (`wait4`'s `ru_maxrss`), which on Linux starts from the parent's
//! resident size at the fork, so they must not share a process with the in-process solves
//! here.
#![allow(clippy::needless_range_loop)]

mod common;
mod schema;

mod annex;
mod cases;
mod cli;
mod cli_errors;
mod cli_verify;
mod codes;
mod compare_paper;
mod hostile_text;
mod input;
mod input_files;
mod input_schema;
mod insertion_loss;
mod irregularity;
mod irregularity_input;
mod json_units;
mod layers;
mod mutate;
mod output_schema;
mod progress;
mod rules_cli;
mod solver_paper;
mod solver_static;
mod sprung;
mod statistics;
mod sweep;
mod timedomain;
mod verify;
