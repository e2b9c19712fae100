//! The library pipeline every command, test and bench goes through: load → [`Plan`] → [`run`]
//! → [`Outcome`], and [`verify`] for the time-domain cross-check.
//!
//! - [`load_designs`] and [`load_rules`] read and validate the input files (every problem of
//!   every file, as values; warnings come back with the designs).
//! - A [`Plan`] is what to do, as plain data: the validated designs with the file each came
//!   from, the rules with their files, the baseline, the load case and the options (deny
//!   warnings, which figures to draw). It holds no file handles and no closures and round-trips
//!   through serde, so it can be stored or shipped to another process or machine.
//! - [`run`] solves every design of the plan, evaluates the rules, builds the report data,
//!   draws the requested figures and decides the exit status ([`ExitStatus`]). It never
//!   prints and writes no file: progress and timing go to the [`RunOptions`] callback, and
//!   the caller (`crate::cli`) emits the [`Outcome`].
//! - [`verify`] solves one design with both solvers and compares every metric.
//!
//! See docs/architecture.md for the data flow and where new pieces go.

mod budget;
mod error;
mod load;
mod plan;
mod replace;
mod run;
mod verify;

pub use budget::DEFAULT_MAX_SOLVES;
pub use error::{PipelineError, SolveFailure};
pub use load::{Loaded, line_of, load_cases, load_designs, load_rules};
pub use plan::{LoadCase, Plan, PlanOptions, PlannedDesign};
pub use replace::{OverrideValue, replace};
pub use run::{
    AnnexFigures, CaseOutcome, Event, Outcome, RunOptions, Solver, judge, judge_realisations, run,
    solve,
};
pub use verify::{Settings, SettingsError, Verification, verify, verify_with};

use serde::{Deserialize, Serialize};

/// How a run ended, as the process exit status of a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ExitStatus {
    /// Everything passed (exit 0).
    Pass,
    /// At least one design fails a deny rule, or a check failed (exit 1).
    Fail,
    /// Input or tool error (exit 2).
    Error,
}

impl ExitStatus {
    /// The process exit code: 0, 1 or 2.
    pub fn code(self) -> u8 {
        match self {
            ExitStatus::Pass => 0,
            ExitStatus::Fail => 1,
            ExitStatus::Error => 2,
        }
    }

    /// `Fail` if `failed`, else `Pass`.
    pub fn from_failed(failed: bool) -> ExitStatus {
        if failed {
            ExitStatus::Fail
        } else {
            ExitStatus::Pass
        }
    }
}

/// The diagnostic codes of the pipeline: the `code(…)` of [`PipelineError`] and
/// [`SolveFailure`] (documented in docs/input-reference.md, "Command-line and run
/// diagnostics").
pub mod code {
    crate::diag::codes! {
        INVALID_DESIGNS = "trackcheck::pipeline::invalid_designs",
            "design files are invalid; each file's diagnostic follows";
        DUPLICATE_NAME = "trackcheck::pipeline::duplicate_name",
            "two designs of a run have the same name (both files are named)";
        READ_RULES = "trackcheck::pipeline::read_rules",
            "a rule file cannot be read";
        SOLVE_FAILED = "trackcheck::pipeline::solve_failed",
            "the periodic solve of a design failed; the solver's diagnostic follows";
        NON_FINITE_METRIC = "trackcheck::pipeline::non_finite_metric",
            "a metric of a solved design is NaN or infinite (the metric and the design are named)";
        TIME_DOMAIN_FAILED = "trackcheck::pipeline::time_domain_failed",
            "the time-domain solve of `verify` failed; the solver's diagnostic follows";
        PLAN = "trackcheck::pipeline::plan",
            "a plan does not hold together (no designs, a baseline or rule that does not exist)";
        TOO_LARGE = "trackcheck::pipeline::too_large",
            "designs of a run are too large to solve within the memory limit; each design's diagnostic follows";
        CASES_TOO_LARGE = "trackcheck::pipeline::cases_too_large",
            "load cases of a `--cases` file too large to solve within the memory limit: one diagnostic per design and driving setting, naming the file, the worst case and speed and pointing at the value to change";
        TOO_MANY_SOLVES = "trackcheck::pipeline::too_many_solves",
            "a run takes more solves (designs × load cases × irregularity realisations) than `--max-solves` allows";
        THREADS = "trackcheck::pipeline::threads",
            "the thread pool for the solves cannot be created";
        VERIFY_SETTINGS = "trackcheck::pipeline::verify_settings",
            "a setting of the time-domain cross-check is out of range (library use)";
        OVERRIDE = "trackcheck::pipeline::override",
            "an override of a design value (Python `Design.replace`, a study grid) names no tunable parameter, one the design lacks, or a value of the wrong unit";
    }
}
pub use code::CODES;

#[cfg(test)]
mod tests;
