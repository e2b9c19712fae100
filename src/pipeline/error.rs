//! What can stop the pipeline: every problem as a value, each a coded miette diagnostic.

use miette::Diagnostic;

use super::verify::SettingsError;
use crate::diag::{Problem, Problems};
use crate::input::InvalidDesign;
use crate::input::cases::InvalidCases;
use crate::solve::{SolveError, TooLarge};
use crate::timedomain::TimeDomainError;

/// The periodic solve of one design failed.
#[derive(Debug, thiserror::Error, Diagnostic)]
#[error("solving design `{design}` failed")]
#[diagnostic(code(trackcheck::pipeline::solve_failed))]
pub struct SolveFailure {
    /// The design's name.
    pub design: String,
    /// What the solver said.
    #[source]
    #[diagnostic_source]
    pub source: SolveError,
}

/// Why the pipeline could not produce an outcome. Compliance results are never errors: a
/// failing design is an [`super::Outcome`] with [`super::ExitStatus::Fail`].
#[derive(Debug, thiserror::Error, Diagnostic)]
pub enum PipelineError {
    /// Design files with errors: every one of them, each with all its problems, and the
    /// warnings of the files that were valid.
    #[error("{} design file{} invalid", .files.len(), if .files.len() == 1 { " is" } else { "s are" })]
    #[diagnostic(code(trackcheck::pipeline::invalid_designs))]
    InvalidDesigns {
        /// The invalid files.
        #[related]
        files: Vec<InvalidDesign>,
        /// Warnings of the valid files.
        warnings: Vec<Problem>,
    },

    /// The load-case file of `--cases` with errors (every problem of the file).
    #[error(transparent)]
    #[diagnostic(transparent)]
    InvalidCases(Box<InvalidCases>),

    /// A rule file that cannot be read.
    #[error("cannot read rule file {path}: {reason}")]
    #[diagnostic(
        code(trackcheck::pipeline::read_rules),
        help("check the path; rule files are YAML (docs/rule-reference.md)")
    )]
    ReadRules {
        /// The file as the user named it.
        path: String,
        /// The operating system's reason.
        reason: String,
    },

    /// Rule files with errors (every problem of every file).
    #[error(transparent)]
    #[diagnostic(transparent)]
    InvalidRules(Problems),

    /// Overrides of design values with errors (every problem of every override, then the
    /// warnings).
    #[error(transparent)]
    #[diagnostic(transparent)]
    InvalidOverrides(Problems),

    /// Periodic solves that failed: every one of them (the other designs were solved).
    #[error("{} solve{} failed", .0.len(), if .0.len() == 1 { "" } else { "s" })]
    #[diagnostic(code(trackcheck::pipeline::solve_failed))]
    Solve(#[related] Vec<SolveFailure>),

    /// Designs whose estimated peak memory exceeds the limit: every one of them, checked
    /// before any design of the run is solved.
    #[error("{} design{} too large to solve within the memory limit", .0.len(), if .0.len() == 1 { " is" } else { "s are" })]
    #[diagnostic(code(trackcheck::pipeline::too_large))]
    TooLarge(#[related] Vec<TooLarge>),

    /// Load cases of a load-case file that cannot be run within the limits: over the solve
    /// limit, or too large to solve within the memory limit (each problem points into the
    /// file).
    #[error(transparent)]
    #[diagnostic(transparent)]
    CasesRefused(Problems),

    /// A run of designs of their own load case with more solves than the limit.
    #[error(
        "the run takes {solves} solves (designs × irregularity realisations), more than the limit of {limit}"
    )]
    #[diagnostic(
        code(trackcheck::pipeline::too_many_solves),
        help("solve fewer designs or realisations, or allow more with --max-solves N")
    )]
    TooManySolves {
        /// Solves the run takes.
        solves: u64,
        /// The limit.
        limit: u64,
    },

    /// A metric that cannot be computed as a finite number.
    #[error("metric `{metric}` of design `{design}` cannot be computed: it is {value}")]
    #[diagnostic(
        code(trackcheck::pipeline::non_finite_metric),
        help(
            "the solution is finite but this measure of it is not (a level of a signal that is exactly zero, or a ratio with a zero denominator); check the design for parameters that switch a part of the structure off"
        )
    )]
    NonFiniteMetric {
        /// The design's name.
        design: String,
        /// The metric's id.
        metric: &'static str,
        /// The value it gave.
        value: f64,
    },

    /// The time-domain solve of `verify` failed.
    #[error("the time-domain solve of design `{design}` failed")]
    #[diagnostic(code(trackcheck::pipeline::time_domain_failed))]
    TimeDomain {
        /// The design's name.
        design: String,
        /// What the solver said.
        #[source]
        #[diagnostic_source]
        source: TimeDomainError,
    },

    /// A plan that does not hold together (built by hand or read from elsewhere).
    #[error("invalid plan: {0}")]
    #[diagnostic(code(trackcheck::pipeline::plan))]
    Plan(String),

    /// The thread pool for the solves cannot be created.
    #[error("cannot create a pool of {threads} threads: {reason}")]
    #[diagnostic(code(trackcheck::pipeline::threads))]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// Why not.
        reason: String,
    },

    /// A setting of the cross-check is out of range.
    #[error(transparent)]
    #[diagnostic(code(trackcheck::pipeline::verify_settings))]
    VerifySettings(SettingsError),
}

impl PipelineError {
    /// The diagnostics to show one after the other: each invalid file and each failed solve
    /// on its own (as the user reads them), any other error as itself.
    pub fn into_parts(self) -> Vec<miette::Report> {
        match self {
            PipelineError::InvalidDesigns { files, warnings } => warnings
                .into_iter()
                .map(miette::Report::new)
                .chain(files.into_iter().map(miette::Report::new))
                .collect(),
            PipelineError::InvalidCases(file) => vec![miette::Report::new(*file)],
            PipelineError::CasesRefused(p) => {
                p.problems.into_iter().map(miette::Report::new).collect()
            }
            PipelineError::Solve(failures) => {
                failures.into_iter().map(miette::Report::new).collect()
            }
            PipelineError::TooLarge(designs) => {
                designs.into_iter().map(miette::Report::new).collect()
            }
            other => vec![miette::Report::new(other)],
        }
    }
}
