//! Errors of a command as values: [`Failure`] holds the diagnostics the reporter prints (exit
//! 2); argument errors are coded [`Problem`]s registered in [`CODES`].

use miette::Diagnostic;

use crate::diag::{Code, Problem, Problems, SourceMap, Span};
use crate::input::InvalidDesign;
use crate::pipeline::PipelineError;

/// What a command returns: its exit status, or the reason it could not do its job.
pub type Result<T> = std::result::Result<T, Failure>;

/// A command that could not do its job: the diagnostics to print, in order, and an optional
/// closing line. The reporter ([`super::Ui::exit`]) renders them and exits 2.
#[derive(Debug, Default)]
pub struct Failure {
    /// The diagnostics, in the order they are printed.
    pub diagnostics: Vec<miette::Report>,
    /// A plain line printed after them (for example `2 of 3 files invalid`).
    pub note: Option<String>,
}

impl Failure {
    /// A failure of one diagnostic.
    pub fn new(d: impl Diagnostic + Send + Sync + 'static) -> Failure {
        Failure {
            diagnostics: vec![miette::Report::new(d)],
            note: None,
        }
    }

    /// An argument or output error: a coded problem with an optional help line.
    pub fn arg(code: Code, message: impl Into<String>, help: Option<String>) -> Failure {
        let mut p = Problem::error(code, message);
        p.help = help;
        Failure::new(p)
    }

    /// An argument error pointing at the argument's value on the command line (shown as a
    /// source line, `trackcheck compare a.yaml b.yaml --baseline x`, with `label` under the
    /// value); without the pointer if the value is not on the command line (a default).
    pub fn arg_at(
        code: Code,
        at: At<'_>,
        message: impl Into<String>,
        label: &str,
        help: Option<String>,
    ) -> Failure {
        let mut p = Problem::error(code, message);
        p.help = help;
        if let Some((sources, span)) = command_line_span(at) {
            p = p.at(&sources, span, label);
        }
        Failure::new(p)
    }

    /// A failed write (stdout, a file, the annex).
    pub fn write(message: impl Into<String>) -> Failure {
        Failure::arg(code::WRITE, message, None)
    }

    /// Adds a diagnostic after the others.
    pub fn push(&mut self, d: impl Diagnostic + Send + Sync + 'static) {
        self.diagnostics.push(miette::Report::new(d));
    }

    /// Sets the closing line.
    pub fn with_note(mut self, note: impl Into<String>) -> Failure {
        self.note = Some(note.into());
        self
    }
}

