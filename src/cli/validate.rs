//! `trackcheck validate FILE...`: check design and train preset files.

use std::path::PathBuf;

use clap::Args;

use super::error::code;
use super::{ExitStatus, Failure, Result, Ui};
use crate::diag::Problem;
use crate::fmt::escape;
use crate::input::{self, FileKind};

/// Long help of the command.
pub const LONG_ABOUT: &str = concat!(
    "Check design files (and train preset files) without solving them.\n",
    "\n",
    "Every file is read completely and every problem is printed, each pointing at the value\n",
    "in the file: YAML syntax, unknown keys (with a suggestion), wrong types and units,\n",
    "values out of range, inconsistent geometry (fastener bays that do not tile the span,\n",
    "slabs longer than their bay, supports or fasteners outside their slab, bearings outside\n",
    "the girder), unsorted wheels and unknown presets. Warnings (for example an irregularity\n",
    "wavelength snapped to span/integer) are printed but do not fail the check, unless\n",
    "--deny-warnings (exit 1, as `check --deny-warnings`). Writing a warning's suggested value\n",
    "silences it."
);

/// Exit codes and examples, after the options.
pub const AFTER_HELP: &str = "Exit codes:\n  0  every file is valid (warnings allowed)\n  1  a file has a warning, under --deny-warnings (and none has an error)\n  2  at least one file has an error, or cannot be read (or stdout cannot be written)\n\nExample:\n  trackcheck validate presets/*.yaml designs/viaduct-k12.yaml";

/// Arguments of `trackcheck validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Design files (or train preset files) to check.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,

    /// Fail on warnings: exit 1 if any file has a warning (2 stays for errors).
    #[arg(long)]
    pub deny_warnings: bool,
}

/// Runs `trackcheck validate`: every file is checked; the problems of the invalid ones are
/// the failure.
pub fn run(args: &ValidateArgs, ui: &Ui) -> Result<ExitStatus> {
    let mut failure = Failure::default();
    let mut failed = 0usize;
    let mut denied = Vec::new();
    for path in &args.files {
        match input::check_file(path) {
            Ok(checked) => {
                let kind = match checked.kind {
                    FileKind::Design => "design",
                    FileKind::TrainPreset => "train preset",
                };
                ui.warnings(&checked.warnings);
                let warned = !checked.warnings.is_empty();
                let summary = crate::diag::summary(&checked.warnings);
                if warned && args.deny_warnings {
                    denied.push(Problem::error(
                        code::DENIED_WARNINGS,
                        format!(
                            "{}: {summary} (denied by --deny-warnings)",
                            escape::path(path)
                        ),
                    ));
                } else {
                    let note = if warned {
                        format!(" ({summary})")
                    } else {
                        String::new()
                    };
                    let shown = escape::path(path);
                    ui.out(format!("ok: {shown}: valid {kind}{note}\n").as_bytes())?;
                }
            }
            Err(invalid) => {
                failed += 1;
                failure.push(invalid);
            }
        }
    }
    let n = args.files.len();
    let files = |k: usize| format!("{k} of {n} file{}", if n == 1 { "" } else { "s" });
    if failed == 0 {
        if denied.is_empty() {
            return Ok(ExitStatus::Pass);
        }
        // Warnings denied, no error: a failed check (1), like `check --deny-warnings`.
        for d in &denied {
            ui.report(d);
        }
        ui.note(&format!(
            "{} with warnings (--deny-warnings)",
            files(denied.len())
        ));
        return Ok(ExitStatus::Fail);
    }
    for d in denied {
        failure.push(d);
    }
    Err(failure.with_note(format!("{} invalid", files(failed))))
}
