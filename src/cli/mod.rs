//! The command line: argument parsing (clap derive), plan building and emitting; the work is
//! done by [`crate::pipeline`].
//!
//! Only this module (and `main.rs`) knows clap or writes to stdout/stderr. Each command
//! lives in its own file with its `…Args` struct and a `run(args, &Ui) -> Result<ExitStatus>`;
//! errors are values ([`Failure`]) that the one reporter, [`Ui::exit`], renders and maps to
//! the exit code (0 pass, 1 fail, 2 input or tool error). Argument errors carry the codes of
//! [`CODES`].

use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

mod budget;
pub mod check;
mod clobber;
pub mod compare;
mod emit;
mod error;
pub mod explain;
pub mod init;
pub mod presets;
pub mod rules;
pub mod schema;
pub mod solve;
mod study;
pub mod sweep;
pub mod tune;
mod ui;
pub mod validate;
pub mod verify;

pub use crate::pipeline::ExitStatus;
pub use budget::{MemoryArgs, SolvesArgs};
pub use emit::ReportArgs;
pub use error::{CODES, Failure, Result};
pub use ui::Ui;

const EXIT_CODES: &str = "\
Exit codes:
  0  success: every file is valid and every checked design passes its rules
  1  at least one design fails a deny rule (commands that check rules)
  2  input or tool error: a design, preset or rule file is invalid (every problem is
     printed, pointing at the value), or a file cannot be read";

/// trackcheck: vertical train–track–bridge dynamics of elevated railway tracks, checked
/// against design rules.
#[derive(Debug, Parser)]
#[command(
    name = "trackcheck",
    version,
    about = "Train–track–bridge dynamics of elevated railway tracks, checked against design rules",
    long_about = concat!(
        "trackcheck solves the vertical dynamics of a train running over an elevated railway\n",
        "track (rail, fasteners, floating or direct-fixed slabs, girder, bearings) with a\n",
        "periodic frequency-domain method, and checks the results against design rules.\n",
        "\n",
        "Designs are YAML files; start one with `trackcheck init --preset rpfs > my-design.yaml`\n",
        "and check it with `trackcheck validate my-design.yaml`. `trackcheck presets` lists the\n",
        "shipped presets."
    ),
    after_help = EXIT_CODES
)]
pub struct Cli {
    /// When to colour diagnostics and verdicts (auto: when the stream is a terminal and
    /// `NO_COLOR` is unset).
    #[arg(long, value_enum, default_value_t = ColorChoice::Auto, global = true)]
    pub color: ColorChoice,

    /// Show everything: per-rule tables, every metric, band levels (check and compare).
    #[arg(long, short, global = true, conflicts_with = "quiet")]
    pub verbose: bool,

    /// Print only the summary line, and nothing when every design passes (check and compare).
    #[arg(long, short, global = true)]
    pub quiet: bool,

    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// When to use colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ColorChoice {
    /// When the stream is a terminal and `NO_COLOR` is not set.
    Auto,
    /// Always.
    Always,
    /// Never.
    Never,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Check design and preset files, printing every problem of every file.
    #[command(long_about = validate::LONG_ABOUT, after_help = validate::AFTER_HELP)]
    Validate(validate::ValidateArgs),
    /// List the shipped presets, or print one.
    #[command(long_about = presets::LONG_ABOUT, after_help = presets::AFTER_HELP)]
    Presets(presets::PresetsArgs),
    /// Write an annotated design file, started from a preset, to edit.
    #[command(long_about = init::LONG_ABOUT, after_help = init::AFTER_HELP)]
    Init(init::InitArgs),
    /// Solve one design: print the maxima, write histories and spectra as CSV.
    Solve(solve::SolveArgs),
    /// Solve one design and judge it against the design rules.
    #[command(long_about = check::LONG_ABOUT, after_help = check::AFTER_HELP)]
    Check(check::CheckArgs),
    /// Solve several designs and print a ranked comparison against the design rules.
    #[command(long_about = compare::LONG_ABOUT, after_help = compare::AFTER_HELP)]
    Compare(compare::CompareArgs),
    /// Solve designs over a range of train speeds: every metric against speed.
    #[command(long_about = sweep::LONG_ABOUT)]
    Sweep(sweep::SweepArgs),
    /// Find the range of one design parameter over which every rule passes.
    #[command(long_about = tune::LONG_ABOUT)]
    Tune(tune::TuneArgs),
    /// List the rules of rule files (default: the built-in rules), or the metrics.
    #[command(long_about = rules::LONG_ABOUT, after_help = rules::AFTER_HELP)]
    Rules(rules::RulesArgs),
    /// Print a rule's full documentation and source, or a metric's documentation.
    #[command(long_about = explain::LONG_ABOUT, after_help = explain::AFTER_HELP)]
    Explain(explain::ExplainArgs),
    /// Print the JSON Schema of design, rule, load-case or train preset files (for editors).
    #[command(long_about = schema::LONG_ABOUT, after_help = schema::AFTER_HELP)]
    Schema(schema::SchemaArgs),
    /// Cross-check the periodic solver against an independent time-domain finite-element solver.
    #[command(long_about = verify::LONG_ABOUT, after_help = verify::AFTER_HELP)]
    Verify(verify::VerifyArgs),
}

/// Runs the parsed command line and returns the process exit code.
pub fn run(cli: Cli) -> ExitCode {
    let ui = Ui::new(cli.color, ui::Verbosity::of(cli.quiet, cli.verbose));
    let result = match cli.command {
        Command::Validate(args) => validate::run(&args, &ui),
        Command::Presets(args) => presets::run(&args, &ui),
        Command::Init(args) => init::run(&args, &ui),
        Command::Solve(args) => solve::run(&args, &ui),
        Command::Check(args) => check::run(&args, &ui),
        Command::Compare(args) => compare::run(&args, &ui),
        Command::Sweep(args) => sweep::run(&args, &ui),
        Command::Tune(args) => tune::run(&args, &ui),
        Command::Rules(args) => rules::run(&args, &ui),
        Command::Explain(args) => explain::run(&args, &ui),
        Command::Schema(args) => schema::run(&args, &ui),
        Command::Verify(args) => verify::run(&args, &ui),
    };
    ui.exit(result)
}
