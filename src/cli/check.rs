//! `trackcheck check DESIGN`: solve one design and judge it against the rules.

use std::path::PathBuf;

use clap::Args;

use super::{ExitStatus, ReportArgs, Result, Ui};
use crate::pipeline::{self, Plan};

/// Long description shown by `trackcheck check --help`.
pub const LONG_ABOUT: &str = "Solve one design and judge it against the design rules: for every rule the \
measured value, the limit, the utilisation (measured/limit for an upper limit, limit/measured \
for a lower one), the margin and where it occurs, and the verdict: pass, pass with warnings, \
or fail.\n\n\
A rule warns when its utilisation reaches its `warn-at` threshold (0.9 for most shipped \
rules), or when a `severity: warn` rule fails. Relative rules (a reduction or an insertion \
loss against a baseline design) need a reference: with --baseline REF.yaml the design is \
judged against it, relative rules included (the command for CI); without it they are \
skipped, with the reason. The reference is judged on the absolute rules for information \
only, unless --judge-baseline.\n\n\
The default output is short: the verdict per rule, every failure and warning with its value, \
limit, location and help, and one summary line; --verbose adds the per-rule tables, every \
metric and the band levels, --quiet prints only the summary line when the design fails.\n\n\
Without --rules the built-in rules/metro-elevated.yaml is used. Fastener forces are \
reported per rail seat: half the merged two-rail model force.";

/// Text after the options in `trackcheck check --help`: exit codes and an example.
pub const AFTER_HELP: &str = concat!(
    "Exit codes:\n",
    "  0  the design passes its deny rules (warnings allowed, unless --deny-warnings)\n",
    "  1  the design fails a deny rule (or has a warning, under --deny-warnings)\n",
    "  2  input or tool error: the design or a rule file is invalid (every problem is printed,\n",
    "     pointing at the value), a file cannot be read or written, or the solve failed\n\n",
    "Examples:\n  trackcheck check designs/viaduct-k12.yaml --baseline presets/dbb.yaml\n",
    "  trackcheck check designs/viaduct-k12.yaml --rules rules/metro-elevated.yaml --deny-warnings"
);

/// Arguments of `trackcheck check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The design file.
    #[arg(value_name = "DESIGN")]
    pub design: PathBuf,

    /// A reference design file: relative rules judge DESIGN against it (it is judged on the
    /// absolute rules for information, unless --judge-baseline).
    #[arg(long, value_name = "REF.yaml")]
    pub baseline: Option<PathBuf>,

    /// Common report options.
    #[command(flatten)]
    pub report: ReportArgs,
}

/// Runs `trackcheck check`.
pub fn run(args: &CheckArgs, ui: &Ui) -> Result<ExitStatus> {
    let limit = args.report.memory.limit()?;
    let max_solves = args.report.solves.limit()?;
    let mut files = vec![args.design.clone()];
    files.extend(args.baseline.clone());
    args.report.check_outputs(&files, &[])?;
    let rules = pipeline::load_rules(&args.report.rules)?;
    let loaded = pipeline::load_designs(&files)?;
    ui.warnings(&loaded.warnings);
    let mut designs = loaded.designs.into_iter();
    let design = designs.next().expect("the design loaded");
    let mut plan = match designs.next() {
        Some(reference) => Plan::check_against(design, reference, rules),
        None => Plan::check(design, rules),
    };
    let choice = plan.options.baseline_choice;
    plan.options = args.report.plan_options();
    plan.options.baseline_choice = choice;
    args.report.load_cases(&mut plan, ui)?;
    let outcome = ui.with_run_limits(limit, max_solves, |o| pipeline::run(&plan, o))?;
    super::emit::outcome(ui, &outcome, &args.report)
}
