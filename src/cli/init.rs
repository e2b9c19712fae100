//! `trackcheck init --preset NAME`: write an annotated design file to start from.

use std::path::PathBuf;

use clap::Args;

use super::error::{At, code};
use super::{ExitStatus, Failure, Result, Ui};
use crate::fmt::escape;
use crate::input::preset::{self, PresetKind};

/// Long help of the command.
pub const LONG_ABOUT: &str = concat!(
    "Write a complete, commented design file copied from a preset, to edit.\n",
    "\n",
    "The file is the preset with every key present and a comment on its meaning and unit; its\n",
    "`name:` is left out, so the design takes the name of the file. Check your edits with\n",
    "`trackcheck validate FILE`. To keep a design short instead, write `extends: NAME` and\n",
    "only the keys you change."
);

/// Exit codes and examples, after the options.
pub const AFTER_HELP: &str = "Exit codes:\n  0  written\n  2  unknown preset, or the output file exists (use --force) or cannot be written\n\nExamples:\n  trackcheck init --preset rpfs > viaduct-k12.yaml\n  trackcheck init --preset ssfs --output designs/ssfs-variant.yaml";

/// Arguments of `trackcheck init`.
#[derive(Debug, Args)]
pub struct InitArgs {
    /// The preset to start from (see `trackcheck presets`).
    #[arg(long, value_name = "NAME")]
    pub preset: String,

    /// Write to this file instead of stdout.
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Overwrite the output file if it exists.
    #[arg(long)]
    pub force: bool,
}

/// The annotated design file for preset `name`, or `None` if there is no such preset.
pub fn annotated(name: &str) -> Option<String> {
    let p = preset::find(name)?;
    let mut text = format!(
        "# trackcheck {} file, started from the `{}` preset (`trackcheck init --preset {}`).\n\
         # Edit the values, then check the file with `trackcheck validate FILE`.\n\
         # Plain numbers are SI; strings with a unit (\"120 km/h\", \"50 um\") are converted.\n\
         # Every key is described in docs/input-reference.md.\n#\n",
        match p.kind {
            PresetKind::Design => "design",
            PresetKind::Train => "train preset",
        },
        p.name,
        p.name
    );
    for line in p.text.lines() {
        // The design is named after its file unless it says otherwise.
        if p.kind == PresetKind::Design && line.starts_with("name:") {
            continue;
        }
        text.push_str(line);
        text.push('\n');
    }
    Some(text)
}

/// Runs `trackcheck init`.
pub fn run(args: &InitArgs, ui: &Ui) -> Result<ExitStatus> {
    let text = annotated(&args.preset)
        .ok_or_else(|| super::presets::unknown(&args.preset, At::Option("--preset")))?;
    match &args.output {
        None => ui.out(text.as_bytes())?,
        Some(path) => {
            if path.exists() && !args.force {
                return Err(Failure::arg(
                    code::EXISTS,
                    format!("{} exists", escape::path(path)),
                    Some("use --force to overwrite it".into()),
                ));
            }
            std::fs::write(path, &text)
                .map_err(|e| Failure::write(format!("cannot write {}: {e}", escape::path(path))))?;
            ui.note(&format!(
                "wrote {} (from preset `{}`); check it with `trackcheck validate {}`",
                escape::path(path),
                args.preset,
                escape::path(path)
            ));
        }
    }
    Ok(ExitStatus::Pass)
}