/// Which argument an error points at.
#[derive(Debug, Clone, Copy)]
pub enum At<'a> {
    /// The value of this option (`--baseline NAME` or `--baseline=NAME`; the last one given).
    Option(&'a str),
    /// A positional argument with this value (the last one).
    Value(&'a str),
}

/// The process's command line as a source file (`trackcheck` and the arguments, quoted where
/// they hold blanks), and the span of the argument `at`.
fn command_line_span(at: At<'_>) -> Option<(SourceMap, Span)> {
    let args: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let mut text = String::from("trackcheck");
    let mut ranges = Vec::with_capacity(args.len());
    for a in &args {
        text.push(' ');
        let quoted = a.is_empty() || a.chars().any(char::is_whitespace);
        if quoted {
            text.push('\'');
        }
        ranges.push((text.len(), a.len()));
        text.push_str(a);
        if quoted {
            text.push('\'');
        }
    }
    let (offset, len) = match at {
        At::Option(flag) => args.iter().enumerate().rev().find_map(|(i, a)| {
            if a == flag {
                ranges.get(i + 1).copied()
            } else {
                let value = a.strip_prefix(flag)?.strip_prefix('=')?;
                Some((ranges[i].0 + flag.len() + 1, value.len()))
            }
        })?,
        At::Value(v) => ranges[args.iter().rposition(|a| a == v)?],
    };
    let mut sources = SourceMap::new();
    let src = sources.add("command line", &text);
    Some((sources, Span { src, offset, len }))
}

impl From<PipelineError> for Failure {
    fn from(e: PipelineError) -> Failure {
        Failure {
            diagnostics: e.into_parts(),
            note: None,
        }
    }
}

impl From<InvalidDesign> for Failure {
    fn from(e: InvalidDesign) -> Failure {
        Failure::new(e)
    }
}

impl From<Problem> for Failure {
    fn from(p: Problem) -> Failure {
        Failure::new(p)
    }
}

impl From<Problems> for Failure {
    fn from(p: Problems) -> Failure {
        Failure::new(p)
    }
}

/// The diagnostic codes of the command line: argument errors and output failures (documented in
/// docs/input-reference.md, "Command-line and run diagnostics").
pub(crate) mod code {
    crate::diag::codes! {
        BASELINE = "trackcheck::cli::baseline",
            "`--baseline` names no design of the comparison (with a suggestion)";
        FIGURE_QUANTITY = "trackcheck::cli::figure_quantity",
            "`--figure-quantity` is not `bearing-force` or `girder-acceleration`";
        FIGURE_METRIC = "trackcheck::cli::figure_metric",
            "`--figure-metric` is not a registered metric (with a suggestion)";
        SPEED = "trackcheck::cli::speed",
            "`--speed` is not `START:STOP:STEP` or a comma list of speeds";
        VARY = "trackcheck::cli::vary",
            "`--vary` is not `KEY=MIN:MAX`, names no tunable parameter, or one the design does not have";
        OBJECTIVE = "trackcheck::cli::objective",
            "`--objective` is not a registered metric (with a suggestion)";
        TOLERANCE = "trackcheck::cli::tolerance",
            "`--tolerance` out of range (`tune`: from 1e-6 to 0.5; `verify`: a positive percentage)";
        VERIFY_SETTINGS = "trackcheck::cli::verify_settings",
            "`--rail-elements` outside 1 to 64, `--max-element` outside 0.05 m to 100 m, or `--steps-per-cycle` outside 8 to 1000";
        VERIFY_TOO_LARGE = "trackcheck::cli::verify_too_large",
            "the estimated peak memory of `verify`'s time-domain solve exceeds `--max-memory` (the argument that drives it is named)";
        UNKNOWN_PRESET = "trackcheck::cli::unknown_preset",
            "`presets NAME` or `init --preset NAME` names no preset (with a suggestion)";
        UNKNOWN_ID = "trackcheck::cli::unknown_id",
            "`explain ID` names no rule or metric (with a suggestion)";
        EXISTS = "trackcheck::cli::exists",
            "the output file of `init` exists (use `--force`)";
        OVERWRITES_INPUT = "trackcheck::cli::overwrites_input",
            "an output (`--output`, `--figure`, `--report`, `solve --out`) is, or would replace, a file the run reads (both are named; nothing is written)";
        SAME_OUTPUT = "trackcheck::cli::same_output",
            "two outputs of one run (`--output`, `--figure`, `--report`, `solve --out`) name the same file, or one lies in the directory `--report` replaces (both are named; nothing is written)";
        WRITE = "trackcheck::cli::write",
            "stdout or an output file cannot be written (a closed pipe is not an error; the annex has its own codes)";
        DENIED_WARNINGS = "trackcheck::cli::denied_warnings",
            "`validate --deny-warnings`: a file has warnings";
        MAX_MEMORY = "trackcheck::cli::max_memory",
            "`--max-memory` is not a size such as `512MiB`, `1GiB` or `2GB`";
        MAX_SOLVES = "trackcheck::cli::max_solves",
            "`--max-solves` is not a whole number ≥ 1";
        SOLVE_FAILED = "trackcheck::cli::solve_failed",
            "a solve of `sweep` or `tune` failed; the solver's diagnostic follows";
    }
}
pub use code::CODES;
